"""Parallel-jaw grippers: squeezes and push-grasps.

The jaws and frames are those of :mod:`feederplan.mechanics.diameter`, where the
diameter function d(phi) and its extrema are computed.

A **squeeze** with frictionless jaws turns the part towards decreasing d
until d has a local minimum (Goldberg 1993): the local minima are the
stable orientations, the local maxima the funnel breakpoints. The squeeze
function s(phi) maps every orientation to the stable orientation of its
funnel; it is a monotone step function of the circle with
s(phi + pi) = s(phi) + pi, so a squeeze cannot tell phi from phi + pi.

A **push-grasp** first pushes the part with one jaw (the push function of
:mod:`feederplan.mechanics.funnels` at the effective direction tau, about the part's
true centre of mass), then closes the other jaw: its function is the
composition s(p(phi)). The push is what tells phi from phi + pi.

Jaw friction is out of scope. With friction at the jaws (Brost 1988) a
squeezed part may not turn at all: the jaws hold it as soon as the
contact forces lie inside the friction cones, and it then keeps an
orientation that is not a minimum of d. The squeeze function is only valid
for frictionless jaws, or for squeezes whose contact forces leave the
friction cones (the part slides) at every orientation the plan meets; a
squeeze plan for sticky jaws would need Brost's squeeze-grasp analysis.

**Ties.** When the vertex opposite a flush edge lies exactly above one of
the edge's ends (the 3-4-5 triangle's right angle, the bundled L-bracket),
d is stationary on one side of the flush orientation: it falls there only
at second order, so the jaws' torque on the part vanishes. Goldberg's
model lets the part turn on through it (``ties="goldberg"``: d is
monotone through a tie). Real jaws close with a finite force against the
table's friction, and the part mostly stalls at the tie: MuJoCo (see
:func:`feederplan.sim.jaws.squeeze_once`) stopped it within 0.25 deg of
the tie in 12 of 12 starts on the L-bracket and 26 of 30 on the 3-4-5
triangle's legs (the other four turned on to the hypotenuse). The default
``ties="stall"`` makes such an orientation stable, the outcome of the
funnel on its falling side, and also a breakpoint (its funnel ends on it:
``lo <= phi <= hi``); :attr:`SqueezeFunction.fragile` flags it, because
either outcome can happen and a robust plan avoids it. A slope within
``TIE_TOL`` (radians of the pair's direction) of zero is a tie.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
   Algorithmica 10, 1993.
.. [2] Y.-B. Chen and D. J. Ierardi, "The complexity of oblivious plans for
   orienting and distinguishing polygonal parts", Algorithmica 14, 1995
   (squeeze plans have O(n) steps).
.. [3] R. C. Brost, "Automatic grasp planning in the presence of
   uncertainty", IJRR 7(1), 1988.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..geometry.part import Part
from ..tolerances import SAME_TOL
from .diameter import (
    WIGGLE_FACTOR,
    DiameterFunction,
    _before,
    _drop_wiggles,
    _exact_support,
    _flush_knots,
    _polygon_extrema,
    _refine,
    _sagitta,
    diameter_function,
)
from .funnels import TIE_TOL, PushFunction, StableOrientation, push_function
from .vote import TWO_PI, VoteCurve, vote_curve, wrap

__all__ = ["SqueezeFunction", "jaw_period", "diameter_curve", "squeeze_function", "push_grasp_function",
           "merge_close_rests", "TIES", "CURVE_STEP"]

#: How a tie is resolved (see the module docstring).
TIES = ("stall", "goldberg")
#: Sampling step of :func:`diameter_curve` (radians).
CURVE_STEP = np.radians(0.1)
#: A sampled vertex beats the exact curve's support point only by more than this
#: Neighbouring extrema of a curved hull's sampled d closer in value than this


@dataclass(frozen=True, eq=False)
class SqueezeFunction(PushFunction):
    """A squeeze or push-grasp function: a :class:`~feederplan.mechanics.funnels.PushFunction`
    with the jaws' contacts.

    It is used exactly like a push function: ``breakpoints`` (ascending in
    [0, 2*pi)), ``stable[i]`` the outcome of the funnel (breakpoints[i],
    breakpoints[i+1]) (wrapping), ``orientations`` (one
    :class:`~feederplan.mechanics.funnels.StableOrientation` per funnel, in the same
    order), ``__call__``, ``margin``, ``funnel_index``, ``rolls``,
    ``translates``.

    Attributes
    ----------
    tau : float
        The push's effective direction (radians) for a push-grasp; NaN for
        a squeeze.
    action : {"squeeze", "push-grasp"}
    period : float
        Period of the function's outcomes (radians): pi for a squeeze
        (s(phi + pi) = s(phi) + pi), 2*pi for a push-grasp.
    contacts : ndarray, shape (m, 2, 2)
        ``contacts[i]`` = (bottom jaw contact, top jaw contact) of
        ``stable[i]`` in the body frame; an edge flush with a jaw is
        represented by its midpoint.
    widths : ndarray, shape (m,)
        The jaws' opening d(stable[i]) (part units).
    jaw_edges : tuple of (ndarray or None, ndarray or None)
        For each stable orientation, the edge (left end, right end in the
        jaw frame, body coordinates) flush with the bottom and with the top
        jaw, None where the jaw touches a vertex or a curve.
    push : PushFunction or None
        The first push of a push-grasp (None for a squeeze).
    squeeze : SqueezeFunction or None
        The squeeze that follows the push of a push-grasp (None for a squeeze).

    Notes
    -----
    For a squeeze every funnel contains its stable orientation
    (``lo < phi < hi``; ``lo <= phi <= hi`` for a stalling tie, see
    :mod:`feederplan.mechanics.squeeze`). For a push-grasp the funnel is the set of
    orientations the push-grasp takes to ``phi``, unwrapped to lie as close
    to ``phi`` as it can; the squeeze after the push may carry the part out
    of it.
    """

    action: str = "squeeze"
    period: float = np.pi
    contacts: np.ndarray = None
    widths: np.ndarray = None
    jaw_edges: tuple = ()
    push: Optional[PushFunction] = None
    squeeze: Optional["SqueezeFunction"] = None

    @property
    def fragile(self) -> np.ndarray:
        """``fragile[i]``: stable[i] is a stalling tie, on an end of its own
        squeeze funnel (see the module docstring); the part may also turn on
        past it. For a push-grasp, whether the squeeze's outcome is one."""
        if self.squeeze is not None:
            if len(self.stable) == 0 or len(self.squeeze.stable) == 0:
                return np.zeros(len(self.stable), dtype=bool)
            gap = np.abs(np.mod(self.stable[:, None] - self.squeeze.stable[None, :] + np.pi, TWO_PI) - np.pi)
            return self.squeeze.fragile[gap.argmin(axis=1)] & (gap.min(axis=1) <= SAME_TOL)
        return np.array([min(abs(o.phi - o.funnel[0]), abs(o.phi - o.funnel[1])) <= SAME_TOL
                         for o in self.orientations], dtype=bool)

    def jaws(self, phi) -> np.ndarray:
        """The jaw contacts (body frame) after squeezing from ``phi``.

        Returns
        -------
        ndarray, shape (..., 2, 2)
            (bottom contact, top contact) for each phi; NaN where the part
            rolls.
        """
        x = np.asarray(phi, dtype=float)
        if len(self.stable) == 0:
            return np.full(x.shape + (2, 2), np.nan)
        return self.contacts[self.funnel_index(x)]


def jaw_period(part) -> float:
    """The period of a squeeze's outcomes: the part's symmetry together with pi, 2*pi/lcm(k, 2).

    A squeeze cannot tell phi from phi + pi (its outcome repeats every half
    turn), so a squeeze plan orients the part modulo this.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> round(float(np.degrees(jaw_period(make_part([[0, 0], [4, 0], [0, 3]])))), 6)
    180.0
    """
    k = part.symmetry
    return 2.0 * np.pi / (k * 2 // np.gcd(k, 2))


# --------------------------------------------------------------------------
# the squeeze function


def _contacts_at(part: Part, phi) -> np.ndarray:
    """(bottom, top) jaw contacts (body frame) at orientations ``phi``, shape (m, 2, 2)."""
    out = []
    for x in np.atleast_1d(np.asarray(phi, dtype=float)):
        u = np.array([np.sin(x), np.cos(x)])
        if part.segments:
            out.append([_exact_support(part, -u), _exact_support(part, u)])
        else:
            h = part.hull
            out.append([h[int(np.argmin(h @ u))], h[int(np.argmax(h @ u))]])
    return np.array(out, dtype=float).reshape(-1, 2, 2)


def _jaw_info(part: Part, x: float):
    """(bottom contact, top contact, None, None, side) at a stable x on a curve."""
    h = part.hull
    u = np.array([np.sin(x), np.cos(x)])
    if part.segments:
        bc, tc = _exact_support(part, -u), _exact_support(part, u)
    else:
        bc, tc = h[int(np.argmin(h @ u))], h[int(np.argmax(h @ u))]
    d = np.roll(h, -1, axis=0) - h
    side = int(np.argmin(np.abs(np.mod(-np.arctan2(d[:, 1], d[:, 0]) - x + np.pi, TWO_PI) - np.pi)))
    return np.asarray(bc, float), np.asarray(tc, float), None, None, side


def _jaw_infos(part: Part, xs, is_min, knot_of, pieces) -> list:
    """(bottom contact, top contact, bottom edge, top edge, side) of every minimum
    (None for maxima). At a knot an edge flush with a jaw is represented by its
    midpoint; the bottom edge runs from its left end a to its right end b, the
    top one (which runs right to left along the hull) likewise left to right."""
    h = part.hull
    bot, top = pieces[2], pieces[3]
    k = np.where(knot_of >= 0, knot_of, 0)
    b_after, t_after = bot[k], top[k]
    b_before = np.where(k == 0, top[-1], bot[k - 1])
    t_before = np.where(k == 0, bot[-1], top[k - 1])
    has_b, has_t = b_before != b_after, t_before != t_after
    bc = np.where(has_b[:, None], 0.5 * (h[b_after] + h[b_before]), h[b_after])
    tc = np.where(has_t[:, None], 0.5 * (h[t_after] + h[t_before]), h[t_after])
    flat_b = has_b & ~part.hull_curved[b_after]
    flat_t = has_t & ~part.hull_curved[t_after]
    side = np.where(has_b, b_after, t_after)
    out = []
    for i in range(len(xs)):
        if not is_min[i]:
            out.append(None)
        elif knot_of[i] < 0:
            out.append(_jaw_info(part, float(xs[i])))
        else:
            be = np.array([h[b_after[i]], h[b_before[i]]]) if flat_b[i] else None
            te = np.array([h[t_before[i]], h[t_after[i]]]) if flat_t[i] else None
            out.append((bc[i], tc[i], be, te, int(side[i])))
    return out


def squeeze_function(part: Part, *, tie_tol: float = TIE_TOL, ties: str = "stall") -> SqueezeFunction:
    """The frictionless squeeze function of ``part``'s convex hull.

    Parameters
    ----------
    part : Part
    tie_tol : float
        Stationary points of d within this (radians) of a flush edge are
        ties, see the module docstring.
    ties : {"stall", "goldberg"}
        A tie is a stable orientation (the part stalls there, as real jaws
        do) or not (Goldberg's frictionless model).

    Returns
    -------
    SqueezeFunction
        ``action="squeeze"``, ``period=pi``, ``tau=nan``. Breakpoints are
        the local maxima of d, stable orientations its local minima (and
        with ``ties="stall"`` its ties), over [0, 2*pi) with
        s(phi + pi) = s(phi) + pi. A part of constant width (a disc) gives
        no funnel and ``translates`` is True.

    Raises
    ------
    ValueError
        ``ties`` is not one of :data:`TIES`.

    Notes
    -----
    For a polygon hull with n vertices the answer is exact and takes
    O(n log n): the flush-edge orientations are sorted once and the
    antipodal pair of each piece is found by binary search. For a curved
    outline the sampled hull is used first; neighbouring extrema whose
    widths differ by less than a few chord sagittas are dropped as sampling
    wiggles, and the remaining extrema on curves are moved to the
    stationary points of the exact width (support points of the outline's
    segments, Brent's method in :mod:`feederplan.mechanics.roots`).

    References
    ----------
    .. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
       Algorithmica 10, 1993.
    .. [2] Y.-B. Chen and D. J. Ierardi, Algorithmica 14, 1995.
    .. [3] R. C. Brost, IJRR 7(1), 1988 (why jaw friction is left out).

    Examples
    --------
    The 2 x 1 rectangle: d has minima 1 (long edges flush, 0 and 180 deg)
    and 2 (short edges flush, 90 and 270 deg), maxima sqrt(5) at the
    diagonals, atan 2 = 63.43 deg and 180 - 63.43 deg (and + 180):

    >>> from feederplan.geometry.part import make_part
    >>> s = squeeze_function(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> np.degrees(s.breakpoints).round(2).tolist()
    [63.43, 116.57, 243.43, 296.57]
    >>> np.degrees(s.stable).round(2).tolist()
    [90.0, 180.0, 270.0, 0.0]
    >>> s.widths.round(6).tolist()
    [2.0, 1.0, 2.0, 1.0]
    >>> np.degrees(s(np.radians([10, 80, 100, 135, 350]))).round(2).tolist()
    [0.0, 90.0, 90.0, 180.0, 0.0]

    A squeeze at 45 deg after one at 0 deg leaves the rectangle on a long
    edge (0 or 180 deg, the same up to its symmetry):

    >>> first = s(np.radians([0.0, 90.0, 180.0, 270.0]))
    >>> np.degrees(s(first + np.radians(45))).round(2).tolist()
    [0.0, 180.0, 180.0, 0.0]

    The 3-4-5 triangle's legs are ties: in Goldberg's model only the
    hypotenuse (36.87 deg) is stable; real jaws stall on a leg reached from
    its falling side:

    >>> tri = make_part([[0, 0], [4, 0], [0, 3]])
    >>> np.degrees(squeeze_function(tri, ties="goldberg").stable).round(2).tolist()
    [216.87, 36.87]
    >>> np.sort(np.degrees(squeeze_function(tri).stable)).round(2).tolist()
    [0.0, 36.87, 90.0, 180.0, 216.87, 270.0]
    """
    if ties not in TIES:
        raise ValueError(f"ties: expected one of {', '.join(TIES)}, got {ties!r}")
    hull = np.asarray(part.hull, dtype=float)
    xs, is_min, knot_of, pieces = _polygon_extrema(hull, tie_tol, ties)
    if part.curved and len(xs):
        keep = _drop_wiggles(diameter_function(part, xs), is_min, WIGGLE_FACTOR * _sagitta(part))
        xs, is_min, knot_of = xs[keep], is_min[keep], knot_of[keep]
        # extrema on curves move to the exact stationary points; flat edges stay
        on_curve = np.ones(len(xs), bool)
        for i, k in enumerate(knot_of):
            if k >= 0:
                b, t = pieces[2][k], pieces[3][k]
                b0, t0 = _before(pieces, int(k))
                flat_b = b0 != b and not part.hull_curved[b]
                flat_t = t0 != t and not part.hull_curved[t]
                on_curve[i] = not (flat_b or flat_t)
        if on_curve.any():
            moved = _refine(part, xs, is_min)
            xs = np.where(on_curve, moved, xs)
            knot_of = np.where(on_curve, -1, knot_of)
    if len(xs) == 0:
        return SqueezeFunction(tau=float("nan"), breakpoints=np.array([]), stable=np.array([]),
                               orientations=(), sense=0, action="squeeze", period=np.pi,
                               contacts=np.zeros((0, 2, 2)), widths=np.array([]), jaw_edges=())
    xs = wrap(xs, np.pi)
    # the cycle in ascending order over [0, pi) (rotated, never sorted: a stalling
    # tie puts a minimum and a maximum on the same knot, in the cycle's order)
    drop = np.nonzero(np.diff(xs) < 0)[0]
    r = int(drop[0]) + 1 if len(drop) else 0
    xs, is_min, knot_of = np.roll(xs, -r), np.roll(is_min, -r), np.roll(knot_of, -r)
    info = _jaw_infos(part, xs, is_min, knot_of, pieces)
    # the second period: + pi, the jaws swapped
    twin = [None if i is None else (i[1], i[0], None if i[3] is None else i[3][::-1].copy(),
                                    None if i[2] is None else i[2][::-1].copy(), i[4]) for i in info]
    full_x = np.concatenate([xs, wrap(xs + np.pi)])
    full_min = np.concatenate([is_min, is_min])
    full_info = info + twin
    f = int(np.argmax(~full_min))                  # start the cycle at a maximum
    order = np.roll(np.arange(len(full_x)), -f)
    full_x, full_min = full_x[order], full_min[order]
    full_info = [full_info[i] for i in order]
    pos = np.nonzero(~full_min)[0]
    if not np.all(full_min[(pos + 1) % len(full_x)]) or 2 * len(pos) != len(full_x):  # pragma: no cover
        raise RuntimeError("squeeze_function: extrema of d do not alternate")
    bps = full_x[pos]
    mins = [(float(full_x[(p + 1) % len(full_x)]), full_info[(p + 1) % len(full_x)]) for p in pos]
    return _assemble(part, bps, mins)


def _assemble(part, bps, mins) -> SqueezeFunction:
    """The SqueezeFunction of funnels (bps[i], bps[i+1]) ending at mins[i] = (phi, jaw info)."""
    m = len(bps)
    orients, contacts, edges = [], [], []
    stable = np.empty(m)
    for i, (s, (bc, tc, be, te, side)) in enumerate(mins):
        lo = float(bps[i])
        hi = float(bps[(i + 1) % m]) + (TWO_PI if i + 1 >= m else 0.0)
        if s < lo:
            lo, hi = lo - TWO_PI, hi - TWO_PI
        stable[i] = s
        edge = be if be is not None else te
        contact = np.asarray(tc if be is None and te is not None else bc, float)
        orients.append(StableOrientation(phi=s, funnel=(lo, hi), contact=contact, edge=edge, side=int(side)))
        contacts.append(np.array([bc, tc], dtype=float))
        edges.append((be, te))
    contacts = np.array(contacts).reshape(m, 2, 2)
    # the jaws' opening: the contacts' separation across the jaws
    gap = contacts[:, 1] - contacts[:, 0]
    widths = gap[:, 0] * np.sin(stable) + gap[:, 1] * np.cos(stable)
    return SqueezeFunction(tau=float("nan"), breakpoints=np.asarray(bps, float), stable=stable,
                           orientations=tuple(orients), sense=0, action="squeeze", period=np.pi,
                           contacts=contacts, widths=widths, jaw_edges=tuple(edges))


def merge_close_rests(sq: SqueezeFunction, gap: float) -> SqueezeFunction:
    """The squeeze with neighbouring funnels whose rests lie within ``gap`` (radians) merged into one.

    Two rests that close are one orientation for a class of parts within a
    tolerance (nearly parallel edges flush on either jaw give two flush
    orientations a hair apart); the merged funnel keeps the rest of the
    wider of the two.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> sq = squeeze_function(make_part([[0, 0], [2, 0], [2, 1.001], [0, 1]]))
    >>> len(sq.stable), len(merge_close_rests(sq, np.radians(1.0)).stable)
    (6, 4)
    """
    if len(sq.stable) < 2 or gap <= 0:
        return sq
    bps = [float(b) for b in sq.breakpoints]
    mins = [(float(o.phi), (sq.contacts[i][0], sq.contacts[i][1], sq.jaw_edges[i][0], sq.jaw_edges[i][1], o.side))
            for i, o in enumerate(sq.orientations)]
    widths = [o.funnel[1] - o.funnel[0] for o in sq.orientations]
    merged = True
    while merged and len(mins) > 1:
        merged = False
        m = len(mins)
        for i in range(m):
            j = (i + 1) % m
            if abs(np.mod(mins[j][0] - mins[i][0] + np.pi, TWO_PI) - np.pi) > gap:
                continue
            keep = mins[i] if widths[i] >= widths[j] else mins[j]
            w = widths[i] + widths[j]
            if j:
                mins[i], widths[i] = keep, w
                del mins[j], widths[j], bps[j]
            else:       # the last funnel runs on over the first
                mins = mins[1:m - 1] + [keep]
                widths = widths[1:m - 1] + [w]
                bps = bps[1:]
            merged = True
            break
    if len(mins) == len(sq.stable):
        return sq
    return _assemble(None, bps, mins)


# --------------------------------------------------------------------------
# push-grasps


def push_grasp_function(part: Part, tau: float, vote: Optional[VoteCurve] = None, *,
                        squeeze: Optional[SqueezeFunction] = None) -> SqueezeFunction:
    """The push-grasp function: push with one jaw at ``tau``, then squeeze.

    The pushing jaw acts like a fence: the part turns by Mason's voting
    rule about its **true** centre of mass (``vote`` is computed from
    ``part.com``) until it rests on a stable edge of the push function
    p = :func:`feederplan.mechanics.funnels.push_function` at ``tau``; then the other
    jaw closes and the frictionless squeeze s takes it on to s(p(phi)).
    Neighbouring push funnels that end in the same orientation are merged.

    Parameters
    ----------
    part : Part
    tau : float
        Effective direction of the push (radians), see
        :func:`feederplan.mechanics.funnels.effective_direction`: pi/2 for a jaw
        pushing along its normal, clamped to the jaw's friction cone.
    vote : VoteCurve, optional
        The part's vote curve (default ``vote_curve(part)``, the true
        centre of mass). Passing a curve built about another point (the
        hull's centroid) gives the push-grasp a planner with that wrong
        centre of mass would assume.
    squeeze : SqueezeFunction, optional
        The part's squeeze function (default :func:`squeeze_function`).

    Returns
    -------
    SqueezeFunction
        ``action="push-grasp"``, ``period=2*pi``, ``tau=tau``, ``push`` and
        ``squeeze`` set. The stable orientations are the orientations the
        jaws hold, ``contacts`` the jaws' contacts there. When the push has
        no stable orientation the result ``rolls``; when it does not turn
        the part (``translates``), the push-grasp is the squeeze.

    References
    ----------
    .. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
       Algorithmica 10, 1993 (push-grasp functions).
    .. [2] M. T. Mason, "Mechanics and planning of manipulator pushing
       operations", IJRR 5(3), 1986.

    Examples
    --------
    The 2 x 1 rectangle, pushed along the jaw normal, lands on any edge;
    the squeeze then keeps it there (every edge is a minimum of d):

    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> pg = push_grasp_function(rect, np.pi / 2)
    >>> np.degrees(pg.stable).round(2).tolist(), pg.period == 2 * np.pi
    ([90.0, 180.0, 270.0, 0.0], True)

    A triangle with one obtuse angle: pushed onto its long edge or on a
    short edge, the squeeze turns it onto the edge whose minimum of d is
    nearest:

    >>> tri = make_part([[0, 0], [4, 0], [1, 1]])
    >>> s, pg = squeeze_function(tri), push_grasp_function(tri, np.pi / 2)
    >>> bool(np.all(np.isin(pg.stable, s.stable)))
    True
    """
    if vote is None:
        vote = vote_curve(part)
    s = squeeze if squeeze is not None else squeeze_function(part)
    p = push_function(vote, float(tau))
    if p.translates:
        return SqueezeFunction(tau=float(tau), breakpoints=s.breakpoints, stable=s.stable,
                               orientations=s.orientations, sense=0, action="push-grasp",
                               period=np.pi, contacts=s.contacts, widths=s.widths,
                               jaw_edges=s.jaw_edges, push=p, squeeze=s)
    if p.rolls:
        return SqueezeFunction(tau=float(tau), breakpoints=np.array([]), stable=np.array([]),
                               orientations=(), sense=p.sense, action="push-grasp", period=TWO_PI,
                               contacts=np.zeros((0, 2, 2)), widths=np.array([]), jaw_edges=(),
                               push=p, squeeze=s)
    if s.translates:        # constant width: the squeeze does not turn the part
        return SqueezeFunction(tau=float(tau), breakpoints=p.breakpoints, stable=p.stable,
                               orientations=p.orientations, sense=0, action="push-grasp",
                               period=TWO_PI, contacts=_contacts_at(part, p.stable),
                               widths=diameter_function(part, p.stable),
                               jaw_edges=tuple((None, None) for _ in p.stable), push=p, squeeze=s)
    # the squeeze funnel each push outcome falls in; a push that leaves the part
    # on a stable orientation of the squeeze (a flush edge, or a stalling tie
    # that is also a breakpoint) leaves it there
    final_idx = s.funnel_index(p.stable)
    gap = np.abs(np.mod(p.stable[:, None] - s.stable[None, :] + np.pi, TWO_PI) - np.pi)
    on = gap.min(axis=1) <= SAME_TOL
    final_idx = np.where(on, gap.argmin(axis=1), final_idx)
    keep = final_idx != np.roll(final_idx, 1)            # a breakpoint where the outcome changes
    if not keep.any():
        keep[0] = True                                   # one outcome everywhere: keep one push breakpoint
    bps = p.breakpoints[keep]
    outs = final_idx[keep]                               # funnel i of the merged function starts at bps[i]
    orients = []
    k = len(bps)
    for i in range(k):
        so = s.orientations[outs[i]]
        phi = float(so.phi)
        lo = float(bps[i])
        hi = float(bps[(i + 1) % k]) + (TWO_PI if i + 1 >= k else 0.0)
        if k == 1:
            hi = lo + TWO_PI
        # unwrap the funnel as close to its outcome as it can be
        mid = 0.5 * (lo + hi)
        shift = TWO_PI * np.round((phi - mid) / TWO_PI)
        orients.append(StableOrientation(phi=phi, funnel=(lo + shift, hi + shift), contact=so.contact,
                                         edge=so.edge, side=so.side))
    return SqueezeFunction(tau=float(tau), breakpoints=bps.copy(), stable=s.stable[outs].copy(),
                           orientations=tuple(orients), sense=0, action="push-grasp", period=TWO_PI,
                           contacts=s.contacts[outs].copy(), widths=s.widths[outs].copy(),
                           jaw_edges=tuple(s.jaw_edges[j] for j in outs), push=p, squeeze=s)


# --------------------------------------------------------------------------
# a picture's data


def diameter_curve(part: Part, *, step: float = CURVE_STEP,
                   squeeze: Optional[SqueezeFunction] = None) -> DiameterFunction:
    """d(phi) on a grid over [0, 2*pi) with its extrema, for plots and reports.

    Parameters
    ----------
    part : Part
    step : float
        Grid step (radians); the flush-edge orientations and the extrema
        are added to the grid.
    squeeze : SqueezeFunction, optional
        The part's squeeze function (default :func:`squeeze_function`).

    Returns
    -------
    DiameterFunction

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> dc = diameter_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> np.degrees(dc.minima).round(2).tolist(), float(dc.d.max().round(6))
    ([0.0, 90.0, 180.0, 270.0], 2.236068)
    """
    s = squeeze if squeeze is not None else squeeze_function(part)
    n = max(3, int(round(TWO_PI / step)))
    knots, _ = _flush_knots(part.hull)
    grid = np.concatenate([np.arange(n) * (TWO_PI / n), knots, knots + np.pi, s.breakpoints, s.stable])
    grid = np.unique(wrap(grid))
    return DiameterFunction(phi=grid, d=diameter_function(part, grid), minima=np.sort(s.stable),
                            maxima=np.sort(s.breakpoints), units=part.units, name=part.name)
