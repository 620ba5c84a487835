"""Stable orientations, funnels and push functions for one push.

Everything about a push is decided by the effective force direction
tau = clamp(delta, pi/2 - theta, pi/2 + theta). For a given tau the part
turns anticlockwise where psi(phi) > tau and clockwise where psi(phi) < tau
(Mason's rule via the median ray; see :mod:`feederplan.mechanics.vote`). A convergent
boundary, where psi falls through tau as phi increases, is a stable
orientation; a divergent boundary, where psi rises through tau, is a funnel
breakpoint. The push function maps every phi to the stable orientation of
its funnel: a monotone step function on the circle.

Ties (psi within ``TIE_TOL`` of tau) count as clockwise; only a part whose
psi equals tau everywhere (a disc about its centre under a normal push) is
reported as translating without turning.

References
----------
.. [1] M. T. Mason, "Mechanics and planning of manipulator pushing operations", 1986.
.. [2] R. C. Brost, "Automatic grasp planning in the presence of uncertainty", 1988.
.. [3] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10, 1993.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..tolerances import REFINE_TOL, TIE_TOL
from .roots import brent
from .vote import TWO_PI, VoteCurve, wrap

__all__ = [
    "StableOrientation",
    "PushFunction",
    "push_function",
    "effective_direction",
    "TIE_TOL",
]



def effective_direction(delta, theta):
    """tau = clamp(delta, pi/2 - theta, pi/2 + theta), radians.

    Examples
    --------
    >>> round(float(np.degrees(effective_direction(np.radians(10), np.radians(30)))), 6)
    60.0
    """
    return np.clip(delta, 0.5 * np.pi - theta, 0.5 * np.pi + theta)


@dataclass(frozen=True)
class StableOrientation:
    """One stable orientation of a push and its funnel.

    Attributes
    ----------
    phi : float
        The orientation (radians, [0, 2*pi)).
    funnel : (float, float)
        The funnel (lo, hi) in radians: every orientation in it ends at
        ``phi``; lo < phi < hi, unwrapped (the funnel through 0 has lo < 0).
    contact : ndarray, shape (2,)
        Contact point in the body frame (an edge's midpoint for a flat edge).
    edge : ndarray, shape (2, 2) or None
        The resting edge (left end, right end) in the body frame, or None
        for a contact on a curve.
    side : int
        Index of the hull side (edge) at rest, or of the nearest chord.
    """

    phi: float
    funnel: tuple
    contact: np.ndarray
    edge: Optional[np.ndarray]
    side: int

    @property
    def width(self) -> float:
        """Funnel width in radians."""
        return self.funnel[1] - self.funnel[0]


@dataclass(frozen=True, eq=False)
class PushFunction:
    """The push function for one effective force direction tau.

    Attributes
    ----------
    tau : float
        Effective force direction (radians).
    breakpoints : ndarray, shape (m,)
        Divergent orientations, ascending in [0, 2*pi).
    stable : ndarray, shape (m,)
        ``stable[i]`` is the stable orientation of the funnel
        (breakpoints[i], breakpoints[i+1]) (wrapping), in [0, 2*pi).
    orientations : tuple of StableOrientation
        The same, with funnels, contacts and edges.
    sense : int
        Only meaningful when m == 0: +1 the part rolls anticlockwise for as
        long as it is pushed, -1 clockwise, 0 it translates without turning.
    """

    tau: float
    breakpoints: np.ndarray
    stable: np.ndarray
    orientations: tuple
    sense: int = 0

    @property
    def rolls(self) -> bool:
        """True when the push has no stable orientation and the part turns."""
        return len(self.stable) == 0 and self.sense != 0

    @property
    def translates(self) -> bool:
        """True when psi == tau everywhere: the part never turns."""
        return len(self.stable) == 0 and self.sense == 0

    def funnel_index(self, phi) -> np.ndarray:
        """Index of the funnel that contains each phi."""
        return self._funnel_index(wrap(phi))

    def _funnel_index(self, x) -> np.ndarray:
        i = np.searchsorted(self.breakpoints, x, side="right") - 1
        return np.mod(i, len(self.breakpoints))

    def outcome_and_margin(self, phi) -> tuple:
        """``(self(phi), self.margin(phi))`` with ``phi`` reduced once (the re-simulation's step)."""
        x = wrap(phi)
        if len(self.stable) == 0:
            out = np.full(x.shape, np.nan) if self.rolls else x
        else:
            out = self.stable[self._funnel_index(x)]
        return out, self._margin(x)

    def __call__(self, phi) -> np.ndarray:
        """Final orientation after pushing from ``phi`` (radians).

        Returns NaN where the part rolls, and ``phi`` itself where it
        translates.

        Examples
        --------
        >>> from feederplan.geometry.part import make_part
        >>> from feederplan.mechanics.vote import vote_curve
        >>> p = push_function(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])), np.pi / 2)
        >>> np.degrees(p(np.radians([10, 80, 100, 350]))).round(6).tolist()
        [0.0, 90.0, 90.0, 0.0]
        """
        x = np.asarray(phi, dtype=float)
        if len(self.stable) == 0:
            return np.full(x.shape, np.nan) if self.rolls else wrap(x)
        return self.stable[self.funnel_index(x)]

    def margin(self, phi) -> np.ndarray:
        """Angular distance (radians) from each phi to the nearest breakpoint."""
        return self._margin(wrap(phi))

    def _margin(self, x) -> np.ndarray:
        b = self.breakpoints
        if len(b) == 0:
            return np.full(np.shape(x), np.inf)
        # the nearest breakpoint round the circle is one of the two around x (they are sorted)
        i = np.searchsorted(b, x)
        d = np.abs(x - b[i - 1])            # i - 1 = -1 is the last, across 0
        d = np.minimum(d, TWO_PI - d)
        e = np.abs(x - b[np.where(i == len(b), 0, i)])
        return np.minimum(d, np.minimum(e, TWO_PI - e))


def _refine(vote: VoteCurve, tau: float, knots: np.ndarray, phis: np.ndarray) -> np.ndarray:
    """Crossings psi = tau on curved pieces, refined on the exact curves (Brent's method, :mod:`.roots`).

    psi at a piece's two ends does not depend on tau: it is computed on the
    exact curves once per vote curve and piece, and every later tau (a
    friction sweep asks for thousands) starts Brent's method from those
    values, with the same result as evaluating them again.
    """
    out = np.array(phis, dtype=float)
    todo = [(i, k) for i, k in enumerate(knots) if vote.refinable(int(k))]
    if not todo:
        return out
    L = vote.lengths
    ends = vote.__dict__.setdefault("_exact_piece_ends", {})     # psi at each piece's ends, on the exact curves
    for i, k in todo:
        k = int(k)
        segs = vote.refinable(k)
        near = 0.5 * (vote.contact_plus[k] + vote.contact_minus[(k + 1) % len(vote.phi)])
        a, b = float(vote.phi[k]), float(vote.phi[k] + L[k])
        psi_ab = ends.get(k)
        if psi_ab is None:
            psi_ab = ends[k] = (vote.exact_contact(a, segs, near)[0], vote.exact_contact(b, segs, near)[0])

        def g(x, segs=segs, near=near):
            return (vote.exact_contact(x, segs, near)[0] - tau + math.pi) % TWO_PI - math.pi

        fa, fb = ((p - tau + math.pi) % TWO_PI - math.pi for p in psi_ab)
        try:
            out[i] = brent(g, a, b, xtol=REFINE_TOL, fa=fa, fb=fb)
        except ValueError:
            pass                # no sign change on the exact curve: keep the sampled crossing
    return out


def push_function(vote: VoteCurve, tau: float, *, tie_tol: float = TIE_TOL) -> PushFunction:
    """The push function of effective direction ``tau`` (radians).

    Parameters
    ----------
    vote : VoteCurve
        The part's vote transition curve.
    tau : float
        Effective force direction, see :func:`effective_direction`.

    Returns
    -------
    PushFunction
        With no stable orientation when the part rolls (``rolls``) or never
        turns (``translates``).

    Examples
    --------
    A 2 x 1 rectangle under a normal push rests on any of its 4 edges; pushed
    at tau = 60 deg only the long edges are stable:

    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> np.sort(np.degrees(push_function(vc, np.pi / 2).stable)).round(6).tolist()
    [0.0, 90.0, 180.0, 270.0]
    >>> np.sort(np.degrees(push_function(vc, np.radians(60)).stable)).round(6).tolist()
    [0.0, 180.0]
    >>> push_function(vc, np.radians(20)).rolls
    True
    """
    gm = vote.psi_minus - tau
    gp = vote.psi_plus - tau
    gm = np.where(np.abs(gm) <= tie_tol, 0.0, gm)
    gp = np.where(np.abs(gp) <= tie_tol, 0.0, gp)
    if not (np.any(gm) or np.any(gp)):
        return PushFunction(tau=float(tau), breakpoints=np.array([]), stable=np.array([]),
                            orientations=(), sense=0)
    pm, pp = gm > 0, gp > 0
    # events at knots (jumps)
    kc = np.nonzero(pm & ~pp)[0]          # + to -: convergent, a flat edge
    kd = np.nonzero(~pm & pp)[0]          # - to +: divergent
    # events inside linear pieces
    L = vote.lengths
    g1 = np.concatenate((gm[1:], gm[:1]))
    cross = pp != (g1 > 0)
    seg = np.nonzero(cross)[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = gp[seg] / (gp[seg] - g1[seg])
    t = np.clip(t, 0.0, 1.0)
    seg_phi = vote.phi[seg] + t * L[seg]
    seg_conv = pp[seg]
    phis = np.concatenate([vote.phi[kc], vote.phi[kd], seg_phi])
    conv = np.concatenate([np.ones(len(kc), bool), np.zeros(len(kd), bool), seg_conv])
    # where each convergent event comes from: (knot, t) for contacts
    src_knot = np.concatenate([kc, kd, seg])
    src_t = np.concatenate([np.full(len(kc), -1.0), np.full(len(kd), -1.0), t])
    if len(phis) == 0:
        sense = 1 if np.all(gp >= 0) and np.any(gp > 0) else -1
        return PushFunction(tau=float(tau), breakpoints=np.array([]), stable=np.array([]),
                            orientations=(), sense=sense)
    if not vote.exact and len(seg):
        seg_phi = _refine(vote, tau, seg, seg_phi)
        phis = np.concatenate([vote.phi[kc], vote.phi[kd], seg_phi])
    phis = wrap(phis)
    order = np.lexsort((~conv, phis))  # at equal phi the convergent comes first
    # rotate so the list starts with a divergent boundary
    first = int(np.argmax(~conv[order]))
    order = np.concatenate((order[first:], order[:first]))
    phis, conv, src_knot, src_t = phis[order], conv[order], src_knot[order], src_t[order]
    div = phis[~conv]
    cidx = np.nonzero(conv)[0]
    stable = phis[cidx]
    m = len(div)
    orients = []
    for j, ci in enumerate(cidx):
        lo = div[j]
        hi = div[(j + 1) % m] + (TWO_PI if j + 1 >= m else 0.0)
        s = stable[j]
        if s < lo:          # the funnel that wraps through 0: keep lo < phi < hi
            lo, hi = lo - TWO_PI, hi - TWO_PI
        k = int(src_knot[ci])
        if src_t[ci] < 0:  # flat edge at a knot
            edge = np.array([vote.contact_plus[k], vote.contact_minus[k]])
            contact = 0.5 * (edge[0] + edge[1])
            side = int(vote.side[k])
        else:               # on a curved piece
            k2 = (k + 1) % len(vote.phi)
            tt = float(src_t[ci])
            contact = (1 - tt) * vote.contact_plus[k] + tt * vote.contact_minus[k2]
            segs = vote.refinable(k)
            if segs:
                contact = vote.exact_contact(float(s), segs, contact)[1]
            edge = None
            side = int(vote.side[k] if tt < 0.5 else vote.side[k2])
        orients.append(StableOrientation(phi=float(s), funnel=(float(lo), float(hi)),
                                         contact=contact, edge=edge, side=side))
    return PushFunction(tau=float(tau), breakpoints=div.copy(), stable=stable.copy(),
                        orientations=tuple(orients), sense=0)
