"""Drop solids in MuJoCo and count where they settle, against the quasi-static pose odds (prints; asserts nothing).

Run:  python benchmarks/bench_poses.py [--drops 1000] [--seed 1] [--heights 0.001,0.05,0.2] [--bouncy]
                                      [--only "block 30x20x10,l-bracket.stl"]

For each solid (the 30 x 20 x 10 block, the bundled L-bracket with its hole, a
hexagonal prism 20 across and 8 thick) and each drop height, it drops the solid ``--drops`` times from uniformly random
orientations (scipy-free: normalised Gaussian quaternions from
``np.random.default_rng(seed)``), its lowest point ``height`` metres above a
plane, at rest, and simulates until it is still (or 4 s). The face it settles on
is the pose normal nearest to the body's downward direction. It prints, per
pose, the quasi-static odds (feederplan.mechanics.poses) and the share of drops,
and the total variation distance between the two distributions with its
sampling noise (the TV distance of ``--drops`` draws from the odds themselves,
averaged over 200 seeded resamplings).

The model: the solid scaled to metres (its file is in mm), steel (7800 kg/m^3),
its mesh's exact inertia; MuJoCo collides a mesh by its convex hull, which is
what a rest depends on. Plane friction 0.5, a 1 ms timestep, default (soft)
contacts, elliptic cones. ``--bouncy`` drops again (from the heights above 2 mm) onto
contacts of MuJoCo's direct stiffness/damping form (:data:`BOUNCY_SOLREF`, a restitution of
about 0.6): a part that bounces leaves the quasi-static regime.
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

from feederplan.geometry.solid import box_mesh, make_solid, prism_mesh  # noqa: E402
from feederplan.mechanics.poses import stable_poses  # noqa: E402


def solids():
    from feederplan.readwrite.solid_file import read_stl

    v, f = read_stl(os.path.join(ROOT, "configs", "parts", "l-bracket.stl"), where="l-bracket.stl")
    t = np.radians(np.arange(6) * 60)
    return {"block 30x20x10": make_solid(*box_mesh(30, 20, 10)),
            "l-bracket.stl": make_solid(v, f),
            "hexagonal prism": make_solid(*prism_mesh(np.c_[10 * np.cos(t), 10 * np.sin(t)], 8))}


#: Contacts of the --bouncy runs: MuJoCo's direct (stiffness, damping) form, about 0.6 restitution.
BOUNCY_SOLREF = "-100000 -100"


def model_xml(solid, friction=0.5, solref=None):
    v = (solid.vertices - solid.com) * 1e-3
    verts = " ".join(f"{x:.9g}" for x in v.ravel())
    faces = " ".join(str(int(i)) for i in solid.faces.ravel())
    soft = f' solref="{solref}"' if solref else ""
    return f"""
<mujoco>
  <option timestep="0.001" cone="elliptic" gravity="0 0 -9.81"/>
  <compiler inertiafromgeom="true"/>
  <asset><mesh name="part" vertex="{verts}" face="{faces}" inertia="exact"/></asset>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1" friction="{friction} 0.005 0.0001"{soft}/>
    <body name="part" pos="0 0 0.5">
      <freejoint/>
      <geom type="mesh" mesh="part" density="7800" friction="{friction} 0.005 0.0001"{soft}/>
    </body>
  </worldbody>
</mujoco>"""


def random_quaternions(n, rng):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1)[:, None]


def drop(model, data, q, height, verts_m, max_time=4.0):
    import mujoco

    mujoco.mj_resetData(model, data)
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, q)
    R = R.reshape(3, 3)
    low = (verts_m @ R.T)[:, 2].min()
    data.qpos[:3] = [0, 0, height - low]
    data.qpos[3:7] = q
    still = 0
    while data.time < max_time:
        mujoco.mj_step(model, data)
        if np.linalg.norm(data.qvel[:3]) < 1e-4 and np.linalg.norm(data.qvel[3:]) < 1e-3:
            still += 1
            if still > 200:
                break
        else:
            still = 0
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, data.qpos[3:7])
    return R.reshape(3, 3).T @ np.array([0.0, 0.0, -1.0])     # the downward direction in the body frame


def tv(p, q):
    return 0.5 * float(np.abs(np.asarray(p) - np.asarray(q)).sum())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--drops", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--heights", default="0.001,0.05,0.2", help="drop heights of the lowest point, metres")
    ap.add_argument("--bouncy", action="store_true", help="also drop onto bouncy contacts (restitution about 0.6)")
    ap.add_argument("--only", help="the solids to drop, comma separated (default all)")
    args = ap.parse_args(argv)
    import mujoco

    runs = [(float(h), None) for h in args.heights.split(",")]
    if args.bouncy:
        runs += [(h, BOUNCY_SOLREF) for h, _ in runs if h > 0.002]
    for name, solid in solids().items():
        if args.only and name not in args.only.split(","):
            continue
        poses = stable_poses(solid)
        normals = np.array([p.normal for p in poses])
        odds = np.array([p.probability for p in poses])
        verts_m = (solid.vertices - solid.com) * 1e-3
        print(f"\n{name}: {len(poses)} poses")
        rows = []
        for h, solref in runs:
            model = mujoco.MjModel.from_xml_string(model_xml(solid, solref=solref))
            data = mujoco.MjData(model)
            rng = np.random.default_rng(args.seed)
            counts = np.zeros(len(poses))
            off = 0
            t0 = time.perf_counter()
            for q in random_quaternions(args.drops, rng):
                down = drop(model, data, q, h, verts_m)
                k = int(np.argmax(normals @ down))
                if normals[k] @ down < np.cos(np.radians(3)):
                    off += 1            # not flat on a face (still rocking, or on an edge)
                counts[k] += 1
            share = counts / counts.sum()
            noise = np.mean([tv(np.bincount(np.random.default_rng(s).choice(len(odds), args.drops, p=odds),
                                            minlength=len(odds)) / args.drops, odds) for s in range(200)])
            label = f"{h * 1000:g} mm" + (" bouncy" if solref else "")
            rows.append((label, share, tv(share, odds), noise, off, time.perf_counter() - t0))
        print(f"{'pose':>4} {'normal':<22} {'odds':>7} " + " ".join(f"{r[0]:>15}" for r in rows))
        for k, p in enumerate(poses):
            nv = "(" + ", ".join(f"{x:.2g}" for x in np.where(np.abs(p.normal) < 1e-9, 0, p.normal)) + ")"
            print(f"{k + 1:4d} {nv:<22} {p.probability:7.2%} " + " ".join(f"{r[1][k]:15.2%}" for r in rows))
        for label, _share, d, noise, off, secs in rows:
            print(f"drop {label}: total variation distance {d:.3f} (sampling noise alone ~{noise:.3f} "
                  f"for {args.drops} drops); {off} not flat within 3 deg; {secs:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
