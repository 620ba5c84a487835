"""Text, JSON and YAML reports of parts, push functions and plans (degrees)."""

from __future__ import annotations

import os

import numpy as np

from ..errors import ConfigError
from ..geometry.part import Part
from ..mechanics.critical import critical_mu, friction_intervals
from ..mechanics.funnels import PushFunction
from ..mechanics.vote import VoteCurve, vote_curve
from ..planning.plan import LONG_PLAN, SMALL_MARGIN, Plan

#: Plans with a smaller margin (radians) get a warning.

__all__ = ["part_summary", "stable_dict", "stable_table", "critical_dict", "critical_table",
           "plan_table", "plan_json", "plan_yaml", "write_atomic"]


def _d(x, nd=3):
    return f"{np.degrees(x):.{nd}f}"


def _pt(p):
    """A point for text: 4 significant digits, float noise (below 1e-9 of the point's size) as 0."""
    q = np.asarray(p, dtype=float)
    q = np.where(np.abs(q) < 1e-9 * max(1.0, float(np.max(np.abs(q)))), 0.0, q)
    return f"({q[0]:.4g}, {q[1]:.4g})"


def _touch_words(touches, *, either: bool) -> str:
    """What touches each jaw, in words: the edges first; "one jaw" and "the other" when a squeeze
    cannot tell the part's two halves apart (``either``), else "the lower jaw" and "the upper one".

    Examples
    --------
    >>> t = (("lower", "vertex", (0, 0)), ("upper", "edge", ((0, 3), (4, 0))))
    >>> _touch_words(t, either=True)
    'edge (0, 3) - (4, 0) on one jaw, vertex (0, 0) on the other'
    >>> _touch_words(t, either=False)
    'edge (0, 3) - (4, 0) on the upper jaw, vertex (0, 0) on the lower one'
    """
    def words(kind, pts):
        if kind == "edge":
            return "edge " + " - ".join(_pt(q) for q in pts)
        return f"{'vertex' if kind == 'vertex' else 'curve at'} {_pt(pts)}"

    first, second = sorted(touches, key=lambda t: t[1] != "edge")
    if either:
        return f"{words(*first[1:])} on one jaw, {words(*second[1:])} on the other"
    return f"{words(*first[1:])} on the {first[0]} jaw, {words(*second[1:])} on the {second[0]} one"


def tolerance_lines(tp) -> list:
    """What a tolerance class does to a part, in a few lines (nothing for the drawing taken as exact)."""
    if tp is None or tp.tolerance.exact:
        return ["tolerance: none (the drawing is taken as exact)"] if tp is not None else []
    lines = [f"tolerance: {tp.describe()}"]
    if tp.nothing_to_orient:     # one answer: what the planned hull's symmetry or merges would say is moot
        lines.append("nothing to orient: every orientation of the part is the same within the tolerance "
                     "(its hull lies within it of a circle about the centre of mass)")
        return lines
    if tp.symmetry_gained:
        lines.append(f"symmetry: {tp.part.symmetry}-fold within the tolerance ({tp.drawn.symmetry}-fold as drawn): "
                     f"the features that break it are smaller than the tolerance, so no sensorless feeder can tell "
                     f"orientations {360 / tp.part.symmetry:g} deg apart; the plan orients the part modulo "
                     f"{360 / tp.part.symmetry:g} deg")
    if tp.merged:
        lines.append(f"merged: {tp.merged} hull vertex{'es' if tp.merged != 1 else ''} closer than the tolerance "
                     "to the chord of the neighbouring ones (an edge the tolerance cannot resolve)")
    return lines


def critical_within(mus, tp) -> np.ndarray:
    """Critical friction values, those closer than the tolerance can resolve merged (their mean).

    Two critical values whose friction angles lie within twice the class's
    tau bound of each other are one for a real part of the class.
    """
    mus = np.asarray(mus, dtype=float)
    if tp is None or tp.bounds.exact or len(mus) < 2:
        return mus
    theta = np.arctan(mus)
    groups = [[theta[0]]]
    for t in theta[1:]:
        (groups[-1].append(t) if t - groups[-1][-1] <= 2.0 * tp.bounds.tau else groups.append([t]))
    return np.tan([np.mean(g) for g in groups])


def nearest_critical(crit, friction) -> float:
    """The critical friction value nearest ``friction`` (a value or a range), compared as friction angles.

    The push-stability diagram depends on theta = atan(mu), the friction
    cone's half-angle, so "nearest" is measured there: for a huge mu (theta
    near 90 deg) it is the largest critical value, where the difference of
    the mu values themselves would round every distance to the same float.
    A critical value inside a range is at distance 0.

    Examples
    --------
    >>> from feederplan.mechanics.friction import Friction
    >>> crit = np.array([1 / 7, 0.2, 3.5])
    >>> float(nearest_critical(crit, Friction(1e300))), float(nearest_critical(crit, Friction(0.18)))
    (3.5, 0.2)
    >>> float(nearest_critical(crit, Friction(0.1, 1.0)))       # inside the range: the first of them
    0.14285714285714285
    """
    crit = np.asarray(crit, dtype=float)
    th = np.arctan(crit)
    lo, hi = friction.theta_lo, friction.theta_hi
    d = np.where((th >= lo) & (th <= hi), 0.0, np.minimum(np.abs(th - lo), np.abs(th - hi)))
    return crit[int(np.argmin(d))]


def part_summary(part: Part, vote: VoteCurve, tolerant=None) -> str:
    """A few lines describing the part as the fence sees it (``tolerant``: within its tolerance class)."""
    lines = [
        f"part {part.name}: area {part.area:.6g} {part.units}^2, "
        f"{len(part.outline)} outline points, {len(part.hull)} hull vertices"
        + (" (curved)" if part.curved else ""),
        f"centre of mass {_pt(part.com)}" + (" (given)" if part.com_given else " (area centroid)")
        + f"; hull centroid {_pt(part.hull_centroid)}",
        f"symmetry: {part.symmetry}-fold (orientations modulo {360 / part.symmetry:g} deg)",
    ]
    if part.outline_symmetry < part.symmetry:
        lines.append(f"warning: the outline itself is only {part.outline_symmetry}-fold symmetric: "
                     f"the fence cannot tell apart orientations {360 / part.symmetry:g} deg apart")
    mus = critical_within(critical_mu(vote), tolerant)
    lines.append("critical mu: " + (", ".join(f"{m:.6g}" for m in mus) if len(mus) else "none"))
    return "\n".join(lines + tolerance_lines(tolerant))


def stable_dict(part: Part, p: PushFunction, mu: float, delta: float, class_reps=(), same: float = 0.0) -> dict:
    """The ``stable --json`` object.

    ``class_reps`` are the push functions of a tolerance class's widened
    tau (:func:`feederplan.planning.actions.tau_set`): a stable orientation
    every one of them has (within ``same`` radians) holds for every part of
    the class (``"for_every_part"``); ``"for_some_parts_deg"`` lists those
    only some parts of the class rest in.
    """
    out = {"part": part.name, "mu": float(mu), "delta_deg": float(np.degrees(delta)),
           "tau_deg": float(np.degrees(p.tau)), "rolls": bool(p.rolls),
           "translates": bool(p.translates), "stable": []}
    if p.rolls:
        out["rolls_sense"] = "anticlockwise" if p.sense > 0 else "clockwise"
    for s in sorted(p.orientations, key=lambda o: o.phi):
        item = {"orientation_deg": float(np.degrees(s.phi)),
                "funnel_deg": [float(np.degrees(s.funnel[0])), float(np.degrees(s.funnel[1]))],
                "funnel_width_deg": float(np.degrees(s.width))}
        if s.edge is not None:
            item["edge"] = [[float(v) for v in q] for q in s.edge]
        else:
            item["contact"] = [float(v) for v in s.contact]
        if class_reps:
            item["for_every_part"] = all(_near(s.phi, r.stable, same) for r in class_reps)
        out["stable"].append(item)
    if class_reps:
        extra = {float(np.degrees(v)) for r in class_reps for v in r.stable if not _near(v, p.stable, same)}
        out["for_some_parts_deg"] = sorted(round(v, 9) for v in extra)
    return out


def _near(x: float, values, tol: float) -> bool:
    v = np.asarray(values, dtype=float)
    return bool(len(v)) and float(np.min(np.abs(np.mod(v - x + np.pi, 2 * np.pi) - np.pi))) <= max(tol, 1e-9)


def stable_table(d: dict) -> str:
    lines = [f"push delta = {d['delta_deg']:g} deg at mu = {d['mu']:g}: tau = {d['tau_deg']:.3f} deg"]
    if d["rolls"]:
        lines.append(f"no stable orientation: the part rolls {d['rolls_sense']} along the fence "
                     "for as long as it is pushed (not an orienting action)")
        return "\n".join(lines)
    if d["translates"]:
        lines.append("no stable orientation: the part translates without turning in every orientation")
        return "\n".join(lines)
    lines.append(f"{'orientation':>12} {'funnel from':>12} {'to':>9} {'width':>8}  resting on")
    for s in d["stable"]:
        where = ("edge " + " - ".join(_pt(q) for q in s["edge"])) if "edge" in s \
            else "curve at " + _pt(s["contact"])
        some = "" if s.get("for_every_part", True) else "  (only some parts of the tolerance class rest here)"
        lines.append(f"{s['orientation_deg']:12.3f} {s['funnel_deg'][0]:12.3f} {s['funnel_deg'][1]:9.3f} "
                     f"{s['funnel_width_deg']:8.3f}  {where}{some}")
    if d.get("for_some_parts_deg"):
        lines.append("stable for only some parts of the tolerance class too: "
                     + ", ".join(f"{v:.3f}" for v in d["for_some_parts_deg"]) + " deg")
    return "\n".join(lines)


def critical_dict(part: Part, vote: VoteCurve) -> dict:
    """The ``critical --json`` object."""
    mus = critical_mu(vote)
    ivs = []
    for iv in friction_intervals(vote):
        ivs.append({
            "mu_lo": iv.mu_lo, "mu_hi": None if not np.isfinite(iv.mu_hi) else iv.mu_hi,
            "mu_sample": iv.mu,
            "right_cone_line_deg": [float(np.degrees(v)) for v in iv.right_line],
            "left_cone_line_deg": [float(np.degrees(v)) for v in iv.left_line],
            "normal_push_deg": [float(np.degrees(v)) for v in iv.normal],
            "inside_cone_deg": [float(np.degrees(v)) for v in iv.inside],
            "rolls": list(iv.rolls)})
    return {"part": part.name, "critical_mu": [float(m) for m in mus],
            "critical_theta_deg": [float(np.degrees(np.arctan(m))) for m in mus],
            "intervals": ivs}


def critical_table(d: dict) -> str:
    lines = ["critical mu: " + (", ".join(f"{m:.6g}" for m in d["critical_mu"]) or "none")]
    lines.append("stable orientations (deg) between them, for a push on each cone line (right: every "
                 "delta <= 90 - theta; left: every delta >= 90 + theta), for the normal push (delta = 90), and "
                 "inside: stable for at least one push direction strictly inside the cone (the union over "
                 "those directions, not what every one of them holds; `stable --delta D` gives one direction's):")
    for iv in d["intervals"]:
        hi = "inf" if iv["mu_hi"] is None else f"{iv['mu_hi']:.6g}"
        lines.append(f"  mu in ({iv['mu_lo']:.6g}, {hi}):")
        for key, label in (("right_cone_line_deg", "right line"), ("left_cone_line_deg", "left line"),
                           ("normal_push_deg", "normal"), ("inside_cone_deg", "inside")):
            v = iv[key]
            txt = ", ".join(f"{x:.2f}" for x in v) if v else "none: the part rolls"
            lines.append(f"    {label:>10}: {txt}")
    return "\n".join(lines)


def plan_table(plan: Plan, hint=None) -> str:
    """A readable table of a plan with its proof and verification figures.

    The columns and the wording are the plan's model's
    (:meth:`~feederplan.planning.model.FeederModel.columns`); a model that
    does not use friction (frictionless jaws) says nothing of it. ``hint``
    (a :class:`feederplan.planning.solver.FrictionHint`) is printed with the
    warnings for a long plan or a small margin.
    """
    part = plan.part
    ver = plan.verification
    model = plan.feeder
    if plan.length == 0:
        return "\n".join([f"plan for {part.name}: nothing to orient (0 {model.nouns[1]})"]
                         + tolerance_lines(plan.tolerance))
    noun = model.noun(plan.length)
    head = f"plan for {part.name}: {plan.length} {noun}"
    if model.uses_friction:
        head += f", mu = {plan.friction}"
    lines = [head + f", symmetry {part.symmetry}-fold"]
    cols = model.columns(plan)
    lines.append(f"{'step':>4} " + " ".join(f"{c.title:>{c.width}}" for c in cols)
                 + f" {'margin':>8}  orientations after (deg)")
    for i, s in enumerate(plan.steps, 1):
        m = "-" if not np.isfinite(s.margin) else _d(s.margin, 2)
        lines.append(f"{i:4d} " + " ".join(f"{c.cell(s):>{c.width}}" for c in cols) + f" {m:>8}  "
                     + ", ".join(_d(o, 2) for o in s.orientations))
    lines.append(model.legend_text(plan))
    touches = model.final_touches(plan)
    if touches is None:
        edge = ("edge " + " - ".join(_pt(q) for q in plan.final_edge)) if plan.final_edge is not None \
            else "curve at " + _pt(plan.final_contact)
        rest = f"resting on {edge}"
    else:
        rest = "between the jaws: " + _touch_words(touches, either=bool(plan.jaw_ambiguity))
    lines.append(f"final: orientation {_d(plan.final, 3)} deg (modulo {np.degrees(plan.period):g}), {rest}")
    if plan.jaw_ambiguity:
        lines.append("note: a squeeze cannot tell these apart: the part is at "
                     + " or ".join(f"{_d(v, 3)}" for v in plan.jaw_ambiguity)
                     + f" deg (modulo {360 / part.symmetry:g}); only its centre of mass tells them apart "
                     "(end with a push-grasp, --model push-grasp, to know which)")
    if plan.final_world is not None:
        lines.append(f"       world orientation after the last fence {_d(plan.final_world, 3)} deg")
    mtxt = "- (one step from any orientation)" if not np.isfinite(plan.margin) else f"{_d(plan.margin, 3)} deg"
    lines.append(f"margin: {mtxt}" + (
        f"; push directions may be off by {_d(plan.direction_margin, 3)} deg"
        if np.isfinite(plan.direction_margin) else ""))
    lines += tolerance_lines(plan.tolerance) if plan.tolerance is not None else [
        "tolerance: none (the drawing is taken as exact)"]
    if ver.proof is not None:
        lines.append(ver.proof.detail)
    lines.append(f"verified: {ver.successes}/{ver.trials} trials ({ver.n_starts} starts x "
                 f"{len(ver.mu)} friction value{'s' if len(ver.mu) != 1 else ''}) ended in the final "
                 f"orientation ({ver.success_fraction:.2%})"
                 + ("" if ver.proof is not None else "; a curved outline is re-simulated, not proved"))
    if plan.planner != "arcs":
        lines.append(f"planner: {plan.planner} (the seed paper's shifted funnel bitmaps)")
    for note in plan.notes:
        lines.append(f"note: {note}")
    if plan.length:
        lines += [f"{kind}: {text}" for kind, text in model.remarks(plan)]
    if plan.length >= LONG_PLAN:
        lines.append(f"warning: {plan.length} {noun} is a long plan (it is the shortest at this friction)")
    if np.isfinite(plan.margin) and plan.margin < SMALL_MARGIN:
        lines.append(f"warning: a margin below {np.degrees(SMALL_MARGIN):g} deg leaves the plan balanced near a "
                     "funnel boundary (in a rigid-body simulator such plans failed on half their starts); "
                     "--min-margin 2 asks for a safer, possibly longer plan")
    if hint is not None:
        unit = model.nouns[0]
        lines.append(f"hint: a fence friction of mu = {hint.mu:.3g} (anywhere in ({hint.interval[0]:.4g}, "
                     f"{hint.interval[1]:.4g}), between critical values) gives a {hint.length}-{unit} plan; "
                     "'feederplan sweep' compares fence surfaces")
    crit = critical_within(critical_mu(vote_curve(part)), plan.tolerance) if model.uses_friction else ()
    if len(crit):
        near = nearest_critical(crit, plan.friction)
        lines.append(f"nearest critical friction: mu = {near:.6g} (the push-stability diagram changes there)")
    if part.outline_symmetry < part.symmetry:
        lines.append(f"warning: the outline is only {part.outline_symmetry}-fold symmetric; the fence "
                     f"leaves it in one of {part.symmetry // part.outline_symmetry} orientations")
    return "\n".join(lines)


def plan_json(plan: Plan) -> str:
    import json

    return json.dumps(plan.to_dict(), indent=2)


def plan_yaml(plan: Plan) -> str:
    import yaml
    return yaml.safe_dump(plan.to_dict(), sort_keys=False)


def write_atomic(path: str, data: bytes | str) -> None:
    """Write a file completely or not at all."""
    path = os.fspath(path)
    d = os.path.dirname(os.path.abspath(path))
    try:
        import tempfile  # here: it (and shutil, random, bz2, lzma) is only needed to write

        fd, tmp = tempfile.mkstemp(dir=d, prefix=".feederplan-", suffix=os.path.splitext(path)[1])
    except OSError as err:
        raise ConfigError(f"{path}: cannot write the file ({err.strerror})") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except OSError as err:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise ConfigError(f"{path}: cannot write the file ({err.strerror})") from None
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
