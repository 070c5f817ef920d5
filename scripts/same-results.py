#!/usr/bin/env python3
"""Checks that trials rerun with a new build give the results of a committed run.

    python3 scripts/same-results.py REFERENCE_DIR NEW_DIR

Both folders are runner outputs (`nbvsc run` or `nbvsc run-trial`, with trials/<id>/). Every trial
of NEW_DIR that REFERENCE_DIR also has is compared, in the columns both have (a newer build may
add some): views.csv with its timing columns (`*_ms`) left out, fruits.csv and shapes.csv, and summary.json's `views`, `plan_length_s`,
`contacts`, `end_reason`, `metrics` and `fits` (its keys that both have). Prints one line per
trial and the first difference found; exits 1 when any trial differs, 2 when none could be
compared.

To rerun some trials of a committed run with the current build, e.g. its scenario-3 NBV-SC trial
of seed 0 (index 6 of results/paper_6fb6050/manifest.json):

    ./build/release/nbvsc run-trial --manifest results/paper_6fb6050/manifest.json --index 6 \\
        --out /tmp/new
    python3 scripts/same-results.py results/paper_6fb6050 /tmp/new
"""

import csv
import json
import os
import sys

SUMMARY_KEYS = ["views", "plan_length_s", "contacts", "end_reason", "metrics"]


def read_csv(path, drop_timing):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if drop_timing:
        rows = [{k: v for k, v in row.items() if not k.endswith("_ms")} for row in rows]
    return rows


def first_csv_difference(a, b):
    """The first difference in the columns both tables have (a newer build may add columns)."""
    if len(a) != len(b):
        return f"{len(a)} rows against {len(b)}"
    for i, (x, y) in enumerate(zip(a, b)):
        for key in x:
            if key in y and x[key] != y[key]:
                return f"row {i + 1}, {key}: {x[key]} against {y[key]}"
    return None


def compare_trial(ref_dir, new_dir):
    for name, drop in (("views.csv", True), ("fruits.csv", False), ("shapes.csv", False)):
        difference = first_csv_difference(
            read_csv(os.path.join(ref_dir, name), drop), read_csv(os.path.join(new_dir, name), drop)
        )
        if difference:
            return f"{name} {difference}"
    with open(os.path.join(ref_dir, "summary.json")) as f:
        ref = json.load(f)
    with open(os.path.join(new_dir, "summary.json")) as f:
        new = json.load(f)
    for key in SUMMARY_KEYS:
        if ref.get(key) != new.get(key):
            return f"summary.json {key}: {ref.get(key)} against {new.get(key)}"
    ref_fits, new_fits = ref.get("fits", {}), new.get("fits", {})
    for key in sorted(ref_fits.keys() & new_fits.keys()):
        if ref_fits[key] != new_fits[key]:
            return f"summary.json fits.{key}: {ref_fits[key]} against {new_fits[key]}"
    return None


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    ref_root, new_root = (os.path.join(d, "trials") for d in argv[1:])
    compared = differing = 0
    for trial in sorted(os.listdir(new_root)):
        ref_dir, new_dir = os.path.join(ref_root, trial), os.path.join(new_root, trial)
        if not os.path.exists(os.path.join(new_dir, "summary.json")):
            continue
        if not os.path.exists(os.path.join(ref_dir, "summary.json")):
            print(f"{trial}: not in the reference")
            continue
        compared += 1
        difference = compare_trial(ref_dir, new_dir)
        if difference:
            differing += 1
            print(f"{trial}: DIFFERS: {difference}")
        else:
            print(f"{trial}: same")
    print(f"{compared} trials compared, {differing} differ")
    if compared == 0:
        return 2
    return 1 if differing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
