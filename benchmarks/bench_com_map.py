"""Speed of ``feederplan com-map`` (prints its figures; asserts nothing).

Run:  python benchmarks/bench_com_map.py [--part l-bracket] [--grid 30] [--jobs 1 2] [--rays 72]

A 30 x 30 CoM map of a bundled polygon part (the L-bracket by default: 750 of the
900 grid points lie inside its convex hull) for the push and conveyor models at
the part file's friction, with the part file's default tolerance class, once per
``--jobs`` value; then the CoM region of the part's own push plan
(``feederplan com-map --plan``). The issue's aim: the map within 10 s on the
project's 2-core machine. Wall and CPU times (this process and its workers) are
printed: on a machine shared with other work the wall time says little. Each map
is also checked to be the same for every job count.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

from feederplan.planning.solver import solve
from feederplan.readwrite.config import load_part_file
from feederplan.studies.com_map import com_map, com_region


def _cpu() -> float:
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", default="l-bracket", help="a bundled part (configs/parts/NAME.yaml)")
    ap.add_argument("--grid", type=int, default=30)
    ap.add_argument("--jobs", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--rays", type=int, default=72)
    args = ap.parse_args()
    pf = load_part_file(os.path.join(ROOT, "configs", "parts", f"{args.part}.yaml"))
    tol = pf.tolerance_class()
    print(f"{pf.part.name}: {len(pf.part.hull)} hull vertices, mu = {pf.friction}, "
          f"tolerance {tol.outline:g}/{tol.com:g} {pf.part.units}")
    first = None
    for jobs in args.jobs:
        t0, c0 = time.perf_counter(), _cpu()
        m = com_map(pf.part, pf.friction, models="both", spec=pf.feeder, grid=args.grid, tolerance=tol, jobs=jobs,
                    progress=False)
        wall, cpu = time.perf_counter() - t0, _cpu() - c0
        cells = int(m.inside.sum())
        same = "" if first is None else ("  (the same map)" if m.to_dict() == first else "  (A DIFFERENT MAP)")
        first = first or m.to_dict()
        print(f"map {args.grid} x {args.grid} ({cells} cells x 2 models), jobs {jobs}: {wall:.2f} s wall, "
              f"{cpu:.2f} s CPU, {1e3 * cpu / (2 * cells):.2f} ms CPU per cell and model{same}")
    plan = solve(pf.part, pf.friction, pf.feeder.with_model("push"), n_starts=1000, tolerance=tol)
    for jobs in args.jobs:
        t0, c0 = time.perf_counter(), _cpu()
        r = com_region(pf.part, plan, rays=args.rays, jobs=jobs, progress=False)
        wall, cpu = time.perf_counter() - t0, _cpu() - c0
        print(f"region of the {plan.length}-push plan, {args.rays} rays, jobs {jobs}: {wall:.2f} s wall, "
              f"{cpu:.2f} s CPU; area {r.area:.4g} {pf.part.units}^2, "
              f"com_tolerance {r.com_tolerance:.4g} {pf.part.units}")


if __name__ == "__main__":
    main()
