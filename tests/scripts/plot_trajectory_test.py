#!/usr/bin/python3
"""End to end: `valvesim run` of the perturbed scenario (the detection model, for speed), then
`plot.py trajectory` draws the paper-like figure from its outputs: a PNG of the paper size with
six panels, x, y, z (m) and roll, pitch, yaw (deg) against time (s), the demonstrations, the
DMP's desired pose and the reproduction in the legend, and the two pushes, the grasp, the turn
and the release marked where events.jsonl has them; a run that never reached is refused.

Usage: plot_trajectory_test.py VALVESIM_BINARY
"""
import json
import os
import struct
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PLOT = os.path.join(ROOT, "scripts", "plot.py")
SCENARIO = os.path.join(ROOT, "scenarios", "perturbed.json")
BINARY = None


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", head[16:24])


def events(run_dir, kind, phase=None):
    with open(os.path.join(run_dir, "events.jsonl")) as f:
        found = [json.loads(line) for line in f]
    return [e["t_s"] for e in found if e["type"] == kind and (phase is None or e.get("phase") == phase)]


class PlotTrajectoryTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.run_dir = os.path.join(cls.tmp.name, "run")
        subprocess.run([BINARY, "run", SCENARIO, "--set", "camera/mode=model", "-o", cls.run_dir,
                        "--no-progress"], check=True, stdout=subprocess.DEVNULL)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def plot(self, run_dir, name):
        out = os.path.join(self.tmp.name, name + ".png")
        describe = os.path.join(self.tmp.name, name + ".json")
        r = subprocess.run([sys.executable, PLOT, "trajectory", run_dir, "-o", out,
                            "--describe", describe], capture_output=True, text=True)
        return r, out, describe

    def test_six_panels_of_the_pose_of_E_in_V_with_the_task_marked(self):
        r, out, describe = self.plot(self.run_dir, "trajectory")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(describe) as f:
            drawn = json.load(f)
        self.assertEqual(png_size(out), (1432, 900))  # 7.16 x 4.5 in at 200 dpi
        self.assertEqual(tuple(drawn["size_px"]), png_size(out))
        self.assertGreater(os.path.getsize(out), 50000)
        self.assertEqual([a["ylabel"] for a in drawn["axes"]],
                         ["x (m)", "y (m)", "z (m)", "roll (deg)", "pitch (deg)", "yaw (deg)"])
        self.assertEqual([a["xlabel"] for a in drawn["axes"][3:]], ["time (s)"] * 3)
        self.assertGreaterEqual(drawn["font_pt"], 8)
        self.assertEqual(drawn["legend"], ["demonstrations (5)", "DMP desired", "reproduction",
                                           "push", "grasp", "turn", "release"])
        for axis in drawn["axes"]:
            self.assertEqual(axis["lines"], drawn["legend"])
        # The marks are the run's own events: the scenario's two pushes (12 s, 26 s), one grasp,
        # the turn and the release.
        self.assertEqual(drawn["marks"]["push"], events(self.run_dir, "perturbation_start"))
        self.assertEqual(len(drawn["marks"]["push"]), 2)
        self.assertAlmostEqual(drawn["marks"]["push"][0], 12.0, delta=0.01)
        for label, kind, phase in (("grasp", "grasp", None), ("turn", "task_phase", "turn"),
                                   ("release", "release", None)):
            self.assertEqual(drawn["marks"][label], events(self.run_dir, kind, phase))
            self.assertEqual(len(drawn["marks"][label]), 1, label)

    def test_a_run_that_never_reached_is_refused(self):
        early = os.path.join(self.tmp.name, "early")
        os.makedirs(early)
        with open(os.path.join(self.run_dir, "trajectory.csv")) as f:
            header, first = f.readline(), f.readline()
        for name in ("scenario.resolved.json", "events.jsonl"):
            with open(os.path.join(self.run_dir, name)) as src, \
                    open(os.path.join(early, name), "w") as dst:
                dst.write(src.read())
        with open(os.path.join(early, "trajectory.csv"), "w") as f:
            f.write(header + first)  # the first row only: waiting for the valve
        r, _, _ = self.plot(early, "early")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("the run never reached for the valve", r.stderr)
        self.assertNotIn("Traceback", r.stderr)


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
