#!/usr/bin/python3
"""rostest of the operator in the simulator: two robots 5 m apart on one line, facing each other,
both commanded straight ahead (avoid mode) through `cmd` for 20 s of simulated time in lockstep
(the first encounter).
They must avoid each other or stop: no collision, and both drove."""

import time
import unittest

import rospy
import rostest

from coop_explore.msg import Command
from operator_test_lib import Robots, run_for_sim, sim_now, wait_for


class OperatorHeadOnTest(unittest.TestCase):
    def test_head_on_without_collision(self):
        robots = Robots(2)
        self.assertTrue(wait_for(lambda: robots.pose(0) and robots.pose(1), 60.0), "no ground truth")
        self.assertTrue(wait_for(lambda: robots.stuck[0] and robots.stuck[1], 30.0),
                        "the operators did not start (no latched `stuck`)")
        for i in range(2):
            robots.command(i, 1.0, 0.0, Command.MODE_AVOID)
        started = (sim_now(), time.time())
        advanced = run_for_sim(20.0, 120.0)
        closest = robots.closest
        summary = ("closest centres %.2f m, collisions %d / %d, paths %.1f / %.1f m, %.1f s sim in "
                   "%.1f s wall, contacts %s" % (
                       closest, robots.collisions[0], robots.collisions[1], robots.path[0],
                       robots.path[1], sim_now() - started[0], time.time() - started[1],
                       robots.contacts))
        rospy.loginfo("head-on: %s", summary)
        self.assertTrue(advanced, "simulated time did not advance: " + summary)
        self.assertEqual(robots.collisions[0], 0, summary)
        self.assertEqual(robots.collisions[1], 0, summary)
        self.assertGreater(closest, 0.505, "the footprints overlapped: " + summary)
        self.assertGreater(robots.path[0], 1.0, summary)
        self.assertGreater(robots.path[1], 1.0, summary)


if __name__ == "__main__":
    rospy.init_node("operator_head_on_test")
    rostest.rosrun("coop_explore", "operator_head_on", OperatorHeadOnTest)
