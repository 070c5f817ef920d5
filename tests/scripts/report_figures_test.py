"""Tests of scripts/report-figures.py: it draws every figure from a small synthetic report folder
(2 scenarios, 3 planners) as PNG and PDF, and exits with 2 when the report folder is missing.

run from the repository root: /usr/bin/python3 -m unittest tests/scripts/report_figures_test.py
(needs the Debian packages python3-matplotlib and python3-numpy)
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
    "report-figures.py",
)
FIGURES = ["curves", "planning_time", "fruit_accuracy"]
SCENARIOS = ["scenario1", "scenario2"]
PLANNERS = ["nbvsc", "rvp", "rvp_vpd"]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(str(cell) for cell in row) + "\n")


def write_report(report_dir):
    """A report folder with all five inputs, a handful of rows per scenario and planner."""
    curves = []
    fruits = []
    iterations = []
    paper = []
    for s, scenario in enumerate(SCENARIOS):
        for p, planner in enumerate(PLANNERS):
            for t in range(6):
                detected = min(t * (p + 1), 8 + s)
                curves.append([scenario, planner, "detected", t, 3, detected, "%.3g" % (0.3 * t)])
                if t == 0:
                    curves.append([scenario, planner, "mean_accuracy_fitted", t, 0, "", ""])
                else:
                    accuracy = 0.5 + 0.05 * t - 0.1 * p
                    se = "" if t == 1 else "1.5e-2"
                    n = 1 if t == 1 else 3
                    curves.append([scenario, planner, "mean_accuracy_fitted", t, n, accuracy, se])
            for seed in range(2):
                for fruit in range(4):
                    fitted = 0.9 - 0.15 * fruit - 0.05 * p
                    if fruit == 3 and seed == 1 and planner == "rvp":
                        fitted = -5.0  # a runaway fit, drawn clipped at -100 %
                    fruits.append([scenario, planner, seed, fruit, fitted, fitted + 0.02])
                for view in range(3):
                    planning_s = "%.4g" % (0.01 * (10**p) * (1 + 0.3 * view + 0.1 * seed))
                    iterations.append([scenario, planner, seed, view, view % 2, planning_s])
            if planner != "rvp_vpd":  # a planner without a paper value gets no marker
                paper.append(
                    ["planning_time", scenario, planner, 0.02 * 10**p, 0.001, "Table 2"]
                )
            paper.append(["detected", scenario, planner, 7, 0.5, "Table 1"])
    write_csv(
        os.path.join(report_dir, "curves.csv"),
        ["scenario", "planner", "metric", "t_s", "n", "mean", "se"],
        curves,
    )
    write_csv(
        os.path.join(report_dir, "fruit_accuracy.csv"),
        ["scenario", "planner", "seed", "fruit_id", "accuracy_fitted", "accuracy_mesh"],
        fruits,
    )
    write_csv(
        os.path.join(report_dir, "iterations.csv"),
        ["scenario", "planner", "seed", "view", "branch", "planning_s"],
        iterations,
    )
    write_csv(
        os.path.join(report_dir, "paper.csv"),
        ["metric", "scenario", "planner", "mean", "se", "source"],
        paper,
    )
    with open(os.path.join(report_dir, "meta.json"), "w") as f:
        json.dump(
            {
                "commit": "0123abc",
                "machine": "test machine",
                "date": "2024-01-01",
                "experiment": "synthetic",
                "trials": 2,
            },
            f,
        )


def run_script(*args):
    return subprocess.run(
        [sys.executable, SCRIPT, *args], capture_output=True, text=True, timeout=120
    )


class ReportFiguresTest(unittest.TestCase):
    def test_draws_every_figure_as_png_and_pdf(self):
        with tempfile.TemporaryDirectory() as report_dir:
            write_report(report_dir)
            result = run_script(report_dir)
            self.assertEqual(result.returncode, 0, result.stderr)
            printed = result.stdout.split()
            for name in FIGURES:
                for extension, signature in (("png", PNG_SIGNATURE), ("pdf", b"%PDF")):
                    path = os.path.join(report_dir, "figures", "%s.%s" % (name, extension))
                    self.assertIn(path, printed)
                    with open(path, "rb") as f:
                        self.assertEqual(f.read(len(signature)), signature, path)

    def test_missing_report_dir_exits_with_2(self):
        with tempfile.TemporaryDirectory() as parent:
            result = run_script(os.path.join(parent, "no-such-report"))
            self.assertEqual(result.returncode, 2)
            self.assertIn("not a directory", result.stderr)


if __name__ == "__main__":
    unittest.main()
