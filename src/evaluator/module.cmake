# evaluator: Python only (scripts/evaluator.py node, scripts/experiment runner, scripts/coop_eval
# core); this file registers their tests.
if(CATKIN_ENABLE_TESTING)
  catkin_add_nosetests(test/python TIMEOUT 120)
  catkin_add_nosetests(test/integration/team_rviz_test.py TIMEOUT 120)
endif()
coop_add_rostest(test/integration/evaluator_coverage.test)
coop_add_rostest(test/integration/evaluator_start_gate.test)

# The whole team: only where every node of it is built (COOP_MODULES may be a subset).
set(_coop_team_targets simulator operator mapper navigator gateway team_manager)
set(_coop_team_complete TRUE)
foreach(t ${_coop_team_targets})
  if(NOT TARGET ${t})
    set(_coop_team_complete FALSE)
  endif()
endforeach()
if(CATKIN_ENABLE_TESTING AND _coop_team_complete)
  find_package(rostest REQUIRED)
  add_rostest(test/integration/team_launch.test ARGS robots:=3 DEPENDENCIES ${_coop_team_targets})
  add_rostest(test/integration/team_launch_processes.test DEPENDENCIES ${_coop_team_targets})
endif()
# A short batch end to end (4 runs of 3 robots in a small world, each on its own roscore, about
# 150 s wall here). In CI since robots leave the start in turn (before, robots 0 and 1 of the start
# triangle could lock up and a navigator reported FAILED); -DCOOP_EXPERIMENT_TEST=OFF leaves it out.
option(COOP_EXPERIMENT_TEST "Register the experiment runner's end-to-end test" ON)
if(CATKIN_ENABLE_TESTING AND _coop_team_complete AND COOP_EXPERIMENT_TEST)
  catkin_add_nosetests(test/integration/experiment_test.py TIMEOUT 1500
    DEPENDENCIES ${_coop_team_targets})
endif()
