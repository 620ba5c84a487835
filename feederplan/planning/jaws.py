"""The parallel-jaw models: squeezes and push-grasps.

Squeeze and push-grasp share one module: both are steps of a parallel-jaw
gripper, both plan with Goldberg's chain (:func:`feederplan.planning.arcs.free_plan`),
and they differ only in the step function mechanics provides
(:func:`~feederplan.mechanics.squeeze.squeeze_function` or
:func:`~feederplan.mechanics.squeeze.push_grasp_function`). A squeeze cannot
tell phi from phi + pi, so a squeeze plan orients the part modulo its
period (:func:`~feederplan.mechanics.squeeze.jaw_period`; see docs/parallel-jaws.md).

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", 1993.
.. [2] M. A. Peshkin and A. C. Sanderson, "Planning robotic manipulation
   strategies for workpieces that slide", IEEE J. Robotics and Automation, 1988.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import NoPlanError
from ..mechanics.friction import Friction
from ..mechanics.squeeze import jaw_period
from ..mechanics.vote import VoteCurve, wrap
from .arcs import step_map
from .feeder import FeederSpec
from .plan import PlanStep
from .push import push_actions

__all__ = ["JawAction", "jaw_period", "jaw_actions", "resting_jaws"]


@dataclass(frozen=True)
class JawAction:
    """A parallel-jaw step: a squeeze, or a push-grasp whose jaw pushes in direction delta.

    ``delta``, ``tau_lo`` and ``tau_hi`` are None for a squeeze (frictionless
    jaws: the outcome does not depend on mu).
    """

    action: str
    delta: float | None = None
    tau_lo: float | None = None
    tau_hi: float | None = None
    direction_margin: float = np.inf


def jaw_actions(part, vote: VoteCurve, friction: Friction, spec: FeederSpec, model: str) -> list:
    """The step maps of a parallel-jaw model: the squeeze, or one push-grasp per push direction.

    A push-grasp's push is a push by one jaw (true centre of mass, jaw
    friction ``friction``), chosen as :func:`push_actions` chooses free
    pushes: friction-proof directions, one per topology cell of tau.
    """
    from ..mechanics.squeeze import push_grasp_function, squeeze_function

    sq = squeeze_function(part)
    if model == "squeeze":
        m = step_map([sq], jaw_period(part), label=JawAction("squeeze"))
        return [m] if m is not None else []
    out = []
    for m in push_actions(vote, part.period, friction, spec):
        a = m.label
        if a.tau_lo != a.tau_hi:
            continue                 # a push-grasp needs one push function (a friction-proof push)
        f = push_grasp_function(part, a.tau_lo, vote, squeeze=sq)
        if f.rolls or len(f.stable) == 0:
            continue
        mm = step_map([f], part.period, label=JawAction("push-grasp", a.delta, a.tau_lo, a.tau_hi,
                                                        a.direction_margin))
        if mm is not None:
            out.append(mm)
    return out


def _steps_jaws(fp) -> list:
    steps = []
    for k, st in enumerate(fp.steps):
        a = st.label
        tr = (a.tau_lo, a.tau_hi) if a.tau_lo is not None else (np.nan, np.nan)
        steps.append(PlanStep(alpha=float(st.alpha), delta=a.delta, action=a.action, tau_range=tr,
                              orientations=tuple(float(v) for v in st.orientations),
                              margin=st.margin if k else np.inf, direction_margin=a.direction_margin))
    return steps


def resting_jaws(part, vote, period, final, step):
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
