"""Speed figures for the mechanics core and the planner (prints them; asserts nothing).

Run:  python benchmarks/bench_core.py

* PSD bitmap at 0.1 x 0.1 deg for a 50-vertex polygon and the rounded rectangle.
* Plan time for 10-, 50- and 200-vertex polygons and the rounded rectangle,
  both models, one mu and a range (API, in-process).
* The CLI end to end (``feederplan solve`` on a 50-vertex part, Python start-up included).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

from feederplan.errors import NoPlanError  # noqa: E402
from feederplan.geometry.part import make_part  # noqa: E402
from feederplan.mechanics.friction import Friction  # noqa: E402
from feederplan.mechanics.psd import push_stability_diagram  # noqa: E402
from feederplan.mechanics.vote import vote_curve  # noqa: E402
from feederplan.planning.feeder import FeederSpec  # noqa: E402
from feederplan.planning.solver import solve  # noqa: E402
from feederplan.readwrite.config import load_part_file  # noqa: E402


def random_polygon(n, seed=1):
    """A convex-ish random polygon with n vertices (a perturbed ellipse, convex hull kept)."""
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = 1.0
    return np.c_[30 * r * np.cos(t), 18 * r * np.sin(t)]


def best_of(fn, repeat=5):
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main():
    rr = load_part_file(os.path.join(ROOT, "configs/parts/rounded-rectangle.yaml")).part
    parts = {f"{n}-gon": make_part(random_polygon(n)) for n in (10, 50, 200)}
    parts["rounded-rectangle"] = rr
    print("PSD bitmap, 0.1 x 0.1 deg (3600 x 1800 pixels), best of 5:")
    for name in ("50-gon", "rounded-rectangle"):
        p = parts[name]
        vc = vote_curve(p)
        dt = best_of(lambda vc=vc: push_stability_diagram(vc, 0.3, resolution=np.radians(0.1)))
        print(f"  {name:>18} ({len(p.hull)} hull vertices): {dt * 1000:7.1f} ms")
    print("\nplan time (search + 10,000-start verification), best of 3:")
    print(f"  {'part':>18} {'model':>9} {'mu':>10} {'length':>6} {'time':>9}")
    for name, p in parts.items():
        for model in ("push", "conveyor"):
            for fr in (Friction(0.3), Friction(0.2, 0.4)):
                spec = FeederSpec(model)
                try:
                    length = solve(p, fr, spec).length
                    dt = best_of(lambda p=p, fr=fr, spec=spec: solve(p, fr, spec), repeat=3)
                    print(f"  {name:>18} {model:>9} {str(fr):>10} {length:6d} {dt * 1000:7.0f} ms")
                except NoPlanError as err:
                    print(f"  {name:>18} {model:>9} {str(fr):>10}   none  ({err})")
    print("\nCLI end to end, `feederplan solve` on the 50-gon (Python start-up included), best of 3:")
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "p50.yaml")
        pts = random_polygon(50)
        with open(path, "w") as fh:
            fh.write("name: p50\noutline:\n  polygon: " + str([[float(x), float(y)] for x, y in pts])
                     + "\nfriction:\n  mu: 0.3\n")
        for model in ("push", "conveyor"):
            cmd = [sys.executable, "-m", "feederplan", "solve", path, "--model", model]
            dt = best_of(lambda cmd=cmd: subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT), repeat=3)
            print(f"  {model:>9}: {dt:.2f} s")


if __name__ == "__main__":
    main()
