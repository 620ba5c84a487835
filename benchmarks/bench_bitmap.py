"""Speed figures for the bitmap planner on arcs of cells (prints them; asserts nothing).

Run:  python benchmarks/bench_bitmap.py [--repeat N]

* Seeded random star-shaped polygons (``tests/polygons.py``: radii
  1 + 0.6 U(0, 1)) of 40, 200 and 1000 vertices, and near-round ones
  (radii 1 + 0.01 U: most vertices on the hull, long plans) of the same sizes.
* Both models, mu = 0, 0.3 and the range [0.2, 0.4], grid 0.5 deg, no length cap.
* Target: < 0.5 s for the 200-vertex star polygon at mu = 0, both models.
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
sys.path.insert(0, os.path.join(ROOT, "tests"))

from polygons import random_star_polygon  # noqa: E402

from feederplan.errors import NoPlanError  # noqa: E402
from feederplan.geometry.part import make_part  # noqa: E402
from feederplan.mechanics.friction import Friction  # noqa: E402
from feederplan.planning.bitmaps import RESOLUTION, bitmap_plan  # noqa: E402
from feederplan.planning.feeder import FeederSpec  # noqa: E402

FRICTIONS = {"0": Friction(0.0), "0.3": Friction(0.3), "[0.2,0.4]": Friction(0.2, 0.4)}


def run(part, friction, model, repeat):
    best, out = np.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        try:
            out = bitmap_plan(part, friction, FeederSpec(model, max_length=None)).length
        except NoPlanError as err:
            out = f"none ({err.reason})"
        best = min(best, time.perf_counter() - t)
    return out, best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="best of N runs (default 3)")
    args = ap.parse_args(argv)
    print(f"bitmap planner, grid {np.degrees(RESOLUTION):g} deg, no length cap, best of {args.repeat}")
    print(f"{'polygon':>14} {'hull':>5} {'model':>9} {'mu':>10} {'length':>12} {'time':>9}")
    for kind, spread in (("star", 0.6), ("near-round", 0.01)):
        for n in (40, 200, 1000):
            part = make_part(random_star_polygon(n, seed=1, spread=spread) * 10)
            for model in ("push", "conveyor"):
                for name, fr in FRICTIONS.items():
                    length, dt = run(part, fr, model, args.repeat)
                    print(f"{kind + ' ' + str(n):>14} {len(part.hull):>5} {model:>9} {name:>10} "
                          f"{str(length):>12} {dt:>8.3f}s", flush=True)


if __name__ == "__main__":
    main()
