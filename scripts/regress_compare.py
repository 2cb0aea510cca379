"""The regression gate's metrics, tolerances and comparison (used by scripts/regress.py).

What a suite run is reduced to (an "entry" of the baseline), per scenario:
  success, outcome              the task's verdict
  grasp_position_error_m, grasp_orientation_error_deg, valve_turned_deg, time_to_grasp_s,
  rms_to_demo_mean_m            from metrics.json (null where they do not apply)
  sim_time_s, vehicle_excursion_m, detection_rate
                                reported, not gated (they follow from the gated ones; the
                                README's worked example quotes them)
  trajectory                    the true end-effector E in the valve frame V (trajectory.csv's
                                x/y/z_VE_V_m), every TRAJECTORY_EVERY-th log row, rounded to
                                0.1 mm
"""
import math

TRAJECTORY_EVERY = 10  # log rows are 10 Hz: the baseline keeps 1 Hz
TRAJECTORY_COLUMNS = ("x_VE_V_m", "y_VE_V_m", "z_VE_V_m")
REPORTED = ("sim_time_s", "vehicle_excursion_m", "detection_rate")

# Per metric: (tolerance, direction, why). Direction "lower" means a larger value is worse
# (only an increase beyond the tolerance is a regression; a decrease beyond it is reported as
# "better", not a failure), "any" means a change beyond the tolerance either way fails.
#
# Why these sizes. Same build, same scenario: the runs are byte-identical, so any difference
# comes from a code change. A behaviour-preserving refactor moves results by rounding-level
# amounts; `regress.py calibrate` measures what that does through the closed loop by moving the
# vehicle's start: 1e-9 m changed no metric by more than 1e-7 (in its unit) and no trajectory
# sample by 0.1 mm; 0.1 mm (far beyond rounding: an equivalent solver swapped in) changed the
# grasp by 13 um and 0.04 deg, the turn by 0.02 deg, the RMS to the demonstrations by 20 um and
# the trajectory by 0.14 mm. Each tolerance is 25-80x that, a few percent of the task's own
# margin, and small enough that a controller with its velocity gains cut by 10% fails (the
# trajectory moves 9-16 mm, the turn by 1.5 deg; halved, the grasp error doubles).
TOLERANCES = {
    "grasp_position_error_m": (
        0.001, "lower", "1 mm (8% of the gripper's 12 mm): the model-camera grasps are 3-5 mm "
        "off; the velocity gains halved make the nominal one 5.8 mm"),
    "grasp_orientation_error_deg": (
        0.5, "lower", "0.5 deg (4% of the gripper's 12 deg): grasps are 1-2 deg off; 25% lower "
        "velocity gains add 1.4 deg"),
    "valve_turned_deg": (
        1.0, "any", "1 deg (20% of the task's 5 deg): the turns end 84.5-88.5 deg, close to the "
        "85 deg the task accepts; a stuck valve must not move 1 deg"),
    "time_to_grasp_s": (
        1.5, "lower", "1.5 s (3% of the 50-55 s to the grasp): the DMP's duration sets it; a "
        "slower approach or a grasp that waits shows as seconds"),
    "rms_to_demo_mean_m": (
        0.002, "lower", "2 mm (10-20% of the nominal 6-11 mm): a less faithful reproduction "
        "(the vehicle's reach gain at 0.6 instead of 0.8 adds 2-5 mm) fails"),
    "trajectory_rms_m": (
        0.005, "any", "5 mm: RMS distance between the run's and the baseline's E-in-V "
        "trajectory at the same times (1 Hz) over the span both cover; 35x the 0.14 mm a "
        "0.1 mm start offset causes, and below the 9-16 mm of 10% lower velocity gains"),
}
GATED = tuple(TOLERANCES)


def round_m(v):
    return None if v is None or not math.isfinite(v) else round(v, 4)


def entry_from_run(metrics, rows):
    """The baseline entry of one run: its metrics.json (a dict) and trajectory.csv's rows."""
    entry = {"success": metrics.get("success"), "outcome": metrics.get("outcome")}
    for key in tuple(k for k in GATED if k != "trajectory_rms_m") + REPORTED:
        v = metrics.get(key)
        entry[key] = v if isinstance(v, (int, float)) and not isinstance(v, bool) else None
    t, p = [], []
    for row in rows[::TRAJECTORY_EVERY]:
        t.append(round(row["t_s"], 3))
        p.append([round_m(row[c]) for c in TRAJECTORY_COLUMNS])
    entry["trajectory"] = {"t_s": t, "p_VE_V_m": p}
    return entry


def trajectory_rms(base, now):
    """RMS distance between two downsampled trajectories at their common times (None when
    they share fewer than 2 samples with finite positions)."""
    if not base or not now:
        return None
    at = {t: p for t, p in zip(now["t_s"], now["p_VE_V_m"])}
    sq, n = 0.0, 0
    for t, p in zip(base["t_s"], base["p_VE_V_m"]):
        q = at.get(t)
        if q is None or None in p or None in q:
            continue
        sq += sum((a - b) ** 2 for a, b in zip(p, q))
        n += 1
    return math.sqrt(sq / n) if n >= 2 else None


class Row:
    """One line of the gate's table."""

    def __init__(self, scenario, metric, base, now, tolerance, verdict):
        self.scenario, self.metric, self.base, self.now = scenario, metric, base, now
        self.tolerance, self.verdict = tolerance, verdict

    @property
    def failed(self):
        return self.verdict in ("REGRESSION", "CHANGED", "NO BASELINE", "ERROR")


def verdict_of(metric, base, now):
    tol, direction, _ = TOLERANCES[metric]
    if base is None and now is None:
        return "same"
    if base is None or now is None:
        return "CHANGED"
    if metric == "trajectory_rms_m":
        return "same" if now == 0 else "ok" if now <= tol else "REGRESSION"
    d = now - base
    if d == 0:
        return "same"
    if abs(d) <= tol:
        return "ok"
    if direction == "lower" and d < 0:
        return "better"
    return "REGRESSION"


def compare(scenario, base, now):
    """Rows comparing a run's entry with its baseline entry (base None: no baseline)."""
    if base is None:
        return [Row(scenario, "baseline", None, None, None, "NO BASELINE")]
    rows = []
    for key in ("outcome", "success"):
        rows.append(Row(scenario, key, base.get(key), now.get(key), "exact",
                        "same" if base.get(key) == now.get(key) else "CHANGED"))
    for metric in GATED:
        if metric == "trajectory_rms_m":
            b, n = 0.0, trajectory_rms(base.get("trajectory"), now.get("trajectory"))
            if n is None and base.get("trajectory", {}).get("t_s") == now["trajectory"]["t_s"]:
                n = 0.0  # both trajectories hold no finite sample: nothing moved apart
        else:
            b, n = base.get(metric), now.get(metric)
        rows.append(Row(scenario, metric, b, n, TOLERANCES[metric][0], verdict_of(metric, b, n)))
    for metric in REPORTED:
        b, n = base.get(metric), now.get(metric)
        rows.append(Row(scenario, metric, b, n, None, "same" if b == n else "info"))
    return rows


def fmt(v):
    if v is None:
        return "-"
    if isinstance(v, bool) or isinstance(v, str):
        return str(v).lower() if isinstance(v, bool) else v
    if isinstance(v, int):
        return str(v)
    return f"{v:.4g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.3e}"


def table(rows, show_all=False):
    """The rows as an aligned text table; only rows that differ unless show_all."""
    shown = [r for r in rows if show_all or r.verdict != "same"]
    header = ("scenario", "metric", "baseline", "now", "tolerance", "verdict")
    cells = [header] + [(r.scenario, r.metric, fmt(r.base), fmt(r.now),
                         fmt(r.tolerance) if r.tolerance is not None else "-", r.verdict)
                        for r in shown]
    widths = [max(len(c[i]) for c in cells) for i in range(len(header))]
    lines = ["  ".join(c[i].ljust(widths[i]) for i in range(len(header))).rstrip()
             for c in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def tolerance_notes():
    return "\n".join(f"  {m}: {why}" for m, (_, _, why) in TOLERANCES.items())
