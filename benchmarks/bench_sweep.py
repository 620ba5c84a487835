"""Speed of ``feederplan sweep`` on the bundled catalogue (prints it; asserts nothing).

Run:  python benchmarks/bench_sweep.py [--jobs 2] [--starts 2000] [--mu 0:1.49:0.01]

150 friction values (0 to 1.49 in steps of 0.01) x every part in
configs/parts/*.yaml x both action models, on 2 worker processes. Each
grid solve and each range solve of the recommendation search verifies its
plan from 2000 initial orientations (the sweep's default ``--starts``;
``feederplan solve`` uses 10000), and the recommended plan is re-verified
at every grid mu of its interval with the same 2000 starts. The aim is
below 20 s on the project's 2-core machine. The CPU time (this process and
its workers) is printed too: on a machine shared with other work the wall
time says little.

With ``--against REV`` the same sweep runs first on commit REV (checked out
into a temporary git worktree), in the same run, and the ratio of CPU times
is printed: this machine's speed drifts by 2x between days, so only such a
ratio says whether a change made the sweep faster.
"""

from __future__ import annotations

import argparse
import glob
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

from feederplan.readwrite.config import load_part_file
from feederplan.readwrite.sweep_report import recommendation_text
from feederplan.studies import parse_mu_grid, sweep


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--starts", type=int, default=2000)
    ap.add_argument("--mu", default="0:1.49:0.01")
    ap.add_argument("--against", default="", help="also time the sweep of this commit, in the same run")
    a = ap.parse_args(argv)
    if a.against:
        with tempfile.TemporaryDirectory() as tmp:
            tree = os.path.join(tmp, "against")
            subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", tree, a.against],
                           check=True, capture_output=True)
            try:
                cmd = [sys.executable, os.path.join(tree, "benchmarks", "bench_sweep.py"), "--jobs", str(a.jobs),
                       "--starts", str(a.starts), "--mu", a.mu]
                out = subprocess.run(cmd, capture_output=True, text=True, cwd=tree,
                                     env=dict(os.environ, PYTHONPATH=tree)).stdout
            finally:
                subprocess.run(["git", "-C", ROOT, "worktree", "remove", "--force", tree], capture_output=True)
        print(f"{a.against}: " + out.splitlines()[0])
        then = float(re.search(r"\(([0-9.]+) s of CPU", out).group(1))
    parts = sorted(glob.glob(os.path.join(ROOT, "configs", "parts", "*.yaml")))
    n_mu = len(parse_mu_grid(a.mu))
    t0, c0 = time.perf_counter(), os.times()
    res = sweep([load_part_file(p) for p in parts], a.mu, models="both", jobs=a.jobs, n_starts=a.starts)
    dt, c1 = time.perf_counter() - t0, os.times()
    cpu = (c1.user - c0.user) + (c1.children_user - c0.children_user)
    n_plans = sum(1 for r in res.rows for m in res.models if r.length(m) is not None)
    n_range = sum(rec.range_solves for ps in res.parts for rec in ps.recommendations.values())
    print(f"sweep: {n_mu} mu x {len(parts)} parts x {len(res.models)} models "
          f"({n_mu * len(parts) * len(res.models)} grid solves, {n_plans} with a plan; "
          f"{n_range} range solves for the recommendations), {a.starts} starts, "
          f"jobs={a.jobs}: {dt:.1f} s ({cpu:.1f} s of CPU; the machine is shared, so compare CPU)")
    for ps in res.parts:
        for m in res.models:
            print("  " + recommendation_text(ps.recommendations[m]))
    if a.against:
        print(f"CPU time: {then:.1f} s at {a.against}, {cpu:.1f} s now: {then / cpu:.2f}x faster (target >= 3)")


if __name__ == "__main__":
    main()
