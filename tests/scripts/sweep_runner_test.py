#!/usr/bin/python3
"""Tests of scripts/sweep_runner.py without valvesim: the Slurm array script runs every job line
exactly once however the lines are grouped into tasks (executed with bash, one task id at a
time, as Slurm would), the progress line and its ETA, and how a validation message is traced
back to the sweep file."""
import argparse
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import sweep_runner  # noqa: E402


class SbatchTest(unittest.TestCase):
    def run_array(self, n, max_array_size):
        with tempfile.TemporaryDirectory() as d:
            log = os.path.join(d, "ran.txt")
            lines = [f"echo {i} >> {log}" for i in range(n)]
            args = argparse.Namespace(out=os.path.join(d, "my sweep"),
                                      max_array_size=max_array_size)
            os.makedirs(args.out)
            script, tasks = sweep_runner.sbatch_script(args, lines)
            self.assertIn(f"#SBATCH --array=0-{tasks - 1}\n", script)
            self.assertIn("#SBATCH --job-name=valvesim-my_sweep\n", script)
            path = os.path.join(d, "array.sbatch")
            with open(path, "w") as f:
                f.write(script)
            for task in range(tasks):
                r = subprocess.run(["bash", path], env=dict(os.environ,
                                                             SLURM_ARRAY_TASK_ID=str(task)))
                self.assertEqual(r.returncode, 0)
            with open(log) as f:
                ran = [int(x) for x in f.read().split()]
            return tasks, ran

    def test_one_task_per_episode_up_to_the_array_limit(self):
        tasks, ran = self.run_array(7, 1000)
        self.assertEqual(tasks, 7)
        self.assertEqual(ran, list(range(7)))

    def test_episodes_are_grouped_beyond_the_array_limit(self):
        tasks, ran = self.run_array(23, 10)
        self.assertEqual(tasks, 8)  # 3 episodes per task, the last one 2
        self.assertEqual(sorted(ran), list(range(23)))

    def test_a_failing_line_fails_its_task_but_the_others_run(self):
        with tempfile.TemporaryDirectory() as d:
            log = os.path.join(d, "ran.txt")
            args = argparse.Namespace(out=d, max_array_size=1)
            script, _ = sweep_runner.sbatch_script(
                args, ["false", f"echo second >> {log}"])
            path = os.path.join(d, "a.sbatch")
            with open(path, "w") as f:
                f.write(script)
            r = subprocess.run(["bash", path], env=dict(os.environ, SLURM_ARRAY_TASK_ID="0"))
            self.assertEqual(r.returncode, 1)
            with open(log) as f:
                self.assertEqual(f.read(), "second\n")


class ProgressTest(unittest.TestCase):
    def test_counts_results_on_disk_and_extrapolates_the_eta(self):
        with tempfile.TemporaryDirectory() as d:
            ids = [f"ep{i:05d}" for i in range(4)]
            os.makedirs(os.path.join(d, "runs", "ep00000"))
            open(os.path.join(d, "runs", "ep00000", "metrics.json"), "w").close()
            p = sweep_runner.Progress(d, ids)
            self.assertTrue(p.line().startswith("1/4 episodes finished (25%), 0m00s elapsed"))
            os.makedirs(os.path.join(d, "runs", "ep00001"))
            open(os.path.join(d, "runs", "ep00001", "metrics.json"), "w").close()
            p.t0 -= 60.0  # one more finished in the last minute: two to go, two minutes
            self.assertEqual(p.line(), "2/4 episodes finished (50%), ETA 2m00s, 1m00s elapsed")
        self.assertEqual(sweep_runner.duration(3725), "1h02m")


class SourceTest(unittest.TestCase):
    def test_a_message_is_traced_to_the_longest_key_it_names(self):
        ep = {"params": {"perturbations": [], "perturbations/0/force_N": [1, 0, 0]},
              "source": {"perturbations": "/set/perturbations",
                         "perturbations/0/force_N": "/random/perturbations~10~1force_N"}}
        msg = "--set perturbations/0/force_N=[1, 0, 0]: /perturbations/0/force_N: no such field"
        self.assertEqual(sweep_runner.source_of(msg, ep), "/random/perturbations~10~1force_N")
        self.assertIsNone(sweep_runner.source_of("x.json: /task/valve_index: must be < 4", ep))


if __name__ == "__main__":
    unittest.main()
