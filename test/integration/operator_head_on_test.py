#!/usr/bin/python3
"""rostest of the operator in the simulator: two robots 5 m apart on one line, facing each other,
both commanded straight ahead (avoid mode) through `cmd` for 20 s of simulated time in lockstep
(the first encounter).
They must avoid each other or stop: no collision, and both drove."""

import math
import unittest

import rospy
import rostest

from coop_explore.msg import Command
from operator_test_lib import Robots, run_for_sim, wait_for


class OperatorHeadOnTest(unittest.TestCase):
    def test_head_on_without_collision(self):
        robots = Robots(2)
        self.assertTrue(wait_for(lambda: robots.pose(0) and robots.pose(1), 60.0), "no ground truth")
        self.assertTrue(wait_for(lambda: robots.stuck[0] and robots.stuck[1], 30.0),
                        "the operators did not start (no latched `stuck`)")
        for i in range(2):
            robots.command(i, 1.0, 0.0, Command.MODE_AVOID)
        closest = [float("inf")]

        def check():
            a, b = robots.pose(0), robots.pose(1)
            closest[0] = min(closest[0], math.hypot(a[0] - b[0], a[1] - b[1]))

        self.assertTrue(run_for_sim(20.0, 120.0, check), "simulated time did not advance")
        rospy.loginfo("head-on: closest centres %.2f m, collisions %d / %d, paths %.1f / %.1f m",
                      closest[0], robots.collisions[0], robots.collisions[1], robots.path[0],
                      robots.path[1])
        for contact in robots.contacts:
            rospy.loginfo("contact at %.2f s of robot %d, poses %s", *contact)
        self.assertEqual(robots.collisions[0], 0)
        self.assertEqual(robots.collisions[1], 0)
        self.assertGreater(closest[0], 0.505, "the footprints overlapped")
        self.assertGreater(robots.path[0], 1.0)
        self.assertGreater(robots.path[1], 1.0)


if __name__ == "__main__":
    rospy.init_node("operator_head_on_test")
    rostest.rosrun("coop_explore", "operator_head_on", OperatorHeadOnTest)
