#!/usr/bin/python3
"""The speed report (scripts/bench.sh): the loop against what Bullet and llvmpipe alone cost,
measured side by side in one run, so the ratios hold on any machine.

  bench.py [--runs N] [--build DIR] [-o DIR] [--no-sweep]

Every round runs, one after the other (single-threaded: OpenCV and llvmpipe are pinned to one
thread): the Bullet floor (bench/floor_bullet_bench: a bare floating multibody with the arm,
stepped at 1 kHz), physics_bench's steps with the valve grasped and turning and with the jaws
against a wall-sized panel, the render floor (bench/floor_render_bench: one textured quad over
the camera's frame), and the nominal and perturbed scenarios rendered, with the detection model
and physics only (passive, camera off). Ratios are taken within a round and the median of the rounds
is printed. Then the sweep sweeps/push_strength.json (12 episodes, detection model) runs with 1
and 2 jobs, N times each. Costs are wall time, from each run's timing.json (stage timers) and
Google Benchmark's real time. Exit 0, or 2 when a program fails.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PHYSICS_STAGES = ("perturbations", "hydrodynamics", "physics")
VISION_STAGES = ("render", "noise", "orb", "matching", "pose", "valves")
PERCEPTIONS = (("rendered", ["--set", "camera/mode=render"]),
               ("model", ["--set", "camera/mode=model"]),
               ("physics", ["--mode", "passive", "--set", "camera/mode=off"]))
SCENARIOS = ("nominal", "perturbed")
# physics_bench's situations with contact rows: the default solver (hybrid), Gauss-Seidel at 30
# iterations, direct.
CONTACT_CASES = ("GraspedTurning", "InContact")
SWEEP = os.path.join(ROOT, "sweeps", "push_strength.json")


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode not in (0, 1):  # valvesim: 1 is a task failure, still timed
        sys.stderr.write(p.stdout + p.stderr)
        print(f"bench: {' '.join(cmd)} exited {p.returncode}", file=sys.stderr)
        sys.exit(2)
    return p.stdout


def floor(build, name, benchmark_filter):
    """Real time per iteration of one Google Benchmark case, in seconds."""
    exe = os.path.join(build, "bench", name)
    out = run([exe, f"--benchmark_filter={benchmark_filter}", "--benchmark_format=json",
               "--benchmark_min_time=1"])
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    b = json.loads(out)["benchmarks"][0]
    return b["real_time"] * scale[b["time_unit"]]


def episode(build, out, scenario, args):
    """timing.json, metrics.json and the resolved scenario of one valvesim run."""
    if os.path.isdir(out):
        shutil.rmtree(out)
    run([os.path.join(build, "app", "valvesim"), "run",
         os.path.join(ROOT, "scenarios", scenario + ".json"), "-o", out, "--no-progress",
         "--set", "vision/opencv_threads=1", "--set", "vision/render_threads=1"] + args)
    files = ("timing.json", "metrics.json", "scenario.resolved.json")
    return [json.load(open(os.path.join(out, f))) for f in files]


def round_figures(build, out):
    """One round: the floors and every scenario x perception, and the ratios within it."""
    f = {"bullet_step_s": floor(build, "floor_bullet_bench", "BM_BulletFloorStep/30/"),
         "render_frame_s": floor(build, "floor_render_bench", "BM_RenderFloorFrame")}
    for case in CONTACT_CASES:
        f[f"{case}_step_s"] = floor(build, "physics_bench", f"BM_Step{case}/30$")
        f[f"{case}_ratio"] = f[f"{case}_step_s"] / f["bullet_step_s"]
        f[f"{case}_direct_step_s"] = floor(build, "physics_bench", f"BM_Step{case}/direct$")
        f[f"{case}_direct_ratio"] = f[f"{case}_direct_step_s"] / f["bullet_step_s"]
        f[f"{case}_hybrid_step_s"] = floor(build, "physics_bench", f"BM_Step{case}/hybrid$")
        f[f"{case}_hybrid_ratio"] = f[f"{case}_hybrid_step_s"] / f["bullet_step_s"]
    for scenario in SCENARIOS:
        for perception, args in PERCEPTIONS:
            key = f"{scenario}/{perception}"
            timing, metrics, resolved = episode(build, os.path.join(out, key), scenario, args)
            steps = timing["sim_s"] / resolved["sim"]["physics_dt_s"]
            f[key + "/rtf"] = timing["real_time_factor"]
            f[key + "/outcome"] = metrics["outcome"]
            stages = timing["stages"]
            f[key + "/physics_step_s"] = sum(stages[s] for s in PHYSICS_STAGES) / steps
            for name, seconds in stages.items():
                f[f"{key}/stage/{name}_us_per_step"] = 1e6 * seconds / steps
            frames = timing["vision_stages"].get("frames", 0)
            for name in VISION_STAGES if frames else ():
                f[f"{key}/vision/{name}_ms"] = 1e3 * timing["vision_stages"][name] / frames
            f[key + "/ratio_physics"] = f[key + "/physics_step_s"] / f["bullet_step_s"]
            if perception == "rendered":
                per_sim_s = 1.0 / timing["real_time_factor"]
                budget = (resolved["camera"]["rate_hz"] * f["render_frame_s"] +
                          f["bullet_step_s"] / resolved["sim"]["physics_dt_s"])
                f[key + "/ratio_loop"] = per_sim_s / budget
                f[key + "/ratio_render"] = (1e-3 * f[key + "/vision/render_ms"] /
                                            f["render_frame_s"])
    return f


def sweep_rate(build, out, jobs):
    """Episodes per wall minute of the small sweep with this many jobs."""
    if os.path.isdir(out):
        shutil.rmtree(out)
    t0 = time.monotonic()
    run([sys.executable, os.path.join(ROOT, "scripts", "sweep.py"), "run", SWEEP, "-o", out,
         "--binary", os.path.join(build, "app", "valvesim"), "--jobs", str(jobs),
         "--progress", "none"])
    minutes = (time.monotonic() - t0) / 60.0
    runs = os.path.join(out, "runs")
    episodes = sum(os.path.isfile(os.path.join(runs, d, "metrics.json")) for d in os.listdir(runs))
    return episodes / minutes


def med(rounds, key):
    return statistics.median(r[key] for r in rounds)


def report(rounds, sweeps):
    n = len(rounds)
    print(f"valvesim speed, median of {n} rounds, one thread, wall time\n")
    step, frame = med(rounds, "bullet_step_s"), med(rounds, "render_frame_s")
    print(f"floors: Bullet {1e6 * step:.1f} us per 1 ms step (30 iterations); "
          f"llvmpipe {1e3 * frame:.2f} ms per 640x480 textured quad\n")
    print("| scenario | perception | real-time factor | physics us/step | x Bullet floor "
          "| loop per sim s x (10 frames + 1000 steps) | render x frame floor | outcome |")
    print("|---|---|---|---|---|---|---|---|")
    for scenario in SCENARIOS:
        for perception, _ in PERCEPTIONS:
            k = f"{scenario}/{perception}"
            loop = f"{med(rounds, k + '/ratio_loop'):.2f}" if perception == "rendered" else ""
            render = f"{med(rounds, k + '/ratio_render'):.2f}" if perception == "rendered" else ""
            print(f"| {scenario} | {perception} | {med(rounds, k + '/rtf'):.1f} "
                  f"| {1e6 * med(rounds, k + '/physics_step_s'):.1f} "
                  f"| {med(rounds, k + '/ratio_physics'):.2f} | {loop} | {render} "
                  f"| {rounds[0][k + '/outcome']} |")
    for case in CONTACT_CASES:
        print(f"\nphysics_bench {case} (sim.solver hybrid, the default): "
              f"{1e6 * med(rounds, case + '_hybrid_step_s'):.1f} us per step, "
              f"{med(rounds, case + '_hybrid_ratio'):.2f} x Bullet floor; gauss_seidel, 30 "
              f"iterations: {1e6 * med(rounds, case + '_step_s'):.1f} us, "
              f"{med(rounds, case + '_ratio'):.2f} x; direct: "
              f"{1e6 * med(rounds, case + '_direct_step_s'):.1f} us, "
              f"{med(rounds, case + '_direct_ratio'):.2f} x", end="")
    print()
    for perception in ("model", "rendered"):
        k = f"nominal/{perception}"
        stages = sorted(key.split("/")[-1] for key in rounds[0] if key.startswith(k + "/stage/"))
        text = ", ".join(f"{s[:-len('_us_per_step')]} {med(rounds, k + '/stage/' + s):.2f}"
                         for s in stages)
        print(f"\nnominal, {perception}, us per physics step by stage: {text}")
    k = "nominal/rendered/vision/"
    text = ", ".join(f"{s} {med(rounds, k + s + '_ms'):.2f}" for s in VISION_STAGES)
    print(f"nominal, rendered, ms per camera frame: {text}")
    if sweeps:
        print()
    for jobs, rates in sweeps.items():
        print(f"sweep {os.path.basename(SWEEP)} (detection model), {jobs} job(s): "
              f"{statistics.median(rates):.1f} episodes per minute")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=3, help="rounds (the median is printed)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("-o", "--out", default=os.path.join(ROOT, "out", "bench"))
    ap.add_argument("--no-sweep", action="store_true", help="skip the sweep throughput")
    a = ap.parse_args()
    if a.runs < 1:
        ap.error("--runs must be >= 1")
    rounds = []
    for i in range(a.runs):
        print(f"round {i + 1} of {a.runs}", file=sys.stderr)
        rounds.append(round_figures(a.build, os.path.join(a.out, f"round_{i}")))
    sweeps = {}
    for i in range(0 if a.no_sweep else a.runs):
        for jobs in (1, 2):
            print(f"sweep {i + 1} of {a.runs}, {jobs} job(s)", file=sys.stderr)
            rate = sweep_rate(a.build, os.path.join(a.out, f"sweep_{jobs}"), jobs)
            sweeps.setdefault(jobs, []).append(rate)
    report(rounds, sweeps)


if __name__ == "__main__":
    main()
