#!/usr/bin/env python3
"""Markdown table of trial summaries (summary.json files of `nbvsc trial`), one row per trial."""
import json
import sys


def main(paths):
    if not paths:
        print("usage: trial-table.py OUT/*/summary.json", file=sys.stderr)
        return 2
    print("| scenario | planner | seed | views | detected | volume accuracy (fitted / mesh) "
          "| Chamfer r→t / t→r mm | planning median ms (targeted) | contacts | wall s | end |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for path in paths:
        with open(path) as f:
            s = json.load(f)
        m, t = s["metrics"], s["timing"]
        targeted = (" (%.1f)" % t["targeted_planning_median_ms"]) if t["targeted_iterations"] else ""
        end = "budget" if s["end_reason"].startswith("budget") else s["end_reason"]
        print("| %s | %s | %d | %d | %d / %d | %.1f %% / %.1f %% | %.2f / %.2f | %.1f%s | %d | %.1f | %s |" % (
            s["scenario"], s["planner"], s["seed"], s["views"], m["detected"], m["fruits"],
            100 * m["mean_accuracy_fitted"], 100 * m["mean_accuracy_mesh"],
            m["chamfer_reconstruction_to_truth_mm"], m["chamfer_truth_to_reconstruction_mm"],
            t["planning_median_ms"], targeted, s["contacts"], s["wall_time_s"], end))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
