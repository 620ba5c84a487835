"""The recommendation of a sweep: the trade-off row a designer would pick, re-verified.

:func:`recommend` takes one part, one model and the sweep's grid, and builds
the trade-off table over the grid's friction range
(:func:`feederplan.planning.tradeoff.tradeoff`): for each plan length, the
widest friction interval over which ONE plan (one push sequence, one fence
design) holds with the required margin, its ends found from the mechanics
(a critical value, the friction cone, the margin, or the range), not from
the grid. The recommendation is the row
:func:`~feederplan.planning.tradeoff.pick` takes: the shortest whose interval
is at least half as wide as the widest row's, preferring rows whose push
directions also keep the margin. Its plan (proved on the row's interval,
re-simulated with 10,000 starts at 21 friction values) is re-verified at
EVERY grid mu inside its interval.

A recommended plan keeps a margin (``min_margin``, 1 deg by default) from
every funnel boundary: an interval grown to the very edge of feasibility
would otherwise come with a plan that grazes a boundary (docs/planning.md,
margins). When no plan has that margin anywhere in the range, the table is
built without one (``required_margin`` 0) and the text says so.

Squeezes have no friction interval: the jaws are frictionless, so the
plan is the same at every mu (``interval`` None).

The references are those of :mod:`feederplan.studies.friction_sweep` (the
seed paper's extended PSD, Goldberg's plans).

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")
>>> rec = recommend(rect, FeederSpec(), "push", [0.0, 0.2, 0.4, 0.6, 0.8], [2, 2, 2, 1, 1], n_starts=1000)
>>> rec.interval, rec.length, rec.limited_by, [v.ok for _, v in rec.reverification]
((0.0, 0.8), 2, ('range', 'range'), [True, True, True, True, True])
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry.part import Part
from ..mechanics.critical import critical_mu
from ..mechanics.friction import Friction
from ..planning.feeder import FeederSpec
from ..planning.model import feeder_model
from ..planning.tradeoff import length_jumps, tradeoff
from ..planning.verify import N_MU, verify_plan
from .results import Recommendation
from .solving import DEFAULT_STARTS, _solve, _vote

__all__ = ["MIN_MARGIN", "recommend"]

#: Smallest margin (radians) of a recommended plan, unless no grid plan has it.
MIN_MARGIN = math.radians(1.0)


def recommend(part: Part, spec: FeederSpec, model: str, mu, lengths, margins=None, *,
              label: str | None = None, n_starts: int = DEFAULT_STARTS, n_mu: int = N_MU,
              min_margin: float = MIN_MARGIN, crit=None, where: str = "feeder",
              tolerance=None) -> Recommendation:
    """The trade-off row a designer would pick over the grid's friction range, re-verified at its grid mu.

    Parameters
    ----------
    part : Part
    spec : FeederSpec
        Feeder limits (the model is set from ``model``).
    model : str
        A registered model.
    mu : array_like, shape (n,)
        The friction grid, ascending: the range is [mu[0], mu[-1]].
    lengths : sequence of int or None, shape (n,)
        The shortest plan's length at each grid mu (None: no plan): when
        every one is None there is no recommendation.
    margins : sequence of float, optional
        Unused (the grid's margins; kept for the sweep's tasks).
    label : str, optional
        The part's label (default its name).
    n_starts, n_mu : int
        Re-simulation sample of the recommended plan (``n_starts`` also at
        every grid mu of its interval).
    min_margin : float
        Smallest margin of every trade-off row's plan (radians, default 1 deg).
    crit : array_like, optional
        Critical friction values (computed when None).
    tolerance : Tolerance, optional
        Plan for this tolerance class (:func:`feederplan.solve`).

    Returns
    -------
    Recommendation
        With the whole trade-off table (``tradeoff``).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")
    >>> recommend(rect, FeederSpec(), "push", [0.0], [None]).reason
    'no plan at any grid mu'
    >>> sq = recommend(rect, FeederSpec(), "squeeze", [0.0, 0.5], [2, 2], n_starts=1000)
    >>> sq.interval, sq.length, sq.reason
    (None, 2, None)
    """
    mu = np.asarray(mu, dtype=float)
    label = part.name if label is None else label
    asked = min_margin
    if not any(v is not None for v in lengths):
        return Recommendation(label, model, reason="no plan at any grid mu",
                              required_margin=min_margin, asked_margin=asked)
    if not feeder_model(model).uses_friction:
        plan, reason, _ = _solve(part, spec, model, Friction(float(mu[0])), n_starts, n_mu=1, where=where,
                                 tolerance=tolerance)
        return Recommendation(label, model, plan=plan, reason=reason, required_margin=0.0, asked_margin=asked,
                              note=f"the {feeder_model(model).nouns[1]} are frictionless: one plan for every mu")
    crit = critical_mu(_vote(part)) if crit is None else np.asarray(crit, dtype=float)
    jumps = length_jumps(part, spec, model, mu, list(lengths), tolerance=tolerance, crit=crit)
    t = tradeoff(part, spec, model, (float(mu[0]), float(mu[-1])), min_margin=min_margin, tolerance=tolerance,
                 n_starts=n_starts, crit=crit, label=label, where=where)
    if not t.rows and min_margin > 0:       # nothing keeps the margin asked for: take what there is
        min_margin = 0.0
        t = tradeoff(part, spec, model, (float(mu[0]), float(mu[-1])), min_margin=0.0, tolerance=tolerance,
                     n_starts=n_starts, crit=crit, label=label, where=where)
    if not t.rows:
        return Recommendation(label, model, reason=t.reason, required_margin=min_margin, asked_margin=asked,
                              tradeoff=t, jumps=jumps)
    row = t.recommended
    plan = row.plan
    vote = _vote(plan.part)         # the planned part: the drawing's, or its tolerance class's
    lo, hi = row.proved
    ver = tuple((float(m), verify_plan(vote, plan.period, plan.model, plan.steps, plan.final,
                                       Friction(float(m)), n_starts=n_starts, part=plan.part,
                                       tolerant=plan.tolerance))
                for m in mu if lo <= m <= hi)
    inside = tuple(float(c) for c in crit if row.mu_lo < c < row.mu_hi)
    return Recommendation(label, model, plan=plan, interval=(row.mu_lo, row.mu_hi), reverification=ver,
                          range_solves=t.evaluations, windows=tuple((r.mu_lo, r.mu_hi) for r in t.rows),
                          critical_inside=inside, required_margin=min_margin, asked_margin=asked,
                          tradeoff=t, limited_by=row.limited_by, proved=row.proved, lower_bound=row.lower_bound,
                          jumps=jumps)


def _recommend_task(part, spec, label, where, model, mu, lengths, margins, n_starts, min_margin, crit,
                    tolerance=None):
    return recommend(part, spec, model, np.asarray(mu), list(lengths), list(margins), label=label,
                     n_starts=n_starts, min_margin=min_margin, crit=np.asarray(crit), where=where,
                     tolerance=tolerance)
