#!/usr/bin/python3
"""Tests of `scripts/plot.py sweep`: the series it draws (success rates with Wilson intervals,
NaN-aware means, one series per condition), the axis labels, and its errors."""
import csv
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import plot  # noqa: E402
import sweep_stats  # noqa: E402

PLOT = os.path.join(ROOT, "scripts", "plot.py")


class PlotSweepTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        rows = []
        for cond in ("calm", "push"):
            for force in (0, 100):
                for seed in (1, 2, 3):
                    failed = cond == "push" and force == 100 and seed == 3
                    rows.append({"episode": f"ep{len(rows):05d}", "condition": cond,
                                 "seed": seed, "perturbations/0/force_N/1": force,
                                 "status": "finished", "finished": True,
                                 "success": not failed,
                                 "rms_to_demo_mean_m": "" if failed else 0.01 * seed + force * 1e-4})
        rows.append({"episode": "ep99999", "condition": "push", "seed": 4,
                     "perturbations/0/force_N/1": 100, "status": "missing", "finished": False})
        with open(os.path.join(self.dir, "summary.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            for r in rows:
                w.writerow(r)

    def tearDown(self):
        self.tmp.cleanup()

    def test_series_per_condition_with_wilson_intervals_and_nan_aware_means(self):
        rows = plot.sweep_rows(self.dir)
        self.assertEqual(len(rows), 12)  # the missing episode is left out
        success = plot.sweep_series(rows, "perturbations/0/force_N/1", "success")
        self.assertEqual(list(success), ["calm", "push"])
        p = success["push"][1]
        self.assertEqual((p["x"], p["n"], p["successes"]), (100.0, 3, 2))
        self.assertEqual((p["lo"], p["hi"]), sweep_stats.wilson(2, 3))
        metric = plot.sweep_series(rows, "perturbations/0/force_N/1", "rms_to_demo_mean_m")
        p = metric["push"][1]
        self.assertTrue(math.isnan(p["values"][2]))
        self.assertAlmostEqual(p["mean"], (0.01 + 0.02) / 2 + 0.01)  # the NaN left out
        self.assertAlmostEqual(metric["calm"][0]["mean"], 0.02)

    def test_axis_labels_carry_the_units_of_the_names(self):
        self.assertEqual(plot.axis_label("perturbations/0/force_N/1"),
                         "perturbations/0/force_N/1 [N]")
        self.assertEqual(plot.axis_label("rms_to_demo_mean_m"), "rms_to_demo_mean_m [m]")
        self.assertEqual(plot.axis_label("current/velocity_W_m_s/1"),
                         "current/velocity_W_m_s/1 [m/s]")
        self.assertEqual(plot.axis_label("grasp_orientation_error_deg"),
                         "grasp_orientation_error_deg [deg]")
        self.assertEqual(plot.axis_label("task/valve_index"), "task/valve_index")

    def test_the_command_writes_both_plots_and_names_a_missing_column(self):
        for y in ("success", "rms_to_demo_mean_m"):
            out = os.path.join(self.dir, f"{y}.png")
            r = subprocess.run([sys.executable, PLOT, "sweep", self.dir, "--x",
                                "perturbations/0/force_N/1", "--y", y, "-o", out],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(out, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        r = subprocess.run([sys.executable, PLOT, "sweep", self.dir, "--x", "nope"],
                           capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no column 'nope' in summary.csv", r.stderr)
        self.assertNotIn("Traceback", r.stderr)


if __name__ == "__main__":
    unittest.main()
