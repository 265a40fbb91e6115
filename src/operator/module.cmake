# operator: rolling local obstacle map, precomputed arc collision lookup, velocity selection with
# acceleration limits, stuck detection and escape (ROS-free core); operator node.
coop_add_library(coop_operator
  SOURCES src/operator/footprint.cpp src/operator/local_map.cpp src/operator/arc_table.cpp
          src/operator/operator.cpp src/operator/parameters.cpp
          src/operator/moving_obstacle_tracker.cpp src/operator/teammate_tracker.cpp
  LIBS coop_common ${OpenCV_LIBS} Eigen3::Eigen)
target_include_directories(coop_operator PRIVATE ${OpenCV_INCLUDE_DIRS})

coop_add_node(operator FACTORY CreateOperatorNode
  SOURCES src/operator/operator_node.cpp src/operator/conversions.cpp
  LIBS coop_operator)

coop_add_unit_test(test_operator
  SOURCES test/unit/operator/footprint_test.cpp test/unit/operator/local_map_test.cpp
          test/unit/operator/arc_table_test.cpp test/unit/operator/operator_test.cpp
          test/unit/operator/parameters_test.cpp test/unit/operator/moving_obstacle_tracker_test.cpp
          test/unit/operator/teammate_tracker_test.cpp
  LIBS coop_operator yaml-cpp)

coop_add_bench(operator SOURCES test/bench/operator_bench.cpp LIBS coop_operator)

# The operators in the simulator core (no ROS): operator_head_on.test's encounter, 30 seeded trials;
# a robot turning on the spot beside a door jamb it drove past (issue 4), 7 placements.
if(TARGET coop_sim)
  coop_add_unit_test(test_operator_in_simulator
    SOURCES test/unit/operator/head_on_in_simulator_test.cpp test/unit/operator/jamb_in_simulator_test.cpp
    LIBS coop_operator coop_sim)
endif()

if(TARGET simulator)
  coop_add_rostest(test/integration/operator_wall.test DEPENDENCIES operator simulator)
  # The simulator's lockstep with a real operator and the wanderer.
  coop_add_rostest(test/integration/sim_lockstep.test DEPENDENCIES simulator wander operator)
  # Two robots head-on: the operators keep the moving-obstacle margin and pass on the right. Out
  # of CI in sessions 4-6 (contacts in 2 of 14 runs, 3 of 12 beside the door tests); in CI since
  # session 7: 12 of 12 runs clear beside a 5-robot demo run (load 16), 12-16 s wall each.
  coop_add_rostest(test/integration/operator_head_on.test DEPENDENCIES operator simulator)
endif()
