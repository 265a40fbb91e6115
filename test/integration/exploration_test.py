#!/usr/bin/python3
"""Issue 5 end to end: with one strategy, every navigator of the team reports FINISHED, each
robot's map knows >= min_coverage of the reachable free area (the evaluator's ground-truth
measure), no robot collided, and all of it within time_limit_s of sim time."""

import json
import os
import threading
import time
import unittest

import rospy
import rostest
from std_msgs.msg import Bool, String
from coop_explore.msg import RobotState

STATUS = {RobotState.IDLE: "IDLE", RobotState.NAVIGATING: "NAVIGATING",
          RobotState.EXPLORING: "EXPLORING", RobotState.WAITING: "WAITING",
          RobotState.FINISHED: "FINISHED", RobotState.FAILED: "FAILED"}


class ExplorationTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("exploration_test")
        cls.n = int(rospy.get_param("~robots"))
        cls.strategy = rospy.get_param("~strategy")
        cls.time_limit_s = float(rospy.get_param("~time_limit_s"))
        cls.min_coverage = float(rospy.get_param("~min_coverage"))
        cls.lock = threading.Lock()
        cls.states = [None] * cls.n
        cls.seen = [set() for _ in range(cls.n)]
        cls.collisions = [0] * cls.n
        cls.result = None
        cls.subs = []
        for r in range(cls.n):
            cls.subs.append(rospy.Subscriber("/robot_%d/state" % r, RobotState,
                                             cls.on_state, callback_args=r))
            cls.subs.append(rospy.Subscriber("/robot_%d/collision" % r, Bool,
                                             cls.on_collision, callback_args=r))
        cls.subs.append(rospy.Subscriber("/eval/result", String, cls.on_result))
        # Wall-clock budget below the .test time-limit; the evaluator enforces the sim-time one.
        deadline = time.time() + float(rospy.get_param("~wall_budget_s", 150.0))
        while time.time() < deadline and not rospy.is_shutdown():
            with cls.lock:
                done = cls.result is not None and all(
                    s is not None and s.status == RobotState.FINISHED for s in cls.states)
                failed = any(s is not None and s.status == RobotState.FAILED for s in cls.states)
            if done or failed or (cls.result is not None and cls.result.get("outcome") != "finished"):
                break
            time.sleep(0.5)
        cls.save()

    @classmethod
    def save(cls):
        """Keeps the evaluator's result (trajectories, states, coverage over time) and the last
        states for diagnosis: $ROS_HOME/exploration_<strategy>.json."""
        path = os.path.join(os.environ.get("ROS_HOME", os.path.expanduser("~/.ros")),
                            "exploration_%s.json" % cls.strategy)
        with cls.lock:
            states = [None if s is None else {
                "status": STATUS.get(s.status, s.status), "reason": s.reason,
                "pose": [s.pose.x, s.pose.y, s.pose.theta], "has_target": s.has_target,
                "target": [s.target.x, s.target.y]} for s in cls.states]
            data = {"strategy": cls.strategy, "states": states, "collisions": cls.collisions,
                    "result": cls.result}
        try:
            with open(path, "w") as f:
                json.dump(data, f)
            rospy.loginfo("exploration test: wrote %s", path)
        except OSError as e:
            rospy.logwarn("exploration test: cannot write %s: %s", path, e)

    @classmethod
    def on_state(cls, msg, robot):
        with cls.lock:
            cls.states[robot] = msg
            cls.seen[robot].add(msg.status)

    @classmethod
    def on_collision(cls, msg, robot):
        if msg.data:
            with cls.lock:
                cls.collisions[robot] += 1

    @classmethod
    def on_result(cls, msg):
        with cls.lock:
            cls.result = json.loads(msg.data)

    def describe(self):
        states = ["none" if s is None else "%s %s" % (STATUS.get(s.status, s.status), s.reason)
                  for s in self.states]
        res = self.result or {}
        return ("strategy %s: states %s, collisions %s, outcome %s (%s), coverage %s, start gate %s, "
                "sim duration %s s, wall %s s" % (
                    self.strategy, states, self.collisions, res.get("outcome"), res.get("reason"),
                    res.get("coverage_per_robot_at_end"), res.get("start_gate"),
                    res.get("duration_s"), res.get("wall_time_s")))

    def test_1_every_navigator_finishes(self):
        for r, s in enumerate(self.states):
            self.assertIsNotNone(s, "no state from robot_%d; %s" % (r, self.describe()))
            self.assertEqual(s.status, RobotState.FINISHED, self.describe())
            self.assertIn(RobotState.EXPLORING, self.seen[r], "robot_%d never explored" % r)

    def test_2_each_map_covers_the_reachable_area(self):
        self.assertIsNotNone(self.result, "no /eval/result; " + self.describe())
        self.assertEqual(self.result["outcome"], "finished", self.describe())
        per_robot = self.result["coverage_per_robot_at_end"]
        self.assertEqual(len(per_robot), self.n)
        for r, c in enumerate(per_robot):
            self.assertIsNotNone(c, "robot_%d has no map; %s" % (r, self.describe()))
            self.assertGreaterEqual(c, self.min_coverage, "robot_%d; %s" % (r, self.describe()))

    def test_3_no_collision_within_the_time_bound(self):
        self.assertEqual(sum(self.collisions), 0, "collisions %s; %s" % (self.collisions,
                                                                        self.describe()))
        if self.result is not None:
            self.assertEqual(self.result["collisions_total"], 0, self.describe())
            self.assertIsNotNone(self.result["exploration_time_s"], self.describe())
            self.assertLessEqual(self.result["exploration_time_s"], self.time_limit_s)


if __name__ == "__main__":
    rostest.rosrun("coop_explore", "exploration_test", ExplorationTest)
