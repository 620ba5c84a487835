"""Which bundled parts have conveyor designs that hold on a belt: a brute force over fence angles.

Run:  python scripts/belt_designs.py [--max 6] [--step 1]

On a belt the part turns as it leaves each fence (docs/belt.md): off a straight tip by anything
from 0 to beta towards the belt's motion, off a curved tail by at most ``TAIL_END``. This script
searches, breadth-first over the sets of orientations the part may be in, for the shortest design
of alternating fences on a grid of angles whose every fence takes every orientation of that whole
departure interval to its plan. Each fence may be straight or tailed ("mixed"), or every fence
tailed ("tails", what ``solve --tails`` plans exactly); the last column lets tailed fences
follow one on the same side (a staircase, what ``solve`` falls back to when no alternating
design exists). It uses only the push functions, none of
the planner's search, and prints one line per part and friction: the lengths found, or "none" up
to ``--max`` fences. A grid search can only miss designs (narrow windows of angles), never invent
one: every design it reports holds on every orientation in the departure intervals.
"""

from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import feederplan as fp  # noqa: E402
from feederplan.mechanics.funnels import push_function  # noqa: E402
from feederplan.planning.belt import TAIL_END  # noqa: E402
from feederplan.readwrite.config import load_part_file  # noqa: E402

PARTS = ("rectangle", "hexagon", "l-bracket", "right-triangle", "trapezoid", "off-centre", "thin-l")
#: A fence along the belt's motion: the frame the part would leave in had it turned all the way.
ALONG = {"left": math.pi, "right": 0.0}


def funnels_met(p, lo: float, hi: float) -> set:
    """The stable orientations of every funnel of push function ``p`` that [lo, hi] meets."""
    b, s = np.asarray(p.breakpoints), np.asarray(p.stable)
    if hi - lo >= 2 * math.pi:
        return {round(float(v) % (2 * math.pi), 6) for v in s}
    out = set()
    lo2 = lo % (2 * math.pi)
    hi2 = lo2 + (hi - lo)
    m = len(b)
    for i in range(m):
        a0 = b[i]
        a1 = b[(i + 1) % m] + (2 * math.pi if i + 1 == m else 0.0)
        for k in (-1, 0, 1):
            if a1 + 2 * math.pi * k >= lo2 and a0 + 2 * math.pi * k <= hi2:
                out.add(round(float(s[i]) % (2 * math.pi), 6))
    return out


def leave_frame(side: str, offset: float, tailed: bool) -> float:
    """The frame a fence's end leaves the part in: its own offset, or the end of its tail."""
    if not tailed:
        return offset
    return ALONG[side] - TAIL_END if side == "left" else ALONG[side] + TAIL_END


def shortest(part, mu: float, modes: tuple, limit: int, step_deg: float, any_sides: bool = False):
    vote = fp.vote_curve(part)
    P = part.period
    theta = math.atan(mu)
    funcs = {"left": push_function(vote, 0.5 * math.pi - theta), "right": push_function(vote, 0.5 * math.pi + theta)}
    top = min(75.0, 90.0 - math.degrees(theta) - 2.0)
    betas = np.radians(np.arange(10.0, top + 1e-9, step_deg))

    def key(values):
        return tuple(sorted({round(v % P, 5) % round(P, 5) for v in values}))

    # a state: (side, the orientations relative to the frame the fence's end leaves them in, that frame)
    frontier = set()
    for side, p in funcs.items():
        for b in betas:
            o = math.pi - b if side == "left" else b
            for tailed in modes:
                leave = leave_frame(side, o, tailed)
                frontier.add((side, key(p.stable), round(leave, 9)))
    seen = {(s, k, round(f, 3)) for s, k, f in frontier}
    for depth in range(1, limit + 1):
        if any(len(k) == 1 for _, k, _ in frontier):
            return depth
        nxt = set()
        for side, rel, leave in frontier:
            turn = ALONG[side] - leave            # the departure: 0 .. turn, in the fence's sense
            for new in funcs:
                if new == side and not any_sides:
                    continue
                p = funcs[new]
                for b in betas:
                    o2 = math.pi - b if new == "left" else b
                    res = set()
                    for r in rel:
                        w = r + leave
                        lo, hi = (w, w + turn) if turn >= 0 else (w + turn, w)
                        res |= funnels_met(p, lo - o2, hi - o2)
                    for tailed in modes:
                        state = (new, key(res), round(leave_frame(new, o2, tailed), 9))
                        mark = (state[0], state[1], round(state[2], 3))
                        if mark not in seen:
                            seen.add(mark)
                            nxt.add(state)
        frontier = nxt
    return None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=6, help="longest design tried (default 6)")
    ap.add_argument("--step", type=float, default=1.0, help="grid of fence angles (deg, default 1)")
    args = ap.parse_args(argv)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    print(f"{'part':<16} {'mu':>4}  {'straight':>9} {'mixed':>6} {'tails':>6} {'tails, any sides':>17}"
          "   (fences; departure intervals held)")
    for name in PARTS:
        part = load_part_file(os.path.join(root, "configs", "parts", f"{name}.yaml")).part
        for mu in (0.0, 0.3):
            cells = [shortest(part, mu, modes, args.max, args.step)
                     for modes in ((False,), (False, True), (True,))]
            cells.append(shortest(part, mu, (True,), args.max, args.step, any_sides=True))
            text = ["none" if c is None else str(c) for c in cells]
            print(f"{name:<16} {mu:>4}  {text[0]:>9} {text[1]:>6} {text[2]:>6} {text[3]:>17}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
