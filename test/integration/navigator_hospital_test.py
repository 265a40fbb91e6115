#!/usr/bin/python3
"""rostest (navigator_hospital.test): one simulated robot in `hospital` reaches 10 goals across
the map through doors via the move_base action, with 0 collisions, each driven path (ground
truth) within 1.25 x the shortest path on the ground-truth map."""

import math
import os
import sys
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import navigator_test_lib as lib  # noqa: E402

# Rooms of hospital (world YAML: 40 x 18 m): bottom row y ~2, middle rows y ~7.8 / 10.4, top row
# y ~15.8; every leg crosses at least one door and a corridor. (x, y, yaw or None)
GOALS = [(7.23, 2.23, None), (14.63, 15.83, math.pi / 2), (18.62, 7.78, None), (27.93, 10.38, 0.0),
         (33.17, 2.02, None), (37.02, 15.83, -math.pi / 2), (23.62, 7.78, None), (11.08, 10.38, math.pi),
         (2.98, 2.12, None), (19.43, 15.83, None)]
INSCRIBED_RADIUS_M = 0.2525  # half the Pioneer 3-AT width: the robot centre's clearance
GOAL_TIMEOUT_S = 240.0       # sim time per goal
# The navigator's goal_tolerance_m (0.3) holds for its own pose estimate; the fake mapper's
# ground-truth localization reaches it through Python tf with some lag at speed 8 (0.39 m once).
STOP_TOLERANCE_M = 0.45


class HospitalGoals(unittest.TestCase):
    def test_ten_goals_through_doors(self):
        truth = lib.wait_ground_truth(INSCRIBED_RADIUS_M)
        robot = lib.RobotWatch(0)
        self.assertTrue(robot.wait_ready(), "no ground truth pose or no move_base server")
        for x, y, _ in GOALS:
            self.assertTrue(truth.is_passable(x, y), "goal (%.2f, %.2f) not passable" % (x, y))
        for i, (x, y, yaw) in enumerate(GOALS):
            start = robot.pose
            optimal = truth.shortest(start, (x, y))
            self.assertTrue(math.isfinite(optimal), "goal %d unreachable on the ground truth" % i)
            robot.reset_travel()
            robot.send(x, y, yaw)
            state, text = robot.wait(GOAL_TIMEOUT_S)
            travelled = robot.travelled_m
            rospy.loginfo("goal %d (%.2f, %.2f): %s '%s', travelled %.2f m, optimal %.2f m (ratio %.3f)",
                          i, x, y, state, text, travelled, optimal, travelled / max(optimal, 1e-6))
            self.assertEqual(state, GoalStatus.SUCCEEDED, "goal %d: state %d '%s'" % (i, state, text))
            end = robot.pose
            self.assertLess(math.hypot(end[0] - x, end[1] - y), STOP_TOLERANCE_M,
                            "goal %d: stopped too far" % i)
            self.assertLessEqual(travelled, 1.25 * optimal, "goal %d: path %.2f m > 1.25 x %.2f m" %
                                 (i, travelled, optimal))
        rospy.sleep(1.0)
        self.assertEqual(robot.collisions, 0)


if __name__ == "__main__":
    rospy.init_node("navigator_hospital_test")
    rostest.rosrun("coop_explore", "navigator_hospital", HospitalGoals)
