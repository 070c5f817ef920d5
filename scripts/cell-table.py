#!/usr/bin/env python3
"""Mean ± standard error per cell (scenario x planner) over the seeds of one or more runner
outputs, side by side: one Markdown table per metric, one column per experiment.

usage: cell-table.py [--paired] [--label NAME=DIR]... DIR...
  e.g. cell-table.py --label paper=results/paper --label improvements=results/improvements

--paired: the first experiment is the reference, and each other column is the mean ± SE of the
trial-by-trial differences (other minus reference) over the trials both have by id (the same
scenario, planner and seed), with the number of pairs and of pairs whose value is the same.

Reads DIR/trials/*/summary.json. SE is the sample standard deviation over sqrt(n); n is the
number of trials with status ok in the cell (failed trials are counted and listed, not averaged).
A metric without a value in some trial (no fruit detected: no accuracy) is averaged over the
trials that have one, and its n says so. Trials whose summary.json records motion searches ended
by the wall-clock safety net are marked with †.
"""
import glob
import json
import math
import os
import sys

METRICS = [
    ("detected fruits", lambda s: s["metrics"]["detected"], 1.0, "%.1f"),
    ("volume accuracy, fitted GT (%)", lambda s: s["metrics"]["mean_accuracy_fitted"], 100.0, "%.1f"),
    ("volume accuracy, mesh GT (%)", lambda s: s["metrics"]["mean_accuracy_mesh"], 100.0, "%.1f"),
    ("Chamfer reconstruction→truth (mm)", lambda s: s["metrics"]["chamfer_reconstruction_to_truth_mm"], 1.0, "%.2f"),
    ("viewpoint planning time per iteration, mean (s)", lambda s: s["timing"]["planning_mean_ms"], 0.001, "%.3f"),
    ("views", lambda s: s["views"], 1.0, "%.1f"),
    ("plan length reached (s)", lambda s: s["plan_length_s"], 1.0, "%.1f"),
    ("fits ending at the 0.15 m axis bound, per trial", lambda s: (s.get("fits") or {}).get("at_axis_max"), 1.0, "%.1f"),
    ("trial wall time (s)", lambda s: s["wall_time_s"], 1.0, "%.1f"),
]


def clock_limited(s):
    return (s.get("clock_limited_searches") or 0) > 0


def mean_se(values):
    n = len(values)
    if n == 0:
        return None, None, 0
    m = sum(values) / n
    if n < 2:
        return m, None, n
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, sd / math.sqrt(n), n


def load(directory):
    cells = {}
    failed = []
    for path in sorted(glob.glob(os.path.join(directory, "trials", "*", "summary.json"))):
        with open(path) as f:
            s = json.load(f)
        if s.get("status") != "ok":
            failed.append(s.get("trial_id", path))
            continue
        cells.setdefault((s["scenario"], s["planner"]), []).append(s)
    return cells, failed


def paired_cell(reference, other, get, scale, spec):
    """Mean ± SE of other - reference over the trials of one cell that both have a value for."""
    by_id = {s["trial_id"]: s for s in reference}
    diffs, same = [], 0
    for s in other:
        r = by_id.get(s["trial_id"])
        if r is None or get(s) is None or get(r) is None:
            continue
        diffs.append(scale * (get(s) - get(r)))
        same += get(s) == get(r)
    m, se, n = mean_se(diffs)
    if m is None:
        return "n/a"
    sign = "+" if m >= 0 else "−"
    text = f"{sign}{spec % abs(m)}" + ("" if se is None else f" ± {spec % se}")
    return f"{text} (n={n}, {same} same)"


def main(argv):
    labels, dirs = [], []
    paired = False
    args = list(argv)
    while args:
        a = args.pop(0)
        if a == "--paired":
            paired = True
        elif a == "--label":
            name, _, d = args.pop(0).partition("=")
            labels.append(name)
            dirs.append(d)
        elif a.startswith("-"):
            print(__doc__.strip(), file=sys.stderr)
            return 2
        else:
            labels.append(os.path.basename(os.path.normpath(a)))
            dirs.append(a)
    if not dirs:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    runs = [load(d) for d in dirs]
    keys = sorted({k for cells, _ in runs for k in cells},
                  key=lambda k: (k[0], ["nbvsc", "rvp", "rvp_vpd"].index(k[1])
                                 if k[1] in ("nbvsc", "rvp", "rvp_vpd") else 9, k[1]))
    for title, get, scale, spec in METRICS:
        if paired:
            print(f"\n**{title}** ({labels[0]}: mean ± SE, n; the others: mean ± SE of their "
                  f"difference from {labels[0]}, trial by trial)\n")
        else:
            print(f"\n**{title}** (mean ± SE, n)\n")
        print("| scenario | planner | " + " | ".join(labels) + " |")
        print("|---|---|" + "---|" * len(labels))
        for key in keys:
            row = []
            for i, (cells, _) in enumerate(runs):
                trials = cells.get(key, [])
                if paired and i > 0:
                    row.append(paired_cell(runs[0][0].get(key, []), trials, get, scale, spec))
                    continue
                values = [scale * get(s) for s in trials if get(s) is not None]
                m, se, n = mean_se(values)
                mark = " †" if any(clock_limited(s) for s in trials) else ""
                if m is None:
                    row.append("n/a")
                elif se is None:
                    row.append(f"{spec % m} (n={n}){mark}")
                else:
                    row.append(f"{spec % m} ± {spec % se} (n={n}){mark}")
            print(f"| {key[0]} | {key[1]} | " + " | ".join(row) + " |")
    for label, (_, failed) in zip(labels, runs):
        if failed:
            print(f"\n{label}: {len(failed)} failed trials: {', '.join(failed)}")
    if any(clock_limited(s) for cells, _ in runs for ts in cells.values() for s in ts):
        print("\n† some trial of the cell had a motion search ended by the wall-clock safety net")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
