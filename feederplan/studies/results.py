"""The results of a friction sweep: small frozen dataclasses that carry their grid.

:class:`ModelPoint` is one model's shortest plan at one friction value,
:class:`SweepRow` one grid value of one part (the plans, the stable
orientations of the normal and cone-line pushes, the critical interval),
:class:`Recommendation` the widest friction interval one plan covers,
:class:`PartSweep` one part's rows and recommendations, and
:class:`SweepResult` the whole sweep with its grid. Angles are radians;
``to_dict`` gives the JSON objects (degrees, null for a missing plan or an
infinite margin). The text table, the CSV and the JSON text are written by
:mod:`feederplan.readwrite.sweep_report`, the pictures and HTML pages by
:mod:`feederplan.drawing.htmlreport`.

Examples
--------
>>> import math
>>> row = SweepRow(part="rect", mu=0.3, index=0, results={"push": ModelPoint(2, math.radians(18.0), math.inf)},
...                stable_normal=4, stable_right_line=4, stable_left_line=4, rolls=False,
...                critical_interval=(0.0, 0.5), at_critical=False)
>>> row.length("push"), row.length("conveyor")
(2, None)
>>> d = row.to_dict()
>>> d["push_margin_deg"], d["conveyor_length"], d["critical_interval"]
(18.0, None, [0.0, 0.5])
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..geometry.part import Part
from ..planning.feeder import FeederSpec
from ..planning.model import model_names

#: How the recommended row is picked from the trade-off table (the JSON's ``rule``).
PICK_RULE = ("the shortest plan whose friction interval is at least half as wide as the widest row's "
             "(rows whose push directions also keep the margin first)")

__all__ = ["PICK_RULE", "ROW_KEYS", "ModelPoint", "PartSweep", "Recommendation", "SweepResult", "SweepRow"]

#: Columns of a row, in the order of the CSV file and the JSON objects.
ROW_KEYS = ("part", "mu", "push_length", "push_margin_deg", "push_reason",
            "conveyor_length", "conveyor_margin_deg", "conveyor_reason", "conveyor_note",
            "stable_normal", "stable_right_line", "stable_left_line", "rolls",
            "critical_interval", "at_critical")


def _deg(x) -> float | None:
    """Degrees rounded like Plan.to_dict; None for inf (a one-step plan has no margin)."""
    if x is None or not np.isfinite(x):
        return None
    return float(np.round(np.degrees(x), 9))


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
        for m in (m for m in model_names() if m in ("push", "conveyor") or m in self.results):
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
    """The trade-off row a designer would pick, for one part and model.

    Attributes
    ----------
    part : str
    model : str
    plan : Plan or None
        The row's plan (None when there is none; ``reason`` says why).
    interval : (float, float) or None
        [mu_lo, mu_hi], the row's ends (from the mechanics, not the grid);
        None for a model without friction (squeezes).
    indices : (int, int) or None
        Unused (kept for callers of 0.2).
    reason : str or None
    reverification : tuple of (float, Verification)
        The plan re-simulated at every grid mu of its proved interval.
    range_solves : int
        Friction intervals the trade-off search tried.
    windows : tuple of (float, float)
        The trade-off rows' intervals, by length.
    critical_inside : tuple of float
        Critical friction values inside the interval (the plan works across them).
    required_margin, asked_margin : float
        The smallest plan margin the search accepted and the one asked for
        (radians): the first is 0 when no plan had the second.
    tradeoff : Tradeoff or None
        The whole trade-off table (:mod:`feederplan.planning.tradeoff`).
    limited_by : (str, str) or None
        What limits each end of the interval.
    proved : (float, float) or None
        The interval the plan is proved on (open ends moved inside).
    lower_bound : bool
        The interval rests on the conveyor's non-exhaustive range search.
    note : str or None
        Why a model has no friction interval.
    jumps : tuple of (float or None)
        Per pair of neighbouring grid values, where the grid's shortest
        length changes (:func:`feederplan.planning.tradeoff.length_jumps`),
        None where it does not: the sweep plot draws its steps there.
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
    tradeoff: object = None
    limited_by: tuple | None = None
    proved: tuple | None = None
    lower_bound: bool = False
    note: str | None = None
    jumps: tuple = ()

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
        table = None if self.tradeoff is None else self.tradeoff.to_dict()
        if self.plan is None:
            return {"model": self.model, "interval": None, "length": None, "reason": self.reason,
                    "required_margin_deg": _deg(self.required_margin), "tradeoff": table}
        if self.interval is None:       # no friction interval: one plan for every mu
            return {"model": self.model, "interval": None, "length": self.length, "reason": None,
                    "note": self.note, "margin_deg": _deg(self.plan.margin), "tradeoff": None,
                    "plan": self.plan.to_dict()}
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
            "limited_by": list(self.limited_by),
            "proved_interval": [float(self.proved[0]), float(self.proved[1])],
            "lower_bound": bool(self.lower_bound),
            "rule": PICK_RULE,
            "critical_mu_inside": [float(c) for c in self.critical_inside],
            "intervals_searched": self.range_solves,
            "tradeoff": table,
            "plan": self.plan.to_dict(),
            "reverification": {
                "grid_mu": [float(m) for m, _ in ver],
                "starts": starts,
                "successes": [v.successes for _, v in ver],
                "success_fraction": [v.success_fraction for _, v in ver],
                "all_ok": self.reverified_ok,
                "closest_boundary_deg": _deg(min(mins)) if mins else None,     # not a margin (Plan.verification)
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
    skipped : tuple of (str, str, bool)
        The parts left out: (path or label, the error's one line, whether it
        was an internal error, a bug) (:func:`feederplan.studies.sweep`).

    See Also
    --------
    feederplan.readwrite.sweep_report.sweep_table, feederplan.readwrite.sweep_report.sweep_csv,
    feederplan.readwrite.sweep_report.sweep_json : The text outputs.
    feederplan.drawing.sweep.plot_sweep : The picture.
    """

    mu: np.ndarray
    models: tuple
    parts: tuple
    n_starts: int
    grid_text: str | None = None
    skipped: tuple = ()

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
            **({"skipped": [{"part": p, "message": msg, "internal_error": bool(bug)} for p, msg, bug in self.skipped]}
               if self.skipped else {}),
        }
