#!/usr/bin/python3
"""Tests of scripts/sweep_spec.py: strict loading of sweep files, the expansion into episodes
(order, overrides, conditions, random specs and their seeding), and the job lines of plan."""
import json
import math
import os
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import sweep  # noqa: E402
import sweep_spec  # noqa: E402


class SweepSpecTest(unittest.TestCase):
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

    def expand(self, doc):
        return list(sweep_spec.episodes(sweep_spec.load_sweep(self.write(doc))))

    def test_grid_times_seeds_in_fixed_order(self):
        eps = self.expand({"base": "base.json", "seeds": {"start": 5, "count": 2},
                           "grid": {"a/x": [1, 2, 3]}, "set": {"camera/mode": "model"}})
        self.assertEqual(len(eps), 6)
        self.assertEqual([e["seed"] for e in eps], [5, 6, 5, 6, 5, 6])
        self.assertEqual([e["params"]["a/x"] for e in eps], [1, 1, 2, 2, 3, 3])
        self.assertTrue(all(e["params"]["camera/mode"] == "model" for e in eps))
        self.assertEqual([e["episode"] for e in eps[:2]], ["ep00000", "ep00001"])
        self.assertEqual(eps[2]["cell"], {"a/x": 2})

    def test_random_specs_are_reproducible_and_in_range(self):
        doc = {"base": "base.json", "seeds": {"start": 1, "count": 200}, "random": {
            "u": {"uniform": [-0.5, 0.5]}, "i": {"integer": [0, 3]},
            "c": {"choice": ["a", {"b": 1}, 7]}, "h": {"horizontal": [50.0, 150.0]}}}
        first = [e["params"] for e in self.expand(doc)]
        self.assertEqual(first, [e["params"] for e in self.expand(doc)])
        self.assertTrue(all(-0.5 <= p["u"] < 0.5 for p in first))
        self.assertEqual(sorted({p["i"] for p in first}), [0, 1, 2, 3])
        self.assertTrue(all(isinstance(p["i"], int) for p in first))
        self.assertEqual(len({json.dumps(p["c"]) for p in first}), 3)
        for p in first:
            x, y, z = p["h"]
            self.assertEqual(z, 0.0)
            self.assertTrue(50.0 - 1e-9 <= math.hypot(x, y) <= 150.0 + 1e-9)
        # Directions cover the circle: every quadrant is drawn.
        quadrants = {(p["h"][0] > 0, p["h"][1] > 0) for p in first}
        self.assertEqual(len(quadrants), 4)

    def test_adding_a_grid_value_a_seed_or_a_key_keeps_the_other_draws(self):
        doc = {"base": "base.json", "seeds": [1, 2], "grid": {"g": [10, 20]},
               "random": {"r": {"uniform": [0, 1]}}}
        before = {(e["cell"]["g"], e["seed"]): e["params"]["r"] for e in self.expand(doc)}
        doc["grid"]["g"] = [5, 10, 20, 30]
        doc["seeds"] = [1, 2, 3]
        doc["random"]["other"] = {"integer": [0, 9]}
        after = {(e["cell"]["g"], e["seed"]): e["params"]["r"] for e in self.expand(doc)}
        for key, value in before.items():
            self.assertEqual(after[key], value, key)
        self.assertEqual(len(set(after.values())), len(after))
        # The sweep seed changes every draw.
        doc["seed"] = 1
        moved = {(e["cell"]["g"], e["seed"]): e["params"]["r"] for e in self.expand(doc)}
        self.assertTrue(all(moved[k] != v for k, v in before.items()))

    def test_conditions_merge_over_the_top_level_and_number_in_file_order(self):
        eps = self.expand({
            "base": "base.json", "seeds": [1, 2], "set": {"camera/mode": "model", "k": 1},
            "random": {"r": {"uniform": [0, 1]}},
            "conditions": {
                "calm": {"description": "no push"},
                "push": {"set": {"k": 2}, "grid": {"g": [1, 2]},
                         "random": {"f": {"horizontal": [1, 2]}}}}})
        self.assertEqual([e["condition"] for e in eps], ["calm"] * 2 + ["push"] * 4)
        self.assertEqual([e["episode"] for e in eps][-1], "ep00005")
        self.assertEqual(eps[0]["params"]["k"], 1)
        self.assertNotIn("f", eps[0]["params"])
        self.assertEqual(eps[2]["params"]["k"], 2)
        self.assertEqual(eps[2]["params"]["camera/mode"], "model")
        self.assertIn("f", eps[2]["params"])
        self.assertIn("r", eps[2]["params"])
        self.assertEqual(eps[2]["source"]["f"], "/conditions/push/random/f")
        self.assertEqual(eps[2]["source"]["r"], "/random/r")
        # A condition's draws depend on its name: the two conditions draw differently.
        self.assertNotEqual(eps[0]["params"]["r"], eps[2]["params"]["r"])

    def test_plan_writes_one_locked_command_per_episode(self):
        s = sweep_spec.load_sweep(self.write({"base": "base.json", "seeds": [1, 2],
                                              "grid": {"g": ["a b", "c"]}}))
        out = os.path.join(self.dir, "out")
        eps, _ = sweep.plan(s, out, "/bin/valvesim")
        self.assertEqual(len(eps), 4)
        with open(os.path.join(out, "jobs.txt")) as f:
            jobs = f.read().splitlines()
        self.assertEqual(len(jobs), 4)
        self.assertIn("--seed 2", jobs[1])
        self.assertIn("--set 'g=\"a b\"'", jobs[0])
        self.assertIn(os.path.join(out, "runs", "ep00003"), jobs[3])
        self.assertTrue(jobs[0].startswith("flock -n -E 75 "), jobs[0])
        self.assertIn(os.path.join(out, "runs", ".ep00000.lock"), jobs[0])
        with open(os.path.join(out, "manifest.json")) as f:
            manifest = json.load(f)
        self.assertEqual([e["episode"] for e in manifest["episodes"]],
                         ["ep00000", "ep00001", "ep00002", "ep00003"])
        self.assertEqual(manifest["sweep"]["grid"], ["g"])

    def test_resume_refuses_a_folder_planned_from_another_sweep(self):
        out = os.path.join(self.dir, "out")
        sweep.plan(sweep_spec.load_sweep(self.write({"base": "base.json", "seeds": [1]})), out,
                   "/bin/valvesim")
        changed = sweep_spec.load_sweep(self.write({"base": "base.json", "seeds": [1],
                                                    "set": {"k": 1}}))
        with self.assertRaises(sweep_spec.SweepError) as ctx:
            sweep.plan(changed, out, "/bin/valvesim", resume=True)
        self.assertIn("planned from a different sweep", str(ctx.exception))

    def test_errors_name_the_file_and_the_pointer(self):
        cases = [
            ("{", "invalid JSON at line 1"),
            ('{"base": "base.json", "seeds": [1], "seeds": [2]}', "duplicate key \"seeds\""),
            ('{"base": "base.json", "set": {"k": NaN}}', "NaN is not JSON"),
            ({"seeds": [1]}, "/base: missing"),
            ({"base": "nope.json"}, "/base: file not found"),
            ({"base": "base.json", "seeds": []}, "/seeds: expected"),
            ({"base": "base.json", "seeds": [-1]}, "/seeds: seeds must lie in [0, 2^64 - 1]"),
            ({"base": "base.json", "seeds": [2**64]}, "/seeds: seeds must lie"),
            ({"base": "base.json", "seeds": [True]}, "/seeds: expected"),
            ({"base": "base.json", "seeds": [1, 1]}, "/seeds: a seed repeats"),
            ({"base": "base.json", "seed": -3}, "/seed: expected an integer"),
            ({"base": "base.json", "grid": {"k": []}}, "/grid/k: expected a non-empty array"),
            ({"base": "base.json", "grid": []}, "/grid: expected an object"),
            ({"base": "base.json", "random": {"k": {"normal": [0, 1]}}}, "/random/k: expected"),
            ({"base": "base.json", "random": {"k": {"uniform": [1, 0]}}},
             "/random/k/uniform: expected lo <= hi"),
            ({"base": "base.json", "random": {"k": {"integer": [0, 1.5]}}},
             "/random/k/integer: expected [lo, hi], two integers"),
            ({"base": "base.json", "random": {"k": {"choice": []}}},
             "/random/k/choice: expected a non-empty array"),
            ({"base": "base.json", "random": {"k": {"horizontal": [-1, 1]}}},
             "/random/k/horizontal: expected min_norm >= 0"),
            ({"base": "base.json", "set": {"a=b": 1}}, "/set/a=b: a key must be"),
            ({"base": "base.json", "set": {"k": 1}, "grid": {"k": [1, 2]}},
             "/grid/k: the key \"k\" is given in both set and grid"),
            ({"base": "base.json", "conditions": {}}, "/conditions: expected a non-empty object"),
            ({"base": "base.json", "conditions": {"a": {"sett": {}}}},
             "/conditions/a/sett: unknown key"),
            ({"base": "base.json", "conditions": {"a/b": {"grid": {"x": 1}}}},
             "/conditions/a~1b/grid/x: expected a non-empty array"),
            ({"base": "base.json", "sead": 1}, "/sead: unknown key"),
            ({"base": "base.json", "starts_in_contact": "ignore"},
             "/starts_in_contact: expected \"refuse\""),
            ({"base": "base.json", "seeds": {"count": 100001}}, "/seeds/count: must be <= 100000"),
            ({"base": "base.json", "seeds": {"count": 1000}, "grid": {"a": list(range(101))}},
             "expands to 101000 episodes, more than the limit"),
        ]
        for doc, message in cases:
            with self.subTest(doc=doc):
                with self.assertRaises(sweep_spec.SweepError) as ctx:
                    sweep_spec.load_sweep(self.write(doc))
                self.assertIn("sweep.json", str(ctx.exception))
                self.assertIn(message, str(ctx.exception))

    def test_every_problem_is_reported_at_once(self):
        with self.assertRaises(sweep_spec.SweepError) as ctx:
            sweep_spec.load_sweep(self.write({"base": "base.json", "sead": 1,
                                              "grid": {"k": []}, "seeds": []}))
        text = str(ctx.exception)
        for part in ("/sead", "/grid/k", "/seeds"):
            self.assertIn(part, text)

    def test_cli_exits_two_on_bad_input_naming_the_pointer(self):
        import subprocess
        r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "sweep.py"), "plan",
                            self.write({"seeds": [1]}), "-o", os.path.join(self.dir, "o")],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("/base: missing", r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "o")))


if __name__ == "__main__":
    unittest.main()
