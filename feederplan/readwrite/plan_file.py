"""Plan files: rebuild a :class:`~feederplan.planning.plan.Plan` from its dictionary form.

``feederplan solve -o plan.json`` (or ``.yaml``) writes :meth:`Plan.to_dict`;
:func:`plan_from_dict` reads it back, checks every key, and verifies the
plan again, so that a hand-edited plan is checked before it is simulated.
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from ..errors import ConfigError, InternalError
from ..geometry.part import Part
from ..mechanics.friction import Friction
from ..mechanics.vote import vote_curve, wrap
from ..planning.conveyor import DEFAULT_BELT_FACTOR
from ..planning.model import feeder_model, model_names, number
from ..planning.plan import Plan
from ..planning.verify import N_MU, N_STARTS, verify_plan

__all__ = ["plan_from_dict"]


def plan_from_dict(part: Part, data, *, where: str = "plan", n_starts: int = N_STARTS,
                   n_mu: int = N_MU, belt_width: Optional[float] = None, part_file=None) -> Plan:
    """Rebuild a :class:`Plan` for ``part`` from its :meth:`Plan.to_dict` form
    (a plan file written by ``feederplan solve -o``), and verify it again.

    A plan that does not verify is still returned (its ``verification``
    says so): this is how a hand-edited or a deliberately broken plan is
    checked. Each step is read by its model
    (:meth:`~feederplan.planning.model.FeederModel.step_from_dict`).

    A plan written for another part is refused: one whose ``part`` name
    differs, or whose ``part_fingerprint`` (:meth:`Part.fingerprint`: the
    hull, centre of mass and units) does not match. A plan file written
    before fingerprints is checked by its name only.

    Raises
    ------
    ConfigError
        A plan file that is not of that form (the message names the key),
        or a plan for another part (the message names ``part_file``, the
        part's file, when given).

    Examples
    --------
    >>> import feederplan as fp
    >>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> p = fp.solve(rect, fp.Friction(0.0), n_starts=1000)
    >>> q = plan_from_dict(rect, p.to_dict(), n_starts=1000)
    >>> q.length, q.verification.ok
    (2, True)
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a plan mapping (as written by 'feederplan solve -o'), "
                          f"got {type(data).__name__}")
    for key in ("model", "mu", "steps", "final"):
        if key not in data:
            raise ConfigError(f"{where}: {key}: expected a value (as written by 'feederplan solve -o'), "
                              "got nothing")
    name = f"{part.name!r}" + (f" ({part_file})" if part_file else "")
    if "part" in data and data["part"] != part.name:
        raise ConfigError(f"{where}: expected a plan for the part {name}, got one for {data['part']!r:.60}")
    mark = data.get("part_fingerprint")
    if mark is not None and mark != part.fingerprint():
        raise ConfigError(f"{where}: expected a plan for the part {name}, got one for a part of the same name "
                          f"with another hull or centre of mass (part_fingerprint {mark!r:.40}, the part's "
                          f"{part.fingerprint()!r})")
    if data["model"] not in model_names():
        raise ConfigError(f"{where}: model: expected one of {', '.join(repr(m) for m in model_names())}, "
                          f"got {data['model']!r:.40}")
    model = feeder_model(data["model"])
    mu = data["mu"]
    friction = (Friction(number(mu[0], f"{where}: mu[0]"), number(mu[1], f"{where}: mu[1]"))
                if isinstance(mu, (list, tuple)) and len(mu) == 2 else Friction(number(mu, f"{where}: mu")))
    steps_in = data["steps"]
    if not isinstance(steps_in, list) or not steps_in:
        raise ConfigError(f"{where}: steps: expected a non-empty list of steps, got {steps_in!r:.40}")
    final_d = data["final"]
    if not isinstance(final_d, dict) or "orientation_deg" not in final_d:
        raise ConfigError(f"{where}: final.orientation_deg: expected a number, got nothing")
    final = np.radians(number(final_d["orientation_deg"], f"{where}: final.orientation_deg"))
    belt = belt_width or (number(data["belt_width"], f"{where}: belt_width") if "belt_width" in data
                          else DEFAULT_BELT_FACTOR * part.size)
    steps = []
    for i, s in enumerate(steps_in):
        key = f"{where}: steps[{i}]"
        if not isinstance(s, dict):
            raise ConfigError(f"{key}: expected a mapping, got {s!r:.40}")
        steps.append(model.step_from_dict(s, where=key, friction=friction, belt_width=belt, part_size=part.size))
    tolerant = None
    tol = data.get("tolerance")
    if isinstance(tol, dict) and (tol.get("outline") or tol.get("com")):
        from ..geometry.tolerance import Tolerance, tolerant_part
        tolerant = tolerant_part(part, Tolerance(number(tol.get("outline", 0.0), f"{where}: tolerance.outline"),
                                                 number(tol.get("com", 0.0), f"{where}: tolerance.com")))
        part = tolerant.part
    vote = vote_curve(part)
    period = model.final_period(part, steps)
    final = float(wrap(final, period))
    ver = verify_plan(vote, period, model, steps, final, friction, n_starts=n_starts, n_mu=n_mu, part=part,
                      tolerant=tolerant)
    jaws = None
    try:
        same = 0.0 if tolerant is None or tolerant.bounds.exact else model.margin_floor(tolerant.bounds)
        edge, contact, jaws = model.resting(part, vote, period, final, steps[-1], max(1e-6, same))
    except InternalError:          # a hand-edited plan may end anywhere: its verification says so
        edge, contact = None, np.full(2, np.nan)
    # the plan's margin as the planner defines it (not the re-simulation's closest boundary)
    from dataclasses import replace

    from ..planning.margins import plan_margins
    margins = plan_margins(part, vote, period, model, steps, friction,
                           sets=ver.proof.sets if ver.proof is not None else None,
                           bounds=None if tolerant is None or tolerant.bounds.exact else tolerant.bounds)
    steps = [replace(st, margin=float(m)) for st, m in zip(steps, margins)]
    plan = Plan(part=part, model=model.name, friction=friction, steps=tuple(steps), final=final,
                final_edge=edge, final_contact=contact, margin=float(min(margins[1:], default=np.inf)),
                direction_margin=np.inf, verification=ver,
                belt_width=belt if model.uses_belt else None, final_jaws=jaws, tolerance=tolerant)
    return model.lay_out(plan, None)       # the fences as they stand on the plan's belt
