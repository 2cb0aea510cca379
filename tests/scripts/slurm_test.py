#!/usr/bin/python3
"""A real Slurm on localhost: starts munged, slurmctld and slurmd (Debian's packages) in a
temporary folder, on ports of their own, runs a small sweep as a Slurm job array through
`sweep.py slurm --submit --wait`, runs the same sweep with GNU parallel, and checks that the two
give the same bytes: every episode's outputs (but timing.json) and the aggregated summaries.
Then it interrupts a `--wait` and checks the job is cancelled and its episodes stop. The daemons
it started are stopped however the test ends; every wait has a timeout.

Usage: slurm_test.py VALVESIM_BINARY   (exit 77, "skipped", when not root or Slurm is missing)
"""
import filecmp
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SWEEP = os.path.join(ROOT, "scripts", "sweep.py")
DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue")
SKIP = 77
BINARY = None


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_until(predicate, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.2)
    raise TimeoutError(f"{what} within {timeout_s} s")


class LocalSlurm:
    """munged + slurmctld + slurmd on this host, everything under `root`; a context manager."""

    def __init__(self, root):
        self.root = root
        self.procs = []
        self.host = socket.gethostname().split(".")[0]
        self.conf = os.path.join(root, "slurm.conf")
        self.env = dict(os.environ, SLURM_CONF=self.conf)

    def path(self, *parts):
        return os.path.join(self.root, *parts)

    def start_munge(self):
        os.makedirs(self.path("munge", "run"))
        os.chmod(self.path("munge"), 0o700)
        os.chmod(self.path("munge", "run"), 0o755)
        key = self.path("munge", "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o400)
        self.socket = self.path("munge", "run", "munge.socket")
        self.spawn("munged", ["munged", "--foreground", "--force", f"--socket={self.socket}",
                              f"--key-file={key}", f"--pid-file={self.path('munge', 'pid')}",
                              f"--log-file={self.path('munge', 'log')}",
                              f"--seed-file={self.path('munge', 'seed')}"])
        wait_until(lambda: os.path.exists(self.socket), 20, "munged did not create its socket")

    def write_conf(self):
        for d in ("state", "spool", "log"):
            os.makedirs(self.path(d))
        conf = f"""ClusterName=valvesim{os.getpid()}
SlurmctldHost={self.host}(127.0.0.1)
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
AuthType=auth/munge
AuthInfo=socket={self.socket}
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation={self.path('state')}
SlurmdSpoolDir={self.path('spool')}
SlurmctldPidFile={self.path('slurmctld.pid')}
SlurmdPidFile={self.path('slurmd.pid')}
SlurmctldLogFile={self.path('log', 'slurmctld.log')}
SlurmdLogFile={self.path('log', 'slurmd.log')}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
ReturnToService=2
NodeName={self.host} NodeAddr=127.0.0.1 CPUs={os.cpu_count()} State=UNKNOWN
PartitionName=valvesim Nodes={self.host} Default=YES MaxTime=INFINITE State=UP
"""
        with open(self.conf, "w") as f:
            f.write(conf)

    def spawn(self, name, cmd):
        log = open(self.path(f"{name}.out"), "w")
        self.procs.append((name, subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT,
                                                  env=self.env, start_new_session=True), log))

    def idle(self):
        r = subprocess.run(["sinfo", "-h", "-N", "-o", "%t"], env=self.env, capture_output=True,
                           text=True, timeout=30)
        return r.returncode == 0 and r.stdout.strip() == "idle"

    def __enter__(self):
        try:
            self.start_munge()
            self.write_conf()
            self.spawn("slurmctld", ["slurmctld", "-D", "-f", self.conf])
            self.spawn("slurmd", ["slurmd", "-D", "-f", self.conf])
            wait_until(self.idle, 60, "the node did not come up idle")
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def logs(self):
        out = []
        for name in ("slurmctld.out", "slurmd.out", os.path.join("log", "slurmctld.log"),
                     os.path.join("log", "slurmd.log")):
            try:
                with open(self.path(name)) as f:
                    out.append(f"--- {name}\n" + f.read()[-3000:])
            except OSError:
                pass
        return "\n".join(out)

    def __exit__(self, *exc):
        for name, proc, log in reversed(self.procs):  # slurmd, slurmctld, then munged
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
                try:
                    proc.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait(timeout=15)
            log.close()
        self.procs = []
        return False


def outputs(folder):
    """Relative paths of the files to compare: everything but wall-clock timing and locks."""
    found = []
    for d, _, files in os.walk(folder):
        for name in files:
            if name != "timing.json" and not name.endswith(".lock"):
                found.append(os.path.relpath(os.path.join(d, name), folder))
    return sorted(found)


class SlurmTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="vs-slurm-")
        self.dir = self.tmp.name
        self.sweep = os.path.join(self.dir, "sweep.json")
        with open(self.sweep, "w") as f:
            json.dump({"name": "slurm", "base": os.path.join(ROOT, "scenarios", "perturbed.json"),
                       "seeds": [1, 2], "set": {"camera/mode": "model"},
                       "conditions": {
                           "calm": {"set": {"perturbations/0/force_N/1": 0}},
                           "push": {"random": {"perturbations/0/force_N": {
                               "horizontal": [40, 80]}}}}}, f)

    def tearDown(self):
        for pid in episode_pids(self.dir):  # only after a failure: episodes we started
            os.kill(pid, signal.SIGKILL)
        self.tmp.cleanup()

    def sweep_cmd(self, *args, env=None, timeout=600):
        return subprocess.run([sys.executable, SWEEP, *args, "--binary", BINARY],
                              capture_output=True, text=True, env=env, timeout=timeout)

    def test_a_job_array_equals_gnu_parallel_byte_for_byte(self):
        slurm_out = os.path.join(self.dir, "slurm")
        parallel_out = os.path.join(self.dir, "parallel")
        with LocalSlurm(os.path.join(self.dir, "cluster")) as cluster:
            t0 = time.monotonic()
            r = self.sweep_cmd("slurm", self.sweep, "-o", slurm_out, "--submit", "--wait",
                               "--poll-s", "1", env=cluster.env)
            slurm_s = time.monotonic() - t0
            self.assertEqual(r.returncode, 0, r.stderr + cluster.logs())
            self.interrupting_the_wait_cancels_the_job(cluster)
        self.assertIn("submitted Slurm job", r.stderr)
        self.assertIn("4/4 episodes finished", r.stderr)
        t0 = time.monotonic()
        r = self.sweep_cmd("run", self.sweep, "-o", parallel_out, "--jobs", "2")
        parallel_s = time.monotonic() - t0
        self.assertEqual(r.returncode, 0, r.stderr)
        print(f"[ measured ] 4 episodes: {slurm_s:.1f} s as a Slurm job array (with its "
              f"scheduling), {parallel_s:.1f} s with GNU parallel")
        a, b = os.path.join(slurm_out, "runs"), os.path.join(parallel_out, "runs")
        files = outputs(a)
        self.assertEqual(len([f for f in files if f.endswith("metrics.json")]), 4)
        self.assertEqual(files, outputs(b))
        for name in files:
            self.assertTrue(filecmp.cmp(os.path.join(a, name), os.path.join(b, name),
                                        shallow=False), f"{name} differs")
        for name in ("summary.csv", "summary_groups.csv", "summary.md"):
            self.assertTrue(filecmp.cmp(os.path.join(slurm_out, name),
                                        os.path.join(parallel_out, name), shallow=False), name)
        with open(os.path.join(slurm_out, "summary.md")) as f:
            table = f.read()
        self.assertIn("| calm | all | 2 | 2 | 0 |", table)
        self.assertIn("| push | all | 2 | 2 | 0 |", table)


    def interrupting_the_wait_cancels_the_job(self, cluster):
        """SIGTERM to `sweep.py slurm --wait` cancels the job: its episodes stop."""
        out = os.path.join(self.dir, "cancelled")
        slow = os.path.join(self.dir, "slow.json")
        with open(slow, "w") as f:  # a few seconds per episode: a 0.2 ms physics step
            json.dump({"base": os.path.join(ROOT, "scenarios", "nominal.json"), "seeds": [1, 2],
                       "set": {"camera/mode": "model", "sim/physics_dt_s": 0.0002}}, f)
        driver = subprocess.Popen([sys.executable, SWEEP, "slurm", slow, "-o", out, "--submit",
                                   "--wait", "--poll-s", "1", "--binary", BINARY],
                                  env=cluster.env, stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True)
        try:
            wait_until(lambda: len(episode_pids(out)) == 2, 60, "both episodes running")
            driver.send_signal(signal.SIGTERM)
            _, err = driver.communicate(timeout=60)
        finally:
            if driver.poll() is None:
                driver.kill()
        self.assertEqual(driver.returncode, 128 + signal.SIGTERM, err)
        self.assertIn("interrupted: cancelled Slurm job", err)
        wait_until(lambda: not episode_pids(out), 60, "the cancelled episodes stopped")
        # A cancelled job may show as completing (CG) for a moment; then the queue is empty.
        def queue_empty():
            r = subprocess.run(["squeue", "-h"], env=cluster.env, capture_output=True,
                               text=True, timeout=30)
            return r.stdout.strip() == ""
        wait_until(queue_empty, 60, "the cancelled job left the queue")


def episode_pids(marker):
    """PIDs of the valvesim processes whose command line names `marker` (an output folder)."""
    pids = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        if argv[0].endswith(b"valvesim") and any(marker.encode() in a for a in argv):
            pids.append(int(pid))
    return pids


def main():
    global BINARY
    BINARY = sys.argv.pop(1)
    if os.geteuid() != 0:
        print("slurm_test: skipped: the local Slurm needs root (CI runs the suite as root)")
        return SKIP
    missing = [d for d in DAEMONS if shutil.which(d) is None]
    if missing:
        print(f"slurm_test: skipped: {', '.join(missing)} not installed "
              "(scripts/debian-packages.txt: slurmctld slurmd slurm-client munge)")
        return SKIP
    result = unittest.main(exit=False).result
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
