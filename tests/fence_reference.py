"""The fence search as feederplan 0.2 did it: one offset interval at a time, in Python lists.

A reference for the array search of :mod:`feederplan.planning.fences`: the
same state space (arc, side, offset intervals) explored breadth-first one
interval at a time, with the largest margin found by running the whole
search again at each bisection step. It shares only the arcs' image rule
(``covers_all``) and the final choice of fence angles along a path
(``path_offsets``) with the fast path. ``reference_fence_plan`` returns
(length, margin); the tests hold the fast search's lengths equal and its
margins equal within 2e-4 rad and never smaller.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from dataclasses import dataclass
from typing import Optional

import numpy as np

from feederplan.planning.arcs import MARGIN_EPS, SPAN_TOL, StepMap, widest_margin
from feederplan.planning.fences import covers_all, path_offsets
from feederplan.tolerances import MARGIN_BISECTIONS, OFFSET_TOL

#: The reference's own bisection bracket (feederplan 0.2's).
REFERENCE_MARGIN_TOL = 2e-4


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


def reference_fence_plan(sides: dict, *, alternate: bool = True, min_margin: float = 0.0):
    """(length, margin) of the shortest fence design with the largest margin, or None if there is none."""
    S = {name: _Side(name, s.map, s.offsets) for name, s in sides.items() if s.map is not None}
    if not S:
        return None
    floor = max(float(min_margin), MARGIN_EPS)
    goal, _, _ = _search(S, alternate, floor, None)
    if goal is None:
        return None
    n = goal.depth

    def chain(g):
        path = []
        while g is not None:
            path.append(g)
            g = g.parent
        return path[::-1]

    def margin_of(path):
        res = path_offsets([S[p.key[0]].offsets for p in path], [p.cell for p in path])
        return min(res[2])

    good = max(floor, margin_of(chain(goal)) if n > 1 else floor)
    bad = min(0.5 * next(iter(S.values())).P, widest_margin([s.map for s in S.values()], n) + REFERENCE_MARGIN_TOL)
    for _ in range(MARGIN_BISECTIONS if n > 1 else 0):
        if bad - good <= REFERENCE_MARGIN_TOL:
            break
        mid = float(np.sqrt(good * bad)) if bad > 2.0 * good else 0.5 * (good + bad)
        g, _, _ = _search(S, alternate, mid, n)
        if g is not None and g.depth == n:
            good = max(mid, margin_of(chain(g)))
        else:
            bad = mid
    return n, (good if n > 1 else float("inf"))
