"""Orienting plans: search, refine, verify.

:func:`solve` finds the shortest sequence of free pushes or of conveyor
fences that takes every initial orientation of a part to one final
orientation (modulo the part's symmetry), for one friction value or for
every value of a range; among the shortest it takes the one with the
largest margin, then re-simulates it (:mod:`feederplan.verify`). A plan that
fails verification is never returned.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", 1993.
.. [2] The seed paper, section 5 (plans from shifted PSD bitmaps).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from .actions import ConveyorModel, PushModel, make_model
from .errors import NoPlanError
from .feeder import FeederSpec
from .friction import Friction
from .funnels import effective_direction, push_function
from .part import Part
from .search import shortest_plan
from .verify import N_MU, N_STARTS, Verification, verify_plan
from .vote import vote_curve, wrap

__all__ = ["PlanStep", "Plan", "solve", "plan_from_dict", "DEFAULT_BELT_FACTOR"]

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

    def to_dict(self) -> dict:
        d = {}
        if self.delta is not None:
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

    @property
    def length(self) -> int:
        return len(self.steps)

    @property
    def symmetry(self) -> int:
        return self.part.symmetry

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
            "verified": self.verification.to_dict(),
            "final": final,
            "steps": [s.to_dict() for s in self.steps],
        }
        if self.model == "conveyor":
            out["belt_width"] = float(self.belt_width)
        if self.part.outline_symmetry < self.part.symmetry:
            out["outline_symmetry"] = self.part.outline_symmetry
        from .critical import critical_mu
        out["critical_mu"] = [float(m) for m in critical_mu(vote_curve(self.part))]
        return out


def _conveyor_offsets(model: ConveyorModel, nodes):
    """Concrete fence offsets along a path, maximising the smallest alpha margin.

    Offsets o_k lie in the admissible interval of fence k; the shift
    alpha_k = o_{k-1} - o_k must lie in the event-free cell C_k, shrunk by
    the margin m on both sides. m is found by bisection.
    """
    acts = [n.action for n in nodes]
    O = [model.sides[a.side][1] for a in acts]
    cells = [a.alpha_cell for a in acts]

    def forward(m):
        P = [O[0]]
        for k in range(1, len(acts)):
            c0, c1 = cells[k][0] + m, cells[k][1] - m
            if c1 < c0:
                return None
            lo = max(P[-1][0] - c1, O[k][0])
            hi = min(P[-1][1] - c0, O[k][1])
            if hi < lo:
                return None
            P.append((lo, hi))
        return P

    hi_m = min([0.5 * (c[1] - c[0]) for c in cells[1:]] or [0.0])
    lo_m = 0.0
    if forward(0.0) is None:
        raise NoPlanError("internal: the fence angles found by the search are not feasible",
                          reason="internal")
    for _ in range(60):
        mid = 0.5 * (lo_m + hi_m)
        if forward(mid) is not None:
            lo_m = mid
        else:
            hi_m = mid
    m = lo_m
    P = forward(m)
    o = [0.0] * len(acts)
    o[-1] = 0.5 * (P[-1][0] + P[-1][1])
    for k in range(len(acts) - 1, 0, -1):
        c0, c1 = cells[k][0] + m, cells[k][1] - m
        lo = max(P[k - 1][0], o[k] + c0)
        hi = min(P[k - 1][1], o[k] + c1)
        o[k - 1] = 0.5 * (lo + hi)
    alphas = [0.0] + [o[k - 1] - o[k] for k in range(1, len(acts))]
    margins = [np.inf] + [min(alphas[k] - cells[k][0], cells[k][1] - alphas[k])
                          for k in range(1, len(acts))]
    return o, margins


def _final_contact(vote, period, final, tau_lo, tau_hi):
    """The resting edge (or contact) of orientation ``final``; for a symmetric
    part the copy at ``final`` itself is preferred over its symmetric twins."""
    best = None
    for tau in (tau_lo, tau_hi, 0.5 * (tau_lo + tau_hi)):
        p = push_function(vote, tau)
        for so in p.orientations:
            d = abs(wrap(so.phi - final + 0.5 * period, period) - 0.5 * period)
            exact = abs(wrap(so.phi - final + np.pi) - np.pi)
            if d < 1e-6 and (best is None or exact < best[0]):
                best = (exact, so.edge, so.contact)
    if best is not None:
        return best[1], best[2]
    raise NoPlanError("internal: the final orientation is not a stable orientation", reason="internal")


def solve(part: Part, friction: Friction, spec: Optional[FeederSpec] = None, *,
          n_starts: int = N_STARTS, n_mu: int = N_MU, where: str = "feeder") -> Plan:
    """The shortest, largest-margin verified plan for ``part``.

    Parameters
    ----------
    part : Part
    friction : Friction
        One value or a range; a plan for a range works for every mu in it.
    spec : FeederSpec, optional
        Action model and its limits (default: free pushes).
    n_starts, n_mu : int
        Verification sample: initial orientations and friction values.
    where : str
        Prefix for configuration errors (file and key).

    Returns
    -------
    Plan

    Raises
    ------
    NoPlanError
        No plan within ``spec.max_length`` steps, with the reason.
    ConfigError
        Bad feeder settings (for instance fence angles that jam the part).

    Examples
    --------
    >>> from feederplan.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> [solve(rect, Friction(mu), n_starts=500).length for mu in (0.0, 0.3, 0.6)]
    [2, 2, 1]
    """
    spec = FeederSpec() if spec is None else spec
    vote = vote_curve(part)
    period = part.period
    model = make_model(vote, period, friction, spec, where=where)
    if isinstance(model, PushModel) and not model.candidates:
        raise NoPlanError("no plan exists: no admissible push has a stable orientation (each rolls "
                          "the part along the fence, or it translates without turning)", reason="rolls")
    try:
        goal = shortest_plan(model, spec.max_length, min_margin=spec.min_margin)
    except NoPlanError as err:
        if friction.is_range and err.reason in ("stuck", "length"):
            raise NoPlanError(f"{err} (for every mu in {friction}; a narrower friction range may help)",
                              reason=err.reason) from None
        raise
    nodes = goal.path()
    steps = []
    if isinstance(model, PushModel):
        for n in nodes:
            a = n.action
            steps.append(PlanStep(alpha=a.alpha, delta=a.delta, tau_range=(a.tau_lo, a.tau_hi),
                                  orientations=tuple(float(v) for v in n.state),
                                  margin=n.step_margin if n.parent else np.inf,
                                  direction_margin=a.direction_margin))
        belt = None
        margin = goal.margin
    else:
        offsets, margins = _conveyor_offsets(model, nodes)
        belt = spec.belt_width or DEFAULT_BELT_FACTOR * part.size
        for n, o, m in zip(nodes, offsets, margins):
            a = n.action
            beta = model.beta_from_offset(a.side, o)
            steps.append(PlanStep(side=a.side, beta=float(beta),
                                  fence_length=float(belt / np.sin(beta)),
                                  tau_range=(a.tau_lo, a.tau_hi),
                                  orientations=tuple(float(v) for v in n.state[0]),
                                  margin=m))
        margin = min(margins)
    final = float(model.orientations(goal.state)[0])
    last = nodes[-1].action
    edge, contact = _final_contact(vote, period, final, last.tau_lo, last.tau_hi)
    ver = verify_plan(vote, period, model.name, steps, final, friction,
                      n_starts=n_starts, n_mu=n_mu)
    if not ver.ok:
        raise NoPlanError(
            f"internal: the plan found failed verification ({ver.success_fraction:.4%} of "
            f"{ver.trials} trials succeeded); not printed", reason="unverified")
    dm = min((s.direction_margin for s in steps), default=np.inf)
    return Plan(part=part, model=model.name, friction=friction, steps=tuple(steps), final=final,
                final_edge=edge, final_contact=contact, margin=margin, direction_margin=dm,
                verification=ver, belt_width=belt)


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
    >>> from feederplan.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> p = solve(rect, Friction(0.0), n_starts=1000)
    >>> q = plan_from_dict(rect, p.to_dict(), n_starts=1000)
    >>> q.length, q.verification.ok
    (2, True)
    """
    from .errors import ConfigError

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
    if model not in ("push", "conveyor"):
        raise ConfigError(f"{where}: model: expected 'push' or 'conveyor', got {model!r:.40}")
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
        if model == "push":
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
    ver = verify_plan(vote, part.period, model, steps, final, friction, n_starts=n_starts, n_mu=n_mu)
    try:
        edge, contact = _final_contact(vote, part.period, final, *steps[-1].tau_range)
    except NoPlanError:
        edge, contact = None, np.full(2, np.nan)
    return Plan(part=part, model=model, friction=friction, steps=tuple(steps), final=final,
                final_edge=edge, final_contact=contact, margin=float(ver.min_margin),
                direction_margin=np.inf, verification=ver,
                belt_width=belt if model == "conveyor" else None)
