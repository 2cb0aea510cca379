#!/usr/bin/python3
"""Tests of scripts/sweep.py's planning: episode order, overrides, seeds, and its errors."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import sweep  # noqa: E402


class SweepPlanTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        with open(os.path.join(self.dir, "base.json"), "w") as f:
            f.write("{}")

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, doc):
        path = os.path.join(self.dir, "sweep.json")
        with open(path, "w") as f:
            f.write(json.dumps(doc) if isinstance(doc, dict) else doc)
        return path

    def test_grid_times_seeds_in_fixed_order(self):
        s = sweep.load_sweep(self.write({
            "base": "base.json", "seeds": {"start": 5, "count": 2},
            "grid": {"a/x": [1, 2, 3]}, "set": {"camera/mode": "model"}}))
        eps = list(sweep.episodes(s))
        self.assertEqual(len(eps), 6)
        self.assertEqual([e[1] for e in eps], [5, 6, 5, 6, 5, 6])
        self.assertEqual([e[2]["a/x"] for e in eps], [1, 1, 2, 2, 3, 3])
        self.assertTrue(all(e[2]["camera/mode"] == "model" for e in eps))
        self.assertEqual(eps[0][0], "ep00000")

    def test_random_ranges_are_reproducible_and_in_range(self):
        doc = {"base": "base.json", "seeds": [1, 2, 3],
               "random": {"v/x": {"uniform": [-0.5, 0.5]}}}
        first = [e[2]["v/x"] for e in sweep.episodes(sweep.load_sweep(self.write(doc)))]
        again = [e[2]["v/x"] for e in sweep.episodes(sweep.load_sweep(self.write(doc)))]
        self.assertEqual(first, again)
        self.assertEqual(len(set(first)), 3)
        self.assertTrue(all(-0.5 <= v <= 0.5 for v in first))

    def test_plan_writes_one_command_per_episode(self):
        s = sweep.load_sweep(self.write({"base": "base.json", "seeds": [1, 2],
                                         "grid": {"g": ["a b", "c"]}}))
        out = os.path.join(self.dir, "out")
        self.assertEqual(sweep.plan(s, out, "/bin/valvesim"), 4)
        with open(os.path.join(out, "jobs.txt")) as f:
            jobs = f.read().splitlines()
        self.assertEqual(len(jobs), 4)
        self.assertIn("--seed 2", jobs[1])
        self.assertIn("--set 'g=\"a b\"'", jobs[0])
        self.assertIn(os.path.join(out, "runs", "ep00003"), jobs[3])

    def test_errors_name_the_file_and_the_key(self):
        cases = [
            ("{", "invalid JSON at line 1"),
            ({"seeds": [1]}, "/base: missing"),
            ({"base": "nope.json"}, "/base: file not found"),
            ({"base": "base.json", "seeds": []}, "/seeds: expected"),
            ({"base": "base.json", "grid": {"k": []}}, "/grid/k: expected a non-empty array"),
            ({"base": "base.json", "random": {"k": {"normal": [0, 1]}}}, "/random/k: expected"),
            ({"base": "base.json", "sead": 1}, "/sead: unknown key"),
        ]
        for doc, message in cases:
            with self.assertRaises(sweep.SweepError) as ctx:
                sweep.load_sweep(self.write(doc))
            self.assertIn("sweep.json", str(ctx.exception))
            self.assertIn(message, str(ctx.exception))

    def test_cli_exits_two_on_bad_input(self):
        rc = subprocess.call([sys.executable, os.path.join(ROOT, "scripts", "sweep.py"), "plan",
                              self.write({"seeds": [1]}), "-o", os.path.join(self.dir, "o")],
                             stderr=subprocess.DEVNULL)
        self.assertEqual(rc, 2)


if __name__ == "__main__":
    unittest.main()
