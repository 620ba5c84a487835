"""Solving: plan over arcs, then prove and verify.

:func:`solve` finds the shortest sequence of free pushes or of conveyor
fences that takes every initial orientation of a part to one final
orientation (modulo the part's symmetry), for one friction value or for
every value of a range; among the shortest it takes the one with the
largest margin. Free pushes are planned by Goldberg's chain of widest arcs
(:mod:`feederplan.planning.arcs`), fences by an exact forward search over arcs and
fence offsets (:mod:`feederplan.planning.fences`); both are exact and polynomial,
with no length cap, so "no plan" is a proof. The plan is then proved by an
exact composition of its step functions (polygons) and re-simulated
(:mod:`feederplan.planning.verify`). A plan that fails either check is never
returned. ``planner="bitmap"`` uses the seed paper's bitmap planner
(:mod:`feederplan.planning.bitmaps`) instead, and checks its plan the same way.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", 1993.
.. [2] R.-P. Berretty, K. Goldberg, M. H. Overmars, A. F. van der Stappen,
   "Computing fence designs for orienting parts", Comput. Geom. 10, 1998.
.. [3] The seed paper, section 5 (plans from shifted PSD bitmaps).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Optional

import numpy as np

from ..errors import ConfigError, InternalError, NoPlanError
from ..geometry.part import Part
from ..geometry.tolerance import Tolerance, tolerant_part
from ..mechanics.friction import Friction
from ..mechanics.vote import vote_curve, wrap
from ..tolerances import FINAL_TOL
from .feeder import FeederSpec
from .plan import Plan
from .verify import CLASS_END_TOL, CLASS_STARTS, N_MU, N_STARTS, Proof, Verification, check_class, verify_plan

__all__ = ["solve", "PLANNERS", "shortest_length", "shorter_friction", "FrictionHint", "largest_tolerance"]

#: The planners :func:`solve` offers.
PLANNERS = ("arcs", "bitmap")


def _plan_bitmap(model, part, friction, spec, resolution):
    """(steps, final) of the bitmap planner's plan (see :mod:`feederplan.planning.bitmaps`)."""
    from .bitmaps import RESOLUTION, bitmap_plan

    if not model.bitmap:
        model.bitmap_step(part, None, friction, spec)        # says which models it plans
    bp = bitmap_plan(part, friction, spec, resolution=resolution or RESOLUTION)
    steps = tuple(model.bitmap_step(part, action, friction, spec) for action in bp.actions)
    return steps, float(wrap(bp.final, part.period))


def _nothing_to_orient(tp, model, friction, n_starts: int) -> Plan:
    """The plan of a part with nothing to orient: no step (every orientation is the same within the tolerance)."""
    part = tp.part
    why = (f"nothing to orient: every orientation of the part is the same within the tolerance "
           f"({tp.describe()})")
    ver = Verification(n_starts=n_starts, mu=(float(friction.mu_lo),), successes=n_starts, min_margin=np.inf,
                       proof=Proof(True, (), why))
    return Plan(part=part, model=model.name, friction=friction, steps=(), final=0.0, final_edge=None,
                final_contact=np.asarray(part.com, dtype=float), margin=np.inf, direction_margin=np.inf,
                verification=ver, notes=(why,), tolerance=tp)


def solve(part: Part, friction: Friction, spec: Optional[FeederSpec] = None, *,
          n_starts: int = N_STARTS, n_mu: int = N_MU, where: str = "feeder",
          planner: str = "arcs", resolution: Optional[float] = None,
          tolerance: Optional[Tolerance] = None) -> Plan:
    """The shortest, largest-margin, proved and verified plan for ``part``.

    The model (``spec.model``) searches (:meth:`FeederModel.search`); every
    model's search is exact and polynomial with no length cap, so "no plan"
    is a proof, except where the model says otherwise (conveyors over a
    friction range). The plan is then proved and re-simulated; one that
    fails either check is never returned.

    Parameters
    ----------
    part : Part
    friction : Friction
        One value or a range; a plan for a range works for every mu in it.
    spec : FeederSpec, optional
        Action model and its limits (default: free pushes). ``max_length``
        None (the default) means no limit: the optimum decides the length.
    n_starts, n_mu : int
        Re-simulation sample: initial orientations and friction values.
    where : str
        Prefix for configuration errors (file and key).
    planner : {"arcs", "bitmap"}
        The exact arc planner, or the seed paper's bitmap planner (a grid of
        ``resolution`` radians) as an independent cross-check.
    tolerance : Tolerance, optional
        Plan for every part within this tolerance of ``part``
        (:mod:`feederplan.geometry.tolerance`): the part's symmetry is taken
        within the tolerance, hull vertices it cannot resolve are merged,
        each step's margin covers how far the class's funnels may move, and
        the proof says so. None (the default) or a zero tolerance takes the
        drawing as exact. A part with nothing to orient within the
        tolerance gets a plan of no step.

    Returns
    -------
    Plan

    Raises
    ------
    NoPlanError
        No plan exists (``reason="stuck"`` or ``"rolls"``: a proof), or none
        within ``spec.max_length`` steps (``"length"``; the message gives
        the shortest length), or none was found where the search is not
        exhaustive (``"not found"``).
    ConfigError
        Bad feeder settings (for instance fence angles that all jam the part).
    InternalError
        The plan found failed its proof or re-simulation (a bug).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> [solve(rect, Friction(mu), n_starts=500).length for mu in (0.0, 0.3, 0.6)]
    [2, 2, 1]
    >>> solve(rect, Friction(0.0), n_starts=500).verification.method
    'proof'
    """
    if planner not in PLANNERS:
        raise ConfigError(f"planner: expected one of {', '.join(PLANNERS)}, got {planner!r}")
    spec = FeederSpec() if spec is None else spec
    model = spec.feeder
    tp = tolerant_part(part, tolerance)
    if tp.nothing_to_orient:
        return _nothing_to_orient(tp, model, friction, n_starts)
    part = tp.part
    bounds = None if tp.bounds.exact else tp.bounds
    if bounds is not None and planner == "bitmap":
        raise ConfigError("planner: the bitmap planner plans the drawing as exact (give --tolerance 0 "
                          "--com-tolerance 0), got a tolerance")
    vote = vote_curve(part)
    asked = spec
    spec, notes = model.prepare(spec, friction, part, where=where)
    notes = list(notes)
    try:
        if planner == "bitmap":
            (steps, final), _, note = model.first_variant(
                spec, lambda s: _plan_bitmap(model, part, friction, s, resolution))
            period = model.final_period(part, steps)
            notes += [note] if note else []
        else:
            found = model.search(part, vote, friction, spec, where=where, bounds=bounds)
            steps, final, period = found.steps, found.final, found.period
            notes += list(found.notes)
    except NoPlanError as err:
        if bounds is not None and err.reason in ("stuck", "not found", "rolls"):
            raise _class_without_plan(err, tp, model, friction, spec, n_starts) from None
        if friction.is_range and err.reason == "stuck":
            raise NoPlanError(f"{err} (for every mu in {friction}; a narrower friction range may help: "
                              "feederplan.planning.tradeoff.widest_subrange names the widest)",
                              reason=err.reason) from None
        raise
    ver = verify_plan(vote, period, model, steps, final, friction, n_starts=n_starts, n_mu=n_mu, part=part,
                      tolerant=tp if bounds is not None else None)
    if not ver.ok:
        what = (ver.proof.detail if ver.proof is not None and not ver.proof.ok
                else f"{ver.success_fraction:.4%} of {ver.trials} trials succeeded")
        if planner == "bitmap":
            raise NoPlanError(f"the plan found failed verification ({what}) (a finer --resolution may help); "
                              "not printed", reason="unverified")
        raise InternalError(f"the plan found failed verification ({what}); not printed")
    if bounds is not None and part.curved:      # the bounds do not prove a curved class: random parts of it
        good, tried = check_class(tp, model, steps, final, period, friction)
        if good < tried:
            raise NoPlanError(f"no plan found for {tp.describe()}: the plan for the drawing failed on {tried - good} "
                              f"of {tried} random parts of the class (a curved outline is checked on random parts, "
                              f"not proved; {_largest_tolerance_hint(tp, friction, spec)})", reason="not found")
        notes.append(f"checked on {tried} random parts of the tolerance class ({CLASS_STARTS} starts each): every "
                     f"start ended within {np.degrees(CLASS_END_TOL):g} deg of the final orientation")
    if planner == "bitmap":     # its steps' margins as the arc planner defines them
        from .margins import plan_margins

        sets = ver.proof.sets if ver.proof is not None else None
        margins = plan_margins(part, vote, period, model, steps, friction, sets=sets, bounds=bounds)
        steps = tuple(replace(st, margin=float(m)) for st, m in zip(steps, margins))
    if planner == "bitmap" and ver.proof is not None:
        steps = tuple(replace(st, orientations=tuple(float(v) for v in X)) for st, X in zip(steps, ver.proof.sets))
    same = model.margin_floor(bounds) if bounds is not None else 0.0
    edge, contact, jaws = model.resting(part, vote, period, final, steps[-1], max(FINAL_TOL, same))
    margin = min((st.margin for st in steps[1:]), default=np.inf)
    dm = min((st.direction_margin for st in steps), default=np.inf)
    plan = Plan(part=part, model=model.name, friction=friction, steps=tuple(steps), final=final,
                final_edge=edge, final_contact=contact, margin=float(margin), direction_margin=dm,
                verification=ver, belt_width=spec.belt_width if model.uses_belt else None,
                planner=planner, notes=tuple(notes), final_jaws=jaws,
                tolerance=tp if not tp.tolerance.exact else None)
    return model.lay_out(plan, asked)


#: Bisection steps for the largest tolerance that still has a plan (to 1/256 of the tolerance asked).
TOLERANCE_BISECTIONS = 8


def largest_tolerance(part: Part, friction: Friction, spec: FeederSpec, tolerance: Tolerance, *,
                      known_none: bool = False) -> Optional[Tolerance]:
    """The largest tolerance, as a fraction of ``tolerance`` (both discs scaled together), for which a
    plan exists: bisection over the planner's length search on [0, 1]; None when even the drawing
    taken as exact has none. ``known_none`` skips the check of ``tolerance`` itself.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> largest_tolerance(rect, Friction(0.0), FeederSpec(), Tolerance(0.002, 0.002))
    Tolerance(outline=0.002, com=0.002)
    """
    model = spec.feeder

    def has_plan(f: float) -> bool:
        tp = tolerant_part(part, Tolerance(tolerance.outline * f, tolerance.com * f))
        if tp.nothing_to_orient:
            return True
        s, _ = model.prepare(spec, friction, tp.part)
        try:
            model.shortest(tp.part, vote_curve(tp.part), friction, s, bounds=None if tp.bounds.exact else tp.bounds)
            return True
        except (NoPlanError, ConfigError):
            return False

    if not known_none and has_plan(1.0):
        return tolerance
    if not has_plan(0.0):
        return None
    good, bad = 0.0, 1.0
    for _ in range(TOLERANCE_BISECTIONS):
        mid = 0.5 * (good + bad)
        good, bad = (mid, bad) if has_plan(mid) else (good, mid)
    return Tolerance(tolerance.outline * good, tolerance.com * good)


#: Points of the centre of mass's circle tried as witnesses that a class has no plan.
WITNESS_COM_POINTS = 4


def class_witness(tp, friction: Friction, spec: FeederSpec) -> Optional[str]:
    """A part of the tolerance class ``tp`` that has no plan at all, in words, or None.

    The candidates are the drawing itself and the drawing with its centre
    of mass at :data:`WITNESS_COM_POINTS` points of its circle, each planned
    exactly (the model's exhaustive search: its "no plan" is a proof for
    that part, oriented modulo the class's own period). One without a plan
    is a part of the class that no plan orients, so no plan orients the
    whole class: the only ground on which :func:`solve` says "no plan exists"
    for a class.
    """
    from ..geometry.part import make_part

    model = spec.feeder
    drawn = tp.drawn
    if drawn.curved or drawn.symmetry != tp.part.symmetry:
        return None           # a curved part's search is not exhaustive; another period is another task
    cands = [(drawn, "the drawing itself")]
    if tp.tolerance.com > 0:
        for a in np.arange(WITNESS_COM_POINTS) * 2.0 * np.pi / WITNESS_COM_POINTS:
            c = drawn.com + tp.tolerance.com * np.array([np.cos(a), np.sin(a)])
            try:
                member = make_part(drawn.outline, holes=drawn.holes, com=c, name=drawn.name, units=drawn.units)
            except ConfigError:
                continue
            if member.symmetry == drawn.symmetry:
                cands.append((member, f"the part with its centre of mass at ({c[0]:.6g}, {c[1]:.6g})"))
    for member, what in cands:
        try:
            s, _ = model.prepare(spec, friction, member)
            model.shortest(member, vote_curve(member), friction, s)
        except NoPlanError as err:
            if err.reason in ("stuck", "rolls"):
                return f"{what}, a part of the class, has none ({err})"
        except ConfigError:
            continue
    return None


def _class_without_plan(err: NoPlanError, tp, model, friction, spec, n_starts: int) -> NoPlanError:
    """What to say when no plan can be proved for a tolerance class: "no plan exists" only with a
    witness (:func:`class_witness`); otherwise that none can be proved, the largest tolerance with
    a proved plan, and the drawing's own plan with the share of the class's parts it holds on."""
    witness = class_witness(tp, friction, spec) if err.reason in ("stuck", "rolls") else None
    hint = _largest_tolerance_hint(tp, friction, spec)
    if witness is not None:
        return NoPlanError(f"no plan exists for {tp.describe()}: {witness}; {hint}", reason=err.reason)
    detail = str(err)
    for head in ("no plan exists: ", "no plan exists"):
        if detail.startswith(head):
            detail = detail[len(head):]
            break
    drawn = ""
    try:
        plan = solve(tp.drawn, friction, spec, n_starts=min(n_starts, 2000))
        if plan.length:
            good, tried = check_class(tolerant_part(tp.drawn, tp.tolerance), model, plan.steps, plan.final,
                                      plan.period, friction)
            drawn = (f"; the drawing's own plan ({plan.length} {model.nouns[plan.length != 1]}, "
                     f"--tolerance 0) holds on {good} of {tried} random parts of the class")
    except (NoPlanError, ConfigError, InternalError):
        pass
    return NoPlanError(f"no plan can be proved for {tp.describe()} ({detail}); {hint}{drawn}", reason=err.reason)


def _largest_tolerance_hint(tp, friction, spec) -> str:
    """The dead end's next step: the largest tolerance with a plan."""
    best = largest_tolerance(tp.drawn, friction, spec, tp.tolerance, known_none=True)
    if best is None:
        return "not even the drawing taken as exact has one"
    if best.outline <= 0 and best.com <= 0:
        return "only the drawing taken as exact has one (--tolerance 0 --com-tolerance 0)"
    u = tp.drawn.units
    return (f"the largest tolerance with a plan is about --tolerance {best.outline:.3g} --com-tolerance "
            f"{best.com:.3g} {u}")


def shortest_length(part: Part, friction: Friction, spec: Optional[FeederSpec] = None) -> Optional[int]:
    """The length of the shortest plan (no margin search, no verification), or None.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> shortest_length(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]), Friction(0.6))
    1
    """
    spec = FeederSpec() if spec is None else spec
    model = spec.feeder
    try:
        spec, _ = model.prepare(spec, friction, part)
        return model.shortest(part, vote_curve(part), friction, spec)
    except (NoPlanError, ConfigError):
        return None


@dataclass(frozen=True)
class FrictionHint:
    """A fence friction that would give a shorter plan.

    Attributes
    ----------
    mu : float
        A friction value inside the interval (the middle of a topology cell).
    interval : (float, float)
        The open interval between two critical friction values that holds mu:
        the plan length is the same across it.
    length : int
        The shortest plan's length at mu.
    """

    mu: float
    interval: tuple
    length: int


#: Friction values tried for a hint: one per topology cell up to this mu.
HINT_MU_MAX = 1.0
#: At most this many cells are tried (evenly spread).
HINT_CELLS = 16


def shorter_friction(plan: "Plan") -> Optional[FrictionHint]:
    """The friction, among one value per topology cell of the PSD, with the shortest plan.

    The plan length can only change where the push-stability diagram
    changes (a critical friction value), so one friction value per interval
    between critical values (up to ``HINT_MU_MAX``) is tried, as a sweep
    would. Returns None when none is shorter than ``plan``.
    """
    from ..mechanics.critical import critical_mu

    crit = [float(c) for c in critical_mu(vote_curve(plan.part)) if c < HINT_MU_MAX]
    edges = [0.0] + crit + [HINT_MU_MAX]
    cells = [(a, b) for a, b in zip(edges[:-1], edges[1:]) if b - a > 1e-9]
    if len(cells) > HINT_CELLS:
        cells = [cells[int(i)] for i in np.linspace(0, len(cells) - 1, HINT_CELLS).round()]
    spec = FeederSpec(plan.model, belt_width=plan.belt_width)
    best = None
    for a, b in cells:
        mu = 0.5 * (a + b)
        n = shortest_length(plan.part, Friction(mu), spec)
        if n is not None and n < plan.length and (best is None or n < best.length):
            best = FrictionHint(mu, (a, b), n)
    return best
