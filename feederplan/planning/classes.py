"""The step map of a push for every part of a tolerance class, from its bounds (polygons).

A part M of the class (docs/tolerance.md, "The argument") has the planned part's knots (hull
edges lying flat), each turned by at most its edge's tilt o_j, and its vote curve on each piece
within the piece's contact turn d_v of the planned one; at a knot, the values psi takes at the
edge's two ends move by their own slack (the end's turn and the edge's tilt). For a push whose
effective direction tau runs over [t0, t1] (one friction value, or a range) that decides, for
every part and every tau at once:

* **where M's turning sense is sure.** Inside a piece, psi_M > tau wherever the planned psi lies
  above t1 + d_v, and psi_M < tau below t0 - d_v: the orientations in between (the sweep of the
  divergent boundary) are blocked. Near a knot whose stability is not sure (below), the window of
  its tilt is blocked too.
* **which knots stop M.** Arriving from below (turning anticlockwise, psi above tau), M stops at
  knot j iff its psi at the edge's left end lies below tau: surely when psi_left + s_left < t0,
  never when psi_left - s_left > t1, and *maybe* in between. Arriving from above, M stops iff psi
  at the right end lies above tau (psi_right - s_right > t1 surely, psi_right + s_right < t0 never).
  Passing a knot, psi stays on the side it came from, so nothing else can stop M on the way.

So from an orientation of a free cell, M ends at a knot between the first possible stop in its
turning sense and the first sure one: the map's two outcome columns, and the class may end at any
possible rest between them (:attr:`~feederplan.planning.arcs.StepMap.across`). Each rest carries the
tilt of its edge as its pad: how far a part of the class rests off it, and so enters the next step
(:attr:`~feederplan.planning.arcs.StepMap.pads`). Where no sure stop is met within a turn, a part
may roll: no map.

The construction is the bounds' argument applied in one place; the independent check of it is
:mod:`feederplan.testing.adversary`, which shares no code with it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..mechanics.vote import VoteCurve
from ..tolerances import CRITICAL_TAU_TOL
from .arcs import StepMap, free_gaps

__all__ = ["class_step_map", "knot_bounds"]

TWO_PI = 2.0 * np.pi


def knot_bounds(vote: VoteCurve, bounds) -> tuple:
    """(tilt, left, right, turn) arrays aligned with ``vote``'s knots, from ``bounds.flats``.

    Each knot of a polygon's vote curve is the flat orientation of a hull edge; the edge's entry
    gives its tilt, the slacks of psi at its left (``vote.psi_plus``) and right (``vote.psi_minus``)
    ends, and the contact turn on the piece that starts there. A knot no entry matches takes the
    largest of each (conservative).
    """
    fl = np.asarray(bounds.flats, dtype=float).reshape(-1, 5)
    phi = np.asarray(vote.phi, dtype=float)
    if len(fl) == 0:
        big = np.full(len(phi), float(bounds.tau))
        return np.full(len(phi), float(bounds.orientation)), big, big, np.full(len(phi), float(bounds.direction))
    d = np.abs(np.mod(phi[:, None] - fl[None, :, 0] + np.pi, TWO_PI) - np.pi)
    j = np.argmin(d, axis=1)
    hit = d[np.arange(len(phi)), j] <= 1e-7
    pick = fl[j]
    worst = fl.max(axis=0)
    pick = np.where(hit[:, None], pick, worst[None, :])
    return pick[:, 1], pick[:, 2], pick[:, 3], pick[:, 4]


def class_step_map(vote: VoteCurve, period: float, t0: float, t1: float, bounds, label=None, *,
                   grow: bool = False) -> StepMap | None:
    """The :class:`~feederplan.planning.arcs.StepMap` of a push with tau in [t0, t1] for every part
    of the class ``bounds`` bounds (see the module docstring); None where a part may roll.

    With ``grow`` the rests carry no pads; instead every blocked interval grows by the largest
    (``bounds.orientation``), for a search that takes no pads (the conveyor's fences).

    Examples
    --------
    The 2 x 1 rectangle's normal push for a class of 0.01: two rests modulo its half turn, each
    padded by its edge's tilt, and its blocked intervals a hair wider than the exact breakpoints.

    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.geometry.tolerance import Tolerance, tolerant_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> tp = tolerant_part(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]), Tolerance(0.01, 0.01))
    >>> m = class_step_map(vote_curve(tp.part), np.pi, np.pi / 2, np.pi / 2, tp.bounds)
    >>> np.degrees(m.values).round(3).tolist(), np.degrees(m.pads).round(3).tolist()
    ([0.0, 90.0], [0.573, 1.146])
    >>> np.degrees(m.lo).round(2).tolist()
    [64.46, 117.59]
    """
    if not vote.exact:
        raise ValueError("class_step_map: the class's map needs a polygon hull (vote.exact)")
    return _class_map(vote, float(period), float(t0), float(t1), bounds, label, bool(grow))


@lru_cache(maxsize=4096)
def _class_map(vote, period, t0, t1, bounds, label, grow):
    phi = np.asarray(vote.phi, dtype=float)
    n = len(phi)
    tilt, s_left, s_right, turn = knot_bounds(vote, bounds)
    lo_psi = np.asarray(vote.psi_plus, dtype=float)        # psi just above knot k: the edge's left end
    hi_psi = np.asarray(vote.psi_minus, dtype=float)       # just below: its right end
    eps = CRITICAL_TAU_TOL
    # arriving from below (anticlockwise): stop iff psi(left end) < tau
    up_sure = lo_psi + s_left < t0 - eps
    up_never = lo_psi - s_left > t1 + eps
    # arriving from above (clockwise): stop iff psi(right end) > tau
    down_sure = hi_psi - s_right > t1 + eps
    down_never = hi_psi + s_right < t0 - eps
    possible = ~up_never & ~down_never
    if not possible.any() or not up_sure.any() or not down_sure.any():
        return None                                        # some part may roll, or has no rest at all
    # blocked: each piece's sweep (psi within its contact's turn of [t0, t1]) ...
    L = np.diff(np.append(phi, phi[0] + TWO_PI))
    a = lo_psi
    b = np.roll(hi_psi, -1)
    lo_t = np.maximum(t0 - turn, a)
    hi_t = np.minimum(t1 + turn, b)
    sweep = (lo_t <= hi_t) & (b > a)
    scale = np.where(b > a, L / np.where(b > a, b - a, 1.0), 0.0)
    blo = phi[sweep] + (lo_t[sweep] - a[sweep]) * scale[sweep]
    bhi = phi[sweep] + (hi_t[sweep] - a[sweep]) * scale[sweep]
    # ... and the tilt window of every knot whose stop is not sure from one side or the other
    unsure = (~up_sure & ~up_never) | (~down_sure & ~down_never)
    wlo, whi = phi[unsure] - tilt[unsure], phi[unsure] + tilt[unsure]
    g = float(bounds.orientation) if grow else 0.0
    cl, ch = free_gaps(np.concatenate([blo, wlo]) - g, np.concatenate([bhi, whi]) + g, period)
    if len(cl) == 0:
        return None
    mid = 0.5 * (cl + ch)
    # the turning sense at each cell's middle: the piece it lies on (a certain rest's window: its knot)
    x = np.mod(mid, TWO_PI)
    k = np.searchsorted(phi, x, side="right") - 1           # the piece (knot k's, or the last's, wrapped)
    base = np.where(k < 0, phi[-1] - TWO_PI, phi[np.maximum(k, 0)])
    k = np.mod(k, n)
    psi = lo_psi[k] + (x - base)
    up = psi > 0.5 * (t0 + t1)
    # the first possible and first sure stop above (up) or below (down) each middle, lifted
    idx = np.arange(3 * n)
    ph3 = np.concatenate([phi - TWO_PI, phi, phi + TWO_PI])
    start = np.searchsorted(ph3, x, side="right")          # first knot above x in the tiled list

    def first_at_or_after(mask):
        m3 = np.tile(mask, 3)
        nxt = np.where(m3, idx, 3 * n)
        nxt = np.minimum.accumulate(nxt[::-1])[::-1]
        return np.append(nxt, 3 * n)

    def last_at_or_before(mask):
        m3 = np.tile(mask, 3)
        prv = np.where(m3, idx, -1)
        return np.maximum.accumulate(prv)

    up_first = first_at_or_after(possible & ~up_never)
    up_last = first_at_or_after(up_sure)
    dn_first = last_at_or_before(possible & ~down_never)
    dn_last = last_at_or_before(down_sure)
    ph3x = np.append(ph3, np.inf)
    lo_up, hi_up = ph3x[up_first[start]], ph3x[up_last[start]]
    below = start - 1
    hi_dn = ph3[np.maximum(dn_first[below], 0)]
    lo_dn = ph3[np.maximum(dn_last[below], 0)]
    low = np.where(up, lo_up, lo_dn) - x + mid
    high = np.where(up, hi_up, hi_dn) - x + mid
    if not np.all(np.isfinite(low) & np.isfinite(high)) or np.any(high - low >= period):
        return None
    # every part's push function is monotone: it ends from a cell no lower than from any cell before
    # (nor higher than from any after), so each bound tightens by the others' (two laps for the seam)
    K = len(mid)
    low2 = np.maximum.accumulate(np.concatenate([low - period, low]))[K:]
    high2 = np.minimum.accumulate(np.concatenate([high, high + period])[::-1])[::-1][:K]
    low, high = np.maximum(low, low2), np.minimum(high, high2)
    if np.any(high < low - 1e-12):
        return None
    outcomes = np.column_stack([low, high])
    values = np.sort(np.mod(phi[possible], period))
    keep = np.concatenate([[True], np.diff(values) > 1e-9]) if len(values) else np.zeros(0, bool)
    values = values[keep]
    if len(values) > 1 and values[-1] >= period - 1e-9:
        values = values[:-1]
    pads = None if grow else bounds.pad_at(values, period)
    return StepMap(period=float(period), lo=cl, hi=ch, outcomes=outcomes, values=values, label=label,
                   across=True, pads=pads)
