"""The shortest conveyor fence design: a forward search over arcs and fence offsets.

Conveyor fences differ from free pushes in one way: the shift between two
fences is not free. With o = pi - beta for a left fence and o = beta for a
right one, the part's orientation relative to fence k is its orientation
relative to fence k - 1 shifted by ``alpha_k = o_{k-1} - o_k``, and each
offset o_k is shared by two consecutive shifts (docs/mechanics.md, "Conveyor
fences"). So the state after a fence is

* an **arc** of orientations relative to that fence, given by its two end
  outcomes (indices into the side's sorted outcomes): as for free pushes
  (:mod:`feederplan.planning.arcs`), a set of orientations is collapsed by a plan
  exactly when its covering arc is, because monotone maps send arc ends to
  arc ends;
* the fence's **side** (for alternation and its push function);
* the set of **offsets** the fence may still take, given every earlier
  fence: an interval set, since every constraint is an interval.

A transition to the next fence (side s', offsets O') chooses in which free
cells p and q of the next step map the arc's two ends land: the shifts that
do it, with the arc ends at least the margin inside, form an interval I, so
the next offsets are ``(F - I) & O'`` and the next arc runs from the
smallest outcome of p to the largest of q. For one state there are O(n)
such (p, q) pairs, n the number of cells, not O(n^2): the shift decides both.

Why the search is exact and the plan shortest
---------------------------------------------
The state (arc, side, offset o) is complete: what can follow depends on
nothing else. The search is breadth-first over fences; it carries, for each
(arc, side), the offsets reached so far, and expands at each depth only the
offsets that are new. An offset already reached at a smaller or equal depth
gives nothing new, so dropping it loses no plan; every other state is
expanded. The first depth at which an arc of one orientation appears is
therefore the length of the shortest design (with fences at least the
margin inside their cells). When a depth adds no new offset to any state,
no later depth can, and "no plan" is a proof. The initial state is every
choice of the gap that the arc of all stable orientations leaves open: a
plan that collapses the full cyclic set collapses the arc that opens at one
of its gaps (a degree-one monotone map takes exactly one gap round the
circle), so this keeps the search exact. Offset pieces thinner than
``OFFSET_TOL`` are not kept (no fence can be set that precisely).

Over a friction range a fence's outcome is the union over one push function
per topology cell of tau, and the next arc is the smallest one holding it
(every arc that opens at a gap of that union is tried). The search stays
sound (every design is proved), but it is no longer exhaustive: different
friction values may collapse the orientations through different gaps, which
no single arc follows. So over a range its "no design" is reported as not
found rather than as a proof, and a design may be longer than a search over
sets would find. For one friction value the search is exact.

Among the shortest designs, the one with the largest smallest margin is
found by bisection on the margin (the length never shrinks as the margin
grows); the concrete fence angles along the chosen path are then set by a
second bisection that maximises the smallest shift margin.

References
----------
.. [1] R.-P. Berretty, K. Goldberg, M. H. Overmars, A. F. van der Stappen,
   "Computing fence designs for orienting parts", Comput. Geom. 10, 1998.
.. [2] M. A. Peshkin and A. C. Sanderson, "Planning robotic manipulation
   strategies for workpieces that slide", 1988.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..errors import InternalError, NoPlanError
from ..tolerances import MARGIN_BISECTIONS, MARGIN_TOL, OFFSET_TOL
from .arcs import MARGIN_EPS, SPAN_TOL, PlanLength, StepMap, widest_margin

__all__ = ["FenceStep", "FencePlan", "fence_plan", "OFFSET_TOL"]



@dataclass(frozen=True)
class FenceStep:
    """One fence of a design (radians).

    Attributes
    ----------
    side : str
    offset : float
        The fence's offset (pi - beta on the left, beta on the right).
    alpha : float
        Shift from the previous fence (0 for the first).
    alpha_cell : (float, float)
        The interval of shifts with the same outcome.
    margin : float
        Distance of alpha from the ends of its cell (inf for the first fence).
    orientations : ndarray
        Orientations relative to this fence that the part may be in after it.
    """

    side: str
    offset: float
    alpha: float
    alpha_cell: tuple
    margin: float
    orientations: np.ndarray


@dataclass(frozen=True)
class FencePlan:
    """A shortest fence design; ``states`` is how many (arc, side, offsets) pieces were explored."""

    steps: tuple
    margin: float
    states: int

    @property
    def length(self) -> int:
        return len(self.steps)


class _Side:
    """A side's step map with its outcomes indexed for arcs."""

    def __init__(self, name: str, m: StepMap, offsets: tuple):
        self.name = name
        self.map = m
        self.offsets = offsets
        P = m.period
        U = m.values
        self.U = U
        self.n = len(U)
        self.P = P

        self.cache = {}

    def index(self, v) -> np.ndarray:
        """Lifted index into the sorted outcomes of lifted outcome values v."""
        v = np.asarray(v, float)
        P, U = self.P, self.U
        r = np.mod(v, P)
        d = np.abs(r[:, None] - U[None, :])
        d = np.minimum(d, P - d)
        j = np.argmin(d, axis=1)
        lift = np.floor((v - U[j]) / P + 0.5).astype(int)
        return j + self.n * lift

    def position(self, idx: int) -> float:
        return float(self.U[idx % self.n] + self.P * (idx // self.n))

    def cells_over(self, a: float, b: float):
        """Lifted cells (lo, hi, lifted cell index) meeting [a, b]."""
        m, P, K = self.map, self.P, self.map.n_cells
        t0 = int(np.floor(a / P)) - 1
        t1 = int(np.floor(b / P)) + 1
        t = np.repeat(np.arange(t0, t1 + 1), K)
        i = np.tile(np.arange(K), t1 - t0 + 1)
        lo = m.lo[i] + t * P
        hi = m.hi[i] + t * P
        keep = (hi >= a) & (lo <= b)
        return lo[keep], hi[keep], (i + t * K)[keep]


@dataclass(eq=False)
class _Piece:
    key: tuple            # (side, a, b)
    interval: tuple       # offsets of the fence
    parent: Optional["_Piece"]
    alpha: tuple          # the margin-shrunk shift interval used
    cell: tuple           # the whole event-free cell of the shift
    depth: int


def _subtract(iv, have):
    """Parts of interval iv not covered by the sorted disjoint intervals ``have``."""
    out = []
    a, b = iv
    for c, d in have:
        if d < a:
            continue
        if c > b:
            break
        if c > a:
            out.append((a, min(b, c)))
        a = max(a, d)
        if a >= b:
            break
    if a < b:
        out.append((a, b))
    return [(u, v) for u, v in out if v - u > OFFSET_TOL]


def _add(have, iv):
    """Union of sorted disjoint intervals with one more."""
    out, (a, b) = [], iv
    for c, d in have:
        if d < a or c > b:
            out.append((c, d))
        else:
            a, b = min(a, c), max(b, d)
    out.append((a, b))
    out.sort()
    return out


def _arc_cells(src: _Side, a: int, b: int, dst: _Side):
    """Every shift cell of an arc onto the next side's cells, over one period.

    Returns arrays (c0, c1, na, nb): the shifts alpha in (c0, c1) put the
    arc's start in one free cell and its end in another, and the image arc
    then runs from outcome index na to nb (na in [0, n)). Cells whose image
    would go all the way round are left out.
    """
    key = (a, b, dst.name)
    hit = src.cache.get(key)
    if hit is not None:
        return hit
    x0, x1 = src.position(a), src.position(b)
    P = dst.P
    # start cells and end cells over a window of shifts one period long (plus slack)
    slo, shi, sc = dst.cells_over(x0 - P, x0 + 2 * P)
    elo, ehi, ec = dst.cells_over(x1 - P, x1 + 2 * P)
    s0, s1 = slo - x0, shi - x0
    e0, e1 = elo - x1, ehi - x1
    # sweep both sorted lists of intervals for their intersections
    i = np.searchsorted(e1, s0, side="right")
    j = np.searchsorted(e0, s1, side="left")
    rows = []
    for u in range(len(s0)):
        for v in range(int(i[u]), int(j[u])):
            c0, c1 = max(s0[u], e0[v]), min(s1[u], e1[v])
            if c1 > c0 and 0.0 <= c0 < P:
                rows.append((c0, c1, int(sc[u]), int(ec[v])))
    n = dst.n
    if rows:
        c0, c1, tp, tq = (np.array(col) for col in zip(*rows))
        # the image: every arc that holds each representative's arc (one per gap
        # their union leaves; for one representative, the arc between the two)
        A, B = dst.map.lifted(tp), dst.map.lifted(tq)
        if A.shape[1] == 1:
            start, span = A[:, 0], B[:, 0] - A[:, 0]
        else:
            idx, start, span = covers_all(A, B, P)
            c0, c1 = c0[idx], c1[idx]
        ok = span < P - SPAN_TOL
        c0, c1, start, span = c0[ok], c1[ok], start[ok], span[ok]
        na = dst.index(start) if len(start) else np.zeros(0, int)
        nb = dst.index(start + span) if len(start) else np.zeros(0, int)
        ok = nb - na < n
        c0, c1, na, nb = c0[ok], c1[ok], na[ok], nb[ok]
        shift = na - np.mod(na, n)
        na, nb = na - shift, nb - shift
        order = np.argsort(c0)
        hit = tuple(v[order].tolist() for v in (c0, c1, na, nb))
    else:
        hit = ([], [], [], [])
    src.cache[key] = hit
    return hit


def covers_all(a, b, period: float):
    """Every arc holding the arcs [a_r, b_r] of each row: (row, start, span), one per gap of their union."""
    s = np.mod(a, period)
    e = s + (b - a)
    order = np.argsort(s, axis=1)
    s = np.take_along_axis(s, order, 1)
    e = np.take_along_axis(e, order, 1)
    reach = np.maximum.accumulate(e, axis=1)
    gaps = np.concatenate([s[:, 1:] - reach[:, :-1], (s[:, 0] + period - reach[:, -1])[:, None]], axis=1)
    rows, g = np.nonzero(gaps > SPAN_TOL)
    nxt = np.where(g == gaps.shape[1] - 1, 0, g + 1)
    start = s[rows, nxt]
    return rows, start, period - gaps[rows, g]


def _transitions(src: _Side, a: int, b: int, F: tuple, dst: _Side, m: float):
    """(new a, new b, alpha interval, alpha cell, new offsets) for one offset interval F."""
    c0, c1, na, nb = _arc_cells(src, a, b, dst)
    if not c0:
        return []
    O0, O1 = dst.offsets
    A0, A1 = F[0] - O1, F[1] - O0
    P = dst.P
    out = []
    thin = O1 - O0 <= OFFSET_TOL
    for k in range(int(np.floor(A0 / P)) - 1, int(np.floor(A1 / P)) + 1):
        base = k * P
        # cells with c1 + base - m >= A0 and c0 + base + m <= A1 (both lists ascend)
        t0 = bisect_left(c1, A0 - base + m)
        t1 = bisect_right(c0, A1 - base - m)
        for t in range(t0, t1):
            u0 = max(c0[t] + base + m, A0)
            u1 = min(c1[t] + base - m, A1)
            if u1 < u0:
                continue
            g0, g1 = max(O0, F[0] - u1), min(O1, F[1] - u0)
            if g1 - g0 <= OFFSET_TOL and not (thin and g1 >= g0):
                continue
            out.append((na[t], nb[t], (u0, u1), (c0[t] + base, c1[t] + base), (g0, g1)))
    return out


def _search(sides: dict, alternate: bool, margin: float, limit: Optional[int]):
    """(goal piece or None, pieces explored, depth reached)."""
    reached: dict = {}
    frontier = []
    for name, s in sides.items():
        if s.n == 1:
            return _Piece((name, 0, 0), s.offsets, None, (0.0, 0.0), (0.0, 0.0), 1), 1, 1
        for a in range(s.n):
            key = (name, a, a + s.n - 1)
            piece = _Piece(key, s.offsets, None, (0.0, 0.0), (0.0, 0.0), 1)
            reached[key] = [s.offsets]
            frontier.append(piece)
    explored = 0
    depth = 1
    while frontier:
        if limit is not None and depth >= limit:
            return None, explored, depth
        nxt = []
        goal = None
        last = limit is not None and depth + 1 >= limit
        for piece in frontier:
            explored += 1
            name, a, b = piece.key
            src = sides[name]
            for dname, dst in sides.items():
                if alternate and dname == name:
                    continue
                for na, nb, I, cell, G in _transitions(src, a, b, piece.interval, dst, margin):
                    key = (dname, na, nb)
                    if last and na != nb:
                        continue          # the depth limit: only a goal can still count
                    if na == nb:
                        child = _Piece(key, G, piece, I, cell, depth + 1)
                        if goal is None or (G[1] - G[0]) > (goal.interval[1] - goal.interval[0]):
                            goal = child
                        continue
                    have = reached.get(key, [])
                    fresh = _subtract(G, have) if have else [G]
                    if not fresh:
                        continue
                    for iv in fresh:
                        have = _add(have, iv)
                        nxt.append(_Piece(key, iv, piece, I, cell, depth + 1))
                    reached[key] = have
        if goal is not None:
            return goal, explored, depth + 1
        frontier = nxt
        depth += 1
    return None, explored, depth


def _path_offsets(path, sides: dict):
    """Concrete offsets along a path, maximising the smallest shift margin (bisection)."""
    O = [sides[p.key[0]].offsets for p in path]
    cells = [p.cell for p in path]
    n = len(path)

    def forward(mm):
        R = [O[0]]
        for k in range(1, n):
            c0, c1 = cells[k][0] + mm, cells[k][1] - mm
            if c1 < c0:
                return None
            lo = max(R[-1][0] - c1, O[k][0])
            hi = min(R[-1][1] - c0, O[k][1])
            if hi < lo:
                return None
            R.append((lo, hi))
        return R

    good, bad = 0.0, min([0.5 * (c[1] - c[0]) for c in cells[1:]] or [0.0])
    if forward(0.0) is None:
        raise InternalError("the fence angles found by the search are not feasible")
    if forward(bad) is not None:
        good = bad
    for _ in range(60):
        mid = 0.5 * (good + bad)
        if forward(mid) is not None:
            good = mid
        else:
            bad = mid
    mm = good
    R = forward(mm)
    o = [0.0] * n
    o[-1] = 0.5 * (R[-1][0] + R[-1][1])
    for k in range(n - 1, 0, -1):
        c0, c1 = cells[k][0] + mm, cells[k][1] - mm
        lo = max(R[k - 1][0], o[k] + c0)
        hi = min(R[k - 1][1], o[k] + c1)
        o[k - 1] = 0.5 * (lo + hi)
    alphas = [0.0] + [o[k - 1] - o[k] for k in range(1, n)]
    margins = [np.inf] + [min(alphas[k] - cells[k][0], cells[k][1] - alphas[k]) for k in range(1, n)]
    return o, alphas, margins


def fence_plan(sides: dict, *, alternate: bool = True, min_margin: float = 0.0,
               max_length: Optional[int] = None, lengths_only: bool = False) -> FencePlan:
    """The shortest fence design with the largest smallest margin.

    Parameters
    ----------
    sides : dict
        ``{"left": FenceSide, "right": FenceSide}``
        (:func:`feederplan.planning.conveyor.fence_sides`): each side's step
        map (None where the part rolls) and the offsets its fences may take
        (radians).
    alternate : bool
        Fences alternate sides.
    min_margin : float
        Smallest shift margin (radians) of every fence after the first.
    max_length : int, optional
        Longest design wanted (None: no limit, the optimum decides).
    lengths_only : bool
        Stop at the length: return a :class:`~feederplan.planning.arcs.PlanLength`.

    Raises
    ------
    NoPlanError
        ``reason="stuck"`` when no design exists (a proof: every state the
        fences can reach was explored), ``"length"`` when the shortest is
        longer than ``max_length``, ``"rolls"`` when no side has a stable
        orientation.

    Examples
    --------
    >>> import feederplan as fp
    >>> from feederplan.planning.conveyor import fence_sides
    >>> vc, Friction = fp.vote_curve(fp.make_part([[0, 0], [3, 0], [0, 4]])), fp.Friction
    >>> fs = fence_sides(vc, 2 * np.pi, Friction(0.3), (np.radians(10), np.radians(70)))
    >>> fence_plan(fs).length
    4
    """
    S = {name: _Side(name, s.map, s.offsets) for name, s in sides.items() if s.map is not None}
    if not S:
        raise NoPlanError("no plan exists: the part rolls along every fence (no stable orientation)",
                          reason="rolls")
    floor = max(float(min_margin), MARGIN_EPS)
    goal, explored, depth = _search(S, alternate, floor, None if max_length is None else max_length)
    if goal is None:
        if max_length is not None and depth >= max_length:
            full, _, _ = _search(S, alternate, floor, None)
            if full is not None:
                fences = "fence" if max_length == 1 else "fences"
                raise NoPlanError(f"no plan of at most {max_length} {fences} (the shortest has {full.depth})",
                                  reason="length")
        safe = f" with every fence {np.degrees(min_margin):g} deg from a funnel boundary" if min_margin > 0 else ""
        raise NoPlanError(f"no plan exists: every state the fences can reach{safe} was explored "
                          f"({explored} states, up to {depth} fences) and none leaves one orientation",
                          reason="stuck")
    n = goal.depth
    if lengths_only:
        return PlanLength(length=n, explored=explored)

    def chain(g):
        path = []
        while g is not None:
            path.append(g)
            g = g.parent
        return path[::-1]

    # the largest margin that keeps the length: bisection, each success raised to
    # the margin its own path reaches with the best fence angles
    path = chain(goal)
    offsets, alphas, margins = _path_offsets(path, S)
    good = max(floor, min(margins[1:], default=floor))
    # a fence design is a free plan with constrained shifts: the free plans' best margin bounds it
    bad = min(0.5 * next(iter(S.values())).P, widest_margin([s.map for s in S.values()], n) + MARGIN_TOL)
    for _ in range(MARGIN_BISECTIONS if n > 1 else 0):
        if bad - good <= MARGIN_TOL:
            break
        # margins are often far below the bound: halve the ratio first, then the gap
        mid = float(np.sqrt(good * bad)) if bad > 2.0 * good else 0.5 * (good + bad)
        g, e, _ = _search(S, alternate, mid, n)
        explored += e
        if g is not None and g.depth == n:
            cand = chain(g)
            res = _path_offsets(cand, S)
            path, (offsets, alphas, margins) = cand, res
            good = max(mid, min(res[2][1:]))
        else:
            bad = mid
    steps = []
    X = S[path[0].key[0]].U
    for k, (piece, o, al, mg) in enumerate(zip(path, offsets, alphas, margins)):
        side = S[piece.key[0]]
        if k:
            X = side.map.image(X + al)
        steps.append(FenceStep(piece.key[0], float(o), float(al), piece.cell, float(mg), X))
    if len(X) != 1 or any(mg < MARGIN_EPS - SPAN_TOL for mg in margins[1:]):
        raise InternalError("the fence design does not end in one orientation")
    return FencePlan(steps=tuple(steps), margin=float(min(margins)), states=explored)
