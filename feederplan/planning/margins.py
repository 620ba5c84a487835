"""The margin of a given plan, measured as the planner defines it.

The planner's margin of a step (:attr:`feederplan.planning.plan.Plan.margin`,
the JSON's ``margin_deg``) is how far the two ends of the smallest arc
holding the orientations possible before the step lie inside the free cells
of the step's blocked intervals (the funnel boundaries, or over a friction
range the orientations they sweep), on the side away from the arc: the arc
may turn by less than that, either way, and still land where the plan needs
it. Boundaries *inside* the arc do not count: crossing one changes which
orientation the part reaches next, not whether the plan works.

:func:`plan_margins` measures it for a plan the planner did not build (one
read back from a plan file, or the bitmap planner's), from the orientations
each step can leave: the proof's sets where there is a proof, else those the
re-simulation reaches.
"""

from __future__ import annotations

import numpy as np

from .arcs import SPAN_TOL, free_gaps
from .model import NotProved, feeder_model

__all__ = ["plan_margins"]


def _reached(part, vote, model, steps, friction, n_starts: int, n_mu: int) -> list:
    """The orientations (radians, relative to each step's frame) the re-simulation leaves after each step."""
    from .verify import stratified_starts

    start = stratified_starts(n_starts)
    sets = [[] for _ in steps]
    for mu in friction.samples(n_mu):
        x, previous = start, None
        for k, st in enumerate(steps):
            f = model.step_function(part, vote, st, float(mu))
            if f is None:           # the step jams the part: nothing after it
                break
            x = f(x + model.shift(previous, st))
            sets[k].append(x[np.isfinite(x)])
            previous = st
    return [np.concatenate(s) if s else np.zeros(0) for s in sets]


def _distinct(x, period: float, tol: float = 1e-9) -> np.ndarray:
    v = np.sort(np.mod(np.asarray(x, float), period))
    if len(v) == 0:
        return v
    return v[np.concatenate([[True], np.diff(v) > tol])]


def _arc_margin(x, period: float, lo3, hi3) -> float:
    """The margin of the orientations ``x`` (distinct, in [0, period)) in the free cells (lo3, hi3).

    The arc is the smallest one holding ``x``; where several are as small (a
    tie of gaps), the one whose run of cells is shorter than a period and
    whose margin is largest (an arc whose run goes all the way round cannot
    be the planner's).
    """
    if len(x) == 1:
        gaps, starts = np.array([period]), x
    else:
        gaps = np.diff(np.append(x, x[0] + period))
        starts = np.roll(x, -1)
    best = 0.0
    for g in np.flatnonzero(gaps >= gaps.max() - SPAN_TOL):
        a = float(starts[g])
        b = a + period - float(gaps[g])
        ca = int(np.searchsorted(lo3, a, side="right")) - 1
        cb = int(np.searchsorted(lo3, b, side="right")) - 1
        if ca < 0 or cb < 0 or a >= hi3[ca] or b >= hi3[cb] or hi3[cb] - lo3[ca] >= period:
            continue
        best = max(best, float(min(a - lo3[ca], hi3[cb] - b)))
    return best


def plan_margins(part, vote, period: float, model, steps, friction, *, sets=None, bounds=None,
                 n_starts: int = 1000, n_mu: int = 5) -> tuple:
    """Each step's margin (radians): inf for the first, 0 where an arc end lies on a boundary.

    Parameters
    ----------
    part : Part
    vote : VoteCurve
    period : float
        Symmetry period (radians).
    model : FeederModel or str
    steps : sequence
        The model's typed steps.
    friction : Friction
    sets : sequence of ndarray, optional
        The orientations possible after each step (the proof's
        :attr:`~feederplan.planning.verify.Proof.sets`); default: those the
        re-simulation reaches from ``n_starts`` starts at ``n_mu`` friction values.
    bounds : ToleranceBounds, optional
        A tolerance class: the boundaries of every part of it
        (:meth:`~feederplan.planning.model.FeederModel.step_functions`).

    Examples
    --------
    >>> import feederplan as fp
    >>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> plan = fp.solve(rect, fp.Friction(0.0), n_starts=500)
    >>> m = plan_margins(rect, fp.vote_curve(rect), plan.period, "push", plan.steps, plan.friction)
    >>> round(float(np.degrees(m[1])), 3) == round(float(np.degrees(plan.margin)), 3)
    True
    """
    model = feeder_model(model)
    if sets is None or len(sets) != len(steps):
        sets = _reached(part, vote, model, steps, friction, n_starts, n_mu)
    out = [np.inf]
    klass = bounds is not None and not bounds.exact and model.class_maps and vote.exact
    for k in range(1, len(steps)):
        x = _distinct(np.asarray(sets[k - 1], float) + model.shift(steps[k - 1], steps[k]), period)
        if klass:       # the class's own maps: their free cells, and each rest widened by its pad
            try:
                before = model.class_map(part, vote, steps[k - 1], friction, bounds)
                m = model.class_map(part, vote, steps[k], friction, bounds)
            except NotProved:
                m = None
            if m is None or before is None:
                out.append(0.0)
                continue
            prev = _distinct(np.asarray(sets[k - 1], float), period)
            p = before.pad_of(prev) if before.pads is not None else np.zeros(len(prev))
            shift = model.shift(steps[k - 1], steps[k])
            x = _distinct(np.concatenate([prev + shift - p, prev + shift + p]), period)
            lo, hi = m.lo, m.hi
            lo3 = np.concatenate([lo - period, lo, lo + period])
            hi3 = np.concatenate([hi - period, hi, hi + period])
            out.append(_arc_margin(x, period, lo3, hi3) if len(x) and len(lo) else 0.0)
            continue
        try:
            _, (blo, bhi) = model.step_functions(part, vote, steps[k], friction, k, bounds)
        except NotProved:
            out.append(0.0)
            continue
        lo, hi = free_gaps(blo, bhi, period, min_width=0.0)
        if len(x) == 0 or len(lo) == 0:
            out.append(0.0)
            continue
        lo3 = np.concatenate([lo - period, lo, lo + period])
        hi3 = np.concatenate([hi - period, hi, hi + period])
        out.append(_arc_margin(x, period, lo3, hi3))
    return tuple(out)
