#!/usr/bin/python3
"""Plots of valvesim results (matplotlib, headless).

  plot.py trajectory RUN_DIR [-o FILE] [--describe JSON]
      The end effector E in the valve frame V, as in the paper's Figs. 9-14: a 2 x 3 grid of
      x, y, z (m) and roll, pitch, yaw (deg) against time (s), with the demonstrations it
      learned from (grey, started with the reach), the DMP's desired pose (dashed) and the
      reproduction (blue) from the reach to the run's end, and the pushes, the grasp, the
      turn and the release (events.jsonl) as vertical lines; sized for a two-column paper
      page (7.16 in wide, 8 pt fonts). Demonstrations come from the run's resolved scenario
      (demonstrations.files) or, when the pilot recorded them, RUN_DIR/demos/.
  plot.py rollout ROLLOUT_CSV --model MODEL_JSON [--demos CSV...] [-o FILE]
      An offline reproduction (valvesim rollout) against the demonstrations its model learned
      from (dashed; the model's demonstrations.sources, or --demos) and their mean (black),
      each time-normalised to the model's duration T (the dotted line): the path, and x, y, z,
      roll, pitch, yaw against time, so the behaviour after T shows.
  plot.py sweep SWEEP_DIR --x KEY [--y success|METRIC] [-o FILE]
      Against a swept parameter (a column of summary.csv, scripts/sweep.py aggregate), one
      series per condition: the success rate with its 95% Wilson interval and the episode
      count, or a metric with every episode as a point and its mean (NaN-aware: episodes
      without the value are left out) as a line. Axes labelled with the units of the names.
"""
import argparse
import csv
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

AXES = ["x_VE_V_m", "y_VE_V_m", "z_VE_V_m", "roll_VE_rad", "pitch_VE_rad", "yaw_VE_rad"]


def read_csv(path):
    with open(path) as f:
        rows = [line for line in f if not line.lstrip().startswith("#")]
    return columns(csv.DictReader(rows))


# trajectory.csv's codes (sim/trajectory_columns.hpp): task_phase and control_level are indices.
TASK_PHASES = ("wait_for_valve", "reach", "grasp", "turn", "release", "done", "failed", "retreat")
CONTROL_LEVELS = ("arm", "vehicle_reach", "vehicle_align", "back_off")


def phase_code(name):
    return float(TASK_PHASES.index(name))


def columns(reader):
    data = {}
    for row in reader:
        for k, v in row.items():
            data.setdefault(k, []).append(float(v) if v not in ("", "nan") else math.nan)
    return data


def demo_files(run_dir):
    with open(os.path.join(run_dir, "scenario.resolved.json")) as f:
        files = json.load(f).get("demonstrations", {}).get("files", [])
    return files or sorted(glob.glob(os.path.join(run_dir, "demos", "demo_*.csv")))


# The six panels of the trajectory figure: (trajectory.csv column stem, label, unit, scale).
POSE_PANELS = [("x_VE_V", "x", "m", 1.0), ("y_VE_V", "y", "m", 1.0), ("z_VE_V", "z", "m", 1.0),
               ("roll_VE", "roll", "deg", 180.0 / math.pi),
               ("pitch_VE", "pitch", "deg", 180.0 / math.pi),
               ("yaw_VE", "yaw", "deg", 180.0 / math.pi)]

# Paper size: two columns of an IEEE page (7.16 in) at 200 dpi, fonts of 8-9 pt.
PAPER_RC = {"font.size": 8, "axes.labelsize": 8, "axes.titlesize": 9, "xtick.labelsize": 8,
            "ytick.labelsize": 8, "legend.fontsize": 8, "lines.linewidth": 1.0}
TRAJECTORY_FIGSIZE_IN = (7.16, 4.5)
TRAJECTORY_DPI = 200

# The moments marked on every panel: events.jsonl type (and phase) -> label, colour, style.
MARKS = [("perturbation_start", None, "push", "tab:red", "-"),
         ("grasp", None, "grasp", "tab:green", "--"),
         ("task_phase", "turn", "turn", "tab:purple", "-."),
         ("release", None, "release", "tab:orange", ":")]


def read_events(run_dir):
    path = os.path.join(run_dir, "events.jsonl")
    if not os.path.isfile(path):
        return []
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def event_marks(events):
    """(label, colour, style, [t_s...]) of the pushes, the grasp, the turn and the release."""
    marks = []
    for kind, phase, label, colour, style in MARKS:
        times = [e["t_s"] for e in events
                 if e.get("type") == kind and (phase is None or e.get("phase") == phase)]
        marks.append((label, colour, style, times))
    return marks


def plot_trajectory(args):
    """E in the valve frame V against time: x, y, z (m) above roll, pitch, yaw (deg); the
    demonstrations (time from the reach's start), the DMP's desired pose and the reproduction
    from the reach on; pushes, grasp, turn and release as vertical lines. Returns what it drew
    (written to --describe as JSON)."""
    run = read_csv(os.path.join(args.run_dir, "trajectory.csv"))
    reach = [i for i, p in enumerate(run["task_phase"]) if p == phase_code("reach")]
    if not reach:
        raise SystemExit(f"{args.run_dir}: the run never reached for the valve")
    t0 = run["t_s"][reach[0]]
    shown = range(reach[0], len(run["t_s"]))  # from the reach to the run's end
    t_run = [run["t_s"][i] for i in shown]
    demos = [read_csv(f) for f in demo_files(args.run_dir)]
    marks = event_marks(read_events(args.run_dir))
    plt.rcParams.update(PAPER_RC)
    fig, axes = plt.subplots(2, 3, figsize=TRAJECTORY_FIGSIZE_IN, sharex=True)
    drawn = {"file": None, "size_px": [round(TRAJECTORY_FIGSIZE_IN[0] * TRAJECTORY_DPI),
                                       round(TRAJECTORY_FIGSIZE_IN[1] * TRAJECTORY_DPI)],
             "axes": []}
    for ax, (stem, name, unit, scale) in zip(axes.flat, POSE_PANELS):
        column = f"{stem}_{'m' if unit == 'm' else 'rad'}"
        desired = f"{stem}_des_{'m' if unit == 'm' else 'rad'}"
        for k, d in enumerate(demos):
            ax.plot([t0 + t - d["t_s"][0] for t in d["t_s"]], [v * scale for v in d[column]],
                    color="0.6", lw=0.7, label=f"demonstrations ({len(demos)})" if k == 0 else None)
        ax.plot(t_run, [run[desired][i] * scale for i in shown], "k--", lw=1.0,
                label="DMP desired")
        ax.plot(t_run, [run[column][i] * scale for i in shown], color="tab:blue", lw=1.3,
                label="reproduction")
        for label, colour, style, times in marks:
            for j, t in enumerate(times):
                ax.axvline(t, color=colour, ls=style, lw=0.9, label=label if j == 0 else None)
        ax.set_ylabel(f"{name} ({unit})")
        ax.grid(True, alpha=0.3, lw=0.5)
        drawn["axes"].append({"ylabel": ax.get_ylabel(), "xlabel": "",
                              "lines": [ln.get_label() for ln in ax.get_lines()
                                        if not ln.get_label().startswith("_")]})
    for ax in axes[1]:
        ax.set_xlabel("time (s)")
    for ax, entry in zip(axes.flat, drawn["axes"]):
        entry["xlabel"] = ax.get_xlabel()
    fig.suptitle("end effector E in the valve frame V", fontsize=9)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), frameon=False,
               bbox_to_anchor=(0.5, 0.0), handlelength=2.2, columnspacing=1.2)
    fig.tight_layout(rect=(0, 0.06, 1, 0.97))
    out = args.out or os.path.join(args.run_dir, "trajectory.png")
    fig.savefig(out, dpi=TRAJECTORY_DPI)
    drawn["file"] = out
    drawn["legend"] = labels
    drawn["marks"] = {label: times for label, _, _, times in marks}
    drawn["font_pt"] = min(PAPER_RC[k] for k in PAPER_RC if k != "lines.linewidth")
    plt.close(fig)
    if args.describe:
        with open(args.describe, "w") as f:
            json.dump(drawn, f, indent=1)
    print(out)
    return drawn


def rollout_demos(model, paths):
    """The demonstrations to draw: the given files, else the model's sources that exist."""
    if not paths:
        paths = [p for p in model["demonstrations"]["sources"] if os.path.isfile(p)]
    demos = []
    for p in paths:
        d = read_csv(p)
        t0, t1 = d["t_s"][0], d["t_s"][-1]
        # Time-normalised to the model's duration, as learning does.
        d["t_s"] = [(t - t0) / (t1 - t0) * model["duration_s"] for t in d["t_s"]]
        demos.append(d)
    return demos


def plot_rollout(args):
    with open(args.model) as f:
        model = json.load(f)
    if model.get("format") != "valvesim-dmp":
        raise SystemExit(f"{args.model}: not a valvesim DMP model (format {model.get('format')!r})")
    run = read_csv(args.rollout)
    demos = rollout_demos(model, args.demos)
    T = model["duration_s"]
    mean = model["mean_pose"]
    t_mean = [T * k / (len(mean) - 1) for k in range(len(mean))]
    fig = plt.figure(figsize=(12, 7))
    ax3 = fig.add_subplot(1, 4, (1, 3), projection="3d")
    for d in demos:
        ax3.plot(d["x_VE_V_m"], d["y_VE_V_m"], d["z_VE_V_m"], "--", color="0.6", lw=0.8)
    ax3.plot([p[0] for p in mean], [p[1] for p in mean], [p[2] for p in mean], "k--", lw=1.0,
             label="demonstrations' mean")
    ax3.plot(run["x_VE_V_m"], run["y_VE_V_m"], run["z_VE_V_m"], "b-", lw=1.6, label="rollout")
    goal = model["goal"]
    ax3.scatter([goal[0]], [goal[1]], [goal[2]], c="g", s=30, label="goal")
    ax3.set_xlabel("x_V [m]")
    ax3.set_ylabel("y_V [m]")
    ax3.set_zlabel("z_V [m]")
    ax3.legend(loc="upper left")
    ax3.set_title(f"rollout of {os.path.basename(args.model)} (T = {T:.2f} s)")
    for k, name in enumerate(AXES):
        ax = fig.add_subplot(6, 4, 4 * k + 4)
        for d in demos:
            ax.plot(d["t_s"], d[name], "--", color="0.6", lw=0.6)
        ax.plot(t_mean, [p[k] for p in mean], "k--", lw=0.8)
        ax.plot(run["t_s"], run[name], "b-", lw=1.2)
        ax.axvline(T, color="k", ls=":", lw=0.8)
        ax.set_ylabel(name.replace("_VE", "").replace("_V", ""), fontsize=7)
        ax.tick_params(labelsize=6)
    fig.tight_layout()
    out = args.out or os.path.splitext(args.rollout)[0] + ".png"
    fig.savefig(out, dpi=120)
    print(out)


UNITS = {"_m": "m", "_deg": "deg", "_s": "s", "_N": "N", "_Ns": "N s", "_rad": "rad",
         "_m_s": "m/s", "_kg": "kg", "_Nm": "N m"}


def axis_label(key):
    """A JSON pointer or metric name with its unit from the name's suffix."""
    parts = key.split("/")
    name = parts[-2] if len(parts) > 1 and parts[-1].isdigit() else parts[-1]  # force_N/1
    for suffix in sorted(UNITS, key=len, reverse=True):
        if name.endswith(suffix):
            return f"{key} [{UNITS[suffix]}]"
    return key


def sweep_rows(sweep_dir):
    path = os.path.join(sweep_dir, "summary.csv")
    try:
        with open(path) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise SystemExit(f"{path}: cannot read ({e.strerror}): run scripts/sweep.py aggregate")
    return [r for r in rows if r.get("status", "finished" if r.get("finished") == "True" else "")
            == "finished"]


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def sweep_series(rows, x_key, y_key):
    """Per condition (file order), the points at each distinct x (sorted): for "success" the
    count, successes, rate and 95% Wilson interval; for a metric the episodes' values and their
    NaN-aware mean (nan when no episode has the value)."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from sweep_stats import wilson

    series = {}
    for r in rows:
        series.setdefault(r.get("condition", ""), {}).setdefault(number(r[x_key]), []).append(r)
    out = {}
    for cond, groups in series.items():
        points = []
        for x in sorted(x for x in groups if not math.isnan(x)):
            group = groups[x]
            if y_key == "success":
                ok = sum(r["success"] == "True" for r in group)
                lo, hi = wilson(ok, len(group))
                points.append({"x": x, "n": len(group), "successes": ok,
                               "rate": ok / len(group), "lo": lo, "hi": hi})
            else:
                values = [number(r[y_key]) for r in group]
                finite = [v for v in values if not math.isnan(v)]
                points.append({"x": x, "n": len(group), "values": values,
                               "mean": sum(finite) / len(finite) if finite else math.nan})
        out[cond] = points
    return out


def draw_series(ax, points, colour, label, success):
    xs = [p["x"] for p in points]
    if success:
        rate = [100.0 * p["rate"] for p in points]
        err = [[r - 100.0 * p["lo"] for r, p in zip(rate, points)],
               [100.0 * p["hi"] - r for r, p in zip(rate, points)]]
        ax.errorbar(xs, rate, yerr=err, fmt="o-", color=colour, capsize=3, label=label)
        for x, y, p in zip(xs, rate, points):
            ax.annotate(f"n={p['n']}", (x, y), fontsize=8, textcoords="offset points",
                        xytext=(3, 3))
        return
    span = (max(xs) - min(xs)) if len(xs) > 1 else 1.0
    for p in points:  # every episode, spread a little sideways so that equal values show
        k = len(p["values"])
        ax.plot([p["x"] + (i - (k - 1) / 2) * 0.004 * span for i in range(k)], p["values"], ".",
                color=colour, alpha=0.5, ms=5)
    ax.plot(xs, [p["mean"] for p in points], "-", color=colour, lw=1.5, label=label)


def plot_sweep(args):
    """Success rate (with 95% Wilson intervals) or a metric (every episode as a point, the
    NaN-aware mean as a line) against a swept parameter, one series per condition."""
    rows = sweep_rows(args.sweep_dir)
    if not rows:
        raise SystemExit(f"{args.sweep_dir}: no finished episode in summary.csv")
    for key in (args.x,) + (() if args.y == "success" else (args.y,)):
        if key not in rows[0]:
            raise SystemExit(f"{args.sweep_dir}: no column {key!r} in summary.csv (columns: "
                             f"{', '.join(rows[0])})")
    series = sweep_series(rows, args.x, args.y)
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for k, (cond, points) in enumerate(series.items()):
        draw_series(ax, points, f"C{k}", cond or None, args.y == "success")
    ax.set_xlabel(axis_label(args.x))
    ax.set_ylabel("success rate [%]" if args.y == "success" else axis_label(args.y))
    ax.set_title("success rate with its 95% Wilson interval, n episodes per point"
                 if args.y == "success" else "every episode (points) and their mean (line)",
                 fontsize=9)
    ax.grid(True, alpha=0.3)
    if len(series) > 1:
        ax.legend(title="condition", fontsize=8)
    fig.tight_layout()
    out = args.out or os.path.join(args.sweep_dir, "sweep.png")
    fig.savefig(out, dpi=120)
    print(out)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("trajectory")
    t.add_argument("run_dir")
    t.add_argument("-o", "--out")
    t.add_argument("--describe", help="also write what was drawn (axes, labels, lines) as JSON")
    r = sub.add_parser("rollout")
    r.add_argument("rollout")
    r.add_argument("--model", required=True)
    r.add_argument("--demos", nargs="*", default=[])
    r.add_argument("-o", "--out")
    s = sub.add_parser("sweep")
    s.add_argument("sweep_dir")
    s.add_argument("--x", required=True)
    s.add_argument("--y", default="success")
    s.add_argument("-o", "--out")
    args = p.parse_args(argv)
    {"trajectory": plot_trajectory, "rollout": plot_rollout, "sweep": plot_sweep}[args.command](args)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
