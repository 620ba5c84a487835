"""The recommendation of a sweep: the widest friction interval one shortest plan covers.

:func:`recommend` takes one part, one model and the grid plan lengths, and
returns the friction interval over which ONE plan (one fence design, one
push sequence) works for every mu in it: shortest length first, then the
widest interval (in mu), then the largest margin. The plan is solved for the
range, ``Friction(mu_i, mu_j)`` (robust over it by construction, verified at
21 mu values), and re-verified at EVERY grid mu inside its interval.

The recommendation search
-------------------------
A recommended plan must keep a margin (``min_margin``, 1 deg by default)
from every funnel boundary and, for pushes, in its push direction: a window
grown to the very edge of feasibility would otherwise come with a plan that
grazes a boundary (docs/planning.md, margins). Let L* be the shortest length
of a grid plan with that margin. A range plan works at every mu of its range,
so it is at least as long as the point plans: a window of length L* lies in a
*run* of consecutive grid points whose plans have length L* and the margin.
Feasibility is monotone (a plan for a window is a plan for every
sub-window), so the maximal feasible windows of a run are found by
alternating searches over one end at a time (a gallop, then a bisection):
for a start i the last end j such that a plan of length L* with the margin
exists for [mu_i, mu_j], then the first start that reaches j + 1. A run is
tried whole first, the common case of one plan covering it; range solves
are capped at ``max_length = L*``, so an infeasible window fails fast. The
critical friction values cut the runs where the topology of the PSD
changes; a window is not left ending on a critical value, where the outcome
may rest on a tie (psi = tau exactly).

The references are those of :mod:`feederplan.studies.friction_sweep` (the
seed paper's extended PSD, Goldberg's plans).

Examples
--------
>>> _maximal_windows(0, 5, lambda i, j: j - i <= 2)       # windows of at most 3 grid values
[(0, 2), (1, 3), (2, 4), (3, 5)]
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry.part import Part
from ..mechanics.critical import critical_mu
from ..mechanics.friction import Friction
from ..planning.feeder import FeederSpec
from ..planning.verify import N_MU, verify_plan
from .grid import CRITICAL_MATCH_TOL
from .results import Recommendation
from .solving import DEFAULT_STARTS, _solve, _vote

__all__ = ["MIN_MARGIN", "recommend"]

#: Smallest margin (radians) of a recommended plan, unless no grid plan has it.
MIN_MARGIN = math.radians(1.0)


def _runs(flags):
    """Maximal runs [s, e] of consecutive indices where ``flags`` is true."""
    runs, s = [], None
    for k, v in enumerate(list(flags) + [False]):
        if v and s is None:
            s = k
        elif not v and s is not None:
            runs.append((s, k - 1))
            s = None
    return runs


def _boundary(pred, good, bad):
    """Narrow ``good`` (pred True) and ``bad`` (pred False) to neighbours; return ``good``."""
    while abs(bad - good) > 1:
        mid = (good + bad) // 2
        if pred(mid):
            good = mid
        else:
            bad = mid
    return good


def _last_true(pred, lo, hi):
    """Largest k in [lo, hi] with pred(k), pred(lo) known True, pred monotone (True then False)."""
    if lo == hi or pred(hi):
        return hi
    good, bad, step = lo, hi, 1
    while good + step < bad:          # gallop from the known end
        if pred(good + step):
            good += step
            step *= 2
        else:
            bad = good + step
            break
    return _boundary(pred, good, bad)


def _first_true(pred, lo, hi):
    """Smallest k in [lo, hi] with pred(k), pred(hi) known True, pred monotone (False then True)."""
    return _boundary(pred, hi, lo - 1)


def _maximal_windows(s, e, feasible):
    """The maximal feasible windows [i, j] of the run [s, e] (every [k, k] feasible)."""
    out = []
    i, j = s, s
    while True:
        j = _last_true(lambda jj, i=i: feasible(i, jj), j, e)
        out.append((i, j))
        if j == e:
            return out
        i = _first_true(lambda ii, j=j: feasible(ii, j + 1), i + 1, j + 1)
        j += 1


def _robustness(plan) -> float:
    """The smaller of a plan's orientation margin and push-direction margin (radians)."""
    return min(plan.margin, plan.direction_margin)


def _score(plan, lo, hi):
    return (-plan.length, hi - lo, plan.margin, plan.direction_margin, -lo)


def recommend(part: Part, spec: FeederSpec, model: str, mu, lengths, margins=None, *,
              label: str | None = None, n_starts: int = DEFAULT_STARTS, n_mu: int = N_MU,
              min_margin: float = MIN_MARGIN, crit=None, where: str = "feeder",
              tolerance=None) -> Recommendation:
    """The widest friction interval of the grid one shortest plan covers, re-verified.

    Parameters
    ----------
    part : Part
    spec : FeederSpec
        Feeder limits (the model is set from ``model``).
    model : {"push", "conveyor"}
    mu : array_like, shape (n,)
        The friction grid, ascending.
    lengths : sequence of int or None, shape (n,)
        The shortest plan's length at each grid mu (None: no plan).
    margins : sequence of float, shape (n,), optional
        Those plans' margins (radians): the smaller of the orientation margin
        (inf for one step) and the push-direction margin. Default: all inf.
    label : str, optional
        The part's label (default its name).
    n_starts, n_mu : int
        Verification sample of the range solves; ``n_starts`` is also used
        for the re-verification at every grid mu of the interval.
    min_margin : float
        Smallest margin accepted (radians, default 1 deg), both for the
        orientations (distance to a funnel boundary) and for the push
        directions (how far tau may move before the push function changes):
        a window grown to the very edge of feasibility has a plan that grazes
        a boundary (docs/planning.md, margins). When no grid plan has this
        margin the search falls back to any margin (``required_margin`` 0).
    crit : array_like, optional
        Critical friction values (computed when None).
    tolerance : Tolerance, optional
        Plan for this tolerance class (:func:`feederplan.solve`); None takes
        the drawing as exact.

    Returns
    -------
    Recommendation
        Shortest length, then widest interval (mu_hi - mu_lo), then largest
        margin (then direction margin, then the lower interval). An interval
        does not end on a critical value (where the outcome may rest on a tie,
        psi = tau exactly) unless nothing else is left.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")
    >>> rec = recommend(rect, FeederSpec(), "push", [0.0, 0.2, 0.4, 0.6, 0.8], [2, 2, 2, 1, 1],
    ...                 n_starts=1000)
    >>> rec.interval, rec.length, [v.ok for _, v in rec.reverification]
    ((0.6, 0.8), 1, [True, True])
    >>> recommend(rect, FeederSpec(), "push", [0.0], [None]).reason
    'no plan at any grid mu'
    """
    mu = np.asarray(mu, dtype=float)
    label = part.name if label is None else label
    crit = critical_mu(_vote(part)) if crit is None else np.asarray(crit, dtype=float)
    lengths = list(lengths)
    margins = [math.inf] * len(lengths) if margins is None else \
        [math.nan if m is None else float(m) for m in margins]
    on_crit = [any(abs(m - c) <= CRITICAL_MATCH_TOL * max(1.0, c) for c in crit) for m in mu]
    asked = min_margin
    if not any(v is not None for v in lengths):
        return Recommendation(label, model, reason="no plan at any grid mu",
                              required_margin=min_margin, asked_margin=asked)
    if not any(v is not None and m >= min_margin for v, m in zip(lengths, margins)):
        min_margin = 0.0        # nothing has the margin asked for: take what there is
    good = [v is not None and m >= min_margin for v, m in zip(lengths, margins)]
    best_len = min([v for v, g, oc in zip(lengths, good, on_crit) if g and not oc]
                   or [v for v, g in zip(lengths, good) if g])
    cache = {}

    def plan_for(i, j):
        if (i, j) not in cache:
            fr = Friction(mu[i]) if i == j else Friction(mu[i], mu[j])
            p = _solve(part, spec, model, fr, n_starts, max_length=best_len, n_mu=n_mu, where=where,
                       tolerance=tolerance)[0]
            cache[(i, j)] = p if p is not None and _robustness(p) >= min_margin else None
        return cache[(i, j)]

    def feasible(i, j):
        return i == j or plan_for(i, j) is not None

    windows = []
    for s, e in _runs([g and v <= best_len for v, g in zip(lengths, good)]):
        windows.extend(_maximal_windows(s, e, feasible))
    # a window does not end on a critical value: there the plan's outcome may rest on a
    # tie (psi = tau exactly), the ties of docs/mechanics.md; inside a window it is passed
    trimmed = []
    for i, j in windows:
        if on_crit[i] and i < j:
            i += 1
        if on_crit[j] and j > i:
            j -= 1
        trimmed.append((i, j))
    trimmed = sorted(set(trimmed))
    robust = [w for w in trimmed if not (w[0] == w[1] and on_crit[w[0]])]
    cands = [(i, j, plan_for(i, j)) for i, j in (robust or trimmed)]
    cands = [c for c in cands if c[2] is not None]
    if not cands:   # a point plan could not be solved again at the capped length
        return Recommendation(label, model, reason="internal: no plan of the shortest length was found again",
                              required_margin=min_margin, asked_margin=asked)
    i, j, plan = max(cands, key=lambda c: _score(c[2], mu[c[0]], mu[c[1]]))
    vote = _vote(plan.part)         # the planned part: the drawing's, or its tolerance class's
    ver = tuple((float(m), verify_plan(vote, plan.period, plan.model, plan.steps, plan.final,
                                       Friction(float(m)), n_starts=n_starts, part=plan.part,
                                       tolerant=plan.tolerance))
                for m in mu[i:j + 1])
    inside = tuple(float(c) for c in crit if mu[i] <= c <= mu[j])
    n_range = sum(1 for (a, b) in cache if a != b)
    return Recommendation(label, model, plan=plan, interval=(float(mu[i]), float(mu[j])),
                          indices=(i, j), reverification=ver, range_solves=n_range,
                          windows=tuple((float(mu[a]), float(mu[b])) for a, b in trimmed),
                          critical_inside=inside, required_margin=min_margin, asked_margin=asked)


def _recommend_task(part, spec, label, where, model, mu, lengths, margins, n_starts, min_margin, crit,
                    tolerance=None):
    return recommend(part, spec, model, np.asarray(mu), list(lengths), list(margins), label=label,
                     n_starts=n_starts, min_margin=min_margin, crit=np.asarray(crit), where=where,
                     tolerance=tolerance)
