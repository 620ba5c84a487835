"""The free-push model: a fence pushes the part in direction delta, after any rotation alpha.

Free pushes are friction-proof when delta lies inside the smallest friction
cone of the range (tau = delta for every mu); one push per topology cell of
tau is enough for polygons, because within a cell the breakpoints all move
with slope 1 and the funnel widths do not change. For curved outlines widths
do change, so a grid of taus is added. When no allowed delta is
friction-proof, the end of the range nearest the cone is used: its tau
interval lies inside every other's, so its outcomes are a subset of theirs.
The plan is Goldberg's chain of widest arcs (:func:`feederplan.planning.arcs.free_plan`).

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", 1993.
.. [2] M. T. Mason, "Mechanics and planning of manipulator pushing
   operations", Int. J. Robotics Research 5(3), 1986.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, NoPlanError
from ..mechanics.friction import Friction
from ..mechanics.funnels import effective_direction
from ..mechanics.vote import VoteCurve
from ..tolerances import FINAL_TOL
from .actions import (
    CURVED_TAU_STEP,
    cached_push_function,
    resting_edge,
    tau_cells,
    tau_functions,
    tau_map,
    tau_set,
    vote_extrema,
)
from .arcs import free_length, free_plan
from .model import Column, FeederModel, ModelPlan, Setting, deg, number, orientations_from_dict

__all__ = ["PushAction", "PushStep", "PushModel", "push_actions", "push_taus", "check_direction"]


@dataclass(frozen=True)
class PushAction:
    """A free push in direction delta (radians), with its tau interval.

    ``direction_margin`` is how far tau may move before a stable orientation
    appears or vanishes (inf when none can; 0 for a push outside the cone).
    """

    delta: float
    tau_lo: float
    tau_hi: float
    direction_margin: float = np.inf


def push_taus(delta: float, friction: Friction) -> tuple:
    """(tau_lo, tau_hi): the effective directions of a push in direction ``delta`` over the range.

    Examples
    --------
    >>> [round(math.degrees(t), 2) for t in push_taus(math.radians(60), Friction(0.0, 1.0))]
    [60.0, 90.0]
    """
    t = sorted(float(effective_direction(delta, th)) for th in (friction.theta_lo, friction.theta_hi))
    return t[0], t[1]


def check_direction(delta_deg: float, where: str) -> float:
    """The push direction ``delta_deg`` in radians, if strictly between 0 and 180 deg, else a ConfigError."""
    if not 0 < delta_deg < 180:
        raise ConfigError(f"{where}: expected a direction strictly between 0 and 180, got {delta_deg:g}")
    return math.radians(delta_deg)


@dataclass(frozen=True)
class PushStep:
    """One free push of a plan (radians; degrees only in :meth:`to_dict`).

    Attributes
    ----------
    alpha : float
        Rotation of the part relative to the fence before the push
        (phi_k = p_delta(phi_{k-1} + alpha)).
    delta : float
        The push direction.
    tau_range : (float, float)
        Effective force directions over the friction range.
    orientations : tuple of float
        Orientations still possible after the step, relative to its fence.
    margin : float
        Smallest distance from a possible orientation to a funnel boundary
        at this step (inf for the first step, which takes any orientation).
    direction_margin : float
        How far tau may move before a stable orientation appears or
        vanishes (inf when none can).
    """

    alpha: float
    delta: float
    tau_range: tuple
    orientations: tuple = ()
    margin: float = np.inf
    direction_margin: float = np.inf

    def to_dict(self) -> dict:
        """The step in a plan file (degrees)."""
        return {"alpha_deg": deg(self.alpha), "delta_deg": deg(self.delta),
                "orientations_deg": [deg(o) for o in self.orientations], "margin_deg": deg(self.margin)}

    @classmethod
    def from_dict(cls, data: dict, *, where: str, friction: Friction, belt_width=None, part_size=None) -> "PushStep":
        """The step from its :meth:`to_dict` form (``where`` names the step in errors)."""
        for k in ("alpha_deg", "delta_deg"):
            if k not in data:
                raise ConfigError(f"{where}.{k}: expected a number, got nothing")
        alpha = math.radians(number(data["alpha_deg"], f"{where}.alpha_deg"))
        delta = check_direction(number(data["delta_deg"], f"{where}.delta_deg"), f"{where}.delta_deg")
        return cls(alpha=alpha, delta=delta, tau_range=push_taus(delta, friction),
                   orientations=orientations_from_dict(data, where))


def push_actions(vote: VoteCurve, period: float, friction: Friction, spec, slack: float = 0.0,
                 grow: float = 0.0, pads=None) -> list:
    """The step maps of the free pushes worth trying, largest direction margin first.

    ``slack`` (radians, or a function of the tau interval giving them:
    :meth:`~feederplan.geometry.tolerance.ToleranceBounds.slack`) widens every
    push's tau interval on both sides: the parts of a tolerance class push as
    if tau were that far off; it comes off the direction margin. ``grow``
    widens every blocked interval, ``pads`` gives every rest its own
    (:func:`~feederplan.planning.actions.tau_map`).

    Examples
    --------
    >>> import feederplan as fp
    >>> vc = fp.vote_curve(fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> [round(float(np.degrees(m.label.delta)), 2) for m in push_actions(vc, np.pi, Friction(0.6), fp.FeederSpec())]
    [90.0, 61.24, 118.76]
    """
    dlo, dhi = spec.delta_range
    tl, th = friction.theta_lo, friction.theta_hi
    ext = vote_extrema(vote)
    out = []
    klass = pads is not None and vote.exact      # a polygon's class: the map from its bounds, in one place
    if klass and pads.knots:     # the class's pushes change where tau meets an edge end's psi give or take its slack
        ext = np.sort(np.concatenate([ext] + [np.array([p - s, p + s]) for p, s in pads.knots]))
    fp_lo, fp_hi = max(dlo, 0.5 * np.pi - tl), min(dhi, 0.5 * np.pi + tl)
    if fp_lo <= fp_hi:
        taus = tau_cells(fp_lo, fp_hi, ext, include_ends=False)
        if vote.exact is False and fp_hi > fp_lo:
            # a grid anchored at the normal push, the same at every friction: the push functions of
            # neighbouring friction values (a sweep) are then mostly the same ones, computed once
            k = np.arange(np.floor((fp_lo - 0.5 * np.pi) / CURVED_TAU_STEP),
                          np.ceil((fp_hi - 0.5 * np.pi) / CURVED_TAU_STEP) + 1)
            grid = 0.5 * np.pi + k * CURVED_TAU_STEP
            taus = sorted(set(taus) | {float(t) for t in grid if fp_lo < t < fp_hi})
        for t in taus:
            sl = 0.0 if klass else slack(t, t) if callable(slack) else slack     # a class's cuts hold its slacks
            dm = max(float(np.min(np.abs(ext - t))) - sl, 0.0) if len(ext) else np.inf
            if klass:
                out.append((dm, PushAction(float(t), float(t), float(t), dm), (float(t), float(t))))
                continue
            ts = tau_set(vote, t - sl, t + sl, ends=sl == 0, at=t)
            out.append((dm, PushAction(float(t), ts.lo, ts.hi, dm), ts))
    else:
        d = dhi if dhi < 0.5 * np.pi - tl else dlo
        t_a = float(effective_direction(d, tl))
        t_b = float(effective_direction(d, th))
        dm = 0.0 if len(ext) else np.inf
        if klass:
            lo, hi = min(t_a, t_b), max(t_a, t_b)
            out.append((dm, PushAction(float(d), lo, hi, dm), (lo, hi)))
        else:
            sl = slack(min(t_a, t_b), max(t_a, t_b)) if callable(slack) else slack
            ts = tau_set(vote, min(t_a, t_b) - sl, max(t_a, t_b) + sl, ends=sl == 0)
            out.append((dm, PushAction(float(d), ts.lo, ts.hi, dm), ts))
    out.sort(key=lambda r: -r[0])
    if klass:
        from .classes import class_step_map

        maps = [class_step_map(vote, period, *ts, pads, label=a) for _, a, ts in out]
    else:
        maps = [tau_map(vote, period, ts, label=a, grow=grow, pads=pads) for _, a, ts in out]
    return [m for m in maps if m is not None]


def _degrees(x, digits: int = 2) -> str:
    return f"{math.degrees(x):.{digits}f}"


def _tau_text(step) -> str:
    lo, hi = step.tau_range
    return _degrees(lo) if lo == hi else f"{_degrees(lo, 1)}..{_degrees(hi, 1)}"


ROLLS = ("no plan exists: no admissible push has a stable orientation (each rolls the part along the fence, "
         "or it translates without turning)")


class PushModel(FeederModel):
    """Free pushes: turn the part by alpha, push it in direction delta (Goldberg's chain of widest arcs).

    The plan is optimal: :func:`~feederplan.planning.arcs.free_plan`'s chain
    A_1, A_2, ... holds the widest arc any k steps collapse, over every
    admissible push, so no shorter plan is missed (docs/planning.md).
    """

    name = "push"
    nouns = ("push", "pushes")
    step_type = PushStep
    settings = (Setting("delta_deg", "delta_range", "angle range", (0.0, 180.0)),)
    bitmap = True
    legend = ("alpha: rotation of the part relative to the fence before the push; "
              "delta: push direction (deg; see the README, Conventions)")

    def _maps(self, part, vote, friction, spec, bounds=None):
        maps = push_actions(vote, part.period, friction, spec, slack=0.0 if bounds is None else bounds.slack,
                            pads=self.rest_pads(bounds))
        if not maps:
            raise NoPlanError(ROLLS, reason="rolls")
        return maps

    def search(self, part, vote, friction, spec, *, where="feeder", bounds=None):
        fp = free_plan(self._maps(part, vote, friction, spec, bounds), min_margin=spec.min_margin,
                       max_length=spec.max_length)
        steps = tuple(PushStep(alpha=float(st.alpha), delta=float(st.label.delta),
                               tau_range=(st.label.tau_lo, st.label.tau_hi) if bounds is None
                               else push_taus(st.label.delta, friction),
                               orientations=tuple(float(v) for v in st.orientations),
                               margin=st.margin if k else np.inf, direction_margin=st.label.direction_margin)
                      for k, st in enumerate(fp.steps))
        return ModelPlan(steps, part.period, float(steps[-1].orientations[0]))

    def shortest(self, part, vote, friction, spec, *, bounds=None):
        return free_length(self._maps(part, vote, friction, spec, bounds), min_margin=spec.min_margin).length

    def bitmap_step(self, part, action, friction, spec):
        alpha, delta = action
        return PushStep(alpha=float(alpha), delta=float(delta), tau_range=push_taus(delta, friction))

    def shift(self, previous, step):
        return 0.0 if previous is None else float(step.alpha)

    def step_function(self, part, vote, step, mu):
        return cached_push_function(vote, float(effective_direction(step.delta, math.atan(mu))))

    def step_functions(self, part, vote, step, friction, index=0, bounds=None):
        return tau_functions(vote, *push_taus(step.delta, friction), index, bounds, grow=self.margin_floor(bounds))

    class_maps = True

    def class_map(self, part, vote, step, friction, bounds):
        from .classes import class_step_map

        return class_step_map(vote, part.period, *push_taus(step.delta, friction), bounds)

    def margin_floor(self, bounds) -> float:
        """0: a free push carries each rest's own offset (:meth:`rest_pads`) instead of growing every
        boundary by the largest."""
        return 0.0

    def rest_pads(self, bounds):
        return None if bounds is None or bounds.exact else bounds

    def resting(self, part, vote, period, final, step, tol=FINAL_TOL):
        return (*resting_edge(vote, period, final, *step.tau_range, tol), None)

    def columns(self, plan):
        return (Column("alpha", 9, lambda s: _degrees(s.alpha)), Column("delta", 8, lambda s: _degrees(s.delta)),
                Column("tau", 15, _tau_text))
