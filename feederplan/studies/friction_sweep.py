"""Friction sweeps: plans, stable orientations and a robust recommendation over a grid of mu.

:func:`sweep` takes one part or a catalogue of parts and a grid of fence
friction values and, at every grid mu,

* solves the shortest plan for each action model
  (:func:`feederplan.planning.plan.solve` with ``Friction(mu)``; a
  :class:`~feederplan.errors.NoPlanError` gives length None and its reason),
* counts the stable orientations of the normal push (tau = 90 deg) and of
  the pushes on the friction-cone lines (tau = 90 -+ theta), over the whole
  circle of orientations (not modulo the part's symmetry),
* says whether a push rolls the part (a cone-line push with no stable
  orientation, MECHANICS.md "No sink"),
* places mu among the part's exact critical friction values
  (:func:`feederplan.mechanics.critical.critical_mu`): the open interval between two
  neighbouring critical values, or ``[c, c]`` when mu *is* one.

It then recommends, per part and model, the friction interval over which ONE
plan (one fence design, one push sequence) works for every mu in it:
shortest length first, then the widest interval (in mu), then the largest
margin. The plan is solved for the range, ``Friction(mu_i, mu_j)`` (robust
over it by construction, verified at 21 mu values), and re-verified at EVERY
grid mu inside its interval.

The recommendation search
-------------------------
A recommended plan must keep a margin (``min_margin``, 1 deg by default)
from every funnel boundary and, for pushes, in its push direction: a window
grown to the very edge of feasibility would otherwise come with a plan that
grazes a boundary (MECHANICS.md, "Pitfalls"). Let L* be the shortest length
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

Conveyor fences and jamming
---------------------------
A fence steeper than 90 deg - theta jams the part. Where the part file's
``feeder.beta_deg`` reaches that angle at some grid mu, the sweep keeps the
fences it allows that do not jam (cuts the range to 90 - theta - 2 deg, the
library's default margin) and says so in the row's ``conveyor_note``; where
no allowed fence lets the part slide, the conveyor has no plan at that mu.
The part file's other feeder settings (push directions, alternation, belt
width, longest plan) are used as given.

Parallel and distributed runs
-----------------------------
``jobs > 1`` spreads the work over a :class:`concurrent.futures.ProcessPoolExecutor`
(forked workers, or a fork server when this process runs threads); ``dask=ADDRESS`` sends it to an existing
``dask.distributed`` scheduler (the optional extra ``feederplan[dask]``).
Results are ordered by (part, mu, model) and do not depend on how they were
computed: the JSON of a sweep is the same for any ``jobs``.

References
----------
.. [1] The seed paper, sections 3.2-3.3 (the extended PSD, critical friction).
.. [2] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10, 1993.

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")
>>> res = sweep([rect], "0:1:0.25", models=("push",), n_starts=1000)
>>> [(r.mu, r.length("push")) for r in res.rows]
[(0.0, 2), (0.25, 2), (0.5, 2), (0.75, 1), (1.0, 1)]
>>> rec = res.recommendation("rect", "push")
>>> rec.interval, rec.length, rec.reverified_ok
((0.75, 1.0), 1, True)
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ConfigError, NoPlanError
from ..geometry.part import Part
from ..mechanics.critical import critical_mu
from ..mechanics.friction import Friction
from ..mechanics.funnels import push_function
from ..mechanics.vote import vote_curve
from ..planning.feeder import MODELS, FeederSpec
from ..planning.verify import N_MU, N_STARTS, verify_plan

__all__ = [
    "CRITICAL_MATCH_TOL",
    "DEFAULT_MU_GRID",
    "DEFAULT_STARTS",
    "MAX_GRID",
    "ROW_KEYS",
    "ModelPoint",
    "PartSweep",
    "Recommendation",
    "SweepResult",
    "SweepRow",
    "add_arguments",
    "parse_mu_grid",
    "recommend",
    "run",
    "sweep",
]

#: The --mu default.
DEFAULT_MU_GRID = "0:1.5:0.01"
#: Initial orientations verified per friction value (grid solves, range
#: solves and the re-verification of the recommended plan).
DEFAULT_STARTS = N_STARTS
#: Most grid values a sweep takes.
MAX_GRID = 10_000
#: Grid values are rounded to this many decimals (0.05 * 10 is 0.5, not 0.5000000000000001).
GRID_DECIMALS = 12
#: A grid mu this close (relative) to a critical value lies on it.
CRITICAL_MATCH_TOL = 1e-9
#: Grid tasks per worker (smaller chunks balance better, larger ones cost less to send).
GRID_TASKS_PER_WORKER = 16
#: Smallest margin (radians) of a recommended plan, unless no grid plan has it.
MIN_MARGIN = math.radians(1.0)
#: Show the progress bar only for runs longer than this (seconds).
PROGRESS_DELAY = 1.0

#: Columns of a row, in the order of the CSV file and the JSON objects.
ROW_KEYS = ("part", "mu", "push_length", "push_margin_deg", "push_reason",
            "conveyor_length", "conveyor_margin_deg", "conveyor_reason", "conveyor_note",
            "stable_normal", "stable_right_line", "stable_left_line", "rolls",
            "critical_interval", "at_critical")

_MODEL_CHOICES = {**{m: (m,) for m in MODELS}, "both": ("push", "conveyor"), "all": MODELS}


def _deg(x) -> float | None:
    """Degrees rounded like Plan.to_dict; None for inf (a one-step plan has no margin)."""
    if x is None or not np.isfinite(x):
        return None
    return float(np.round(np.degrees(x), 9))


# --------------------------------------------------------------------------
# the grid


def parse_mu_grid(text, *, flag: str = "--mu") -> np.ndarray:
    """The friction grid of ``LO:HI:STEP`` (or one value), ascending.

    Values are ``LO + k * STEP`` for k = 0, 1, ... up to HI (included when
    the step lands on it), rounded to 12 decimals.

    Parameters
    ----------
    text : str
        ``"0:1.5:0.01"``, or one number.
    flag : str
        Named at the start of error messages.

    Returns
    -------
    ndarray, shape (n,)

    Raises
    ------
    ConfigError
        Not numbers, LO > HI, STEP <= 0, negative friction, or more than
        :data:`MAX_GRID` values.

    Examples
    --------
    >>> parse_mu_grid("0:1:0.25").tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> parse_mu_grid("0:1:0.05")[10]
    np.float64(0.5)
    >>> parse_mu_grid("0.3").tolist()
    [0.3]
    >>> parse_mu_grid("1:0:0.1")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: --mu: expected LO:HI:STEP with LO <= HI, got '1:0:0.1'
    >>> parse_mu_grid("abc")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: --mu: expected LO:HI:STEP (numbers, e.g. 0:1.5:0.01) or one number, got 'abc'
    """
    s = str(text).strip()
    fields = s.split(":")
    try:
        vals = [float(f) for f in fields]
    except ValueError:
        vals = None
    if vals is None or len(vals) not in (1, 3):
        raise ConfigError(f"{flag}: expected LO:HI:STEP (numbers, e.g. 0:1.5:0.01) or one number, got {s!r}")
    if not all(math.isfinite(v) for v in vals):
        raise ConfigError(f"{flag}: expected finite numbers, got {s!r}")
    if len(vals) == 1:
        lo = hi = vals[0]
        step = 1.0
    else:
        lo, hi, step = vals
    if lo < 0:
        raise ConfigError(f"{flag}: expected friction >= 0, got {s!r}")
    if lo > hi:
        raise ConfigError(f"{flag}: expected LO:HI:STEP with LO <= HI, got {s!r}")
    if step <= 0:
        raise ConfigError(f"{flag}: expected LO:HI:STEP with STEP > 0, got {s!r}")
    ratio = (hi - lo) / step
    if not ratio < MAX_GRID:
        raise ConfigError(f"{flag}: expected at most {MAX_GRID} friction values, got "
                          f"{'more' if not math.isfinite(ratio) else int(ratio) + 1} from {s!r}")
    n = int(math.floor(ratio * (1 + 1e-12) + 1e-9)) + 1
    return np.round(lo + step * np.arange(n), GRID_DECIMALS)


def _grid(mu, flag="--mu") -> np.ndarray:
    if isinstance(mu, str):
        return parse_mu_grid(mu, flag=flag)
    g = np.atleast_1d(np.asarray(mu, dtype=float)).ravel()
    if len(g) == 0:
        raise ConfigError(f"{flag}: expected at least one friction value, got none")
    if not np.all(np.isfinite(g)) or np.any(g < 0):
        raise ConfigError(f"{flag}: expected finite friction values >= 0, got {g.tolist()!r:.80}")
    if np.any(np.diff(g) <= 0):
        raise ConfigError(f"{flag}: expected strictly ascending friction values, got {g.tolist()!r:.80}")
    if len(g) > MAX_GRID:
        raise ConfigError(f"{flag}: expected at most {MAX_GRID} friction values, got {len(g)}")
    return g


def _critical_place(mu: float, crit: np.ndarray):
    """(lo, hi, on_critical): the critical-mu interval that contains mu."""
    for c in crit:
        if abs(mu - c) <= CRITICAL_MATCH_TOL * max(1.0, c):
            return float(c), float(c), True
    below = crit[crit < mu]
    above = crit[crit > mu]
    lo = float(below[-1]) if len(below) else 0.0
    hi = float(above[0]) if len(above) else math.inf
    return lo, hi, False


# --------------------------------------------------------------------------
# results


@dataclass(frozen=True)
class ModelPoint:
    """The shortest plan of one model at one friction value (radians).

    Attributes
    ----------
    length : int or None
        None when there is no plan (``reason`` says why).
    margin, direction_margin : float
        The plan's margins (inf for a one-step plan / a push that no
        friction change can spoil; NaN without a plan).
    reason : str or None
        The :class:`NoPlanError` message, or why the model was not solved.
    note : str or None
        Conveyor: how the fence angles were cut to avoid jamming.
    """

    length: int | None
    margin: float = math.nan
    direction_margin: float = math.nan
    reason: str | None = None
    note: str | None = None


@dataclass(frozen=True)
class SweepRow:
    """One grid friction value of one part.

    Attributes
    ----------
    part : str
        The part's label in the sweep (its name; name and file when names repeat).
    mu : float
    index : int
        Position of mu on the grid.
    results : dict of str to ModelPoint
        One entry per swept model.
    stable_normal, stable_right_line, stable_left_line : int
        Stable orientations over the whole circle of the normal push
        (tau = 90 deg) and of the cone-line pushes tau = 90 - theta (right,
        every delta <= 90 - theta) and 90 + theta (left).
    rolls : bool
        A cone-line push has no stable orientation: the part rolls along
        the fence for as long as it is pushed.
    critical_interval : (float, float)
        The critical friction values around mu (0 below the first, inf above
        the last); ``(c, c)`` when mu is the critical value c.
    at_critical : bool
        mu is a critical value (within :data:`CRITICAL_MATCH_TOL`).
    """

    part: str
    mu: float
    index: int
    results: dict
    stable_normal: int
    stable_right_line: int
    stable_left_line: int
    rolls: bool
    critical_interval: tuple
    at_critical: bool

    def length(self, model: str) -> int | None:
        r = self.results.get(model)
        return None if r is None else r.length

    def to_dict(self) -> dict:
        """The JSON row (degrees; null for a missing plan or an infinite margin)."""
        d = {"part": self.part, "mu": float(self.mu)}
        for m in (m for m in MODELS if m in ("push", "conveyor") or m in self.results):
            r = self.results.get(m)
            d[f"{m}_length"] = None if r is None else r.length
            d[f"{m}_margin_deg"] = None if r is None or r.length is None else _deg(r.margin)
            d[f"{m}_reason"] = None if r is None else r.reason
            if m == "conveyor":
                d["conveyor_note"] = None if r is None else r.note
        lo, hi = self.critical_interval
        d.update(stable_normal=self.stable_normal, stable_right_line=self.stable_right_line,
                 stable_left_line=self.stable_left_line, rolls=bool(self.rolls),
                 critical_interval=[lo, None if math.isinf(hi) else hi],
                 at_critical=bool(self.at_critical))
        return {k: d[k] for k in ROW_KEYS}


@dataclass(frozen=True, eq=False)
class Recommendation:
    """The widest friction interval one shortest plan covers, for one part and model.

    Attributes
    ----------
    part : str
    model : {"push", "conveyor"}
    plan : Plan or None
        The range plan (None when no grid mu has a plan; ``reason`` says why).
    interval : (float, float) or None
        [mu_lo, mu_hi], grid values.
    indices : (int, int) or None
        Their positions on the grid.
    reason : str or None
    reverification : tuple of (float, Verification)
        The plan re-simulated at every grid mu of the interval.
    range_solves : int
        Range plans solved by the search.
    windows : tuple of (float, float)
        The maximal windows found (candidates), ascending.
    critical_inside : tuple of float
        Critical friction values inside the interval (the plan works across them).
    required_margin, asked_margin : float
        The smallest plan margin the search accepted and the one asked for
        (radians): the first is 0 when no grid plan had the second.
    """

    part: str
    model: str
    plan: object = None
    interval: tuple | None = None
    indices: tuple | None = None
    reason: str | None = None
    reverification: tuple = ()
    range_solves: int = 0
    windows: tuple = ()
    critical_inside: tuple = ()
    required_margin: float = 0.0
    asked_margin: float = 0.0

    @property
    def length(self) -> int | None:
        return None if self.plan is None else self.plan.length

    @property
    def width(self) -> float | None:
        return None if self.interval is None else float(self.interval[1] - self.interval[0])

    @property
    def reverified_ok(self) -> bool:
        """Every grid mu of the interval: every start ended in the final orientation."""
        return bool(self.reverification) and all(v.ok for _, v in self.reverification)

    def to_dict(self) -> dict:
        if self.plan is None:
            return {"model": self.model, "interval": None, "length": None, "reason": self.reason,
                    "required_margin_deg": _deg(self.required_margin)}
        ver = self.reverification
        starts = ver[0][1].n_starts if ver else 0
        mins = [v.min_margin for _, v in ver]
        return {
            "model": self.model,
            "interval": [float(self.interval[0]), float(self.interval[1])],
            "width": self.width,
            "length": self.length,
            "margin_deg": _deg(self.plan.margin),
            "required_margin_deg": _deg(self.required_margin),
            "direction_margin_deg": _deg(self.plan.direction_margin),
            "critical_mu_inside": [float(c) for c in self.critical_inside],
            "range_solves": self.range_solves,
            "candidate_windows": [[float(a), float(b)] for a, b in self.windows],
            "plan": self.plan.to_dict(),
            "reverification": {
                "grid_mu": [float(m) for m, _ in ver],
                "starts": starts,
                "successes": [v.successes for _, v in ver],
                "success_fraction": [v.success_fraction for _, v in ver],
                "all_ok": self.reverified_ok,
                "min_margin_deg": _deg(min(mins)) if mins else None,
            },
        }


@dataclass(frozen=True, eq=False)
class PartSweep:
    """The sweep of one part: its rows (one per grid mu) and recommendations."""

    label: str
    part: Part
    spec: FeederSpec
    path: str
    critical_mu: np.ndarray
    rows: tuple
    recommendations: dict = field(default_factory=dict)

    def lengths(self, model: str) -> list:
        return [r.length(model) for r in self.rows]

    def to_dict(self) -> dict:
        return {"part": self.label, "name": self.part.name, "file": self.path or None,
                "units": self.part.units, "symmetry": self.part.symmetry,
                "critical_mu": [float(c) for c in self.critical_mu],
                "critical_theta_deg": [float(np.degrees(np.arctan(c))) for c in self.critical_mu]}


@dataclass(frozen=True, eq=False)
class SweepResult:
    """A sweep of one or more parts over one friction grid.

    Attributes
    ----------
    mu : ndarray
        The grid.
    models : tuple of str
    parts : tuple of PartSweep
        In the order given.
    n_starts : int
        Initial orientations verified per friction value.
    grid_text : str or None
        The ``LO:HI:STEP`` the grid came from.
    """

    mu: np.ndarray
    models: tuple
    parts: tuple
    n_starts: int
    grid_text: str | None = None

    @property
    def rows(self) -> list:
        """All rows, ordered by (part, mu)."""
        return [r for ps in self.parts for r in ps.rows]

    def part(self, label: str) -> PartSweep:
        for ps in self.parts:
            if ps.label == label:
                return ps
        raise KeyError(label)

    def recommendation(self, label: str, model: str) -> Recommendation:
        return self.part(label).recommendations[model]

    def to_dict(self) -> dict:
        return {
            "mu_grid": {"spec": self.grid_text, "values": [float(m) for m in self.mu]},
            "models": list(self.models),
            "starts": self.n_starts,
            "parts": [ps.to_dict() for ps in self.parts],
            "rows": [r.to_dict() for r in self.rows],
            "recommendation": {ps.label: {m: ps.recommendations[m].to_dict() for m in self.models
                                          if m in ps.recommendations}
                               for ps in self.parts},
        }

    def to_json(self, indent: int = 2) -> str:
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)

    def to_csv(self) -> str:
        """The rows as CSV (critical_interval as two columns; empty for null)."""
        buf = io.StringIO()
        keys = [k for k in ROW_KEYS if k != "critical_interval"]
        keys.insert(keys.index("at_critical"), "critical_lo")
        keys.insert(keys.index("at_critical"), "critical_hi")
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(keys)
        for r in self.rows:
            d = r.to_dict()
            d["critical_lo"], d["critical_hi"] = d.pop("critical_interval")
            w.writerow(["" if d[k] is None else (repr(d[k]) if isinstance(d[k], float) else d[k])
                        for k in keys])
        return buf.getvalue()

    def table(self) -> str:
        """The stdout table: one line per (part, mu), then critical mu and recommendations."""
        return _table(self)

    def plot(self, fig=None):
        """Plan length against mu and the extended PSD per part (see :mod:`feederplan.drawing.htmlreport`)."""
        from ..drawing.htmlreport import plot_sweep
        return plot_sweep(self, fig=fig)


# --------------------------------------------------------------------------
# computing one grid value


def _spec_at(spec: FeederSpec, model: str, mu_hi: float):
    """(spec, note, reason): the spec for friction up to mu_hi, fences cut below jamming
    (:meth:`FeederSpec.usable_beta_range`, as ``solve`` does)."""
    spec = spec.with_model(model)
    if model != "conveyor":
        return spec, None, None
    try:
        beta_range, note = spec.usable_beta_range(Friction(mu_hi), where="feeder")
    except ConfigError as err:
        return None, None, f"{err}".replace("feeder.beta_deg: ", "", 1)
    return replace(spec, beta_range=beta_range), note, None


def _solve(part, spec, model, friction, n_starts, max_length=None, n_mu=N_MU, where="feeder"):
    """(plan or None, reason, note) for one model and friction."""
    from ..planning.plan import solve

    s, note, reason = _spec_at(spec, model, friction.mu_hi)
    if s is None:
        return None, reason, None
    if max_length is not None:
        s = replace(s, max_length=max_length)
    try:
        return solve(part, friction, s, n_starts=n_starts, n_mu=n_mu, where=where), None, note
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
                n_starts: int, crit: tuple) -> list:
    """Rows for the grid values ``items`` = ((index, mu), ...) of one part (a worker task)."""
    vote = _vote(part)
    crit = np.asarray(crit, dtype=float)
    normal = push_function(vote, 0.5 * math.pi)       # the same at every mu
    out = []
    for index, mu in items:
        results = {}
        for m in models:
            plan, reason, note = _solve(part, spec, m, Friction(mu), n_starts, where=where)
            if plan is None:
                results[m] = ModelPoint(None, reason=reason, note=note)
            else:
                results[m] = ModelPoint(plan.length, float(plan.margin), float(plan.direction_margin),
                                        None, note)
        theta = math.atan(mu)
        right = push_function(vote, 0.5 * math.pi - theta)
        left = push_function(vote, 0.5 * math.pi + theta)
        lo, hi, on = _critical_place(mu, crit)
        out.append(SweepRow(part=label, mu=float(mu), index=int(index), results=results,
                            stable_normal=len(normal.stable), stable_right_line=len(right.stable),
                            stable_left_line=len(left.stable), rolls=bool(right.rolls or left.rolls),
                            critical_interval=(lo, hi), at_critical=on))
    return out


# --------------------------------------------------------------------------
# the recommendation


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
              min_margin: float = MIN_MARGIN, crit=None, where: str = "feeder") -> Recommendation:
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
        a boundary (MECHANICS.md, "Pitfalls"). When no grid plan has this
        margin the search falls back to any margin (``required_margin`` 0).
    crit : array_like, optional
        Critical friction values (computed when None).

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
            p = _solve(part, spec, model, fr, n_starts, max_length=best_len, n_mu=n_mu, where=where)[0]
            cache[(i, j)] = p if p is not None and _robustness(p) >= min_margin else None
        return cache[(i, j)]

    def feasible(i, j):
        return i == j or plan_for(i, j) is not None

    windows = []
    for s, e in _runs([g and v <= best_len for v, g in zip(lengths, good)]):
        windows.extend(_maximal_windows(s, e, feasible))
    # a window does not end on a critical value: there the plan's outcome may rest on a
    # tie (psi = tau exactly), MECHANICS.md's equality cases; inside a window it is passed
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
    vote = _vote(part)
    ver = tuple((float(m), verify_plan(vote, plan.period, plan.model, plan.steps, plan.final,
                                       Friction(float(m)), n_starts=n_starts, part=part))
                for m in mu[i:j + 1])
    inside = tuple(float(c) for c in crit if mu[i] <= c <= mu[j])
    n_range = sum(1 for (a, b) in cache if a != b)
    return Recommendation(label, model, plan=plan, interval=(float(mu[i]), float(mu[j])),
                          indices=(i, j), reverification=ver, range_solves=n_range,
                          windows=tuple((float(mu[a]), float(mu[b])) for a, b in trimmed),
                          critical_inside=inside, required_margin=min_margin, asked_margin=asked)


def _recommend_task(part, spec, label, where, model, mu, lengths, margins, n_starts, min_margin, crit):
    return recommend(part, spec, model, np.asarray(mu), list(lengths), list(margins), label=label,
                     n_starts=n_starts, min_margin=min_margin, crit=np.asarray(crit), where=where)


# --------------------------------------------------------------------------
# running tasks: in process, on local cores, on a dask cluster


def _Progress(total, enabled=None, stream=None, delay=PROGRESS_DELAY, label="sweep"):
    """A tqdm bar on `stream` (stderr), shown once the run has taken more than `delay` seconds.

    ``enabled=None`` shows it only on a terminal (tqdm's ``disable=None``); a
    run shorter than `delay` draws nothing, not even the final newline. tqdm
    is imported here, so that it costs nothing to commands without a sweep.
    """
    from tqdm import tqdm

    return tqdm(total=max(1, total), file=sys.stderr if stream is None else stream,
                disable=None if enabled is None else not enabled, delay=delay, desc=label,
                ascii=".#", mininterval=0.1, dynamic_ncols=False,
                bar_format="{desc} [{bar:30}] {n_fmt}/{total_fmt} {elapsed} (eta {remaining})")


class _Serial:
    key = staticmethod(id)

    def submit(self, fn, *args):
        return (fn, args)

    def as_completed(self, handles):
        yield from handles

    def result(self, h):
        fn, args = h
        return fn(*args)

    def close(self):
        pass


class _Local:
    """Worker processes: forked when this process runs no other thread (fast, no
    re-import of ``__main__``), else started from a fork server."""

    def __init__(self, jobs):
        import multiprocessing
        import threading
        from concurrent.futures import ProcessPoolExecutor

        methods = multiprocessing.get_all_start_methods()
        if "fork" in methods and threading.active_count() == 1:
            ctx = multiprocessing.get_context("fork")
        elif "forkserver" in methods:
            ctx = multiprocessing.get_context("forkserver")
            ctx.set_forkserver_preload(["feederplan.studies.sweep", "feederplan.planning.plan"])
        else:
            ctx = multiprocessing.get_context("spawn")
        self.pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx)

    key = staticmethod(id)

    def submit(self, fn, *args):
        return self.pool.submit(fn, *args)

    def as_completed(self, handles):
        from concurrent.futures import as_completed
        return as_completed(handles)

    def result(self, h):
        return h.result()

    def close(self):
        self.pool.shutdown(wait=True, cancel_futures=True)


class _Dask:
    def __init__(self, address):
        try:
            from distributed import Client
        except ImportError:
            raise ConfigError("--dask: running on a dask cluster needs dask.distributed: "
                              "pip install 'feederplan[dask]'") from None
        try:
            self.client = Client(address, timeout="10s", set_as_default=False)
        except (OSError, TimeoutError, ValueError, TypeError) as err:
            raise ConfigError(f"--dask {address}: cannot connect to the dask scheduler "
                              f"({type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''})") from None

    def submit(self, fn, *args):
        return self.client.submit(fn, *args, pure=False)

    def as_completed(self, handles):
        from distributed import as_completed
        return as_completed(handles, loop=self.client.loop)

    @staticmethod
    def key(h):
        return h.key

    def result(self, h):
        return h.result()

    def close(self):
        self.client.close()


def check_dask() -> None:
    """Raise a ConfigError naming the extra to install when dask.distributed is missing."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise ConfigError("--dask: running on a dask cluster needs dask.distributed: "
                          "pip install 'feederplan[dask]'") from None


def _run_all(backend, tasks, progress, order=None):
    """Run (fn, args) tasks, submitted sorted by ``order(task index)``; results in task order."""
    seq = sorted(range(len(tasks)), key=order) if order is not None else range(len(tasks))
    handles, index = [], {}
    for t in seq:
        fn, args = tasks[t]
        h = backend.submit(fn, *args)
        handles.append(h)
        index[backend.key(h)] = t
    out = [None] * len(tasks)
    for h in backend.as_completed(handles):
        out[index[backend.key(h)]] = backend.result(h)
        progress.update()
    return out


# --------------------------------------------------------------------------
# the sweep


def _as_part_files(parts):
    from ..readwrite.config import PartFile, load_part_file

    out = []
    for p in parts:
        if isinstance(p, PartFile):
            out.append(p)
        elif isinstance(p, Part):
            out.append(PartFile(part=p, friction=Friction(0.0), feeder=FeederSpec(), path=p.source or ""))
        else:
            out.append(load_part_file(p))
    return out


def _labels(pfs):
    names = [pf.part.name for pf in pfs]
    labels = []
    for pf, name in zip(pfs, names):
        label = name if names.count(name) == 1 else f"{name} ({pf.path})"
        if label in labels:
            raise ConfigError(f"parts: the part {label!r} is given twice")
        labels.append(label)
    return labels


def _models(model) -> tuple:
    if isinstance(model, str):
        if model not in _MODEL_CHOICES:
            import difflib
            near = difflib.get_close_matches(model, list(_MODEL_CHOICES), n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            names = ", ".join(repr(m) for m in _MODEL_CHOICES)
            raise ConfigError(f"--model: expected one of {names}, got {model!r}{hint}")
        return _MODEL_CHOICES[model]
    ms = tuple(model)
    bad = [m for m in ms if m not in MODELS]
    if bad or not ms:
        raise ConfigError(f"--model: expected models among {', '.join(repr(m) for m in MODELS)}, "
                          f"got {list(ms)!r}")
    return tuple(m for m in MODELS if m in ms)


def _check_int(v, flag, lo):
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
        raise ConfigError(f"{flag}: expected a whole number >= {lo}, got {v!r}")
    return int(v)


def sweep(parts: Sequence, mu=DEFAULT_MU_GRID, *, models=("push", "conveyor"), jobs: int = 1,
          n_starts: int = DEFAULT_STARTS, min_margin: float = MIN_MARGIN, dask: str | None = None,
          progress: bool | None = None, recommend_plans: bool = True,
          grid_text: str | None = None) -> SweepResult:
    """Sweep parts over a friction grid: plans, stable orientations, critical mu, recommendation.

    Parameters
    ----------
    parts : sequence of path, PartFile or Part
        One part or a catalogue. A Part alone uses the default feeder
        settings; a part file its own ``feeder:`` (with the model swept).
    mu : str or array_like
        ``"LO:HI:STEP"`` (see :func:`parse_mu_grid`) or ascending values.
    models : str or sequence of str
        ``"push"``, ``"conveyor"``, ``"both"`` or a sequence of models.
    jobs : int
        Worker processes (1: in this process).
    n_starts : int
        Initial orientations verified per friction value (at least 1000).
    min_margin : float
        Smallest margin of a recommended plan (radians), see :func:`recommend`.
    dask : str, optional
        Address of a dask.distributed scheduler to run on instead.
    progress : bool, optional
        Draw a progress bar on stderr; default: when stderr is a terminal.
    recommend_plans : bool
        Search the recommended interval (the costly part for long grids).

    Returns
    -------
    SweepResult

    Raises
    ------
    ConfigError
        A bad grid, model, job count or part file; dask missing or
        unreachable.
    """
    grid = _grid(mu)
    if grid_text is None and isinstance(mu, str):
        grid_text = mu
    ms = _models(models)
    jobs = _check_int(jobs, "--jobs", 1)
    n_starts = _check_int(n_starts, "--starts", 1000)
    if not (isinstance(min_margin, (int, float)) and 0 <= min_margin < math.pi):
        raise ConfigError(f"--min-margin: expected an angle from 0 to 180 deg, got {min_margin!r}")
    pfs = _as_part_files(parts)
    if not pfs:
        raise ConfigError("parts: expected at least one part file, got none")
    labels = _labels(pfs)
    crits = [tuple(float(c) for c in critical_mu(_vote(pf.part))) for pf in pfs]
    wheres = [f"{pf.path or pf.part.name}: feeder" for pf in pfs]

    if dask is not None:
        backend = _Dask(dask)
        workers = max(1, sum(backend.client.nthreads().values()))
    elif jobs > 1:
        backend, workers = _Local(jobs), jobs
    else:
        backend, workers = _Serial(), 1
    chunk = 1 if workers == 1 else max(1, math.ceil(len(grid) / (GRID_TASKS_PER_WORKER * workers)))
    items = list(enumerate(float(m) for m in grid))
    grid_tasks, owner = [], []
    for k, pf in enumerate(pfs):
        for c in range(0, len(items), chunk):
            grid_tasks.append((_grid_chunk, (pf.part, pf.feeder, labels[k], wheres[k],
                                             tuple(items[c:c + chunk]), ms, n_starts, crits[k])))
            owner.append(k)
    # the costliest parts (most vote-curve knots) first, for a balanced end; results
    # are put back in order, so the order of work changes nothing in them
    cost = [len(pf.part.hull) for pf in pfs]
    n_rec = len(pfs) * len(ms) if recommend_plans else 0
    bar = _Progress(len(grid_tasks) + n_rec, enabled=progress)
    try:
        chunks = _run_all(backend, grid_tasks, bar, order=lambda t: -cost[owner[t]])
        rows = [[] for _ in pfs]
        for t, res in enumerate(chunks):
            rows[owner[t]].extend(res)
        recs = [{} for _ in pfs]
        if recommend_plans:
            rec_tasks, keys = [], []
            for k, pf in enumerate(pfs):
                for m in ms:
                    ordered = sorted(rows[k], key=lambda r: r.index)
                    lengths = tuple(r.length(m) for r in ordered)
                    margins = tuple(min(r.results[m].margin, r.results[m].direction_margin)
                                    for r in ordered)
                    rec_tasks.append((_recommend_task, (pf.part, pf.feeder, labels[k], wheres[k], m,
                                                        tuple(float(x) for x in grid), lengths, margins,
                                                        n_starts, min_margin, crits[k])))
                    keys.append((k, m))
            done = _run_all(backend, rec_tasks, bar, order=lambda t: -cost[keys[t][0]])
            for (k, m), rec in zip(keys, done):
                recs[k][m] = rec
    finally:
        bar.close()
        backend.close()
    parts_out = tuple(PartSweep(label=labels[k], part=pf.part, spec=pf.feeder, path=pf.path,
                                critical_mu=np.asarray(crits[k]),
                                rows=tuple(sorted(rows[k], key=lambda r: r.index)),
                                recommendations=recs[k])
                      for k, pf in enumerate(pfs))
    return SweepResult(mu=grid, models=ms, parts=parts_out, n_starts=n_starts, grid_text=grid_text)


# --------------------------------------------------------------------------
# text output


def _fmt_len(p: ModelPoint | None) -> tuple:
    if p is None:
        return "", ""
    if p.length is None:
        return "none", ""
    return str(p.length), ("-" if not np.isfinite(p.margin) else f"{np.degrees(p.margin):.2f}")


def _fmt_mu(x) -> str:
    return "inf" if math.isinf(x) else f"{x:.6g}"


def _interval_text(row: SweepRow) -> str:
    lo, hi = row.critical_interval
    if row.at_critical:
        return f"= {_fmt_mu(lo)} (critical)"
    return f"({_fmt_mu(lo)}, {_fmt_mu(hi)})"


def recommendation_text(rec: Recommendation) -> str:
    """One line describing a recommendation.

    Examples
    --------
    >>> recommendation_text(Recommendation("rect", "push", reason="no plan at any grid mu"))
    'rect push: no recommendation (no plan at any grid mu)'
    """
    if rec.plan is None:
        return f"{rec.part} {rec.model}: no recommendation ({rec.reason})"
    lo, hi = rec.interval
    from ..readwrite.report import NOUNS
    unit = NOUNS[rec.model][rec.length != 1]

    def deg(x):
        return "-" if not np.isfinite(x) else f"{np.degrees(x):.2f} deg"

    margin = f"margin {deg(rec.plan.margin)}"
    if rec.model == "push":
        margin += f", push direction margin {deg(rec.plan.direction_margin)}"
    if rec.required_margin < rec.asked_margin:
        margin += f" (no grid plan keeps the {np.degrees(rec.asked_margin):g} deg asked for)"
    n = len(rec.reverification)
    ok = sum(1 for _, v in rec.reverification if v.ok)
    starts = rec.reverification[0][1].n_starts if n else 0
    across = (" (across critical mu " + ", ".join(f"{c:.6g}" for c in rec.critical_inside) + ")"
              if rec.critical_inside else "")
    return (f"{rec.part} {rec.model}: {rec.length} {unit} for mu in [{lo:g}, {hi:g}] "
            f"(width {hi - lo:.6g}){across}, {margin}; re-verified at {n} grid mu x {starts} starts: "
            + ("all succeeded" if ok == n else f"{n - ok} FAILED"))


def _table(res: SweepResult) -> str:
    w = max([4] + [len(ps.label) for ps in res.parts])
    head = f"{'part':<{w}} {'mu':>8}"
    for m in res.models:
        head += f" {m:>8} {'margin':>7}"
    head += f" {'stable n/r/l':>12} {'rolls':>5}  critical interval"
    lines = [head]
    for r in res.rows:
        line = f"{r.part:<{w}} {r.mu:8.4g}"
        for m in res.models:
            a, b = _fmt_len(r.results.get(m))
            line += f" {a:>8} {b:>7}"
        counts = f"{r.stable_normal}/{r.stable_right_line}/{r.stable_left_line}"
        line += f" {counts:>12} {'yes' if r.rolls else 'no':>5}  {_interval_text(r)}"
        lines.append(line)
    lines.append("margin: deg ('-' for one step); stable: orientations of the normal push / the right "
                 "(90 - theta) / the left (90 + theta) cone-line push")
    for ps in res.parts:
        crit = ", ".join(f"{c:.6g}" for c in ps.critical_mu) or "none"
        lines.append(f"critical mu of {ps.label}: {crit}")
    if any(ps.recommendations for ps in res.parts):
        lines.append("recommended (one plan over the widest friction interval of the shortest length):")
        for ps in res.parts:
            for m in res.models:
                if m in ps.recommendations:
                    lines.append("  " + recommendation_text(ps.recommendations[m]))
    return "\n".join(lines)


# --------------------------------------------------------------------------
# the command line (wired into feederplan.cli.main as ``feederplan sweep``)


def add_arguments(parser) -> None:
    """Add the ``sweep`` options to an argparse parser (see :func:`run`)."""
    import argparse

    parser.add_argument("parts", nargs="+", metavar="part", help="part files (YAML); several make a catalogue")
    parser.add_argument("--mu", default=DEFAULT_MU_GRID,
                        help=f"friction grid LO:HI:STEP (default {DEFAULT_MU_GRID})")
    parser.add_argument("--model", default="both",
                        help="push, conveyor, squeeze, push-grasp, both (push and conveyor, the default) or all")
    parser.add_argument("--jobs", "-j", type=int, default=1, help="worker processes (default 1)")
    parser.add_argument("--starts", type=int, default=DEFAULT_STARTS,
                        help=f"initial orientations verified per friction value (default {DEFAULT_STARTS})")
    parser.add_argument("--min-margin", type=float, default=math.degrees(MIN_MARGIN), metavar="DEG",
                        help="smallest margin of a recommended plan in degrees "
                        f"(default {math.degrees(MIN_MARGIN):g})")
    parser.add_argument("--json", action="store_true", help="print the sweep as JSON")
    parser.add_argument("--csv", metavar="FILE", help="write the rows as CSV")
    parser.add_argument("-o", "--output", metavar="DIR", help="write an HTML report per part and an index")
    parser.add_argument("--plot", metavar="FILE", help="plan length against mu and the extended PSD "
                        "(.png, .svg, .pdf)")
    parser.add_argument("--dask", metavar="ADDRESS", help="run on a dask.distributed scheduler "
                        "(pip install 'feederplan[dask]')")
    parser.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                        help="progress bar on stderr (default: when stderr is a terminal)")


PICTURE_SUFFIXES = (".png", ".svg", ".pdf")


def _check_file(path, flag, suffixes=None):
    if path is None:
        return
    path = os.fspath(path)
    if suffixes is not None:
        ext = os.path.splitext(path)[1].lower()
        if ext not in suffixes:
            raise ConfigError(f"{flag} {path}: expected a file ending in {', '.join(suffixes)}, "
                              f"got {ext or 'no suffix'!r}")
    if os.path.isdir(path):
        raise ConfigError(f"{flag} {path}: expected a file name, got a directory")
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise ConfigError(f"{flag} {path}: the directory {d} does not exist")


def _check_dir(path, flag):
    if path is None:
        return
    path = os.fspath(path)
    if os.path.exists(path) and not os.path.isdir(path):
        raise ConfigError(f"{flag} {path}: expected a directory, got a file")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise ConfigError(f"{flag} {path}: the directory {parent} does not exist")


def run(args) -> int:
    """Run ``feederplan sweep`` from parsed arguments; returns the exit code (0).

    ``args`` has ``parts`` (paths), ``mu`` (``"LO:HI:STEP"``), ``model``
    (``"push"``, ``"conveyor"`` or ``"both"``), ``jobs``, ``json``, ``csv``,
    ``output``, ``plot`` and ``dask``; ``starts`` and ``progress`` are
    optional. Outputs are rendered completely before any is written, and
    each is written atomically.

    Raises
    ------
    ConfigError
        One line, naming the flag (``--mu``, ``--model``, ``--jobs``,
        ``--starts``, ``--csv``, ``--plot``, ``-o``, ``--dask``) or the part file.
    """
    from ..readwrite.report import write_atomic

    mu_text = getattr(args, "mu", None) or DEFAULT_MU_GRID
    grid = parse_mu_grid(mu_text)
    models = _models(getattr(args, "model", None) or "both")
    jobs = _check_int(getattr(args, "jobs", 1), "--jobs", 1)
    starts = _check_int(getattr(args, "starts", DEFAULT_STARTS), "--starts", 1000)
    mm = getattr(args, "min_margin", None)
    mm = math.degrees(MIN_MARGIN) if mm is None else mm
    if isinstance(mm, bool) or not isinstance(mm, (int, float)) or not (0 <= mm < 180):
        raise ConfigError(f"--min-margin: expected degrees from 0 to 180, got {mm!r}")
    csv_path = getattr(args, "csv", None)
    plot_path = getattr(args, "plot", None)
    out_dir = getattr(args, "output", None)
    address = getattr(args, "dask", None)
    _check_file(csv_path, "--csv")
    _check_file(plot_path, "--plot", PICTURE_SUFFIXES)
    _check_dir(out_dir, "-o")
    if address is not None:
        check_dask()
    parts = list(getattr(args, "parts", None) or [])
    if not parts:
        raise ConfigError("parts: expected at least one part file, got none")
    res = sweep(parts, grid, models=models, jobs=jobs, n_starts=starts, min_margin=math.radians(mm),
                dask=address,
                progress=getattr(args, "progress", None), grid_text=mu_text)
    # render everything first: nothing is written unless all of it is ready
    plot_bytes = None
    if plot_path:
        from ..drawing.htmlreport import figure_bytes
        plot_bytes = figure_bytes(res.plot(), os.path.splitext(plot_path)[1][1:].lower())
    pages = None
    if out_dir:
        from ..drawing.htmlreport import render_report
        pages = render_report(res)
    csv_text = res.to_csv() if csv_path else None
    if csv_text is not None:
        write_atomic(csv_path, csv_text)
    if plot_bytes is not None:
        write_atomic(plot_path, plot_bytes)
    if pages is not None:
        from ..drawing.htmlreport import write_pages
        write_pages(pages, out_dir)
    print(res.to_json() if getattr(args, "json", False) else res.table())
    return 0
