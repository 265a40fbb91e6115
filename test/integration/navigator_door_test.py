#!/usr/bin/python3
"""rostest (navigator_door.test) in navigator_door_world.yaml: refused goals (NaN, outside the
map, in the closed room) are aborted with a reason within a bounded time; then 5 robots sent
through the one door in opposite directions all arrive, without a collision."""

import math
import os
import sys
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import navigator_test_lib as lib  # noqa: E402

# Starts (world YAML): left (2, 2), (2, 4), (2, 6); right (12, 3), (12, 5). Each goes across.
GOALS = [(11.0, 2.0), (11.0, 4.0), (11.0, 6.0), (3.0, 3.0), (3.0, 5.0)]
REFUSAL_TIMEOUT_S = 10.0   # sim time
CROSSING_TIMEOUT_S = 240.0  # sim time for all five (they cross one by one: 100-160 s)


class DoorWorld(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.robots = [lib.RobotWatch(i) for i in range(5)]
        for i, robot in enumerate(cls.robots):
            assert robot.wait_ready(), "robot %d: no pose or no move_base server" % i

    def test_1_bad_and_unreachable_goals_are_aborted_with_a_reason(self):
        robot = self.robots[0]
        cases = [((float("nan"), 2.0), "not finite"), ((40.0, 2.0), "outside the map"),
                 ((7.0, 9.3), "unreachable")]
        for (x, y), expected in cases:
            start = rospy.get_time()
            robot.send(x, y)
            state, text = robot.wait(REFUSAL_TIMEOUT_S)
            rospy.loginfo("goal (%s, %s): state %d '%s' after %.2f s", x, y, state, text,
                          rospy.get_time() - start)
            self.assertEqual(state, GoalStatus.ABORTED, "(%s, %s): '%s'" % (x, y, text))
            self.assertIn(expected, text)
        self.assertEqual(robot.collisions, 0)

    def test_2_five_robots_cross_the_door_in_opposite_directions(self):
        for robot, (x, y) in zip(self.robots, GOALS):
            robot.send(x, y)
        end = rospy.get_time() + CROSSING_TIMEOUT_S
        for i, (robot, (x, y)) in enumerate(zip(self.robots, GOALS)):
            state, text = robot.wait(max(1.0, end - rospy.get_time()))
            rospy.loginfo("robot %d: state %d '%s' at %s, %d collisions", i, state, text, robot.pose,
                          robot.collisions)
            self.assertEqual(state, GoalStatus.SUCCEEDED, "robot %d: state %d '%s'" % (i, state, text))
            # goal_tolerance_m (0.3) of the navigator's own pose, + 0.1 m: the ground truth read
            # here is a step apart from it, and the robot brakes after the goal (0.3503 m seen).
            self.assertLess(math.hypot(robot.pose[0] - x, robot.pose[1] - y), 0.4)
        for i, robot in enumerate(self.robots):
            self.assertEqual(robot.collisions, 0, "robot %d collided" % i)


if __name__ == "__main__":
    rospy.init_node("navigator_door_test")
    rostest.rosrun("coop_explore", "navigator_door", DoorWorld)
