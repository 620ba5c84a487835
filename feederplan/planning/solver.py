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

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..errors import ConfigError, NoPlanError
from ..geometry.part import Part
from ..mechanics.friction import Friction
from ..mechanics.funnels import effective_direction
from ..mechanics.vote import vote_curve, wrap
from .actions import _cached_push_function
from .arcs import free_plan
from .conveyor import _steps_conveyor, fence_sides
from .feeder import JAW_MODELS, MODELS, FeederSpec
from .fences import fence_plan
from .jaws import _steps_jaws, jaw_actions, resting_jaws
from .plan import DEFAULT_BELT_FACTOR, Plan, PlanStep
from .push import _steps_push, push_actions
from .verify import N_MU, N_STARTS, verify_plan

__all__ = ["solve", "PLANNERS", "shortest_length", "shorter_friction", "FrictionHint", "resting_edge"]

#: The planners :func:`solve` offers.
PLANNERS = ("arcs", "bitmap")


def resting_edge(vote, period, final, tau_lo, tau_hi):
    """The resting edge (or contact) of orientation ``final``; for a symmetric
    part the copy at ``final`` itself is preferred over its symmetric twins."""
    best = None
    for tau in (tau_lo, tau_hi, 0.5 * (tau_lo + tau_hi)):
        p = _cached_push_function(vote, float(tau))
        for so in p.orientations:
            d = abs(wrap(so.phi - final + 0.5 * period, period) - 0.5 * period)
            exact = abs(wrap(so.phi - final + np.pi) - np.pi)
            if d < 1e-6 and (best is None or exact < best[0]):
                best = (exact, so.edge, so.contact)
    if best is not None:
        return best[1], best[2]
    raise NoPlanError("internal: the final orientation is not a stable orientation", reason="internal")


def _plan_bitmap(part, vote, friction, spec, resolution, belt):
    """Steps of the bitmap planner's plan (see :mod:`feederplan.planning.bitmaps`)."""
    from .bitmaps import RESOLUTION, bitmap_plan

    bp = bitmap_plan(part, friction, spec, resolution=resolution or RESOLUTION)
    tl, th = friction.theta_lo, friction.theta_hi
    steps = []
    for a, b in bp.actions:
        if spec.model == "push":
            t = sorted(float(effective_direction(b, v)) for v in (tl, th))
            steps.append(PlanStep(alpha=float(a), delta=float(b), tau_range=tuple(t)))
        else:
            t = ((0.5 * np.pi - th, 0.5 * np.pi - tl) if a == "left" else (0.5 * np.pi + tl, 0.5 * np.pi + th))
            steps.append(PlanStep(side=a, beta=float(b), fence_length=float(belt / np.sin(b)), tau_range=t))
    return steps, float(wrap(bp.final, part.period))


def solve(part: Part, friction: Friction, spec: Optional[FeederSpec] = None, *,
          n_starts: int = N_STARTS, n_mu: int = N_MU, where: str = "feeder",
          planner: str = "arcs", resolution: Optional[float] = None) -> Plan:
    """The shortest, largest-margin, proved and verified plan for ``part``.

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

    Returns
    -------
    Plan

    Raises
    ------
    NoPlanError
        No plan exists (``reason="stuck"`` or ``"rolls"``: a proof), or none
        within ``spec.max_length`` steps (``"length"``; the message gives
        the shortest length).
    ConfigError
        Bad feeder settings (for instance fence angles that all jam the part).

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
    vote = vote_curve(part)
    period = part.period
    notes = []
    belt = None
    try:
        if spec.model == "push":
            if planner == "bitmap":
                steps, final = _plan_bitmap(part, vote, friction, spec, resolution, None)
            else:
                maps = push_actions(vote, period, friction, spec)
                if not maps:
                    raise NoPlanError("no plan exists: no admissible push has a stable orientation (each "
                                      "rolls the part along the fence, or it translates without turning)",
                                      reason="rolls")
                steps = _steps_push(free_plan(maps, min_margin=spec.min_margin, max_length=spec.max_length))
        elif spec.model == "conveyor":
            beta_range, note = spec.usable_beta_range(friction, where=where)
            if note:
                notes.append(note)
            from dataclasses import replace
            spec = replace(spec, beta_range=beta_range)
            belt = spec.belt_width or DEFAULT_BELT_FACTOR * part.size
            if planner == "bitmap":
                steps, final = _plan_bitmap(part, vote, friction, spec, resolution, belt)
            else:
                sides = fence_sides(vote, period, friction, beta_range)
                fp = fence_plan({k: (v.map, v.offsets) for k, v in sides.items()}, alternate=spec.alternate,
                                min_margin=spec.min_margin, max_length=spec.max_length)
                steps = _steps_conveyor(fp, sides, belt)
        elif spec.model in JAW_MODELS:
            if planner == "bitmap":
                raise ConfigError(f"planner: the bitmap planner plans pushes and fences, got model {spec.model!r}")
            maps = jaw_actions(part, vote, friction, spec, spec.model)
            if not maps:
                raise NoPlanError("no plan exists: every admissible push-grasp rolls the part", reason="rolls")
            period = maps[0].period
            fp = free_plan(maps, min_margin=spec.min_margin, max_length=spec.max_length)
            steps = _steps_jaws(fp)
        else:
            raise ConfigError(f"{where}.model: expected one of {', '.join(repr(m) for m in MODELS)}, "
                              f"got {spec.model!r}")
    except NoPlanError as err:
        if friction.is_range and err.reason == "stuck" and spec.model == "conveyor":
            # the union over the range may hold orientations no single mu reaches: arcs are
            # sound there but not exhaustive (see feederplan.planning.fences), so this is no proof
            raise NoPlanError(f"no fence design found for every mu in {friction}: "
                              f"{str(err).removeprefix('no plan exists: ')}; over a friction range "
                              "the arc search is not exhaustive, so this is not a proof (a narrower range, "
                              "or one friction value, may help)", reason="not found") from None
        if friction.is_range and err.reason == "stuck":
            raise NoPlanError(f"{err} (for every mu in {friction}; a narrower friction range may help)",
                              reason=err.reason) from None
        raise
    if planner == "arcs":
        final = float(steps[-1].orientations[0])
    ver = verify_plan(vote, period, spec.model, steps, final, friction, n_starts=n_starts, n_mu=n_mu, part=part)
    if not ver.ok:
        what = (ver.proof.detail if ver.proof is not None and not ver.proof.ok
                else f"{ver.success_fraction:.4%} of {ver.trials} trials succeeded")
        hint = " (a finer --resolution may help)" if planner == "bitmap" else ""
        raise NoPlanError(f"{'' if planner == 'bitmap' else 'internal: '}the plan found failed "
                          f"verification ({what}){hint}; not printed", reason="unverified")
    if planner == "bitmap" and ver.proof is not None:
        steps = [replace_orientations(st, X) for st, X in zip(steps, ver.proof.sets)]
    jaws = None
    if spec.model in JAW_MODELS:
        edge, contact, jaws = resting_jaws(part, vote, period, final, steps[-1])
    else:
        edge, contact = resting_edge(vote, period, final, *steps[-1].tau_range)
    if spec.model in ("push",) + JAW_MODELS:
        margin = min((st.margin for st in steps[1:]), default=np.inf)
    else:
        margin = min((st.margin for st in steps), default=np.inf)
    if planner == "bitmap":
        margin = ver.min_margin if len(steps) > 1 else np.inf
    dm = min((st.direction_margin for st in steps), default=np.inf)
    return Plan(part=part, model=spec.model, friction=friction, steps=tuple(steps), final=final,
                final_edge=edge, final_contact=contact, margin=float(margin), direction_margin=dm,
                verification=ver, belt_width=belt, planner=planner, notes=tuple(notes), final_jaws=jaws)


def shortest_length(part: Part, friction: Friction, spec: Optional[FeederSpec] = None) -> Optional[int]:
    """The length of the shortest plan (no margin search, no verification), or None.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> shortest_length(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]), Friction(0.6))
    1
    """
    spec = FeederSpec() if spec is None else spec
    vote = vote_curve(part)
    try:
        if spec.model in ("push",) + JAW_MODELS:
            maps = (push_actions(vote, part.period, friction, spec) if spec.model == "push"
                    else jaw_actions(part, vote, friction, spec, spec.model))
            return free_plan(maps, min_margin=spec.min_margin, lengths_only=True).length if maps else None
        beta_range, _ = spec.usable_beta_range(friction)
        sides = fence_sides(vote, part.period, friction, beta_range)
        return fence_plan({k: (v.map, v.offsets) for k, v in sides.items()}, alternate=spec.alternate,
                          min_margin=spec.min_margin, lengths_only=True).length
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


def replace_orientations(step: PlanStep, X) -> PlanStep:
    """The step with the orientations a proof found after it."""
    from dataclasses import replace
    return replace(step, orientations=tuple(float(v) for v in X))
