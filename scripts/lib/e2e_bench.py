#!/usr/bin/env python3
"""Fig. 1 end to end over seeded variations of the building stairs (issue 16's goals): each seed
moves the robot's start by up to +-5 cm, scales every shape's friction by 0.9 to 1.1 and draws
the camera's noise anew, then runs `scripts/mc demo --lockstep --e2e` with them and reads its
report. Prints one `e2e seed N: ...` line per run with the reason of every failure, then

  BENCH e2e_stairs_building_success       % of the seeds: goal reached, no fall, no slide > 1 cm
  BENCH e2e_map_edge_error_p95            mm, the surfaces stepped on in each seed's last map (the largest)
  BENCH e2e_first_step_latency            s, goal to first foot lift (median over the seeds that lifted one)
  BENCH e2e_total_time                    s of state time, goal to outcome (median)

Usage: e2e_bench.py ROOT [--seeds N]. N defaults to $MC_E2E_SEEDS, else 2: each run takes 5 to 15
minutes here, and `scripts/mc bench` must stay under 30; `MC_E2E_SEEDS=10 scripts/mc bench e2e`
runs the issue's ten.
"""
import os
import random
import re
import shutil
import statistics
import subprocess
import sys

import yaml

MAX_SLIDE_MM = 10.0


def seeded_configs(root, seed, work):
    """A scene, a bullet_sim config and a camera_sim config of this seed, in `work`."""
    rng = random.Random(seed)
    scene_path = os.path.join(root, "config/scenes/stairs_building_approach.yaml")
    scene = yaml.safe_load(open(scene_path))
    base = scene["robot"]["base_position"]
    base[0] += rng.uniform(-0.05, 0.05)
    base[1] += rng.uniform(-0.05, 0.05)
    for shape in scene["shapes"]:
        if "friction" in shape:
            shape["friction"] = round(shape["friction"] * rng.uniform(0.9, 1.1), 4)
    scene_file = os.path.join(work, "scene.yaml")  # its name stays: the task file of the goal
    yaml.safe_dump(scene, open(scene_file, "w"), default_flow_style=None)
    sim = open(os.path.join(root, "config/services/bullet_sim_approach.yaml")).read()
    sim = re.sub(r"(?m)^scene: .*$", f"scene: {scene_file}", sim)
    sim = sim.replace("../", os.path.join(root, "config") + "/")
    sim_file = os.path.join(work, "bullet_sim.yaml")
    open(sim_file, "w").write(sim)
    camera = yaml.safe_load(open(os.path.join(root, "config/services/camera_sim.yaml")))
    camera["sensor"]["seed"] = seed
    camera_file = os.path.join(work, "camera_sim.yaml")
    yaml.safe_dump(camera, open(camera_file, "w"), default_flow_style=None)
    return sim_file, camera_file, base[:2]


def read(path):
    return open(path).read() if os.path.exists(path) else ""


def run_seed(root, seed, work):
    sim, camera, start = seeded_configs(root, seed, work)
    out = os.path.join(work, "report")
    env = dict(os.environ, MC_DEMO_SIM_CONFIG=sim, MC_DEMO_CAMERA_CONFIG=camera, MC_DEMO_OUT=out,
               MC_DEMO_TIMEOUT=os.environ.get("MC_E2E_TIMEOUT", "2400"))
    proc = subprocess.run([os.path.join(root, "scripts/mc"), "demo", "--lockstep", "--e2e"], env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    open(os.path.join(work, "demo.txt"), "w").write(proc.stdout)
    recording = re.search(r"(?m)^recording: (\S+)$", proc.stdout)
    if recording:  # 1 GB of states and commands: the report has what the benchmark needs
        for f in (recording.group(1), recording.group(1) + ".services.yaml"):
            if os.path.exists(f):
                os.remove(f)
    r = outcome(read(os.path.join(out, "mission.txt")), read(os.path.join(out, "summary.txt")),
                f"see {work}/demo.txt")
    r["seed"], r["start"] = seed, start
    return r


def outcome(mission, summary, where=""):
    """What one run's mission.txt (mc_tool go) and summary.txt (mc_report) say of it."""
    r = {}
    go = re.search(r"(?m)^go: (\w+) after .*?, ([\d.]+) s of state time;.*first lift ([-\d.]+) s", mission)
    r["outcome"] = go.group(1) if go else "no outcome"
    r["total_time"] = float(go.group(2)) if go else None
    lift = float(go.group(3)) if go else -1
    r["first_lift"] = lift if lift >= 0 else None
    slides = [float(x) for x in re.findall(r"slid at most ([\d.]+) mm", summary)]
    r["max_slide_mm"] = max(slides) if slides else None
    r["fell"] = "the robot fell;" in summary
    edge = re.search(r"on the surfaces stepped on: p95 (\S+) mm over (\d+) points", summary)
    r["edge_p95_mm"] = float(edge.group(1)) if edge and edge.group(1) != "nan" else None
    failed = re.findall(r"(?m)^mission: failed: (.*)$", mission)
    reasons = []
    if r["outcome"] != "reached":
        reasons.append(failed[-1] if failed else f"mission: {r['outcome']} ({where})")
    if r["fell"]:
        reasons.append("the robot fell")
    if r["max_slide_mm"] is not None and r["max_slide_mm"] > MAX_SLIDE_MM:
        reasons.append(f"a contact slid {r['max_slide_mm']:.1f} mm")
    r["ok"] = not reasons
    r["why"] = "; ".join(reasons)
    return r


def main():
    root = os.path.abspath(sys.argv[1])
    seeds = int(os.environ.get("MC_E2E_SEEDS", "2"))
    if "--seeds" in sys.argv:
        seeds = int(sys.argv[sys.argv.index("--seeds") + 1])
    base = os.path.join(root, "out", "e2e_bench")
    shutil.rmtree(base, ignore_errors=True)
    results = []
    for seed in range(1, seeds + 1):
        work = os.path.join(base, f"seed_{seed}")
        os.makedirs(work)
        r = run_seed(root, seed, work)
        results.append(r)
        slide = "-" if r["max_slide_mm"] is None else f"{r['max_slide_mm']:.1f} mm"
        print(f"e2e seed {seed}: start ({r['start'][0]:.3f}, {r['start'][1]:.3f}) {r['outcome']}, "
              f"largest slide {slide}" + ("" if r["ok"] else f": {r['why']}"), flush=True)
    ok = sum(r["ok"] for r in results)
    print(f"BENCH e2e_stairs_building_success {100.0 * ok / len(results):.1f} %")
    edges = [r["edge_p95_mm"] for r in results if r["edge_p95_mm"] is not None]
    if edges:
        print(f"BENCH e2e_map_edge_error_p95 {max(edges):.2f} mm")
    lifts = [r["first_lift"] for r in results if r["first_lift"] is not None]
    if lifts:
        print(f"BENCH e2e_first_step_latency {statistics.median(lifts):.2f} s")
    totals = [r["total_time"] for r in results if r["total_time"] is not None]
    if totals:
        print(f"BENCH e2e_total_time {statistics.median(totals):.1f} s")


if __name__ == "__main__":
    main()
