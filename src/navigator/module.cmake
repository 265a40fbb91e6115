# navigator: costmap, planner, path follower, goal handling (core, ROS-free) and the navigator node.
coop_add_library(coop_navigator
  SOURCES
    src/navigator/costmap_builder.cpp
    src/navigator/planner.cpp
    src/navigator/path_follower.cpp
    src/navigator/navigation.cpp
    src/navigator/parking.cpp
    src/navigator/navigator_options.cpp
  LIBS coop_common opencv_core opencv_imgproc Eigen3::Eigen)

# The node hosts the exploration loop: it needs the strategies module (built before this one).
if(TARGET coop_strategies)
  coop_add_node(navigator FACTORY CreateNavigatorNode
    SOURCES src/navigator/navigator_node.cpp src/navigator/conversions.cpp
    LIBS coop_navigator coop_strategies)
else()
  message(WARNING "navigator: the strategies module is not built; no navigator node")
endif()

coop_add_unit_test(test_navigator
  SOURCES
    test/unit/navigator/costmap_builder_test.cpp
    test/unit/navigator/planner_test.cpp
    test/unit/navigator/path_follower_test.cpp
    test/unit/navigator/navigation_test.cpp
    test/unit/navigator/parking_test.cpp
    test/unit/navigator/navigator_config_test.cpp
  LIBS coop_navigator yaml-cpp)

coop_add_bench(planner SOURCES test/bench/planner_bench.cpp LIBS coop_navigator)

# rostests with the simulator and the operator (ground truth stands in for the mapper).
if("sim" IN_LIST COOP_MODULES AND "operator" IN_LIST COOP_MODULES AND TARGET navigator)
  # One robot, 10 goals through hospital's doors (lockstep at up to 8 x, 100-170 s of wall time): at
  # rest within goal_tolerance_m + the measured localization error, 8 of 8 runs.
  coop_add_rostest(test/integration/navigator_hospital.test DEPENDENCIES navigator)
  # 5 robots through one door in opposite directions (lockstep, 2-4 min of wall time): all across
  # within 240 s sim without a contact in 5 of 5 runs since refuges keep off the way of the robot
  # with right of way and plans avoid only teammates that do not give way (issue 4's note).
  coop_add_rostest(test/integration/navigator_door.test DEPENDENCIES navigator)
endif()
