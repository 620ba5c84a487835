"""Orienting plans: plan over arcs, then prove and verify.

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
from .actions import fence_sides, jaw_actions, push_actions
from .arcs import free_plan
from .feeder import JAW_MODELS, MODELS, FeederSpec
from .fences import fence_plan
from .verify import N_MU, N_STARTS, Verification, verify_plan

__all__ = ["PlanStep", "Plan", "solve", "plan_from_dict", "DEFAULT_BELT_FACTOR", "PLANNERS",
           "LONG_PLAN", "SMALL_MARGIN", "shortest_length", "shorter_friction", "FrictionHint"]

#: The planners :func:`solve` offers.
PLANNERS = ("arcs", "bitmap")
#: A plan this long or longer gets a warning.
LONG_PLAN = 10
#: A plan with a smaller margin (radians) gets a warning.
SMALL_MARGIN = np.radians(1.0)

#: Default belt width as a multiple of the part's size.
DEFAULT_BELT_FACTOR = 4.0


@dataclass(frozen=True)
class PlanStep:
    """One step of a plan (radians; degrees only in :meth:`to_dict`).

    Attributes
    ----------
    alpha, delta : float or None
        Free push: rotation of the part relative to the fence before the
        push, and the push direction (phi_k = p_delta(phi_{k-1} + alpha)).
    side, beta, fence_length : str, float, float or None
        Conveyor fence: side of the belt, angle to the belt's motion, and
        length across a belt of the plan's width.
    tau_range : (float, float)
        Effective force directions over the friction range.
    orientations : tuple of float
        Orientations still possible after the step, relative to its fence.
    margin : float
        Smallest distance from a possible orientation to a funnel boundary
        at this step (inf for the first step, which takes any orientation).
    direction_margin : float
        Free push: how far tau may move before a stable orientation appears
        or vanishes (inf when none can).
    action : {"squeeze", "push-grasp"} or None
        Parallel jaws: what the gripper does after turning by alpha (a
        push-grasp's jaw pushes in direction delta first).
    """

    alpha: Optional[float] = None
    delta: Optional[float] = None
    side: Optional[str] = None
    beta: Optional[float] = None
    fence_length: Optional[float] = None
    tau_range: tuple = (np.nan, np.nan)
    orientations: tuple = ()
    margin: float = np.inf
    direction_margin: float = np.inf
    action: Optional[str] = None

    def to_dict(self) -> dict:
        d = {}
        if self.action is not None:
            d["alpha_deg"] = _deg(self.alpha)
            d["action"] = self.action
            if self.delta is not None:
                d["delta_deg"] = _deg(self.delta)
        elif self.delta is not None:
            d["alpha_deg"] = _deg(self.alpha)
            d["delta_deg"] = _deg(self.delta)
        else:
            d["side"] = self.side
            d["beta_deg"] = _deg(self.beta)
            d["fence_length"] = float(self.fence_length)
        d["orientations_deg"] = [_deg(o) for o in self.orientations]
        d["margin_deg"] = _deg(self.margin) if np.isfinite(self.margin) else None
        return d


def _deg(x):
    return float(np.round(np.degrees(x), 9))


@dataclass(frozen=True, eq=False)
class Plan:
    """A verified orienting plan.

    Attributes
    ----------
    part : Part
    model : {"push", "conveyor"}
    friction : Friction
    steps : tuple of PlanStep
    final : float
        Final orientation relative to the last fence (radians, modulo the
        symmetry period).
    final_edge : ndarray (2, 2) or None
        Resting edge (left end, right end) in the part file's coordinates.
    final_contact : ndarray (2,)
        Resting contact point (the edge's midpoint for an edge).
    margin : float
        Smallest step margin (radians; inf for a one-step plan).
    direction_margin : float
        Smallest direction margin of the pushes (radians).
    verification : Verification
    belt_width : float or None
        Conveyor plans: the belt width used for fence lengths.
    planner : str
        Which planner found it ("arcs" or "bitmap").
    notes : tuple of str
        What the planner changed or noticed (for instance fence angles cut
        below the jamming angle).
    final_jaws : ndarray (2, 2) or None
        Parallel jaws: the (bottom, top) jaw contacts at the final
        orientation, in the part file's coordinates.
    """

    part: Part
    model: str
    friction: Friction
    steps: tuple
    final: float
    final_edge: Optional[np.ndarray]
    final_contact: np.ndarray
    margin: float
    direction_margin: float
    verification: Verification
    belt_width: Optional[float] = None
    planner: str = "arcs"
    notes: tuple = ()
    final_jaws: Optional[np.ndarray] = None

    @property
    def length(self) -> int:
        return len(self.steps)

    @property
    def symmetry(self) -> int:
        return self.part.symmetry

    @property
    def period(self) -> float:
        """The period (radians) of the final orientation: the part's symmetry,
        and for a plan that ends with a squeeze also the half turn the jaws
        cannot tell apart."""
        if self.model in ("squeeze", "push-grasp") and self.steps[-1].action == "squeeze":
            from .actions import jaw_period
            return jaw_period(self.part)
        return self.part.period

    @property
    def jaw_ambiguity(self) -> tuple:
        """Final orientations (radians) the plan cannot tell apart beyond the part's symmetry.

        A squeeze leaves phi and phi + 180 deg equally possible; where the
        part's symmetry does not identify them, only its centre of mass (a
        push) could. Empty for other plans.
        """
        if self.period >= self.part.period - 1e-12:
            return ()
        n = int(round(self.part.period / self.period))
        return tuple(float(wrap(self.final + i * self.period, self.part.period)) for i in range(n))

    @property
    def final_world(self) -> Optional[float]:
        """Conveyor plans: the part's world orientation after the last fence."""
        if self.model != "conveyor":
            return None
        st = self.steps[-1]
        off = np.pi - st.beta if st.side == "left" else st.beta
        return float(wrap(self.final + off))

    def to_dict(self) -> dict:
        """A JSON-ready description (degrees)."""
        final = {"orientation_deg": _deg(self.final),
                 "contact": [float(v) for v in self.final_contact]}
        if self.final_edge is not None:
            final["edge"] = [[float(v) for v in p] for p in self.final_edge]
        if self.model == "conveyor":
            final["world_orientation_deg"] = _deg(self.final_world)
        final["modulo_deg"] = _deg(self.period)
        if self.final_jaws is not None:
            final["jaw_contacts"] = [[float(v) for v in p] for p in self.final_jaws]
        if self.jaw_ambiguity:
            final["either_deg"] = [_deg(v) for v in self.jaw_ambiguity]
        out = {
            "part": self.part.name,
            "units": self.part.units,
            "model": self.model,
            "mu": self.friction.to_json(),
            "length": self.length,
            "symmetry": self.part.symmetry,
            "margin_deg": _deg(self.margin) if np.isfinite(self.margin) else None,
            "direction_margin_deg": (_deg(self.direction_margin)
                                     if np.isfinite(self.direction_margin) else None),
            "planner": self.planner,
            "verified": self.verification.to_dict(),
            "final": final,
            "steps": [s.to_dict() for s in self.steps],
        }
        if self.model == "conveyor":
            out["belt_width"] = float(self.belt_width)
        if self.notes:
            out["notes"] = list(self.notes)
        if self.part.outline_symmetry < self.part.symmetry:
            out["outline_symmetry"] = self.part.outline_symmetry
        from ..mechanics.critical import critical_mu
        out["critical_mu"] = [float(m) for m in critical_mu(vote_curve(self.part))]
        return out


def _final_contact(vote, period, final, tau_lo, tau_hi):
    """The resting edge (or contact) of orientation ``final``; for a symmetric
    part the copy at ``final`` itself is preferred over its symmetric twins."""
    from .actions import _cached_push_function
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


def _steps_push(fp) -> list:
    steps = []
    for k, st in enumerate(fp.steps):
        a = st.label
        steps.append(PlanStep(alpha=float(st.alpha), delta=float(a.delta), tau_range=(a.tau_lo, a.tau_hi),
                              orientations=tuple(float(v) for v in st.orientations),
                              margin=st.margin if k else np.inf, direction_margin=a.direction_margin))
    return steps


def _steps_jaws(fp) -> list:
    steps = []
    for k, st in enumerate(fp.steps):
        a = st.label
        tr = (a.tau_lo, a.tau_hi) if a.tau_lo is not None else (np.nan, np.nan)
        steps.append(PlanStep(alpha=float(st.alpha), delta=a.delta, action=a.action, tau_range=tr,
                              orientations=tuple(float(v) for v in st.orientations),
                              margin=st.margin if k else np.inf, direction_margin=a.direction_margin))
    return steps


def _final_jaws(part, vote, period, final, step):
    """(edge, contact, jaw contacts) of a parallel-jaw plan's final orientation."""
    from ..mechanics.squeeze import push_grasp_function, squeeze_function

    f = (squeeze_function(part) if step.action == "squeeze"
         else push_grasp_function(part, step.tau_range[0], vote))
    d = np.abs(wrap(f.stable - final + 0.5 * period, period) - 0.5 * period)
    exact = np.abs(wrap(f.stable - final + np.pi) - np.pi)
    cand = np.nonzero(d < 1e-6)[0]
    if len(cand) == 0:
        raise NoPlanError("internal: the final orientation is not a stable orientation of the jaws",
                          reason="internal")
    i = int(cand[np.argmin(exact[cand])])
    o = f.orientations[i]
    return o.edge, o.contact, np.asarray(f.contacts[i])


def _steps_conveyor(fp, sides, belt) -> list:
    steps = []
    for st in fp.steps:
        beta = np.pi - st.offset if st.side == "left" else st.offset
        s = sides[st.side]
        steps.append(PlanStep(side=st.side, beta=float(beta), fence_length=float(belt / np.sin(beta)),
                              tau_range=(s.tau_lo, s.tau_hi),
                              orientations=tuple(float(v) for v in st.orientations), margin=st.margin))
    return steps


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
        edge, contact, jaws = _final_jaws(part, vote, period, final, steps[-1])
    else:
        edge, contact = _final_contact(vote, period, final, *steps[-1].tau_range)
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


def plan_from_dict(part: Part, data, *, where: str = "plan", n_starts: int = N_STARTS,
                   n_mu: int = N_MU, belt_width: Optional[float] = None) -> Plan:
    """Rebuild a :class:`Plan` for ``part`` from its :meth:`Plan.to_dict` form
    (a plan file written by ``feederplan solve -o``), and verify it again.

    A plan that does not verify is still returned (its ``verification``
    says so): this is how a hand-edited or a deliberately broken plan is
    checked.

    Raises
    ------
    ConfigError
        A plan file that is not of that form (the message names the key).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> p = solve(rect, Friction(0.0), n_starts=1000)
    >>> q = plan_from_dict(rect, p.to_dict(), n_starts=1000)
    >>> q.length, q.verification.ok
    (2, True)
    """
    from ..errors import ConfigError

    def num(v, key):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
            raise ConfigError(f"{where}: {key}: expected a finite number, got {v!r:.40}")
        return float(v)

    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a plan mapping (as written by 'feederplan solve -o'), "
                          f"got {type(data).__name__}")
    for key in ("model", "mu", "steps", "final"):
        if key not in data:
            raise ConfigError(f"{where}: {key}: expected a value (as written by 'feederplan solve -o'), "
                              "got nothing")
    model = data["model"]
    if model not in MODELS:
        raise ConfigError(f"{where}: model: expected one of {', '.join(repr(m) for m in MODELS)}, "
                          f"got {model!r:.40}")
    mu = data["mu"]
    friction = (Friction(num(mu[0], "mu[0]"), num(mu[1], "mu[1]"))
                if isinstance(mu, (list, tuple)) and len(mu) == 2 else Friction(num(mu, "mu")))
    steps_in = data["steps"]
    if not isinstance(steps_in, list) or not steps_in:
        raise ConfigError(f"{where}: steps: expected a non-empty list of steps, got {steps_in!r:.40}")
    final_d = data["final"]
    if not isinstance(final_d, dict) or "orientation_deg" not in final_d:
        raise ConfigError(f"{where}: final.orientation_deg: expected a number, got nothing")
    final = float(wrap(np.radians(num(final_d["orientation_deg"], "final.orientation_deg")), part.period))
    belt = belt_width or (num(data["belt_width"], "belt_width") if "belt_width" in data
                          else DEFAULT_BELT_FACTOR * part.size)
    theta_lo, theta_hi = friction.theta_lo, friction.theta_hi
    steps = []
    for i, s in enumerate(steps_in):
        key = f"steps[{i}]"
        if not isinstance(s, dict):
            raise ConfigError(f"{where}: {key}: expected a mapping, got {s!r:.40}")
        orients = tuple(float(np.radians(num(o, f"{key}.orientations_deg"))) for o in s.get("orientations_deg", []))
        if model in JAW_MODELS:
            if "alpha_deg" not in s:
                raise ConfigError(f"{where}: {key}.alpha_deg: expected a number, got nothing")
            action = s.get("action")
            if action not in JAW_MODELS or (model == "squeeze" and action != "squeeze"):
                allowed = "'squeeze'" if model == "squeeze" else "'squeeze' or 'push-grasp'"
                raise ConfigError(f"{where}: {key}.action: expected {allowed}, got {action!r:.40}")
            alpha = float(np.radians(num(s["alpha_deg"], f"{key}.alpha_deg")))
            delta, t = None, (np.nan, np.nan)
            if action == "push-grasp":
                delta = float(np.radians(num(s.get("delta_deg", 90.0), f"{key}.delta_deg")))
                if not 0 < delta < np.pi:
                    raise ConfigError(f"{where}: {key}.delta_deg: expected a direction strictly between 0 "
                                      f"and 180, got {np.degrees(delta):g}")
                t = tuple(sorted(float(effective_direction(delta, th)) for th in (theta_lo, theta_hi)))
            steps.append(PlanStep(alpha=alpha, delta=delta, action=action, tau_range=t, orientations=orients))
        elif model == "push":
            for k in ("alpha_deg", "delta_deg"):
                if k not in s:
                    raise ConfigError(f"{where}: {key}.{k}: expected a number, got nothing")
            alpha, delta = np.radians(num(s["alpha_deg"], f"{key}.alpha_deg")), np.radians(
                num(s["delta_deg"], f"{key}.delta_deg"))
            if not 0 < delta < np.pi:
                raise ConfigError(f"{where}: {key}.delta_deg: expected a direction strictly between 0 "
                                  f"and 180, got {np.degrees(delta):g}")
            t = sorted(float(effective_direction(delta, th)) for th in (theta_lo, theta_hi))
            steps.append(PlanStep(alpha=float(alpha), delta=float(delta), tau_range=tuple(t),
                                  orientations=orients))
        else:
            side = s.get("side")
            if side not in ("left", "right"):
                raise ConfigError(f"{where}: {key}.side: expected 'left' or 'right', got {side!r:.40}")
            if "beta_deg" not in s:
                raise ConfigError(f"{where}: {key}.beta_deg: expected a number, got nothing")
            beta = np.radians(num(s["beta_deg"], f"{key}.beta_deg"))
            if not 0 < beta < 0.5 * np.pi:
                raise ConfigError(f"{where}: {key}.beta_deg: expected an angle strictly between 0 and 90, "
                                  f"got {np.degrees(beta):g}")
            t = ((0.5 * np.pi - theta_hi, 0.5 * np.pi - theta_lo) if side == "left"
                 else (0.5 * np.pi + theta_lo, 0.5 * np.pi + theta_hi))
            steps.append(PlanStep(side=side, beta=float(beta), fence_length=float(belt / np.sin(beta)),
                                  tau_range=t, orientations=orients))
    vote = vote_curve(part)
    period = part.period
    if model in JAW_MODELS and steps[-1].action == "squeeze":
        from .actions import jaw_period
        period = jaw_period(part)
        final = float(wrap(final, period))
    ver = verify_plan(vote, period, model, steps, final, friction, n_starts=n_starts, n_mu=n_mu, part=part)
    jaws = None
    try:
        if model in JAW_MODELS:
            edge, contact, jaws = _final_jaws(part, vote, period, final, steps[-1])
        else:
            edge, contact = _final_contact(vote, period, final, *steps[-1].tau_range)
    except NoPlanError:
        edge, contact = None, np.full(2, np.nan)
    return Plan(part=part, model=model, friction=friction, steps=tuple(steps), final=final,
                final_edge=edge, final_contact=contact, margin=float(ver.min_margin),
                direction_margin=np.inf, verification=ver,
                belt_width=belt if model == "conveyor" else None, final_jaws=jaws)
