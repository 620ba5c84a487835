"""How tight the class proofs are: each class plan's length against lower bounds from sampled parts.

For seeded random star polygons at tolerances of 1e-3 and 5e-3 of the part's size, free pushes at
mu 0, 0.3, 0.6 and straight fences at mu 0 and 0.3, the planner's plan for the tolerance class is
compared with two bounds from N parts on the class's boundary (every vertex moved by the full
tolerance in its own direction, the centre of mass on its circle):

* ``own``: the longest of the N parts' own shortest plans (each planned exactly as drawn). Every
  plan for the class orients each of them, so the class's shortest plan is never shorter: a true
  lower bound.
* ``joint`` (free pushes): the shortest plan that holds on all N parts at once: each action's step
  map is the union of the N parts' exact push functions at that action (the plan may end in an arc
  as wide as two edge tilts: each part rests on its own copy of the final edge), and the plan found
  is checked on each part by exact composition of its own step functions. The class planner's maps
  cover these parts too, so it is never shorter than this (over the same actions).

Prints the distribution of (class length - joint bound), the share within one step, and how often
the class gets no proved plan where the joint bound has one.

    python benchmarks/bench_tightness.py --polygons 40 --parts 12
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import feederplan as fp  # noqa: E402
from feederplan.mechanics.vote import vote_curve  # noqa: E402
from feederplan.planning.actions import cached_push_function, tau_cells, vote_extrema  # noqa: E402
from feederplan.planning.arcs import free_plan, step_map  # noqa: E402
from feederplan.planning.push import PushStep  # noqa: E402
from feederplan.planning.solver import shortest_length  # noqa: E402
from feederplan.planning.verify import prove_plan  # noqa: E402

CASES = [("push", 0.0), ("push", 0.3), ("push", 0.6), ("conveyor", 0.0), ("conveyor", 0.3)]
RELATIVE = [1e-3, 5e-3]


def boundary_parts(part, tol, n, rng):
    out = []
    for _ in range(n):
        t = rng.uniform(0, 2 * np.pi, len(part.outline))
        outline = part.outline + tol * np.column_stack([np.cos(t), np.sin(t)])
        a = rng.uniform(0, 2 * np.pi)
        try:
            m = fp.make_part(outline, com=part.com + tol * np.array([np.cos(a), np.sin(a)]))
        except fp.FeederplanError:
            continue
        if m.symmetry == 1:
            out.append(m)
    return out


def _joint_push(parts, mu, period, final_span):
    votes = [vote_curve(p) for p in parts]
    theta = np.arctan(mu)
    lo, hi = 0.5 * np.pi - theta, 0.5 * np.pi + theta
    cuts = np.concatenate([vote_extrema(v) for v in votes])
    taus = tau_cells(lo, hi, cuts, include_ends=False) if hi > lo else [0.5 * np.pi]
    maps = []
    for t in taus:
        m = step_map([cached_push_function(v, float(t)) for v in votes], period, label=float(t))
        if m is not None:
            maps.append(m)
    plan = free_plan(maps, final_span=final_span)
    steps = [PushStep(alpha=float(s.alpha), delta=float(s.label), tau_range=(s.label, s.label))
             for s in plan.steps]
    return steps, votes


def joint_bound(parts, model, mu, period, final_span):
    """(length, holds on every part) of the joint plan of free pushes, or (None, False) when there is
    none. Its final arc may be ``final_span`` wide (each part rests on its own copy of the final edge)."""
    if model != "push":
        return None, False
    try:
        steps, votes = _joint_push(parts, mu, period, final_span)
    except fp.NoPlanError:
        return None, False
    holds = True
    for v in votes:
        X = prove_plan(v, period, model, steps, 0.0, fp.Friction(mu)).sets[-1]
        holds = holds and len(X) == 1
    return len(steps), holds


def own_bound(parts, model, mu, spec):
    best = 0
    for p in parts:
        try:
            best = max(best, shortest_length(p, fp.Friction(mu), spec) or 10 ** 9)
        except fp.FeederplanError:
            return None
    return best if best < 10 ** 9 else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--polygons", type=int, default=20)
    ap.add_argument("--parts", type=int, default=12, help="boundary parts per class")
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args(argv)
    from polygons import random_star_polygon

    t0 = time.perf_counter()
    rows = {r: {"diff": Counter(), "own_diff": Counter(), "none_with_bound": 0, "none": 0, "plans": 0,
                "classes": 0} for r in RELATIVE}
    rng0 = np.random.default_rng(0)
    for i in range(args.polygons):
        k = int(rng0.integers(6, 17))
        part = fp.make_part(random_star_polygon(k, 1000 + i), name=f"star{i}")
        for model, mu in CASES:
            spec = fp.FeederSpec(model, tails=False) if model == "conveyor" else fp.FeederSpec(model)
            for rel in RELATIVE:
                row = rows[rel]
                row["classes"] += 1
                tol = rel * part.size
                members = boundary_parts(part, tol, args.parts, np.random.default_rng(1000 * i + 7))
                spread = 2 * np.arcsin(min(1.0, 2 * tol / np.min(np.hypot(*np.diff(
                    np.vstack([part.hull, part.hull[:1]]), axis=0).T))))
                joint, holds = joint_bound(members, model, mu, 2 * np.pi, spread)
                own = own_bound(members, model, mu, spec)
                try:
                    plan = fp.solve(part, fp.Friction(mu), spec, tolerance=fp.Tolerance(tol, tol), n_starts=200)
                    n = plan.length
                except fp.NoPlanError:
                    n = None
                if n is None:
                    row["none"] += 1
                    row["none_with_bound"] += joint is not None and holds
                else:
                    row["plans"] += 1
                    if joint is not None:
                        row["diff"][n - joint] += 1
                    if own is not None:
                        row["own_diff"][n - own] += 1
                if args.verbose:
                    print(f"star{i:<3d} {model:8s} mu={mu:<4g} rel={rel:g}: class {n}, joint {joint} "
                          f"({'holds' if holds else 'not on all'}), own {own}", flush=True)
    print(f"{args.polygons} polygons x {len(CASES)} (model, mu) cases, {args.parts} boundary parts per class, "
          f"{time.perf_counter() - t0:.0f} s")
    print("tolerance  classes  plans  within 1 of joint  class - joint (count)          no plan  "
          "no plan, joint has one")
    for rel, row in rows.items():
        d = row["diff"]
        tot = sum(d.values())
        within = sum(c for k, c in d.items() if k <= 1)
        dist = ", ".join(f"{k:+d}: {d[k]}" for k in sorted(d))
        share = row["none_with_bound"] / max(row["classes"], 1)
        print(f"{rel:9g}  {row['classes']:7d}  {row['plans']:5d}  {within:5d} ({within / max(tot, 1):6.1%})    "
              f"{dist:30s} {row['none']:7d}  {row['none_with_bound']:4d} ({share:.1%})")
        od = row["own_diff"]
        print(f"{'':9s}  class - own bound: " + ", ".join(f"{k:+d}: {od[k]}" for k in sorted(od)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
