# sim: the MRPT-based multi-robot simulator. Core library coop_sim is ROS-free.
coop_add_library(coop_sim
  SOURCES src/sim/robot_model.cpp src/sim/kinematics.cpp src/sim/collision.cpp
          src/sim/odometry.cpp src/sim/laser.cpp src/sim/world.cpp src/sim/simulator.cpp
          src/sim/wander.cpp src/sim/progress_sync.cpp
  LIBS coop_common mrpt::maps yaml-cpp opencv_core opencv_imgcodecs Eigen3::Eigen)

coop_add_node(simulator
  SOURCES src/sim/simulator_node.cpp src/sim/conversions.cpp
  LIBS coop_sim)

coop_add_unit_test(test_sim
  SOURCES test/unit/sim/world_test.cpp test/unit/sim/laser_test.cpp
          test/unit/sim/kinematics_test.cpp test/unit/sim/collision_test.cpp
          test/unit/sim/odometry_test.cpp test/unit/sim/simulator_test.cpp
          test/unit/sim/progress_sync_test.cpp test/unit/sim/config_test.cpp
          test/unit/sim/periodic_schedule_test.cpp
  LIBS coop_sim opencv_imgcodecs opencv_core)

coop_add_rostest(test/integration/simulator.test DEPENDENCIES simulator)
# sim_lockstep.test (the lockstep with a real operator) registers in src/operator/module.cmake.

coop_add_bench(sim SOURCES test/bench/sim_bench.cpp LIBS coop_sim)

# The scripted wanderer of scripts/demo.
coop_add_node(wander SOURCES src/sim/wander_node.cpp src/sim/conversions.cpp LIBS coop_sim)
