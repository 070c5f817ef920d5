#!/usr/bin/env python3
"""What an experiment run cost: per cell (scenario x planner), the trials' wall time (min /
median / max) and peak memory (max), from the runner's status.csv, plus the totals and, from
invocations.csv, the wall time of the runner invocations that ran them; then, per cell, the
median per view of each stage's wall time (the `_ms` columns of the trials' views.csv) and their
share of the trials' wall time, the medians of mapping_ms's parts (the `mapping_*_ms` columns,
where the trials have them, and of each view's completion + refit), and each `_ms` column summed
over all complete trials.

usage: run-stats.py DIR   (the --out folder of `nbvsc run`)
"""
import csv
import json
import os
import statistics
import sys


def main(args):
    if len(args) != 1:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    with open(os.path.join(args[0], "status.csv")) as f:
        rows = list(csv.DictReader(f))
    cells = {}
    for r in rows:
        cells.setdefault((r["scenario"], r["planner"]), []).append(r)
    print("| scenario | planner | complete / trials | wall s min / median / max | peak RSS MB max |")
    print("|---|---|---|---|---|")
    for (scenario, planner), trials in cells.items():
        done = [t for t in trials if t["status"] == "complete" and t["wall_time_s"]]
        walls = [float(t["wall_time_s"]) for t in done]
        rss = [float(t["max_rss_mb"]) for t in done if t["max_rss_mb"]]
        wall = ("%.0f / %.0f / %.0f" % (min(walls), statistics.median(walls), max(walls))
                if walls else "n/a")
        print("| %s | %s | %d / %d | %s | %s |" % (scenario, planner, len(done), len(trials), wall,
                                                  "%.0f" % max(rss) if rss else "n/a"))
    walls = [float(r["wall_time_s"]) for r in rows if r["wall_time_s"]]
    failed = [r["id"] for r in rows if r["status"] == "failed"]
    print()
    print("%d trials, %d complete, %d failed%s; %.0f trial-seconds in all (%.1f min of one core)"
          % (len(rows), sum(r["status"] == "complete" for r in rows), len(failed),
             (" (" + ", ".join(failed) + ")") if failed else "", sum(walls), sum(walls) / 60))
    invocations_path = os.path.join(args[0], "invocations.csv")
    if os.path.exists(invocations_path):
        with open(invocations_path) as f:
            runs = list(csv.DictReader(f))
        total = sum(float(r["wall_time_s"]) for r in runs)
        print("%d runner invocation%s: %s; %.1f min of wall time in all"
              % (len(runs), "" if len(runs) == 1 else "s",
                 "; ".join("%s -j %s on %s cores, %s trials in %.1f min%s"
                           % (r["started_utc"], r["jobs"], r["cores"], r["ran"],
                              float(r["wall_time_s"]) / 60,
                              ", stopped by " + r["stopped_by"] if r["stopped_by"] else "")
                           for r in runs), total / 60))
    print_stages(args[0], rows)
    return 0


# Parts of mapping_ms, not stages of the partition.
MAPPING_PARTS = ["mapping_outlier_filter_ms", "mapping_tsdf_ms", "mapping_occupancy_ms",
                 "mapping_surface_ms", "mapping_completion_ms", "mapping_refit_ms"]


def print_stages(out_dir, rows):
    per_cell = {}
    for r in rows:
        if r["status"] != "complete":
            continue
        trial_dir = os.path.join(out_dir, "trials", r["id"])
        views_path = os.path.join(trial_dir, "views.csv")
        if not os.path.exists(views_path):
            continue
        with open(views_path) as f:
            views = list(csv.DictReader(f))
        with open(os.path.join(trial_dir, "summary.json")) as f:
            summary = json.load(f)
        cell = per_cell.setdefault((r["scenario"], r["planner"]),
                                   {"views": [], "columns": 0.0, "wall": 0.0, "after": 0.0})
        cell["views"] += views
        stage_columns = [k for k in views[0]
                         if k.endswith("_ms") and k != "failed_motion_ms" and k not in MAPPING_PARTS]
        cell["columns"] += sum(float(v[k] or 0) for v in views for k in stage_columns) / 1000
        cell["after"] += summary["timing"].get("after_last_view_ms", 0.0) / 1000
        cell["wall"] += summary["wall_time_s"]
    if not per_cell:
        return
    sums = {}
    for cell in per_cell.values():
        for v in cell["views"]:
            for k, x in v.items():
                if k.endswith("_ms") and x not in (None, ""):
                    sums[k] = sums.get(k, 0.0) + float(x) / 1000
    stages = ["render_ms", "mapping_ms", "evaluation_ms", "obstacles_ms", "planning_ms",
              "motion_planning_ms", "execution_ms"]
    print()
    print("Per view, medians over the cell's views (ms); the views.csv columns' share of the "
          "trials' wall time (+ after_last_view_ms of summary.json):")
    print()
    print("| scenario | planner | views | " + " | ".join(s[:-3] for s in stages) +
          " | views.csv share |")
    print("|---|---|---|" + "---|" * len(stages) + "---|")
    for (scenario, planner), cell in per_cell.items():
        views = cell["views"]
        medians = []
        for stage in stages:
            values = [float(v[stage]) for v in views if v.get(stage) not in (None, "")]
            # Home views have no planning or motion: median over the views that had the stage.
            if stage in ("planning_ms", "motion_planning_ms", "execution_ms"):
                values = [x for x, v in zip(values, views) if v["branch"] != "home"]
            medians.append("%.1f" % statistics.median(values) if values else "n/a")
        share = 100 * cell["columns"] / cell["wall"] if cell["wall"] else 0
        share_all = 100 * (cell["columns"] + cell["after"]) / cell["wall"] if cell["wall"] else 0
        print("| %s | %s | %d | %s | %.1f %% (%.1f %%) |" % (scenario, planner, len(views),
                                                          " | ".join(medians), share, share_all))
    parted = [(key, cell) for key, cell in per_cell.items()
              if cell["views"] and all(p in cell["views"][0] for p in MAPPING_PARTS)]
    if parted:
        print()
        print("mapping_ms in parts, medians over the cell's views (ms); the rest of mapping_ms is "
              "the fruit mask, the cloud and the self-filter; the last column is the median of "
              "each view's shape completion in all, completion + refit:")
        print()
        print("| scenario | planner | mapping | " +
              " | ".join(p[len("mapping_"):-3] for p in MAPPING_PARTS) + " | completion + refit |")
        print("|---|---|---|" + "---|" * (len(MAPPING_PARTS) + 1))
        for (scenario, planner), cell in parted:
            views = cell["views"]
            medians = ["%.1f" % statistics.median(float(v[c]) for v in views)
                       for c in ["mapping_ms"] + MAPPING_PARTS]
            medians.append("%.1f" % statistics.median(
                float(v["mapping_completion_ms"]) + float(v["mapping_refit_ms"]) for v in views))
            print("| %s | %s | %s |" % (scenario, planner, " | ".join(medians)))
    print()
    print("Each views.csv column summed over the complete trials (s): " +
          ", ".join("%s %.1f" % (k, x) for k, x in sorted(sums.items(), key=lambda kx: -kx[1])))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
