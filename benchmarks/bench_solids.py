"""``feederplan solve part.stl`` end to end on a 10,000-triangle solid (prints the times; asserts nothing).

Run:  python benchmarks/bench_solids.py [--triangles 10000] [--repeat 3] [--starts 10000]

The solid: an L-bracket 8 mm thick (configs/parts/l-bracket.yaml's outline) whose
upright ends in a half-round top and whose foot has a round through hole, both
finely tessellated so that the STL has about ``--triangles`` triangles
(binary, written with scripts/make_bracket_stl.py's writer). It times, best of
``--repeat`` runs in a fresh interpreter each:

* ``python -c "import trimesh"``, for comparison: STL files are read with numpy, because this
  import alone (it imports scipy.spatial and more) takes most of the budget,
* ``feederplan solve part.stl --mu 0.3`` end to end (start-up, reading and checking the
  mesh, hull, poses and odds, a silhouette, a proved and re-simulated plan and a toppling
  limit per pose, the report),

and the same stages in process (read, poses, silhouettes, plans). Target: under 2 s end to end.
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
sys.path.insert(0, os.path.join(ROOT, "scripts"))


def bracket(triangles: int):
    """(vertices, faces) of the rounded, holed L-bracket with about ``triangles`` triangles."""
    from feederplan.geometry.solid import prism_mesh

    n = max(8, triangles // 8)         # 4 triangles per outline or hole vertex: half on the top, half on the hole
    t = np.linspace(0, np.pi, n)       # the upright's half-round top, centre (5, 20), radius 5
    top = np.c_[5 + 5 * np.cos(t), 20 + 5 * np.sin(t)]
    outline = np.r_[[[0, 0], [30, 0], [30, 10], [10, 10]], top, [[0, 20]]][:-1]
    s = np.linspace(0, 2 * np.pi, n, endpoint=False)
    hole = np.c_[20 + 3 * np.cos(s), 5 + 3 * np.sin(s)]
    return prism_mesh(outline, 8.0, holes=[hole])


def best(cmd, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True,
                           env={**os.environ, "PYTHONPATH": ROOT})
        times.append(time.perf_counter() - t0)
        if r.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} failed: {r.stderr.strip()}")
    return min(times), r.stdout


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--triangles", type=int, default=10_000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--starts", type=int, default=10_000)
    args = ap.parse_args(argv)
    from make_bracket_stl import binary_stl

    from feederplan.geometry.solid import make_solid

    v, f = bracket(args.triangles)
    solid = make_solid(v, f)
    d = tempfile.mkdtemp()
    path = os.path.join(d, "bracket-10k.stl")
    with open(path, "wb") as fh:
        fh.write(binary_stl(v, solid.faces))
    print(f"solid: {solid.n_triangles} triangles, {len(solid.vertices)} vertices ({path})")
    t_import, _ = best([sys.executable, "-c", "import trimesh"], args.repeat)
    t_bare, _ = best([sys.executable, "-c", "import numpy, shapely"], args.repeat)
    t_cli, out = best([sys.executable, "-m", "feederplan", "solve", path, "--mu", "0.3", "--starts",
                       str(args.starts)], args.repeat)
    print(f"python -c 'import numpy, shapely':   {t_bare:.2f} s")
    print(f"python -c 'import trimesh':          {t_import:.2f} s")
    print(f"feederplan solve (end to end):       {t_cli:.2f} s  (best of {args.repeat}; target < 2 s)")
    # the stages in process
    from feederplan.mechanics.friction import Friction
    from feederplan.mechanics.poses import stable_poses
    from feederplan.planning.solids import plan_solid
    from feederplan.readwrite.solid_file import load_solid_file

    t0 = time.perf_counter()
    sf = load_solid_file(path)
    t1 = time.perf_counter()
    poses = stable_poses(sf.solid)
    t2 = time.perf_counter()
    sp = plan_solid(sf.solid, Friction(0.3), n_starts=args.starts)
    t3 = time.perf_counter()
    planned = sum(p.plan is not None for p in sp.poses)
    print(f"in process: read and check {t1 - t0:.2f} s (numpy STL reader, hull), hull and poses {t2 - t1:.2f} s "
          f"({len(poses)} poses), silhouettes, plans and toppling {t3 - t2:.2f} s ({planned} poses planned)")
    print(out.splitlines()[0])
    return 0


if __name__ == "__main__":
    sys.exit(main())
