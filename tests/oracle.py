"""A set-based planner, kept as a test oracle for the arc planners (tests only).

This is feederplan 0.1's planner: breadth-first search over SETS of
orientations (after the first push, a finite set of stable orientations),
with the action outcomes constant between events, so only the middles of
event-free cells are tried. It is exponential in the number of stable
orientations and is used only on small parts, to check that the arc
planners (feederplan.planning.arcs, feederplan.planning.fences) find the same lengths. Unlike
0.1 it keeps every non-dominated node of a key (no per-key cap), so its
conveyor search is exhaustive over the event cells.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Optional

import numpy as np

from feederplan.errors import ConfigError, NoPlanError
from feederplan.mechanics.friction import Friction
from feederplan.mechanics.funnels import PushFunction, effective_direction
from feederplan.mechanics.vote import VoteCurve, wrap
from feederplan.planning.actions import (
    ORIENT_TOL,
    TauSet,
    blocked_regions,
    cached_push_function,
    tau_cells,
    unique_orientations,
)
from feederplan.planning.arcs import free_gaps
from feederplan.planning.feeder import FeederSpec

CRITICAL_TAU_TOL = 1e-7
CURVED_TAU_STEP = np.radians(2.0)


def free_cells(lo, hi, period):
    s, e = free_gaps(lo, hi, period, min_width=1e-12)
    return list(zip(s.tolist(), e.tolist()))

class _Base:
    """Shared machinery: push functions cached per tau, blocked regions, cells."""

    def __init__(self, vote: VoteCurve, period: float, friction: Friction):
        self.vote = vote
        self.period = period
        self.friction = friction
        self.extrema = np.unique(np.round(vote.extrema(), 12))
        self._blocked = lru_cache(maxsize=4096)(self._blocked_regions)

    def pf(self, tau: float) -> PushFunction:
        return cached_push_function(self.vote, float(tau))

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
        reps = [self.pf(t) for t in tau_cells(lo, hi, ext, include_ends=True)]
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
            taus = tau_cells(fp_lo, fp_hi, self.extrema, include_ends=False)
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
        self.alternate = spec.alternate is not False      # None: alternating (the seed paper's model)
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


# ---------------------------------------------------------------- breadth-first search

#: Stop when a level would hold more states than this.
MAX_STATES = 200_000
#: Most mutually non-dominated nodes kept for one key.
MAX_PER_KEY = 10**9


@dataclass(frozen=True, eq=False)
class SearchNode:
    """A state reached by a sequence of actions."""

    state: Any
    action: Any
    parent: Optional["SearchNode"]
    margin: float          # smallest orientation margin along the path (radians)
    depth: int
    step_margin: float = float("inf")   # this step's own margin

    def path(self) -> list["SearchNode"]:
        out, n = [], self
        while n is not None:
            out.append(n)
            n = n.parent
        return out[::-1]


def _score(node: SearchNode):
    dm = getattr(node.action, "direction_margin", np.inf)
    return (node.margin, dm)


def _covers(model, a, b) -> bool:
    """Whether state ``a`` can do all that state ``b`` (of the same key) can."""
    f = getattr(model, "covers", None)
    return True if f is None else f(a, b)


def _insert(model, bucket: list, cand: SearchNode) -> None:
    """Keep the nodes of one key that no other node dominates."""
    sc = _score(cand)
    for e in bucket:
        if _score(e) >= sc and _covers(model, e.state, cand.state):
            return
    bucket[:] = [e for e in bucket if not (sc >= _score(e) and _covers(model, cand.state, e.state))]
    bucket.append(cand)
    if len(bucket) > MAX_PER_KEY:
        bucket.sort(key=_score, reverse=True)
        del bucket[MAX_PER_KEY:]


def _prune(model, level: dict) -> dict:
    """Drop nodes the model says are dominated by others of the level (``model.dominated``)."""
    f = getattr(model, "dominated", None)
    if f is None:
        return level
    nodes = [n for b in level.values() for n in b]
    drop = f([n.state for n in nodes], [_score(n) for n in nodes])
    if not drop.any():
        return level
    out = {}
    for n, d in zip(nodes, drop):
        if not d:
            out.setdefault(model.key(n.state), []).append(n)
    return out


def shortest_plan(model, max_length: int, *, max_states: int = MAX_STATES,
                  min_margin: float = 0.0) -> SearchNode:
    """The goal node of a shortest plan with the largest margin.

    A model may define ``covers(a, b)``: state ``a`` can do all that state
    ``b`` of the same key can (default: always). Nodes of one key that
    neither covers with a better margin are all kept. A model may also define
    ``dominated(states, scores)``: a boolean mask of the states that another
    state of the level makes redundant (it can do all they can, with no
    smaller margin so far).

    Raises
    ------
    NoPlanError
        When no sequence of at most ``max_length`` steps leaves one orientation.
    """
    level = {}
    for action, state, margin in model.initial():
        _insert(model, level.setdefault(model.key(state), []),
                SearchNode(state, action, None, margin, 1, margin))
    if not level:
        raise NoPlanError("no admissible action has a stable orientation: every push rolls the "
                          "part or leaves it translating without turning", reason="rolls")
    level = _prune(model, level)
    seen = {k: [n.state for n in b] for k, b in level.items()}
    for depth in range(1, max_length + 1):
        nodes = [n for b in level.values() for n in b]
        goals = [n for n in nodes if len(model.orientations(n.state)) == 1]
        if goals:
            return max(goals, key=_score)
        if depth == max_length:
            break
        # all successors first: keys (the costly part) only when no goal is found
        found = []
        for node in nodes:
            for action, state, margin in model.successors(node.state):
                if margin >= min_margin:
                    found.append((node, action, state, margin))
        goals = [SearchNode(s, a, n, min(n.margin, m), depth + 1, m)
                 for n, a, s, m in found if len(model.orientations(s)) == 1]
        if goals:
            return max(goals, key=_score)
        nxt = {}
        for node, action, state, margin in found:
            k = model.key(state)
            if any(_covers(model, old, state) for old in seen.get(k, ())):
                continue
            _insert(model, nxt.setdefault(k, []),
                    SearchNode(state, action, node, min(node.margin, margin), depth + 1, margin))
            if len(nxt) > max_states:
                raise NoPlanError(f"search stopped: more than {max_states} states at depth {depth + 1}",
                                  reason="too many states")
        if not nxt:
            smallest = min(len(model.orientations(n.state)) for n in nodes)
            safe = (f" while keeping {np.degrees(min_margin):g} deg from every funnel boundary"
                    if min_margin > 0 else "")
            raise NoPlanError(
                f"no plan exists: no action reduces the uncertainty below {smallest} orientations{safe}",
                reason="stuck")
        nxt = _prune(model, nxt)
        for k, b in nxt.items():
            seen.setdefault(k, []).extend(n.state for n in b)
        level = nxt
    smallest = min(len(model.orientations(n.state)) for b in level.values() for n in b)
    steps = "step" if max_length == 1 else "steps"
    safe = f" with margins of at least {np.degrees(min_margin):g} deg" if min_margin > 0 else ""
    raise NoPlanError(f"no plan of at most {max_length} {steps}{safe}: the best leaves {smallest} "
                      "orientations", reason="length")


def oracle_length(part, friction: Friction, spec: FeederSpec, *, max_length: int = 12,
                  max_states: int = 20_000) -> Optional[int]:
    """The set-based planner's shortest length (None: no plan within the limits)."""
    from feederplan.mechanics.vote import vote_curve

    vote = vote_curve(part)
    if spec.model == "conveyor":
        from dataclasses import replace
        spec = replace(spec, beta_range=spec.usable_beta_range(friction)[0])
    model = make_model(vote, part.period, friction, spec)
    if isinstance(model, PushModel) and not model.candidates:
        return None
    try:
        return shortest_plan(model, max_length, max_states=max_states,
                             min_margin=max(spec.min_margin, 1e-9)).depth
    except NoPlanError:
        return None
