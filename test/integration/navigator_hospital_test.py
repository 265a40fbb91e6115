#!/usr/bin/python3
"""rostest (navigator_hospital.test): one simulated robot in `hospital` reaches 10 goals across
the map through doors via the move_base action, with 0 collisions, each driven path (ground
truth) within 1.25 x the shortest path on the ground-truth map, and comes to rest within the
navigator's goal_tolerance_m of each goal on ground truth, plus the localization error.

The localization error is the distance between the pose the navigator controls with (its
move_base feedback, at the time of its control cycle) and the ground truth at that time; it is
checked too, on each final approach, against LOCALIZATION_ERROR_M."""

import bisect
import math
import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseActionFeedback
from nav_msgs.msg import Odometry

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import navigator_test_lib as lib  # noqa: E402

# Rooms of hospital (world YAML: 40 x 18 m): bottom row y ~2, middle rows y ~7.8 / 10.4, top row
# y ~15.8; every leg crosses at least one door and a corridor. (x, y, yaw or None)
GOALS = [(7.23, 2.23, None), (14.63, 15.83, math.pi / 2), (18.62, 7.78, None), (27.93, 10.38, 0.0),
         (33.17, 2.02, None), (37.02, 15.83, -math.pi / 2), (23.62, 7.78, None), (11.08, 10.38, math.pi),
         (2.98, 2.12, None), (19.43, 15.83, None)]
INSCRIBED_RADIUS_M = 0.2525  # half the Pioneer 3-AT width: the robot centre's clearance
GOAL_TIMEOUT_S = 240.0       # sim time per goal
# The navigator's pose vs ground truth at its control cycles, on each final approach (the robot
# stops within goal_tolerance_m of the goal on its own pose, so on ground truth within that plus
# this error). Two parts, measured: at the pose's own stamp <= 0.011 m (the fake mapper's
# correction carried forward by the odometry), and the pose's age at the control cycle times the
# approach speed: the navigator takes the latest tf it has, and on a loaded machine its tf thread
# gets it late (up to 0.9 s of sim time at 8 x real time, load 12 on 2 cores): at most 0.04 m at
# load 4, 0.09 m at load 12, 0.14 m at load 20 (two other rostest suites running), 0.207 m in
# a clean-clone CI run in a chroot beside other work (the lead's, session 6). A bound on the
# harness, not on the navigator: the arrival check above uses the error measured on each goal.
LOCALIZATION_ERROR_M = 0.3
# The robot is at rest when its ground truth moves less than this over REST_WINDOW_S.
REST_MOTION_M = 0.002
REST_WINDOW_S = 0.5
# Final approach: the slowdown ramp (follower slowdown_distance_m 1.0 beyond the tolerance).
APPROACH_M = 1.3
REST_TIMEOUT_S = 5.0         # sim time: braking from 0.75 m/s at 0.3 m/s^2 takes 2.5 s


class TruthHistory:
    """The robot's ground-truth positions by stamp, interpolated."""

    def __init__(self, robot_id):
        self.lock = threading.Lock()
        self.stamps, self.positions = [], []
        rospy.Subscriber("/robot_%d/base_pose_ground_truth" % robot_id, Odometry, self._on_pose,
                         queue_size=100)

    def _on_pose(self, msg):
        with self.lock:
            t = msg.header.stamp.to_sec()
            if self.stamps and t <= self.stamps[-1]:
                return
            self.stamps.append(t)
            self.positions.append((msg.pose.pose.position.x, msg.pose.pose.position.y))

    def at(self, t):
        """The position at sim time t; None outside the recorded span."""
        with self.lock:
            i = bisect.bisect_left(self.stamps, t)
            if i >= len(self.stamps) or (i == 0 and self.stamps[0] != t):
                return None
            if self.stamps[i] == t:
                return self.positions[i]
            t0, t1 = self.stamps[i - 1], self.stamps[i]
            a = (t - t0) / (t1 - t0)
            (x0, y0), (x1, y1) = self.positions[i - 1], self.positions[i]
            return (x0 + a * (x1 - x0), y0 + a * (y1 - y0))

    def latest_stamp(self):
        with self.lock:
            return self.stamps[-1] if self.stamps else None

    def wait_at_rest(self, timeout_s):
        """The position once the robot is at rest, None if it still moves after timeout_s."""
        end = rospy.Time.now().to_sec() + timeout_s
        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < end:
            rospy.sleep(0.1)
            t = self.latest_stamp()
            now, before = self.at(t), self.at(t - REST_WINDOW_S)
            if before is not None and math.hypot(now[0] - before[0], now[1] - before[1]) < REST_MOTION_M:
                return now
        return None


class LocalizationWatch:
    """The largest distance between the navigator's pose (move_base feedback, published in its
    control cycle, stamped then) and the ground truth at that time: over the whole run, and on
    the final approaches (within APPROACH_M of the goal), where it decides where the robot stops."""

    def __init__(self, robot_id, truth):
        self.truth = truth
        self.pending = []
        self.lock = threading.Lock()
        self.worst_m = 0.0
        self.worst_approach_m = 0.0
        self.samples = 0
        self.approach_samples = 0
        # Parts of it: the pose's age at the control cycle, and its error at its own stamp.
        self.worst_age_s = 0.0
        self.worst_at_stamp_m = 0.0
        rospy.Subscriber("/robot_%d/move_base/feedback" % robot_id, MoveBaseActionFeedback,
                         self._on_feedback, queue_size=50)

    def _on_feedback(self, msg):
        p = msg.feedback.base_position.pose.position
        with self.lock:
            self.pending.append((msg.header.stamp.to_sec(), p.x, p.y,
                                 msg.feedback.base_position.header.stamp.to_sec()))

    def update(self, goal):
        """Compares the feedback received so far (on the way to `goal`, x y) with the ground truth
        (once it covers it); returns the largest error of these on the final approach."""
        with self.lock:
            pending, self.pending = self.pending, []
        keep = []
        worst_here_m = 0.0
        for t, x, y, pose_t in pending:
            truth = self.truth.at(t)
            if truth is None:
                keep.append((t, x, y, pose_t))
                continue
            error_m = math.hypot(x - truth[0], y - truth[1])
            self.worst_age_s = max(self.worst_age_s, t - pose_t)
            at_pose = self.truth.at(pose_t)
            if at_pose is not None:
                self.worst_at_stamp_m = max(self.worst_at_stamp_m, math.hypot(x - at_pose[0], y - at_pose[1]))
            self.samples += 1
            self.worst_m = max(self.worst_m, error_m)
            if math.hypot(x - goal[0], y - goal[1]) <= APPROACH_M:
                self.approach_samples += 1
                self.worst_approach_m = max(self.worst_approach_m, error_m)
                worst_here_m = max(worst_here_m, error_m)
        with self.lock:
            self.pending = keep + self.pending
        return worst_here_m


class HospitalGoals(unittest.TestCase):
    def test_ten_goals_through_doors(self):
        truth_map = lib.wait_ground_truth(INSCRIBED_RADIUS_M)
        history = TruthHistory(0)
        localization = LocalizationWatch(0, history)
        robot = lib.RobotWatch(0)
        self.assertTrue(robot.wait_ready(), "no ground truth pose or no move_base server")
        tolerance_m = rospy.get_param("/robot_0/navigator/goal_tolerance_m")
        for x, y, _ in GOALS:
            self.assertTrue(truth_map.is_passable(x, y), "goal (%.2f, %.2f) not passable" % (x, y))
        wall_start = time.time()
        for i, (x, y, yaw) in enumerate(GOALS):
            start = robot.pose
            optimal = truth_map.shortest(start, (x, y))
            self.assertTrue(math.isfinite(optimal), "goal %d unreachable on the ground truth" % i)
            robot.reset_travel()
            robot.send(x, y, yaw)
            state, text = robot.wait(GOAL_TIMEOUT_S)
            self.assertEqual(state, GoalStatus.SUCCEEDED, "goal %d: state %d '%s'" % (i, state, text))
            rest = history.wait_at_rest(REST_TIMEOUT_S)
            self.assertIsNotNone(rest, "goal %d: the robot does not come to rest" % i)
            travelled = robot.travelled_m
            error_m = math.hypot(rest[0] - x, rest[1] - y)
            localization_m = localization.update((x, y))
            rospy.loginfo("goal %d (%.2f, %.2f): %s '%s', travelled %.2f m, optimal %.2f m (ratio %.3f), "
                          "at rest %.3f m from the goal, localization error on the final approach <= %.3f m "
                          "(<= %.3f m in all so far)", i, x, y, state, text, travelled, optimal,
                          travelled / max(optimal, 1e-6), error_m, localization_m, localization.worst_m)
            self.assertLessEqual(localization_m, LOCALIZATION_ERROR_M,
                                 "goal %d: localization error %.3f m on the final approach" % (i, localization_m))
            # The navigator stops within goal_tolerance_m on its own pose: on ground truth, within
            # that plus the error of its pose on the way in.
            self.assertLessEqual(error_m, tolerance_m + localization_m,
                                 "goal %d: at rest %.3f m from the goal on ground truth (tolerance %.2f m, "
                                 "localization error %.3f m)" % (i, error_m, tolerance_m, localization_m))
            self.assertLessEqual(travelled, 1.25 * optimal, "goal %d: path %.2f m > 1.25 x %.2f m" %
                                 (i, travelled, optimal))
        rospy.loginfo("10 goals in %.1f s wall; localization error <= %.3f m on final approaches (%d poses), "
                      "<= %.3f m in all (poses up to %.2f s old at the control cycle, <= %.3f m off at their stamp)",
                      time.time() - wall_start, localization.worst_approach_m, localization.approach_samples,
                      localization.worst_m, localization.worst_age_s, localization.worst_at_stamp_m)
        self.assertGreater(localization.approach_samples, 10 * len(GOALS))
        self.assertEqual(robot.collisions, 0)


if __name__ == "__main__":
    rospy.init_node("navigator_hospital_test")
    rostest.rosrun("coop_explore", "navigator_hospital", HospitalGoals)
