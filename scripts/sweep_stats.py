"""Aggregation of a sweep's results (used by scripts/sweep.py aggregate).

Reads every episode's metrics.json named by DIR/manifest.json, tolerating missing and corrupt
files (each reported by path and counted, never a traceback; an episode the manifest marks
"not_run", a start in contact skipped by the sweep, is counted apart and in no rate), and writes:
  summary.csv         one row per episode: its condition, seed, parameters, status and metrics
  summary_groups.csv  one row per condition and per (condition, grid cell): counts, success
                      rate with its 95% Wilson interval, grasp error median and p90, outcomes
  summary.md          the same groups as Markdown tables (also printed), for a README to quote
Every output is a pure function of the manifest and the results: byte-identical for the same
episodes however they were run (GNU parallel, Slurm, one at a time).
"""
import csv
import io
import json
import math
import os

Z_95 = 1.959963984540054  # two-sided 95% normal quantile


def wilson(successes, n, z=Z_95):
    """Wilson score interval (lo, hi) of a binomial proportion; (nan, nan) for n = 0."""
    if n == 0:
        return math.nan, math.nan
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def quantile(values, q):
    """Linear-interpolation quantile of the finite values (nan when there are none)."""
    xs = sorted(v for v in values if isinstance(v, (int, float)) and math.isfinite(v))
    if not xs:
        return math.nan
    pos = q * (len(xs) - 1)
    lo = math.floor(pos)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


def read_metrics(path):
    """(status, metrics or None, problem or None); status: finished | missing | unreadable."""
    if not os.path.lexists(path):
        return "missing", None, None
    try:
        with open(path, encoding="utf-8") as f:
            metrics = json.load(f)
    except (OSError, UnicodeDecodeError) as e:
        return "unreadable", None, f"cannot read: {getattr(e, 'strerror', None) or e}"
    except (ValueError, RecursionError) as e:
        return "unreadable", None, f"invalid JSON ({e})"
    if not isinstance(metrics, dict):
        return "unreadable", None, f"expected a JSON object, got {type(metrics).__name__}"
    if not isinstance(metrics.get("outcome"), str) or not isinstance(metrics.get("success"), bool):
        return "unreadable", None, "no \"outcome\" string and \"success\" boolean in it"
    return "finished", metrics, None


def collect(out_dir, manifest):
    """The rows of summary.csv, the parameter and metric column names, and the problems."""
    rows, param_keys, metric_keys, problems = [], [], [], []
    for ep in manifest["episodes"]:
        row = {"episode": ep["episode"], "condition": ep.get("condition", ""), "seed": ep["seed"]}
        for k, v in ep["params"].items():
            row[k] = v
            if k not in param_keys:
                param_keys.append(k)
        path = os.path.join(out_dir, "runs", ep["episode"], "metrics.json")
        if "not_run" in ep:  # planned not to run: the robot starts touching the panel
            status, metrics, problem = "not_run", {"reason": ep["not_run"]}, None
        else:
            status, metrics, problem = read_metrics(path)
        row["status"] = status
        row["finished"] = status == "finished"
        if problem:
            problems.append(f"{path}: {problem}")
        for k, v in (metrics or {}).items():
            if k == "seed" or k in row:
                continue
            row[k] = v
            if k not in metric_keys:
                metric_keys.append(k)
        row["_cell"] = ep.get("cell", {})
        rows.append(row)
    return rows, param_keys, metric_keys, problems


def cell_label(cell):
    return ", ".join(f"{k}={json.dumps(v)}" for k, v in cell.items()) or "all"


def group_stats(rows):
    finished = [r for r in rows if r["status"] == "finished"]
    ok = sum(1 for r in finished if r.get("success") is True)
    lo, hi = wilson(ok, len(finished))
    outcomes = {}
    for r in finished:
        outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
    errors = [r.get("grasp_position_error_m") for r in finished]
    return {"episodes": len(rows), "finished": len(finished),
            "missing": sum(1 for r in rows if r["status"] == "missing"),
            "unreadable": sum(1 for r in rows if r["status"] == "unreadable"),
            "not_run": sum(1 for r in rows if r["status"] == "not_run"),
            "successes": ok, "success_rate": ok / len(finished) if finished else math.nan,
            "wilson_lo": lo, "wilson_hi": hi,
            "grasp_error_median_m": quantile(errors, 0.5),
            "grasp_error_p90_m": quantile(errors, 0.9),
            "outcomes": dict(sorted(outcomes.items(), key=lambda kv: (-kv[1], kv[0])))}


def groups(rows, conditions):
    """[(condition, cell label or None for the whole condition, stats)] in manifest order."""
    out = []
    for cond in conditions:
        mine = [r for r in rows if r["condition"] == cond]
        out.append((cond, None, group_stats(mine)))
        cells = {}
        for r in mine:
            cells.setdefault(cell_label(r["_cell"]), []).append(r)
        if len(cells) > 1 or (cells and next(iter(cells)) != "all"):
            out += [(cond, label, group_stats(rs)) for label, rs in cells.items()]
    return out


def fmt_pct(x):
    return "-" if math.isnan(x) else f"{100.0 * x:.0f}%"


def fmt_mm(x):
    return "-" if math.isnan(x) else f"{1000.0 * x:.1f}"


def markdown(table_groups, title):
    # The column of episodes not run (starts in contact) only when a sweep has some.
    not_run = any(s["not_run"] for _, _, s in table_groups)
    lines = [f"# {title}", "",
             "| condition | grid cell | episodes | " + ("not run (start in contact) | " if not_run
                                                       else "") +
             "finished | missing | success | rate | 95% CI | grasp error median / p90 (mm) "
             "| outcomes |",
             "|---|---|---|" + ("---|" if not_run else "") + "---|---|---|---|---|---|---|"]
    for cond, label, s in table_groups:
        ci = ("-" if s["finished"] == 0 else
              f"{fmt_pct(s['wilson_lo'])}-{fmt_pct(s['wilson_hi'])}")
        outcomes = ", ".join(f"{k} {v}" for k, v in s["outcomes"].items()) or "-"
        missing = f"{s['missing'] + s['unreadable']}"
        if s["unreadable"]:
            missing += f" ({s['unreadable']} unreadable)"
        lines.append(
            f"| {cond or 'all'} | {label or 'all'} | {s['episodes']} | "
            + (f"{s['not_run']} | " if not_run else "") + f"{s['finished']} | "
            f"{missing} | {s['successes']}/{s['finished']} | {fmt_pct(s['success_rate'])} | {ci} "
            f"| {fmt_mm(s['grasp_error_median_m'])} / {fmt_mm(s['grasp_error_p90_m'])} "
            f"| {outcomes} |")
    return "\n".join(lines) + "\n"


def csv_text(header, rows):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=header, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for row in rows:
        w.writerow({k: csv_value(row.get(k)) for k in header})
    return buf.getvalue()


def csv_value(v):
    if v is None:
        return ""
    if isinstance(v, (list, dict)):
        return json.dumps(v)
    if isinstance(v, float) and math.isnan(v):
        return "nan"
    return v


def group_rows(table_groups):
    out = []
    for cond, label, s in table_groups:
        row = {"condition": cond, "cell": label or "all", **s}
        row["outcomes"] = json.dumps(s["outcomes"])
        out.append(row)
    return out


GROUP_HEADER = ["condition", "cell", "episodes", "not_run", "finished", "missing", "unreadable",
                "successes", "success_rate", "wilson_lo", "wilson_hi", "grasp_error_median_m",
                "grasp_error_p90_m", "outcomes"]
