#!/usr/bin/python3
"""The regression gate as users run it (scripts/regress.py, the real executable): a worsened
controller gain makes `check` fail with the regressions in its table, while the committed
build passes (the test command runs `check` on the whole suite); `update` says what changed
and rewrites the baseline and the README's quoted results; the README quotes the baseline.

Usage: regress_test.py VALVESIM_BINARY
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import regress  # noqa: E402
import regress_readme  # noqa: E402

REGRESS = os.path.join(ROOT, "scripts", "regress.py")
BINARY = None
# A deliberately worse controller: the vehicle's body-velocity PID with its proportional gains
# halved (defaults 300, 300, 300 N/(m/s) and 100 N m/(rad/s)): the vehicle follows the
# controller's commands more loosely, the grasp and the path suffer.
WORSE = ["--set", "vehicle_control/velocity/kp=[150,150,150,50]"]


class RegressTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def regress(self, *args):
        return subprocess.run([sys.executable, REGRESS, *args, "--binary", BINARY, "-o",
                               os.path.join(self.dir, "out"), "--jobs", "2"],
                              capture_output=True, text=True, timeout=900)

    def test_a_worsened_gain_fails_the_gate(self):
        r = self.regress("check", "--only", "nominal,paper_pushes", *WORSE)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        lines = [l.split() for l in r.stdout.splitlines()]
        regressions = [l for l in lines if l and l[-1] == "REGRESSION"]
        self.assertTrue(regressions, r.stdout)
        self.assertEqual({l[0] for l in regressions}, {"nominal", "paper_pushes"}, r.stdout)
        self.assertIn("regressions in nominal, paper_pushes", r.stdout)
        header = r.stdout.splitlines()[0].split()
        self.assertEqual(header, ["scenario", "metric", "baseline", "now", "tolerance",
                                  "verdict"])

    def test_update_says_what_changed_and_a_check_against_it_passes(self):
        baseline = os.path.join(self.dir, "baseline.json")
        shutil.copy(regress.BASELINE, baseline)
        readme = os.path.join(self.dir, "README.md")
        shutil.copy(regress.README, readme)
        r = self.regress("update", "--only", "nominal", "--baseline", baseline,
                         "--readme", readme, *WORSE)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("what changed against the old baseline", r.stdout)
        self.assertIn("nominal", r.stdout)
        self.assertIn("wrote 1 model entries", r.stdout)
        with open(baseline) as f:
            new = json.load(f)
        with open(regress.BASELINE) as f:
            old = json.load(f)
        self.assertNotEqual(new["model"]["nominal"], old["model"]["nominal"])
        self.assertEqual(new["model"]["paper_pushes"], old["model"]["paper_pushes"])
        self.assertEqual(new["render"], old["render"])
        # The README's suite table now quotes the new nominal entry.
        with open(readme) as f:
            text = f.read()
        table_line = [l for l in text.splitlines() if l.startswith("| `nominal` |")][0]
        grasp_mm = new["model"]["nominal"]["grasp_position_error_m"] * 1000.0
        self.assertIn(f"{grasp_mm:.1f} mm", table_line)
        r = self.regress("check", "--only", "nominal", "--baseline", baseline, *WORSE)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("every metric is the same as the baseline's", r.stdout)

    def test_the_readme_quotes_the_committed_baseline(self):
        baseline = regress.load_baseline(regress.BASELINE)
        self.assertIn("nominal", baseline["render"])
        self.assertEqual(sorted(baseline["model"]), sorted(regress.suite(None)))
        problems = regress_readme.problems(regress.README, baseline, regress.descriptions())
        self.assertEqual(problems, [], "README.md disagrees with scripts/regress_baseline.json: "
                         "run scripts/regress.py update (and update --render)")

    def test_bad_input_is_exit_two(self):
        r = self.regress("check", "--only", "no_such_scenario")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--only: no scenario no_such_scenario", r.stderr)
        broken = os.path.join(self.dir, "broken.json")
        with open(broken, "w") as f:
            f.write("{")
        r = self.regress("check", "--only", "nominal", "--baseline", broken)
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot read the baseline", r.stderr)
        self.assertNotIn("Traceback", r.stderr)


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
