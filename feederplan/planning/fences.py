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
nothing else. The search is breadth-first over fences, a whole layer at a
time: the states first reached after d fences are a set of offset
intervals per (arc, side) key (:mod:`feederplan.planning.intervals`), and
the next layer is every transition of every one of them (binary searches
in the arcs' sorted shift cells) less every offset reached before. An
offset already reached at a smaller or equal depth gives nothing new, so
dropping it loses no plan; every other state is expanded. The first depth
at which an arc of one orientation appears is therefore the length n of
the shortest design (with fences at least the margin inside their cells).
When a layer adds no new offset, no later layer can, and "no plan" is a
proof. The initial state is every choice of the gap that the arc of all
stable orientations leaves open: a plan that collapses the full cyclic set
collapses the arc that opens at one of its gaps (a degree-one monotone map
takes exactly one gap round the circle), so this keeps the search exact.
Offset pieces thinner than ``OFFSET_TOL`` are not kept (no fence can be set
that precisely).

Over a friction range a fence's outcome is the union over one push function
per topology cell of tau, and the next arc is the smallest one holding it
(every arc that opens at a gap of that union is tried). The search stays
sound (every design is proved), but it is no longer exhaustive: different
friction values may collapse the orientations through different gaps, which
no single arc follows. So over a range its "no design" is reported as not
found rather than as a proof, and a design may be longer than a search over
sets would find. For one friction value the search is exact.

The largest margin, from the same layers
----------------------------------------
Among the designs of n fences, the one with the largest smallest margin
is found without searching again. Raising the margin m only shrinks every
shift interval, so a design of n fences with margin m >= the floor is also
one at the floor, and its state after d fences lies in layer d of the
length search: had that state been reached earlier, the floor would have a
design shorter than n. So the layers, cut down (backwards from the goals)
to the offsets that still reach a goal in the fences left, hold every
design of n fences with every margin. Whether one exists at margin m is
decided exactly by a forward pass at m through those few states; the
answer can only turn from yes to no as m grows, at finitely many values
(a cell end, moved by m, meeting an offset interval's end), so bisection on
m finds the largest to ``MARGIN_TOL``. Each success is raised to the
margin its own design reaches, and the next pass asks for half
``MARGIN_TOL`` more than that: when there is none, that design is the best
to within ``MARGIN_TOL`` and the search ends (usually after two passes). Keeping one best margin per state instead
would not be exact: which offsets a state still allows depends on the
margin required, so the best margin of a state is not one number. The
fence angles along the chosen design are then set by a second bisection
that maximises its smallest shift margin.

Curved tails
------------
A fence with a curved tail (:mod:`feederplan.planning.belt`) does not leave
the part aligned with itself: the tail turns until it runs with the belt
and the part, kept aligned, leaves with its resting edge along the belt.
The part then leaves every fence of a side at one exit offset (pi on the
left, 0 on the right), whatever that fence's angle, and the shift into
fence k is ``exit_{k-1} - o_k``: each offset takes part in one shift only.
The search is the same with F replaced by the exit offset in each
transition (so a state's own offsets no longer constrain what follows),
and every argument above holds unchanged.

References
----------
.. [1] R.-P. Berretty, K. Goldberg, M. H. Overmars, A. F. van der Stappen,
   "Computing fence designs for orienting parts", Comput. Geom. 10, 1998.
.. [2] M. A. Peshkin and A. C. Sanderson, "Planning robotic manipulation
   strategies for workpieces that slide", 1988.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..errors import InternalError, NoPlanError
from ..tolerances import BISECTION_TOL, MARGIN_BISECTIONS, MARGIN_TOL, OFFSET_TOL
from .arcs import MARGIN_EPS, SPAN_TOL, PlanLength, StepMap, widest_margin
from .intervals import KeyedIntervals, concat, difference, expand_ranges, intersect, keyed, union

__all__ = ["FenceStep", "FencePlan", "fence_plan", "path_offsets", "covers_all", "OFFSET_TOL"]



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
        self.U = m.values
        self.n = len(self.U)
        self.P = m.period

    def index(self, v) -> np.ndarray:
        """Lifted index into the sorted outcomes of the outcome nearest each lifted value v."""
        v = np.asarray(v, float)
        P, U, n = self.P, self.U, self.n
        r = np.mod(v, P)
        j = np.searchsorted(U, r)
        below, above = np.mod(j - 1, n), np.mod(j, n)
        db, da = np.abs(r - U[below]), np.abs(r - U[above])
        db, da = np.minimum(db, P - db), np.minimum(da, P - da)
        j = np.where(da < db, above, below)
        lift = np.floor((v - U[j]) / P + 0.5).astype(np.int64)
        return j + n * lift

    def position(self, idx) -> np.ndarray:
        idx = np.asarray(idx, np.int64)
        return self.U[np.mod(idx, self.n)] + self.P * np.floor_divide(idx, self.n)


@dataclass(frozen=True)
class _Children:
    """The transitions of a layer, one row each (radians).

    ``parent`` indexes the layer's intervals; ``key`` is the next state's;
    ``g`` the offsets the next fence may take; ``u`` the shifts used (the
    cell shrunk by the margin, cut to what the offsets allow); ``cell`` the
    whole event-free cell of the shift; ``goal`` whether the next arc is one
    orientation.
    """

    parent: np.ndarray
    key: np.ndarray
    g0: np.ndarray
    g1: np.ndarray
    u0: np.ndarray
    u1: np.ndarray
    cell0: np.ndarray
    cell1: np.ndarray
    goal: np.ndarray

    def take(self, idx) -> "_Children":
        return _Children(*(getattr(self, f)[idx] for f in self.__dataclass_fields__))

    @property
    def offsets(self) -> KeyedIntervals:
        return KeyedIntervals(self.key, self.g0, self.g1)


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


class _Graph:
    """The states (side, arc) as integer keys, and every transition of a layer at once.

    A key is ``(side * N + a) * N + (b - a)`` for the arc from outcome a
    (0 <= a < n) to outcome b (lifted, a <= b < a + n) of a side with n
    outcomes, N the largest n. The shift cells of every arc of a side onto
    the next side are computed, all arcs at once, the first time the search
    goes from that side to that next side, and kept in one array sorted by
    (arc, shift).
    """

    def __init__(self, sides: dict, alternate: bool, exits: Optional[dict] = None):
        self.sides = list(sides.values())
        self.names = [s.name for s in self.sides]
        self.ns = len(self.sides)
        self.N = max(s.n for s in self.sides)
        self.P = self.sides[0].P
        self.alternate = alternate
        self.O0 = np.array([s.offsets[0] for s in self.sides])
        self.O1 = np.array([s.offsets[1] for s in self.sides])
        #: with curved tails, the offset each side's fence leaves the part at (None: its own offset)
        self.exits = None if exits is None else np.array([exits[s.name] for s in self.sides])
        self.thin = bool(np.all(self.O1 - self.O0 <= OFFSET_TOL))
        n_arcs = self.ns * self.N * self.N * self.ns
        self.seg_start = np.full(n_arcs, -1, np.int64)
        self.seg_stop = np.full(n_arcs, -1, np.int64)
        self.seg_rank = np.zeros(n_arcs, np.int64)
        self.n_segments = 0
        self._pairs_left = self.ns * (self.ns - 1 if alternate else self.ns)     # (side, next side) pairs to compute
        self.W = 2.0 * self.P + 4.0
        self.cells = [np.zeros(0), np.zeros(0), np.zeros(0, np.int64), np.zeros(0, np.int64)]
        self.folded = (np.zeros(0), np.zeros(0))

    # ---- keys
    def key(self, side, a, b):
        return (np.asarray(side, np.int64) * self.N + a) * self.N + (np.asarray(b) - a)

    def unkey(self, key):
        key = np.asarray(key, np.int64)
        span = key % self.N
        a = (key // self.N) % self.N
        return key // (self.N * self.N), a, a + span

    def initial(self) -> KeyedIntervals:
        """Every side's arc of all its outcomes, opening at each gap; every offset allowed."""
        keys, lo, hi = [], [], []
        for s, side in enumerate(self.sides):
            a = np.arange(side.n)
            keys.append(self.key(s, a, a + side.n - 1))
            lo.append(np.full(side.n, side.offsets[0]))
            hi.append(np.full(side.n, side.offsets[1]))
        return union(keyed(np.concatenate(keys), np.concatenate(lo), np.concatenate(hi)), thin=self.thin)

    # ---- the shift cells of arcs
    def _ensure(self, arcs: np.ndarray):
        """Compute the shift cells of every arc of each (side, next side) pair that ``arcs`` needs."""
        arcs = arcs[self.seg_start[arcs] < 0]
        pairs = set((arcs % self.ns + self.ns * self.unkey(arcs // self.ns)[0]).tolist())
        for pair in sorted(pairs):
            si, di = divmod(pair, self.ns)
            src = self.sides[si]
            a = np.repeat(np.arange(src.n), src.n)
            b = a + np.tile(np.arange(src.n), src.n)
            arc = self.key(si, a, b) * self.ns + di
            row, *cols = self._arc_cells(src, a, b, self.sides[di])
            order = np.lexsort((cols[0], row))
            row, cols = row[order], [c[order] for c in cols]
            at = len(self.cells[0])
            rank = self.n_segments + np.arange(len(arc))
            self.seg_start[arc] = at + np.searchsorted(row, np.arange(len(arc)), side="left")
            self.seg_stop[arc] = at + np.searchsorted(row, np.arange(len(arc)), side="right")
            self.seg_rank[arc] = rank
            self.n_segments += len(arc)
            self._pairs_left -= 1
            fold = rank[row].astype(float) * self.W
            self.cells = [np.concatenate([old, new]) for old, new in zip(self.cells, cols)]
            self.folded = (np.concatenate([self.folded[0], fold + cols[0]]),
                           np.concatenate([self.folded[1], fold + cols[1]]))

    def _arc_cells(self, src: _Side, a, b, dst: _Side):
        """Every shift cell of the arcs [a_r, b_r] onto the next side's cells, over one period.

        Returns (row, c0, c1, na, nb): the shifts alpha in (c0, c1),
        0 <= c0 < P, put arc ``row``'s start in one free cell and its end in
        another; its image then runs from outcome na to nb (0 <= na < n,
        lifted nb). Over a friction range a cell gives one image per gap the
        representatives' union leaves (:func:`covers_all`); images that may go
        all the way round are left out.
        """
        P, m, K = self.P, dst.map, dst.map.n_cells
        x0, x1 = src.position(a), src.position(b)

        def lifted_cells(first, count):
            t = np.repeat(np.arange(first, first + count), K)
            return np.tile(np.arange(K), count) + K * t, np.tile(m.lo, count) + P * t, np.tile(m.hi, count) + P * t

        # the start (0 <= x0 < P) can hold a shift c0 in [0, P) only in periods -1, 0, 1; the end
        # (x0 <= x1 < x0 + P) in periods -1 to 3
        ls, slo, shi = lifted_cells(-1, 3)
        le, elo, ehi = lifted_cells(-1, 5)
        M, Cs, Ce = len(a), len(slo), len(elo)
        # the start's and the end's shift intervals, every arc a row, folded onto one line
        s0, s1 = (slo[None, :] - x0[:, None]).ravel(), (shi[None, :] - x0[:, None]).ravel()
        e0, e1 = elo[None, :] - x1[:, None], ehi[None, :] - x1[:, None]
        base = np.arange(M, dtype=float) * (10.0 * P) + 4.0 * P
        u = np.flatnonzero((s1 > 0.0) & (s0 < P))
        row = u // Cs
        i = np.searchsorted((base[:, None] + e1).ravel(), base[row] + s0[u], side="right") - 1
        j = np.searchsorted((base[:, None] + e0).ravel(), base[row] + s1[u], side="left") + 1
        w, v = expand_ranges(np.maximum(i, row * Ce), np.minimum(j, (row + 1) * Ce))
        u = u[w]
        e0, e1 = e0.ravel(), e1.ravel()
        c0, c1 = np.maximum(s0[u], e0[v]), np.minimum(s1[u], e1[v])
        ok = (c1 > c0) & (c0 >= 0.0) & (c0 < P)
        u, v, c0, c1 = u[ok], v[ok], c0[ok], c1[ok]
        row = u // Cs
        A, B = m.lifted(ls[u % Cs]), m.lifted(le[v % Ce])
        if A.shape[1] == 1:
            start, span = A[:, 0], B[:, 0] - A[:, 0]
        elif m.across:      # a tolerance class: anything between the lowest and the highest outcome
            start = A.min(axis=1)
            span = B.max(axis=1) - start
        else:
            idx, start, span = covers_all(A, B, P)
            row, c0, c1 = row[idx], c0[idx], c1[idx]
        ok = span < P - SPAN_TOL
        row, c0, c1, start, span = row[ok], c0[ok], c1[ok], start[ok], span[ok]
        na, nb = dst.index(start), dst.index(start + span)
        ok = nb - na < dst.n
        row, c0, c1, na, nb = row[ok], c0[ok], c1[ok], na[ok], nb[ok]
        shift = na - np.mod(na, dst.n)
        return row, c0, c1, na - shift, nb - shift

    # ---- transitions
    def _leaving(self, front: KeyedIntervals, rows) -> tuple:
        """(lo, hi) of the offsets the part leaves the fences of ``front[rows]`` at.

        A straight fence leaves the part aligned with itself: its own offsets.
        A fence with a curved tail turns the part until the resting edge runs
        with the belt, whatever the fence's angle: the side's exit offset.
        """
        if self.exits is None:
            return front.lo[rows], front.hi[rows]
        e = self.exits[front.key[rows] // (self.N * self.N)]
        return e, e.copy()

    def expand(self, front: KeyedIntervals, margin: float, goals_only: bool = False) -> _Children:
        """Every transition of every interval of ``front`` to the next fence, shifts ``margin`` inside their cells.

        For the interval F of offsets of a state and a next side with offsets
        O' = [O0, O1], the shifts alpha = o - o' possible are [F0 - O1, F1 -
        O0]; a shift cell (c0, c1) + kP of the arc, shrunk by the margin, cut
        to those gives I = [u0, u1], and the next fence's offsets are
        G = (F - I) & O'. Cells are found by binary search, all at once.
        """
        s = front.key // (self.N * self.N)
        n = len(front)
        if self.alternate:
            i = np.arange(n)
            d = 1 - s
            ok = d < self.ns
            i, d = i[ok], d[ok]
        else:
            i = np.repeat(np.arange(n), self.ns)
            d = np.tile(np.arange(self.ns), n)
        arc = front.key[i] * self.ns + d
        if self._pairs_left:
            self._ensure(arc)
        P = self.P
        O0, O1 = self.O0[d], self.O1[d]
        f0, f1 = self._leaving(front, i)
        A0, A1 = f0 - O1, f1 - O0
        kmin = np.floor(A0 / P).astype(np.int64) - 1
        kmax = np.floor(A1 / P).astype(np.int64)
        r, k = expand_ranges(kmin, kmax + 1)
        arc, A0, A1 = arc[r], A0[r], A1[r]
        base = k * P
        start, stop, fold = self.seg_start[arc], self.seg_stop[arc], self.seg_rank[arc] * self.W
        top = 2.0 * P + 1.0
        q0 = fold + np.clip(A0 - base + margin, -1.0, top)
        q1 = fold + np.clip(A1 - base - margin, -1.0, top)
        t0 = np.maximum(np.searchsorted(self.folded[1], q0, side="left") - 1, start)
        t1 = np.minimum(np.searchsorted(self.folded[0], q1, side="right") + 1, stop)
        w, t = expand_ranges(t0, t1)
        c0, c1, na, nb = (c[t] for c in self.cells)
        base, A0, A1 = base[w], A0[w], A1[w]
        u0 = np.maximum(c0 + base + margin, A0)
        u1 = np.minimum(c1 + base - margin, A1)
        row = r[w]
        ii, dd = i[row], d[row]
        f0, f1 = f0[row], f1[row]
        g0 = np.maximum(self.O0[dd], f0 - u1)
        g1 = np.minimum(self.O1[dd], f1 - u0)
        keep = (u1 >= u0) & ((g1 - g0 > OFFSET_TOL) | (self.thin & (g1 >= g0)))
        goal = na == nb
        if goals_only:
            keep &= goal
        keep = np.flatnonzero(keep)
        return _Children(ii[keep], self.key(dd[keep], na[keep], nb[keep]), g0[keep], g1[keep], u0[keep],
                         u1[keep], (c0 + base)[keep], (c1 + base)[keep], goal[keep])


@dataclass
class _Layers:
    """The breadth-first layers: ``fronts[d]`` holds the states first reached after d + 1 fences
    (normal), ``children[d]`` every transition out of ``fronts[d]``."""

    fronts: list
    children: list
    explored: int = 0


def _search(graph: _Graph, margin: float, limit: Optional[int]):
    """(layers, found): breadth-first over whole layers until a state of one orientation appears.

    ``found`` is False when the search ends (every state explored: a
    proof) or reaches ``limit`` fences without a goal; the last front then
    holds the goals when ``found``.
    """
    thin = graph.thin
    for s, side in enumerate(graph.sides):
        if side.n == 1:
            one = keyed(graph.key([s], [0], [0]), [side.offsets[0]], [side.offsets[1]])
            return _Layers([one], []), True
    front = graph.initial()
    reached = front
    layers = _Layers([front], [])
    depth = 1
    while len(front):
        if limit is not None and depth >= limit:
            return layers, False
        last = limit is not None and depth + 1 >= limit
        ch = graph.expand(front, margin, goals_only=last)
        layers.explored += len(front)
        layers.children.append(ch)
        if ch.goal.any():
            layers.fronts.append(union(ch.take(ch.goal).offsets, thin=thin))
            return layers, True
        fresh = difference(union(ch.offsets, thin=thin), reached, thin=thin)
        reached = union(concat(reached, fresh), thin=thin)
        layers.fronts.append(fresh)
        front = fresh
        depth += 1
    return layers, False


def _prune(graph: _Graph, layers: _Layers) -> list:
    """Per depth, the offsets of the states from which the goals are reached in the remaining fences.

    Backwards from the goals: a state's offsets o lead to a next state's
    offsets X through a transition with shifts I exactly when o lies in
    (X + I) & F, F the state's interval.
    """
    thin = graph.thin
    useful = [None] * len(layers.fronts)
    useful[-1] = layers.fronts[-1]
    for d in range(len(layers.fronts) - 2, -1, -1):
        ch, front = layers.children[d], layers.fronts[d]
        x, row, _ = intersect(ch.offsets, useful[d + 1], thin=thin)
        p = ch.parent[row]
        if graph.exits is None:
            lo = np.maximum(front.lo[p], x.lo + ch.u0[row])
            hi = np.minimum(front.hi[p], x.hi + ch.u1[row])
        else:       # a tail: every offset of the fence leaves the part alike
            lo, hi = front.lo[p], front.hi[p]
        ok = (hi - lo > OFFSET_TOL) | (thin & (hi >= lo))
        useful[d] = union(keyed(front.key[p[ok]], lo[ok], hi[ok]), thin=thin)
    return useful


def _forward(graph: _Graph, useful: list, margin: float):
    """The layers at ``margin``, kept inside ``useful``: (fronts, children), or None if no goal is reached."""
    thin = graph.thin
    front = useful[0]
    fronts, children = [front], []
    n = len(useful)
    for d in range(n - 1):
        ch = graph.expand(front, margin, goals_only=d == n - 2)
        children.append(ch)
        front, _, _ = intersect(union(ch.offsets, thin=thin), useful[d + 1], thin=thin)
        if not len(front):
            return None
        fronts.append(front)
    return fronts, children


def _path(graph: _Graph, fronts: list, children: list):
    """One design through the layers, chosen backwards from the widest goal: (sides, cells)."""
    g = fronts[-1]
    at = int(np.argmax(g.widths))
    key, o = int(g.key[at]), 0.5 * (g.lo[at] + g.hi[at])
    sides, cells = [int(graph.unkey(key)[0])], []
    for d in range(len(fronts) - 2, -1, -1):
        ch, front = children[d], fronts[d]
        rows = np.flatnonzero(ch.key == key)
        p = ch.parent[rows]
        if graph.exits is None:
            lo = np.maximum(front.lo[p], o + ch.u0[rows])
            hi = np.minimum(front.hi[p], o + ch.u1[rows])
        else:       # a tail: the shift is exit - o whatever this fence's offset
            e = graph.exits[front.key[p] // (graph.N * graph.N)]
            inside = (e - ch.u1[rows] <= o) & (o <= e - ch.u0[rows])
            lo = np.where(inside, front.lo[p], np.inf)
            hi = np.where(inside, front.hi[p], -np.inf)
        if not len(rows) or not np.any(hi >= lo):
            raise InternalError("the fence search lost the path to its goal")
        best = int(np.argmax(hi - lo))
        r = rows[best]
        cells.append((float(ch.cell0[r]), float(ch.cell1[r])))
        o = 0.5 * (lo[best] + hi[best])
        key = int(front.key[p[best]])
        sides.append(int(graph.unkey(key)[0]))
    cells.append((0.0, 0.0))
    return sides[::-1], cells[::-1]


def _path_offsets(graph: _Graph, sides: list, cells: list):
    exits = None if graph.exits is None else [float(graph.exits[s]) for s in sides]
    return path_offsets([(graph.O0[s], graph.O1[s]) for s in sides], cells, exits)


def path_offsets(O: list, cells: list, exits: Optional[list] = None):
    """Concrete offsets along a path, maximising the smallest shift margin (bisection).

    ``O`` holds each fence's allowed offsets (lo, hi), ``cells`` each shift's
    event-free cell (lo, hi) (the first is unused); returns (offsets,
    shifts, margins), the first margin inf. With curved tails, ``exits``
    holds the offset each fence leaves the part at (the shift into fence k
    is then ``exits[k - 1] - o_k``, and each offset is set on its own).

    Examples
    --------
    >>> o, a, m = path_offsets([(0.1, 0.5), (0.2, 0.6)], [(0, 0), (-0.3, 0.1)], exits=[0.0, 0.0])
    >>> [round(v, 6) for v in o], round(a[1], 6), round(m[1], 6)
    ([0.3, 0.2], -0.2, 0.1)
    """
    n = len(O)

    def leaving(R, k):
        if exits is None:
            return R[k]
        return exits[k], exits[k]

    def forward(mm):
        R = [O[0]]
        for k in range(1, n):
            c0, c1 = cells[k][0] + mm, cells[k][1] - mm
            if c1 < c0:
                return None
            f0, f1 = leaving(R, k - 1)
            lo = max(f0 - c1, O[k][0])
            hi = min(f1 - c0, O[k][1])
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
        if bad - good <= BISECTION_TOL:
            break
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
        if exits is None:
            lo = max(R[k - 1][0], o[k] + c0)
            hi = min(R[k - 1][1], o[k] + c1)
        else:
            lo, hi = R[k - 1]
        o[k - 1] = 0.5 * (lo + hi)
    left = o if exits is None else exits
    alphas = [0.0] + [left[k - 1] - o[k] for k in range(1, n)]
    margins = [np.inf] + [min(alphas[k] - cells[k][0], cells[k][1] - alphas[k]) for k in range(1, n)]
    return o, alphas, margins


def fence_plan(sides: dict, *, alternate: bool = True, min_margin: float = 0.0,
               max_length: Optional[int] = None, lengths_only: bool = False,
               exits: Optional[dict] = None) -> FencePlan:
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
    exits : dict, optional
        ``{"left": o, "right": o}``: fences with curved tails, which leave the
        part at the offset o of their side whatever their own (see
        :mod:`feederplan.planning.belt`); None for straight fences.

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
    graph = _Graph(S, alternate, exits)
    floor = max(float(min_margin), MARGIN_EPS)
    layers, found = _search(graph, floor, max_length)
    explored = layers.explored
    if not found:
        depth = len(layers.fronts)
        if max_length is not None and depth >= max_length:
            full, found_full = _search(graph, floor, None)
            if found_full:
                fences = "fence" if max_length == 1 else "fences"
                raise NoPlanError(f"no plan of at most {max_length} {fences} (the shortest has "
                                  f"{len(full.fronts)})", reason="length")
        safe = f" with every fence {np.degrees(min_margin):g} deg from a funnel boundary" if min_margin > 0 else ""
        raise NoPlanError(f"no plan exists: every state the fences can reach{safe} was explored "
                          f"({explored} states, up to {depth} fences) and none leaves one orientation",
                          reason="stuck")
    n = len(layers.fronts)
    if lengths_only:
        return PlanLength(length=n, explored=explored)
    if n == 1:
        path = ([int(graph.unkey(layers.fronts[0].key[0])[0])], [(0.0, 0.0)])
        good = floor
    else:
        # the largest margin among the designs of n fences: bisection on the margin over the
        # states of the length search that lead to a goal (see the module's docstring)
        useful = _prune(graph, layers)
        path = _path(graph, layers.fronts, layers.children)
        angles = _path_offsets(graph, *path)
        good, bad = max(floor, min(angles[2][1:])), None
        tested, streak = None, 0    # the margin asked above last, and how many such asks succeeded in a row
        for _ in range(2 * MARGIN_BISECTIONS):
            if bad is not None and bad - good <= MARGIN_TOL:
                break
            top = tested != good and streak < 2
            if top:         # is the design in hand the best? ask for just above its margin
                mid, tested = good + 0.5 * MARGIN_TOL, good
            else:
                if bad is None:     # the free plans' best margin bounds a fence design's (computed if needed)
                    bad = min(0.5 * graph.P, widest_margin([s.map for s in S.values()], n) + MARGIN_TOL)
                    if bad - good <= MARGIN_TOL:
                        break
                # margins are often far below the bound: halve the ratio first, then the gap
                mid = float(np.sqrt(good * bad)) if bad > 2.0 * good else 0.5 * (good + bad)
            streak = streak + 1 if top else 0
            run = _forward(graph, useful, mid)
            explored += sum(len(f) for f in useful[:-1])
            if run is None:
                bad = mid
                continue
            path = _path(graph, *run)
            angles = _path_offsets(graph, *path)
            good = max(mid, min(angles[2][1:]))
    side_index, cells = path
    offsets, alphas, margins = angles if n > 1 else _path_offsets(graph, side_index, cells)
    steps = []
    X = graph.sides[side_index[0]].U
    for k, (s, cell, o, al, mg) in enumerate(zip(side_index, cells, offsets, alphas, margins)):
        side = graph.sides[s]
        if k:
            X = side.map.image(X + al)
        steps.append(FenceStep(side.name, float(o), float(al), cell, float(mg), X))
    if len(X) != 1 or any(mg < MARGIN_EPS - SPAN_TOL for mg in margins[1:]):
        raise InternalError("the fence design does not end in one orientation")
    return FencePlan(steps=tuple(steps), margin=float(min(margins)), states=explored)
