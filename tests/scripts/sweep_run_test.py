#!/usr/bin/python3
"""End to end with the real executable: a small sweep run two at a time with GNU parallel gives,
episode for episode, the same bytes as run one at a time (every output but timing.json); bad
sweeps are refused before anything runs, naming the key; killing the driver stops its
episodes; a held episode lock is never run twice; --resume runs exactly what is missing.

plot.py sweep draws the summary of the real sweep.

Usage: sweep_run_test.py VALVESIM_BINARY
"""
import csv
import fcntl
import filecmp
import json
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SWEEP = os.path.join(ROOT, "scripts", "sweep.py")
PLOT = os.path.join(ROOT, "scripts", "plot.py")
BASE = os.path.join(ROOT, "scenarios", "perturbed.json")
BINARY = None


def outputs(run_dir):
    """Relative paths of every file under run_dir but timing.json (wall clock)."""
    found = []
    for folder, _, files in os.walk(run_dir):
        for name in files:
            if name != "timing.json":
                found.append(os.path.relpath(os.path.join(folder, name), run_dir))
    return sorted(found)


def episode_pids(marker):
    """PIDs of the valvesim processes whose command line names `marker` (our output folder)."""
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        if argv and argv[0].endswith(b"valvesim") and any(marker.encode() in a for a in argv):
            pids.append(int(pid))
    return pids


def held(lock_path):
    """Whether another process holds the episode's lock."""
    try:
        fd = os.open(lock_path, os.O_RDONLY)
    except OSError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return False
    except OSError:
        return True
    finally:
        os.close(fd)


class SweepRunTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        for pid in episode_pids(self.dir):  # only if a test failed half-way: our own episodes
            os.kill(pid, signal.SIGKILL)
        self.tmp.cleanup()

    def write(self, doc, name="sweep.json"):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            json.dump(doc, f)
        return path

    def sweep(self, *args, check=True):
        r = subprocess.run([sys.executable, SWEEP, *args, "--binary", BINARY],
                           capture_output=True, text=True, timeout=600)
        if check:
            self.assertEqual(r.returncode, 0, r.stderr)
        return r

    def test_parallel_and_sequential_sweeps_are_byte_identical(self):
        sweep = self.write({"name": "determinism", "base": BASE, "seeds": {"start": 1, "count": 2},
                            "grid": {"perturbations/0/force_N/1": [0, 120]},
                            "set": {"camera/mode": "model"}})
        parallel = os.path.join(self.dir, "parallel")
        sequential = os.path.join(self.dir, "sequential")
        r = self.sweep("run", sweep, "-o", parallel, "--jobs", "2")
        self.sweep("run", sweep, "-o", sequential, "--jobs", "1")
        runs = sorted(d for d in os.listdir(os.path.join(parallel, "runs")) if d.startswith("ep"))
        self.assertEqual(len(runs), 4)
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
        # The per-cell table: 2/2 in each cell, with its Wilson interval.
        self.assertIn("| all | perturbations/0/force_N/1=0 | 2 | 2 | 0 | 2/2 | 100% | 34%-100% |",
                      r.stdout)
        # plot.py sweep draws this summary: every episode as a point and their mean.
        for y in ("success", "rms_to_demo_mean_m"):
            png = os.path.join(self.dir, f"{y}.png")
            p = subprocess.run([sys.executable, PLOT, "sweep", parallel, "--x",
                                "perturbations/0/force_N/1", "--y", y, "-o", png],
                               capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(png, "rb") as f:
                head = f.read(24)
            self.assertEqual(head[:8], b"\x89PNG\r\n\x1a\n")
            self.assertEqual(struct.unpack(">II", head[16:24]), (780, 504))  # 6.5 x 4.2 in, 120 dpi
        # --resume after a complete sweep runs nothing.
        r = self.sweep("run", sweep, "-o", parallel, "--jobs", "2", "--resume")
        self.assertIn("4 of 4 episodes already have a result", r.stderr)
        self.assertIn("0 episodes to run", r.stderr)

    def test_a_bad_pointer_or_value_is_exit_two_before_anything_runs(self):
        cases = [
            ({"grid": {"vehicle/mas_kg": [90, 100]}}, "/grid/vehicle~1mas_kg",
             "/vehicle/mas_kg: no such field"),
            ({"random": {"vehicle/mass_kg": {"uniform": [-50, -10]}}},
             "/random/vehicle~1mass_kg", "/vehicle/mass_kg: expected a number in (0, 1e+06], got -"),
            ({"conditions": {"push": {"set": {"thruster_failures": [{"thruster": 9}]}}}},
             "/conditions/push/set/thruster_failures",
             "/thruster_failures/0/thruster: expected thruster < the number of vehicle.thrusters, "
             "got 9 of 5"),
        ]
        for extra, where, message in cases:
            with self.subTest(where=where):
                out = os.path.join(self.dir, "bad")
                sweep = self.write(dict({"base": BASE, "seeds": [1, 2],
                                         "set": {"camera/mode": "model"}}, **extra))
                r = self.sweep("run", sweep, "-o", out, check=False)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertIn(f"sweep.json: {where}: episode ep00000", r.stderr)
                self.assertIn(message, r.stderr)
                self.assertIn("nothing was run", r.stderr)
                self.assertNotIn("Traceback", r.stderr)
                self.assertFalse(os.path.exists(out), "no output before validation passes")

    def test_starts_in_contact_are_refused_or_recorded_as_not_run(self):
        # x 0.25 m toward the panel puts the arm's ready pose into it; x 0 is the nominal start.
        doc = {"base": BASE, "seeds": [1], "set": {"camera/mode": "model"},
               "grid": {"vehicle/initial_position_W_m/0": [0.25, 0.0]}}
        refused = os.path.join(self.dir, "refused")
        r = self.sweep("run", self.write(doc), "-o", refused, check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("the initial state is in contact: arm_wrist touches panel", r.stderr)
        self.assertIn("nothing was run", r.stderr)
        self.assertFalse(os.path.exists(refused))
        # Skipped: the start in contact is recorded, not run, and in no rate; the other runs.
        doc["starts_in_contact"] = "skip"
        out = os.path.join(self.dir, "skipped")
        r = self.sweep("run", self.write(doc), "-o", out, "--jobs", "2", "--progress", "none")
        self.assertIn("1 of 2 episodes start with the robot touching the panel", r.stderr)
        self.assertEqual(sorted(d for d in os.listdir(os.path.join(out, "runs"))
                                if d.startswith("ep")), ["ep00001"])
        with open(os.path.join(out, "manifest.json")) as f:
            eps = json.load(f)["episodes"]
        self.assertIn("arm_wrist touches panel", eps[0]["not_run"])
        self.assertNotIn("not_run", eps[1])
        with open(os.path.join(out, "summary.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([r["status"] for r in rows], ["not_run", "finished"])
        self.assertIn("touches panel", rows[0]["reason"])
        self.assertEqual(rows[1]["outcome"], "turned")
        self.assertIn("| all | vehicle/initial_position_W_m/0=0.25 | 1 | 1 | 0 | 0 | 0/0 | - | - |",
                      r.stdout)
        self.assertIn("| all | vehicle/initial_position_W_m/0=0.0 | 1 | 0 | 1 | 0 | 1/1 | 100% |",
                      r.stdout)
        status = subprocess.run([sys.executable, SWEEP, "status", out], capture_output=True,
                                text=True, timeout=60)
        self.assertIn("1/1 episodes finished", status.stdout)
        # --resume counts and runs the runnable episodes only.
        r = self.sweep("run", self.write(doc), "-o", out, "--jobs", "2", "--progress", "none",
                       "--resume")
        self.assertIn("1 of 1 episodes already have a result", r.stderr)
        self.assertIn("0 episodes to run", r.stderr)
        # A bad value is still an error with "skip": only a start in contact is skipped.
        doc["set"]["vehicle/mass_kg"] = -1
        r = self.sweep("run", self.write(doc), "-o", os.path.join(self.dir, "bad"), check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("/vehicle/mass_kg: expected a number", r.stderr)

    def slow_sweep(self, count):
        # Episodes of a few seconds each (a 0.2 ms physics step), to be caught while running.
        return self.write({"base": BASE, "seeds": {"start": 1, "count": count},
                           "set": {"camera/mode": "model", "sim/physics_dt_s": 0.0002}})

    def start(self, sweep, out, *extra):
        return subprocess.Popen([sys.executable, SWEEP, "run", sweep, "-o", out, "--jobs", "2",
                                 "--binary", BINARY, "--progress", "none", *extra],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def wait_running(self, out, episodes, timeout_s=60):
        """Until the episodes hold their locks and their valvesim processes run (flock takes the
        lock before it starts valvesim)."""
        locks = [os.path.join(out, "runs", f".{e}.lock") for e in episodes]
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if all(held(lock) for lock in locks) and len(episode_pids(out)) == len(episodes):
                return
            time.sleep(0.1)
        self.fail(f"episodes {episodes} did not start within {timeout_s} s")

    def assert_episodes_stop(self, out, timeout_s=15):
        deadline = time.monotonic() + timeout_s
        while episode_pids(out) and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertEqual(episode_pids(out), [], "episodes still running after the driver died")

    def test_killing_the_driver_stops_its_episodes(self):
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            with self.subTest(signal=sig.name):
                out = os.path.join(self.dir, f"killed_{sig.name}")
                driver = self.start(self.slow_sweep(4), out)
                self.wait_running(out, ["ep00000", "ep00001"])
                driver.send_signal(sig)
                _, err = driver.communicate(timeout=30)
                self.assertEqual(driver.returncode, -sig if sig == signal.SIGKILL else 128 + sig,
                                 err)
                self.assert_episodes_stop(out)
                if sig != signal.SIGKILL:
                    self.assertIn(f"interrupted ({sig.name})", err)
                    self.assertIn("the rest runs with --resume", err)

    def test_resume_never_runs_an_episode_that_is_still_running(self):
        sweep = self.write({"base": BASE, "seeds": [1, 2, 3], "set": {"camera/mode": "model"}})
        out = os.path.join(self.dir, "locked")
        self.sweep("plan", sweep, "-o", out)
        lock = os.path.join(out, "runs", ".ep00001.lock")
        with open(lock, "w") as f:  # ep00001 "is running" elsewhere: we hold its lock
            fcntl.flock(f, fcntl.LOCK_EX)
            r = self.sweep("run", sweep, "-o", out, "--jobs", "2", "--resume", check=False)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("ep00001 is running elsewhere (its lock is held): skipped", r.stderr)
        self.assertIn("1 episodes have no result (ep00001)", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "runs", "ep00001")))
        self.assertTrue(os.path.exists(os.path.join(out, "runs", "ep00002", "metrics.json")))
        with open(os.path.join(out, "runs", "ep00000", "metrics.json"), "rb") as f:
            first = f.read()
        # Released: --resume runs exactly the missing episode and leaves the others alone.
        r = self.sweep("run", sweep, "-o", out, "--jobs", "2", "--resume")
        self.assertIn("2 of 3 episodes already have a result", r.stderr)
        self.assertIn("1 episodes to run", r.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "runs", "ep00001", "metrics.json")))
        with open(os.path.join(out, "runs", "ep00000", "metrics.json"), "rb") as f:
            self.assertEqual(first, f.read())


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
