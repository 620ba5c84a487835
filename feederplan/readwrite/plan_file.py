"""Plan files: rebuild a :class:`~feederplan.planning.plan.Plan` from its dictionary form.

``feederplan solve -o plan.json`` (or ``.yaml``) writes :meth:`Plan.to_dict`;
:func:`plan_from_dict` reads it back, checks every key, and verifies the
plan again, so that a hand-edited plan is checked before it is simulated.
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from ..errors import NoPlanError
from ..geometry.part import Part
from ..mechanics.friction import Friction
from ..mechanics.funnels import effective_direction
from ..mechanics.vote import vote_curve, wrap
from ..planning.feeder import JAW_MODELS, MODELS
from ..planning.jaws import resting_jaws
from ..planning.plan import DEFAULT_BELT_FACTOR, Plan, PlanStep
from ..planning.solver import resting_edge
from ..planning.verify import N_MU, N_STARTS, verify_plan

__all__ = ["plan_from_dict"]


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
    >>> import feederplan as fp
    >>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> p = fp.solve(rect, fp.Friction(0.0), n_starts=1000)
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
        from ..mechanics.squeeze import jaw_period
        period = jaw_period(part)
        final = float(wrap(final, period))
    ver = verify_plan(vote, period, model, steps, final, friction, n_starts=n_starts, n_mu=n_mu, part=part)
    jaws = None
    try:
        if model in JAW_MODELS:
            edge, contact, jaws = resting_jaws(part, vote, period, final, steps[-1])
        else:
            edge, contact = resting_edge(vote, period, final, *steps[-1].tau_range)
    except NoPlanError:
        edge, contact = None, np.full(2, np.nan)
    return Plan(part=part, model=model, friction=friction, steps=tuple(steps), final=final,
                final_edge=edge, final_contact=contact, margin=float(ver.min_margin),
                direction_margin=np.inf, verification=ver,
                belt_width=belt if model == "conveyor" else None, final_jaws=jaws)
