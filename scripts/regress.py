#!/usr/bin/python3
"""The regression gate: runs the scenario suite (scenarios/suite/*.json) and compares every
scenario with its committed baseline (scripts/regress_baseline.json).

  regress.py check  [--render] [--only NAMES] [--set POINTER=VALUE]... [-o DIR] [--jobs N]
      Runs the suite in parallel (the detection model, camera.mode "model", unless --render),
      prints a table (scenario, metric, baseline, now, tolerance, verdict) of every metric that
      differs (--all: every metric) and exits 1 on a regression: an outcome or success that
      changed, a metric worse than its baseline by more than its tolerance, a trajectory that
      moved away from the baseline's, a scenario without a baseline or one that did not run.
  regress.py update [--render] [--only NAMES] [--set ...] [-o DIR] [--jobs N] [--no-readme]
      Runs the same, says what changed against the old baseline, and rewrites the baseline's
      entries for the scenarios run (and the README's suite table and worked example).
  regress.py calibrate [--render] [--only NAMES] [--offsets 1e-9,-1e-9,...]
      Runs the suite with the vehicle's start moved by each tiny offset (a stand-in for the
      last-bit changes a refactor makes) and prints, per metric, the largest change it caused
      beside the tolerance: the evidence the tolerances are sized from.
  regress.py tolerances
      The tolerances and why each is what it is.

--only takes scenario names separated by commas (e.g. nominal,paper_pushes). --set is passed to
every `valvesim run`, after the gate's own camera.mode override. Exit codes: 0 pass, 1
regression, 2 bad input (a scenario or the baseline is unreadable, valvesim rejects an input).
Run folders are kept in DIR/MODE/SCENARIO (default out/regress).
"""
import argparse
import concurrent.futures
import csv
import glob
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regress_compare as rc  # noqa: E402
import regress_readme  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUITE = os.path.join(ROOT, "scenarios", "suite")
BASELINE = os.path.join(ROOT, "scripts", "regress_baseline.json")
README = os.path.join(ROOT, "README.md")
DEFAULT_BINARY = os.path.join(ROOT, "build", "release", "app", "valvesim")


class GateError(Exception):
    pass


def suite(only):
    files = sorted(glob.glob(os.path.join(SUITE, "*.json")))
    names = [os.path.splitext(os.path.basename(f))[0] for f in files]
    if not only:
        return dict(zip(names, files))
    wanted = [n for n in only.split(",") if n]
    unknown = [n for n in wanted if n not in names]
    if unknown:
        raise GateError(f"--only: no scenario {', '.join(unknown)} in {SUITE} "
                        f"(there are: {', '.join(names)})")
    return {n: f for n, f in zip(names, files) if n in wanted}


def descriptions():
    out = {}
    for name, path in suite(None).items():
        try:
            with open(path) as f:
                out[name] = json.load(f).get("description", "")
        except (OSError, ValueError) as e:
            raise GateError(f"{path}: cannot read: {e}")
    return out


def nominal_events(args, entries):
    """The rendered nominal run's events.jsonl, when this invocation ran it."""
    if not args.render or "nominal" not in entries:
        return None
    return os.path.join(args.out, "render", "nominal", "events.jsonl")


def run_one(binary, name, scenario, out_dir, sets):
    """Runs one scenario; returns (entry, None) or (None, problem)."""
    cmd = [binary, "run", scenario, "-o", out_dir, "--no-progress"]
    for s in sets:
        cmd += ["--set", s]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    except OSError as e:
        raise GateError(f"cannot run {binary}: {e.strerror} (build valvesim, or pass --binary)")
    except subprocess.TimeoutExpired:
        return None, "did not finish in 30 min"
    if r.returncode not in (0, 1):
        return None, f"valvesim exited {r.returncode}: {(r.stderr or r.stdout).strip()[-2000:]}"
    try:
        with open(os.path.join(out_dir, "metrics.json")) as f:
            metrics = json.load(f)
        with open(os.path.join(out_dir, "trajectory.csv")) as f:
            rows = [{k: float(v) for k, v in row.items()}
                    for row in csv.DictReader(line for line in f if not line.startswith("#"))]
    except (OSError, ValueError) as e:
        return None, f"cannot read its outputs in {out_dir}: {e}"
    return rc.entry_from_run(metrics, rows), None


def run_suite(args, scenarios, extra_sets=()):
    """Runs the scenarios in parallel; returns {name: entry} and {name: problem}."""
    mode = "render" if args.render else "model"
    sets = [f"camera/mode={mode}"] + list(extra_sets) + list(args.set)
    out_root = os.path.join(args.out, mode)
    print(f"regress: running {len(scenarios)} scenarios ({mode} camera), {args.jobs} at a time",
          file=sys.stderr, flush=True)
    entries, problems = {}, {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run_one, args.binary, n, f, os.path.join(out_root, n), sets): n
                   for n, f in scenarios.items()}
        for fut in concurrent.futures.as_completed(futures):
            name = futures[fut]
            entry, problem = fut.result()
            if problem:
                problems[name] = problem
            else:
                entries[name] = entry
    return entries, problems


def load_baseline(path):
    if not os.path.exists(path):
        return {"model": {}, "render": {}}
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        raise GateError(f"{path}: cannot read the baseline: {e}")
    if not (isinstance(doc, dict) and isinstance(doc.get("model"), dict) and
            isinstance(doc.get("render"), dict)):
        raise GateError(f"{path}: not a baseline (expected {{\"model\": ..., \"render\": ...}})")
    return doc


def compare_all(baseline, mode, entries, problems):
    rows = []
    for name in sorted(set(entries) | set(problems)):
        if name in problems:
            rows.append(rc.Row(name, "run", None, None, None, "ERROR"))
            continue
        rows += rc.compare(name, baseline[mode].get(name), entries[name])
    return rows


def report(rows, problems, show_all):
    print(rc.table(rows, show_all=show_all) if any(
        show_all or r.verdict != "same" for r in rows) else "regress: every metric is the same "
        "as the baseline's")
    for name, problem in sorted(problems.items()):
        print(f"regress: {name}: {problem}", file=sys.stderr)


def check(args):
    scenarios = suite(args.only)
    baseline = load_baseline(args.baseline)
    entries, problems = run_suite(args, scenarios)
    mode = "render" if args.render else "model"
    rows = compare_all(baseline, mode, entries, problems)
    events = nominal_events(args, entries)
    if events and not args.set:
        for quoted, expected in regress_readme.problems(args.readme, baseline, descriptions(),
                                                        events):
            rows.append(rc.Row("README.md", "quoted", quoted.strip(), expected.strip(), "exact",
                               "CHANGED"))
    report(rows, problems, args.all)
    failed = [r for r in rows if r.failed]
    better = [r for r in rows if r.verdict == "better"]
    names = sorted({r.scenario for r in failed})
    print(f"regress: {len(scenarios)} scenarios ({mode} camera): "
          + (f"{len(failed)} regressions in {', '.join(names)}" if failed else "no regression")
          + (f"; {len(better)} metrics better than the baseline by more than their tolerance "
             "(`regress.py update` to keep them)" if better else ""))
    return 1 if failed else 0


def update(args):
    scenarios = suite(args.only)
    baseline = load_baseline(args.baseline)
    entries, problems = run_suite(args, scenarios)
    if problems:
        report([], problems, False)
        raise GateError("not updating the baseline: some scenarios did not run")
    mode = "render" if args.render else "model"
    rows = compare_all(baseline, mode, entries, {})
    changed = [r for r in rows if r.verdict != "same"]
    if changed:
        print("regress: what changed against the old baseline:")
        print(rc.table(changed))
    if not args.only:
        removed = sorted(set(baseline[mode]) - set(entries))
        for name in removed:
            print(f"regress: {name}: removed from the baseline (no such scenario any more)")
            del baseline[mode][name]
    baseline[mode].update(entries)
    baseline["note"] = ("Written by scripts/regress.py update; see `regress.py tolerances` and "
                        "the README's regression section.")
    write_baseline(args.baseline, baseline)
    print(f"regress: wrote {len(entries)} {mode} entries to {args.baseline} "
          f"({len(changed)} metrics changed)")
    if not args.no_readme:
        if regress_readme.rewrite(args.readme, baseline, descriptions(),
                                  nominal_events(args, entries)):
            print(f"regress: updated the suite table and the worked example in {args.readme}")
    return 0


def write_baseline(path, doc):
    ordered = {"note": doc.get("note", ""),
               "model": dict(sorted(doc["model"].items())),
               "render": dict(sorted(doc["render"].items()))}
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(compact_json(ordered) + "\n")
    os.replace(tmp, path)


def compact_json(doc):
    """Indented JSON with every innermost array of numbers on one line: a trajectory sample
    per line, so that a rebaseline's diff reads as what moved."""
    text = json.dumps(doc, indent=1)
    return re.sub(r"\[\s*((?:-?[\d.eE+-]+|null)(?:,\s*(?:-?[\d.eE+-]+|null))*)\s*\]",
                  lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]", text)


def start_x(path):
    """The scenario's initial vehicle x (vehicle.initial_position_W_m[0]; default 0 m)."""
    with open(path) as f:
        doc = json.load(f)
    return doc.get("vehicle", {}).get("initial_position_W_m", [0.0])[0]


def calibrate(args):
    """Re-runs each scenario with its start moved by tiny offsets; prints, per scenario and
    metric, the largest change from the unmoved run."""
    scenarios = suite(args.only)
    offsets = [float(x) for x in args.offsets.split(",")]
    reference, problems = run_suite(args, scenarios)
    if problems:
        report([], problems, False)
        raise GateError("calibration needs every scenario to run")
    worst = {n: {m: 0.0 for m in rc.GATED} for n in scenarios}
    flips = []
    base_out = args.out
    for k, dx in enumerate(offsets):
        args.out = os.path.join(base_out, f"offset{k}")
        for name, path in scenarios.items():
            sets = [f"vehicle/initial_position_W_m/0={start_x(path) + dx!r}"]
            entries, problems = run_suite(args, {name: path}, sets)
            if problems:
                report([], problems, False)
                raise GateError("calibration needs every scenario to run")
            for row in rc.compare(name, reference[name], entries[name]):
                if row.metric in ("outcome", "success") and row.verdict != "same":
                    flips.append(f"{name} (offset {dx} m): {row.metric} {row.base} -> {row.now}")
                if row.metric in worst[name] and row.now is not None and row.base is not None:
                    d = row.now if row.metric == "trajectory_rms_m" else abs(row.now - row.base)
                    worst[name][row.metric] = max(worst[name][row.metric], d)
    args.out = base_out
    print(f"regress: largest change from the start moved by {args.offsets} m, per scenario:")
    metrics = list(rc.GATED)
    rows = [rc.Row(n, m, None, w[m], rc.TOLERANCES[m][0],
                   "ok" if w[m] <= rc.TOLERANCES[m][0] else "ABOVE")
            for n, w in worst.items() for m in metrics if w[m] > 0]
    print(rc.table(rows, show_all=True) if rows else "  (no change at all)")
    for m in metrics:
        top = max(worst.values(), key=lambda w: w[m])[m]
        print(f"  {m:28s} largest {rc.fmt(top):>10s}  tolerance {rc.fmt(rc.TOLERANCES[m][0])}")
    for f in flips:
        print(f"  outcome changed: {f}")
    return 0


def main(argv):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    for name in ("check", "update", "calibrate"):
        s = sub.add_parser(name)
        s.add_argument("--render", action="store_true", help="the rendered camera and vision")
        s.add_argument("--only", help="scenario names, comma separated")
        s.add_argument("--set", action="append", default=[], help="passed to valvesim run")
        s.add_argument("-o", "--out", default=os.path.join("out", "regress"))
        s.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
        s.add_argument("--binary", default=DEFAULT_BINARY)
        s.add_argument("--baseline", default=BASELINE)
        s.add_argument("--readme", default=README)
        if name == "check":
            s.add_argument("--all", action="store_true", help="every metric, not only changes")
        if name == "update":
            s.add_argument("--no-readme", action="store_true")
        if name == "calibrate":
            s.add_argument("--offsets", default="1e-9,-1e-9,1e-7")
    sub.add_parser("tolerances")
    args = p.parse_args(argv)
    if getattr(args, "jobs", 1) < 1:
        p.error("--jobs must be at least 1")
    try:
        if args.command == "tolerances":
            print("regress: tolerances (a change beyond them fails the gate):")
            print(rc.tolerance_notes())
            return 0
        return {"check": check, "update": update, "calibrate": calibrate}[args.command](args)
    except GateError as e:
        print(f"regress: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
