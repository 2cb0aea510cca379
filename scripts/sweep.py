#!/usr/bin/python3
"""Parameter sweeps for valvesim: one job per episode, run in parallel, aggregated to CSV.

A sweep file (JSON) names a base scenario and what varies:

    {
      "name": "push_strength",
      "base": "../scenarios/perturbed.json",       # relative to the sweep file
      "seeds": {"start": 1, "count": 20},          # or an explicit list [1, 2, 3]
      "grid": {                                    # every combination (a Cartesian product)
        "perturbations/0/force_N/1": [0, 20, 40, 60]
      },
      "random": {                                  # sampled per episode, seeded by the seed
        "vehicle/initial_position_W_m/0": {"uniform": [-0.05, 0.05]}
      },
      "set": {"camera/mode": "model"}              # fixed overrides for every episode
    }

Every key is a JSON pointer into the resolved scenario, passed to `valvesim run --set`.

  sweep.py plan SWEEP -o DIR            write DIR/jobs.txt (one shell command per episode)
  sweep.py run SWEEP -o DIR [--jobs N] [--resume] [--sshloginfile FILE]
                                        plan, then run the jobs with GNU parallel
                                        (joblog in DIR/joblog.tsv; --resume skips finished ones)
  sweep.py slurm SWEEP -o DIR           plan, and write DIR/sweep.sbatch (a Slurm job array)
  sweep.py aggregate DIR                DIR/summary.csv: one row per episode, its varied
                                        parameters and every metrics.json key; prints the
                                        success rate per grid cell

Episodes are numbered in a fixed order (grid cell, then seed), so a sweep is reproducible and
--resume is safe. The valvesim exit code 1 (task failed) is a result, not an error.
"""
import argparse
import csv
import itertools
import json
import os
import random
import shlex
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_BINARY = os.path.join(ROOT, "build", "release", "app", "valvesim")


class SweepError(Exception):
    pass


def load_sweep(path):
    try:
        with open(path) as f:
            sweep = json.load(f)
    except OSError as e:
        raise SweepError(f"{path}: cannot read: {e.strerror}")
    except json.JSONDecodeError as e:
        raise SweepError(f"{path}: invalid JSON at line {e.lineno}, column {e.colno}: {e.msg}")
    if not isinstance(sweep, dict):
        raise SweepError(f"{path}: expected an object at the top level")
    known = {"name", "base", "seeds", "grid", "random", "set", "description"}
    for key in sweep:
        if key not in known:
            raise SweepError(f"{path}: /{key}: unknown key (expected one of {sorted(known)})")
    if "base" not in sweep:
        raise SweepError(f"{path}: /base: missing (the base scenario file)")
    base = os.path.join(os.path.dirname(os.path.abspath(path)), sweep["base"])
    if not os.path.isfile(base):
        raise SweepError(f"{path}: /base: file not found: {base}")
    sweep["base"] = base
    sweep["seeds"] = parse_seeds(path, sweep.get("seeds", [1]))
    for section in ("grid", "random", "set"):
        if not isinstance(sweep.get(section, {}), dict):
            raise SweepError(f"{path}: /{section}: expected an object")
    for key, values in sweep.get("grid", {}).items():
        if not isinstance(values, list) or not values:
            raise SweepError(f"{path}: /grid/{key}: expected a non-empty array of values")
    for key, spec in sweep.get("random", {}).items():
        ok = (isinstance(spec, dict) and list(spec) == ["uniform"] and
              isinstance(spec["uniform"], list) and len(spec["uniform"]) == 2 and
              all(isinstance(v, (int, float)) for v in spec["uniform"]))
        if not ok:
            raise SweepError(f"{path}: /random/{key}: expected {{\"uniform\": [lo, hi]}}")
    return sweep


def parse_seeds(path, seeds):
    if isinstance(seeds, list) and seeds and all(isinstance(s, int) and s >= 0 for s in seeds):
        return seeds
    if isinstance(seeds, dict) and set(seeds) <= {"start", "count"} and "count" in seeds:
        start, count = seeds.get("start", 1), seeds["count"]
        if isinstance(start, int) and isinstance(count, int) and start >= 0 and count > 0:
            return list(range(start, start + count))
    raise SweepError(f"{path}: /seeds: expected a list of seeds or {{\"start\": S, \"count\": N}}")


def episodes(sweep):
    """Yields (episode_id, params) in a fixed order: grid cell major, seed minor."""
    grid = sweep.get("grid", {})
    keys = list(grid)
    index = 0
    for cell in itertools.product(*(grid[k] for k in keys)) if keys else [()]:
        for seed in sweep["seeds"]:
            params = dict(sweep.get("set", {}))
            params.update(zip(keys, cell))
            rng = random.Random(f"{seed}:{index}")
            for key, spec in sweep.get("random", {}).items():
                lo, hi = spec["uniform"]
                params[key] = lo + (hi - lo) * rng.random()
            yield f"ep{index:05d}", seed, params
            index += 1


def plan(sweep, out_dir, binary):
    os.makedirs(os.path.join(out_dir, "runs"), exist_ok=True)
    lines, manifest = [], []
    for episode, seed, params in episodes(sweep):
        run_dir = os.path.join(out_dir, "runs", episode)
        cmd = [binary, "run", sweep["base"], "--seed", str(seed), "--no-progress", "-o", run_dir]
        for key, value in params.items():
            cmd += ["--set", f"{key}={json.dumps(value)}"]
        # Exit 1 (task failed) is a result: only 2 and 3 fail the job.
        lines.append(" ".join(shlex.quote(c) for c in cmd) + " >/dev/null; rc=$?; [ $rc -le 1 ]")
        manifest.append({"episode": episode, "seed": seed, "params": params})
    write_atomic(os.path.join(out_dir, "jobs.txt"), "\n".join(lines) + "\n")
    write_atomic(os.path.join(out_dir, "manifest.json"),
                 json.dumps({"sweep": sweep, "episodes": manifest}, indent=2) + "\n")
    return len(lines)


def write_atomic(path, text):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def run(args):
    sweep = load_sweep(args.sweep)
    n = plan(sweep, args.out, args.binary)
    if shutil.which("parallel") is None:
        raise SweepError("GNU parallel is not installed (Debian package 'parallel')")
    cmd = ["parallel", "--will-cite", "--jobs", str(args.jobs), "--joblog",
           os.path.join(args.out, "joblog.tsv")]
    if args.resume:
        cmd.append("--resume")
    if args.sshloginfile:
        cmd += ["--sshloginfile", args.sshloginfile]
    print(f"sweep: {n} episodes, {args.jobs} at a time", file=sys.stderr)
    with open(os.path.join(args.out, "jobs.txt")) as jobs:
        rc = subprocess.call(cmd, stdin=jobs)
    aggregate(args.out)
    return 0 if rc == 0 else 3


def slurm(args):
    sweep = load_sweep(args.sweep)
    n = plan(sweep, args.out, args.binary)
    script = f"""#!/bin/bash
#SBATCH --job-name=valvesim-{sweep.get('name', 'sweep')}
#SBATCH --array=1-{n}
#SBATCH --cpus-per-task=1
#SBATCH --output={os.path.abspath(args.out)}/slurm-%A_%a.log
# One episode per array task: line $SLURM_ARRAY_TASK_ID of jobs.txt.
cmd=$(sed -n "${{SLURM_ARRAY_TASK_ID}}p" {shlex.quote(os.path.abspath(os.path.join(args.out, 'jobs.txt')))})
eval "$cmd"
"""
    write_atomic(os.path.join(args.out, "sweep.sbatch"), script)
    print(f"sweep: wrote {os.path.join(args.out, 'sweep.sbatch')} for {n} episodes; "
          f"submit with: sbatch {os.path.join(args.out, 'sweep.sbatch')}", file=sys.stderr)
    return 0


def aggregate(out_dir):
    manifest_path = os.path.join(out_dir, "manifest.json")
    try:
        with open(manifest_path) as f:
            manifest = json.load(f)
    except OSError:
        raise SweepError(f"{manifest_path}: not found (run `sweep.py plan` first)")
    rows, param_keys, metric_keys = [], [], []
    for ep in manifest["episodes"]:
        row = {"episode": ep["episode"], "seed": ep["seed"]}
        for k, v in ep["params"].items():
            row[k] = v
            if k not in param_keys:
                param_keys.append(k)
        metrics_path = os.path.join(out_dir, "runs", ep["episode"], "metrics.json")
        row["finished"] = os.path.isfile(metrics_path)
        if row["finished"]:
            with open(metrics_path) as f:
                for k, v in json.load(f).items():
                    if k == "seed":
                        continue
                    row[k] = v
                    if k not in metric_keys:
                        metric_keys.append(k)
        rows.append(row)
    header = ["episode", "seed"] + param_keys + ["finished"] + metric_keys
    tmp = os.path.join(out_dir, f"summary.csv.tmp{os.getpid()}")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header, extrasaction="ignore")
        w.writeheader()
        for row in rows:
            w.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in header})
    os.replace(tmp, os.path.join(out_dir, "summary.csv"))
    report(rows, list(manifest["sweep"].get("grid", {})))
    return 0


def report(rows, grid_keys):
    cells = {}
    for row in rows:
        key = tuple(json.dumps(row.get(k)) for k in grid_keys)
        cells.setdefault(key, []).append(row)
    for key, cell in cells.items():
        done = [r for r in cell if r["finished"]]
        ok = sum(1 for r in done if r.get("success") is True)
        label = ", ".join(f"{k}={v}" for k, v in zip(grid_keys, key)) or "all"
        rate = f"{100.0 * ok / len(done):.0f}%" if done else "-"
        print(f"{label}: {ok}/{len(done)} succeeded ({rate}), {len(cell) - len(done)} not run")


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    for name in ("plan", "run", "slurm"):
        s = sub.add_parser(name)
        s.add_argument("sweep")
        s.add_argument("-o", "--out", required=True)
        s.add_argument("--binary", default=DEFAULT_BINARY, help="valvesim executable")
        if name == "run":
            s.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
            s.add_argument("--resume", action="store_true")
            s.add_argument("--sshloginfile")
    s = sub.add_parser("aggregate")
    s.add_argument("out")
    args = p.parse_args(argv)
    try:
        if args.command == "plan":
            n = plan(load_sweep(args.sweep), args.out, args.binary)
            print(f"sweep: {n} episodes in {os.path.join(args.out, 'jobs.txt')}", file=sys.stderr)
            return 0
        if args.command == "run":
            return run(args)
        if args.command == "slurm":
            return slurm(args)
        return aggregate(args.out)
    except SweepError as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
