"""Fence designs against push plans, and against the planner of an earlier commit (prints; asserts nothing).

Run:  python benchmarks/bench_fences.py [--sizes 200,1000,5000] [--seeds 1,2,3] [--against 8fe64a0]
                                        [--against-sizes 200,1000,5000] [--no-cli]
      python benchmarks/bench_fences.py --startup-only --against d8a2d88 [--startup-repeat 7]

This machine's speed drifts by 2x between days, so every figure is timed
against the commit before the array fence search (``--against``, checked
out into a temporary git worktree) in the same run, on the same random
star polygons (tests/polygons.py), at mu = 0 and the default fence angles,
the drawing taken as exact:

* **in process**, best of 3 (1 for the earlier commit at 5000 vertices,
  which takes about a minute): the fence design (``fence_sides`` +
  ``fence_plan``, after the vote curve) and the push plan (``push_actions`` +
  ``free_plan``), with the design's length and margin from both commits;
* **end to end** (unless ``--no-cli``), ``feederplan solve`` on a
  1000-vertex part file, ``--model conveyor`` and ``--model push``, with
  ``--tolerance 0 --com-tolerance 0`` (Python start-up, part file,
  planning, proof, 10000-start re-simulation, printing), best of 3;
* **start-up**: ``python -c "import numpy, shapely"`` against ``python -m
  feederplan solve`` on the bundled rectangle (whose planning takes a few
  milliseconds), this checkout's and the ``--against`` commit's, the three
  interleaved, best of 7 (``--startup-repeat``), with bytecode written to a
  private cache (as after ``pip install``); and, from ``python -X
  importtime``, every module that ``solve`` imports beyond numpy and
  shapely, with its own time. ``--startup-only`` prints only this.

Targets (issue 17): fence designs at least 25x faster than the earlier
commit at 1000 vertices and 50x at 5000, push plans no slower; ``solve`` with
fences within 1.3x of ``solve`` with pushes on the same 1000-vertex part;
start-up at most 0.1 s beyond numpy and shapely.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

#: The commit before the array fence search (issue 17).
BASELINE = "8fe64a0"


def worker(sizes, seeds, repeat_big):
    """Time this checkout's planners (run with the checkout first on sys.path); one JSON line per case."""
    sys.path.insert(0, os.path.join(ROOT, "tests"))     # the random polygons of this checkout
    import numpy as np
    from polygons import star_polygon

    from feederplan.geometry.part import make_part
    from feederplan.mechanics.friction import Friction
    from feederplan.mechanics.vote import vote_curve
    from feederplan.planning.arcs import free_plan
    from feederplan.planning.conveyor import fence_sides
    from feederplan.planning.feeder import FeederSpec
    from feederplan.planning.fences import fence_plan
    from feederplan.planning.push import push_actions

    fr = Friction(0.0)

    def best(f, repeat):
        out, t_best = None, np.inf
        for _ in range(repeat):
            t = time.perf_counter()
            out = f()
            t_best = min(t_best, time.perf_counter() - t)
        return out, t_best

    beta = FeederSpec("conveyor").usable_beta_range(fr)[0]
    for n in sizes:
        for seed in seeds:
            part = make_part(star_polygon(n, seed))
            vote = vote_curve(part)
            repeat = repeat_big if n >= 5000 else 3
            fence, t_fence = best(lambda p=part, v=vote: fence_plan(fence_sides(v, p.period, fr, beta)), repeat)
            push, t_push = best(lambda p=part, v=vote: free_plan(push_actions(v, p.period, fr, FeederSpec("push"))),
                                repeat)
            print(json.dumps({"n": n, "seed": seed, "fence_s": t_fence, "fences": fence.length,
                              "margin_deg": float(np.degrees(fence.margin)), "push_s": t_push,
                              "pushes": push.length}), flush=True)


def run_worker(checkout, sizes, seeds, repeat_big):
    env = dict(os.environ, PYTHONPATH=checkout)
    cmd = [sys.executable, os.path.abspath(__file__), "--worker", "--sizes", ",".join(map(str, sizes)),
           "--seeds", ",".join(map(str, seeds)), "--repeat-big", str(repeat_big)]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=checkout)
    if out.returncode:
        raise SystemExit(f"benchmark worker in {checkout} failed:\n{out.stderr}")
    return {(r["n"], r["seed"]): r for r in map(json.loads, out.stdout.splitlines())}


def _best_wall(cmd, repeat, env=None, cwd=None):
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=False, env=env, cwd=cwd)
        best = min(best, time.perf_counter() - t)
    return best


def cli_times(tmp):
    sys.path.insert(0, os.path.join(ROOT, "tests"))
    import numpy as np
    from polygons import star_polygon

    path = os.path.join(tmp, "star1000.yaml")
    with open(path, "w") as fh:
        fh.write(f"name: star1000\noutline:\n  polygon: {np.round(star_polygon(1000, 1), 9).tolist()}\n"
                 "friction:\n  mu: 0.0\n")
    base = [sys.executable, "-m", "feederplan", "solve", path, "--tolerance", "0", "--com-tolerance", "0"]
    fences = _best_wall(base + ["--model", "conveyor"], 3)
    pushes = _best_wall(base + ["--model", "push"], 3)
    print(f"\nfeederplan solve, 1000-vertex star, mu = 0, end to end (best of 3): fences {fences:.3f} s, "
          f"pushes {pushes:.3f} s, ratio {fences / pushes:.2f} (target <= 1.3)")


def startup(tmp, against=None, repeat=7):
    """The start-up figure, and the modules ``solve`` imports beyond numpy and shapely.

    ``against`` is ``(label, checkout)`` of an earlier commit, timed in the same rounds: each round
    runs the bare import, this checkout's ``solve`` and the earlier one's once, so that the
    machine's drift falls on all three alike.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = os.path.join(tmp, "pycache")
    rect = os.path.join(ROOT, "configs", "parts", "rectangle.yaml")
    solve = [sys.executable, "-m", "feederplan", "solve", rect, "--tolerance", "0", "--com-tolerance", "0"]
    # (label, command, checkout): ``-m`` puts the working directory first on sys.path, so each runs in its own
    runs = [("python -c 'import numpy, shapely'", [sys.executable, "-c", "import numpy, shapely"], ROOT),
            ("feederplan solve rectangle, this checkout", solve, ROOT)]
    if against is not None:
        runs.append((f"feederplan solve rectangle, {against[0]}", solve, against[1]))
    for _, cmd, tree in runs:
        subprocess.run(cmd, capture_output=True, env=dict(env, PYTHONPATH=tree), cwd=tree)   # writes the bytecode
    best = [float("inf")] * len(runs)
    for _ in range(repeat):
        for k, (_, cmd, tree) in enumerate(runs):
            best[k] = min(best[k], _best_wall(cmd, 1, dict(env, PYTHONPATH=tree), tree))
    print(f"\nstart-up (bytecode cached, best of {repeat}, the runs interleaved):")
    for k, ((label, _, _), t) in enumerate(zip(runs, best)):
        print(f"  {label} {t:.3f} s" + (f": {t - best[0]:.3f} s beyond (target <= 0.1)" if k else ""))

    def imported(cmd):
        err = subprocess.run([sys.executable, "-X", "importtime"] + cmd, capture_output=True, text=True,
                             env=dict(env, PYTHONPATH=ROOT), cwd=ROOT).stderr
        out = {}
        for line in err.splitlines():
            if "|" in line and "cumulative" not in line:
                own, _, name = line.split("|")
                out[name.strip()] = int(own.split(":")[1])
        return out

    bare_mods = imported(["-c", "import numpy, shapely"])
    rows = [(t, n) for n, t in imported(solve[1:]).items() if n not in bare_mods]
    print(f"modules imported by solve beyond numpy and shapely ({len(rows)}; own import time, "
          "as -X importtime reports it, which inflates it):")
    feeder = [r for r in rows if r[1].startswith("feederplan")]
    other = [r for r in rows if not r[1].startswith("feederplan")]
    for label, group in (("feederplan", feeder), ("others", other)):
        total = sum(r[0] for r in group) / 1e3
        names = ", ".join(f"{n} {t / 1e3:.1f}" for t, n in sorted(group, reverse=True))
        print(f"  {label} ({len(group)}, {total:.1f} ms): {names}")


def in_process(sizes, seeds, against, tree, old_sizes):
    """The fence designs and push plans of this checkout, and of ``against`` (checked out at ``tree``)."""
    now = run_worker(ROOT, sizes, seeds, 3)
    old = run_worker(tree, old_sizes, seeds, 1) if tree else {}
    print(f"fence designs and push plans in process, random star polygons, mu = 0 "
          f"(this checkout{' against ' + against if against else ''}):")
    print(f"{'vertices':>8} {'seed':>4} {'fences':>6} {'margin deg':>10} {'fence s':>9} {'push s':>8} "
          f"{'fence/push':>10}" + (f" {'then s':>8} {'then m':>8} {'speed-up':>8} {'push then':>9}"
                                   if old else ""))
    for key in sorted(now):
        r = now[key]
        row = (f"{r['n']:8d} {r['seed']:4d} {r['fences']:6d} {r['margin_deg']:10.4f} {r['fence_s']:9.4f} "
               f"{r['push_s']:8.4f} {r['fence_s'] / r['push_s']:10.1f}")
        o = old.get(key)
        if o is not None:
            same = "" if o["fences"] == r["fences"] else f" (then {o['fences']} fences!)"
            row += (f" {o['fence_s']:8.3f} {o['margin_deg']:8.4f} {o['fence_s'] / r['fence_s']:7.0f}x "
                    f"{o['push_s']:9.4f}{same}")
        print(row, flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="200,1000,5000")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--against", default=BASELINE, help="the commit to compare with ('' for none)")
    ap.add_argument("--against-sizes", default=None, help="sizes timed on the earlier commit (default: --sizes)")
    ap.add_argument("--no-cli", action="store_true")
    ap.add_argument("--startup-only", action="store_true", help="only the start-up figure (against --against)")
    ap.add_argument("--startup-repeat", type=int, default=7, help="rounds of the start-up figure (best of)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--repeat-big", type=int, default=3, help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    sizes = [int(v) for v in a.sizes.split(",")]
    seeds = [int(v) for v in a.seeds.split(",")]
    if a.worker:
        return worker(sizes, seeds, a.repeat_big)
    with tempfile.TemporaryDirectory() as tmp:
        tree = None
        if a.against:
            tree = os.path.join(tmp, "against")
            subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", tree, a.against],
                           check=True, capture_output=True)
        try:
            if not a.startup_only:
                old_sizes = sizes if a.against_sizes is None else [int(v) for v in a.against_sizes.split(",")]
                in_process(sizes, seeds, a.against, tree, old_sizes)
                if not a.no_cli:
                    cli_times(tmp)
            startup(tmp, (a.against, tree) if tree else None, a.startup_repeat)
        finally:
            if tree:
                subprocess.run(["git", "-C", ROOT, "worktree", "remove", "--force", tree], capture_output=True)
    shutil.rmtree(os.path.join(ROOT, "benchmarks", "__pycache__"), ignore_errors=True)


if __name__ == "__main__":
    main()
