"""Action models: what one step of a plan can do, as step maps on the circle.

An action is a push function, possibly uncertain: over a friction range a
push's effective direction tau runs over an interval, and its outcome is the
union over that interval (MECHANICS.md, "Friction ranges"). For polygons the
stable orientations change only where tau crosses an extremum of psi (a
topology change of the PSD), so one push function per topology cell (and
the interval's ends) gives the whole union; the orientations where the
outcome may change are the ones the funnel breakpoints sweep
(:func:`blocked_regions`). Each action becomes a
:class:`~feederplan.planning.arcs.StepMap` for the arc planners.

Two models (MECHANICS.md, "Plans"):

* free pushes (:func:`push_actions`): alpha is free, delta within the
  feeder's range. A push whose delta lies inside the smallest friction cone
  of the range is friction-proof (tau = delta for every mu); one push per
  topology cell of tau is enough for polygons, because within a cell the
  breakpoints all move with slope 1 and the funnel widths do not change. For
  curved outlines widths do change, so a grid of taus is added. When no
  allowed delta is friction-proof, the end of the range nearest the cone is
  used: its tau interval lies inside every other's, so its outcomes are a
  subset of theirs.
* conveyor fences (:func:`fence_sides`): a fence's push function depends on
  its side only (tau = 90 -+ theta while the part slides); the fence angle
  sets the offset between consecutive fences.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", 1993.
.. [2] M. A. Peshkin and A. C. Sanderson, "Planning robotic manipulation
   strategies for workpieces that slide", IEEE J. Robotics and Automation, 1988.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..mechanics.friction import Friction
from ..mechanics.funnels import PushFunction, effective_direction, push_function
from ..mechanics.vote import VoteCurve, wrap
from .arcs import StepMap, step_map
from .feeder import FeederSpec

__all__ = ["ORIENT_TOL", "TauSet", "tau_set", "blocked_regions", "unique_orientations", "JawAction",
           "jaw_period", "jaw_actions", "PushAction", "push_actions", "FenceSide", "fence_sides", "CURVED_TAU_STEP"]

#: Orientations closer than this (radians) are one orientation.
ORIENT_TOL = 1e-7
#: A tau this close (radians) to an extremum of psi is taken on both sides of it.
CRITICAL_TAU_TOL = 1e-7
#: Grid step (radians) of the extra push directions tried on curved parts.
CURVED_TAU_STEP = np.radians(2.0)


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


@lru_cache(maxsize=8192)
def _cached_push_function(vote: VoteCurve, tau: float) -> PushFunction:
    """Push functions shared by every model (and every solve) of one vote curve."""
    return push_function(vote, tau)


def _cells(lo, hi, cuts, *, include_ends):
    cut = np.sort(np.asarray([c for c in cuts if lo < c < hi]))
    edges = np.concatenate([[lo], cut, [hi]])
    pts = list(0.5 * (edges[:-1] + edges[1:]))
    if include_ends:
        pts = [lo] + pts + [hi]
    return pts


@lru_cache(maxsize=256)
def _extrema(vote: VoteCurve) -> np.ndarray:
    return np.unique(np.round(vote.extrema(), 12))


def tau_set(vote: VoteCurve, lo: float, hi: float) -> TauSet:
    """The push functions an action with tau in [lo, hi] may have.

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
    ext = _extrema(vote)
    if len(ext) and np.min(np.abs(ext - lo)) <= CRITICAL_TAU_TOL:
        lo = lo - CRITICAL_TAU_TOL
    if len(ext) and np.min(np.abs(ext - hi)) <= CRITICAL_TAU_TOL:
        hi = hi + CRITICAL_TAU_TOL
    if hi - lo <= 1e-15:
        return TauSet(lo, lo, (_cached_push_function(vote, float(lo)),))
    reps = [_cached_push_function(vote, float(t)) for t in _cells(lo, hi, ext, include_ends=True)]
    return TauSet(lo, hi, tuple(reps))


def blocked_regions(vote: VoteCurve, t0: float, t1: float):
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


def tau_map(vote: VoteCurve, period: float, ts: TauSet, label=None) -> StepMap | None:
    """The step map of an action whose tau runs over ``ts`` (None if it may roll the part)."""
    if ts.rolls:
        return None
    blocked = None
    if ts.hi > ts.lo or len(ts.reps) > 1:
        blocked = blocked_regions(vote, ts.lo, ts.hi)
        b = np.concatenate([np.asarray(p.breakpoints) for p in ts.reps])
        blocked = (np.concatenate([blocked[0], b]), np.concatenate([blocked[1], b]))
    return step_map(ts.reps, period, blocked, label=label)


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


@dataclass(frozen=True)
class JawAction:
    """A parallel-jaw step: a squeeze, or a push-grasp whose jaw pushes in direction delta.

    ``delta``, ``tau_lo`` and ``tau_hi`` are None for a squeeze (frictionless
    jaws: the outcome does not depend on mu).
    """

    action: str
    delta: float | None = None
    tau_lo: float | None = None
    tau_hi: float | None = None
    direction_margin: float = np.inf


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


def jaw_actions(part, vote: VoteCurve, friction: Friction, spec: FeederSpec, model: str) -> list:
    """The step maps of a parallel-jaw model: the squeeze, or one push-grasp per push direction.

    A push-grasp's push is a push by one jaw (true centre of mass, jaw
    friction ``friction``), chosen as :func:`push_actions` chooses free
    pushes: friction-proof directions, one per topology cell of tau.
    """
    from ..mechanics.squeeze import push_grasp_function, squeeze_function

    sq = squeeze_function(part)
    if model == "squeeze":
        m = step_map([sq], jaw_period(part), label=JawAction("squeeze"))
        return [m] if m is not None else []
    out = []
    for m in push_actions(vote, part.period, friction, spec):
        a = m.label
        if a.tau_lo != a.tau_hi:
            continue                 # a push-grasp needs one push function (a friction-proof push)
        f = push_grasp_function(part, a.tau_lo, vote, squeeze=sq)
        if f.rolls or len(f.stable) == 0:
            continue
        mm = step_map([f], part.period, label=JawAction("push-grasp", a.delta, a.tau_lo, a.tau_hi,
                                                        a.direction_margin))
        if mm is not None:
            out.append(mm)
    return out
