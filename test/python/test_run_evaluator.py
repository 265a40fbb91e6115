"""RunEvaluator: one run's bookkeeping (times, thresholds, waiting, distance, outcome)."""

import unittest

import numpy as np

import sys  # noqa: E402
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))  # nosetests -P adds no path
import helpers
from coop_eval import grids, metrics
from coop_eval.metrics import EXPLORING, FINISHED, FAILED, WAITING


def known_columns(gt, last_col):
    """A robot map equal to the ground truth in columns 0..last_col, unknown elsewhere."""
    m = helpers.unknown_like(gt)
    m.data[:, :last_col + 1] = gt.data[:, :last_col + 1]
    return m


class RunEvaluatorTest(unittest.TestCase):
    def setUp(self):
        self.gt = helpers.room(20, 10)      # 18 x 8 interior cells, 144 reachable
        self.options = metrics.EvaluatorOptions(robots=2, robot_radius_m=0.15,
                                                sample_period_s=1.0, time_limit_s=100.0)
        self.ev = metrics.RunEvaluator(self.options)
        self.ev.set_ground_truth(self.gt, [(0.5, 0.5, 0.0), (1.5, 0.5, 0.0), (9.0, 9.0, 0.0)])

    def test_exploration_time_and_thresholds(self):
        ev = self.ev
        ev.on_state(0, EXPLORING, 10.0)
        ev.on_state(1, EXPLORING, 10.0)
        # t = 11: robot 0 knows interior columns 1..9 (9 of 18), robot 1 nothing.
        ev.on_map(0, known_columns(self.gt, 9), 11.0)
        self.assertAlmostEqual(ev.sample(11.0), 0.5)
        # t = 12: robot 1 knows columns 10..18 (interior 10..18: 9 of 18): union 100 %.
        m1 = helpers.unknown_like(self.gt)
        m1.data[:, 10:] = self.gt.data[:, 10:]
        ev.on_map(1, m1, 12.0)
        self.assertAlmostEqual(ev.sample(12.0), 1.0)
        self.assertFalse(ev.check_end(12.0))
        ev.on_state(0, FINISHED, 13.0)
        self.assertFalse(ev.check_end(13.0))
        ev.on_state(1, FINISHED, 14.5)
        self.assertTrue(ev.check_end(14.5))
        r = ev.result()
        self.assertEqual(r["outcome"], "finished")
        self.assertAlmostEqual(r["start_time_s"], 10.0)
        self.assertAlmostEqual(r["exploration_time_s"], 4.5)
        self.assertEqual(r["time_to_coverage_s"], {"0.90": 2.0, "0.95": 2.0, "0.99": 2.0})
        self.assertAlmostEqual(r["coverage_at_end"], 1.0)
        self.assertEqual(r["coverage_per_robot_at_end"], [0.5, 0.5])
        self.assertAlmostEqual(r["reachable_area_m2"], 1.44)
        self.assertEqual(r["samples"]["t_s"], [1.0, 2.0])
        self.assertEqual(r["map_accuracy"]["accuracy"], 1.0)

    def test_waiting_time_distance_collisions(self):
        ev = self.ev
        ev.on_state(0, EXPLORING, 0.0)
        ev.on_state(0, WAITING, 2.0)
        ev.on_state(0, WAITING, 3.0)       # repeated state: still waiting since 2.0
        ev.on_state(0, EXPLORING, 5.5)
        ev.on_state(1, EXPLORING, 0.0)
        for i, (x, y) in enumerate([(0.5, 0.5), (0.8, 0.9), (0.8, 1.9)]):
            ev.on_pose(0, x, y, float(i))
        ev.on_collision(1, 3.5)            # no pose of robot 1 yet: place unknown
        ev.on_pose(1, 2.25, 1.5, 4.0)
        ev.on_collision(1, 4.25)
        ev.on_state(0, FINISHED, 8.0)
        ev.on_state(1, FINISHED, 8.0)
        self.assertTrue(ev.check_end(8.0))
        r = ev.result()
        self.assertEqual(r["waiting_time_s"], [3.5, 0.0])
        self.assertEqual(r["time_in_status_s"][0], {"EXPLORING": 4.5, "WAITING": 3.5})
        self.assertAlmostEqual(r["distance_m"][0], 0.5 + 1.0)
        self.assertEqual(r["collisions"], [0, 2])
        self.assertEqual(r["collision_events"],
                         [{"robot": 1, "t_s": 3.5, "x": None, "y": None},
                          {"robot": 1, "t_s": 4.25, "x": 2.25, "y": 1.5}])

    def test_failed_navigator_ends_run_as_failed(self):
        ev = self.ev
        ev.on_state(0, FINISHED, 5.0)
        ev.on_state(1, FAILED, 6.0)
        self.assertTrue(ev.check_end(6.0))
        r = ev.result()
        self.assertEqual(r["outcome"], "failed")
        self.assertIsNone(r["exploration_time_s"])

    def test_time_limit_is_a_timeout(self):
        ev = self.ev
        ev.on_state(0, EXPLORING, 10.0)
        ev.on_state(1, EXPLORING, 10.0)
        self.assertFalse(ev.check_end(110.0))
        self.assertTrue(ev.check_end(110.5))
        r = ev.result()
        self.assertEqual(r["outcome"], "timeout")
        self.assertIsNone(r["exploration_time_s"])
        self.assertAlmostEqual(r["duration_s"], 100.5)

    def test_pose_graph_size_sums_own_keyframes(self):
        ev = self.ev
        ev.on_mapper_status(0, total_keyframes=30, keyframes_per_robot=[20, 10])
        ev.on_mapper_status(1, total_keyframes=28, keyframes_per_robot=[18, 11])
        self.assertEqual(ev.pose_graph_size(), 20 + 11)

    def test_bad_input_is_rejected(self):
        with self.assertRaises(ValueError):
            self.ev.on_state(2, EXPLORING, 0.0)
        with self.assertRaises(ValueError):
            self.ev.on_state(0, 17, 0.0)
        with self.assertRaises(ValueError):
            self.ev.on_map(0, grids.Grid(np.zeros((0, 0), dtype=np.int8), 0.1), 0.0)
        with self.assertRaises(ValueError):
            self.ev.on_pose(0, float("nan"), 0.0, 0.0)
        with self.assertRaises(ValueError):
            metrics.RunEvaluator(metrics.EvaluatorOptions(robots=0))


class StartsTest(unittest.TestCase):
    def test_parse(self):
        self.assertEqual(grids.parse_starts("1 2 0.5; -1 0 3.1;"), [(1, 2, 0.5), (-1, 0, 3.1)])
        for bad in ("1 2", "1 2 x", "1 2 nan"):
            with self.assertRaises(ValueError):
                grids.parse_starts(bad)


if __name__ == "__main__":
    unittest.main()
