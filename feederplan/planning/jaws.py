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
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10,
   1993 (squeeze plans and their O(n) bound).
.. [2] R. C. Brost, "Automatic grasp planning in the presence of uncertainty",
   Int. J. Robotics Research 7(1), 1988 (the push-grasp).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import ConfigError, InternalError, NoPlanError
from ..mechanics.friction import Friction
from ..mechanics.funnels import effective_direction
from ..mechanics.squeeze import TIE_TOL, jaw_period, merge_close_rests, push_grasp_function, squeeze_function
from ..mechanics.vote import VoteCurve, wrap
from ..tolerances import CLASS_MARGIN_SLACK, FINAL_TOL
from .actions import blocked_regions, tau_cells, vote_extrema
from .arcs import free_length, free_plan, step_map
from .model import Column, FeederModel, ModelPlan, NotProved, Setting, deg, number, orientations_from_dict
from .push import PushStep, check_direction, push_actions, push_taus

__all__ = ["JawAction", "SqueezeStep", "PushGraspStep", "SqueezeModel", "PushGraspModel", "jaw_period",
           "jaw_actions", "resting_jaws"]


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


@dataclass(frozen=True)
class SqueezeStep:
    """One squeeze: turn the gripper by alpha relative to the part, close the frictionless jaws.

    Attributes
    ----------
    alpha : float
        Rotation (radians) of the gripper relative to the part before the squeeze.
    orientations : tuple of float
        Orientations (relative to the jaws) still possible after the step.
    margin : float
        Smallest distance from a possible orientation to a squeeze boundary
        (inf for the first step).
    """

    alpha: float
    orientations: tuple = ()
    margin: float = np.inf

    action = "squeeze"
    direction_margin = np.inf

    def to_dict(self) -> dict:
        """The step in a plan file (degrees)."""
        d = {"alpha_deg": deg(self.alpha), "action": self.action}
        return {**d, "orientations_deg": [deg(o) for o in self.orientations], "margin_deg": deg(self.margin)}


@dataclass(frozen=True)
class PushGraspStep(PushStep):
    """One push-grasp: turn the gripper by alpha, push with one jaw in direction delta, close both.

    The fields are a free push's (:class:`~feederplan.planning.push.PushStep`):
    ``alpha`` turns the gripper relative to the part, ``delta`` is the pushing
    jaw's direction and ``tau_range`` its effective directions over the jaw
    friction range.
    """

    action = "push-grasp"

    def to_dict(self) -> dict:
        """The step in a plan file (degrees)."""
        return {"alpha_deg": deg(self.alpha), "action": self.action, "delta_deg": deg(self.delta),
                "orientations_deg": [deg(o) for o in self.orientations], "margin_deg": deg(self.margin)}


def _squeezes(part, bounds) -> list:
    """The squeeze functions of a part; for a tolerance class, a stationary point of the opening as
    near a flush edge as the class's stationary points may move is a tie both ways: a real part of
    the class may stall there or pass on (``ties="stall"`` and ``"goldberg"``), and rests closer
    than twice that are one (:func:`~feederplan.mechanics.squeeze.merge_close_rests`)."""
    if bounds is None or bounds.exact or part.curved:     # a curved hull's ties are refined on its curves
        return [squeeze_function(part)]
    tol = max(TIE_TOL, bounds.orientation + bounds.width)
    # rests closer than the class's parts can tell apart are one (nearly parallel edges)
    fs = [merge_close_rests(squeeze_function(part, tie_tol=tol, ties=t), 2.0 * tol) for t in ("stall", "goldberg")]
    same = (len(fs[0].stable) == len(fs[1].stable) and np.allclose(fs[0].stable, fs[1].stable)
            and np.allclose(fs[0].breakpoints, fs[1].breakpoints))
    return fs[:1] if same else fs


def _grasp_functions(part, vote, tau: float, sqs, bounds) -> list:
    """The push-grasp functions of a push at ``tau`` for the tolerance class ``bounds`` (one per
    topology cell of the widened tau, as for a push), or [] when one of them rolls the part or a
    push outcome lies so near a squeeze breakpoint that the class's squeezes may go either way."""
    if bounds is None or bounds.exact:
        taus = [tau]
    else:
        sl = bounds.slack(tau)
        taus = tau_cells(tau - sl, tau + sl, vote_extrema(vote), include_ends=True)
    fs = [push_grasp_function(part, float(t), vote, squeeze=sq) for t in taus for sq in sqs]
    if any(f.rolls or len(f.stable) == 0 for f in fs):
        return []
    breaks = np.concatenate([np.asarray(sq.breakpoints, dtype=float) for sq in sqs])
    if bounds is not None and not bounds.exact and len(breaks):
        reach = bounds.orientation + bounds.width
        # a breakpoint at a tie is covered by the squeezes that stall and pass there; only a
        # maximum of the opening sends real parts of the class to two different minima
        ties = np.asarray(sqs[0].stable, dtype=float)
        near_tie = np.min(np.abs(wrap(breaks[:, None] - ties[None, :] + np.pi) - np.pi), axis=1) <= reach
        breaks = breaks[~near_tie]
    if bounds is not None and not bounds.exact and len(breaks):
        rests = np.concatenate([np.asarray(f.push.stable, dtype=float) for f in fs])
        gap = np.abs(wrap(rests[:, None] - breaks[None, :] + np.pi) - np.pi)
        if np.min(gap) <= reach:
            return []
    return fs


def _jaw_floor(bounds) -> float:
    """How far a tolerance class's jaw funnels move: a squeeze's stable orientations by the orientation
    bound, its breakpoints (maxima of the opening) by the width bound; a push-grasp's push moves its
    rests as a push does (twice the orientation bound, which this is at least)."""
    if bounds is None:
        return 0.0
    return bounds.orientation + max(bounds.orientation, bounds.width)


def jaw_actions(part, vote: VoteCurve, friction: Friction, spec, model: str, bounds=None) -> list:
    """The step maps of a parallel-jaw model: the squeeze, or one push-grasp per push direction.

    A push-grasp's push is a push by one jaw (true centre of mass, jaw
    friction ``friction``), chosen as :func:`push_actions` chooses free
    pushes: friction-proof directions, one per topology cell of tau. For a
    tolerance class (``bounds``) a push-grasp takes every tau within
    ``bounds.tau`` (one function per topology cell), and a direction whose
    push may leave the part near a squeeze breakpoint is not used.
    """
    sqs = _squeezes(part, bounds)
    if model == SQUEEZE_NAME:
        grow = _jaw_floor(bounds)
        blocked = None
        if grow > 0:
            b = np.concatenate([np.asarray(sq.breakpoints) for sq in sqs])
            blocked = (b - grow, b + grow)
        m = step_map(sqs, jaw_period(part), blocked, label=JawAction("squeeze"), merge=grow)
        return [] if m is None else [replace(m, across=True) if bounds is not None else m]
    out = []
    for m in push_actions(vote, part.period, friction, spec):
        a = m.label
        if a.tau_lo != a.tau_hi:
            continue                 # a push-grasp needs one push function (a friction-proof push)
        slack = 0.0 if bounds is None else bounds.slack(a.tau_lo, a.tau_hi)
        fs = _grasp_functions(part, vote, a.tau_lo, sqs, bounds)
        if not fs:
            continue
        blocked = None
        grow = _jaw_floor(bounds)
        if len(fs) > 1 or grow > 0:
            sweep = blocked_regions(vote, a.tau_lo - slack, a.tau_hi + slack)
            b = np.concatenate([np.asarray(f.breakpoints) for f in fs])
            blocked = (np.concatenate([sweep[0], b]) - grow, np.concatenate([sweep[1], b]) + grow)
        mm = step_map(fs, part.period, blocked, merge=grow,
                      label=JawAction("push-grasp", a.delta, a.tau_lo, a.tau_hi, max(a.direction_margin - slack, 0.0)))
        if mm is not None:
            out.append(replace(mm, across=True) if bounds is not None else mm)
    return out


def resting_jaws(part, vote, period, final, step, tol: float = FINAL_TOL):
    """(edge, contact, jaw contacts) of a parallel-jaw plan's final orientation."""
    f = (squeeze_function(part) if step.action == "squeeze"
         else push_grasp_function(part, step.tau_range[0], vote))
    d = np.abs(wrap(f.stable - final + 0.5 * period, period) - 0.5 * period)
    exact = np.abs(wrap(f.stable - final + np.pi) - np.pi)
    cand = np.nonzero(d < tol)[0]
    if len(cand) == 0:
        raise InternalError("the final orientation is not a stable orientation of the jaws")
    i = int(cand[np.argmin(exact[cand])])
    o = f.orientations[i]
    return o.edge, o.contact, np.asarray(f.contacts[i])


#: Hull vertices within this fraction of the part's size of a jaw touch it (two of them: an edge flush).
JAW_TOUCH_TOL = 1e-7


def jaw_touches(part, phi, contacts=None, tol: float = JAW_TOUCH_TOL):
    """What touches the lower and the upper jaw with the part at orientation ``phi``.

    The jaws are the lines y = min and y = max of the hull rotated by ``phi``
    (the jaw frame of :mod:`feederplan.mechanics.squeeze`: the lower jaw is
    the fence of a push).

    Parameters
    ----------
    part : Part
    phi : float
        Orientation (radians).
    contacts : ndarray (2, 2), optional
        The (lower, upper) jaw contacts (body frame), the exact points on a
        curve; default the extreme hull vertices.
    tol : float
        Relative to ``part.size``.

    Returns
    -------
    tuple of two (kind, points)
        For the lower jaw, then the upper: ``("edge", ndarray (2, 2))`` (its
        ends left to right along the jaw, body frame), ``("vertex", (x, y))``
        or ``("curve", (x, y))``.

    Examples
    --------
    The 3-4-5 triangle squeezed at 36.87 deg: its long edge lies flush with
    the upper jaw, its right-angle vertex on the lower one.

    >>> from feederplan.geometry.part import make_part
    >>> tri = make_part([[0, 0], [4, 0], [0, 3]])
    >>> (lk, lp), (uk, up) = jaw_touches(tri, math.atan2(3, 4))
    >>> lk, lp.tolist(), uk, up.tolist()
    ('vertex', [0.0, 0.0], 'edge', [[0.0, 3.0], [4.0, 0.0]])
    """
    hull = np.asarray(part.hull, dtype=float)
    c, s = math.cos(phi), math.sin(phi)
    x = hull[:, 0] * c - hull[:, 1] * s
    y = hull[:, 0] * s + hull[:, 1] * c
    gap = tol * part.size
    out = []
    for k, height in enumerate((y, -y)):
        near = np.nonzero(height - height.min() <= gap)[0]
        if len(near) >= 2:
            ends = [near[np.argmin(x[near])], near[np.argmax(x[near])]]
            out.append(("edge", hull[ends].copy()))
            continue
        i = int(near[0])
        curved = bool(part.hull_curved[i] or part.hull_curved[i - 1])
        point = hull[i] if contacts is None or not curved else np.asarray(contacts[k], dtype=float)
        out.append(("curve" if curved else "vertex", np.asarray(point, dtype=float).copy()))
    return tuple(out)


def _degrees(x) -> str:
    return f"{math.degrees(x):.2f}"


SQUEEZE_NAME = "squeeze"


class _JawModel(FeederModel):
    """What squeezes and push-grasps share: Goldberg's chain over the jaw step functions.

    The plan is optimal as free pushes are (the chain of widest arcs holds
    the widest arc any k steps collapse, over every admissible step).
    """

    legend = ("alpha: rotation of the gripper relative to the part before the step; a push-grasp's jaw "
              "pushes in direction delta, then both jaws close (frictionless jaws)")

    def _maps(self, part, vote, friction, spec, bounds=None):
        maps = jaw_actions(part, vote, friction, spec, self.name, bounds)
        if not maps:
            why = (" (or, for the tolerance class, its push leaves the part where a squeeze may go either way)"
                   if bounds is not None and self.name != SQUEEZE_NAME else "")
            raise NoPlanError(f"no plan exists: every admissible {self.nouns[0]} rolls the part{why}", reason="rolls")
        return maps

    def indistinct(self, bounds):
        """Nearly parallel edges flush on either jaw are one rest for the class (:func:`_squeezes`)."""
        return self.margin_floor(bounds)

    def final_spread(self, bounds, final=None, period=None):
        """A squeeze's rests closer than its class can tell apart are one (:func:`_squeezes`): the part
        may end at any of them, each turned by its own edge's bound."""
        return self.margin_floor(bounds)

    def margin_floor(self, bounds):
        return _jaw_floor(bounds)

    def search(self, part, vote, friction, spec, *, where="feeder", bounds=None):
        maps = self._maps(part, vote, friction, spec, bounds)
        fp = free_plan(maps, min_margin=spec.min_margin, max_length=spec.max_length)
        steps = []
        for k, st in enumerate(fp.steps):
            a, margin = st.label, (st.margin if k else np.inf)
            orients = tuple(float(v) for v in st.orientations)
            if a.action == "squeeze":
                steps.append(SqueezeStep(alpha=float(st.alpha), orientations=orients, margin=margin))
            else:
                steps.append(PushGraspStep(alpha=float(st.alpha), delta=float(a.delta), tau_range=(a.tau_lo, a.tau_hi),
                                           orientations=orients, margin=margin, direction_margin=a.direction_margin))
        return ModelPlan(tuple(steps), maps[0].period, float(steps[-1].orientations[0]))

    def shortest(self, part, vote, friction, spec, *, bounds=None):
        return free_length(self._maps(part, vote, friction, spec, bounds), min_margin=spec.min_margin).length

    def shift(self, previous, step):
        return 0.0 if previous is None else float(step.alpha)

    def step_function(self, part, vote, step, mu):
        if step.action == "squeeze":
            return squeeze_function(part)
        return push_grasp_function(part, float(effective_direction(step.delta, math.atan(mu))), vote)

    def step_functions(self, part, vote, step, friction, index=0, bounds=None):
        sqs = _squeezes(part, bounds)
        if step.action == "squeeze":
            fs = sqs
        else:
            t0, t1 = push_taus(step.delta, friction)
            if t0 != t1:
                raise NotProved(f"not proved: push-grasp {index + 1} depends on friction")
            fs = _grasp_functions(part, vote, t0, sqs, bounds)
            if not fs:
                raise NotProved(f"not proved: push-grasp {index + 1} may roll the part, or leave it where a "
                                "squeeze of the tolerance class goes either way")
        if any(len(f.stable) == 0 for f in fs):
            raise NotProved(f"not proved: step {index + 1} has no stable orientation")
        bp = np.concatenate([np.asarray(f.breakpoints) for f in fs])
        lo = hi = bp
        if step.action != "squeeze" and len(fs) > 1:
            sweep = blocked_regions(vote, t0 - bounds.slack(t0), t0 + bounds.slack(t0))
            lo, hi = np.concatenate([sweep[0], bp]), np.concatenate([sweep[1], bp])
        grow = self.margin_floor(bounds) * (1.0 - CLASS_MARGIN_SLACK)
        return tuple(fs), (lo - grow, hi + grow)

    def final_period(self, part, steps):
        return jaw_period(part) if steps[-1].action == "squeeze" else part.period

    def resting(self, part, vote, period, final, step, tol=FINAL_TOL):
        return resting_jaws(part, vote, period, final, step, tol)

    def columns(self, plan):
        return (Column("alpha", 9, lambda s: _degrees(s.alpha)), Column("action", 10, lambda s: s.action),
                Column("delta", 8, lambda s: _degrees(s.delta) if s.action == "push-grasp" else "-"))

    def final_touches(self, plan):
        touches = jaw_touches(plan.part, plan.final, plan.final_jaws)
        return tuple((which, kind, pts) for which, (kind, pts) in zip(("lower", "upper"), touches))

    def final_extras(self, plan):
        out = {}
        if plan.final_jaws is not None:
            out["jaw_contacts"] = [[float(v) for v in p] for p in plan.final_jaws]
        out["jaws"] = {which: {kind: np.asarray(pts, dtype=float).tolist()}
                       for which, kind, pts in self.final_touches(plan)}
        if plan.jaw_ambiguity:
            out["either_deg"] = [deg(v) for v in plan.jaw_ambiguity]
        return out

    def step_from_dict(self, data, *, where, friction, belt_width=None, part_size=None):
        if "alpha_deg" not in data:
            raise ConfigError(f"{where}.alpha_deg: expected a number, got nothing")
        action = data.get("action")
        allowed = tuple(t.action for t in self.step_types)
        if action not in allowed:
            raise ConfigError(f"{where}.action: expected {' or '.join(repr(a) for a in allowed)}, "
                              f"got {action!r:.40}")
        alpha = math.radians(number(data["alpha_deg"], f"{where}.alpha_deg"))
        orients = orientations_from_dict(data, where)
        if action == "squeeze":
            return SqueezeStep(alpha=alpha, orientations=orients)
        delta = check_direction(number(data.get("delta_deg", 90.0), f"{where}.delta_deg"), f"{where}.delta_deg")
        return PushGraspStep(alpha=alpha, delta=delta, tau_range=push_taus(delta, friction), orientations=orients)


class SqueezeModel(_JawModel):
    """A parallel-jaw gripper: turn by alpha, close the frictionless jaws (friction plays no part)."""

    name = SQUEEZE_NAME
    nouns = ("squeeze", "squeezes")
    step_type = SqueezeStep
    step_types = (SqueezeStep,)
    uses_friction = False


class PushGraspModel(_JawModel):
    """Push-grasps: one jaw pushes the part in direction delta (jaw friction), then both close."""

    name = "push-grasp"
    nouns = ("push-grasp", "push-grasps")
    step_type = PushGraspStep
    step_types = (SqueezeStep, PushGraspStep)
    settings = (Setting("delta_deg", "delta_range", "angle range", (0.0, 180.0)),)
