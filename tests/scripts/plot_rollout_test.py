#!/usr/bin/python3
"""End to end: valvesim learn, valvesim rollout, then plot.py rollout draws the rollout against
the demonstrations (found through the model's sources, or given), and refuses a file that is
not a model.

Usage: plot_rollout_test.py VALVESIM_BINARY
"""
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PLOT = os.path.join(ROOT, "scripts", "plot.py")
DEMOS = [os.path.join(ROOT, "scenarios", "demos", f"demo_0{k}.csv") for k in range(3)]
BINARY = None


class PlotRolloutTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.model = os.path.join(self.dir, "model.json")
        self.rollout = os.path.join(self.dir, "rollout.csv")
        subprocess.run([BINARY, "learn", *DEMOS, "-o", self.model], check=True,
                       stdout=subprocess.DEVNULL)
        subprocess.run([BINARY, "rollout", self.model, "-o", self.rollout, "--dt", "0.2"],
                       check=True, stdout=subprocess.DEVNULL)

    def tearDown(self):
        self.tmp.cleanup()

    def plot(self, *extra):
        return subprocess.run([sys.executable, PLOT, "rollout", self.rollout, "--model", *extra],
                              capture_output=True, text=True)

    def test_plots_against_the_model_demonstrations(self):
        r = self.plot(self.model)
        self.assertEqual(r.returncode, 0, r.stderr)
        png = os.path.join(self.dir, "rollout.png")
        self.assertEqual(r.stdout.strip(), png)
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        out = os.path.join(self.dir, "given.png")
        r = self.plot(self.model, "--demos", DEMOS[0], "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.getsize(out) > 10000)

    def test_refuses_a_file_that_is_not_a_model(self):
        other = os.path.join(self.dir, "other.json")
        with open(other, "w") as f:
            f.write('{"format": "valvesim-scenario"}')
        r = self.plot(other)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("not a valvesim DMP model", r.stderr)


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
