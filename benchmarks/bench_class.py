"""The adversarial class check over seeded random polygons and the bundled parts.

For every part and every (model, mu) case the planner's plan for the tolerance class is run
through :func:`feederplan.testing.check_class` (boundary parts of the class and a search for one
that breaks the plan; no code shared with the proof). Prints, per tolerance, how many plans were
printed, how many the adversary broke, and the smallest margin it found.

    python benchmarks/bench_class.py --polygons 200            # the issue's run
    python benchmarks/bench_class.py --polygons 20 --bundled   # a quick one
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import feederplan as fp  # noqa: E402
from feederplan.geometry.tolerance import Tolerance  # noqa: E402
from feederplan.testing import check_plan  # noqa: E402

CASES = [("push", 0.0), ("push", 0.3), ("push", 0.6), ("conveyor", 0.0), ("conveyor", 0.3)]
RELATIVE = [1e-3, 5e-3]


def random_parts(n: int, seed0: int = 0):
    from polygons import random_star_polygon

    rng = np.random.default_rng(seed0)
    for i in range(n):
        k = int(rng.integers(6, 17))
        yield f"star{i}", fp.make_part(random_star_polygon(k, 1000 + i), name=f"star{i}")


def bundled_parts():
    root = Path(fp.__file__).parent / "parts"
    for p in sorted(root.glob("*.yaml")):
        pf = fp.load_part_file(p)
        if not pf.part.curved:
            yield p.stem, pf.part


def run(parts, cases, relatives, *, verbose=False, seed=0):
    rows = {r: {"plans": 0, "broken": 0, "no_plan": 0, "worst": math.inf, "time": 0.0, "fails": []}
            for r in relatives}
    for name, part in parts:
        for model, mu in cases:
            spec = fp.FeederSpec(model) if model != "conveyor" else fp.FeederSpec(model, tails=False)
            for rel in relatives:
                t = rel * part.size
                row = rows[rel]
                try:
                    plan = fp.solve(part, fp.Friction(mu), spec, tolerance=Tolerance(t, t), n_starts=200)
                except fp.NoPlanError:
                    row["no_plan"] += 1
                    continue
                except fp.InternalError as why:
                    row.setdefault("internal", []).append(f"{name} {model} mu={mu} rel={rel}: {why}")
                    print(f"{name} {model} mu={mu} rel={rel}: internal error: {why}", flush=True)
                    continue
                if plan.length == 0:
                    continue
                row["plans"] += 1
                t0 = time.perf_counter()
                r = check_plan(plan, seed=seed)
                row["time"] += time.perf_counter() - t0
                row["worst"] = min(row["worst"], r.worst_margin_deg)
                if not r.ok:
                    row["broken"] += 1
                    row["fails"].append(f"{name} {model} mu={mu} rel={rel}: {r.details[0]}")
                if verbose:
                    print(f"{name:10s} {model:9s} mu={mu:<4g} rel={rel:g}: {plan.length} steps, "
                          f"{'BROKEN' if not r.ok else 'holds'} ({r.tried} parts, worst margin "
                          f"{r.worst_margin_deg:.3f} deg)", flush=True)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--polygons", type=int, default=20)
    ap.add_argument("--bundled", action="store_true")
    ap.add_argument("-v", "--verbose", action="store_true")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    parts = list(random_parts(args.polygons))
    if args.bundled:
        parts += list(bundled_parts())
    t0 = time.perf_counter()
    rows = run(parts, CASES, RELATIVE, verbose=args.verbose, seed=args.seed)
    print(f"{len(parts)} parts x {len(CASES)} (model, mu) cases, {time.perf_counter() - t0:.0f} s")
    print("tolerance  plans  broken  no plan  smallest margin found (deg)  check time (s)")
    for rel, row in rows.items():
        print(f"{rel:9g}  {row['plans']:5d}  {row['broken']:6d}  {row['no_plan']:7d}  {row['worst']:27.3f}  "
              f"{row['time']:14.1f}")
        for f in row["fails"][:10]:
            print("   ", f)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
