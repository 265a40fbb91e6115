# strategies: frontier search, the paper's six exploration strategies, the exploration loop.
# coop_strategies is ROS-free; coop_strategy_plugins holds the pluginlib exports only.
coop_add_library(coop_strategies
  SOURCES
    src/navigator/strategies/frontier_search.cpp
    src/navigator/strategies/strategy_input.cpp
    src/navigator/strategies/builtin_strategies.cpp
    src/navigator/strategies/exploration_loop.cpp
  LIBS coop_common Eigen3::Eigen)

add_library(coop_strategy_plugins src/navigator/strategies/plugins.cpp)
target_link_libraries(coop_strategy_plugins coop_strategies ${catkin_LIBRARIES})
install(TARGETS coop_strategy_plugins
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

coop_add_unit_test(test_strategies
  SOURCES
    test/unit/navigator/strategies/frontier_search_test.cpp
    test/unit/navigator/strategies/strategies_test.cpp
    test/unit/navigator/strategies/exploration_loop_test.cpp
    test/unit/navigator/strategies/strategy_conformance_test.cpp
    test/unit/navigator/strategies/exploration_config_test.cpp
    test/unit/navigator/strategies/strategy_input_test.cpp
    test/unit/navigator/strategies/early_stop_test.cpp
  LIBS coop_strategies yaml-cpp)

coop_add_bench(strategies SOURCES test/bench/strategies_bench.cpp
  LIBS coop_strategies yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_strategy_plugins test/integration/strategy_plugins.test
    test/integration/strategy_plugins_test.cpp)
  if(TARGET test_strategy_plugins)
    target_link_libraries(test_strategy_plugins coop_strategies ${catkin_LIBRARIES} gtest)
    add_dependencies(test_strategy_plugins coop_strategy_plugins)
  endif()
endif()

# Issue 5 end to end: 3 robots explore a small world with each strategy. Registered at the end of
# the configuration (the node targets come from later modules), only where the whole team builds.
function(_coop_register_exploration_tests)
  set(targets simulator operator mapper navigator gateway coop_strategy_plugins)
  foreach(t ${targets})
    if(NOT TARGET ${t})
      message(STATUS "coop_explore: exploration rostests skipped (no target ${t})")
      return()
    endif()
  endforeach()
  find_package(rostest REQUIRED)
  foreach(strategy ${_coop_exploration_test_strategies})
    add_rostest(test/integration/exploration.test ARGS strategy:=${strategy} single_process:=false
      DEPENDENCIES ${targets})
  endforeach()
endfunction()
# In lockstep (speed 0) a run takes 20-60 s wall here. In CI since session 6: the robots packed at
# the start used to touch (9 of 46 runs in session 4) or lock up; with leaving the start in turn
# (navigator departure_clearance_m) and the operator's team states, 0 contacts in 57 runs across
# the 6 strategies. multiwave_wait finished early in 2 of 14 runs (coverage 0.9865 / 0.9899): the
# corner robot of the start triangle waited in the lock from the start, the frontier behind it
# within robot_body_radius_m of its own body. Since session 7 a robot that would wait or finish
# turns on the spot to face such cells (ExplorationStep::heading_rad): 8 of 8 runs OK, each with
# one look at the ~30 cells behind the corner robot. A clean-clone CI run then finished at 0.9845:
# the look faced the seen edge beside the robot, not the unknown behind it; facing the unknown,
# 8 of 8 runs OK (coverage 0.9917-0.9998). One by hand:
#   rostest coop_explore exploration.test strategy:=multiwave_wait
# Registered with a process per node (single_process:=false, as in sessions 4-7). With the nodes
# as nodelets of one team_manager (the default of sim_team.launch since session 8) global_utility
# jammed in 2 of 15 runs, each time robot 0 stuck again and again near (6.5, 4.6) of the small
# world (its target aborted after recoveries, coverage 0.93-0.95 at the 600 s limit); with a
# process per node 6 of 6 OK. Until that is understood the CI runs the process mode here; the
# nodelet mode is covered by team_launch.test and the experiment runner's end-to-end test.
option(COOP_EXPLORATION_TESTS "Register the full-system exploration rostests" ON)
set(COOP_EXPLORATION_TEST_STRATEGIES "nearest_frontier;multiwave;multiwave_wait;minpos;local_utility;global_utility"
    CACHE STRING "Strategies whose full-system exploration rostest is registered")
set(_coop_exploration_test_strategies ${COOP_EXPLORATION_TEST_STRATEGIES})
if(NOT COOP_EXPLORATION_TESTS)
  set(_coop_exploration_test_strategies)
endif()
if(CATKIN_ENABLE_TESTING)
  cmake_language(DEFER CALL _coop_register_exploration_tests)
endif()
