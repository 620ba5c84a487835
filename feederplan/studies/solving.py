"""One friction value of a sweep: the shortest plan per model, the stable counts, the vote cache.

``_solve`` solves one model at one friction value or range
(:func:`feederplan.planning.plan.solve`), with the conveyor's fences cut
below jamming (``_spec_at``, see "Conveyor fences and jamming" in
:mod:`feederplan.studies.friction_sweep`); a
:class:`~feederplan.errors.NoPlanError` becomes data (no plan, and its
reason). ``_grid_chunk`` is the worker task of the grid: the
:class:`~feederplan.studies.results.SweepRow` of some grid values of one
part. ``_vote`` keeps the vote curves per process, by the part's geometry
(worker processes receive the parts pickled, again and again).

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> from feederplan.mechanics.friction import Friction
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")
>>> plan, reason, note = _solve(rect, FeederSpec(), "push", Friction(0.6), 1000)
>>> plan.length, reason, note
(1, None, None)
>>> (row,) = _grid_chunk(rect, FeederSpec(), "rect", "feeder", ((0, 0.3),), ("push",), 1000, (0.5, 2.0))
>>> row.length("push"), row.stable_normal, row.critical_interval, row.at_critical
(2, 4, (0.0, 0.5), False)
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..errors import ConfigError, NoPlanError
from ..geometry.part import Part
from ..mechanics.friction import Friction
from ..mechanics.funnels import push_function
from ..mechanics.vote import vote_curve
from ..planning.actions import cached_push_function
from ..planning.feeder import FeederSpec
from ..planning.verify import N_MU, N_STARTS
from .grid import _critical_place
from .results import ModelPoint, SweepRow

__all__ = ["DEFAULT_STARTS", "VOTE_CACHE_SIZE"]

#: Initial orientations verified per friction value (grid solves, range
#: solves and the re-verification of the recommended plan).
DEFAULT_STARTS = N_STARTS


def _spec_at(spec: FeederSpec, model: str, mu_hi: float, part: Part):
    """(spec, note, reason): the spec for friction up to mu_hi as the model prepares it
    (:meth:`FeederModel.prepare`: fences cut below jamming, as ``solve`` does)."""
    spec = spec.with_model(model)
    try:
        spec, notes = spec.feeder.prepare(spec, Friction(mu_hi), part, where="feeder")
    except ConfigError as err:
        return None, None, f"{err}".replace("feeder.beta_deg: ", "", 1)
    return spec, (notes[0] if notes else None), None


def _solve(part, spec, model, friction, n_starts, max_length=None, n_mu=N_MU, where="feeder", tolerance=None):
    """(plan or None, reason, note) for one model and friction (for the tolerance class ``tolerance``)."""
    from ..planning.solver import solve

    s, note, reason = _spec_at(spec, model, friction.mu_hi, part)
    if s is None:
        return None, reason, None
    if max_length is not None:
        s = replace(s, max_length=max_length)
    try:
        return solve(part, friction, s, n_starts=n_starts, n_mu=n_mu, where=where, tolerance=tolerance), None, note
    except NoPlanError as err:
        return None, str(err), note


_VOTES: dict = {}
#: Vote curves kept per process (a worker meets the same parts again and again).
VOTE_CACHE_SIZE = 32


def _vote(part: Part):
    """vote_curve(part), cached per process by the part's geometry (parts arrive pickled)."""
    key = (part.name, part.symmetry, part.com.tobytes(), part.hull.tobytes(), part.outline.tobytes(),
           np.asarray(part.hull_curved).tobytes())
    v = _VOTES.get(key)
    if v is None:
        if len(_VOTES) >= VOTE_CACHE_SIZE:
            _VOTES.clear()
        v = _VOTES[key] = vote_curve(part)
    return v


def _grid_chunk(part: Part, spec: FeederSpec, label: str, where: str, items: tuple, models: tuple,
                n_starts: int, crit: tuple, tolerance=None) -> list:
    """Rows for the grid values ``items`` = ((index, mu), ...) of one part (a worker task)."""
    vote = _vote(part)
    crit = np.asarray(crit, dtype=float)
    normal = push_function(vote, 0.5 * math.pi)       # the same at every mu
    out = []
    for index, mu in items:
        results = {}
        for m in models:
            plan, reason, note = _solve(part, spec, m, Friction(mu), n_starts, where=where, tolerance=tolerance)
            if plan is None:
                results[m] = ModelPoint(None, reason=reason, note=note)
            else:
                results[m] = ModelPoint(plan.length, float(plan.margin), float(plan.direction_margin),
                                        None, note)
        theta = Friction(mu).theta_hi       # as the fences take it: the planner's push functions are reused
        right = cached_push_function(vote, 0.5 * math.pi - theta)
        left = cached_push_function(vote, 0.5 * math.pi + theta)
        lo, hi, on = _critical_place(mu, crit)
        out.append(SweepRow(part=label, mu=float(mu), index=int(index), results=results,
                            stable_normal=len(normal.stable), stable_right_line=len(right.stable),
                            stable_left_line=len(left.stable), rolls=bool(right.rolls or left.rolls),
                            critical_interval=(lo, hi), at_critical=on))
    return out
