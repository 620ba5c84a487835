"""Funnel bitmaps and the bitmap planner of the design card.

A push function sampled on a grid of orientations is a *funnel bitmap*: for
every cell, the cell its orientation ends in. An action is a shifted copy of
a funnel bitmap, and a plan is a composition of shifted copies: starting
from the set of all cells, shift, gather through the bitmap, repeat, until
one cell is left (modulo the part's symmetry). Breadth-first search over
these sets finds the shortest composition on the grid.

This is the seed paper's proposal (section 5) and works for any outline.
feederplan's main planner (:mod:`feederplan.search` with
:mod:`feederplan.actions`) works with exact event cells instead; the bitmap
planner shares none of that code (it uses only the push functions) and is
kept as an independent cross-check: on a fine grid both find plans of the
same length whenever the exact plan's margin exceeds the grid's resolution.

References
----------
.. [1] The seed paper, section 5 ("representing PSDs as bitmaps ... and
   shifting more than one copy relative to each other").
.. [2] K. Y. Goldberg, "Orienting polygonal parts without sensors", 1993.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import NoPlanError
from .feeder import FeederSpec
from .friction import Friction
from .funnels import push_function
from .part import Part
from .vote import TWO_PI, VoteCurve, vote_curve

__all__ = ["FunnelBitmap", "funnel_bitmap", "bitmap_plan", "BitmapPlan", "RESOLUTION"]

#: Default grid cell (radians).
RESOLUTION = np.radians(0.5)


@dataclass(frozen=True)
class FunnelBitmap:
    """A push function on a grid of orientation cells.

    Attributes
    ----------
    phi : ndarray, shape (n,)
        Cell centres (radians) over [0, 2*pi).
    target : ndarray of int, shape (n,)
        For each cell, the cell of the stable orientation its centre ends
        at; -1 where the part rolls.
    tau : float
        Effective force direction (radians).
    """

    phi: np.ndarray
    target: np.ndarray
    tau: float

    @property
    def n(self) -> int:
        return len(self.phi)


def funnel_bitmap(vote: VoteCurve, tau: float, n: int) -> FunnelBitmap:
    """Sample the push function of ``tau`` on ``n`` cells.

    Examples
    --------
    >>> from feederplan.part import make_part
    >>> fb = funnel_bitmap(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])), np.pi / 2, 8)
    >>> fb.target.tolist()      # cells of 45 deg: 0 -> 0, 1 (67.5) -> 2 (90), ...
    [0, 2, 2, 4, 4, 6, 6, 0]
    """
    h = TWO_PI / n
    phi = (np.arange(n) + 0.5) * h
    p = push_function(vote, tau)
    if len(p.stable) == 0:
        return FunnelBitmap(phi, np.full(n, -1), float(tau))
    fin = p(phi)
    target = np.floor(fin / h + 1e-9).astype(int) % n
    return FunnelBitmap(phi, target, float(tau))


@dataclass(frozen=True)
class BitmapPlan:
    """A plan found on the grid: its length and the actions (radians)."""

    length: int
    model: str
    actions: tuple        # push: (alpha, delta); conveyor: (side, beta)
    final_cell: int
    resolution: float


def _reduce(cells: np.ndarray, per_period: int) -> tuple:
    return tuple(np.unique(cells % per_period).tolist())


def bitmap_plan(part: Part, friction: Friction, spec: FeederSpec = None, *,
                resolution: float = RESOLUTION, tau_step: float = np.radians(0.5),
                beta_step: float = np.radians(1.0), n_mu: int = 5) -> BitmapPlan:
    """Breadth-first search over compositions of shifted funnel bitmaps.

    Parameters
    ----------
    part, friction, spec
        As for :func:`feederplan.plan.solve`. For a friction range the
        outcome of an action is the union over ``n_mu`` friction values.
    resolution : float
        Grid cell (radians); rounded so that a symmetry period is a whole
        number of cells.
    tau_step, beta_step : float
        Grids of push directions (inside the smallest friction cone, where
        a push is friction-proof) and of fence angles.

    Returns
    -------
    BitmapPlan

    Raises
    ------
    NoPlanError
        No composition of at most ``spec.max_length`` steps on the grid.

    Examples
    --------
    >>> from feederplan.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> [bitmap_plan(rect, Friction(mu)).length for mu in (0.0, 0.6)]
    [2, 1]
    """
    spec = FeederSpec() if spec is None else spec
    vote = vote_curve(part)
    k = part.symmetry
    per_period = max(1, int(round(part.period / resolution)))
    n = per_period * k
    h = TWO_PI / n
    mus = friction.samples(n_mu)

    if spec.model == "push":
        dlo, dhi = spec.delta_range
        lo = max(dlo, 0.5 * np.pi - friction.theta_lo)
        hi = min(dhi, 0.5 * np.pi + friction.theta_lo)
        if lo > hi:
            raise NoPlanError("bitmap planner: no friction-proof push direction is allowed", reason="rolls")
        deltas = np.unique(np.concatenate([np.arange(lo, hi + 1e-12, tau_step), [lo, hi]]))
        # friction-proof: tau = delta for every mu of the range
        actions = [(("push", float(d)), [funnel_bitmap(vote, float(d), n)]) for d in deltas]
        shifts = np.arange(per_period)          # alpha modulo the period, in cells
    else:
        blo, bhi = spec.checked_beta_range(friction)
        betas = np.arange(blo, bhi + 1e-12, beta_step)
        actions = []
        for side in ("left", "right"):
            fbs = [funnel_bitmap(vote, float(0.5 * np.pi + (-1 if side == "left" else 1) * np.arctan(m)), n)
                   for m in mus]
            actions.append(((side, None), fbs))
    actions = [(a, fbs) for a, fbs in actions if all((fb.target >= 0).all() for fb in fbs)]
    if not actions:
        raise NoPlanError("bitmap planner: every admissible push rolls the part", reason="rolls")

    def image(cells, fbs):
        return np.unique(np.concatenate([fb.target[cells % n] for fb in fbs]))

    full = np.arange(n)
    if spec.model == "push":
        level = {}
        for (_kind, d), fbs in actions:
            s = _reduce(image(full, fbs), per_period)
            level.setdefault(_canonical(s, per_period), (s, [(0.0, d)]))
        for depth in range(1, spec.max_length + 1):
            for s, path in level.values():
                if len(s) == 1:
                    return BitmapPlan(depth, "push", tuple(path), s[0], h)
            if depth == spec.max_length:
                break
            nxt = {}
            for s, path in level.values():
                cells = np.array(s)
                for (_kind, d), fbs in actions:
                    idx = (cells[None, :] + shifts[:, None])          # (shifts, |s|)
                    out = np.concatenate([fb.target[idx % n] for fb in fbs], axis=1) % per_period
                    out.sort(axis=1)
                    rows, first = np.unique(out, axis=0, return_index=True)
                    for row, a in zip(rows, first):
                        t = tuple(np.unique(row).tolist())
                        ck = _canonical(t, per_period)
                        if ck not in nxt:
                            nxt[ck] = (t, path + [(float(shifts[a] * h), d)])
            level = {ck: v for ck, v in nxt.items()}
        raise NoPlanError(f"bitmap planner: no plan of at most {spec.max_length} steps", reason="length")

    # conveyor: a state is (cells relative to the last fence, side, beta index)
    bcells = [(b, int(round(b / h))) for b in betas]
    level = {}
    for (side, _), fbs in actions:
        s = _reduce(image(full, fbs), per_period)
        for bi, (b, _c) in enumerate(bcells):
            level.setdefault((s, side, bi), [(side, float(b))])
    for depth in range(1, spec.max_length + 1):
        for (s, _side, _bi), path in level.items():
            if len(s) == 1:
                return BitmapPlan(depth, "conveyor", tuple(path), s[0], h)
        if depth == spec.max_length:
            break
        nxt = {}
        for (s, side, bi), path in level.items():
            off_prev = np.pi - betas[bi] if side == "left" else betas[bi]
            cells = np.array(s)
            for (nside, _), fbs in actions:
                if spec.alternate and nside == side:
                    continue
                for nbi, b in enumerate(betas):
                    off = np.pi - b if nside == "left" else b
                    shift = int(round((off_prev - off) / h))
                    t = _reduce(image(cells + shift, fbs), per_period)
                    nxt.setdefault((t, nside, nbi), path + [(nside, float(b))])
        level = nxt
    raise NoPlanError(f"bitmap planner: no plan of at most {spec.max_length} fences", reason="length")


def _canonical(cells: tuple, per_period: int) -> tuple:
    """Rotation-invariant key of a set of cells (smallest rotation of its gaps)."""
    c = list(cells)
    gaps = [(c[(i + 1) % len(c)] - c[i]) % per_period or per_period for i in range(len(c))]
    doubled = gaps + gaps
    return min(tuple(doubled[i:i + len(c)]) for i in range(len(c)))
