"""Arcs of orientations and the exact shortest plan for free actions.

A push function (or any action's step function) is a monotone step function
of the circle. Seen by a planner, one action is a :class:`StepMap`: the
circle of orientations (period P, the part's symmetry period) split into
*free cells* (open intervals) separated by *blocked* intervals, where the
outcome may change (the funnel breakpoints, or, over a friction range, the
orientations swept by them). Every orientation of a free cell ends in the
same small set of stable orientations; the map is monotone, so the smallest
and largest outcomes of the cells, lifted to the real line, never decrease
from one cell to the next.

Arcs, not sets
--------------
The orientations a plan must still collapse form an **arc**. A closed arc
J = [x, x + L] whose ends lie in the free cells i and j (i <= j, lifted) is
mapped, by each representative step function r, into the arc from its
outcome at cell i to its outcome at cell j, and it contains the images of
its two ends; so the image lies in the smallest arc holding those R arcs,
of span ``S(i, j)`` (:func:`cover`), whatever lies in between. The widest
arc that lands in cells i..j has width ``W(i, j) = hi[j] - lo[i]``. A finite
set of orientations can therefore be collapsed exactly when its smallest
covering arc can, and only its span matters when the action may be rotated
freely (alpha is free): the rest is translation.

Goldberg's chain
----------------
Let ``A_k`` be the widest span that k actions can collapse to one
orientation while every action keeps its arc at least ``m`` inside its free
cells: ``A_0 = 0`` and ``A_k = max {W(i, j) - 2 m : S(i, j) <= A_{k-1}}``
over every action's runs of cells. A span L can be collapsed in k steps iff
``L <= A_k``: a run that accepts L with margin m and whose image has span
``S <= A_{k-1}`` is exactly a first step of such a plan, and the image of an
arc of span L is never narrower than S, so no other choice does better. The
first action takes every orientation to its stable set, of span L1 (the
circle less its largest gap); the shortest plan has ``1 + min {k : A_k >=
L1}`` steps, minimised over first actions. ``A_k`` never decreases, and it
can only take the finitely many values ``W - 2m``; once it stops growing it
never grows again, and a span it has not reached then cannot be collapsed by
any number of steps: "no plan" is a proof, not a search limit.

The largest smallest margin among the shortest plans is found by bisection
on m (the length for margin m never decreases in m), and the plan is built
forward: at each step the run with the widest cells among those whose image
the remaining steps can collapse, the arc centred in it.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
   Algorithmica 10, 1993.
.. [2] R.-P. Berretty, K. Goldberg, M. H. Overmars, A. F. van der Stappen,
   "Computing fence designs for orienting parts", Comput. Geom. 10, 1998.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass
from typing import Any, Optional, Sequence

import numpy as np

from ..errors import InternalError, NoPlanError
from ..tolerances import BISECTION_TOL, MARGIN_BISECTIONS, MARGIN_EPS, SPAN_TOL

__all__ = ["StepMap", "step_map", "lifted_outcome", "cover", "FreeStep", "FreePlan", "PlanLength", "free_length",
           "free_plan", "widest_margin",
           "span_of",
           "free_gaps", "MARGIN_EPS", "SPAN_TOL"]



def free_gaps(lo, hi, period: float, *, min_width: float = 2 * MARGIN_EPS):
    """Gaps of the union of closed intervals [lo_i, hi_i] on a circle of ``period``.

    Returns two arrays (start, end), start ascending in [0, period), end >
    start (end may exceed period). Gaps no wider than ``min_width`` (which
    cannot hold an arc end with the smallest margin) are dropped.

    Examples
    --------
    >>> s, e = free_gaps(np.array([1.0, 5.0]), np.array([2.0, 5.0]), 6.0)
    >>> s.tolist(), e.tolist()
    ([2.0, 5.0], [5.0, 7.0])
    >>> free_gaps(np.array([0.0]), np.array([7.0]), 6.0)[0].tolist()
    []
    """
    lo = np.asarray(lo, float).ravel()
    hi = np.asarray(hi, float).ravel()
    if len(lo) == 0:
        return np.array([0.0]), np.array([float(period)])
    w = np.minimum(hi - lo, period)
    s = np.mod(lo, period)
    order = np.argsort(s)
    s, e = s[order].tolist(), (s[order] + w[order]).tolist()
    ms, me = [s[0]], [e[0]]
    for a, b in zip(s[1:], e[1:]):
        if a <= me[-1]:
            me[-1] = max(me[-1], b)
        else:
            ms.append(a)
            me.append(b)
    # blocks that reach round the seam swallow the first ones
    while len(ms) > 1 and me[-1] >= ms[0] + period:
        me[-1] = max(me[-1], me[0] + period)
        ms.pop(0)
        me.pop(0)
    if me[-1] - ms[0] >= period:
        return np.array([]), np.array([])
    g0 = np.array(me)
    g1 = np.append(ms[1:], ms[0] + period)
    keep = g1 - g0 > min_width
    g0, g1 = g0[keep], g1[keep]
    g0m = np.mod(g0, period)
    g1 = g1 + (g0m - g0)
    order = np.argsort(g0m)
    return g0m[order], g1[order]


def span_of(x, period: float) -> tuple:
    """(start, span) of the smallest closed arc holding the orientations ``x``.

    Examples
    --------
    >>> s, L = span_of([0.1, 6.0, 0.3], 2 * np.pi)
    >>> round(s, 3), round(L, 3)
    (6.0, 0.583)
    """
    v = np.sort(np.mod(np.asarray(x, float), period))
    if len(v) <= 1:
        return (float(v[0]) if len(v) else 0.0), 0.0
    gaps = np.diff(np.append(v, v[0] + period))
    g = int(np.argmax(gaps))
    start = float(v[(g + 1) % len(v)])
    return start, float(period - gaps[g])


@dataclass(frozen=True, eq=False)
class StepMap:
    """One action as a set-valued monotone step function on a circle.

    Attributes
    ----------
    period : float
        Circumference of the circle (radians).
    lo, hi : ndarray, shape (K,)
        The free cells (open intervals), ``lo`` ascending in [0, period),
        ``lo[i] < hi[i] <= lo[i + 1]`` (lifted).
    outcomes : ndarray, shape (K, R)
        Lifted outcomes of every cell, one column per representative step
        function (R >= 1); non-decreasing down each column.
    values : ndarray
        Every outcome modulo ``period``, sorted and distinct.
    label : object
        What the action is (its parameters), for the caller.
    across : bool
        The action of a tolerance class, whose parts turn as if each
        contact had its own representative: a point may end at any outcome
        between the lowest and the highest of its cell's (the runs' spans
        are that already).
    pads : ndarray or None
        For a tolerance class, how far (radians) a part may rest off each of
        :attr:`values` (its own copy of the edge is turned): the arc a step
        leaves the part in is its outcomes' arc widened by their pads, and
        the next step must hold that (:meth:`padded_runs`). None: no pads.
    """

    period: float
    lo: np.ndarray
    hi: np.ndarray
    outcomes: np.ndarray
    values: np.ndarray
    label: Any = None
    across: bool = False
    pads: Optional[np.ndarray] = None

    def pad_of(self, x) -> np.ndarray:
        """The pads (radians) of the orientations ``x``, outcomes of this map (0 without pads)."""
        x = np.asarray(x, float)
        if self.pads is None or len(self.values) == 0:
            return np.zeros(x.shape)
        P = self.period
        d = np.abs(np.mod(x[..., None] - self.values + 0.5 * P, P) - 0.5 * P)
        return self.pads[np.argmin(d, axis=-1)]

    def padded(self, x) -> tuple:
        """(start, span) of the arc of the orientations ``x`` (outcomes of this map), each widened by
        its pad: where the parts of a class that rest at ``x`` lie."""
        x0, L = span_of(x, self.period)
        if self.pads is None:
            return x0, L
        rel = np.mod(np.asarray(x, float) - x0, self.period)
        p = self.pad_of(x)
        lo, hi = float(np.min(rel - p)), float(np.max(rel + p))
        return x0 + lo, hi - lo

    @property
    def first_span_padded(self) -> float:
        """:attr:`first_span` with the pads: the arc every orientation's parts end in."""
        return self.padded(self.values)[1] if self.pads is not None else self.first_span

    @property
    def n_cells(self) -> int:
        return len(self.lo)

    @property
    def first_span(self) -> float:
        """Span of the outcomes of the action applied to every orientation."""
        return span_of(self.values, self.period)[1]

    def lifted(self, t) -> np.ndarray:
        """Outcomes (one column per representative) of the lifted cells t."""
        t = np.asarray(t)
        K = self.n_cells
        return self.outcomes[np.mod(t, K)] + (self.period * np.floor_divide(t, K))[..., None]

    def runs(self):
        """Width W and image span S of every run of cells i..j (flattened).

        The image of an arc whose ends lie in cells i and j is, for each
        representative r, the arc from its outcome at cell i to its outcome
        at cell j; S is the span of the smallest arc holding all of them
        (:func:`cover`). Returns (W, S, i, j) with j lifted (i <= j < i + K);
        runs whose image may go all the way round are left out. Computed
        once per map (the map is frozen).
        """
        hit = self.__dict__.get("_runs")
        if hit is None:
            hit = self.__dict__["_runs"] = self._runs()
        return hit

    def _runs(self):
        K = self.n_cells
        P = self.period
        i = np.repeat(np.arange(K), K)
        j = i + np.tile(np.arange(K), K)
        hi2 = np.concatenate([self.hi, self.hi + P])
        W = hi2[j] - self.lo[i]
        if self.across:     # a tolerance class: anything between the lowest and the highest outcome
            start = self.lifted(i).min(axis=-1)
            S = self.lifted(j).max(axis=-1) - start
        else:
            start, S = cover(self.lifted(i), self.lifted(j), P)
        ok = S < P - SPAN_TOL
        self.__dict__["_starts"] = start[ok]
        return W[ok], S[ok], i[ok], j[ok]

    def padded_runs(self):
        """:meth:`runs` with each image span widened by the largest pad of the outcomes in it (on both
        sides): the arc the parts of a class may be in after the run. The same as :meth:`runs`
        without pads."""
        W, S, i, j = self.runs()
        if self.pads is None or len(S) == 0:
            return W, S, i, j
        hit = self.__dict__.get("_padded")
        if hit is None:
            start = self.__dict__["_starts"]
            P = self.period
            v = np.sort(np.mod(self.values, P))
            order = np.argsort(np.mod(self.values, P))
            pv = np.asarray(self.pads, float)[order]
            n = len(v)
            v3 = np.concatenate([v - P, v, v + P, v + 2 * P])
            p3 = np.tile(pv, 4)
            a = np.searchsorted(v3, np.mod(start, P) - SPAN_TOL, side="left")
            b = np.searchsorted(v3, np.mod(start, P) + S + SPAN_TOL, side="right")
            # the largest pad in each [a, b): a sparse table of maxima over the tiled pads
            table = [p3]
            k = 1
            while 2 * k <= len(p3):
                prev = table[-1]
                table.append(np.maximum(prev[:-k], prev[k:]))
                k *= 2
            length = np.maximum(b - a, 1)
            lev = np.floor(np.log2(length)).astype(int)
            width = 1 << lev
            m = np.zeros(len(S))
            for L in range(int(lev.max()) + 1 if len(lev) else 0):   # (np.unique would import numpy.ma)
                sel = lev == L
                t = table[L]
                m[sel] = np.maximum(t[np.minimum(a[sel], len(t) - 1)],
                                    t[np.minimum(b[sel] - width[sel], len(t) - 1)])
            m = np.where(b > a, m, 0.0) if n else np.zeros(len(S))
            hit = self.__dict__["_padded"] = (W, S + 2.0 * m, i, j)
        return hit

    def image(self, x) -> np.ndarray:
        """Every possible outcome (modulo the period) of the orientations ``x``.

        A point in a free cell gives that cell's outcomes; a point in a
        blocked interval may end, for each representative, anywhere between
        its outcomes at the cells before and after (monotonicity), so every
        outcome in those arcs is included.
        """
        P = self.period
        K = self.n_cells
        xs = np.mod(np.asarray(x, float).ravel(), P)
        lo2 = np.concatenate([self.lo - P, self.lo, self.lo + P])
        hi2 = np.concatenate([self.hi - P, self.hi, self.hi + P])
        c = np.searchsorted(lo2, xs, side="right") - 1
        inside = xs < hi2[c]
        ci = np.mod(c, K)
        v = self.values
        out = [self.outcomes[ci[inside]].ravel()]
        if self.across:
            for row in self.outcomes[ci[inside]]:
                a, b = float(row.min()), float(row.max())
                lifts = np.concatenate([v + P * r for r in range(int(np.floor(a / P)) - 1, int(np.ceil(b / P)) + 2)])
                out.append(lifts[(lifts >= a - SPAN_TOL) & (lifts <= b + SPAN_TOL)])
        for t in (c[~inside] - K).tolist():     # lifted index of the cell before the point
            before, after = self.lifted(t), self.lifted(t + 1)
            pairs = [(min(before), max(after))] if self.across else zip(before.tolist(), after.tolist())
            for a, b in pairs:
                lifts = np.concatenate([v + P * r for r in range(int(np.floor(a / P)) - 1,
                                                                int(np.ceil(b / P)) + 2)])
                out.append(lifts[(lifts >= a - SPAN_TOL) & (lifts <= b + SPAN_TOL)])
        allv = np.mod(np.concatenate(out), P)
        return _distinct(allv, P)


def image_arcs(m: "StepMap", a, b) -> np.ndarray:
    """Every possible outcome (modulo the period) of the arcs [a_k, b_k] (lifted, b_k >= a_k) under ``m``.

    The map is monotone, so an arc ends between its low end's lowest outcome and its high end's
    highest (an end in a blocked interval: the cell before's, the cell after's); every outcome value
    in between is taken, as for a tolerance class's map (:attr:`StepMap.across`). A point is the arc
    [x, x].

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> from feederplan.mechanics.funnels import push_function
    >>> m = step_map([push_function(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])), np.pi / 2)], np.pi)
    >>> np.degrees(image_arcs(m, [0.1], [0.2])).round(6).tolist(), np.degrees(image_arcs(m, [1.0], [1.2])).tolist()
    ([0.0], [0.0, 90.0])
    """
    P = m.period
    K = m.n_cells
    lo2 = np.concatenate([m.lo - P, m.lo, m.lo + P])
    hi2 = np.concatenate([m.hi - P, m.hi, m.hi + P])
    a = np.asarray(a, float).ravel()
    b = np.asarray(b, float).ravel()
    out = []
    v = m.values
    for x, y in zip(a.tolist(), b.tolist()):
        base = P * np.floor(x / P)
        xs, ys = x - base, y - base
        ca = int(np.searchsorted(lo2, xs, side="right")) - 1     # the cell at or before each end
        cb = int(np.searchsorted(lo2, ys, side="right")) - 1     # (ys < 2 P: arcs are short)
        lo_out = float(m.lifted(ca - K).min()) + base
        after = cb if ys < hi2[cb] else cb + 1
        hi_out = float(m.lifted(after - K).max()) + base
        lifts = np.concatenate([v + P * r for r in range(int(np.floor(lo_out / P)) - 1, int(np.ceil(hi_out / P)) + 2)])
        out.append(lifts[(lifts >= lo_out - SPAN_TOL) & (lifts <= hi_out + SPAN_TOL)])
    return _distinct(np.mod(np.concatenate(out), P), P) if out else np.zeros(0)


def cover(a, b, period: float):
    """(start, span) of the smallest arc holding the arcs [a_r, b_r] (last axis).

    Each row holds R arcs from ``a`` to ``b`` (lifted, b >= a); the result
    is the complement of the largest gap their union leaves on the circle
    (span >= period when they cover it).

    Examples
    --------
    >>> s, L = cover(np.array([[0.0, 5.5]]), np.array([[1.0, 6.5]]), 2 * np.pi)
    >>> round(float(s[0]), 3), round(float(L[0]), 3)      # from 5.5 round through 0 to 1
    (5.5, 1.783)
    """
    a = np.atleast_2d(np.asarray(a, float))
    b = np.atleast_2d(np.asarray(b, float))
    if a.shape[-1] == 1:
        return a[..., 0], (b - a)[..., 0]
    s = np.mod(a, period)
    e = s + (b - a)
    order = np.argsort(s, axis=-1)
    s = np.take_along_axis(s, order, -1)
    e = np.take_along_axis(e, order, -1)
    # two turns of the circle, so that an arc running on past the seam covers the starts after it
    R = s.shape[-1]
    s2 = np.concatenate([s, s + period], axis=-1)
    e2 = np.concatenate([e, e + period], axis=-1)
    reach = np.maximum.accumulate(e2, axis=-1)
    # the gap before each arc of the second turn, with every arc of the first one reached
    gaps = s2[..., R:] - reach[..., R - 1:2 * R - 1]
    g = np.argmax(gaps, axis=-1)
    G = np.take_along_axis(gaps, g[..., None], -1)[..., 0]
    start = np.take_along_axis(s, g[..., None], -1)[..., 0]
    return start, np.where(G > 0, period - G, np.inf)


def _distinct(v, period: float, tol: float = 1e-9) -> np.ndarray:
    v = np.sort(np.mod(np.asarray(v, float), period))
    v = np.where(v >= period - tol, 0.0, v)
    v = np.sort(v)
    if len(v) == 0:
        return v
    keep = np.concatenate([[True], np.diff(v) > tol])
    return v[keep]


def lifted_outcome(fn, x) -> np.ndarray:
    """Outcome of ``fn`` from each x, lifted next to x (the part's real turn).

    The funnel of x holds its outcome unwrapped (``orientations[j].funnel``,
    as push functions and squeeze functions give it); without orientations
    the outcome is taken inside its funnel.
    """
    b = np.asarray(fn.breakpoints, float)
    s = np.asarray(fn.stable, float)
    m = len(b)
    two_pi = 2.0 * np.pi
    x = np.asarray(x, float)
    xw = np.mod(x, two_pi)
    j = np.mod(np.searchsorted(b, xw, side="right") - 1, m)
    orients = getattr(fn, "orientations", ())
    if len(orients) == m:
        lo = np.array([o.funnel[0] for o in orients])
        phi = np.array([o.phi for o in orients])
        k = np.floor((xw - lo[j]) / two_pi)       # the lap that puts x in its unwrapped funnel
        return phi[j] + two_pi * k - xw + x
    s_l = np.where(s < b, s + two_pi, s)
    xw = np.where(xw < b[j], xw + two_pi, xw)
    return s_l[j] - xw + x


def _clusters(v, period: float, tol: float) -> tuple:
    """(members, reps): the distinct values of ``v`` modulo ``period``, sorted, and the representative of each.

    Clusters are runs of consecutive values each within ``tol`` of the run's
    first value, its representative; they start after the largest gap round
    the circle. Unlike a chain (each value within ``tol`` of the one before),
    a cluster is never wider than ``tol``: values farther apart than ``tol``
    are never one.

    Examples
    --------
    >>> m, r = _clusters(np.radians([10.0, 10.8, 11.6, 200.0]), 2 * np.pi, np.radians(1.0))
    >>> np.degrees(r).round(6).tolist()
    [10.0, 10.0, 11.6, 200.0]
    >>> m, r = _clusters(np.radians([359.6, 0.3, 90.0]), 2 * np.pi, np.radians(1.0))
    >>> np.degrees(m).round(6).tolist(), np.degrees(r).round(6).tolist()
    ([0.3, 90.0, 359.6], [359.6, 90.0, 359.6])
    """
    m = _distinct(v, period)
    n = len(m)
    if n <= 1:
        return m, m.copy()
    gaps = np.diff(np.concatenate([m, [m[0] + period]]))
    s = (int(np.argmax(gaps)) + 1) % n           # the first value after the largest gap
    lifted = np.concatenate([m[s:], m[:s] + period])
    rep = np.empty(n)
    i = 0
    while i < n:
        j = i
        while j + 1 < n and lifted[j + 1] - lifted[i] <= tol:
            j += 1
        rep[i:j + 1] = lifted[i]
        i = j + 1
    reps = np.empty(n)
    reps[(np.arange(n) + s) % n] = np.mod(rep, period)
    return m, reps


def _snap(x, members, reps, period: float, tol: float) -> np.ndarray:
    """Each (lifted) x within ``tol`` of one of ``members`` (modulo period) moved onto that member's representative.

    The move is lifted: x stays next to itself, so a non-decreasing column of
    outcomes stays non-decreasing.
    """
    x = np.asarray(x, float)
    if len(members) == 0:
        return x
    r = np.mod(x, period)
    d = np.mod(r[..., None] - members + 0.5 * period, period) - 0.5 * period
    j = np.argmin(np.abs(d), axis=-1)
    dj = np.take_along_axis(d, j[..., None], axis=-1)[..., 0]
    shift = np.mod(reps - members + 0.5 * period, period) - 0.5 * period
    return np.where(np.abs(dj) <= tol, x - dj + shift[j], x)


def step_map(functions: Sequence, period: float, blocked=None, *, label=None, merge: float = 0.0) -> Optional[StepMap]:
    """The :class:`StepMap` of an action whose outcome is the union over ``functions``.

    Parameters
    ----------
    functions : sequence
        Monotone step functions of the circle with ``breakpoints`` (ascending
        in [0, 2*pi)) and ``stable`` (the outcome of the funnel from
        breakpoint i to i + 1), such as :class:`feederplan.mechanics.funnels.PushFunction`;
        periodic with ``period``.
    period : float
        The circle's period (radians), 2*pi/k for a part of k-fold symmetry.
    blocked : (ndarray, ndarray), optional
        Closed intervals (lo, hi) where the outcome can change across the
        functions (for a friction range, the orientations the breakpoints
        sweep); default: the breakpoints of every function.
    label : object
        Stored on the result.
    merge : float
        Outcomes closer than this (radians) are one (a tolerance class
        cannot tell them apart): each is moved onto the first of its cluster,
        and a cluster is never wider than ``merge`` (:func:`_clusters`), so
        the map's ``values`` are exactly the outcomes it gives.

    Returns
    -------
    StepMap or None
        None when a function has no stable orientation (the part rolls or
        never turns), or no orientation is outside the blocked intervals.

    Examples
    --------
    The normal push of a 2 x 1 rectangle, modulo its half-turn symmetry:

    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> from feederplan.mechanics.funnels import push_function
    >>> p = push_function(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])), np.pi / 2)
    >>> m = step_map([p], np.pi)
    >>> np.degrees(m.lo).round(2).tolist(), np.degrees(m.hi).round(2).tolist()
    ([63.43, 116.57], [116.57, 243.43])
    >>> np.degrees(m.outcomes[:, 0]).round(2).tolist()
    [90.0, 180.0]
    """
    functions = list(functions)
    if not functions or any(len(f.stable) == 0 for f in functions):
        return None
    if blocked is None:
        b = np.concatenate([np.asarray(f.breakpoints, float) for f in functions])
        blocked = (b, b)
    lo, hi = free_gaps(blocked[0], blocked[1], period)
    if len(lo) == 0:
        return None
    mid = 0.5 * (lo + hi)
    outs = np.column_stack([lifted_outcome(f, mid) for f in functions])
    stable = np.concatenate([np.asarray(f.stable, float) for f in functions])
    if merge > 0:       # every outcome onto its cluster's first: the map's values are exactly what it sends to
        members, reps = _clusters(stable, period, merge)
        outs = _snap(outs, members, reps, period, merge)
        values = _distinct(reps, period)
    else:
        values = _distinct(stable, period)
    return StepMap(period=float(period), lo=lo, hi=hi, outcomes=outs, values=values, label=label)


@dataclass(frozen=True)
class FreeStep:
    """One step of a free plan (radians).

    Attributes
    ----------
    alpha : float
        Rotation of the part relative to the action's frame before the step.
    label : object
        The action (the :attr:`StepMap.label`).
    margin : float
        Distance from the arc's ends to the blocked intervals (inf for the first step).
    orientations : ndarray
        The orientations the part may be in after the step (modulo the period).
    """

    alpha: float
    label: Any
    margin: float
    orientations: np.ndarray


@dataclass(frozen=True)
class FreePlan:
    """A shortest free plan and the widest-arc chain that proves its length.

    Attributes
    ----------
    steps : tuple of FreeStep
    margin : float
        Smallest step margin (radians; inf for one step).
    chain : tuple of float
        ``A_1, A_2, ...``: the widest spans 1, 2, ... steps collapse with the
        plan's margin (radians).
    """

    steps: tuple
    margin: float
    chain: tuple

    @property
    def length(self) -> int:
        return len(self.steps)


class _Front:
    """The runs of every action as a Pareto front: widest W for an image span <= S (with the pads of
    a tolerance class's rests, :meth:`StepMap.padded_runs`, when ``padded``)."""

    def __init__(self, maps, padded: bool = False):
        Ws, Ss, who = [], [], []
        for k, m in enumerate(maps):
            W, S, i, j = m.padded_runs() if padded else m.runs()
            Ws.append(W)
            Ss.append(S)
            who.append(np.column_stack([np.full(len(W), k), i, j]))
        W = np.concatenate(Ws) if Ws else np.zeros(0)
        S = np.concatenate(Ss) if Ss else np.zeros(0)
        who = np.concatenate(who) if who else np.zeros((0, 3), int)
        order = np.lexsort((-W, S))
        W, S, who = W[order], S[order], who[order]
        best = np.maximum.accumulate(W) if len(W) else W
        keep = np.concatenate([[True], best[1:] > best[:-1]]) if len(W) else np.zeros(0, bool)
        self.S = S[keep].tolist()
        self.W = W[keep].tolist()
        self.who = [tuple(int(v) for v in r) for r in who[keep]]

    def widest(self, s_max: float):
        """(W, (map, i, j)) of the widest run whose image span is at most s_max, or None."""
        k = bisect_right(self.S, s_max + SPAN_TOL) - 1
        if k < 0:
            return None
        return self.W[k], self.who[k]


def _chain(front: _Front, margin: float, target: float, limit: Optional[int], final_span: float = 0.0,
           last: Optional[_Front] = None):
    """A_1.. until A_k >= target (returns k), a fixed point or ``limit`` steps; A_0 is ``final_span``
    (the arc the plan may end in: a point, unless told otherwise). ``last`` is the front of the last
    step (whose image is the final orientation, with no pad), ``front`` that of the steps before."""
    A = [float(final_span)]
    while True:
        if target <= A[-1] + SPAN_TOL:
            return len(A) - 1, A
        if limit is not None and len(A) - 1 >= limit:
            return None, A
        w = (last if last is not None and len(A) == 1 else front).widest(A[-1])
        nxt = -np.inf if w is None else w[0] - 2.0 * margin
        if nxt <= A[-1] + SPAN_TOL:
            return None, A          # the chain has stopped growing: it never grows again
        A.append(nxt)


def widest_margin(maps: Sequence[StepMap], length: int) -> float:
    """The largest margin (radians) of a free plan of at most ``length`` steps (0 if there is none).

    Any plan whose steps are these actions with constrained shifts (conveyor
    fences) is also a free plan, so this bounds its margin from above.
    """
    maps = [m for m in maps if m is not None]
    if not maps or length <= 1:
        return 0.0 if not maps else 0.5 * maps[0].period
    front = _Front(maps)
    L1 = min(m.first_span for m in maps)
    good, bad = 0.0, 0.5 * maps[0].period
    if _chain(front, MARGIN_EPS, L1, length - 1)[0] is None:
        return 0.0
    for _ in range(MARGIN_BISECTIONS):
        mid = 0.5 * (good + bad)
        if _chain(front, mid, L1, length - 1)[0] is not None:
            good = mid
        else:
            bad = mid
        if bad - good <= BISECTION_TOL:
            break
    return bad


@dataclass(frozen=True)
class PlanLength:
    """The length of a shortest plan, found without building the plan.

    Attributes
    ----------
    length : int
        Steps of the shortest plan.
    explored : int
        How much the search looked at: chain links (free plans) or
        (arc, side, offsets) pieces (fence designs).
    """

    length: int
    explored: int


def free_length(maps: Sequence[StepMap], *, min_margin: float = 0.0) -> PlanLength:
    """The length of the shortest free plan (no margin search, no steps).

    Raises NoPlanError as :func:`free_plan` does.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> from feederplan.mechanics.funnels import push_function
    >>> p = push_function(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])), np.pi / 2)
    >>> free_length([step_map([p], np.pi)]).length
    2
    """
    return free_plan(maps, min_margin=min_margin, lengths_only=True)


def free_plan(maps: Sequence[StepMap], first: Optional[Sequence[StepMap]] = None, *,
              min_margin: float = 0.0, max_length: Optional[int] = None,
              lengths_only: bool = False, final_span: float = 0.0):
    """The shortest plan of freely rotated actions, with the largest smallest margin.

    Parameters
    ----------
    maps : sequence of StepMap
        The actions a step after the first may take (all of one period).
    first : sequence of StepMap, optional
        The actions the first step may take (default ``maps``). Earlier
        actions are preferred where several give the same length and margin.
    min_margin : float
        Smallest margin (radians) every step after the first must keep.
    max_length : int, optional
        Longest plan wanted; None for no limit (the optimum decides).
    lengths_only : bool
        Skip the margin search and return only the length
        (:class:`PlanLength`; :func:`free_length` says it shorter).
    final_span : float
        The plan may end in an arc this wide (radians) rather than one
        orientation: the chain starts at A_0 = ``final_span``. For several
        parts planned at once, whose copies of one rest lie that close.

    Returns
    -------
    FreePlan, or PlanLength with ``lengths_only``

    Raises
    ------
    NoPlanError
        ``reason="stuck"`` when no plan exists (a proof: the chain of widest
        arcs stopped growing before it held the first action's outcomes),
        ``reason="length"`` when the shortest plan is longer than
        ``max_length`` (the message gives its length).

    Examples
    --------
    The 2 x 1 rectangle under normal pushes: two pushes orient it up to its
    half-turn symmetry.

    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> from feederplan.mechanics.funnels import push_function
    >>> p = push_function(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])), np.pi / 2)
    >>> plan = free_plan([step_map([p], np.pi)])
    >>> plan.length, round(float(np.degrees(plan.margin)), 3)
    (2, 18.435)
    """
    maps = [m for m in maps if m is not None]
    first = maps if first is None else [m for m in first if m is not None]
    if not first:
        raise NoPlanError("no admissible action has a stable orientation", reason="rolls")
    period = first[0].period
    padded = any(m.pads is not None for m in maps + first)
    last = _Front(maps)
    front = _Front(maps, padded=True) if padded else last
    raw = [m.first_span for m in first]
    spans = [m.first_span_padded for m in first]    # what a step after the first must hold
    L1 = min(spans)
    floor = max(float(min_margin), MARGIN_EPS)
    one = min(raw) <= final_span + SPAN_TOL          # one step orients the part (its rest needs no pad)

    def length_at(m, limit):
        if one:
            return 1, [float(final_span)]
        k, A = _chain(front, m, L1, limit, final_span, last)
        return (None if k is None else k + 1), A

    n, A = length_at(floor, None)
    if n is None:
        widest = A[-1]
        safe = (f" while keeping {np.degrees(min_margin):g} deg from every funnel boundary"
                if min_margin > 0 else "")
        raise NoPlanError(
            f"no plan exists: the widest arc of orientations any sequence of steps can collapse{safe} "
            f"spans {np.degrees(max(widest, 0.0)):.3f} deg, but the first step leaves the part in an arc "
            f"of {np.degrees(L1):.3f} deg (of a {np.degrees(period):g} deg period)", reason="stuck")
    if max_length is not None and n > max_length:
        steps = "step" if max_length == 1 else "steps"
        raise NoPlanError(f"no plan of at most {max_length} {steps} (the shortest has {n})", reason="length")
    if lengths_only:
        return PlanLength(length=n, explored=len(A) - 1)
    # the largest margin that keeps the length
    good, bad = floor, 0.5 * period
    if n > 1:
        for _ in range(MARGIN_BISECTIONS):
            mid = 0.5 * (good + bad)
            if length_at(mid, n - 1)[0] == n:
                good = mid
            else:
                bad = mid
            if bad - good <= BISECTION_TOL:
                break
    m = good
    _, A = length_at(m, n - 1)
    # build forward: the first action that fits, in the caller's order of preference
    f1 = next(k for k, s in enumerate(raw if n == 1 else spans) if s <= A[n - 1] + SPAN_TOL)
    X = first[f1].values
    made = first[f1]                # the map whose outcomes X are (their pads)
    steps = [FreeStep(0.0, first[f1].label, np.inf, X)]
    for t in range(1, n):
        x0, L = made.padded(X)
        W, (k, i, j) = (last if t == n - 1 else front).widest(A[n - 1 - t])
        sm = maps[k]
        margin = 0.5 * (W - L)
        alpha = float(np.mod(sm.lo[i] + margin - x0, period))
        if made.pads is None:
            X = sm.image(X + alpha)
        else:                       # the parts of the class rest within their pads of X
            p = made.pad_of(X)
            X = image_arcs(sm, X + alpha - p, X + alpha + p)
        made = sm
        steps.append(FreeStep(alpha, sm.label, float(margin), X))
    if len(X) != 1 and span_of(X, period)[1] > final_span + SPAN_TOL:
        raise InternalError("the arc plan does not end in one orientation")
    margin = min((s.margin for s in steps[1:]), default=np.inf)
    return FreePlan(steps=tuple(steps), margin=float(margin), chain=tuple(A[1:]))
