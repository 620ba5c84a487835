"""Planner at scale: plan length and time against the part's size (prints them; asserts nothing).

Run:  python benchmarks/bench_scale.py [--sizes 10,40,200,1000,5000] [--seeds 1] [--cli]

For seeded random star-shaped polygons (tests/polygons.py: radii 1 + 0.6 U(0, 1)
at jittered angles, no symmetry) of 10 to 5000 vertices, both models, at mu = 0
and mu = 0.3, it prints

* the shortest plan's length,
* the planning time in process (the arc planner with its margin search, after
  the vote curve is built), the proof (exact composition) and the sampled
  re-simulation (10000 starts),
* ``solve`` in process (planning, proof, re-simulation) with the drawing taken as exact and with
  the default tolerance class (1e-3 of the part's size, feederplan.geometry.tolerance), their
  ratio, and the plan length for the class,
* with ``--cli``, ``feederplan solve`` end to end (Python start-up, part file,
  planning, proof, re-simulation, printing) with the default tolerance, what part of it is
  start-up, the same with ``--tolerance 0 --com-tolerance 0``, and their ratio.

Targets on the project's 2-core machine: planning 200 vertices <= 10 ms and
1000 vertices <= 50 ms; the CLI on a 200-vertex part <= 0.35 s; ``solve`` with the default
tolerance at most twice its time with the drawing taken as exact.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "tests"))

from polygons import star_polygon  # noqa: E402

from feederplan.errors import NoPlanError  # noqa: E402
from feederplan.geometry.part import make_part  # noqa: E402
from feederplan.mechanics.friction import Friction  # noqa: E402
from feederplan.mechanics.vote import vote_curve  # noqa: E402
from feederplan.planning.arcs import free_plan  # noqa: E402
from feederplan.planning.conveyor import fence_sides
from feederplan.planning.feeder import FeederSpec  # noqa: E402
from feederplan.planning.fences import fence_plan  # noqa: E402
from feederplan.planning.push import push_actions  # noqa: E402
from feederplan.planning.solver import solve  # noqa: E402
from feederplan.planning.verify import prove_plan, verify_plan  # noqa: E402


def _best(f, repeat):
    out, best = None, np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return out, best


def plan_time(part, model, mu, repeat=3):
    """(length or reason, planning seconds): push functions, step maps, the arc search."""
    fr = Friction(mu)
    spec = FeederSpec(model)

    def run():
        vote = vote_curve(part)
        if model == "push":
            return free_plan(push_actions(vote, part.period, fr, spec)).length
        sides = fence_sides(vote, part.period, fr, spec.usable_beta_range(fr)[0])
        return fence_plan(sides).length

    try:
        vote_curve(part)                    # built once per part, cached
        return _best(run, repeat)
    except NoPlanError as err:
        return f"no plan ({err.reason})", float("nan")


def solve_times(part, model, mu, repeat=3):
    """(exact s, tolerance s, length for the class): ``solve`` in process, best of ``repeat``, the same run."""
    from feederplan.geometry.tolerance import default_tolerance

    out = []
    length = "-"
    for tol in (None, default_tolerance(part)):
        best = np.inf
        for _ in range(repeat):
            t = time.perf_counter()
            try:
                plan = solve(part, Friction(mu), FeederSpec(model), tolerance=tol)
                length = plan.length if tol is not None else length
            except NoPlanError as err:
                length = f"no ({err.reason})" if tol is not None else length
            best = min(best, time.perf_counter() - t)
        out.append(best)
    return out[0], out[1], length


def cli_time(part_file, model, mu, repeat=3, exact=False):
    cmd = [sys.executable, "-m", "feederplan", "solve", part_file, "--model", model, "--mu", str(mu)]
    if exact:
        cmd += ["--tolerance", "0", "--com-tolerance", "0"]
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=False)
        best = min(best, time.perf_counter() - t)
    t_start = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", "import feederplan.cli.main"], check=True)
        t_start = min(t_start, time.perf_counter() - t)
    return best, t_start


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="10,40,200,1000,5000")
    ap.add_argument("--seeds", default="1")
    ap.add_argument("--mu", default="0,0.3")
    ap.add_argument("--cli", action="store_true", help="also time feederplan solve end to end")
    a = ap.parse_args(argv)
    sizes = [int(v) for v in a.sizes.split(",")]
    seeds = [int(v) for v in a.seeds.split(",")]
    mus = [float(v) for v in a.mu.split(",")]
    print(f"{'vertices':>8} {'hull':>4} {'model':>8} {'mu':>4} {'length':>12} {'plan ms':>9} "
          f"{'proof ms':>9} {'sample ms':>9} {'exact s':>8} {'tol s':>7} {'ratio':>5} {'tol len':>7}"
          + (f" {'CLI s':>7} {'start-up':>8} {'CLI 0 s':>7} {'ratio':>5}" if a.cli else ""))
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            for seed in seeds:
                pts = star_polygon(n, seed)
                part = make_part(pts, name=f"star{n}-{seed}")
                path = os.path.join(tmp, f"star{n}-{seed}.yaml")
                with open(path, "w") as fh:
                    fh.write(f"name: star{n}-{seed}\noutline:\n  polygon: {np.round(pts, 9).tolist()}\n"
                             "friction:\n  mu: 0.0\n")
                for model in ("push", "conveyor"):
                    for mu in mus:
                        length, t_plan = plan_time(part, model, mu)
                        t_proof = t_sample = float("nan")
                        if isinstance(length, int):
                            plan = solve(part, Friction(mu), FeederSpec(model), n_starts=1000)
                            vote = vote_curve(part)
                            args = (vote, part.period, model, plan.steps, plan.final, Friction(mu))
                            _, t_proof = _best(lambda a=args: prove_plan(*a), 3)
                            _, t_sample = _best(lambda a=args: verify_plan(*a, prove=False), 1)
                        t_exact, t_tol, tol_len = solve_times(part, model, mu)
                        row = (f"{n:8d} {len(part.hull):4d} {model:>8} {mu:4g} {str(length):>12} "
                               f"{1e3 * t_plan:9.1f} {1e3 * t_proof:9.1f} {1e3 * t_sample:9.1f} "
                               f"{t_exact:8.3f} {t_tol:7.3f} {t_tol / t_exact:5.2f} {str(tol_len):>7}")
                        if a.cli:
                            t_cli, t_start = cli_time(path, model, mu)
                            t_cli0, _ = cli_time(path, model, mu, exact=True)
                            row += f" {t_cli:7.3f} {t_start / t_cli:8.0%} {t_cli0:7.3f} {t_cli / t_cli0:5.2f}"
                        print(row, flush=True)


if __name__ == "__main__":
    main()
