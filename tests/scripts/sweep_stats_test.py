#!/usr/bin/python3
"""Tests of scripts/sweep_stats.py and `sweep.py aggregate`: the Wilson interval and quantiles
against known values, and aggregation that reports missing and corrupt results by path, counts
them and never fails with a traceback."""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import sweep_stats  # noqa: E402

SWEEP = os.path.join(ROOT, "scripts", "sweep.py")


class StatsTest(unittest.TestCase):
    def test_wilson_interval_matches_published_values(self):
        # Newcombe (1998), Stat. Med. 17:857, Table I, method 3 (Wilson, no continuity
        # correction): the five worked examples.
        for k, n, lo, hi in [(81, 263, 0.2553, 0.3662), (15, 148, 0.0624, 0.1605),
                             (0, 20, 0.0, 0.1611), (1, 29, 0.0061, 0.1718),
                             (29, 29, 0.8830, 1.0)]:
            got = sweep_stats.wilson(k, n)
            self.assertAlmostEqual(got[0], lo, places=4, msg=(k, n))
            self.assertAlmostEqual(got[1], hi, places=4, msg=(k, n))
        self.assertTrue(all(math.isnan(v) for v in sweep_stats.wilson(0, 0)))

    def test_quantile_interpolates_and_ignores_missing_values(self):
        self.assertEqual(sweep_stats.quantile([3, 1, 2, None, math.nan], 0.5), 2)
        self.assertAlmostEqual(sweep_stats.quantile(list(range(11)), 0.9), 9.0)
        self.assertAlmostEqual(sweep_stats.quantile([0.0, 1.0], 0.9), 0.9)
        self.assertTrue(math.isnan(sweep_stats.quantile([None], 0.5)))


class AggregateTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        episodes = []
        for i in range(6):
            cond = "calm" if i < 3 else "push"
            episodes.append({"episode": f"ep{i:05d}", "condition": cond,
                             "cell": {} if cond == "calm" else {"g": i % 2},
                             "seed": i, "params": {"g": i % 2} if cond == "push" else {}})
        manifest = {"sweep": {"name": "t", "grid": ["g"], "conditions": [
            {"name": "calm", "description": ""}, {"name": "push", "description": ""}]},
            "episodes": episodes}
        self.write("manifest.json", json.dumps(manifest))
        ok = {"success": True, "outcome": "turned", "grasp_position_error_m": 0.002, "seed": 0}
        self.write("runs/ep00000/metrics.json", json.dumps(ok))
        self.write("runs/ep00001/metrics.json", '{"success": true, "outc')  # truncated
        self.write("runs/ep00002/metrics.json", "[1, 2]")                  # not an object
        self.write("runs/ep00003/metrics.json", json.dumps(
            {"success": False, "outcome": "timeout", "grasp_position_error_m": None}))
        self.write("runs/ep00004/metrics.json", json.dumps(dict(ok, grasp_position_error_m=0.004)))
        # ep00005: never ran

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, rel, text):
        path = os.path.join(self.dir, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            f.write(text)

    def aggregate(self):
        return subprocess.run([sys.executable, SWEEP, "aggregate", self.dir],
                              capture_output=True, text=True)

    def test_missing_and_corrupt_results_are_reported_and_counted(self):
        r = self.aggregate()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertIn(os.path.join(self.dir, "runs", "ep00001", "metrics.json") + ": invalid JSON",
                      r.stderr)
        self.assertIn(os.path.join(self.dir, "runs", "ep00002", "metrics.json") +
                      ": expected a JSON object, got list", r.stderr)
        self.assertIn("3 of 6 episodes missing (2 unreadable)", r.stderr)
        with open(os.path.join(self.dir, "summary.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([r["status"] for r in rows],
                         ["finished", "unreadable", "unreadable", "finished", "finished",
                          "missing"])
        self.assertEqual(rows[0]["condition"], "calm")
        with open(os.path.join(self.dir, "summary_groups.csv")) as f:
            groups = {(g["condition"], g["cell"]): g for g in csv.DictReader(f)}
        calm = groups[("calm", "all")]
        self.assertEqual((calm["finished"], calm["unreadable"], calm["successes"]), ("1", "2", "1"))
        push = groups[("push", "all")]
        self.assertEqual((push["finished"], push["missing"], push["successes"]), ("2", "1", "1"))
        self.assertAlmostEqual(float(push["success_rate"]), 0.5)
        self.assertAlmostEqual(float(push["wilson_lo"]), sweep_stats.wilson(1, 2)[0])
        self.assertEqual(json.loads(push["outcomes"]), {"timeout": 1, "turned": 1})
        self.assertAlmostEqual(float(push["grasp_error_median_m"]), 0.004)
        self.assertIn(("push", "g=1"), groups)
        self.assertIn(("push", "g=0"), groups)
        self.assertNotIn(("calm", "g=0"), groups)
        # The table is printed and written for a README to quote.
        with open(os.path.join(self.dir, "summary.md")) as f:
            table = f.read()
        self.assertIn(table, r.stdout)
        self.assertIn("| push | all | 3 | 2 | 1 | 1/2 | 50% | 9%-91% | 4.0 / 4.0 | "
                      "timeout 1, turned 1 |", table)
        self.assertIn("| calm | all | 3 | 1 | 2 (2 unreadable) | 1/1 | 100% |", table)

    def test_aggregation_is_a_pure_function_of_the_results(self):
        self.aggregate()
        with open(os.path.join(self.dir, "summary.csv"), "rb") as f:
            first = f.read()
        self.aggregate()
        with open(os.path.join(self.dir, "summary.csv"), "rb") as f:
            self.assertEqual(first, f.read())

    def test_a_missing_or_corrupt_manifest_is_exit_two_with_its_path(self):
        os.remove(os.path.join(self.dir, "manifest.json"))
        r = self.aggregate()
        self.assertEqual(r.returncode, 2)
        self.assertIn("manifest.json: not found", r.stderr)
        self.write("manifest.json", '{"episodes": 3}')
        r = self.aggregate()
        self.assertEqual(r.returncode, 2)
        self.assertIn("not a sweep manifest", r.stderr)
        self.assertNotIn("Traceback", r.stderr)


if __name__ == "__main__":
    unittest.main()
