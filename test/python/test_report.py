"""Table, figures and report from synthetic run records (no simulation)."""

import csv
import io
import json
import os
import tempfile
import unittest

import numpy as np

import sys  # noqa: E402
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))  # nosetests -P adds no path
import helpers
from coop_eval import batch, report, summary


def fake_run(out_dir, spec, status, time_s, graph, coverage=1.0, collision_events=()):
    """A record as runner.run_one writes it, with its JSON and map files."""
    os.makedirs(os.path.join(out_dir, "runs"), exist_ok=True)
    gt = helpers.room(20, 10)
    npz = os.path.join("runs", spec.id + ".map.npz")
    np.savez_compressed(os.path.join(out_dir, npz), ground_truth=gt.data, union=gt.data,
                        resolution_m=0.1, origin=np.array([0.0, 0.0]),
                        starts=np.array([[0.5, 0.5, 0.0]]))
    t = list(np.linspace(0, time_s or 100, 11))
    result = {"outcome": status, "reason": "", "exploration_time_s": time_s,
              "pose_graph_size": graph, "coverage_at_end": coverage,
              "time_to_coverage_s": {"0.90": 0.5 * (time_s or 0), "0.99": 0.9 * (time_s or 0)},
              "samples": {"t_s": t, "coverage": list(np.linspace(0, coverage, 11))},
              "trajectories": [[[0.5, 0.5, 0], [1.5, 0.5, 1]]], "distance_total_m": 3.0,
              "collisions_total": len(collision_events), "collision_events": list(collision_events),
              "waiting_time_s": [0.0], "real_time_factor": 12.0}
    js = os.path.join("runs", spec.id + ".json")
    with open(os.path.join(out_dir, js), "w") as f:
        json.dump(result, f)
    rec = {"id": spec.id, "spec": spec.to_dict(), "status": status, "reason": "",
           "result": batch.summarize_result(result), "files": {"json": js, "npz": npz},
           "wall_time_s": 10.0}
    batch.append_record(os.path.join(out_dir, "runs.jsonl"), rec)
    return rec


class ReportTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.out = self.dir.name
        s = batch.plan(["hospital"], ["nearest_frontier", "minpos"], [5], runs=2)
        times = {"nearest_frontier": (100.0, 140.0), "minpos": (90.0, None)}
        for spec in s:
            t = times[spec.strategy][spec.index]
            contacts = [{"robot": 3, "t_s": 41.26, "x": 10.8, "y": 13.351},
                        {"robot": 0, "t_s": 80.0, "x": None, "y": None}] if t == 140.0 else []
            fake_run(self.out, spec, "finished" if t else "timeout", t,
                     1000 + 100 * spec.index, coverage=1.0 if t else 0.8, collision_events=contacts)

    def tearDown(self):
        self.dir.cleanup()

    def test_table_has_means_over_finished_runs(self):
        recs = list(batch.read_records(os.path.join(self.out, "runs.jsonl"))[0].values())
        md = summary.table_md(recs)
        table_i = md.split("\n\n")[0]          # the paper's layout comes first
        rows = {l.split("|")[1].strip(): l for l in table_i.splitlines() if l.startswith("| ")}
        self.assertIn("| Nearest Frontier | 120 | 1050 |", rows["Nearest Frontier"])
        self.assertIn("| MinPos | 90 | 1000 |", rows["MinPos"])
        self.assertIn("1 / 2 (1 timeout)", md)
        table = list(csv.DictReader(io.StringIO(summary.table_csv(recs))))
        self.assertEqual([r["strategy"] for r in table], ["nearest_frontier", "minpos"])
        nf = table[0]
        self.assertAlmostEqual(float(nf["exploration_time_s_mean"]), 120.0)
        self.assertAlmostEqual(float(nf["exploration_time_s_std"]), 28.2842712, places=5)
        self.assertEqual(float(nf["exploration_time_s_min"]), 100.0)
        self.assertEqual(int(table[1]["timeout"]), 1)
        cmp = summary.paper_comparison_md(recs)
        self.assertIn("| Nearest Frontier | hospital | 120 | 1086 | 0.11 |", cmp)

    def test_stalled_robots_are_those_that_barely_drove_without_waiting(self):
        # Distances and waiting times of hospital runs: two robots wedged in doors (3.5 and
        # 2.5 m of 660 s), and a MultiWave+Wait team whose waiting robots are not stalled.
        wedged = {"distance_m": [3.5, 133.9, 123.5, 2.5, 131.9], "exploration_time_s": 659.6,
                  "waiting_time_s": [15.7, 15.3, 15.3, 30.3, 15.4]}
        waiting = {"distance_m": [5.0, 10.3, 11.4, 104.2, 187.4], "exploration_time_s": 893.2,
                   "waiting_time_s": [804.0, 803.0, 777.0, 20.0, 10.0]}
        self.assertEqual(summary.stalled_robots(wedged), [0, 3])
        self.assertEqual(summary.stalled_robots(waiting), [])
        self.assertEqual(summary.stalled_robots({"distance_m": [50.0, 60.0, 70.0],
                                                 "exploration_time_s": 100.0}), [])
        self.assertEqual(summary.stalled_robots({}), [])
        # A robot that stood 1017 s in one place while exploring (the others waiting: the team's
        # median distance says nothing), one that stood while WAITING, one parked once FINISHED.
        stood = {"distance_m": [4.2, 4.0, 12.0], "duration_s": 1200.0, "end_time_s": 1200.2,
                 "waiting_time_s": [1164.0, 0.0, 21.0],
                 "time_in_status_s": [{"EXPLORING": 36.0, "WAITING": 1164.0},
                                      {"EXPLORING": 83.0, "FINISHED": 1117.0},
                                      {"EXPLORING": 1179.0, "WAITING": 21.0}],
                 "trajectories": [[[4.0, 5.5, 0.0], [6.0, 5.5, 30.0], [6.2, 5.6, 36.0]],
                                  [[8.8, 5.5, 0.0], [11.9, 3.1, 83.0]],
                                  [[11.9, 4.8, 0.0], [10.2, 4.8, 182.9], [10.1, 4.81, 300.0]]]}
        self.assertEqual(summary.stalled_robots(stood), [2])
        self.assertAlmostEqual(summary.longest_stay_s(stood["trajectories"][2], 0.5, 1200.2), 1017.3)
        recs = list(batch.read_records(os.path.join(self.out, "runs.jsonl"))[0].values())
        recs[0]["result"].update(wedged)
        md = summary.table_md(recs)
        row = [l for l in md.split("\n\n")[2].splitlines() if l.startswith("| Nearest Frontier")][0]
        self.assertEqual(row.rstrip(" |").split("|")[-1].strip(), "2")
        table = list(csv.DictReader(io.StringIO(summary.table_csv(recs))))
        self.assertEqual([r["stalled_robots"] for r in table], ["2", "0"])

    def test_every_output_file(self):
        written = report.write_all(self.out)
        for rel in ("table.md", "table.csv", "report.md", "figures/hospital.png",
                    "figures/hospital.svg", "maps/hospital-minpos-r5-001.png"):
            self.assertIn(rel, written)
            self.assertGreater(os.path.getsize(os.path.join(self.out, rel)), 100, rel)
        with open(os.path.join(self.out, "report.md")) as f:
            text = f.read()
        self.assertIn("![hospital](figures/hospital.png)", text)
        self.assertIn("[table.csv](table.csv)", text)
        self.assertIn("maps/hospital-nearest_frontier-r5-000.png", text)
        # Each contact of a run in its row: robot, time and place (where known).
        row = [line for line in text.splitlines() if line.startswith("| hospital-nearest_frontier-r5-001 ")]
        self.assertEqual(len(row), 1)
        self.assertIn("contacts: robot 3 at 41 s (10.80, 13.35), robot 0 at 80 s |", row[0])
        self.assertNotIn("contact", text.split("## Runs")[1].split("r5-001")[0])


if __name__ == "__main__":
    unittest.main()
