"""Tests of scripts/run-stats.py on a synthetic experiment folder of one trial: the mapping table's
last column is the median over views of each view's completion + refit, not the sum of the two
columns' medians.

run from the repository root: /usr/bin/python3 -m unittest tests/scripts/run_stats_test.py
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
    "run-stats.py",
)
STAGES = ["setup_ms", "planning_ms", "motion_planning_ms", "execution_ms", "render_ms",
          "mapping_ms", "evaluation_ms", "obstacles_ms"]
PARTS = ["mapping_outlier_filter_ms", "mapping_tsdf_ms", "mapping_occupancy_ms",
         "mapping_surface_ms", "mapping_completion_ms", "mapping_refit_ms"]


class RunStatsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        out = self.tmp.name
        trial = os.path.join(out, "trials", "scenario3_nbvsc_s0")
        os.makedirs(trial)
        with open(os.path.join(out, "status.csv"), "w") as f:
            f.write("index,id,scenario,planner,seed,status,wall_time_s,max_rss_mb,failure\n")
            f.write("0,scenario3_nbvsc_s0,scenario3,nbvsc,0,complete,1.0,300,\n")
        # Completion in the first view only, a refit in the second only: each column's median
        # is 0 ms, each view's completion + refit is 10, 10 and 0 ms, their median 10 ms.
        completion = [10, 0, 0]
        refit = [0, 10, 0]
        with open(os.path.join(trial, "views.csv"), "w") as f:
            f.write(",".join(["view", "branch"] + STAGES + PARTS) + "\n")
            for v in range(3):
                stages = [0, 1, 1, 1, 20, 30, 1, 1]
                parts = [1, 1, 5, 1, completion[v], refit[v]]
                row = [v, "home" if v == 0 else "nbv"] + stages + parts
                f.write(",".join(str(x) for x in row) + "\n")
        with open(os.path.join(trial, "summary.json"), "w") as f:
            json.dump({"wall_time_s": 1.0, "timing": {"after_last_view_ms": 0.0}}, f)

    def tearDown(self):
        self.tmp.cleanup()

    def test_completion_and_refit_is_the_median_of_each_views_sum(self):
        done = subprocess.run([sys.executable, SCRIPT, self.tmp.name], capture_output=True,
                              text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        table = done.stdout.split("mapping_ms in parts")[1]
        row = next(line for line in table.splitlines() if line.startswith("| scenario3 | nbvsc |"))
        self.assertEqual(row, "| scenario3 | nbvsc | 30.0 | 1.0 | 1.0 | 5.0 | 1.0 | 0.0 | 0.0 | 10.0 |")


if __name__ == "__main__":
    unittest.main()
