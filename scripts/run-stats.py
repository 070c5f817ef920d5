#!/usr/bin/env python3
"""What an experiment run cost: per cell (scenario x planner), the trials' wall time (min /
median / max) and peak memory (max), from the runner's status.csv, plus the totals and, from
invocations.csv, the wall time of the runner invocations that ran them.

usage: run-stats.py DIR   (the --out folder of `nbvsc run`)
"""
import csv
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
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
