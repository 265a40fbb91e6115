#!/usr/bin/python3
"""Plays simulator, mappers and navigators for the evaluator on a hand-made map state.

Ground truth: two rooms of 10 x 10 free cells (0.1 m) joined by a 6-cell door: 206 reachable
cells for a 0.15 m radius. Robot 0's map (same grid) knows columns 0..11: the left room and the
door, 106 cells. Robot 1's map (0.05 m cells from x = 1.2 m) knows x in [1.2, 1.7): right-room
columns 12..16, 50 cells. Union: 156 / 206. Both navigators explore from t = 1 s and report
FINISHED at t = 5 s: exploration time 4 s.
"""

import json
import os
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool, String
from coop_explore.msg import MapperStatus, RobotState

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "test", "python"))
import helpers  # noqa: E402


def grid_msg(data, resolution, ox, oy):
    m = OccupancyGrid()
    m.header.frame_id = "map"
    m.info.resolution = resolution
    m.info.height, m.info.width = data.shape
    m.info.origin.position.x = ox
    m.info.origin.position.y = oy
    m.info.origin.orientation.w = 1.0
    m.data = data.astype(np.int8).ravel().tolist()
    return m


class EvaluatorCoverageTest(unittest.TestCase):
    def test_hand_made_state(self):
        rospy.init_node("evaluator_coverage_test")
        out = rospy.get_param("~output")
        result = []
        rospy.Subscriber("/eval/result", String, lambda m: result.append(json.loads(m.data)))
        clock = rospy.Publisher("/clock", Clock, queue_size=1)
        sim_map = rospy.Publisher("/sim/map", OccupancyGrid, queue_size=1, latch=True)
        starts = rospy.Publisher("/sim/start_poses", String, queue_size=1, latch=True)
        maps = [rospy.Publisher("/robot_%d/map" % r, OccupancyGrid, queue_size=1, latch=True)
                for r in range(2)]
        states = [rospy.Publisher("/robot_%d/state" % r, RobotState, queue_size=5)
                  for r in range(2)]
        collision = rospy.Publisher("/robot_1/collision", Bool, queue_size=5)
        status = rospy.Publisher("/robot_0/mapper_status", MapperStatus, queue_size=1, latch=True)

        wait_until = time.time() + 20      # the evaluator must hear every message we send
        for pub in [clock, sim_map, starts, collision, status] + maps + states:
            while pub.get_num_connections() < 1 and time.time() < wait_until:
                time.sleep(0.05)
            self.assertGreater(pub.get_num_connections(), 0, pub.name + " has no subscriber")

        gt = helpers.two_rooms(door_cells=6)
        m0 = np.full(gt.data.shape, -1, dtype=np.int8)
        m0[:, :12] = gt.data[:, :12]
        m1 = np.zeros((64, 10), dtype=np.int8)      # all free: x in [1.2, 1.7), y in [-1, 2.2)
        sim_map.publish(grid_msg(gt.data, 0.1, 0.0, 0.0))
        starts.publish(String("0.5 0.6 0; 0.8 0.6 0"))
        bad = grid_msg(m0, 0.1, 0.0, 0.0)
        bad.data = bad.data[:-3]                    # corrupt: must be dropped, not crash
        maps[1].publish(bad)

        def state(r, s, t):
            msg = RobotState(robot_id=r, status=s)
            msg.header.stamp = rospy.Time.from_sec(t)
            msg.header.frame_id = "map"
            states[r].publish(msg)

        t = 0.0
        deadline = time.time() + 40
        phase = 0
        while not result and time.time() < deadline and not rospy.is_shutdown():
            t += 0.05
            clock.publish(Clock(clock=rospy.Time.from_sec(t)))
            if phase == 0 and t >= 1.0:
                for r in range(2):
                    state(r, RobotState.EXPLORING, 1.0)
                maps[0].publish(grid_msg(m0, 0.1, 0.0, 0.0))
                maps[1].publish(grid_msg(m1, 0.05, 1.2, -1.0))
                collision.publish(Bool(True))
                status.publish(MapperStatus(robot_id=0, keyframes_per_robot=[12, 3],
                                            total_keyframes=15))
                phase = 1
            elif phase == 1 and t >= 5.0:
                for r in range(2):
                    state(r, RobotState.FINISHED, 5.0)
                phase = 2
            time.sleep(0.01)

        self.assertTrue(result, "no /eval/result within 40 s")
        r = result[0]
        self.assertEqual(r["outcome"], "finished")
        self.assertAlmostEqual(r["exploration_time_s"], 4.0, places=6)
        self.assertAlmostEqual(r["reachable_area_m2"], 206 * 0.01, places=6)
        self.assertAlmostEqual(r["coverage_at_end"], 156 / 206, places=6)
        self.assertAlmostEqual(r["coverage_per_robot_at_end"][0], 106 / 206, places=6)
        self.assertAlmostEqual(r["coverage_per_robot_at_end"][1], 50 / 206, places=6)
        self.assertEqual(r["collisions"], [0, 1])
        # When and where: published at 1 s of sim time, stamped with the evaluator's clock (a
        # tick or so behind the clock this test publishes: 0.95 s in a CI run) before the end at
        # 5 s; the place is unknown, as no ground truth was published.
        self.assertEqual(len(r["collision_events"]), 1)
        event = r["collision_events"][0]
        self.assertEqual((event["robot"], event["x"], event["y"]), (1, None, None))
        self.assertGreater(event["t_s"], 0.5)
        self.assertLess(event["t_s"], 5.0)
        # Robot 1 calls its 60 cells free, 10 of them are the top and bottom walls.
        self.assertEqual(r["map_accuracy_per_robot"][1]["false_free"], 10)
        self.assertAlmostEqual(r["map_accuracy_per_robot"][1]["accuracy"], 50 / 60)
        self.assertEqual(r["map_accuracy_per_robot"][0]["accuracy"], 1.0)
        self.assertEqual(r["pose_graph_size"], 12)
        self.assertEqual(r["run"]["world"], "two_rooms")
        self.assertIn("evaluator", r["parameters"])
        self.assertTrue(r["git_revision"])
        # Nothing was known before t = 1 s, 156/206 after: no threshold reached.
        self.assertIsNone(r["time_to_coverage_s"]["0.90"])
        for _ in range(50):
            if os.path.exists(out):
                break
            time.sleep(0.1)
        with open(out) as f:
            on_disk = json.load(f)
        self.assertEqual(on_disk["coverage_at_end"], r["coverage_at_end"])
        self.assertTrue(os.path.exists(out[:-5] + ".map.npz"))


if __name__ == "__main__":
    rostest.rosrun("coop_explore", "evaluator_coverage", EvaluatorCoverageTest)
