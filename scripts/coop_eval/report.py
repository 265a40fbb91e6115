"""A result folder's outputs from its runs.jsonl: table.md, table.csv, figures/<world>.png|svg,
maps/<id>.png and report.md linking them."""

import json
import os
import time

from coop_eval import batch, plots, summary


def render_run_map(out_dir, record):
    """maps/<id>.png for a run with a final map; returns its relative path or None."""
    files = record.get("files") or {}
    npz = files.get("npz")
    if not npz or not os.path.exists(os.path.join(out_dir, npz)):
        return None
    png_rel = os.path.join("maps", record["id"] + ".png")
    png = os.path.join(out_dir, png_rel)
    if os.path.exists(png):
        return png_rel
    os.makedirs(os.path.dirname(png), exist_ok=True)
    try:
        with open(os.path.join(out_dir, files["json"])) as f:
            full = json.load(f)
    except (OSError, ValueError, KeyError):
        full = {}
    r = record.get("result") or {}
    title = "%s: %s, coverage %.1f %%, %s s, pose graph %s" % (
        record["id"], record.get("status"), 100 * (r.get("coverage_at_end") or 0),
        summary.fmt(r.get("exploration_time_s") or r.get("duration_s")), r.get("pose_graph_size"))
    plots.run_map_png(os.path.join(out_dir, npz), full, png, title)
    return png_rel


def write_all(out_dir, meta=None):
    """(Re)writes every output of a result folder; returns the list of files written."""
    records, bad = batch.read_records(os.path.join(out_dir, "runs.jsonl"))
    recs = list(records.values())
    written = []

    def put(rel, text):
        with open(os.path.join(out_dir, rel), "w") as f:
            f.write(text)
        written.append(rel)

    put("table.md", summary.table_md(recs))
    put("table.csv", summary.table_csv(recs))
    run_maps = {}
    for r in recs:
        png = render_run_map(out_dir, r)
        if png:
            run_maps[r["id"]] = png
            written.append(png)
    os.makedirs(os.path.join(out_dir, "figures"), exist_ok=True)
    _, _, worlds = summary.ordered_groups(recs)
    figures = []
    for w in worlds:
        in_world = [r for r in recs if batch.world_label(r["spec"]["world"]) == w]
        npz = next((os.path.join(out_dir, r["files"]["npz"]) for r in in_world
                    if (r.get("files") or {}).get("npz") and
                    os.path.exists(os.path.join(out_dir, r["files"]["npz"]))), None)
        png, svg = os.path.join("figures", w + ".png"), os.path.join("figures", w + ".svg")
        plots.world_figure(w, in_world, npz, os.path.join(out_dir, png), os.path.join(out_dir, svg))
        figures.append((w, png, svg))
        written += [png, svg]
    put("report.md", report_md(recs, figures, run_maps, meta or {}, bad))
    return written


def contacts_note(result):
    """The run's contacts, each with its robot, sim time and place, e.g. "contact: robot 1 at
    237 s (10.80, 13.35)" ("" if none; runs from before collision_events only have counts)."""
    events = result.get("collision_events") or []
    if not events:
        return ""
    def place(e):
        return "" if e.get("x") is None else " (%.2f, %.2f)" % (e["x"], e["y"])
    return "contact%s: %s" % ("s" if len(events) > 1 else "", ", ".join(
        "robot %d at %s s%s" % (e["robot"], summary.fmt(e.get("t_s")), place(e)) for e in events))


def report_md(recs, figures, run_maps, meta, bad_lines):
    counts = {}
    for r in recs:
        counts[r.get("status")] = counts.get(r.get("status"), 0) + 1
    revs = sorted({(r.get("result") or {}).get("git_revision") for r in recs} - {None})
    out = ["# Exploration experiment", "",
           "Generated %s from `runs.jsonl` (%d runs: %s)." % (
               time.strftime("%Y-%m-%d %H:%M:%S"), len(recs),
               ", ".join("%d %s" % (v, k) for k, v in sorted(counts.items()))), ""]
    if revs:
        out += ["Git revision(s): %s." % ", ".join("`%s`" % r for r in revs), ""]
    if meta:
        out += ["Batch: " + ", ".join("%s `%s`" % (k, v) for k, v in sorted(meta.items())), ""]
    if bad_lines:
        out += ["%d unreadable line(s) in runs.jsonl were skipped." % bad_lines, ""]
    out += ["## Table I", "", "Files: [table.md](table.md), [table.csv](table.csv).", "",
            summary.table_md(recs)]
    cmp = summary.paper_comparison_md(recs)
    if cmp:
        out += ["## Against the paper (Kasperski et al. 2013, Table I)", "",
                "Ratios are ours / paper; the paper ran Stage with its own maps, so the worlds here "
                "match in character, not cell for cell.", "", cmp]
    out += ["## Figures", ""]
    for w, png, svg in figures:
        out += ["### %s" % w, "", "![%s](%s)" % (w, png), "", "[SVG](%s)" % svg, ""]
    out += ["## Runs", "", "| Run | Seed | Status | Time (s) | Pose graph | Coverage | Wall (s) | "
            "Map | Notes |", "|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(recs, key=lambda r: r["id"]):
        res = r.get("result") or {}
        cov = res.get("coverage_at_end")
        notes = "" if r.get("status") == batch.FINISHED else (r.get("reason") or "")
        if r.get("status") == batch.CRASHED:
            notes += " (logs: `%s`)" % (r.get("files") or {}).get("logs", "")
        notes = "; ".join(n for n in (notes, contacts_note(res)) if n)
        out.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["id"], r["spec"]["seed"], r.get("status"),
            summary.fmt(res.get("exploration_time_s"), 1), res.get("pose_graph_size", "–"),
            "–" if cov is None else "%.1f %%" % (100 * cov), summary.fmt(r.get("wall_time_s")),
            "[png](%s)" % run_maps[r["id"]] if r["id"] in run_maps else "–",
            notes.replace("|", "/")[:200]))
    return "\n".join(out) + "\n"
