"""Funnel bitmaps and the bitmap planner of the design card, on arcs of cells.

A push function sampled on a grid of orientation cells is a *funnel bitmap*:
for every cell, the cells its orientations can end in. An action is a
shifted copy of a funnel bitmap and a plan is a composition of shifted
copies (the seed paper's proposal, section 5). This module is feederplan's
second, independent planner: it uses only the push functions
(:func:`feederplan.mechanics.funnels.push_function`), the part, its vote curve and the
feeder settings, and shares no code with the exact planner.

Arcs of cells
-------------
A push function is a monotone step function of the circle, so its funnel
bitmap is monotone too: lifted to the real line, the first and last target
cells of a cell are nondecreasing in the cell. An arc of cells (start cell,
number of cells) therefore maps to an arc of cells, and the state of a plan
is always one arc: a search over arcs is polynomial where a search over sets
of cells is exponential. Everything is done modulo the part's symmetry
period, which is a whole number ``P`` of cells.

* Free pushes (Goldberg [2]_, backwards): let A_k be the number of cells of
  the widest arc that at most k pushes collapse to one stable orientation.
  A_1 is the widest arc of cells inside one funnel; A_(k+1) is the widest
  arc that one push (any grid shift, any push direction of the grid) maps
  into an arc of at most A_k cells. The first push leaves the arc that
  covers its stable cells; the plan has k + 1 pushes for the first k whose
  A_k holds it. The chain is computed with one ``searchsorted`` over all
  (direction, start cell) pairs per step; the actions are rebuilt forwards.
  When A_k stops growing it never grows again: no plan exists on the grid.
* Conveyor fences (Berretty et al. [3]_): a state is an arc of cells relative
  to the last fence, that fence's side and its angle on a beta grid of whole
  cells. Fence angles couple consecutive shifts, but only through the part's
  world orientation omega = phi + o (o = pi - beta left, beta right): two
  states with the same arc in world cells and the same side have the same
  successors, so they are one state, and a smaller arc with the same start
  dominates a larger one. The search is breadth-first over levels, keeping
  per side and world start cell the smallest arc seen, vectorised over
  states x beta grid; a state no better than one seen at a lower depth is
  not expanded again, and when no new state appears no plan exists.

Soundness
---------
A cell is a closed interval of orientations. Its image is the set of
stable orientations of *every* funnel that meets the cell, for every tau
the action can have: a cell holding a funnel breakpoint maps to the targets
of both neighbouring funnels. For a friction range the map is the union
over taus sampled so finely that a breakpoint moves less than half a cell
between samples (with the critical taus of the vote curve and both sides of
each), and cells a faster breakpoint sweeps map to the whole sweep. So the
arc of cells of a state always contains the true orientations, shifts by
whole cells keep them in their cells, and the last step requires one stable
orientation (not one cell): every bitmap plan is a true plan, and its length
is at least the exact optimum. Conversely an exact *arc* plan whose margins
exceed about two cells survives rounding its shifts to the grid (each arc
grows by at most a cell at each end), so then the lengths are equal.

Arcs against sets: the true state is a finite set of stable orientations.
A plan that collapses the cyclic set of stable orientations left by the
first step takes exactly one of its gaps round the circle (a monotone map
of degree one), so the arc that opens at that gap collapses too. For free
pushes the smallest such arc is the best; for fences, whose shifts are
bounded, another gap can be the one: the bundled trapezoid at mu = 0 needs 4
fences from the arc that opens at a smaller gap and 5 from the smallest
arc. The fence search therefore starts from every gap.

References
----------
.. [1] The seed paper, section 5 ("representing PSDs as bitmaps ... and
   shifting more than one copy relative to each other").
.. [2] K. Y. Goldberg, "Orienting polygonal parts without sensors",
   Algorithmica 10, 1993.
.. [3] R.-P. Berretty, K. Goldberg, M. H. Overmars and A. F. van der Stappen,
   "Computing fence designs for orienting parts", Computational Geometry 10, 1998.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import ConfigError, NoPlanError
from ..geometry.part import Part
from ..mechanics.friction import Friction
from ..mechanics.funnels import PushFunction, push_function
from ..mechanics.vote import TWO_PI, VoteCurve, vote_curve
from ..tolerances import CRITICAL_TAU_TOL, ORIENT_TOL
from .belt import TAIL_END
from .feeder import FeederSpec

__all__ = ["FunnelBitmap", "funnel_bitmap", "bitmap_plan", "BitmapPlan", "RESOLUTION"]

#: Default grid cell (radians).
RESOLUTION = np.radians(0.5)
#: Default step of the push-direction grid (radians).
TAU_STEP = np.radians(0.5)
#: A cell is widened by this (radians) on both sides when finding the funnels it meets.
CELL_SLACK = 1e-9
#: Most tau samples of one action over a friction range; faster breakpoints sweep.
MAX_TAU_SAMPLES = 2000


@dataclass(frozen=True)
class FunnelBitmap:
    """A push function (or the union of several) on a grid of orientation cells.

    Attributes
    ----------
    phi : ndarray, shape (n,)
        Cell centres (radians) over [0, 2*pi); cell i is [i h, (i+1) h],
        h = 2*pi/n.
    target : ndarray of int, shape (n,)
        The cell of the stable orientation each centre ends at (first tau);
        -1 where the part rolls.
    first, last : ndarray of int, shape (n,)
        First and last target cell, lifted (``first <= last``; values
        outside [0, n) stand for the neighbouring laps), of the funnels that
        meet the closed cell for any of the taus: a cell that holds a funnel
        breakpoint maps to both neighbours. -1 where the part rolls.
    taus : tuple of float
        The effective force directions (radians) whose union this is.
    """

    phi: np.ndarray
    target: np.ndarray
    first: np.ndarray
    last: np.ndarray
    taus: tuple

    @property
    def n(self) -> int:
        return len(self.phi)

    @property
    def tau(self) -> float:
        return self.taus[0]

    @property
    def ambiguous(self) -> np.ndarray:
        """Cells whose orientations do not all end in one cell."""
        return self.first != self.last


def _lifted_stable(p: PushFunction):
    """Stable orientations lifted so that breakpoints[i] < s[i] < breakpoints[i+1]."""
    s = p.stable.copy()
    return np.where(s < p.breakpoints, s + TWO_PI, s)


def _funnel_index(p: PushFunction, x: np.ndarray) -> np.ndarray:
    """Lifted index of the funnel holding each real x (funnel i + m*lap)."""
    b = p.breakpoints
    lap = np.floor(x / TWO_PI)
    j = np.searchsorted(b, x - lap * TWO_PI, side="right") - 1
    return j + len(b) * lap.astype(np.int64)


def _cell_funnels(p: PushFunction, n: int):
    """Lifted indices of the first and last funnels meeting each closed cell."""
    h = TWO_PI / n
    edges = np.arange(n + 1) * h
    return _funnel_index(p, edges[:-1] - CELL_SLACK), _funnel_index(p, edges[1:] + CELL_SLACK)


def _lifted_values(per_funnel: np.ndarray, lap_step: int, j: np.ndarray) -> np.ndarray:
    """per_funnel[j mod m] + lap_step * (j div m), for lifted funnel indices j."""
    m = len(per_funnel)
    return per_funnel[j % m] + lap_step * (j // m)


def funnel_bitmap(vote: VoteCurve, tau, n: int) -> FunnelBitmap:
    """The sound funnel bitmap of ``tau`` (one value or several, united) on ``n`` cells.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> fb = funnel_bitmap(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])), np.pi / 2, 8)
    >>> fb.target.tolist()      # cells of 45 deg: 0 -> 0, 1 (67.5) -> 2 (90), ...
    [0, 2, 2, 4, 4, 6, 6, 0]
    >>> fb.first.tolist()       # cell 1 [45, 90] holds the breakpoint 63.4 deg: 0 and 90
    [0, 0, 2, 4, 4, 4, 6, 8]
    >>> fb.last.tolist()        # lifted: 8 is cell 0 of the next lap
    [0, 2, 4, 4, 4, 6, 8, 8]
    """
    taus = tuple(float(t) for t in np.atleast_1d(tau))
    h = TWO_PI / n
    phi = (np.arange(n) + 0.5) * h
    first = last = target = None
    for t in taus:
        p = push_function(vote, t)
        if len(p.stable) == 0:
            none = np.full(n, -1)
            return FunnelBitmap(phi, none, none, none, taus)
        cells = np.floor(_lifted_stable(p) / h + 1e-12).astype(np.int64)
        jf, jl = _cell_funnels(p, n)
        f, g = _lifted_values(cells, n, jf), _lifted_values(cells, n, jl)
        if first is None:
            first, last = f, g
            target = np.floor(p(phi) / h + 1e-9).astype(int) % n
        else:
            first, last = np.minimum(first, f), np.maximum(last, g)
    return FunnelBitmap(phi, target, first, last, taus)


@dataclass(frozen=True)
class BitmapPlan:
    """A plan found on the grid.

    Attributes
    ----------
    length : int
        Number of steps.
    model : {"push", "conveyor"}
    actions : tuple
        Push: (alpha, delta) per step (radians; the first alpha is 0).
        Conveyor: (side, beta) per fence (beta in radians).
    final_cell : int
        Cell (modulo the period, ``resolution`` wide) of the final orientation.
    resolution : float
        Grid cell (radians).
    final : float
        The final orientation relative to the last fence (radians, modulo the
        symmetry period): the exact stable orientation the plan ends in.
    """

    length: int
    model: str
    actions: tuple
    final_cell: int
    resolution: float
    final: float = np.nan


@dataclass(frozen=True, eq=False)
class _ActionMap:
    """An action's sound cell map modulo the period, lifted over 3 periods.

    ``lo[c]``/``hi[c]``: first/last target cell of cell c (c in [0, 3P));
    ``lo_id``/``hi_id``: the same in stable-orientation ids, where id
    q*m + r is ``table[r] + q*period``.
    """

    lo: np.ndarray
    hi: np.ndarray
    lo_id: np.ndarray
    hi_id: np.ndarray
    table: np.ndarray      # distinct stable orientations modulo the period (radians)
    cells: np.ndarray      # their cells, sorted, in [0, P)
    taus: tuple

    def key(self):
        P = len(self.lo) // 3
        return (self.lo[:P].tobytes(), self.hi[:P].tobytes(),
                self.lo_id[:P].tobytes(), self.hi_id[:P].tobytes())

    def first_arc(self):
        """(start, count) of the smallest arc of cells covering every stable cell."""
        starts, counts = self.first_arcs()
        i = int(np.argmin(counts))
        return int(starts[i]), int(counts[i])

    def first_arcs(self):
        """(starts, counts): the arc of cells covering every stable cell that opens at each gap.

        A plan that collapses the cyclic set of stable cells takes exactly
        one of its gaps round the circle (a monotone map of degree one), so
        the arc that opens at that gap collapses: for fences, whose shifts
        are not free, every gap must be tried.
        """
        P = len(self.lo) // 3
        c = np.asarray(self.cells)
        if len(self.table) == 1:
            return np.array([int(c[0])]), np.array([1])
        gaps = np.diff(np.append(c, c[0] + P))
        return np.roll(c, -1).astype(int), (P - gaps + 1).astype(int)


def _id_table(stables, period: float):
    v = np.sort(np.concatenate([np.mod(s, period) for s in stables]))
    v = np.where(v >= period - ORIENT_TOL, 0.0, v)
    v = np.sort(v)
    keep = np.concatenate([[True], np.diff(v) > ORIENT_TOL])
    return v[keep]


def _ids(s: np.ndarray, table: np.ndarray, period: float) -> np.ndarray:
    """Lifted ids of stable orientations s (radians, any lap)."""
    m = len(table)
    q = np.floor((s + ORIENT_TOL) / period)
    v = s - q * period
    r = np.searchsorted(table, v - 2 * ORIENT_TOL)
    r = np.minimum(r, m - 1)
    return q.astype(np.int64) * m + r


def _action_map(vote: VoteCurve, taus, k: int, P: int, sweeps=()):
    """The union over ``taus`` of the sound cell maps, reduced modulo the period.

    Returns None when the part rolls (or never turns) for one of the taus.
    """
    n = k * P
    h = TWO_PI / n
    period = TWO_PI / k
    pfs = [push_function(vote, float(t)) for t in taus]
    if any(len(p.stable) == 0 for p in pfs):
        return None
    table = _id_table([p.stable for p in pfs], period)
    m = len(table)
    lo = hi = lo_id = hi_id = None
    cells_all = []
    for p in pfs:
        s = _lifted_stable(p)
        cells = np.floor(s / h + 1e-12).astype(np.int64)
        ids = _ids(s, table, period)
        cells_all.append(np.mod(cells, P))
        jf, jl = _cell_funnels(p, n)
        f, g = _lifted_values(cells, n, jf), _lifted_values(cells, n, jl)
        fi, gi = _lifted_values(ids, k * m, jf), _lifted_values(ids, k * m, jl)
        if lo is None:
            lo, hi, lo_id, hi_id = f, g, fi, gi
        else:
            lo, hi = np.minimum(lo, f), np.maximum(hi, g)
            lo_id, hi_id = np.minimum(lo_id, fi), np.maximum(hi_id, gi)
    # cells swept by a breakpoint faster than the sampling follows: the whole sweep
    for c0, c1 in sweeps:
        idx = np.arange(c0, c1 + 1)
        i0, i1 = idx % n, (c1 % n)
        lap0, lap1 = (idx // n), (c1 // n)
        lo[i0] = np.minimum(lo[i0], lo[c0 % n] + n * (c0 // n - lap0))
        hi[i0] = np.maximum(hi[i0], hi[i1] + n * (lap1 - lap0))
        lo_id[i0] = np.minimum(lo_id[i0], lo_id[c0 % n] + k * m * (c0 // n - lap0))
        hi_id[i0] = np.maximum(hi_id[i0], hi_id[i1] + k * m * (lap1 - lap0))
    # modulo the period: the union of the k copies
    q = np.arange(k)[:, None]
    red = lambda a, step, f: f((a.reshape(k, P) - q * step), axis=0)  # noqa: E731
    lo, hi = red(lo, P, np.min), red(hi, P, np.max)
    lo_id, hi_id = red(lo_id, m, np.min), red(hi_id, m, np.max)
    lift = lambda a, step: np.concatenate([a, a + step, a + 2 * step])  # noqa: E731
    return _ActionMap(lift(lo, P), lift(hi, P), lift(lo_id, m), lift(hi_id, m), table,
                      np.unique(np.concatenate(cells_all)), tuple(float(t) for t in taus))


def _extrema(vote: VoteCurve) -> np.ndarray:
    """The critical taus: extrema of psi (radians, sorted, distinct)."""
    return np.unique(np.round(vote.extrema(), 12))


def _tau_samples(vote: VoteCurve, ext: np.ndarray, t0: float, t1: float, h: float):
    """Taus covering [t0, t1] for a union map, and the sweeps the sampling misses.

    Returns (taus, sweeps): a grid on which a breakpoint moves less than half a
    cell between neighbours (at most ``MAX_TAU_SAMPLES``), every critical tau
    (an extremum of psi) taken on both sides and the middle of every
    topology cell; ``sweeps`` are (c0, c1) cell ranges (unwrapped) of the
    breakpoints the grid follows too coarsely.
    """
    if len(ext) and np.min(np.abs(ext - t0)) <= CRITICAL_TAU_TOL:
        t0 -= 2 * CRITICAL_TAU_TOL
    if len(ext) and np.min(np.abs(ext - t1)) <= CRITICAL_TAU_TOL:
        t1 += 2 * CRITICAL_TAU_TOL
    if t1 - t0 <= 1e-15:
        return [t0], []
    a = vote.psi_plus
    b = np.roll(vote.psi_minus, -1)
    L = vote.lengths
    rising = (b > a) & (a < t1) & (b > t0)
    speed = L[rising] / (b[rising] - a[rising])
    vmax = float(speed.max()) if len(speed) else 0.0
    k = int(np.ceil((t1 - t0) * vmax / (0.5 * h))) if vmax > 0 else 1
    k = max(1, min(k, MAX_TAU_SAMPLES))
    step = (t1 - t0) / k
    inner = ext[(ext > t0) & (ext < t1)]
    cuts = np.concatenate([[t0], inner, [t1]])
    taus = np.concatenate([np.linspace(t0, t1, k + 1), 0.5 * (cuts[:-1] + cuts[1:]),
                           inner - 2 * CRITICAL_TAU_TOL, inner + 2 * CRITICAL_TAU_TOL])
    taus = np.unique(taus[(taus >= t0) & (taus <= t1)])
    sweeps = []
    fast = np.nonzero(rising)[0][speed * step > 0.5 * h]
    for i in fast:
        x0 = vote.phi[i] + (max(t0, a[i]) - a[i]) * L[i] / (b[i] - a[i])
        x1 = vote.phi[i] + (min(t1, b[i]) - a[i]) * L[i] / (b[i] - a[i])
        sweeps.append((int(np.floor(x0 / h)) - 1, int(np.floor(x1 / h)) + 1))
    return list(taus), sweeps


def _grid(part: Part, resolution: float):
    """Cells per period P (pi a whole number of cells) and cell width h."""
    k = part.symmetry
    P = max(2, int(round(part.period / resolution)))
    if (k * P) % 2:
        P += 1
    return k, P, TWO_PI / (k * P)


def _stack(maps, attr, width):
    return np.stack([getattr(mp, attr)[:width] for mp in maps])


class _Widest:
    """Widest arcs, all (map, start cell) pairs at once: one searchsorted."""

    def __init__(self, maps, P):
        self.P = P
        lo, hi = _stack(maps, "lo", 2 * P), _stack(maps, "hi", 2 * P)
        lo_i, hi_i = _stack(maps, "lo_id", 2 * P), _stack(maps, "hi_id", 2 * P)
        self.lo, self.hi, self.lo_i, self.hi_i = lo, hi, lo_i, hi_i
        span = max(int(hi.max() - lo.min()), int(hi_i.max() - lo_i.min())) + 4 * P + 8
        self.off = (np.arange(len(maps)) * span)[:, None]
        self.hi_flat = (hi + self.off).ravel()
        self.hi_i_flat = (hi_i + self.off).ravel()
        self.base = (np.arange(len(maps)) * 2 * P)[:, None]

    def __call__(self, rel, allowed, *, ids=False):
        """Widest arc from relative start cells ``rel`` (rows: maps) whose image
        holds at most ``allowed`` cells (or, ``ids``, one stable orientation)."""
        lo, hif = (self.lo_i, self.hi_i_flat) if ids else (self.lo, self.hi_flat)
        first = np.take_along_axis(lo, rel, axis=1)
        q = first + allowed - 1 + self.off
        pos = np.searchsorted(hif, q.ravel(), side="right").reshape(rel.shape)
        return np.clip(pos - self.base - rel, 0, self.P)


def _deg(x):
    return f"{np.degrees(x):.4g} deg"


def bitmap_plan(part: Part, friction: Friction, spec: FeederSpec = None, *,
                resolution: float = RESOLUTION, tau_step: float = TAU_STEP,
                beta_step: float = None) -> BitmapPlan:
    """The shortest plan on a grid of orientation cells, searched over arcs of cells.

    Parameters
    ----------
    part, friction, spec
        As for :func:`feederplan.planning.plan.solve`; ``spec.max_length`` None
        means no cap, ``spec.tails`` None straight fences and ``spec.alternate``
        None alternating ones. For a friction range an action's outcome is the
        union over its taus (see the module docstring).
    resolution : float
        Grid cell (radians); rounded so that a symmetry period is a whole,
        and pi an even, number of cells.
    tau_step : float
        Step of the grid of push directions (inside the smallest friction
        cone, where a push is friction-proof); the middle of every topology
        cell of tau is added.
    beta_step : float, optional
        Step of the fence-angle grid (radians, rounded to whole cells;
        default one cell).

    Returns
    -------
    BitmapPlan

    Raises
    ------
    NoPlanError
        No plan exists on the grid (the message says why), or none of at
        most ``spec.max_length`` steps.
    ConfigError
        Fence angles that jam the part (from ``spec.checked_beta_range``).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> [bitmap_plan(rect, Friction(mu)).length for mu in (0.0, 0.6)]
    [2, 1]
    >>> p = bitmap_plan(rect, Friction(0.0), FeederSpec("conveyor"))
    >>> p.length, np.degrees(p.final) % 180 in (0.0, 90.0)
    (2, True)
    """
    spec = FeederSpec() if spec is None else spec
    # what the spec leaves to the planner is the seed paper's model here: straight, alternating
    # fences (:func:`~feederplan.planning.solver.solve` tries the conveyor's variants in turn)
    spec = replace(spec, tails=bool(spec.tails), alternate=spec.alternate is not False)
    vote = vote_curve(part)
    k, P, h = _grid(part, resolution)
    cap = spec.max_length
    grid = f"no plan exists on a grid of {np.degrees(h):.4g} deg"
    planner = _PLANNERS.get(spec.model)
    if planner is None:
        raise ConfigError(f"planner: the bitmap planner plans {' and '.join(_PLANNERS)}, got model {spec.model!r}")
    step = tau_step if planner is _push_plan else beta_step
    return planner(vote, friction, spec, k, P, h, step, cap, grid)


def _push_plan(vote, friction, spec, k, P, h, tau_step, cap, grid):
    dlo, dhi = spec.delta_range
    lo = max(dlo, 0.5 * np.pi - friction.theta_lo)
    hi = min(dhi, 0.5 * np.pi + friction.theta_lo)
    if lo > hi:
        raise NoPlanError("bitmap planner: no friction-proof push direction is allowed "
                          f"(delta range [{_deg(dlo)}, {_deg(dhi)}] lies outside the friction cone)",
                          reason="rolls")
    ext = _extrema(vote)
    inner = ext[(ext > lo) & (ext < hi)]
    cuts = np.concatenate([[lo], inner, [hi]])
    deltas = np.unique(np.concatenate([np.arange(lo, hi + 1e-12, tau_step), [lo, hi],
                                       0.5 * (cuts[:-1] + cuts[1:])]))
    groups = {}
    for d in deltas:   # friction-proof: tau = delta for every mu of the range
        taus, _ = _tau_samples(vote, ext, float(d), float(d), h)
        mp = _action_map(vote, taus, k, P)
        if mp is not None:
            groups.setdefault(mp.key(), (mp, []))[1].append(float(d))
    if not groups:
        raise NoPlanError("bitmap planner: every admissible push rolls the part (or never turns it)",
                          reason="rolls")
    maps = [g[0] for g in groups.values()]
    dirs = [g[1][len(g[1]) // 2] for g in groups.values()]   # the middle of equal directions
    for mp, d in zip(maps, dirs):
        if len(mp.table) == 1:     # one stable orientation per period: one push
            final = float(mp.table[0])
            return BitmapPlan(1, "push", ((0.0, d),), int(np.floor(final / h + 1e-12)) % P, h, final)
    firsts = [mp.first_arc() for mp in maps]
    d0 = int(np.argmin([c for _, c in firsts]))
    start0, count0 = firsts[d0]
    if cap is not None and cap < 2:
        raise NoPlanError(f"bitmap planner: no plan of at most {cap} pushes", reason="length")
    widest = _Widest(maps, P)
    rel = np.broadcast_to(np.arange(P), (len(maps), P))
    levels = []          # (map, start cell, A_k)
    allowed, ids = 1, True
    while True:
        L = widest(rel, allowed, ids=ids)
        j = int(np.argmax(L))
        A = int(L.flat[j])
        prev = levels[-1][2] if levels else 0
        if A <= prev:
            raise NoPlanError(
                f"bitmap planner: {grid}: the widest arc of cells that {len(levels)} or more pushes "
                f"collapse stops growing at {prev} of {P} cells per period, and a first push leaves "
                f"at least {count0}", reason="stuck")
        levels.append((j // P, j % P, A))
        if count0 <= A:
            break
        if cap is not None and len(levels) + 1 >= cap:
            raise NoPlanError(f"bitmap planner: no plan of at most {cap} pushes", reason="length")
        allowed, ids = A, False
    # rebuild forwards: centre the state in each level's widest arc
    actions = [(0.0, dirs[d0])]
    s, c = start0, count0
    for lvl in range(len(levels) - 1, -1, -1):
        d, a, A = levels[lvl]
        start = a + (A - c) // 2
        actions.append((float(((start - s) % P) * h), dirs[d]))
        mp = maps[d]
        if lvl == 0:
            fid = int(mp.lo_id[start])
            final = float(mp.table[fid % len(mp.table)])
        else:
            lo_c, hi_c = int(mp.lo[start]), int(mp.hi[start + c - 1])
            s, c = lo_c % P, hi_c - lo_c + 1
    return BitmapPlan(len(actions), "push", tuple(actions), int(np.floor(final / h + 1e-12)) % P, h, final)


def _conveyor_plan(vote, friction, spec, k, P, h, beta_step, cap, grid):
    n = k * P
    blo, bhi = spec.checked_beta_range(friction)
    step = 1 if beta_step is None else max(1, int(round(beta_step / h)))
    jb = np.arange(int(np.ceil(blo / h - 1e-9)), int(np.floor(bhi / h + 1e-9)) + 1, step)
    if len(jb) == 0:
        raise NoPlanError(f"bitmap planner: no fence angle of the grid lies in "
                          f"[{_deg(blo)}, {_deg(bhi)}]", reason="rolls")
    betas = jb * h
    tl, th = friction.theta_lo, friction.theta_hi
    ext = _extrema(vote)
    sides, maps, offs, outs = [], [], [], []
    tail = int(round(0.5 * TAIL_END / h))      # a tail leaves the part TAIL_END / 2 short of the belt's motion
    for side, (t0, t1), off, out in (("left", (0.5 * np.pi - th, 0.5 * np.pi - tl), (n // 2 - jb) % P, n // 2 - tail),
                                     ("right", (0.5 * np.pi + tl, 0.5 * np.pi + th), jb % P, tail)):
        taus, sweeps = _tau_samples(vote, ext, t0, t1, h)
        mp = _action_map(vote, taus, k, P, sweeps)
        if mp is not None:
            sides.append(side)
            maps.append(mp)
            offs.append(off)
            # the part leaves a straight fence aligned with it, a curved tail along the belt
            outs.append(np.full(len(jb), out % P) if spec.tails else off)
    if not maps:
        raise NoPlanError("bitmap planner: every fence rolls the part (or never turns it)", reason="rolls")
    mid = len(jb) // 2
    for i, mp in enumerate(maps):
        if len(mp.table) == 1:
            final = float(mp.table[0])
            return BitmapPlan(1, "conveyor", ((sides[i], float(betas[mid])),),
                              int(np.floor(final / h + 1e-12)) % P, h, final)
    S, B = len(maps), len(jb)
    widest = _Widest(maps, P)
    INF = P + 1
    best = np.full((S, P), INF)
    # depth 1: the first fence (side, beta) leaves its stable arc, shifted to world cells
    fr_side, fr_start, fr_count = [], [], []
    parents = []      # per depth: (S, P) arrays of parent side, parent start, beta index
    par = (np.full((S, P), -1), np.full((S, P), -1), np.full((S, P), -1))
    order = np.argsort(np.abs(np.arange(B) - mid), kind="stable")       # central betas first
    # a tail's exit is known to TAIL_END / 2 either side: every arc it leaves is that much wider (so
    # that the grid's plans hold over the whole exit, as the exact planner's margin floor does)
    pad = int(np.ceil(0.5 * TAIL_END / h - 1e-9)) if spec.tails else 0
    for i, mp in enumerate(maps):
        for s0, c0 in zip(*mp.first_arcs()):                              # every gap
            s0, c0 = s0 - pad, min(c0 + 2 * pad, P)
            w = (s0 + outs[i][order]) % P
            u, first = np.unique(w, return_index=True)
            new = c0 < best[i, u]
            u, first = u[new], first[new]
            best[i, u] = c0
            par[2][i, u] = order[first]
            fr_side.append(np.full(len(u), i))
            fr_start.append(u)
            fr_count.append(np.full(len(u), c0))
    parents.append(par)
    fr_side, fr_start, fr_count = map(np.concatenate, (fr_side, fr_start, fr_count))
    depth = 1
    while True:
        if cap is not None and depth >= cap:
            raise NoPlanError(f"bitmap planner: no plan of at most {cap} fences", reason="length")
        par = (np.full((S, P), -1), np.full((S, P), -1), np.full((S, P), -1))
        nxt_side, nxt_start, nxt_count = [], [], []
        goal = None
        for i in range(S):
            sel = fr_side != i if spec.alternate else np.ones(len(fr_side), bool)
            if not sel.any():
                continue
            fs, fa, fc = fr_side[sel], fr_start[sel], fr_count[sel]
            rel = (fa[:, None] - offs[i][None, :]) % P                  # (F, B)
            end = rel + fc[:, None] - 1
            ok = widest.lo_i[i][rel] == widest.hi_i[i][end]
            if ok.any():
                f, b = np.argwhere(ok)[0]
                goal = (i, fs[f], fa[f], b, int(widest.lo_i[i][rel[f, b]]))
                break
            lo = widest.lo[i][rel]
            cnt = np.minimum(widest.hi[i][end] - lo + 1 + 2 * pad, P)
            start = (lo - pad + outs[i][None, :]) % P
            # the smallest arc per world start cell
            flat_s, flat_c = start.ravel(), cnt.ravel()
            order = np.lexsort((flat_c, flat_s))
            u, first = np.unique(flat_s[order], return_index=True)
            pick = order[first]
            cu = flat_c[pick]
            new = cu < best[i, u]
            u, pick, cu = u[new], pick[new], cu[new]
            best[i, u] = cu
            fidx, bidx = np.divmod(pick, B)
            par[0][i, u], par[1][i, u], par[2][i, u] = fs[fidx], fa[fidx], bidx
            nxt_side.append(np.full(len(u), i))
            nxt_start.append(u)
            nxt_count.append(cu)
        if goal is not None:
            break
        depth += 1
        parents.append(par)
        if not nxt_side or sum(len(x) for x in nxt_side) == 0:
            raise NoPlanError(
                f"bitmap planner: {grid}: after {depth - 1} fences no new arc of cells appears (each "
                "is at least as wide as one with the same start seen before) and none ends in one "
                "orientation", reason="stuck")
        fr_side, fr_start, fr_count = map(np.concatenate, (nxt_side, nxt_start, nxt_count))
    i, ps, pa, b, fid = goal
    mp = maps[i]
    final = float(mp.table[fid % len(mp.table)])
    actions = [(sides[i], float(betas[b]))]
    s, a = int(ps), int(pa)
    for d in range(depth - 1, -1, -1):
        psd, pst, pb = parents[d]
        actions.append((sides[s], float(betas[pb[s, a]])))
        s, a = int(psd[s, a]), int(pst[s, a])
    actions.reverse()
    return BitmapPlan(len(actions), "conveyor", tuple(actions), int(np.floor(final / h + 1e-12)) % P,
                      h, final)


#: The bitmap planner's search for each model it plans, by the model's name.
_PLANNERS = {"push": _push_plan, "conveyor": _conveyor_plan}
