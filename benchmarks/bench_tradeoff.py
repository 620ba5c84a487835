"""Speed of the friction trade-off table on the bundled parts (prints it; asserts nothing).

Run:  python benchmarks/bench_tradeoff.py [--models push,conveyor] [--mu 0:1] [--tolerance file|0]

For every bundled polygon part (configs/parts/*.yaml with a polygon
outline) and model, the trade-off table over the friction range with a
1 deg margin (:func:`feederplan.planning.tradeoff.tradeoff`): per plan
length, the widest interval one plan holds over, its ends from the
mechanics. The aim (issue "Design knobs, exactly") is a table within 2 s
for a bundled polygon part. Each row's plan is solved, proved and
re-simulated with 10,000 starts at 21 friction values; that is timed too.
``--tolerance file`` plans each part's own tolerance class (the default
of ``feederplan sweep``), ``0`` the drawings as exact.
"""

from __future__ import annotations

import argparse
import glob
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

from feederplan.geometry.tolerance import Tolerance
from feederplan.planning.tradeoff import tradeoff
from feederplan.readwrite.config import load_part_file


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", default="push,conveyor")
    ap.add_argument("--mu", default="0:1")
    ap.add_argument("--tolerance", default="file", choices=("file", "0"))
    a = ap.parse_args(argv)
    lo, hi = (float(v) for v in a.mu.split(":"))
    parts = [load_part_file(p) for p in sorted(glob.glob(os.path.join(ROOT, "configs", "parts", "*.yaml")))]
    parts = [pf for pf in parts if not pf.part.curved]
    worst = 0.0
    print(f"trade-off tables over mu in [{lo:g}, {hi:g}], margin 1 deg, tolerance "
          f"{'of each part file' if a.tolerance == 'file' else '0 (drawings exact)'}:")
    for pf in parts:
        tol = pf.tolerance_class() if a.tolerance == "file" else Tolerance(0.0, 0.0)
        for m in a.models.split(","):
            t0 = time.perf_counter()
            t = tradeoff(pf.part, pf.feeder, m, (lo, hi), min_margin=math.radians(1.0), tolerance=tol)
            dt = time.perf_counter() - t0
            worst = max(worst, dt)
            rows = "; ".join(f"{r.length}: [{r.mu_lo:.4g}, {r.mu_hi:.4g}] {r.limited_by[0]}/{r.limited_by[1]}"
                             for r in t.rows) or (t.reason or "no row")
            print(f"  {pf.part.name:<16} {m:<9} {dt:6.2f} s  {t.evaluations:4d} intervals searched  {rows}")
    print(f"slowest table: {worst:.2f} s (target <= 2 s)")


if __name__ == "__main__":
    main()
