"""Toppling in MuJoCo: a bar pushes a standing block at a height h; does it slide or tip? (prints; asserts nothing)

Run:  python benchmarks/bench_toppling.py [--mu-fence 0.3] [--mu-support 0.5] [--heights 6,8,10,11,12,13,15,18]

The block of docs/solids.md's example standing on a 10 x 20 face, 30 tall (mm, scaled to metres:
x 10 deep along the push, y 20 wide, z 30 high, steel), on a plane with friction ``mu_support``. A
horizontal bar (a capsule across the block's whole width, radius 1 mm) at height h moves in +x at
0.02 m/s on a slide joint whose velocity is re-imposed every step (docs/simulation.md's fence), with
friction ``mu_fence`` against the block (isotropic: the vertical component is what the toppling
condition is about). After the bar has travelled 20 mm the block has either slid (tilt under 5 deg)
or tipped (tilt over 20 deg). Theory (feederplan.mechanics.toppling): it tips exactly when
h > d_far / mu_s + mu_f d_fence = 5 / mu_s + 5 mu_f (mm); a contact a capsule's radius above the
belt has h at the capsule's axis. Elliptic cones, condim 3, noslip iterations, 0.5 ms steps.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

from feederplan.mechanics.toppling import topple_height  # noqa: E402

SIZE = np.array([10.0, 20.0, 30.0]) * 1e-3        # m: depth along the push, width, height
SPEED = 0.02                                       # m/s
TRAVEL = 0.02                                      # m


def xml(h, mu_f, mu_s):
    a, b, c = SIZE / 2
    return f"""
<mujoco>
  <option timestep="0.0005" cone="elliptic" noslip_iterations="20" gravity="0 0 -9.81"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="block" pos="0 0 {c}">
      <freejoint/>
      <geom name="block" type="box" size="{a} {b} {c}" density="7800"/>
    </body>
    <body name="bar" pos="{-a - 0.0011} 0 {h}">
      <joint name="slide" type="slide" axis="1 0 0"/>
      <geom name="bar" type="capsule" fromto="0 {-2 * b} 0 0 {2 * b} 0" size="0.001" density="2e7"
            contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <contact>
    <pair geom1="block" geom2="floor" friction="{mu_s} {mu_s} 0.0001 0.0001 0.0001" condim="3"/>
    <pair geom1="block" geom2="bar" friction="{mu_f} {mu_f} 0.0001 0.0001 0.0001" condim="3"/>
  </contact>
</mujoco>"""


def push(h, mu_f, mu_s):
    import mujoco

    model = mujoco.MjModel.from_xml_string(xml(h, mu_f, mu_s))
    data = mujoco.MjData(model)
    for _ in range(400):                     # settle
        mujoco.mj_step(model, data)
    x0 = data.qpos[7]
    while data.qpos[7] - x0 < TRAVEL and data.time < 5:
        data.qvel[6] = SPEED
        mujoco.mj_step(model, data)
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, data.qpos[3:7])
    tilt = np.degrees(np.arccos(np.clip(R.reshape(3, 3)[2, 2], -1, 1)))
    return tilt, data.qpos[0]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mu-fence", type=float, default=0.3)
    ap.add_argument("--mu-support", type=float, default=0.5)
    ap.add_argument("--heights", default="6,8,10,11,12,13,15,18", help="bar heights, mm")
    args = ap.parse_args(argv)
    a, b = SIZE[0] * 500, SIZE[1] * 500
    rect = np.array([[-a, -b], [a, -b], [a, b], [-a, b]])
    limit = topple_height(rect, rect, [0, 0], mu_fence=args.mu_fence, mu_support=args.mu_support,
                          credit_fence_friction=True)
    safe = topple_height(rect, rect, [0, 0], mu_fence=args.mu_fence, mu_support=args.mu_support)
    print(f"block 10 x 20 x 30 mm standing, mu_fence {args.mu_fence:g}, mu_support {args.mu_support:g}: "
          f"theory tips above h = {limit.max_height:.3g} mm (solve's conservative limit, the fence friction's "
          f"help not counted: {safe.max_height:.3g} mm)")
    print(f"{'h (mm)':>7} {'tilt (deg)':>10} {'slid (mm)':>9}  outcome   theory")
    for h in (float(x) for x in args.heights.split(",")):
        tilt, x = push(h * 1e-3, args.mu_fence, args.mu_support)
        outcome = "tipped" if tilt > 20 else ("slid" if tilt < 5 else "rocked")
        theory = "tips" if h > limit.max_height else "slides"
        print(f"{h:7.2f} {tilt:10.2f} {x * 1e3:9.2f}  {outcome:<8}  {theory}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
