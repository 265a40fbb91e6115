"""The evaluator's measures against hand-counted worlds."""

import unittest

import numpy as np

import sys  # noqa: E402
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))  # nosetests -P adds no path
import helpers
from coop_eval import grids, metrics


class ReachableAreaTest(unittest.TestCase):
    def test_closed_room_is_its_interior(self):
        # 20 x 10 cells of 0.1 m with border walls: 18 x 8 free interior cells. With a radius of
        # 1.5 cells the centre reaches columns 2..17 and rows 2..7; the footprint sweeps every
        # interior cell (the corner (1, 1) is sqrt(2) cells from the centre cell (2, 2)).
        g = helpers.room(20, 10)
        r = metrics.reachable_area(g, [(1.0, 0.5, 0.0)], robot_radius_m=0.15)
        self.assertEqual(int(r.centres.sum()), 16 * 6)
        self.assertEqual(int(r.mask.sum()), 18 * 8)
        self.assertAlmostEqual(r.area_m2, 1.44, places=6)
        self.assertEqual(r.unreachable_starts, [])
        self.assertFalse(r.mask[0, :].any())

    def test_narrow_door_is_not_passed(self):
        # A 2-cell door (0.2 m) cannot be passed with a 0.15 m radius: the left room's 100
        # interior cells are reachable, nothing right of the dividing wall is.
        g = helpers.two_rooms(door_cells=2)
        r = metrics.reachable_area(g, [(0.5, 0.6, 0.0)], robot_radius_m=0.15)
        self.assertFalse(r.mask[:, 12:].any(), "right room must be unreachable")
        self.assertEqual(int(r.mask[:, :11].sum()), 100)

    def test_wide_door_joins_the_rooms(self):
        g = helpers.two_rooms(door_cells=6)
        r = metrics.reachable_area(g, [(0.5, 0.6, 0.0)], robot_radius_m=0.15)
        self.assertEqual(int(r.mask.sum()), 100 + 100 + 6)

    def test_start_in_other_room_reaches_it(self):
        g = helpers.two_rooms(door_cells=2)
        r = metrics.reachable_area(g, [(0.5, 0.6, 0.0), (1.7, 0.6, 0.0)], robot_radius_m=0.15)
        self.assertEqual(int(r.mask.sum()), 200)

    def test_start_next_to_wall_seeds_nearby_centres(self):
        g = helpers.room(20, 10)
        # Cell (1, 1): closer than the radius to two walls, but free centres lie within 0.15 m.
        r = metrics.reachable_area(g, [(0.15, 0.15, 0.0)], robot_radius_m=0.15)
        self.assertEqual(int(r.mask.sum()), 144)

    def test_start_outside_or_in_wall_is_reported(self):
        g = helpers.room(20, 10)
        r = metrics.reachable_area(g, [(-5.0, 0.5, 0.0), (1.0, 0.5, 0.0)], robot_radius_m=0.15)
        self.assertEqual(r.unreachable_starts, [0])
        self.assertEqual(int(r.mask.sum()), 144)
        tight = helpers.room(4, 4)   # 2 x 2 interior: no centre is 1.5 cells from every wall
        r = metrics.reachable_area(tight, [(0.2, 0.2, 0.0)], robot_radius_m=0.15)
        self.assertEqual(r.unreachable_starts, [0])
        self.assertEqual(int(r.mask.sum()), 0)


class CoverageTest(unittest.TestCase):
    def test_half_known_room(self):
        g = helpers.room(20, 10)
        r = metrics.reachable_area(g, [(1.0, 0.5, 0.0)], robot_radius_m=0.15)
        m = helpers.unknown_like(g)
        m.data[:, :10] = g.data[:, :10]        # columns 0..9 known: interior columns 1..9
        self.assertAlmostEqual(metrics.coverage(m.data != grids.UNKNOWN, r.mask), 9 / 18)

    def test_map_on_another_grid_is_resampled(self):
        # Ground truth at 0.1 m from (0, 0); the robot's map at 0.05 m from (-0.5, -0.5), knowing
        # x < 0.5 m only: interior columns 1..4 of 18.
        g = helpers.room(20, 10)
        r = metrics.reachable_area(g, [(1.0, 0.5, 0.0)], robot_radius_m=0.15)
        fine = np.full((40, 60), grids.UNKNOWN, dtype=np.int8)
        fine[:, :20] = grids.FREE               # x in [-0.5, 0.5)
        robot_map = grids.Grid(fine, 0.05, -0.5, -0.5)
        values = grids.resample(robot_map, g)
        self.assertAlmostEqual(metrics.coverage(values != grids.UNKNOWN, r.mask), 4 / 18)

    def test_sampler_reads_each_maps_own_values_with_geometries_kept(self):
        # Points on a 0.1 m lattice, sampled from maps that arrive again and again with the same
        # geometry (new values), with other origins and sizes, and more geometries than are
        # kept: every sample equals a per-point lookup of that map.
        rng = np.random.RandomState(3)
        xs = rng.uniform(-1.0, 3.0, 500)
        ys = rng.uniform(-1.0, 2.0, 500)
        sampler = grids.Sampler(xs, ys)

        def lookup(m):
            out = np.full(xs.shape, grids.UNKNOWN, dtype=np.int8)
            for k, (x, y) in enumerate(zip(xs, ys)):
                col, row = m.cell_of(x, y)
                if m.contains(col, row):
                    out[k] = m.data[row, col]
            return out

        geometries = [(0.0, 0.0, 20, 10), (-0.5, 0.25, 24, 12), (0.3, -0.7, 11, 30)]
        geometries += [(0.01 * k, 0.0, 20, 10) for k in range(1, grids.Sampler.MAX_GEOMETRIES + 2)]
        for round_ in range(3):
            for ox, oy, w, h in geometries:
                data = rng.choice([-1, 0, 100], size=(h, w)).astype(np.int8)
                m = grids.Grid(data, 0.1, ox, oy)
                np.testing.assert_array_equal(sampler.sample(m), lookup(m),
                                              "round %d origin (%g, %g)" % (round_, ox, oy))
        self.assertLessEqual(len(sampler._indexes), grids.Sampler.MAX_GEOMETRIES)

    def test_union_prefers_occupied(self):
        a = np.array([grids.FREE, grids.UNKNOWN, grids.FREE, grids.UNKNOWN], dtype=np.int8)
        b = np.array([grids.OCCUPIED, grids.FREE, grids.UNKNOWN, grids.UNKNOWN], dtype=np.int8)
        np.testing.assert_array_equal(
            grids.union([a, b]), [grids.OCCUPIED, grids.FREE, grids.FREE, grids.UNKNOWN])


class AccuracyTest(unittest.TestCase):
    def test_exact_map_is_fully_accurate(self):
        g = helpers.room(20, 10)
        a = metrics.map_accuracy(g.data, g.data, tolerance_cells=0)
        self.assertEqual(a["accuracy"], 1.0)
        self.assertEqual(a["known_cells"], 200)

    def test_ghost_wall_and_missing_wall(self):
        g = helpers.room(20, 10)
        m = g.data.copy()
        m[5, 5:8] = grids.OCCUPIED       # 3 ghost wall cells in open space, 3+ cells from walls
        m[0, 10] = grids.FREE            # a hole in the bottom wall, next to free cells
        m[9, 3] = grids.UNKNOWN
        a = metrics.map_accuracy(m, g.data, tolerance_cells=0)
        self.assertEqual(a["false_occupied"], 3)
        self.assertEqual(a["false_free"], 1)
        self.assertEqual(a["known_cells"], 199)
        self.assertAlmostEqual(a["accuracy"], 1 - 4 / 199)
        # A 1-cell tolerance never forgives free space in a wall, nor a wall 3 cells from one.
        t = metrics.map_accuracy(m, g.data, tolerance_cells=1)
        self.assertEqual(t["false_free"], 1)
        self.assertEqual(t["false_occupied"], 3)

    def test_tolerance_forgives_a_shifted_wall(self):
        g = helpers.room(20, 10)
        m = g.data.copy()
        m[:, 0] = grids.FREE          # the left wall drawn one cell to the right
        m[1:-1, 1] = grids.OCCUPIED
        exact = metrics.map_accuracy(m, g.data, tolerance_cells=0)
        tolerant = metrics.map_accuracy(m, g.data, tolerance_cells=1)
        self.assertEqual(exact["false_occupied"], 8)
        self.assertEqual(tolerant["false_occupied"], 0)
        self.assertEqual(tolerant["false_free"], 10)  # column 0, all 10 rows, now free

    def test_unknown_map_has_no_accuracy(self):
        g = helpers.room(20, 10)
        self.assertIsNone(metrics.map_accuracy(helpers.unknown_like(g).data, g.data, 0))


class OptionsTest(unittest.TestCase):
    def test_defaults_are_valid(self):
        self.assertEqual(metrics.EvaluatorOptions().validate(), [])

    def test_every_problem_is_listed(self):
        o = metrics.EvaluatorOptions(robots=0, sample_period_s=0, robot_radius_m=-1,
                                     coverage_thresholds=[1.5])
        p = o.validate()
        self.assertEqual(len(p), 4, p)


if __name__ == "__main__":
    unittest.main()
