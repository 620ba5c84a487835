"""A plan run in MuJoCo: every step of a plan simulated from one initial orientation.

:func:`run_plan` chains the pushes of a push or conveyor plan
(:func:`feederplan.sim.push.push_once`) or the squeezes and push-grasps of a
parallel-jaw plan (:func:`feederplan.sim.jaws.squeeze_once`), and compares
each step with what the quasi-static rules predict
(:func:`feederplan.planning.verify.simulate`, :mod:`feederplan.mechanics.squeeze`).
The result is a :class:`PlanRun` of :class:`StepRun` s.

Examples
--------
>>> import feederplan as fp
>>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> plan = fp.solve(rect, fp.Friction(0.3), n_starts=1000)
>>> run_plan(rect, plan, 0.3, np.radians(20.0)).matched          # doctest: +SKIP
True

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10, 1993.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from ..errors import FeederplanError
from ..geometry.part import Part
from ..mechanics.vote import wrap
from ..planning.model import feeder_model
from ..planning.registry import CONVEYOR, PUSH, PUSH_GRASP, SQUEEZE
from .jaws import SqueezeResult, make_jaw_rig, squeeze_once
from .push import PushResult, push_once
from .rig import MATCH_TOL, MAX_PUSH, PART_SIZE, SENSE_ANGLE, make_rig

__all__ = ["StepRun", "PlanRun", "run_plan", "RIG_STEPS", "jaw_plan_period"]


def _deg(x) -> Optional[float]:
    x = float(x)
    return None if not math.isfinite(x) else float(np.round(np.degrees(x), 6))


def _mod_distance(a: float, b: float, period: float) -> float:
    """|a - b| modulo ``period`` (radians)."""
    d = (a - b) % period
    return min(d, period - d)


@dataclass(frozen=True, eq=False)
class StepRun:
    """One simulated step of a plan.

    Attributes
    ----------
    index : int
        Step number (0-based).
    phi_in : float
        Orientation relative to this step's fence when the push starts (radians).
    delta : float
        Push direction the step has (radians): the plan's delta, or beta /
        pi - beta at a left / right conveyor fence.
    measured : float
        Orientation after the push, relative to this step's fence (radians;
        NaN when the part jammed on a conveyor fence).
    predicted : float
        What the quasi-static rules predict from the run's initial
        orientation (:func:`feederplan.planning.verify.simulate`; NaN where they say
        the part rolls or jams).
    possible : tuple of float
        The orientations the plan allows after this step (``PlanStep.orientations``).
    sense : int
        First rotation sense seen (+1, -1, 0).
    rolled, jammed : bool
        The orientation did not settle / a conveyor fence at beta >=
        90 deg - theta jams the part (no push is simulated).
    push : PushResult or None
    action : str
        "squeeze" or "push-grasp" for a parallel-jaw step ("" otherwise).
    squeeze : SqueezeResult or None
        The simulated squeeze or push-grasp of a parallel-jaw step.
    """

    index: int
    phi_in: float
    delta: float
    measured: float
    predicted: float
    possible: tuple
    sense: int
    rolled: bool
    jammed: bool = False
    push: Optional[PushResult] = field(default=None, repr=False)
    action: str = ""
    squeeze: Optional["SqueezeResult"] = field(default=None, repr=False)

    def to_dict(self) -> dict:
        d = {"measured_deg": _deg(self.measured), "predicted_deg": _deg(self.predicted),
             "possible_deg": [_deg(v) for v in self.possible], "start_deg": _deg(self.phi_in),
             "delta_deg": _deg(self.delta), "sense": self.sense, "rolled": self.rolled,
             "jammed": self.jammed,
             "slide": None if self.push is None else round(self.push.slide, 6)}
        if self.action:
            d["action"] = self.action
        if self.squeeze is not None:
            d["pushed_deg"] = _deg(self.squeeze.pushed)
            d["opening"] = round(self.squeeze.opening, 6)
        return d


@dataclass(frozen=True, eq=False)
class PlanRun:
    """A plan simulated from one initial orientation.

    Attributes
    ----------
    model : str
        The plan's model.
    mu : float
    phi0 : float
        Initial orientation (radians): relative to the first fence for free
        pushes, the world orientation omega for conveyor fences.
    steps : tuple of StepRun
    final : float
        Measured final orientation relative to the last fence (radians, NaN
        if the part jammed).
    predicted : float
        The rules' final orientation from ``phi0`` (radians, NaN if they say
        it rolls or jams).
    target : float
        The plan's final orientation (``Plan.final``).
    period : float
        The part's symmetry period (radians).
    error : float
        |final - target| modulo the period (radians; inf if no final).
    matched : bool
        Every step settled and ``error <= tol``.
    tol : float
    cpu_time : float
    """

    model: str
    mu: float
    phi0: float
    steps: tuple
    final: float
    predicted: float
    target: float
    period: float
    error: float
    matched: bool
    tol: float = MATCH_TOL
    cpu_time: float = 0.0

    def to_dict(self) -> dict:
        return {"start_deg": _deg(self.phi0), "mu": float(self.mu), "final_deg": _deg(self.final),
                "predicted_deg": _deg(self.predicted), "target_deg": _deg(self.target),
                "error_deg": _deg(self.error), "matched": self.matched,
                "cpu_seconds": round(self.cpu_time, 3), "steps": [s.to_dict() for s in self.steps]}


class _PushRigSteps:
    """How the push rig runs the steps of a push or conveyor plan (one fresh push per step)."""

    def check(self, k, st):
        """A plan's steps are the model's typed steps: nothing to check."""

    def __init__(self, direction, fence_lengths: bool):
        self.direction = direction              # the push direction of a step (radians)
        self.fence_lengths = fence_lengths      # the step's fence ends its push

    def start(self, part, plan, fence_length_limit, options):
        scale = PART_SIZE / part.size
        max_push = float(options.pop("max_push", MAX_PUSH))
        slides = [None] * len(plan.steps)
        if self.fence_lengths and fence_length_limit:
            slides = [None if st.fence_length is None else st.fence_length * scale for st in plan.steps]
            # the fence travel that slides the part along the whole fence
            need = [s / max(abs(math.cos(st.beta)), 0.05) for s, st in zip(slides, plan.steps) if s]
            max_push = max([max_push] + need)
        rig = make_rig(part, max_push=max_push)

        def run(k, st, phi_in, mu, predicted, possible):
            r = push_once(part, phi_in, self.direction(st), mu, rig=rig, max_push=max_push,
                          max_slide=slides[k], **options)
            return StepRun(index=k, phi_in=phi_in, delta=self.direction(st), measured=r.phi, predicted=predicted,
                           possible=possible, sense=r.sense, rolled=r.rolled, push=r)
        return run

    def period(self, part, plan):
        return part.period


class _JawRigSteps:
    """How the jaw rig runs the squeezes and push-grasps of a parallel-jaw plan."""

    def direction(self, st):
        return float(st.delta) if st.action == "push-grasp" else math.nan

    def check(self, k, st):
        """A step of a hand-made plan names an action of the jaws."""
        if getattr(st, "action", None) not in JAW_ACTIONS:
            raise FeederplanError(f"plan.steps[{k}].action: expected 'squeeze' or 'push-grasp', "
                                  f"got {getattr(st, 'action', None)!r}")

    def start(self, part, plan, fence_length_limit, options):
        rig = make_jaw_rig(part)

        def run(k, st, phi_in, mu, predicted, possible):
            pg = st.action == "push-grasp"
            r = squeeze_once(part, phi_in, push_first=pg, delta=float(st.delta) if pg else 0.5 * math.pi, mu=mu,
                             rig=rig, **options)
            sense = 0 if abs(r.turned) < SENSE_ANGLE else (1 if r.turned > 0 else -1)
            return StepRun(index=k, phi_in=phi_in, delta=self.direction(st), measured=r.phi, predicted=predicted,
                           possible=possible, sense=sense, rolled=not r.settled, action=st.action, squeeze=r)
        return run

    def period(self, part, plan):
        return jaw_plan_period(part, plan)


#: The rig each feeder model runs on, keyed by the model.
RIG_STEPS = {
    PUSH: _PushRigSteps(lambda st: float(st.delta), fence_lengths=False),
    CONVEYOR: _PushRigSteps(lambda st: float(st.push_direction), fence_lengths=True),
    SQUEEZE: _JawRigSteps(),
    PUSH_GRASP: _JawRigSteps(),
}


def run_plan(part: Part, plan, mu: float, phi0: float, *, tol: float = MATCH_TOL,
             fence_length_limit: bool = True, **push_options) -> PlanRun:
    """Simulate ``plan`` on ``part`` at fence friction ``mu`` from ``phi0``.

    One loop runs every model: step k starts at phi = (measured orientation
    after step k - 1) + the model's shift (:meth:`FeederModel.shift`) and
    is simulated on the model's rig (:data:`RIG_STEPS`). On the push rig every
    step is a fresh :func:`~feederplan.sim.push.push_once`: a free push at
    delta_k; a conveyor fence takes the world orientation omega (unchanged
    between fences) to phi = omega - (pi - beta) at a left fence or omega -
    beta at a right fence and pushes at delta = beta (left) or pi - beta
    (right). A conveyor fence is only as long as the plan says
    (``ConveyorStep.fence_length``, across the plan's belt): by default its
    push ends when the part has slid that far along it, settled or not, so
    a fence too short to finish turning the part fails the run. On the jaw
    rig each step is a :func:`~feederplan.sim.jaws.squeeze_once`.

    Parameters
    ----------
    part : Part
    plan : Plan
        A plan from :func:`feederplan.planning.solver.solve` (``plan.model``
        "push", "conveyor", "squeeze" or "push-grasp"; see :func:`jaw_plan_period`).
    mu : float
        Fence/part friction for every step.
    phi0 : float
        Initial orientation (radians): relative to the first fence (push,
        parallel jaws), or the world orientation (conveyor).
    tol : float
        Largest final error (radians, modulo the symmetry period) counted
        as a match.
    fence_length_limit : bool
        Conveyor plans: stop each push at the fence's length (see above).
    **push_options
        Passed to :func:`~feederplan.sim.push.push_once` (``speed``, ``max_push``, ...)
        or :func:`~feederplan.sim.jaws.squeeze_once`.

    Returns
    -------
    PlanRun
    """
    from ..mechanics.vote import vote_curve

    try:
        model = feeder_model(plan.model, "plan.model")
    except FeederplanError as err:
        raise FeederplanError(str(err)) from None
    rig_steps = RIG_STEPS[model]
    cpu0 = time.process_time()
    vote = vote_curve(part)
    run_step = rig_steps.start(part, plan, fence_length_limit, dict(push_options))
    steps = []
    x = float(phi0)             # the measured orientation, relative to the last step's frame
    pred = float(phi0)          # ... as the rules predict it from phi0
    previous = None
    jammed = rolled = False
    for k, st in enumerate(plan.steps):
        rig_steps.check(k, st)
        shift = model.shift(previous, st)
        phi_in = float(wrap(x + shift))
        f = model.step_function(part, vote, st, mu)
        possible = tuple(float(v) for v in getattr(st, "orientations", ()))
        if f is None:           # the rules say the step jams the part: no push is simulated
            steps.append(StepRun(index=k, phi_in=phi_in, delta=rig_steps.direction(st), measured=math.nan,
                                 predicted=math.nan, possible=possible, sense=0, rolled=False, jammed=True))
            jammed = True
            break
        pred = float(f(np.array([wrap(pred + shift)]))[0])
        r = run_step(k, st, phi_in, mu, pred, possible)
        rolled = rolled or r.rolled
        steps.append(r)
        x = r.measured
        previous = st
    final = math.nan if jammed else steps[-1].measured
    predicted = math.nan if jammed else pred
    period = rig_steps.period(part, plan)
    err = math.inf if not math.isfinite(final) else _mod_distance(final, plan.final, period)
    matched = bool((not jammed) and (not rolled) and err <= tol)
    return PlanRun(model=model.name, mu=float(mu), phi0=float(phi0), steps=tuple(steps), final=final,
                   predicted=predicted, target=float(plan.final), period=period, error=err,
                   matched=matched, tol=tol, cpu_time=time.process_time() - cpu0)


#: Step actions of a parallel-jaw plan.
JAW_ACTIONS = ("squeeze", "push-grasp")


def jaw_plan_period(part: Part, plan) -> float:
    """Period (radians) of a parallel-jaw plan's final orientation.

    A plan that ends with a squeeze leaves the part known modulo pi and its
    symmetry period 2*pi/k together, 2*pi/lcm(k, 2); one that ends with a
    push-grasp modulo 2*pi/k (the push saw the centre of mass). A plan
    may state it as ``plan.final_period``.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> from feederplan.geometry.part import make_part
    >>> tri = make_part([[0, 0], [4, 0], [0, 3]])
    >>> plan = SimpleNamespace(model="squeeze", steps=[SimpleNamespace(alpha=0.0, action="squeeze")])
    >>> round(math.degrees(jaw_plan_period(tri, plan)), 6)
    180.0
    >>> plan.steps[0].action = "push-grasp"
    >>> round(math.degrees(jaw_plan_period(tri, plan)), 6)
    360.0
    """
    given = getattr(plan, "final_period", None)
    if given is not None:
        return float(given)
    return feeder_model(getattr(plan, "model", "squeeze")).final_period(part, plan.steps)
