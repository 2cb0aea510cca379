"""Running a planned sweep (used by scripts/sweep.py): validation of every episode with
`valvesim validate`, GNU parallel as a child that dies with us, Slurm submission and waiting,
progress with an ETA, and aggregation of the results (scripts/sweep_stats.py).
"""
import concurrent.futures
import ctypes
import json
import math
import os
import re
import shlex
import signal
import subprocess
import sys
import tempfile
import threading
import time

import sweep_stats
from sweep_spec import SweepError, read_json

PR_SET_PDEATHSIG = 1
MAX_REPORTED = 10  # validation problems printed in full; the rest are counted


# --- validation -------------------------------------------------------------------------------

def run_validate(cmd):
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
    except OSError as e:
        raise SweepError(f"cannot run {cmd[0]}: {e.strerror} (build valvesim, or pass --binary)")
    except subprocess.TimeoutExpired:
        raise SweepError(f"`{cmd[0]} validate` did not answer in an hour")
    return r


def validate_chunk(binary, base, chunk, tmp_dir, index):
    """Validates a list of episodes in one `valvesim validate --sets-file` process; returns
    {position in chunk: message}."""
    sets_file = os.path.join(tmp_dir, f"sets{index}.jsonl")
    with open(sets_file, "w", encoding="utf-8") as f:
        for ep in chunk:
            f.write(json.dumps([f"{k}={json.dumps(v)}" for k, v in ep["params"].items()]) + "\n")
    r = run_validate([binary, "validate", base, "--sets-file", sets_file])
    if r.returncode == 0:
        return {}
    problems = {}
    prefix = re.compile(re.escape(sets_file) + r":(\d+): (.*)")
    for line in (r.stdout + r.stderr).splitlines():
        m = prefix.search(line)
        if m:
            problems.setdefault(int(m.group(1)) - 1, []).append(m.group(2))
    if not problems:
        raise SweepError(f"valvesim validate failed (exit {r.returncode}): "
                         f"{(r.stderr or r.stdout).strip()[-2000:]}")
    return {k: "\n".join(v) for k, v in problems.items()}


def source_of(message, ep):
    """The sweep-file pointer of the override a valvesim message is about (the longest key
    whose pointer the message names), or None."""
    best = None
    for key in ep["params"]:
        pointer = "/" + key.lstrip("/")
        if f"{pointer}:" in message or f"{pointer}/" in message:
            if best is None or len(key) > len(best):
                best = key
    return ep["source"].get(best) if best else None


# What `valvesim validate` says of a scenario whose robot starts touching the panel
# (sim/initial_state.cpp); tests/scripts/sweep_run_test.py checks it against valvesim.
IN_CONTACT = "the initial state is in contact:"


def starts_in_contact(message):
    """True when every problem of an episode is its initial state touching the panel."""
    lines = [line for line in message.splitlines() if line.strip()]
    return bool(lines) and all(IN_CONTACT in line for line in lines)


def validate(sweep, eps, binary, jobs):
    """Validates the base scenario and every distinct set of overrides (in `jobs` processes);
    raises SweepError naming each bad key's place in the sweep file, before anything has run.
    With "starts_in_contact": "skip", an episode whose only problem is a start in contact is
    not an error: returns {episode id: valvesim's message} of those (else {})."""
    path = sweep["path"]
    r = run_validate([binary, "validate", sweep["base"]])
    if r.returncode != 0:
        raise SweepError(f"{path}: /base: the base scenario is invalid:\n"
                         f"{(r.stdout + r.stderr).strip()}")
    sharing = {}  # episodes by their overrides: seeds of one cell share them
    for ep in eps:
        sharing.setdefault(json.dumps(ep["params"], sort_keys=True), []).append(ep)
    todo = [group[0] for group in sharing.values()]
    size = max(1, math.ceil(len(todo) / max(1, jobs)))
    chunks = [todo[i:i + size] for i in range(0, len(todo), size)]
    with tempfile.TemporaryDirectory(prefix="sweep-validate-") as tmp:
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            found = list(pool.map(lambda ic: validate_chunk(binary, sweep["base"], ic[1], tmp,
                                                            ic[0]), enumerate(chunks)))
    failures = [(chunk[k], msg) for chunk, problems in zip(chunks, found)
                for k, msg in sorted(problems.items())]
    skipped = {}
    if sweep.get("starts_in_contact") == "skip":
        for ep, msg in failures:
            if starts_in_contact(msg):
                for same in sharing[json.dumps(ep["params"], sort_keys=True)]:
                    skipped[same["episode"]] = msg
        failures = [(ep, msg) for ep, msg in failures if not starts_in_contact(msg)]
    if failures:
        raise SweepError(invalid_report(path, failures, sharing, len(eps)))
    return skipped


def invalid_report(path, failures, sharing, total):
    """The message for invalid episodes: per sweep-file key, its first episode and message."""
    by_source = {}
    for ep, msg in failures:
        group = sharing[json.dumps(ep["params"], sort_keys=True)]
        by_source.setdefault(source_of(msg, ep) or "", []).append((group, msg))
    lines = []
    for source, items in list(by_source.items())[:MAX_REPORTED]:
        group, msg = items[0]
        ep = group[0]
        count = sum(len(g) for g, _ in items)
        who = f"episode {ep['episode']} (" + (f"condition {ep['condition']}, " if ep["condition"]
                                               else "") + f"seed {ep['seed']})"
        more = f" and {count - 1} more episodes are" if count > 1 else " is"
        lines.append(f"{path}: {source or '(the combination of overrides)'}: {who}{more} "
                     "invalid:\n    " + msg.replace("\n", "\n    "))
    if len(by_source) > MAX_REPORTED:
        lines.append(f"... and {len(by_source) - MAX_REPORTED} more keys with problems")
    bad = sum(len(sharing[json.dumps(ep["params"], sort_keys=True)]) for ep, _ in failures)
    return f"{bad} of {total} episodes are invalid; nothing was run:\n" + "\n".join(lines)


# --- results ----------------------------------------------------------------------------------

def read_manifest(out_dir):
    path = os.path.join(out_dir, "manifest.json")
    if not os.path.exists(path):
        raise SweepError(f"{path}: not found (plan the sweep first: sweep.py plan/run/slurm)")
    doc = read_json(path)
    if not (isinstance(doc, dict) and isinstance(doc.get("episodes"), list) and
            all(isinstance(e, dict) and {"episode", "seed", "params"} <= set(e)
                for e in doc["episodes"])):
        raise SweepError(f"{path}: not a sweep manifest (expected {{\"sweep\": ..., "
                         "\"episodes\": [...]}}): plan the sweep again")
    return doc


def finished(out_dir, episode):
    path = os.path.join(out_dir, "runs", episode, "metrics.json")
    return sweep_stats.read_metrics(path)[0] == "finished"


def runnable(manifest):
    """The ids of the episodes planned to run (not those recorded as not run)."""
    return [e["episode"] for e in manifest["episodes"] if "not_run" not in e]


def unfinished(out_dir):
    return [e for e in runnable(read_manifest(out_dir)) if not finished(out_dir, e)]


def aggregate(out_dir):
    manifest = read_manifest(out_dir)
    rows, param_keys, metric_keys, problems = sweep_stats.collect(out_dir, manifest)
    for p in problems:
        print(f"sweep: {p}: counted as missing", file=sys.stderr)
    conditions = [c["name"] for c in manifest.get("sweep", {}).get("conditions", [])] or [""]
    named = conditions != [""]
    header = (["episode"] + (["condition"] if named else []) + ["seed"] + param_keys +
              ["status", "finished"] + metric_keys)
    write(out_dir, "summary.csv", sweep_stats.csv_text(header, rows))
    table = sweep_stats.groups(rows, conditions)
    write(out_dir, "summary_groups.csv",
          sweep_stats.csv_text(sweep_stats.GROUP_HEADER, sweep_stats.group_rows(table)))
    name = manifest.get("sweep", {}).get("name", "sweep")
    md = sweep_stats.markdown(table, f"sweep {name}: {len(rows)} episodes")
    write(out_dir, "summary.md", md)
    print(md, end="")
    missing = sum(1 for r in rows if r["status"] not in ("finished", "not_run"))
    if missing:
        print(f"sweep: {missing} of {len(rows)} episodes missing ({len(problems)} unreadable)",
              file=sys.stderr)
    return 0


def write(out_dir, name, text):
    path = os.path.join(out_dir, name)
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


# --- progress ---------------------------------------------------------------------------------

def progress_mode(requested):
    if requested != "auto":
        return requested
    return "bar" if sys.stderr.isatty() else "lines"


def duration(seconds):
    seconds = int(round(seconds))
    return f"{seconds // 3600}h{seconds // 60 % 60:02d}m" if seconds >= 3600 else \
        f"{seconds // 60}m{seconds % 60:02d}s"


class Progress:
    """Counts finished episodes on disk (whatever runs them) and extrapolates an ETA from the
    ones finished since it was made."""

    def __init__(self, out_dir, episode_ids):
        self.out_dir, self.ids = out_dir, episode_ids
        self.t0 = time.monotonic()
        self.done0 = self.done()

    def done(self):
        return sum(1 for e in self.ids if os.path.isfile(
            os.path.join(self.out_dir, "runs", e, "metrics.json")))

    def line(self):
        done, total = self.done(), len(self.ids)
        elapsed = time.monotonic() - self.t0
        text = f"{done}/{total} episodes finished ({100.0 * done / max(total, 1):.0f}%)"
        new = done - self.done0
        if new > 0 and done < total:
            text += f", ETA {duration((total - done) * elapsed / new)}"
        return text + f", {duration(elapsed)} elapsed"


def report_periodically(progress, stop, every_s=30.0):
    while not stop.wait(every_s):
        print(f"sweep: {progress.line()}", file=sys.stderr, flush=True)


# --- children ---------------------------------------------------------------------------------

def die_with_parent():
    """preexec_fn: the kernel sends SIGTERM to the child when this process dies (even by
    SIGKILL), so GNU parallel stops its episodes then too."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
    except OSError:
        pass


class ChildResult:
    def __init__(self, code, sig):
        self.code, self.signal = code, sig


def run_child(cmd, stdin=None, progress=None):
    """Runs cmd in our process group (a Ctrl-C reaches it too); SIGINT, SIGTERM or SIGHUP to us
    is passed on as SIGTERM, and we wait for it to stop its own children."""
    received = []
    child = subprocess.Popen(cmd, stdin=stdin, preexec_fn=die_with_parent)

    def forward(signum, _frame):
        received.append(signum)
        if child.poll() is None:
            child.send_signal(signal.SIGTERM)

    old = {s: signal.signal(s, forward) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    stop = threading.Event()
    reporter = None
    if progress:
        reporter = threading.Thread(target=report_periodically, args=(progress, stop), daemon=True)
        reporter.start()
    try:
        code = child.wait()
    finally:
        stop.set()
        for s, handler in old.items():
            signal.signal(s, handler)
    return ChildResult(code, received[0] if received else 0)


# --- Slurm ------------------------------------------------------------------------------------

def sbatch_script(args, lines):
    """The job array over `lines` (written to DIR/slurm_jobs.txt); returns (script, tasks)."""
    out = os.path.abspath(args.out)
    jobs_file = os.path.join(out, "slurm_jobs.txt")
    with open(jobs_file + ".tmp", "w", encoding="utf-8") as f:
        f.write("".join(line + "\n" for line in lines))
    os.replace(jobs_file + ".tmp", jobs_file)
    n = len(lines)
    per_task = max(1, math.ceil(n / max(1, args.max_array_size)))
    tasks = max(1, math.ceil(n / per_task))
    os.makedirs(os.path.join(out, "slurm"), exist_ok=True)
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", os.path.basename(out)) or "sweep"
    script = f"""#!/bin/bash
#SBATCH --job-name=valvesim-{name}
#SBATCH --array=0-{tasks - 1}
#SBATCH --cpus-per-task=1
#SBATCH --output={out}/slurm/%A_%a.log
# Array task k runs lines k*{per_task}+1 .. (k+1)*{per_task} of slurm_jobs.txt (one episode each).
rc=0
first=$(( SLURM_ARRAY_TASK_ID * {per_task} + 1 ))
for (( i = first; i < first + {per_task} && i <= {n}; i++ )); do
  cmd=$(sed -n "${{i}}p" {shlex.quote(jobs_file)})
  bash -c "$cmd" || rc=1
done
exit $rc
"""
    return script, tasks


def submit(script, extra):
    try:
        r = subprocess.run(["sbatch", "--parsable", *extra, script], capture_output=True,
                           text=True, timeout=120)
    except OSError as e:
        raise SweepError(f"cannot run sbatch: {e.strerror} (is Slurm's client installed?)")
    if r.returncode != 0:
        raise SweepError(f"sbatch refused {script}: {(r.stderr or r.stdout).strip()}")
    return r.stdout.strip().split(";")[0]


def slurm_tasks_left(job):
    r = subprocess.run(["squeue", "-h", "-r", "-j", job, "-o", "%i %T"], capture_output=True,
                       text=True, timeout=60)
    if r.returncode != 0:
        if "Invalid job id" in r.stderr:
            return 0
        raise SweepError(f"squeue failed: {r.stderr.strip()}")
    return len([line for line in r.stdout.splitlines() if line.strip()])


def wait_for_slurm(job, progress, poll_s):
    """Polls until no task of the job is queued or running, printing progress; cancels the
    job if we are interrupted. Returns the signal number that interrupted us, or 0."""
    received = []

    def cancel(signum, _frame):
        received.append(signum)

    old = {s: signal.signal(s, cancel) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    last = 0.0
    try:
        while not received and slurm_tasks_left(job) > 0:
            if time.monotonic() - last >= max(poll_s, 10.0):
                print(f"sweep: job {job}: {progress.line()}", file=sys.stderr, flush=True)
                last = time.monotonic()
            for _ in range(int(poll_s * 10)):
                if received:
                    break
                time.sleep(0.1)
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
    if received:
        subprocess.run(["scancel", job], timeout=60)
        print(f"sweep: interrupted: cancelled Slurm job {job}; {progress.line()}",
              file=sys.stderr)
        return received[0]
    print(f"sweep: job {job} done: {progress.line()}", file=sys.stderr)
    return 0
