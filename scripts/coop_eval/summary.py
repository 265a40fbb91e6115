"""Table I of the paper from a batch's records: table.md, table.csv and the per-group figures the
report and plots use. ROS-free."""

import csv
import io
import math

from coop_eval import batch

# Kasperski et al. 2013, Table I: mean exploration time (s) and pose graph size, 5 robots.
PAPER_TABLE_I = {
    "nearest_frontier": {"moon": (598, 1622), "hospital": (1086, 3222), "parking": (333, 899)},
    "multiwave": {"moon": (408, 1105), "hospital": (976, 2847), "parking": (314, 842)},
    "multiwave_wait": {"moon": (625, 761), "hospital": (1535, 2086), "parking": (502, 501)},
    "minpos": {"moon": (385, 1015), "hospital": (1027, 2913), "parking": (363, 956)},
    "local_utility": {"moon": (407, 1109), "hospital": (1004, 2933), "parking": (315, 836)},
    "global_utility": {"moon": (446, 1270), "hospital": (1067, 3233), "parking": (348, 954)},
}


def stats(values):
    """n, mean, std (sample), min, max of the non-None values; None fields when empty."""
    v = [float(x) for x in values if x is not None and math.isfinite(float(x))]
    if not v:
        return {"n": 0, "mean": None, "std": None, "min": None, "max": None}
    mean = sum(v) / len(v)
    std = math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return {"n": len(v), "mean": mean, "std": std, "min": min(v), "max": max(v)}


# A robot stalled in a run if it drove less than this fraction of the team's median distance
# while not waiting for most of the run (a MultiWave+Wait robot that waits is not stalled):
# hospital runs had robots wedged in a door from 40 s to the end, 2.5-9.8 m driven against a
# median of about 100 m, while the run still finished on the others' coverage.
STALL_DISTANCE_FRACTION = 0.2
# It stalled too if it stood within STALL_RADIUS_M of one place, other than while WAITING,
# FINISHED or FAILED, for at least STALL_STAY_FRACTION of the run: a MultiWave+Wait run had its
# one exploring robot wedged in the open corridor from 183 s to the 1200 s limit while the four
# others waited, and against their median distance (4 m) its 12 m looked like driving.
STALL_RADIUS_M = 0.5
STALL_STAY_FRACTION = 0.25
RESTING_STATUSES = ("WAITING", "FINISHED", "FAILED")


def longest_stay_s(trajectory, radius_m, end_s):
    """The longest time a trajectory ([x, y, t] samples, taken as the robot moves) stayed within
    radius_m of one of its samples; the last sample counts until end_s."""
    best = 0.0
    n = len(trajectory)
    for i in range(n):
        x, y, t = trajectory[i][:3]
        j = i
        while j + 1 < n and math.hypot(trajectory[j + 1][0] - x, trajectory[j + 1][1] - y) <= radius_m:
            j += 1
        left = trajectory[j + 1][2] if j + 1 < n else max(end_s or t, t)
        best = max(best, left - t)
    return best


def stalled_robots(result):
    """Indices of the robots that stalled in a run (STALL_DISTANCE_FRACTION, STALL_STAY_FRACTION);
    [] without data."""
    result = result or {}
    distances = result.get("distance_m") or []
    waiting = result.get("waiting_time_s") or []
    duration = result.get("exploration_time_s") or result.get("duration_s")
    if len(distances) < 2 or not duration:
        return []
    median = sorted(distances)[len(distances) // 2]
    trajectories = result.get("trajectories") or []
    statuses = result.get("time_in_status_s") or []
    end_s = result.get("end_time_s") or duration

    def stood(i):
        if i >= len(trajectories) or not trajectories[i]:
            return False
        resting = sum(v for k, v in (statuses[i] if i < len(statuses) else {}).items()
                      if k in RESTING_STATUSES)
        stay = longest_stay_s(trajectories[i], STALL_RADIUS_M, end_s)
        return stay - resting >= STALL_STAY_FRACTION * duration

    return [i for i, d in enumerate(distances)
            if (d < STALL_DISTANCE_FRACTION * median and
                (waiting[i] if i < len(waiting) else 0.0) < 0.5 * duration) or stood(i)]


def group_key(record):
    s = record["spec"]
    return (s["strategy"], int(s["robots"]), batch.world_label(s["world"]))


def ordered_groups(records):
    """{(strategy, robots, world): [records]} and the row order (strategy, robots) and columns
    (worlds) in first-seen order, single-robot rows first within a strategy."""
    groups = {}
    rows, cols = [], []
    for r in records:
        k = group_key(r)
        groups.setdefault(k, []).append(r)
        if (k[0], k[1]) not in rows:
            rows.append((k[0], k[1]))
        if k[2] not in cols:
            cols.append(k[2])
    order = {n: i for i, n in enumerate(batch.DISPLAY_NAMES)}
    rows.sort(key=lambda sr: (sr[1] != 1, order.get(sr[0], len(order)), sr[0], sr[1]))
    return groups, rows, cols


def group_stats(records):
    """The figures of one (strategy, robots, world) group. Exploration time and pose graph size
    are over the finished runs (the paper's definition); the counts say how many there are."""
    fin = [r for r in records if r.get("status") == batch.FINISHED]
    res = lambda r, k: (r.get("result") or {}).get(k)  # noqa: E731
    thresholds = {}
    for r in fin:
        for th in (res(r, "time_to_coverage_s") or {}):
            thresholds.setdefault(th, []).append(res(r, "time_to_coverage_s")[th])
    return {
        "runs": len(records),
        "finished": len(fin),
        "failed": sum(r.get("status") == batch.FAILED for r in records),
        "timeout": sum(r.get("status") == batch.TIMEOUT for r in records),
        "crashed": sum(r.get("status") == batch.CRASHED for r in records),
        "exploration_time_s": stats(res(r, "exploration_time_s") for r in fin),
        "pose_graph_size": stats(res(r, "pose_graph_size") for r in fin),
        "coverage_at_end": stats(res(r, "coverage_at_end") for r in records if r.get("result")),
        "time_to_coverage_s": {th: stats(v) for th, v in sorted(thresholds.items())},
        "distance_total_m": stats(res(r, "distance_total_m") for r in fin),
        "collisions_total": stats(res(r, "collisions_total") for r in fin),
        "waiting_total_s": stats(sum(res(r, "waiting_time_s") or []) for r in fin),
        "real_time_factor": stats(res(r, "real_time_factor") for r in records if r.get("result")),
        "stalled_robots": sum(len(stalled_robots(r.get("result"))) for r in records),
    }


def fmt(x, digits=0):
    if x is None:
        return "–"
    return ("%%.%df" % digits) % x


def table_md(records):
    """Table I (mean exploration time and pose graph size per strategy and world) in the paper's
    layout, then the same with std / min / max and the run counts."""
    groups, rows, cols = ordered_groups(records)
    out = io.StringIO()
    head = ["Strategy"] + ["Exploration time (s) %s" % c for c in cols] + \
        ["Size of pose graph %s" % c for c in cols]
    out.write("| " + " | ".join(head) + " |\n")
    out.write("|" + "---|" * len(head) + "\n")
    for strategy, n in rows:
        cells = [display_name_row(strategy, n)]
        for metric in ("exploration_time_s", "pose_graph_size"):
            for c in cols:
                g = groups.get((strategy, n, c))
                s = group_stats(g)[metric] if g else None
                cells.append(fmt(s["mean"]) if s else "")
        out.write("| " + " | ".join(cells) + " |\n")
    out.write("\nMean ± std [min, max] over the finished runs; finished / all runs "
              "(timeouts, crashes). Stalled robots: over all runs, the robots that drove under "
              "%d %% of their team's median distance without waiting for most of the run, or "
              "stood within %g m of one place for %d %% of the run other than while waiting or "
              "done (a run's figures then come from a smaller team).\n\n" % (
                  round(100 * STALL_DISTANCE_FRACTION), STALL_RADIUS_M,
                  round(100 * STALL_STAY_FRACTION)))
    head = ["Strategy", "World", "Runs", "Exploration time (s)", "Size of pose graph",
            "Coverage at end", "t 90% (s)", "t 99% (s)", "Stalled robots"]
    out.write("| " + " | ".join(head) + " |\n")
    out.write("|" + "---|" * len(head) + "\n")
    for strategy, n in rows:
        for c in cols:
            g = groups.get((strategy, n, c))
            if not g:
                continue
            st = group_stats(g)
            t = st["exploration_time_s"]
            p = st["pose_graph_size"]
            cov = st["coverage_at_end"]
            tt = st["time_to_coverage_s"]
            counts = "%d / %d" % (st["finished"], st["runs"])
            extra = [("%d timeout" % st["timeout"]) if st["timeout"] else "",
                     ("%d crashed" % st["crashed"]) if st["crashed"] else "",
                     ("%d failed" % st["failed"]) if st["failed"] else ""]
            extra = [e for e in extra if e]
            if extra:
                counts += " (" + ", ".join(extra) + ")"
            out.write("| " + " | ".join([
                display_name_row(strategy, n), c, counts, spread(t), spread(p),
                fmt(None if cov["mean"] is None else 100 * cov["mean"], 1) + " %",
                fmt((tt.get("0.90") or {}).get("mean")), fmt((tt.get("0.99") or {}).get("mean")),
                str(st["stalled_robots"]),
            ]) + " |\n")
    return out.getvalue()


def display_name_row(strategy, robots):
    name = batch.display_name(strategy, robots)
    if robots not in (1, 5):
        name += " (%d robots)" % robots
    return name


def spread(s):
    if s["mean"] is None:
        return "–"
    return "%s ± %s [%s, %s]" % (fmt(s["mean"]), fmt(s["std"]), fmt(s["min"]), fmt(s["max"]))


CSV_COLUMNS = ["strategy", "robots", "world", "runs", "finished", "failed", "timeout", "crashed",
               "stalled_robots"]
CSV_METRICS = ["exploration_time_s", "pose_graph_size", "coverage_at_end", "distance_total_m",
               "collisions_total", "waiting_total_s", "real_time_factor"]


def table_csv(records):
    groups, rows, cols = ordered_groups(records)
    thresholds = sorted({th for r in records
                         for th in ((r.get("result") or {}).get("time_to_coverage_s") or {})})
    header = list(CSV_COLUMNS)
    for m in CSV_METRICS + ["t%s_s" % th for th in thresholds]:
        header += ["%s_%s" % (m, k) for k in ("mean", "std", "min", "max")]
    out = io.StringIO()
    w = csv.writer(out)
    w.writerow(header)
    for strategy, n in rows:
        for c in cols:
            g = groups.get((strategy, n, c))
            if not g:
                continue
            st = group_stats(g)
            row = [strategy, n, c, st["runs"], st["finished"], st["failed"], st["timeout"],
                   st["crashed"], st["stalled_robots"]]
            metrics = [st[m] for m in CSV_METRICS] + \
                [st["time_to_coverage_s"].get(th, stats([])) for th in thresholds]
            for s in metrics:
                row += ["" if s[k] is None else "%.10g" % s[k] for k in ("mean", "std", "min", "max")]
            w.writerow(row)
    return out.getvalue()


def paper_comparison_md(records):
    """Our mean against the paper's Table I where the paper has the world and strategy (5 robots)."""
    groups, rows, cols = ordered_groups(records)
    lines = []
    for strategy, n in rows:
        if n != 5 or strategy not in PAPER_TABLE_I:
            continue
        for c in cols:
            paper = PAPER_TABLE_I[strategy].get(c)
            g = groups.get((strategy, n, c))
            if not paper or not g:
                continue
            st = group_stats(g)
            t, p = st["exploration_time_s"]["mean"], st["pose_graph_size"]["mean"]
            lines.append("| %s | %s | %s | %d | %s | %s | %d | %s |" % (
                batch.display_name(strategy), c, fmt(t), paper[0],
                fmt(None if t is None else t / paper[0], 2), fmt(p), paper[1],
                fmt(None if p is None else p / paper[1], 2)))
    if not lines:
        return ""
    head = ("| Strategy | World | Time (s) | Paper | Ratio | Pose graph | Paper | Ratio |\n"
            "|---|---|---|---|---|---|---|---|\n")
    return head + "\n".join(lines) + "\n"
