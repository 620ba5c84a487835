"""Action models: what one step of a plan can do, as a successor function.

A search state is the set of orientations the part may be in after a step
(a sorted array modulo the part's symmetry period P). An *action* is a
shifted push function: the orientations S are shifted by a and mapped
through the push function of every effective direction tau the step can
have across the friction range (the union of outcomes).

For a state S and a set of possible taus T, the outcome of the shift a is
constant between *events*: shifts where some s + a meets a funnel breakpoint
for some tau in T. Only the cells between events matter, and the middle of
a cell is the shift with the largest margin.

Two models (MECHANICS.md, "Plans"):

* :class:`PushModel` — free pushes, phi_k = p_delta_k(phi_{k-1} + alpha_k);
  alpha is free, so states equal up to rotation are one state.
* :class:`ConveyorModel` — fences on a belt. With omega the part's world
  orientation, phi = omega - o at a fence with offset o = pi - beta (left)
  or o = beta (right), and omega is kept between fences. A state is the set
  X of orientations relative to the last fence together with the interval
  F of offsets that fence may still take.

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

from .errors import ConfigError
from .feeder import FeederSpec
from .friction import Friction
from .funnels import PushFunction, effective_direction, push_function
from .vote import VoteCurve, wrap

__all__ = ["ORIENT_TOL", "TauSet", "PushModel", "ConveyorModel", "make_model",
           "blocked_regions", "free_cells", "unique_orientations"]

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
        The interval of tau (equal for a friction-proof push).
    reps : tuple of PushFunction
        Push functions at one tau per topology cell of [lo, hi] (and at the
        ends): their union is the action's outcome.
    """

    lo: float
    hi: float
    reps: tuple

    @property
    def rolls(self) -> bool:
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


class _Base:
    """Shared machinery: push functions cached per tau, blocked regions, cells."""

    def __init__(self, vote: VoteCurve, period: float, friction: Friction):
        self.vote = vote
        self.period = period
        self.friction = friction
        self.extrema = np.unique(np.round(vote.extrema(), 12))
        self._blocked = lru_cache(maxsize=4096)(self._blocked_regions)

    def pf(self, tau: float) -> PushFunction:
        return _cached_push_function(self.vote, float(tau))

    def _blocked_regions(self, lo: float, hi: float):
        return blocked_regions(self.vote, lo, hi)

    def tau_set(self, lo: float, hi: float) -> TauSet:
        """The push functions an action with tau in [lo, hi] may have.

        A tau within ``CRITICAL_TAU_TOL`` of an extremum of psi sits on a
        topology change (a tie, where an edge is only half stable): the set
        is widened by ``CRITICAL_TAU_TOL`` to take both sides, so no plan
        relies on the tie.
        """
        ext = self.extrema
        if len(ext) and np.min(np.abs(ext - lo)) <= CRITICAL_TAU_TOL:
            lo = lo - CRITICAL_TAU_TOL
        if len(ext) and np.min(np.abs(ext - hi)) <= CRITICAL_TAU_TOL:
            hi = hi + CRITICAL_TAU_TOL
        if hi - lo <= 1e-15:
            return TauSet(lo, lo, (self.pf(lo),))
        reps = [self.pf(t) for t in _cells(lo, hi, ext, include_ends=True)]
        return TauSet(lo, hi, tuple(reps))

    def outcomes(self, states: np.ndarray, shifts: np.ndarray, ts: TauSet, margins=None):
        """Outcomes of many shifts at once, grouped by equal outcome.

        Returns a list of (index into ``shifts``, outcome orientations), one
        per distinct outcome; the index is the shift with the largest margin
        (when ``margins`` is given) among those giving that outcome.
        """
        P = self.period
        x = np.asarray(states)[None, :] + np.asarray(shifts)[:, None]
        fin = wrap(np.concatenate([p(x) for p in ts.reps], axis=1), P)
        allv = unique_orientations(fin.ravel(), P)
        i = np.minimum(np.searchsorted(allv, fin - 2 * ORIENT_TOL), len(allv) - 1)
        i = np.where(np.abs(allv[i] - fin) <= 2 * ORIENT_TOL, i, 0)  # the rest wrapped past P
        if len(allv) <= 63:
            code = np.bitwise_or.reduce(np.left_shift(np.uint64(1), i.astype(np.uint64)), axis=1)
            _, first, inverse = np.unique(code, return_index=True, return_inverse=True)
            member = None
        else:
            member = np.zeros((len(shifts), len(allv)), bool)
            np.put_along_axis(member, i, True, axis=1)
            rows = np.ascontiguousarray(np.packbits(member, axis=1))
            rows = rows.view(np.dtype((np.void, rows.shape[1]))).ravel()
            _, first, inverse = np.unique(rows, return_index=True, return_inverse=True)
        inverse = inverse.ravel()
        if margins is not None:
            order = np.lexsort((-np.asarray(margins), inverse))
            starts = np.searchsorted(inverse[order], np.arange(len(first)))
            first = order[starts]
        if member is None:
            bits = np.right_shift(code[first][:, None], np.arange(len(allv), dtype=np.uint64))
            rows_sel = (bits & np.uint64(1)).astype(bool)
        else:
            rows_sel = member[first]
        return [(int(j), allv[r]) for j, r in zip(first, rows_sel)]

    def cells(self, states, ts: TauSet, lo=None, hi=None):
        """Candidate shifts a: the middles of the event-free cells.

        Returns a list of (a, margin) over the full period; with [lo, hi]
        (an unwrapped interval) given, a list of (a, margin, usable, cell):
        the cell clipped to [lo, hi], and the whole event-free cell.
        """
        d0, d1 = self._blocked(ts.lo, ts.hi)
        P = self.period
        if len(d0) == 0:
            return []
        s = np.asarray(states)[:, None]
        elo = (d0[None, :] - s).ravel()
        ehi = (d1[None, :] - s).ravel()
        gaps = free_cells(elo, ehi, P)
        out = []
        for g0, g1 in gaps:
            if lo is None:
                a = 0.5 * (g0 + g1)
                out.append((a, 0.5 * (g1 - g0)))
                continue
            # bring the gap next to [lo, hi] (unwrapped), try neighbouring copies
            k0 = np.floor((lo - g1) / P)
            k1 = np.ceil((hi - g0) / P)
            for k in np.arange(k0, k1 + 1):
                c0, c1 = g0 + k * P, g1 + k * P
                u0, u1 = max(c0, lo), min(c1, hi)
                if u1 < u0:
                    continue
                mid = min(max(0.5 * (c0 + c1), u0), u1)
                out.append((mid, min(mid - c0, c1 - mid), (u0, u1), (c0, c1)))
        return out


def blocked_regions(vote: VoteCurve, t0: float, t1: float):
    """Orientations swept by funnel breakpoints as tau runs over [t0, t1].

    Returns arrays (lo, hi) of intervals (radians, unwrapped, lo <= hi): a
    breakpoint on a rising piece of psi moves monotonically with tau, so its
    sweep is the piece between the orientations where psi = max(t0, a) and
    psi = min(t1, b). For t0 == t1 these are the push function's breakpoints.

    Examples
    --------
    >>> from feederplan.part import make_part
    >>> from feederplan.vote import vote_curve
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


def free_cells(lo, hi, period: float):
    """Gaps of the union of intervals [lo_i, hi_i] on a circle of ``period``.

    Returns a list of (start, end) with start < end (end may exceed period).

    Examples
    --------
    >>> free_cells(np.array([1.0, 5.0]), np.array([2.0, 5.0]), 6.0)
    [(2.0, 5.0), (5.0, 7.0)]
    """
    lo = np.asarray(lo, float)
    hi = np.asarray(hi, float)
    if len(lo) == 0:
        return [(0.0, period)]
    w = np.minimum(hi - lo, period)
    s = wrap(lo, period)
    order = np.argsort(s)
    s, e = s[order], s[order] + w[order]
    ms, me = [s[0]], [e[0]]
    for a, b in zip(s[1:], e[1:]):
        if a <= me[-1]:
            me[-1] = max(me[-1], b)
        else:
            ms.append(a)
            me.append(b)
    while len(ms) > 1 and me[-1] >= ms[0] + period:
        me[-1] = max(me[-1], me[0] + period)
        ms.pop(0)
        me.pop(0)
    if me[-1] - ms[0] >= period:
        return []
    gaps = [(float(me[i]), float(ms[i + 1])) for i in range(len(ms) - 1)]
    gaps.append((float(me[-1]), float(ms[0] + period)))
    return [(g0, g1) for g0, g1 in gaps if g1 - g0 > 1e-12]


def _canonical(x: np.ndarray, period: float, nd: int = 7):
    """Rotation-invariant key of a cyclic set and the rotation used.

    The key is the lexicographically smallest rotation of the sequence of
    gaps between consecutive orientations (rounded to ``nd`` decimals).
    """
    n = len(x)
    gaps = np.diff(np.append(x, x[0] + period))
    rg = np.rint(gaps * 10.0 ** nd).astype(np.int64).tolist()
    doubled = rg + rg
    best_i = min(range(n), key=lambda i: doubled[i:i + n])
    return tuple(doubled[best_i:best_i + n]), float(x[best_i])


@dataclass(frozen=True)
class PushAction:
    """A free push: shift alpha (radians) then push in direction delta."""

    alpha: float
    delta: float
    tau_lo: float
    tau_hi: float
    direction_margin: float = np.inf


class PushModel(_Base):
    """Free pushes (a robot, or a one-joint arm): alpha free, delta in a range."""

    name = "push"

    def __init__(self, vote, period, friction: Friction, spec: FeederSpec):
        super().__init__(vote, period, friction)
        dlo, dhi = spec.delta_range
        tl, th = friction.theta_lo, friction.theta_hi
        self.candidates = []   # (delta, TauSet)
        fp_lo, fp_hi = max(dlo, 0.5 * np.pi - tl), min(dhi, 0.5 * np.pi + tl)
        if fp_lo <= fp_hi:
            # friction-proof pushes: tau = delta for every mu in the range
            taus = _cells(fp_lo, fp_hi, self.extrema, include_ends=False)
            if vote.exact is False and fp_hi > fp_lo:
                n = int(np.ceil((fp_hi - fp_lo) / CURVED_TAU_STEP))
                taus = sorted(set(taus) | set(np.linspace(fp_lo, fp_hi, n + 1)[1:-1]))
            for t in taus:
                self.candidates.append((float(t), self.tau_set(t, t)))
        else:
            # the allowed directions all lie outside the smallest cone: the
            # nearest end dominates (its tau interval is contained in the others')
            d = dhi if dhi < 0.5 * np.pi - tl else dlo
            t_a = float(effective_direction(d, tl))
            t_b = float(effective_direction(d, th))
            self.candidates.append((float(d), self.tau_set(min(t_a, t_b), max(t_a, t_b))))
        self.candidates = [(d, ts) for d, ts in self.candidates if not ts.rolls]
        ext = self.extrema
        self.direction_margin = {
            d: (float(np.min(np.abs(ext - ts.lo))) if len(ext) and ts.lo == ts.hi else 0.0 if len(ext) else np.inf)
            for d, ts in self.candidates}

    def key(self, x):
        return _canonical(x, self.period)[0]

    def dominated(self, states, scores) -> np.ndarray:
        """States that are supersets of another state with no smaller margin.

        A set A of orientations inside a set B (same fence frame) can be
        oriented by every plan that orients B, with no smaller margins: B
        is redundant unless its path so far has the larger margin.
        """
        n = len(states)
        drop = np.zeros(n, bool)
        if n < 2:
            return drop
        allv = unique_orientations(np.concatenate(states), self.period)
        masks = []
        for x in states:
            i = np.minimum(np.searchsorted(allv, x - 2 * ORIENT_TOL), len(allv) - 1)
            i = np.where(np.abs(allv[i] - x) <= 2 * ORIENT_TOL, i, 0)
            m = 0
            for b in set(i.tolist()):
                m |= 1 << b
            masks.append(m)
        order = sorted(range(n), key=lambda j: bin(masks[j]).count("1"))
        kept = []
        for j in order:
            mj = masks[j]
            for k in kept:
                if masks[k] & ~mj == 0 and masks[k] != mj and scores[k] >= scores[j]:
                    drop[j] = True
                    break
            if not drop[j]:
                kept.append(j)
        return drop

    def orientations(self, state):
        return state

    def initial(self):
        """Successors of 'any orientation': one per push direction."""
        out = {}
        for d, ts in self.candidates:
            x = unique_orientations(np.concatenate([p.stable for p in ts.reps]), self.period)
            k = self.key(x)
            dm = self.direction_margin[d]
            if k not in out or out[k][0].direction_margin < dm:
                out[k] = (PushAction(0.0, d, ts.lo, ts.hi, dm), x, np.inf)
        return list(out.values())

    def successors(self, x):
        """(action, state, margin) for every distinct outcome of one push."""
        out = {}
        for d, ts in self.candidates:
            dm = self.direction_margin[d]
            cells = self.cells(x, ts)
            if not cells:
                continue
            shifts = np.array([c[0] for c in cells])
            margins = np.array([c[1] for c in cells])
            wrapped = wrap(shifts, self.period).tolist()
            for j, y in self.outcomes(x, shifts, ts, margins):
                margin = float(margins[j])
                k = tuple(np.rint(y * 1e7).astype(np.int64).tolist())
                if k not in out or (out[k][2], out[k][0].direction_margin) < (margin, dm):
                    out[k] = (PushAction(wrapped[j], d, ts.lo, ts.hi, dm), y, margin)
        return list(out.values())


@dataclass(frozen=True)
class FenceAction:
    """A conveyor fence: side and the admissible offset interval it was chosen in."""

    side: str
    alpha: float          # shift from the previous fence's frame (unused for the first)
    alpha_cell: tuple     # the event-free cell of alpha (unwrapped)
    offsets: tuple        # offsets still possible for this fence after the choice
    tau_lo: float
    tau_hi: float


class ConveyorModel(_Base):
    """Fences over a belt: a fence's push function depends on its side only."""

    name = "conveyor"

    def __init__(self, vote, period, friction: Friction, spec: FeederSpec, *, where="feeder"):
        super().__init__(vote, period, friction)
        blo, bhi = spec.checked_beta_range(friction, where=where)
        self.beta_range = (blo, bhi)
        self.alternate = spec.alternate
        self.min_margin = spec.min_margin
        tl, th = friction.theta_lo, friction.theta_hi
        self.sides = {
            "left": (self.tau_set(0.5 * np.pi - th, 0.5 * np.pi - tl), (np.pi - bhi, np.pi - blo)),
            "right": (self.tau_set(0.5 * np.pi + tl, 0.5 * np.pi + th), (blo, bhi)),
        }

    @staticmethod
    def beta_from_offset(side: str, offset: float) -> float:
        return np.pi - offset if side == "left" else offset

    def key(self, state):
        x, side, F = state
        return (tuple(np.round(x, 7)), side)

    def orientations(self, state):
        return state[0]

    def covers(self, a, b, tol: float = 1e-12) -> bool:
        """State a leaves the last fence at least the offsets state b does."""
        return a[2][0] <= b[2][0] + tol and a[2][1] >= b[2][1] - tol

    def initial(self):
        out = []
        for side, (ts, O) in self.sides.items():
            if ts.rolls:
                continue
            x = unique_orientations(np.concatenate([p.stable for p in ts.reps]), self.period)
            out.append((FenceAction(side, 0.0, (0.0, 0.0), O, ts.lo, ts.hi), (x, side, O), np.inf))
        return out

    def successors(self, state):
        x, last, F = state
        out = []
        for side, (ts, O) in self.sides.items():
            if ts.rolls or (self.alternate and side == last):
                continue
            # alpha = f - o with f in F (last fence), o in O (this fence)
            lo, hi = F[0] - O[1], F[1] - O[0]
            cells = self.cells(x, ts, lo, hi)
            if not cells:
                continue
            shifts = np.array([c[0] for c in cells])
            result = [None] * len(cells)
            P = self.period
            xs = np.asarray(x)[None, :] + shifts[:, None]
            fin = np.concatenate([p(xs) for p in ts.reps], axis=1)
            for j in range(len(cells)):
                result[j] = unique_orientations(fin[j], P)
            mm = self.min_margin
            for (a, margin, (u0, u1), cell), y in zip(cells, result):
                if mm > 0:   # keep alpha at least min_margin inside its cell
                    u0, u1 = max(u0, cell[0] + mm), min(u1, cell[1] - mm)
                    if u1 < u0:
                        continue
                    a = min(max(a, u0), u1)
                    margin = min(a - cell[0], cell[1] - a)
                # offsets of this fence compatible with some alpha in the usable cell
                newF = (max(O[0], F[0] - u1), min(O[1], F[1] - u0))
                if newF[1] < newF[0]:
                    continue
                out.append((FenceAction(side, a, cell, newF, ts.lo, ts.hi), (y, side, newF), margin))
        return out


def make_model(vote: VoteCurve, period: float, friction: Friction, spec: FeederSpec, *,
               where: str = "feeder"):
    """The action model named by ``spec.model``."""
    if spec.model == "push":
        return PushModel(vote, period, friction, spec)
    if spec.model == "conveyor":
        return ConveyorModel(vote, period, friction, spec, where=where)
    raise ConfigError(f"{where}.model: expected one of 'push', 'conveyor', got {spec.model!r}")
