"""The conveyor model: fixed fences across a moving belt, alternating sides.

A fence's push function depends on its side only (tau = 90 -+ theta while
the part slides along it); the fence angle beta sets the offset between
consecutive fences (docs/mechanics.md, "Conveyor fences"). The plan is the
forward search of :mod:`feederplan.planning.fences`.

References
----------
.. [1] R.-P. Berretty, K. Goldberg, M. H. Overmars, A. F. van der Stappen,
   "Computing fence designs for orienting parts", Comput. Geom. 10, 1998.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..mechanics.friction import Friction
from ..mechanics.vote import VoteCurve
from .actions import tau_map, tau_set
from .arcs import StepMap
from .plan import PlanStep

__all__ = ["FenceSide", "fence_sides"]


@dataclass(frozen=True)
class FenceSide:
    """A conveyor side: its step map and the fence offsets it allows (radians).

    The offset of a fence is o = pi - beta on the left and o = beta on the
    right; the part's orientation relative to the fence is phi = omega - o.
    """

    side: str
    map: StepMap | None
    offsets: tuple
    tau_lo: float
    tau_hi: float


def fence_sides(vote: VoteCurve, period: float, friction: Friction, beta_range: tuple) -> dict:
    """The left and right fences' step maps and offset intervals.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> s = fence_sides(vc, np.pi, Friction(0.0), (np.radians(10), np.radians(75)))
    >>> np.degrees(s["left"].offsets).round(6).tolist(), np.degrees(s["right"].offsets).round(6).tolist()
    ([105.0, 170.0], [10.0, 75.0])
    """
    blo, bhi = beta_range
    tl, th = friction.theta_lo, friction.theta_hi
    out = {}
    for side, (t0, t1), O in (("left", (0.5 * np.pi - th, 0.5 * np.pi - tl), (np.pi - bhi, np.pi - blo)),
                              ("right", (0.5 * np.pi + tl, 0.5 * np.pi + th), (blo, bhi))):
        ts = tau_set(vote, t0, t1)
        out[side] = FenceSide(side, tau_map(vote, period, ts, label=side), (float(O[0]), float(O[1])),
                              ts.lo, ts.hi)
    return out


def _steps_conveyor(fp, sides, belt) -> list:
    steps = []
    for st in fp.steps:
        beta = np.pi - st.offset if st.side == "left" else st.offset
        s = sides[st.side]
        steps.append(PlanStep(side=st.side, beta=float(beta), fence_length=float(belt / np.sin(beta)),
                              tau_range=(s.tau_lo, s.tau_hi),
                              orientations=tuple(float(v) for v in st.orientations), margin=st.margin))
    return steps
