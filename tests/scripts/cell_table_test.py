"""Tests of scripts/cell-table.py's --paired mode on two small synthetic experiment folders: the
differences are taken trial by trial, by id, over the trials both folders have.

run from the repository root: /usr/bin/python3 -m unittest tests/scripts/cell_table_test.py
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(
    os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
    "scripts",
    "cell-table.py",
)


def write_trial(experiment_dir, trial_id, accuracy):
    """A summary.json with every field cell-table.py reads; only the fitted accuracy varies."""
    trial_dir = os.path.join(experiment_dir, "trials", trial_id)
    os.makedirs(trial_dir)
    summary = {
        "status": "ok",
        "trial_id": trial_id,
        "scenario": "scenario1",
        "planner": "rvp",
        "views": 10,
        "plan_length_s": 120.0,
        "wall_time_s": 9.0,
        "fits": {"at_axis_max": 0},
        "timing": {"planning_mean_ms": 20.0},
        "clock_limited_searches": 0,
        "metrics": {
            "detected": 12,
            "mean_accuracy_fitted": accuracy,
            "mean_accuracy_mesh": 0.7,
            "chamfer_reconstruction_to_truth_mm": 2.0,
        },
    }
    with open(os.path.join(trial_dir, "summary.json"), "w") as f:
        json.dump(summary, f)


def accuracy_row(output):
    """The scenario1/rvp row of the fitted volume accuracy's table."""
    table = output.split("**volume accuracy, fitted GT (%)**")[1]
    return next(line for line in table.splitlines() if line.startswith("| scenario1 | rvp |"))


class PairedTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.reference = os.path.join(self.tmp.name, "reference")
        self.other = os.path.join(self.tmp.name, "other")
        for trial_id, accuracy in [("scenario1_rvp_s0", 0.50), ("scenario1_rvp_s1", 0.60),
                                   ("scenario1_rvp_s2", 0.70)]:
            write_trial(self.reference, trial_id, accuracy)
        # s0 differs by +5 points, s1 is the same, s2 is missing and s3 has no reference trial.
        for trial_id, accuracy in [("scenario1_rvp_s0", 0.55), ("scenario1_rvp_s1", 0.60),
                                   ("scenario1_rvp_s3", 0.10)]:
            write_trial(self.other, trial_id, accuracy)

    def tearDown(self):
        self.tmp.cleanup()

    def run_script(self, *args):
        done = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        return done.stdout

    def test_paired_columns_are_differences_over_the_trials_both_have(self):
        out = self.run_script("--paired", "--label", "ref=" + self.reference,
                              "--label", "other=" + self.other)
        # Differences +5.0 and 0.0: mean 2.5, standard deviation 3.54, SE 2.5.
        self.assertEqual(accuracy_row(out),
                         "| scenario1 | rvp | 60.0 ± 5.8 (n=3) | +2.5 ± 2.5 (n=2, 1 same) |")

    def test_without_paired_each_column_is_its_own_mean(self):
        out = self.run_script("--label", "ref=" + self.reference, "--label", "other=" + self.other)
        self.assertEqual(accuracy_row(out),
                         "| scenario1 | rvp | 60.0 ± 5.8 (n=3) | 41.7 ± 15.9 (n=3) |")


if __name__ == "__main__":
    unittest.main()
