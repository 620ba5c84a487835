"""Speed figures for the MuJoCo push rig (prints them; asserts nothing).

Run:  python benchmarks/bench_simulate.py [--starts N] [--jobs J]

* CPU seconds per push (model compile excluded) for the 2 x 1 rectangle,
  the 3-4-5 triangle and the rounded rectangle (1444 hull vertices), on
  random pushes and near a threshold (where the part turns slowly).
* One bundled plan per model simulated from N random starts: CPU seconds
  per push and wall seconds for the report.
* The parallel-jaw rig: CPU seconds per squeeze and per push-grasp (10
  random starts each) for the rectangle, the thin L and the rounded
  rectangle, and the rectangle's 2-step squeeze plan from N starts.
* One cached rig shared by threads (rigs are reentrant): wall seconds for
  the same pushes run one after the other and from J threads.
* The belt rig (feederplan.sim.belt): CPU seconds per start of the
  L-bracket's 4-fence design at mu = 0.3 (N starts, default belt speed).

Run:  python benchmarks/bench_simulate.py --belt-sweep [--starts 50] [--jobs 2] [--parts a,b] [--speed V]

* Only the belt rig's sweep: every bundled polygon part's conveyor design at
  mu = 0 and 0.3 (as ``feederplan solve PART --model conveyor --mu M`` prints
  it) run from N starts; success fractions (the orientation at the last
  fence's tip within 3 deg of the plan's, modulo symmetry), per-fence
  departure rotations and finished fractions, the exit spread, CPU per start.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

from feederplan import sim  # noqa: E402
from feederplan.geometry.part import make_part  # noqa: E402
from feederplan.mechanics.friction import Friction  # noqa: E402
from feederplan.planning import solve  # noqa: E402
from feederplan.planning.feeder import FeederSpec  # noqa: E402
from feederplan.readwrite.config import load_part_file  # noqa: E402


def per_push(part, cases):
    rig = sim.make_rig(part)                 # compile outside the timing
    cpu, steps = [], []
    for phi0, delta, mu in cases:
        r = sim.push_once(part, phi0, delta, mu, rig=rig)
        cpu.append(r.cpu_time)
        steps.append(r.poses[-1, 0] / sim.TIMESTEP)
    cpu = np.array(cpu)
    return cpu.mean(), cpu.max(), 1e6 * cpu.sum() / np.sum(steps)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=6)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--belt-sweep", action="store_true", help="only the belt rig's sweep of the bundled parts")
    ap.add_argument("--parts", default=",".join(BELT_PARTS), help="parts of the belt sweep (comma-separated)")
    ap.add_argument("--speed", type=float, default=None, help="belt speed (m/s) of the belt figures")
    ap.add_argument("--json", help="with --belt-sweep: also write the reports (without runs) to this file")
    ap.add_argument("--tails", action=argparse.BooleanOptionalAction, default=None,
                    help="with --belt-sweep: the designs with (--no-tails: without) curved tails "
                         "(default: solve's, tails where a design with them exists)")
    ap.add_argument("--width", choices=("file", "needed"), default="file",
                    help="with --belt-sweep: the part file's belt, or the narrowest the planner says suffices")
    args = ap.parse_args(argv)
    sim.require_mujoco()
    if args.belt_sweep:
        belt_sweep(args.parts.split(","), args.starts, args.jobs, args.speed, args.json, args.tails, args.width)
        return
    rng = np.random.default_rng(0)
    parts = {
        "rectangle 2x1": make_part([[0, 0], [2, 0], [2, 1], [0, 1]]),
        "triangle 3-4-5": make_part([[0, 0], [4, 0], [0, 3]]),
        "rounded-rectangle": load_part_file(os.path.join(ROOT, "configs/parts/rounded-rectangle.yaml")).part,
    }
    print(f"timestep {sim.TIMESTEP * 1e3:g} ms, fence {sim.FENCE_SPEED} m/s, part {sim.PART_SIZE} m")
    print("CPU per push (model compile excluded), 10 random pushes:")
    print(f"  {'part':>18} {'hull':>5} {'mean':>7} {'max':>7} {'per step':>9}")
    for name, p in parts.items():
        t0 = time.process_time()
        sim.make_rig(p)
        compile_s = time.process_time() - t0
        cases = [(rng.uniform(0, 2 * np.pi), rng.uniform(0.2, np.pi - 0.2), rng.uniform(0, 1))
                 for _ in range(10)]
        mean, mx, us = per_push(p, cases)
        print(f"  {name:>18} {len(p.hull):5d} {mean:6.2f}s {mx:6.2f}s {us:7.1f}us"
              f"   (compile {compile_s:.2f}s)")
    rect = parts["rectangle 2x1"]
    near = [(np.radians(a), np.pi / 2, 0.0) for a in (63.3, 63.6)]
    mean, mx, _ = per_push(rect, near)
    print(f"  rectangle within 0.2 deg of its 63.43 deg threshold: mean {mean:.2f}s, max {mx:.2f}s")

    print(f"\nplans from {args.starts} random starts (jobs={args.jobs}):")
    for file, model in (("right-triangle.yaml", "conveyor"), ("l-bracket.yaml", "push")):
        part = load_part_file(os.path.join(ROOT, "configs/parts", file)).part
        plan = solve(part, Friction(0.3), FeederSpec(model), n_starts=2000)
        rep = sim.simulate_plan(part, plan, starts=args.starts, jobs=args.jobs)
        pushes = sum(len(r.steps) for r in rep.runs)
        print(f"  {part.name:>18} {model:>9} {plan.length} steps: {rep.successes}/{rep.starts} oriented, "
              f"{rep.cpu_time / pushes:.2f} s CPU per push, {rep.wall_time:.1f} s wall")

    squeeze_rows(args.starts, parts)
    threaded_rows(parts["rectangle 2x1"], max(2, args.jobs))
    belt_rows(args.starts, args.jobs, args.speed)


#: The bundled polygon parts of the belt rig's benchmark.
BELT_PARTS = ("hexagon", "l-bracket", "off-centre", "rectangle", "right-triangle", "thin-l", "trapezoid")


def _belt_design(name, mu, tails=None, width="file"):
    """The part and ``solve``'s conveyor design at ``mu``: with or without curved tails if asked
    (None: ``solve``'s default), on the part file's belt (``width="file"``: ``solve``'s, the narrowest
    that suffices when the file gives none) or on the narrowest belt the planner says suffices
    (``"needed"``)."""
    from dataclasses import replace

    from feederplan.planning.belt import belt_check

    pf = load_part_file(os.path.join(ROOT, "configs/parts", f"{name}.yaml"))
    spec = pf.feeder.with_model("conveyor")
    if tails is not None:
        spec = replace(spec, tails=tails)
    plan = solve(pf.part, Friction(mu), spec)
    if width == "needed":
        chk = belt_check(plan)
        if chk.narrow:
            plan = solve(pf.part, Friction(mu), replace(spec, belt_width=float(np.ceil(chk.width_needed * 1.01))))
    return pf.part, plan


def belt_rows(starts, jobs, speed=None):
    """CPU per start of a 4-fence design (the L-bracket at mu = 0.3) on the belt rig."""
    from feederplan.sim import belt

    speed = belt.BELT_SPEED if speed is None else speed
    part, plan = _belt_design("l-bracket", 0.3)
    t0 = time.process_time()
    belt.make_belt_rig(part, plan)
    compile_s = time.process_time() - t0
    rep = belt.simulate_belt(part, plan, starts=starts, mu=0.3, jobs=jobs, speed=speed, keep_poses=False)
    cpu = np.array([r.cpu_time for r in rep.runs])
    print(f"\nbelt rig ({speed:g} m/s): {part.name}, {plan.length} fences at mu = 0.3, {starts} starts: "
          f"{cpu.mean():.2f} s CPU per start (max {cpu.max():.2f}, compile {compile_s:.2f} s), "
          f"{rep.wall_time:.1f} s wall, {rep.successes}/{rep.starts} ended in the plan's orientation")


def belt_sweep(parts, starts, jobs, speed=None, json_path=None, tails=None, width="file"):
    """Every bundled polygon part's conveyor design at mu = 0 and 0.3 on the belt rig."""
    import json

    from feederplan.errors import NoPlanError
    from feederplan.planning.belt import belt_check
    from feederplan.sim import belt

    speed = belt.BELT_SPEED if speed is None else speed
    fences = "solve's default fences" if tails is None else "curved tails" if tails else "straight fences"
    print(f"belt rig, {starts} starts per design, belt {speed:g} m/s, jobs={jobs}, {fences}, belt width: "
          f"{'the narrowest the planner says suffices' if width == 'needed' else 'the part file' + chr(39) + 's'}")
    print(f"  {'part':>15} {'mu':>4} {'fences':>6} {'sides':>12} {'belt':>7} {'flag':>4} {'success':>8}  "
          f"{'per fence: departure median/max deg, finished':<50} {'exit spread':>11} {'lateral':>8} {'CPU/start':>9}")
    out = []
    for name in parts:
        for mu in (0.0, 0.3):
            try:
                part, plan = _belt_design(name, mu, tails, width)
            except NoPlanError:
                print(f"  {name:>15} {mu:4.1f}   none   (no {'tailed ' if tails else ''}design)", flush=True)
                continue
            chk = belt_check(plan)
            flag = ("D" if chk.uncovered else "") + ("W" if chk.narrow else "")
            rep = belt.simulate_belt(part, plan, starts=starts, mu=mu, jobs=jobs, speed=speed, keep_poses=False)
            d = rep.to_dict(runs=False)
            d["design"] = [{"side": st.side, "beta_deg": round(float(np.degrees(st.beta)), 3),
                            "drawn_length": round(float(st.drawn_length), 3)} for st in plan.steps]
            out.append(d)
            fences = " ".join(f"{f['departure_rotation_deg']['median'] or 0:.0f}/"
                              f"{f['departure_rotation_deg']['max'] or 0:.0f},{f['finished_fraction']:.0%}"
                              for f in d["fences"])
            ex = d["exit"]
            spread = ex["orientation_deg"]["spread"]
            lat = ex["lateral"]["spread"]
            d["belt_check"] = chk.to_dict()
            sides = "".join(st.side[0] + ("~" if st.tail else "") for st in plan.steps)
            print(f"  {name:>15} {mu:4.1f} {plan.length:6d} {sides:>12} {plan.belt_width:7.4g} {flag or '-':>4} "
                  f"{d['success_fraction']:8.0%}  {fences:<50} "
                  f"{'-' if spread is None else f'{spread:.1f}':>11} {'-' if lat is None else f'{lat:.2f}':>8} "
                  f"{d['cpu_seconds_per_start']:8.2f}s", flush=True)
            if json_path:
                with open(json_path, "w") as fh:
                    json.dump(out, fh, indent=1)


def threaded_rows(part, threads, pushes=4):
    """Wall time of ``pushes`` random pushes on one cached rig: serially and from ``threads`` threads."""
    from concurrent.futures import ThreadPoolExecutor

    rng = np.random.default_rng(2)
    rig = sim.make_rig(part)
    cases = [(rng.uniform(0, 2 * np.pi), rng.uniform(0.2, np.pi - 0.2), rng.uniform(0, 1))
             for _ in range(pushes)]

    def push(case):
        return sim.push_once(part, *case, rig=rig)

    t0 = time.perf_counter()
    serial = [push(c).phi for c in cases]
    t1 = time.perf_counter()
    with ThreadPoolExecutor(max_workers=threads) as pool:
        threaded = [r.phi for r in pool.map(push, cases)]
    t2 = time.perf_counter()
    same = "the same results" if serial == threaded else "DIFFERENT results"
    print(f"\none cached rig, {pushes} pushes of the rectangle: {t1 - t0:.2f} s wall serially, "
          f"{t2 - t1:.2f} s from {threads} threads ({same})")


def squeeze_rows(starts, parts):
    """CPU per squeeze / push-grasp on the jaw rig, and a squeeze plan."""
    from types import SimpleNamespace

    parts = dict(parts)
    parts.pop("triangle 3-4-5", None)
    parts["thin-l"] = load_part_file(os.path.join(ROOT, "configs/parts/thin-l.yaml")).part
    rng = np.random.default_rng(1)
    print(f"\nparallel jaws (speed {sim.JAW_SPEED} m/s, hold at {sim.JAW_FORCE:g} N), 10 random starts:")
    print(f"  {'part':>18} {'hull':>5} {'squeeze':>8} {'max':>7} {'push-grasp':>10} {'max':>7}")
    for name, p in parts.items():
        rig = sim.make_jaw_rig(p)
        x = rng.uniform(0, 2 * np.pi, 10)
        sq = np.array([sim.squeeze_once(p, v, rig=rig).cpu_time for v in x])
        pg = np.array([sim.squeeze_once(p, v, rig=rig, push_first=True, mu=0.3).cpu_time for v in x])
        print(f"  {name:>18} {len(p.hull):5d} {sq.mean():7.3f}s {sq.max():6.3f}s {pg.mean():9.3f}s {pg.max():6.3f}s")
    rect = parts["rectangle 2x1"]
    plan = SimpleNamespace(model="squeeze", final=0.0, friction=Friction(0.3),
                           steps=[SimpleNamespace(alpha=a, action="squeeze") for a in (0.0, np.pi / 4)])
    rep = sim.simulate_plan(rect, plan, starts=starts)
    print(f"  rectangle squeeze plan (0, 45 deg): {rep.successes}/{rep.starts} oriented, "
          f"{rep.cpu_time / (2 * starts):.3f} s CPU per squeeze, {rep.wall_time:.1f} s wall")


if __name__ == "__main__":
    main()
