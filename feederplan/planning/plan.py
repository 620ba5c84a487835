"""The plan: the result of :func:`feederplan.solve`, its steps and their units.

A :class:`Plan` holds its part, model, friction, steps (the model's typed
steps, e.g. :class:`~feederplan.planning.push.PushStep`; radians inside,
degrees only in :meth:`Plan.to_dict`), the final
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
from .model import deg, feeder_model
from .verify import Verification

__all__ = ["Plan", "LONG_PLAN", "SMALL_MARGIN"]

#: A plan this long or longer gets a warning.
LONG_PLAN = 10
#: A plan with a smaller margin (radians) gets a warning.
SMALL_MARGIN = np.radians(1.0)


@dataclass(frozen=True, eq=False)
class Plan:
    """A verified orienting plan.

    Attributes
    ----------
    part : Part
    model : str
        The model's name (:attr:`feeder` is the model object).
    friction : Friction
    steps : tuple
        The model's typed steps (:attr:`FeederModel.step_type`).
    final : float
        Final orientation relative to the last fence (radians, modulo the
        symmetry period).
    final_edge : ndarray (2, 2) or None
        Resting edge (left end, right end) in the part file's coordinates.
    final_contact : ndarray (2,)
        Resting contact point (the edge's midpoint for an edge).
    margin : float
        The plan's margin: the smallest step margin of the plan (radians;
        inf for a one-step plan). A step's margin is how far the two ends of
        the smallest arc holding the orientations possible before it lie
        from the funnel boundaries beyond them (for every friction value of
        the range and, for a tolerance class, every part of it): the part
        may be turned by less than that before the step, either way, and the
        plan still works. Boundaries inside the arc do not count (crossing
        one changes which orientation the part reaches next, not whether
        the plan works). The JSON's ``margin_deg``.
    direction_margin : float
        Smallest direction margin of the pushes (radians).
    verification : Verification
        Its ``min_margin`` (the JSON's ``verified.closest_boundary_deg``) is
        another figure: the closest the re-simulated orientations came to
        *any* funnel boundary of the next step, those inside the arc
        included, on the planned part. It is often smaller than
        :attr:`margin` (the L-bracket's push plan: 5.86 deg against 12.84:
        an orientation inside the arc lies next to a boundary), and may be
        larger for a tolerance class (whose boundaries the margin widens).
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
    tolerance : TolerantPart or None
        The tolerance class the plan holds for
        (:func:`feederplan.geometry.tolerance.tolerant_part`); None for a
        plan of the drawing taken as exact. ``part`` is then its planned
        part (hull merged and symmetrised within the tolerance).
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
    tolerance: Optional[object] = None

    @property
    def feeder(self):
        """The plan's :class:`~feederplan.planning.model.FeederModel`."""
        return feeder_model(self.model)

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
        return self.feeder.final_period(self.part, self.steps) if self.steps else self.part.period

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
        """Conveyor plans: the part's world orientation after the last fence (None for other models)."""
        world = getattr(self.feeder, "world_orientation", None)
        return None if world is None or not self.steps else world(self)

    def to_dict(self) -> dict:
        """A JSON-ready description (degrees).

        ``margin_deg`` is the plan's margin (:attr:`margin`, a guarantee for
        every start); ``verified.closest_boundary_deg`` the closest the
        re-simulation came to any funnel boundary, those inside the arc
        included (see :attr:`verification`): neither bounds the other.
        """
        model = self.feeder
        final = {"orientation_deg": deg(self.final), "contact": [float(v) for v in self.final_contact]}
        if self.final_edge is not None:
            final["edge"] = [[float(v) for v in p] for p in self.final_edge]
        final.update(model.final_extras(self))
        final["modulo_deg"] = deg(self.period)
        if self.tolerance is not None:      # the parts of the class rest on their own, turned, final edge
            final["within_deg"] = deg(model.final_spread(self.tolerance.bounds, self.final, self.period))
        drawn = self.tolerance.drawn if self.tolerance is not None else self.part
        out = {
            "part": self.part.name,
            "part_fingerprint": drawn.fingerprint(),
            "units": self.part.units,
            "model": self.model,
            "mu": self.friction.to_json(),
            "length": self.length,
            "symmetry": self.part.symmetry,
            "margin_deg": deg(self.margin),
            "direction_margin_deg": deg(self.direction_margin),
            "planner": self.planner,
            "verified": self.verification.to_dict(),
            "final": final,
            "steps": [s.to_dict() for s in self.steps],
        }
        if self.steps:
            out.update(model.plan_extras(self))
        tp = self.tolerance
        if tp is not None:
            out["tolerance"] = tp.tolerance.to_dict()
            out["tolerance"].update({"planned_outline": float(tp.outline), "planned_com": float(tp.com),
                                     "merged_vertices": int(tp.merged), "drawn_symmetry": int(tp.drawn.symmetry)})
        else:
            out["tolerance"] = {"outline": 0.0, "com": 0.0}
        if self.notes:
            out["notes"] = list(self.notes)
        if self.part.outline_symmetry < self.part.symmetry:
            out["outline_symmetry"] = self.part.outline_symmetry
        from ..mechanics.critical import critical_mu
        out["critical_mu"] = [float(m) for m in critical_mu(vote_curve(self.part))]
        if self.length == 0:
            out["nothing_to_orient"] = True
        return out
