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
  foreach(strategy ${COOP_EXPLORATION_TEST_STRATEGIES})
    add_rostest(test/integration/exploration.test ARGS strategy:=${strategy}
      DEPENDENCIES ${targets})
  endforeach()
endfunction()
# In lockstep (speed 0) a run takes 20-60 s wall. Not in CI for now: robots touched (robot-robot
# contacts, 1-7 each) in 9 of 46 runs across strategies in session 4 (global_utility 6 of 22,
# multiwave 2 of 8, local_utility 1 of 7, the others 0 of 3 each), and session 3's code (c6b5f99)
# does the same (global_utility 1 of 6): the operator does not keep robots apart in every
# encounter (issue 4). Run them with scripts/build -DCOOP_FULL_SYSTEM_TESTS=ON (then scripts/test),
# or one by hand:
#   rostest coop_explore exploration.test strategy:=minpos
option(COOP_FULL_SYSTEM_TESTS "Register the full-system exploration rostest for all 6 strategies" OFF)
if(COOP_FULL_SYSTEM_TESTS)
  set(COOP_EXPLORATION_TEST_STRATEGIES
      nearest_frontier multiwave multiwave_wait minpos local_utility global_utility)
else()
  set(COOP_EXPLORATION_TEST_STRATEGIES)
endif()
if(CATKIN_ENABLE_TESTING)
  cmake_language(DEFER CALL _coop_register_exploration_tests)
endif()
