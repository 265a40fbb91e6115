"""The evaluation measures of a run, computed from ground truth and the robots' maps only.

`reachable_area` is the denominator of every coverage figure; `RunEvaluator` accumulates one run
(maps, states, poses, collisions, pose graph sizes, radio statistics) and produces the result
dictionary that the evaluator node writes as the run's JSON. Nothing here touches ROS.
"""

import math
from dataclasses import dataclass, field, asdict
from typing import List

import cv2
import numpy as np

from coop_eval import grids

# RobotState status constants (msg/RobotState.msg).
IDLE, NAVIGATING, EXPLORING, WAITING, FINISHED, FAILED = range(6)
STATUS_NAMES = ["IDLE", "NAVIGATING", "EXPLORING", "WAITING", "FINISHED", "FAILED"]

SCHEMA_VERSION = 1


@dataclass
class EvaluatorOptions:
    """Options of the evaluator (config/evaluator.yaml documents each)."""
    robots: int = 5
    robot_radius_m: float = 0.3
    sample_period_s: float = 1.0
    time_limit_s: float = 3600.0
    coverage_thresholds: List[float] = field(default_factory=lambda: [0.90, 0.95, 0.99])
    accuracy_tolerance_m: float = 0.1
    trajectory_min_step_m: float = 0.25
    finish_hold_s: float = 0.0

    def validate(self):
        """Every problem with the options (empty list: valid)."""
        p = []
        if not isinstance(self.robots, int) or self.robots < 1:
            p.append("robots must be an integer >= 1 (got %r)" % (self.robots,))
        for name in ("robot_radius_m", "accuracy_tolerance_m", "trajectory_min_step_m",
                     "finish_hold_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                p.append("%s must be a finite number >= 0 (got %r)" % (name, v))
        if not (isinstance(self.sample_period_s, (int, float)) and self.sample_period_s > 0):
            p.append("sample_period_s must be > 0 (got %r)" % (self.sample_period_s,))
        if not (isinstance(self.time_limit_s, (int, float)) and self.time_limit_s >= 0):
            p.append("time_limit_s must be >= 0, 0 = no limit (got %r)" % (self.time_limit_s,))
        if not self.coverage_thresholds or not all(
                isinstance(t, (int, float)) and 0 < t <= 1 for t in self.coverage_thresholds):
            p.append("coverage_thresholds must be a non-empty list of fractions in (0, 1] (got %r)"
                     % (self.coverage_thresholds,))
        return p

    def to_dict(self):
        return asdict(self)


@dataclass
class Reachable:
    """The ground truth's reachable free area: cells a robot of the given radius can sweep when
    it drives from one of the start poses. `centres` are the cells its centre can reach."""
    mask: np.ndarray
    centres: np.ndarray
    area_m2: float
    unreachable_starts: List[int]


def reachable_area(ground_truth, starts, robot_radius_m):
    """Flood fill over the ground truth from the start poses with the robot's radius.

    A cell is a free centre if its centre is further than `robot_radius_m` from the centre of
    every non-free cell (exact Euclidean distance transform); the robot's centre can reach the
    free centres 8-connected to a start (a start in a cell that is not a free centre, e.g. touching
    a wall, seeds the free centres within the radius). The reachable area is every free cell
    within `robot_radius_m` of a reachable centre: what the footprint sweeps, and what the lasers
    must have seen for the exploration to be complete. Starts outside the grid or with no free
    centre near them are listed in `unreachable_starts` (by index).
    """
    gt = grids.classify(ground_truth.data)
    free = (gt == grids.FREE).astype(np.uint8)
    res = ground_truth.resolution_m
    radius_cells = robot_radius_m / res
    # Distance of every free cell to the nearest non-free cell, in cells (cell centre to centre).
    # Pad with a non-free border so the grid's edge counts as an obstacle.
    padded = cv2.copyMakeBorder(free, 1, 1, 1, 1, cv2.BORDER_CONSTANT, value=0)
    dist = cv2.distanceTransform(padded, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)[1:-1, 1:-1]
    centre_ok = (dist > radius_cells).astype(np.uint8)
    _, labels = cv2.connectedComponents(centre_ok, connectivity=8)
    seeds = set()
    unreachable = []
    r = int(math.ceil(radius_cells))
    for i, (x, y, _yaw) in enumerate(starts):
        col, row = ground_truth.cell_of(x, y)
        if not ground_truth.contains(col, row):
            unreachable.append(i)
            continue
        if centre_ok[row, col]:
            seeds.add(int(labels[row, col]))
            continue
        r0, r1 = max(row - r, 0), min(row + r + 1, gt.shape[0])
        c0, c1 = max(col - r, 0), min(col + r + 1, gt.shape[1])
        near = labels[r0:r1, c0:c1][centre_ok[r0:r1, c0:c1] > 0]
        if near.size == 0:
            unreachable.append(i)
        seeds.update(int(v) for v in np.unique(near))
    centres = np.isin(labels, sorted(seeds)) & (centre_ok > 0) if seeds else \
        np.zeros(gt.shape, dtype=bool)
    # Cells within the radius of a reachable centre: distance transform of the complement.
    not_centre = (~centres).astype(np.uint8)
    to_centre = cv2.distanceTransform(not_centre, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    mask = (to_centre <= radius_cells) & (gt == grids.FREE)
    return Reachable(mask=mask, centres=centres, area_m2=float(mask.sum()) * res * res,
                     unreachable_starts=unreachable)


def coverage(known, reachable_mask):
    """Fraction of the reachable cells that are known (free or occupied) in a map sampled on the
    ground truth's cells; 0 when nothing is reachable."""
    total = int(reachable_mask.sum())
    if total == 0:
        return 0.0
    return float(np.count_nonzero(known[reachable_mask])) / total


def map_accuracy(values, ground_truth_values, tolerance_cells):
    """How well a map (sampled on the ground truth's cells) agrees with the ground truth.

    A known free cell is correct if the ground truth is free in that cell (a map that is free
    where a wall is lets a robot drive into it); a known occupied cell is correct if a
    ground-truth wall lies within `tolerance_cells` of it (0: the same cell), which absorbs the
    discretisation of walls. Returns a dict: accuracy (correct / known), false_free,
    false_occupied, known_cells; None if the map knows no cell.
    """
    gt = grids.classify(ground_truth_values)
    m = grids.classify(values)
    known = m != grids.UNKNOWN
    n_known = int(known.sum())
    if n_known == 0:
        return None

    if tolerance_cells > 0:
        not_wall = (gt != grids.OCCUPIED).astype(np.uint8)
        near_wall = cv2.distanceTransform(not_wall, cv2.DIST_L2, cv2.DIST_MASK_PRECISE) \
            <= tolerance_cells
    else:
        near_wall = gt == grids.OCCUPIED
    false_free = int(((m == grids.FREE) & (gt != grids.FREE)).sum())
    false_occ = int(((m == grids.OCCUPIED) & ~near_wall).sum())
    return {
        "accuracy": 1.0 - float(false_free + false_occ) / n_known,
        "false_free": false_free,
        "false_occupied": false_occ,
        "known_cells": n_known,
    }


def first_time_reaching(times, values, threshold):
    """The first time at which `values` reach `threshold`, or None."""
    for t, v in zip(times, values):
        if v >= threshold - 1e-12:
            return t
    return None


class RunEvaluator:
    """Accumulates one simulation run and produces its result.

    Feed it, in sim time (seconds): the ground truth and the start poses (`set_ground_truth`),
    then any of `on_map`, `on_state`, `on_pose`, `on_collision`, `on_mapper_status`,
    `on_link_statistics`, and call `sample(t)` at the fixed sample period; `check_end(t)` says
    whether the run is over (every navigator FINISHED, all done with some FAILED, or the time limit
    passed). `result()` returns the dictionary of every measure. Robot ids outside 0..robots-1 are
    rejected (ValueError) by the `on_*` calls; maps with bad geometry too.
    """

    def __init__(self, options):
        problems = options.validate()
        if problems:
            raise ValueError("; ".join(problems))
        self.options = options
        n = options.robots
        self.ground_truth = None
        self.starts = None
        self.reachable = None
        self._sampler = None
        self._gt_at_reachable = None
        self.maps = [None] * n
        self._map_values = [None] * n     # latest map sampled at the reachable cells
        self._map_stamp = [None] * n
        self.status = [None] * n
        self.status_since = [None] * n
        self.time_in_status = [[0.0] * len(STATUS_NAMES) for _ in range(n)]
        self.distance_m = [0.0] * n
        self._last_pose = [None] * n
        self.trajectories = [[] for _ in range(n)]
        self.collisions = [0] * n
        # Each contact: robot, sim time and where (its last ground-truth position before it).
        self.collision_events = []
        self.mapper_status = [None] * n
        self.links = {}
        self.samples_t = []
        self.samples_union = []
        self.samples_robot = []
        self.samples_graph = []
        self.start_time_s = None
        self.end_time_s = None
        self.outcome = None
        self.reason = ""
        self._all_finished_since = None
        self.first_time_s = None

    # -- inputs ------------------------------------------------------------------------------

    def set_ground_truth(self, ground_truth, starts):
        problems = grids.grid_problems(ground_truth)
        if problems:
            raise ValueError("ground truth: " + "; ".join(problems))
        if len(starts) < self.options.robots:
            raise ValueError("%d start poses for %d robots" % (len(starts), self.options.robots))
        self.ground_truth = ground_truth
        self.starts = list(starts[:self.options.robots])
        self.reachable = reachable_area(ground_truth, self.starts, self.options.robot_radius_m)
        rows, cols = np.nonzero(self.reachable.mask)
        xs = ground_truth.origin_x + (cols + 0.5) * ground_truth.resolution_m
        ys = ground_truth.origin_y + (rows + 0.5) * ground_truth.resolution_m
        self._sampler = grids.Sampler(xs, ys)
        self._map_values = [None if m is None else self._sampler.sample(m) for m in self.maps]

    def _check_robot(self, robot):
        if not (isinstance(robot, (int, np.integer)) and 0 <= robot < self.options.robots):
            raise ValueError("robot id %r outside 0..%d" % (robot, self.options.robots - 1))

    def _note_time(self, t):
        if self.first_time_s is None or t < self.first_time_s:
            self.first_time_s = t

    def on_map(self, robot, grid, t):
        """A robot's map (grids.Grid, frame `map` = `world` in simulation)."""
        self._check_robot(robot)
        problems = grids.grid_problems(grid)
        if problems:
            raise ValueError("map of robot %d: %s" % (robot, "; ".join(problems)))
        self.maps[robot] = grid
        self._map_stamp[robot] = t
        self._map_values[robot] = None  # sampled lazily at the next sample()

    def on_state(self, robot, status, t):
        """A navigator's status (RobotState constants) at sim time t."""
        self._check_robot(robot)
        if not (0 <= status < len(STATUS_NAMES)):
            raise ValueError("robot %d: unknown status %r" % (robot, status))
        self._note_time(t)
        prev = self.status[robot]
        if prev is not None and t > self.status_since[robot]:
            self.time_in_status[robot][prev] += t - self.status_since[robot]
        if prev is None or t > self.status_since[robot]:
            self.status_since[robot] = t
        self.status[robot] = status
        if self.start_time_s is None and status in (NAVIGATING, EXPLORING, WAITING):
            self.start_time_s = t

    def set_start_time(self, t):
        """Fixes the start of the run (e.g. the moment the paused simulation was resumed with
        every node up); otherwise the first navigator leaving IDLE starts it."""
        self.start_time_s = t
        self._note_time(t)

    def on_pose(self, robot, x, y, t):
        """A ground-truth position (world frame)."""
        self._check_robot(robot)
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ValueError("robot %d: non-finite ground-truth pose" % robot)
        last = self._last_pose[robot]
        if last is not None:
            self.distance_m[robot] += math.hypot(x - last[0], y - last[1])
        self._last_pose[robot] = (x, y)
        traj = self.trajectories[robot]
        if not traj or math.hypot(x - traj[-1][0], y - traj[-1][1]) >= \
                self.options.trajectory_min_step_m:
            traj.append((round(x, 3), round(y, 3), round(t, 2)))

    def on_collision(self, robot, t=None):
        """A contact of `robot` (the simulator reports each once) at sim time t."""
        self._check_robot(robot)
        self.collisions[robot] += 1
        last = self._last_pose[robot]
        self.collision_events.append({
            "robot": robot,
            "t_s": None if t is None else round(t, 2),
            "x": None if last is None else round(last[0], 3),
            "y": None if last is None else round(last[1], 3),
        })

    def on_mapper_status(self, robot, total_keyframes, keyframes_per_robot, loop_closures=0,
                         optimizations=0):
        self._check_robot(robot)
        self.mapper_status[robot] = {
            "total_keyframes": int(total_keyframes),
            "keyframes_per_robot": [int(k) for k in keyframes_per_robot],
            "loop_closures": int(loop_closures),
            "optimizations": int(optimizations),
        }

    def on_link_statistics(self, from_robot, to_robot, stats):
        """Latest statistics of one directed link (dict of numbers)."""
        self.links["%d->%d" % (from_robot, to_robot)] = dict(stats)

    # -- measures ----------------------------------------------------------------------------

    def _values(self, robot):
        if self.maps[robot] is None or self._sampler is None:
            return None
        if self._map_values[robot] is None:
            self._map_values[robot] = self._sampler.sample(self.maps[robot])
        return self._map_values[robot]

    def coverages(self):
        """(union coverage, [per-robot coverage]) of the reachable area, now."""
        if self.reachable is None:
            return 0.0, [0.0] * self.options.robots
        n_reach = self._sampler.xs.size
        per_robot = []
        known_any = np.zeros(n_reach, dtype=bool)
        for r in range(self.options.robots):
            v = self._values(r)
            if v is None:
                per_robot.append(0.0)
                continue
            known = v != grids.UNKNOWN
            known_any |= known
            per_robot.append(float(np.count_nonzero(known)) / n_reach if n_reach else 0.0)
        union = float(np.count_nonzero(known_any)) / n_reach if n_reach else 0.0
        return union, per_robot

    def pose_graph_size(self):
        """The team's world model size: keyframes each robot's own mapper created (its own entry
        of keyframes_per_robot), summed; falls back to the largest mapper total."""
        own = self.own_keyframes()
        if any(k is not None for k in own):
            return sum(k or 0 for k in own)
        return 0

    def own_keyframes(self):
        own = []
        for r, s in enumerate(self.mapper_status):
            if s is None:
                own.append(None)
            elif r < len(s["keyframes_per_robot"]):
                own.append(s["keyframes_per_robot"][r])
            else:
                own.append(s["total_keyframes"])
        return own

    def sample(self, t):
        """Records the explored area and pose graph size at sim time t."""
        self._note_time(t)
        union, per_robot = self.coverages()
        self.samples_t.append(t)
        self.samples_union.append(union)
        self.samples_robot.append(per_robot)
        self.samples_graph.append(self.pose_graph_size())
        return union

    def check_end(self, t):
        """Whether the run is over at sim time t; sets outcome, reason and end time once."""
        if self.outcome is not None:
            return True
        st = self.status
        if all(s is not None for s in st) and all(s in (FINISHED, FAILED) for s in st):
            if self._all_finished_since is None:
                self._all_finished_since = t
            if t - self._all_finished_since >= self.options.finish_hold_s:
                failed = [r for r, s in enumerate(st) if s == FAILED]
                if failed:
                    self._end(self._all_finished_since, "failed",
                              "navigator(s) %s reported FAILED" % failed)
                else:
                    self._end(self._all_finished_since, "finished",
                              "every navigator reported FINISHED")
                return True
        else:
            self._all_finished_since = None
        t0 = self.start_time_s if self.start_time_s is not None else self.first_time_s
        if self.options.time_limit_s > 0 and t0 is not None and \
                t - t0 > self.options.time_limit_s:
            self._end(t, "timeout", "sim-time limit of %g s reached" % self.options.time_limit_s)
            return True
        return False

    def abort(self, t, reason):
        """Ends the run from outside (e.g. the node is shutting down before the end)."""
        if self.outcome is None:
            self._end(t, "incomplete", reason)

    def _end(self, t, outcome, reason):
        self.end_time_s = t
        self.outcome = outcome
        self.reason = reason
        for r in range(self.options.robots):
            if self.status[r] is not None and t > self.status_since[r]:
                self.time_in_status[r][self.status[r]] += t - self.status_since[r]
                self.status_since[r] = t

    def final_values(self):
        """Each robot's final map and the union, on the ground truth's full grid (None if the
        ground truth is unknown)."""
        if self.ground_truth is None:
            return None, []
        per_robot = [None if m is None else grids.resample(m, self.ground_truth)
                     for m in self.maps]
        present = [v for v in per_robot if v is not None]
        union = grids.union(present) if present else np.full(
            self.ground_truth.data.shape, grids.UNKNOWN, dtype=np.int8)
        return union, per_robot

    def result(self):
        """Every measure of the run as a JSON-ready dict."""
        o = self.options
        n = o.robots
        t0 = self.start_time_s if self.start_time_s is not None else self.first_time_s
        t_end = self.end_time_s
        if t_end is None and self.samples_t:
            t_end = self.samples_t[-1]
        union_now, per_robot_now = self.coverages()
        rel_t = [t - t0 for t in self.samples_t] if t0 is not None else []
        times_to = {}
        for th in o.coverage_thresholds:
            tt = first_time_reaching(rel_t, self.samples_union, th)
            times_to["%.2f" % th] = None if tt is None else round(max(tt, 0.0), 3)
        union_final, per_robot_final = self.final_values()
        tol_cells = o.accuracy_tolerance_m / self.ground_truth.resolution_m \
            if self.ground_truth is not None else 0
        accuracy = None
        accuracy_per_robot = [None] * n
        if self.ground_truth is not None:
            accuracy = map_accuracy(union_final, self.ground_truth.data, tol_cells)
            accuracy_per_robot = [None if v is None else
                                  map_accuracy(v, self.ground_truth.data, tol_cells)
                                  for v in per_robot_final]
        finished = self.outcome == "finished"
        res = self.reachable
        exploration_time = (t_end - t0) if (finished and t0 is not None) else None
        graph_totals = [None if s is None else s["total_keyframes"] for s in self.mapper_status]
        return {
            "schema": SCHEMA_VERSION,
            "robots": n,
            "outcome": self.outcome or "incomplete",
            "reason": self.reason,
            "start_time_s": t0,
            "end_time_s": t_end,
            "exploration_time_s": exploration_time,
            "duration_s": (t_end - t0) if (t_end is not None and t0 is not None) else None,
            "time_to_coverage_s": times_to,
            "coverage_at_end": union_now,
            "coverage_per_robot_at_end": per_robot_now,
            "reachable_area_m2": None if res is None else res.area_m2,
            "explored_area_m2": None if res is None else union_now * res.area_m2,
            "unreachable_starts": [] if res is None else res.unreachable_starts,
            "pose_graph_size": self.pose_graph_size(),
            "pose_graph": {
                "own_keyframes": self.own_keyframes(),
                "total_keyframes_per_mapper": graph_totals,
                "mappers": self.mapper_status,
            },
            "distance_m": [round(d, 3) for d in self.distance_m],
            "distance_total_m": round(sum(self.distance_m), 3),
            "collisions": self.collisions,
            "collisions_total": sum(self.collisions),
            "collision_events": self.collision_events,
            "waiting_time_s": [round(ts[WAITING], 3) for ts in self.time_in_status],
            "time_in_status_s": [{STATUS_NAMES[i]: round(v, 3) for i, v in enumerate(ts) if v > 0}
                                 for ts in self.time_in_status],
            "final_status": [None if s is None else STATUS_NAMES[s] for s in self.status],
            "radio": self.radio_summary(),
            "map_accuracy": accuracy,
            "map_accuracy_per_robot": accuracy_per_robot,
            "samples": {
                "t_s": [round(t, 3) for t in rel_t],
                "coverage": [round(c, 5) for c in self.samples_union],
                "coverage_per_robot": [[round(c, 5) for c in row] for row in self.samples_robot],
                "pose_graph_size": self.samples_graph,
            },
            "starts": self.starts,
            "trajectories": self.trajectories,
            "options": o.to_dict(),
        }

    def radio_summary(self):
        totals = {"delivered": 0, "dropped": 0, "delayed": 0, "bytes": 0}
        for s in self.links.values():
            for k in totals:
                totals[k] += int(s.get(k, 0))
        sent = totals["delivered"] + totals["dropped"]
        return {
            "links": self.links,
            "totals": totals,
            "loss_rate": (float(totals["dropped"]) / sent) if sent else None,
        }
