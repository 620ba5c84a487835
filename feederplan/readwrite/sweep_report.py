"""Text outputs of a friction sweep: the stdout table, the recommendation line, CSV and JSON.

:func:`sweep_table` is what ``feederplan sweep`` prints: one line per
(part, mu) with each model's plan length and margin, the stable counts and
the critical interval, then the critical friction values and one
:func:`recommendation_text` line per part and model. :func:`sweep_csv` gives
the rows (:data:`feederplan.studies.results.ROW_KEYS`, the critical interval
as two columns), :func:`sweep_json` the whole
:meth:`~feederplan.studies.results.SweepResult.to_dict`. Angles are degrees
here, radians in the results. The HTML pages are in
:mod:`feederplan.drawing.htmlreport`.

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> from feederplan.studies import sweep
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")
>>> res = sweep([rect], "0:1:0.5", models="push", n_starts=1000)
>>> lines = sweep_table(res).splitlines()
>>> for line in lines[:4]:
...     print(line)
part       mu     push  margin stable n/r/l rolls  critical interval
rect        0        2   18.43        4/4/4    no  (0, 0.5)
rect      0.5        2   18.43        4/4/2    no  = 0.5 (critical)
rect        1        1       -        4/2/2    no  (0.5, 2)
>>> lines[5]
'critical mu of rect: 0.5, 2'
>>> print(sweep_csv(res).splitlines()[2])
rect,0.5,2,18.434948823,,,,,,4,4,2,False,0.5,0.5,True
>>> json.loads(sweep_json(res))["recommendation"]["rect"]["push"]["interval"]
[0.0, 1.0]
"""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np

from ..planning.model import feeder_model
from ..studies.results import PICK_RULE, ROW_KEYS, ModelPoint, Recommendation, SweepResult, SweepRow

__all__ = ["recommendation_text", "sweep_csv", "sweep_json", "sweep_table", "tradeoff_text"]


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


def _mu_text(x: float) -> str:
    return f"{x:.6g}"


def recommendation_text(rec: Recommendation) -> str:
    """One line describing a recommendation.

    Examples
    --------
    >>> recommendation_text(Recommendation("rect", "push", reason="no plan at any grid mu"))
    'rect push: no recommendation (no plan at any grid mu)'
    """
    if rec.plan is None:
        return f"{rec.part} {rec.model}: no recommendation ({rec.reason})"
    unit = feeder_model(rec.model).noun(rec.length)

    def deg(x):
        return "-" if not np.isfinite(x) else f"{np.degrees(x):.2f} deg"

    margin = f"margin {deg(rec.plan.margin)}"
    if np.isfinite(rec.plan.direction_margin):
        margin += f", push direction margin {deg(rec.plan.direction_margin)}"
    if rec.interval is None:
        return f"{rec.part} {rec.model}: {rec.length} {unit} at every mu ({rec.note}), {margin}"
    lo, hi = rec.interval
    if rec.required_margin < rec.asked_margin:
        margin += f" (no plan keeps the {np.degrees(rec.asked_margin):g} deg asked for)"
    n = len(rec.reverification)
    ok = sum(1 for _, v in rec.reverification if v.ok)
    starts = rec.reverification[0][1].n_starts if n else 0
    across = ("; across critical mu " + ", ".join(f"{c:.6g}" for c in rec.critical_inside)
              if rec.critical_inside else "")
    ends = f"ends: {rec.limited_by[0]}, {rec.limited_by[1]}"
    bound = "; a lower bound: the range search for fences is not exhaustive" if rec.lower_bound else ""
    return (f"{rec.part} {rec.model}: {rec.length} {unit} for mu in [{_mu_text(lo)}, {_mu_text(hi)}] "
            f"(width {hi - lo:.4g}; {ends}{across}{bound}), {margin}; re-verified at {n} grid mu x {starts} "
            "starts: " + ("all succeeded" if ok == n else f"{n - ok} FAILED"))


def tradeoff_text(rec: Recommendation, indent: str = "    ") -> str:
    """The trade-off table of a recommendation, a line per plan length ("" when it has none).

    Examples
    --------
    >>> tradeoff_text(Recommendation("rect", "squeeze"))
    ''
    """
    t = rec.tradeoff
    if t is None or not t.rows:
        return ""

    def deg(x):
        return "-" if not np.isfinite(x) else f"{np.degrees(x):.2f}"

    lines = [f"{indent}{'length':>6}  {'mu interval':<22} {'limited by':<20} {'margin':>7} {'push dir':>8}"]
    for k, r in enumerate(t.rows):
        iv = f"[{_mu_text(r.mu_lo)}, {_mu_text(r.mu_hi)}]" + ("+" if r.lower_bound else "")
        mark = "  <- recommended" if k == t.pick else ""
        lines.append(f"{indent}{r.length:>6}  {iv:<22} {r.limited_by[0] + ', ' + r.limited_by[1]:<20} "
                     f"{deg(r.margin):>7} {deg(r.direction_margin):>8}{mark}")
    return "\n".join(lines)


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
        lines.append(f"trade-off (per plan length, the widest friction interval one plan holds over with the "
                     f"margin; recommended: {PICK_RULE}):")
        bound = False
        for ps in res.parts:
            for m in res.models:
                if m in ps.recommendations:
                    rec = ps.recommendations[m]
                    lines.append("  " + recommendation_text(rec))
                    table = tradeoff_text(rec)
                    if table:
                        lines.append(table)
                    bound = bound or any(r.lower_bound for r in (rec.tradeoff.rows if rec.tradeoff else ()))
        lines.append("margins in deg ('-': none needed); push dir: how far a push direction may be off; "
                     "limited by: critical mu, friction cone, margin, or the range swept"
                     + ("; +: a lower bound (fences over a range are found by a search that is not exhaustive)"
                        if bound else ""))
    return "\n".join(lines)


def sweep_table(res: SweepResult) -> str:
    """The stdout table: one line per (part, mu), then critical mu and recommendations."""
    return _table(res)


def sweep_json(res: SweepResult, indent: int = 2) -> str:
    """The sweep as JSON text (:meth:`~feederplan.studies.results.SweepResult.to_dict`; no NaN)."""
    return json.dumps(res.to_dict(), indent=indent, allow_nan=False)


def sweep_csv(res: SweepResult) -> str:
    """The rows as CSV (critical_interval as two columns; empty for null)."""
    buf = io.StringIO()
    keys = [k for k in ROW_KEYS if k != "critical_interval"]
    keys.insert(keys.index("at_critical"), "critical_lo")
    keys.insert(keys.index("at_critical"), "critical_hi")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(keys)
    for r in res.rows:
        d = r.to_dict()
        d["critical_lo"], d["critical_hi"] = d.pop("critical_interval")
        w.writerow(["" if d[k] is None else (repr(d[k]) if isinstance(d[k], float) else d[k])
                    for k in keys])
    return buf.getvalue()
