"""The free-push model: a fence pushes the part in direction delta, after any rotation alpha.

Free pushes are friction-proof when delta lies inside the smallest friction
cone of the range (tau = delta for every mu); one push per topology cell of
tau is enough for polygons, because within a cell the breakpoints all move
with slope 1 and the funnel widths do not change. For curved outlines widths
do change, so a grid of taus is added. When no allowed delta is
friction-proof, the end of the range nearest the cone is used: its tau
interval lies inside every other's, so its outcomes are a subset of theirs.
The plan is Goldberg's chain of widest arcs (:func:`feederplan.planning.arcs.free_plan`).

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", 1993.
.. [2] M. T. Mason, "Mechanics and planning of manipulator pushing
   operations", Int. J. Robotics Research 5(3), 1986.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..mechanics.friction import Friction
from ..mechanics.funnels import effective_direction
from ..mechanics.vote import VoteCurve
from .actions import CURVED_TAU_STEP, _cells, _extrema, tau_map, tau_set
from .feeder import FeederSpec
from .plan import PlanStep

__all__ = ["PushAction", "push_actions"]


@dataclass(frozen=True)
class PushAction:
    """A free push in direction delta (radians), with its tau interval.

    ``direction_margin`` is how far tau may move before a stable orientation
    appears or vanishes (inf when none can; 0 for a push outside the cone).
    """

    delta: float
    tau_lo: float
    tau_hi: float
    direction_margin: float = np.inf


def push_actions(vote: VoteCurve, period: float, friction: Friction, spec: FeederSpec) -> list:
    """The step maps of the free pushes worth trying, largest direction margin first.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> [round(float(np.degrees(m.label.delta)), 2) for m in push_actions(vc, np.pi, Friction(0.6), FeederSpec())]
    [90.0, 61.24, 118.76]
    """
    dlo, dhi = spec.delta_range
    tl, th = friction.theta_lo, friction.theta_hi
    ext = _extrema(vote)
    out = []
    fp_lo, fp_hi = max(dlo, 0.5 * np.pi - tl), min(dhi, 0.5 * np.pi + tl)
    if fp_lo <= fp_hi:
        taus = _cells(fp_lo, fp_hi, ext, include_ends=False)
        if vote.exact is False and fp_hi > fp_lo:
            n = int(np.ceil((fp_hi - fp_lo) / CURVED_TAU_STEP))
            taus = sorted(set(taus) | set(np.linspace(fp_lo, fp_hi, n + 1)[1:-1]))
        for t in taus:
            dm = float(np.min(np.abs(ext - t))) if len(ext) else np.inf
            ts = tau_set(vote, t, t)
            out.append((dm, PushAction(float(t), ts.lo, ts.hi, dm), ts))
    else:
        d = dhi if dhi < 0.5 * np.pi - tl else dlo
        t_a = float(effective_direction(d, tl))
        t_b = float(effective_direction(d, th))
        ts = tau_set(vote, min(t_a, t_b), max(t_a, t_b))
        dm = 0.0 if len(ext) else np.inf
        out.append((dm, PushAction(float(d), ts.lo, ts.hi, dm), ts))
    out.sort(key=lambda r: -r[0])
    maps = [tau_map(vote, period, ts, label=a) for _, a, ts in out]
    return [m for m in maps if m is not None]


def _steps_push(fp) -> list:
    steps = []
    for k, st in enumerate(fp.steps):
        a = st.label
        steps.append(PlanStep(alpha=float(st.alpha), delta=float(a.delta), tau_range=(a.tau_lo, a.tau_hi),
                              orientations=tuple(float(v) for v in st.orientations),
                              margin=st.margin if k else np.inf, direction_margin=a.direction_margin))
    return steps
