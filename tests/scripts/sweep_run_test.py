#!/usr/bin/python3
"""End to end: a small sweep run two at a time with GNU parallel gives, episode for episode, the
same bytes as the same sweep run one at a time (every output but timing.json), and aggregates.

Usage: sweep_run_test.py VALVESIM_BINARY
"""
import csv
import filecmp
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SWEEP = os.path.join(ROOT, "scripts", "sweep.py")
BINARY = None


def outputs(run_dir):
    """Relative paths of every file under run_dir but timing.json (wall clock)."""
    found = []
    for folder, _, files in os.walk(run_dir):
        for name in files:
            if name != "timing.json":
                found.append(os.path.relpath(os.path.join(folder, name), run_dir))
    return sorted(found)


class SweepRunTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.sweep = os.path.join(self.dir, "sweep.json")
        with open(self.sweep, "w") as f:
            json.dump({
                "name": "determinism",
                "base": os.path.join(ROOT, "scenarios", "perturbed.json"),
                "seeds": {"start": 1, "count": 2},
                "grid": {"perturbations/0/force_N/1": [0, 120]},
                "set": {"camera/mode": "model"},
            }, f)

    def tearDown(self):
        self.tmp.cleanup()

    def run_sweep(self, out, jobs):
        subprocess.run([sys.executable, SWEEP, "run", self.sweep, "-o", out, "--jobs", str(jobs),
                        "--binary", BINARY], check=True, capture_output=True, text=True)
        subprocess.run([sys.executable, SWEEP, "aggregate", out], check=True,
                       capture_output=True, text=True)

    def test_parallel_and_sequential_sweeps_are_byte_identical(self):
        parallel = os.path.join(self.dir, "parallel")
        sequential = os.path.join(self.dir, "sequential")
        self.run_sweep(parallel, 2)
        self.run_sweep(sequential, 1)
        runs = sorted(os.listdir(os.path.join(parallel, "runs")))
        self.assertEqual(len(runs), 4)
        self.assertEqual(runs, sorted(os.listdir(os.path.join(sequential, "runs"))))
        for run in runs:
            a = os.path.join(parallel, "runs", run)
            b = os.path.join(sequential, "runs", run)
            files = outputs(a)
            self.assertIn("metrics.json", files)
            self.assertIn("trajectory.csv", files)
            self.assertEqual(files, outputs(b))
            for name in files:
                self.assertTrue(filecmp.cmp(os.path.join(a, name), os.path.join(b, name),
                                            shallow=False), f"{run}/{name} differs")
        # The summary has one row per episode, and the pushes change the outcome's numbers.
        with open(os.path.join(parallel, "summary.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 4)
        self.assertTrue(all(r["outcome"] == "turned" for r in rows), rows)
        pushed = [float(r["rms_to_demo_mean_m"]) for r in rows
                  if float(r["perturbations/0/force_N/1"]) > 0]
        calm = [float(r["rms_to_demo_mean_m"]) for r in rows
                if float(r["perturbations/0/force_N/1"]) == 0]
        self.assertGreater(min(pushed), max(calm))


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
