"""Actions over a friction range: the push functions one step may follow, as step maps.

An action is a push function, possibly uncertain: over a friction range a
push's effective direction tau runs over an interval, and its outcome is the
union over that interval (docs/mechanics.md, "Friction ranges"). For polygons the
stable orientations change only where tau crosses an extremum of psi (a
topology change of the PSD), so one push function per topology cell (and
the interval's ends) gives the whole union (:func:`tau_set`); the
orientations where the outcome may change are the ones the funnel
breakpoints sweep (:func:`blocked_regions`). :func:`tau_map` makes each
action a :class:`~feederplan.planning.arcs.StepMap` for the arc planners.

The models build their actions on this: free pushes in
:mod:`feederplan.planning.push`, conveyor fences in
:mod:`feederplan.planning.conveyor`, squeezes and push-grasps in
:mod:`feederplan.planning.jaws`.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", 1993.
.. [2] M. A. Peshkin and A. C. Sanderson, "Planning robotic manipulation
   strategies for workpieces that slide", IEEE J. Robotics and Automation, 1988.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from ..errors import InternalError
from ..mechanics.funnels import PushFunction, push_function
from ..mechanics.vote import VoteCurve, wrap
from ..tolerances import CLASS_MARGIN_SLACK, CRITICAL_TAU_TOL, CURVED_TAU_STEP, FINAL_TOL, ORIENT_TOL
from .arcs import StepMap, step_map
from .model import NotProved

__all__ = ["ORIENT_TOL", "CURVED_TAU_STEP", "TauSet", "tau_set", "blocked_regions", "tau_map",
           "unique_orientations", "cached_push_function", "vote_extrema", "tau_cells", "tau_functions",
           "resting_edge"]



def unique_orientations(x, period: float, tol: float = ORIENT_TOL) -> np.ndarray:
    """Sorted distinct orientations modulo ``period`` (cyclic merge within tol).

    Examples
    --------
    >>> unique_orientations([0.0, np.pi, 1e-12, 2 * np.pi - 1e-12], np.pi).tolist()
    [0.0]
    """
    v = np.sort(wrap(np.asarray(x, dtype=float).ravel(), period))
    if len(v) == 0:
        return v
    keep = np.concatenate([[True], np.diff(v) > tol])
    v = v[keep]
    if len(v) > 1 and v[-1] > period - tol + v[0]:
        v = v[:-1]
    return v


#: Push functions and step maps kept per process: a friction sweep of a curved part meets tens of
#: thousands of taus, and its neighbouring friction values share many of them.
PUSH_FUNCTION_CACHE = 32768


@dataclass(frozen=True, eq=False)
class TauSet:
    """The effective directions one action can have across the friction range.

    Attributes
    ----------
    lo, hi : float
        The interval of tau (equal for a friction-proof push), radians.
    reps : tuple of PushFunction
        Push functions at one tau per topology cell of [lo, hi] and at its
        ends: their union is the action's outcome.
    """

    lo: float
    hi: float
    reps: tuple

    @property
    def rolls(self) -> bool:
        """True when some tau of the set has no stable orientation."""
        return any(len(p.stable) == 0 for p in self.reps)


@lru_cache(maxsize=PUSH_FUNCTION_CACHE)
def cached_push_function(vote: VoteCurve, tau: float) -> PushFunction:
    """The push function of ``tau``, shared by every model (and every solve) of one vote curve."""
    return push_function(vote, tau)


def tau_cells(lo, hi, cuts, *, include_ends):
    """One tau per cell of [lo, hi] cut at ``cuts`` (the cells' middles, and the ends if asked).

    Examples
    --------
    >>> [float(t) for t in tau_cells(0.0, 1.0, [0.5, 2.0], include_ends=True)]
    [0.0, 0.25, 0.75, 1.0]
    """
    cut = np.sort(np.asarray([c for c in cuts if lo < c < hi]))
    edges = np.concatenate([[lo], cut, [hi]])
    pts = list(0.5 * (edges[:-1] + edges[1:]))
    if include_ends:
        pts = [lo] + pts + [hi]
    return pts


@lru_cache(maxsize=256)
def vote_extrema(vote: VoteCurve) -> np.ndarray:
    """The distinct extrema of psi (radians): the taus where the PSD's topology changes."""
    x = np.sort(np.round(vote.extrema(), 12))       # distinct (np.unique would import numpy.ma)
    return x[np.concatenate(([True], x[1:] != x[:-1]))] if len(x) else x


def tau_set(vote: VoteCurve, lo: float, hi: float, *, ends: bool = True, at: float | None = None) -> TauSet:
    """The push functions an action with tau in [lo, hi] may have.

    With ``ends=False`` (a tolerance class's widened interval, on a polygon)
    the ends are left out: for a polygon the outcome of an orientation
    outside the breakpoints' sweep is the same for every tau of a topology
    cell, so one push function per cell gives the union; ``at`` is then the
    tau taken for its own cell (the action's own push function, computed once).

    A tau within ``CRITICAL_TAU_TOL`` of an extremum of psi sits on a
    topology change (a tie, where an edge is only half stable): the set is
    widened by ``CRITICAL_TAU_TOL`` to take both sides, so no plan relies on
    the tie.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> len(tau_set(vc, np.pi / 2, np.pi / 2).reps)        # one push function
    1
    >>> t = np.arctan(0.5)                                 # a critical value: both sides
    >>> [len(p.stable) for p in tau_set(vc, np.pi / 2 - t, np.pi / 2 - t).reps]
    [2, 2, 4, 4]
    """
    ext = vote_extrema(vote)
    if len(ext) and np.min(np.abs(ext - lo)) <= CRITICAL_TAU_TOL:
        lo = lo - CRITICAL_TAU_TOL
    if len(ext) and np.min(np.abs(ext - hi)) <= CRITICAL_TAU_TOL:
        hi = hi + CRITICAL_TAU_TOL
    if hi - lo <= 1e-15:
        return TauSet(lo, lo, (cached_push_function(vote, float(lo)),))
    taus = tau_cells(lo, hi, ext, include_ends=ends or not vote.exact)
    if at is not None and not ends and vote.exact:
        cuts = np.sort(ext[(ext > lo) & (ext < hi)])
        cell = np.searchsorted(cuts, at)
        if np.all(np.abs(cuts - at) > CRITICAL_TAU_TOL) and 0 <= cell < len(taus):
            taus = list(taus)
            taus[cell] = at
    reps = [cached_push_function(vote, float(t)) for t in taus]
    return TauSet(lo, hi, tuple(reps))


def blocked_regions(vote: VoteCurve, t0: float, t1: float):
    """Orientations swept by funnel breakpoints as tau runs over [t0, t1] (read-only arrays, kept per
    vote curve and tau interval: the proof asks again for the planner's).

    See :func:`_blocked_regions`.

    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> blocked_regions(vc, 1.0, 1.2) is blocked_regions(vc, 1.0, 1.2)
    True
    """
    return _blocked_cached(vote, float(t0), float(t1))


@lru_cache(maxsize=PUSH_FUNCTION_CACHE)
def _blocked_cached(vote: VoteCurve, t0: float, t1: float):
    lo, hi = _blocked_regions(vote, t0, t1)
    lo.flags.writeable = False
    hi.flags.writeable = False
    return lo, hi


def _blocked_regions(vote: VoteCurve, t0: float, t1: float):
    """Orientations swept by funnel breakpoints as tau runs over [t0, t1].

    Returns arrays (lo, hi) of intervals (radians, unwrapped, lo <= hi): a
    breakpoint on a rising piece of psi moves monotonically with tau, so its
    sweep is the piece between the orientations where psi = max(t0, a) and
    psi = min(t1, b). For t0 == t1 these are the push function's breakpoints.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> lo, hi = blocked_regions(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])),
    ...                          np.pi / 2, np.pi / 2)
    >>> np.sort(np.degrees(lo)).round(2).tolist()
    [63.43, 116.57, 243.43, 296.57]
    """
    a = vote.psi_plus
    b = np.roll(vote.psi_minus, -1)
    L = vote.lengths
    lo_t = np.maximum(t0, a)
    hi_t = np.minimum(t1, b)
    rising = (b > a) & (lo_t <= hi_t) & (lo_t < b) & (hi_t >= a)
    k = np.nonzero(rising)[0]
    scale = L[k] / (b[k] - a[k])
    r0 = vote.phi[k] + (lo_t[k] - a[k]) * scale
    r1 = vote.phi[k] + (hi_t[k] - a[k]) * scale
    # upward jumps at knots
    up = (vote.psi_plus > vote.psi_minus) & (np.maximum(t0, vote.psi_minus) <= np.minimum(t1, vote.psi_plus))
    j = np.nonzero(up)[0]
    return (np.concatenate([r0, vote.phi[j]]), np.concatenate([r1, vote.phi[j]]))


def tau_map(vote: VoteCurve, period: float, ts: TauSet, label=None, grow: float = 0.0,
            pads=None) -> StepMap | None:
    """The step map of an action whose tau runs over ``ts`` (None if it may roll the part).

    ``grow`` (radians) widens every blocked interval on both sides: for a
    tolerance class, how far its parts may enter the step off the planned
    orientations (:meth:`FeederModel.margin_floor`); the map is then one of
    the class (``across``). ``pads`` (a :class:`~feederplan.geometry.tolerance.ToleranceBounds`)
    instead gives each rest its own pad, how far a part of the class rests
    off it (:attr:`StepMap.pads`): the free pushes carry their parts' offsets
    so, rest by rest, rather than as one growth of every boundary.
    """
    if ts.rolls:
        return None
    return _tau_map(vote, float(period), ts.lo, ts.hi, ts.reps, label, float(grow), pads)


@lru_cache(maxsize=PUSH_FUNCTION_CACHE)
def _tau_map(vote: VoteCurve, period: float, lo: float, hi: float, reps: tuple, label, grow: float, pads=None):
    """:func:`tau_map`, once per vote curve, tau interval, push functions, label and growth.

    A friction sweep meets the same action at many friction values (a
    push whose tau lies in an inner topology cell, the same at every mu);
    its step map is then the same object, with its runs computed once.
    """
    ts = TauSet(lo, hi, reps)
    blocked = None
    if ts.hi > ts.lo or len(ts.reps) > 1 or grow > 0 or pads is not None:
        blocked = blocked_regions(vote, ts.lo, ts.hi)
        b = np.concatenate([np.asarray(p.breakpoints) for p in ts.reps])
        blocked = (np.concatenate([blocked[0], b]) - grow, np.concatenate([blocked[1], b]) + grow)
    # distinct stable orientations stay distinct, however close: a part of the class rests near the one
    # it reaches, so snapping it onto a neighbour would move it by more than the class allows
    m = step_map(ts.reps, period, blocked, label=label)
    if m is not None and pads is not None:
        return replace(m, across=True, pads=pads.pad_at(m.values, period))
    return m if m is None or grow == 0 else replace(m, across=True)


def tau_functions(vote: VoteCurve, t0: float, t1: float, index: int, bounds=None, grow=None) -> tuple:
    """(push functions, blocked) of a push whose tau runs over [t0, t1], for the exact proof.

    The push functions are one per topology cell of tau (and its ends); the
    blocked intervals are the orientations the breakpoints sweep, with each
    push function's breakpoints (see :func:`blocked_regions`). For a
    tolerance class (``bounds``, :class:`~feederplan.geometry.tolerance.ToleranceBounds`)
    tau runs ``bounds.slack(t0, t1)`` further on both sides and every blocked interval
    grows by ``grow`` (default ``bounds.orientation``: how far a part of the class
    rests off the planned rest it entered the step from, :meth:`FeederModel.margin_floor`).

    Raises
    ------
    NotProved
        When some tau of the range has no stable orientation (the part rolls).
    """
    slack = 0.0 if bounds is None else bounds.slack(t0, t1)
    ts = tau_set(vote, t0 - slack, t1 + slack, ends=slack == 0, at=0.5 * (t0 + t1))
    if ts.rolls:
        raise NotProved(f"not proved: step {index + 1} has no stable orientation "
                        "for some friction value (the part rolls)")
    bl = blocked_regions(vote, ts.lo, ts.hi)
    b = np.concatenate([np.asarray(p.breakpoints) for p in ts.reps])
    if bounds is None:
        grow = 0.0
    else:
        grow = (bounds.orientation if grow is None else grow) * (1.0 - CLASS_MARGIN_SLACK)
    return ts.reps, (np.concatenate([bl[0], b]) - grow, np.concatenate([bl[1], b]) + grow)


def resting_edge(vote: VoteCurve, period: float, final: float, tau_lo: float, tau_hi: float,
                 tol: float = FINAL_TOL) -> tuple:
    """(edge, contact) the part rests on at orientation ``final`` after a push with tau in [tau_lo, tau_hi].

    For a symmetric part the copy at ``final`` itself is preferred over its
    symmetric twins.

    Raises
    ------
    InternalError
        When ``final`` is no stable orientation of such a push (a plan that
        says otherwise is a bug).
    """
    best = None
    for tau in (tau_lo, tau_hi, 0.5 * (tau_lo + tau_hi)):
        p = cached_push_function(vote, float(tau))
        for so in p.orientations:
            d = abs(wrap(so.phi - final + 0.5 * period, period) - 0.5 * period)
            exact = abs(wrap(so.phi - final + np.pi) - np.pi)
            if d < tol and (best is None or exact < best[0]):
                best = (exact, so.edge, so.contact)
    if best is not None:
        return best[1], best[2]
    raise InternalError("the final orientation is not a stable orientation")
