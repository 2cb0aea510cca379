#!/usr/bin/python3
"""Parameter sweeps for valvesim: one job per episode, run in parallel, aggregated.

A sweep file (JSON; unknown keys, duplicate keys and NaN are errors) names a base scenario and
what varies. Every key of "set", "grid" and "random" is a JSON pointer into the resolved
scenario, passed to `valvesim run --set pointer=value`:

    {
      "name": "robustness",
      "base": "../scenarios/perturbed.json",      # relative to the sweep file
      "seed": 0,                                  # the sweep's seed for its random draws
      "seeds": {"start": 1, "count": 20},         # scenario seeds, or a list [1, 2, 3]
      "set": {"camera/mode": "model"},            # fixed overrides for every episode
      "grid": {"task/valve_index": [0, 1, 2, 3]}, # every combination (Cartesian product)
      "random": {                                 # drawn per episode (see below)
        "vehicle/initial_position_W_m/0": {"uniform": [-0.05, 0.05]},
        "task/valve_index": {"choice": [0, 1, 2, 3]},
        "sim/solver_iterations": {"integer": [20, 40]},
        "current/velocity_W_m_s": {"horizontal": [0.0, 0.2]}
      },
      "conditions": {                             # optional: named variants, aggregated apart
        "calm": {"description": "no push"},
        "push": {"set": {"perturbations/0/start_s": 12.0},
                 "random": {"perturbations/0/force_N": {"horizontal": [50, 150]}}}
      }
    }

Random specs: {"uniform": [lo, hi]} a float in [lo, hi); {"integer": [lo, hi]} an integer in
[lo, hi] inclusive; {"choice": [v1, v2, ...]} one of the values (any JSON); {"horizontal":
[min_norm, max_norm]} the vector [r cos(a), r sin(a), 0] with r uniform in [min_norm, max_norm]
and a uniform in [0, 2 pi) (random-direction pushes, impulses and currents in the x-y plane).
Each draw is seeded from the sweep seed, the condition, the grid cell, the scenario seed and the
key (SHA-256, portable), so adding a grid value, a seed, a condition or another random key never
changes any other episode's draws.

Conditions: each has its own optional "set", "grid", "random" (and "description"), merged over
the top-level sections (the condition's value wins); a key may appear in only one of set, grid
and random. Episodes are numbered in a fixed order: condition, then grid cell, then seed.

Before anything runs, the sweep file and every expanded episode are validated (`valvesim
validate` with the episode's overrides): a bad pointer or value is exit 2, naming the sweep
file, the key's place in it and valvesim's message. Limits: at most 100000 episodes.
An episode whose robot starts touching the panel is such an error too, unless the sweep says
"starts_in_contact": "skip" (default "refuse"): a range of starts that reaches into the panel
then runs the episodes whose start is free of contact, and records the others in
manifest.json ("not_run": valvesim's message, naming the touching parts) and in the summaries
(status not_run; a column of their count), in no success rate. Any other problem still stops
the sweep.

  sweep.py plan SWEEP -o DIR        validate; write DIR/jobs.txt (one shell command per
                                    episode) and DIR/manifest.json
  sweep.py run SWEEP -o DIR [--jobs N] [--resume] [--sshloginfile FILE] [--progress MODE]
                                    plan, run the episodes with GNU parallel (joblog in
                                    DIR/joblog.tsv), aggregate. --resume runs only the episodes
                                    without a finished result (the sweep must be unchanged)
  sweep.py slurm SWEEP -o DIR [--resume] [--submit [--wait]] [--sbatch-arg ARG]...
                                    plan and write DIR/sweep.sbatch, a Slurm job array (one
                                    episode per task; several per task beyond
                                    --max-array-size); --submit runs sbatch, --wait follows the
                                    job with a progress line and ETA, then aggregates
  sweep.py status DIR               how many episodes have finished, and the ETA
  sweep.py aggregate DIR            summary.csv (one row per episode), summary_groups.csv and
                                    summary.md (per condition and grid cell: success rate with
                                    its 95% Wilson interval, grasp error median and p90, outcome
                                    counts); a missing or corrupt metrics.json is reported by
                                    path and counted, never fatal

Progress (--progress): "bar" is GNU parallel's --bar (the default on a terminal), "lines" a
status line with the ETA every 30 s (the default otherwise), "none".

Interruption: Ctrl-C or SIGTERM to sweep.py stops GNU parallel, which stops the running episodes
(and if sweep.py is killed outright, parallel is told by the kernel and does the same); with
--wait, the Slurm job is cancelled. Each episode holds a lock (DIR/runs/.EPISODE.lock, flock)
while it runs, so a --resume, a second sweep or a Slurm task never runs an episode that is
still running elsewhere: that job is skipped with a message and stays unfinished.

The valvesim exit code 1 (task failed) is a result, not an error. Exit codes of sweep.py: 0 every
planned episode has a result, 1 some have not (see the message), 2 bad input, 128+N a signal.
"""
import argparse
import json
import os
import shlex
import shutil
import signal
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep_runner  # noqa: E402
from sweep_spec import SweepError, episodes, load_sweep  # noqa: E402,F401

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_BINARY = os.path.join(ROOT, "build", "release", "app", "valvesim")
LOCKED_EXIT = 75  # a job whose episode is locked by another process (EX_TEMPFAIL)


def job_line(binary, base, out_dir, ep):
    runs = os.path.join(os.path.abspath(out_dir), "runs")
    lock = os.path.join(runs, f".{ep['episode']}.lock")
    cmd = ["flock", "-n", "-E", str(LOCKED_EXIT), lock, binary, "run", base, "--seed",
           str(ep["seed"]), "--no-progress", "-o", os.path.join(runs, ep["episode"])]
    for key, value in ep["params"].items():
        cmd += ["--set", f"{key}={json.dumps(value)}"]
    # Exit 1 (task failed) is a result: only 2, 3, signals and a held lock fail the job.
    return (" ".join(shlex.quote(c) for c in cmd) + " >/dev/null; rc=$?; "
            f"[ $rc -eq {LOCKED_EXIT} ] && echo 'sweep: {ep['episode']} is running elsewhere "
            "(its lock is held): skipped' >&2; [ $rc -le 1 ]")


def manifest_doc(sweep, eps, skipped):
    conds = [{"name": c["name"], "description": c["description"]} for c in sweep["conditions"]]
    grid = []
    for c in sweep["conditions"]:
        grid += [k for k in c["grid"] if k not in grid]
    docs = []
    for ep in eps:
        doc = {k: ep[k] for k in ("episode", "condition", "cell", "seed", "params")}
        if ep["episode"] in skipped:
            doc["not_run"] = skipped[ep["episode"]]
        docs.append(doc)
    return {"sweep": {"name": sweep["name"], "description": sweep["description"],
                      "base": sweep["base"], "seed": sweep["seed"], "seeds": sweep["seeds"],
                      "grid": grid, "conditions": conds},
            "episodes": docs}


def plan(sweep, out_dir, binary, resume=False, skipped=None):
    """Writes DIR/jobs.txt (the episodes to run: not those in `skipped`, {id: why}) and
    DIR/manifest.json; returns the episodes (dicts) and a job line for each."""
    skipped = skipped or {}
    eps = list(episodes(sweep))
    doc = manifest_doc(sweep, eps, skipped)
    manifest_path = os.path.join(out_dir, "manifest.json")
    if resume and os.path.exists(manifest_path):
        old = sweep_runner.read_manifest(out_dir)
        if old["episodes"] != doc["episodes"]:
            raise SweepError(f"{manifest_path}: this folder was planned from a different sweep "
                             "(the episodes differ): use another -o, or run without --resume")
    os.makedirs(os.path.join(out_dir, "runs"), exist_ok=True)
    lines = [job_line(binary, sweep["base"], out_dir, ep) for ep in eps]
    write_atomic(os.path.join(out_dir, "jobs.txt"),
                 "".join(line + "\n" for ep, line in zip(eps, lines)
                         if ep["episode"] not in skipped))
    write_atomic(manifest_path, json.dumps(doc, indent=2) + "\n")
    return eps, lines


def write_atomic(path, text):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def prepare(args):
    """Loads and validates the sweep, plans it; returns (episodes, job lines, pending indices)."""
    sweep = load_sweep(args.sweep)
    skipped = validate_and_report(sweep, args.binary,
                                  getattr(args, "jobs", None) or os.cpu_count() or 1)
    eps, lines = plan(sweep, args.out, args.binary, resume=args.resume, skipped=skipped)
    runnable = [i for i, ep in enumerate(eps) if ep["episode"] not in skipped]
    pending = [i for i in runnable
               if not (args.resume and sweep_runner.finished(args.out, eps[i]["episode"]))]
    if args.resume:
        print(f"sweep: --resume: {len(runnable) - len(pending)} of {len(runnable)} episodes "
              "already have a result", file=sys.stderr)
    return eps, lines, pending


def validate_and_report(sweep, binary, jobs):
    """sweep_runner.validate over the sweep's episodes; says how many it skips, returns them."""
    eps = list(episodes(sweep))
    skipped = sweep_runner.validate(sweep, eps, binary, jobs)
    if skipped:
        print(f"sweep: {len(skipped)} of {len(eps)} episodes start with the robot touching the "
              "panel (\"starts_in_contact\": \"skip\"): recorded as not run, not counted in "
              "the success rates", file=sys.stderr)
    return skipped


def run(args):
    eps, lines, pending = prepare(args)
    if shutil.which("parallel") is None:
        raise SweepError("GNU parallel is not installed (Debian package 'parallel')")
    pending_file = os.path.join(args.out, "pending.txt")
    write_atomic(pending_file, "".join(lines[i] + "\n" for i in pending))
    joblog = os.path.join(args.out, "joblog.tsv")
    mode = sweep_runner.progress_mode(args.progress)
    cmd = ["parallel", "--will-cite", "--jobs", str(args.jobs),
           "--joblog", ("+" if args.resume else "") + joblog]
    if mode == "bar":
        cmd.append("--bar")
    if args.sshloginfile:
        cmd += ["--sshloginfile", args.sshloginfile]
    print(f"sweep: {len(pending)} episodes to run, {args.jobs} at a time", file=sys.stderr)
    progress = sweep_runner.Progress(args.out,
                                     sweep_runner.runnable(sweep_runner.read_manifest(args.out)))
    with open(pending_file) as jobs:
        rc = sweep_runner.run_child(cmd, stdin=jobs, progress=progress if mode == "lines" else None)
    if rc.signal:
        print(f"sweep: interrupted ({signal.Signals(rc.signal).name}): {progress.line()}; "
              "the rest runs with --resume", file=sys.stderr)
        return 128 + rc.signal
    return finish(args.out)


def finish(out_dir):
    sweep_runner.aggregate(out_dir)
    left = sweep_runner.unfinished(out_dir)
    if left:
        print(f"sweep: {len(left)} episodes have no result ({', '.join(left[:5])}"
              f"{', ...' if len(left) > 5 else ''}): see DIR/joblog.tsv and their messages "
              "above; `--resume` runs them", file=sys.stderr)
        return 1
    return 0


def slurm(args):
    eps, lines, pending = prepare(args)
    script, tasks = sweep_runner.sbatch_script(args, [lines[i] for i in pending])
    path = os.path.join(args.out, "sweep.sbatch")
    write_atomic(path, script)
    print(f"sweep: wrote {path}: {len(pending)} episodes in {tasks} array tasks", file=sys.stderr)
    if not args.submit:
        print(f"sweep: submit with: sbatch {path}", file=sys.stderr)
        return 0
    if not pending:
        return finish(args.out)
    job = sweep_runner.submit(path, args.sbatch_arg)
    print(f"sweep: submitted Slurm job {job}", file=sys.stderr)
    if not args.wait:
        print(f"sweep: follow it with: {sys.argv[0]} status {args.out}", file=sys.stderr)
        return 0
    progress = sweep_runner.Progress(args.out,
                                     sweep_runner.runnable(sweep_runner.read_manifest(args.out)))
    sig = sweep_runner.wait_for_slurm(job, progress, args.poll_s)
    if sig:
        return 128 + sig
    return finish(args.out)


def status(args):
    manifest = sweep_runner.read_manifest(args.out)
    progress = sweep_runner.Progress(args.out, sweep_runner.runnable(manifest))
    print(progress.line())
    return 0


def main(argv):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    for name in ("plan", "run", "slurm"):
        s = sub.add_parser(name)
        s.add_argument("sweep")
        s.add_argument("-o", "--out", required=True)
        s.add_argument("--binary", default=DEFAULT_BINARY, help="valvesim executable")
        s.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                       help="episodes (and validations) at a time")
        s.add_argument("--resume", action="store_true",
                       help="only the episodes without a finished result")
        if name == "run":
            s.add_argument("--sshloginfile", help="GNU parallel's machines (shared filesystem)")
            s.add_argument("--progress", choices=["auto", "bar", "lines", "none"], default="auto")
        if name == "slurm":
            s.add_argument("--submit", action="store_true", help="run sbatch")
            s.add_argument("--wait", action="store_true", help="with --submit: follow the job")
            s.add_argument("--sbatch-arg", action="append", default=[],
                           help="extra sbatch option, e.g. --sbatch-arg=--partition=short")
            s.add_argument("--max-array-size", type=int, default=1000,
                           help="Slurm's MaxArraySize - 1 (episodes are grouped beyond it)")
            s.add_argument("--poll-s", type=float, default=5.0, help="--wait's polling period")
    for name in ("status", "aggregate"):
        sub.add_parser(name).add_argument("out")
    args = p.parse_args(argv)
    if getattr(args, "jobs", 1) < 1:
        p.error("--jobs must be at least 1")
    try:
        if args.command == "plan":
            sweep = load_sweep(args.sweep)
            skipped = validate_and_report(sweep, args.binary, args.jobs)
            eps, _ = plan(sweep, args.out, args.binary, resume=args.resume, skipped=skipped)
            print(f"sweep: {len(eps) - len(skipped)} episodes in "
                  f"{os.path.join(args.out, 'jobs.txt')}", file=sys.stderr)
            return 0
        if args.command == "run":
            return run(args)
        if args.command == "slurm":
            return slurm(args)
        if args.command == "status":
            return status(args)
        sweep_runner.aggregate(args.out)
        return 0
    except SweepError as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
