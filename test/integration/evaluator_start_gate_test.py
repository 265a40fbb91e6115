#!/usr/bin/python3
"""A node that never starts ends the run at the start gate, with the missing topic as the reason
(instead of the team idling until the time limit)."""

import json
import time
import unittest

import rospy
import rostest
from std_msgs.msg import String
from coop_explore.msg import RobotState


class EvaluatorStartGateTest(unittest.TestCase):
    def test_a_missing_node_ends_the_run_at_the_gate(self):
        # robot_0's navigator is up; robot_1's never starts.
        pub = rospy.Publisher("/robot_0/state", RobotState, queue_size=1, latch=True)
        pub.publish(RobotState(robot_id=0))
        results = []
        rospy.Subscriber("/eval/result", String, lambda m: results.append(json.loads(m.data)))
        start = time.time()
        while not results and time.time() - start < 40.0 and not rospy.is_shutdown():
            time.sleep(0.1)
        self.assertTrue(results, "no result within 40 s wall (the gate waits 4 s)")
        result = results[0]
        self.assertEqual(result["outcome"], "incomplete")
        self.assertIn("/robot_1/state", result["reason"])
        self.assertNotIn("/robot_0/state", result["reason"])
        self.assertIn("missing", result["start_gate"])
        with open(rospy.get_param("~output")) as f:
            self.assertEqual(json.load(f)["outcome"], "incomplete")


if __name__ == "__main__":
    rospy.init_node("evaluator_start_gate_test")
    rostest.rosrun("coop_explore", "evaluator_start_gate", EvaluatorStartGateTest)
