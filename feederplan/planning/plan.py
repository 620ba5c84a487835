"""The plan: the result of :func:`feederplan.solve`, its steps and their units.

A :class:`Plan` holds its part, model, friction, steps (:class:`PlanStep`,
radians inside, degrees only in :meth:`Plan.to_dict`), the final
orientation and contact, the margins and the verification that proved it.
It is computed in :mod:`feederplan.planning.solver` and read back from a plan
file by :func:`feederplan.readwrite.plan_file.plan_from_dict`.

Examples
--------
>>> import feederplan as fp
>>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> plan = fp.solve(rect, fp.Friction(0.0), n_starts=500)
>>> plan.length, round(float(np.degrees(plan.margin)), 3)
(2, 18.435)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..geometry.part import Part
from ..mechanics.friction import Friction
from ..mechanics.vote import vote_curve, wrap
from .verify import Verification

__all__ = ["PlanStep", "Plan", "DEFAULT_BELT_FACTOR", "LONG_PLAN", "SMALL_MARGIN"]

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
            from ..mechanics.squeeze import jaw_period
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
