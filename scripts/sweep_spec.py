"""Sweep files: strict loading and the expansion into episodes (used by scripts/sweep.py).

The format is documented in scripts/sweep.py's docstring. This module knows nothing of valvesim
itself: it turns a sweep file into a fixed, reproducible list of episodes, each a scenario seed
and a dict {JSON pointer: value} of `--set` overrides, and names every problem by the sweep
file and a JSON pointer into it.
"""
import hashlib
import itertools
import json
import math
import os

# Hard limits, checked before anything is planned. 100000 episodes keep jobs.txt and
# manifest.json under ~100 MB and the validation pass under a few minutes on 2 cores; beyond it,
# split the study into several sweep files.
MAX_EPISODES = 100_000
MAX_SEED = 2**64 - 1  # valvesim's seed is an unsigned 64-bit integer

SECTIONS = ("set", "grid", "random")
TOP_KEYS = ({"name", "description", "base", "seed", "seeds", "conditions", "starts_in_contact"} |
            set(SECTIONS))
STARTS_IN_CONTACT = ("refuse", "skip")
CONDITION_KEYS = {"description"} | set(SECTIONS)
RANDOM_KINDS = ("uniform", "integer", "choice", "horizontal")


class SweepError(Exception):
    pass


def escape(token):
    """A key as one JSON-pointer token (RFC 6901)."""
    return str(token).replace("~", "~0").replace("/", "~1")


def _reject_constant(name):
    raise ValueError(f"{name} is not JSON (use a finite number)")


def _no_duplicates(pairs):
    seen = {}
    for key, value in pairs:
        if key in seen:
            raise ValueError(f"duplicate key {json.dumps(key)} in an object")
        seen[key] = value
    return seen


def read_json(path):
    """Parses a JSON file strictly: no NaN/Infinity, no duplicate keys."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as e:
        raise SweepError(f"{path}: cannot read: {getattr(e, 'strerror', None) or e}")
    try:
        return json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_reject_constant)
    except json.JSONDecodeError as e:
        raise SweepError(f"{path}: invalid JSON at line {e.lineno}, column {e.colno}: {e.msg}")
    except (ValueError, RecursionError) as e:
        raise SweepError(f"{path}: invalid JSON: {e}")


def is_int(v):
    return isinstance(v, int) and not isinstance(v, bool)


def is_number(v):
    return (is_int(v) or isinstance(v, float)) and math.isfinite(v)


class Loader:
    """Collects every problem of one sweep file, each as "FILE: /pointer: message"."""

    def __init__(self, path):
        self.path = path
        self.errors = []

    def error(self, pointer, message):
        self.errors.append(f"{self.path}: {pointer}: {message}")

    def seeds(self, seeds):
        if isinstance(seeds, list) and seeds and all(is_int(s) for s in seeds):
            bad = [s for s in seeds if not 0 <= s <= MAX_SEED]
            if bad:
                return self.error("/seeds", f"seeds must lie in [0, 2^64 - 1], got {bad[0]}")
            if len(set(seeds)) != len(seeds):
                return self.error("/seeds", "a seed repeats (each would run the same episode)")
            return list(seeds)
        if isinstance(seeds, dict) and set(seeds) <= {"start", "count"} and "count" in seeds:
            start, count = seeds.get("start", 1), seeds["count"]
            if is_int(start) and is_int(count) and start >= 0 and count > 0:
                if start + count - 1 > MAX_SEED:
                    return self.error("/seeds", "seeds must lie in [0, 2^64 - 1]")
                if count > MAX_EPISODES:
                    return self.error("/seeds/count", f"must be <= {MAX_EPISODES}, got {count}")
                return list(range(start, start + count))
        self.error("/seeds", "expected a non-empty list of integer seeds or "
                   f"{{\"start\": S, \"count\": N}}, got {json.dumps(seeds)[:80]}")
        return None

    def key(self, pointer, key):
        if not key or "=" in key or key.strip() != key:
            self.error(pointer, "a key must be a JSON pointer into the scenario without '=' "
                       f"or surrounding spaces, got {json.dumps(key)}")
            return False
        return True

    def section(self, pointer, name, value):
        """Checks one set/grid/random object; returns it (or {} after an error)."""
        if not isinstance(value, dict):
            self.error(pointer, f"expected an object of {{\"json/pointer\": ...}}, got "
                       f"{type(value).__name__}")
            return {}
        ok = {}
        for key, spec in value.items():
            where = f"{pointer}/{escape(key)}"
            if not self.key(where, key):
                continue
            if name == "grid" and not (isinstance(spec, list) and spec):
                self.error(where, "expected a non-empty array of values")
            elif name == "random" and not self.random_spec(where, spec):
                pass
            else:
                ok[key] = spec
        return ok

    def random_spec(self, where, spec):
        if not (isinstance(spec, dict) and len(spec) == 1 and next(iter(spec)) in RANDOM_KINDS):
            self.error(where, "expected one of {\"uniform\": [lo, hi]}, {\"integer\": [lo, hi]}, "
                       "{\"choice\": [v1, v2, ...]}, {\"horizontal\": [min_norm, max_norm]}, "
                       f"got {json.dumps(spec)[:80]}")
            return False
        kind, args = next(iter(spec.items()))
        where = f"{where}/{kind}"
        if kind == "choice":
            if not (isinstance(args, list) and args):
                self.error(where, "expected a non-empty array of values")
                return False
            return True
        check = is_int if kind == "integer" else is_number
        if not (isinstance(args, list) and len(args) == 2 and all(check(v) for v in args)):
            what = "integers" if kind == "integer" else "finite numbers"
            self.error(where, f"expected [lo, hi], two {what}, got {json.dumps(args)[:80]}")
            return False
        if args[0] > args[1]:
            self.error(where, f"expected lo <= hi, got [{args[0]}, {args[1]}]")
            return False
        if kind == "horizontal" and args[0] < 0:
            self.error(where, f"expected min_norm >= 0, got {args[0]}")
            return False
        return True


def load_sweep(path):
    """Reads and checks a sweep file; raises SweepError listing every problem."""
    doc = read_json(path)
    if not isinstance(doc, dict):
        raise SweepError(f"{path}: expected an object at the top level")
    ld = Loader(path)
    for key in doc:
        if key not in TOP_KEYS:
            ld.error(f"/{escape(key)}", f"unknown key (expected one of {sorted(TOP_KEYS)})")
    sweep = {"name": doc.get("name", os.path.splitext(os.path.basename(path))[0]),
             "description": doc.get("description", ""), "path": os.path.abspath(path)}
    for key in ("name", "description"):
        if not isinstance(sweep[key], str):
            ld.error(f"/{key}", "expected a string")
    if "base" not in doc:
        ld.error("/base", "missing (the base scenario file, relative to the sweep file)")
    elif not isinstance(doc["base"], str):
        ld.error("/base", "expected a string (a file path)")
    else:
        sweep["base"] = os.path.join(os.path.dirname(os.path.abspath(path)), doc["base"])
        if not os.path.isfile(sweep["base"]):
            ld.error("/base", f"file not found: {sweep['base']}")
    sweep["seed"] = doc.get("seed", 0)
    if not (is_int(sweep["seed"]) and 0 <= sweep["seed"] <= MAX_SEED):
        ld.error("/seed", f"expected an integer in [0, 2^64 - 1] (the sweep's seed for its "
                 f"random draws), got {json.dumps(sweep['seed'])}")
    sweep["seeds"] = ld.seeds(doc.get("seeds", [1]))
    sweep["starts_in_contact"] = doc.get("starts_in_contact", "refuse")
    if sweep["starts_in_contact"] not in STARTS_IN_CONTACT:
        ld.error("/starts_in_contact", "expected \"refuse\" (an episode whose robot starts "
                 "touching the panel makes the sweep invalid) or \"skip\" (it is recorded as not "
                 f"run), got {json.dumps(sweep['starts_in_contact'])}")
    top = {name: ld.section(f"/{name}", name, doc.get(name, {})) for name in SECTIONS}
    sweep["conditions"] = conditions(ld, doc.get("conditions"), top)
    if ld.errors:
        raise SweepError("\n".join(ld.errors))
    count = sum(c["cells"] for c in sweep["conditions"]) * len(sweep["seeds"])
    if count > MAX_EPISODES:
        raise SweepError(f"{path}: the sweep expands to {count} episodes, more than the limit "
                         f"of {MAX_EPISODES}: split it into several sweep files")
    return sweep


def conditions(ld, doc, top):
    """The named conditions, each with its merged sections and where each key came from."""
    implicit = doc is None  # no conditions: one unnamed condition, the top-level sections
    if implicit:
        doc = {"": {}}
    elif not (isinstance(doc, dict) and doc):
        ld.error("/conditions", "expected a non-empty object {\"name\": {\"set\": ..., "
                 "\"grid\": ..., \"random\": ...}}")
        return []
    out = []
    for name, cond in doc.items():
        where = f"/conditions/{escape(name)}"
        if not implicit and not (name and isinstance(cond, dict)):
            ld.error(where, "expected a non-empty name and an object with set, grid and random "
                     "sections")
            continue
        for key in cond:
            if key not in CONDITION_KEYS:
                ld.error(f"{where}/{escape(key)}",
                         f"unknown key (expected one of {sorted(CONDITION_KEYS)})")
        merged, source = {}, {}
        for section in SECTIONS:
            own = ld.section(f"{where}/{section}", section, cond.get(section, {})) if name else {}
            merged[section] = {**top[section], **own}
            for key in merged[section]:
                origin = where if key in own else ""
                source[key] = f"{origin}/{section}/{escape(key)}"
        for key in source:
            used = [s for s in SECTIONS if key in merged[s]]
            if len(used) > 1:
                ld.error(source[key], f"the key {json.dumps(key)} is given in both "
                         f"{' and '.join(used)}: give it once")
        cells = math.prod(len(v) for v in merged["grid"].values())
        out.append({"name": name, "description": cond.get("description", ""), "cells": cells,
                    "source": source, **merged})
    return out


def draw(spec, rng_u):
    """One value of a random spec from a uniform draw u in [0, 1) (and a second for vectors)."""
    kind, args = next(iter(spec.items()))
    u = rng_u()
    if kind == "uniform":
        return args[0] + (args[1] - args[0]) * u
    if kind == "integer":
        n = args[1] - args[0] + 1
        return args[0] + min(n - 1, int(u * n))
    if kind == "choice":
        return args[min(len(args) - 1, int(u * len(args)))]
    r = args[0] + (args[1] - args[0]) * u  # horizontal: a random direction in the x-y plane
    a = 2.0 * math.pi * rng_u()
    return [r * math.cos(a), r * math.sin(a), 0.0]


class EpisodeRng:
    """Uniform draws in [0, 1) from SHA-256 in counter mode: portable and version-proof."""

    def __init__(self, *identity):
        self.key = json.dumps(identity, sort_keys=True, separators=(",", ":")).encode()
        self.counter = 0

    def __call__(self):
        digest = hashlib.sha256(self.key + b"#" + str(self.counter).encode()).digest()
        self.counter += 1
        return (int.from_bytes(digest[:8], "big") >> 11) / float(1 << 53)


def episodes(sweep):
    """Yields dicts (episode, condition, cell, seed, params, source) in a fixed order: condition
    (as in the file), then grid cell (the grid's keys in file order, the last varying fastest),
    then seed. Random draws depend only on the sweep seed, the condition, the grid cell, the
    scenario seed and the key, so adding a grid value, a seed, a condition or a random key does
    not change any other episode's draws."""
    index = 0
    for cond in sweep["conditions"]:
        keys = list(cond["grid"])
        for values in itertools.product(*(cond["grid"][k] for k in keys)):
            cell = dict(zip(keys, values))
            for seed in sweep["seeds"]:
                params = dict(cond["set"])
                params.update(cell)
                for key, spec in cond["random"].items():
                    rng = EpisodeRng(sweep["seed"], cond["name"], cell, seed, key)
                    params[key] = draw(spec, rng)
                yield {"episode": f"ep{index:05d}", "condition": cond["name"], "cell": cell,
                       "seed": seed, "params": params, "source": cond["source"]}
                index += 1
