"""feederplan: sensorless part-orienting plans from push-stability diagrams.

The pipeline, one module per concept: :mod:`~feederplan.geometry.segments` and
:mod:`~feederplan.geometry.sampling` (outline segments, dense sampling; SVG path data in
:mod:`~feederplan.readwrite.svg_path`) -> :mod:`~feederplan.geometry.part` (hull, centre of mass, symmetry) ->
:mod:`~feederplan.mechanics.vote` (vote transition curve) -> :mod:`~feederplan.mechanics.psd` and
:mod:`~feederplan.mechanics.funnels` (push functions), :mod:`~feederplan.mechanics.squeeze`
(parallel jaws: squeeze and push-grasp functions) -> :mod:`~feederplan.mechanics.critical`
(critical friction, extended PSD) -> :mod:`~feederplan.planning.actions` (step maps)
-> :mod:`~feederplan.planning.arcs` and :mod:`~feederplan.planning.fences` (the exact planners
over arcs) -> :mod:`~feederplan.planning.verify` (proof, re-simulation) -> :mod:`~feederplan.planning.plan`
-> :mod:`~feederplan.readwrite.report`. Pictures live in :mod:`feederplan.drawing.plotting`,
friction studies in :mod:`feederplan.studies.sweep`, the MuJoCo check in
:mod:`feederplan.sim.simulate` (optional extra); none of them is imported here.

Examples
--------
>>> import feederplan as fp
>>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> fp.critical_mu(fp.vote_curve(rect)).round(9).tolist()
[0.5, 2.0]
>>> fp.solve(rect, fp.Friction(0.6), n_starts=1000).length
1
"""

from .errors import ConfigError, FeederplanError, GeometryError, NoPlanError
from .geometry.part import Part, make_part
from .geometry.radius import radius_function
from .mechanics.critical import ExtendedPSD, FrictionInterval, critical_mu, extended_psd, friction_intervals
from .mechanics.friction import Friction
from .mechanics.funnels import PushFunction, StableOrientation, effective_direction, push_function
from .mechanics.psd import PushStabilityDiagram, push_stability_diagram
from .mechanics.squeeze import (
    DiameterFunction,
    SqueezeFunction,
    diameter_function,
    push_grasp_function,
    squeeze_function,
)
from .mechanics.vote import VoteCurve, vote_curve
from .planning.feeder import FeederSpec
from .planning.plan import Plan, PlanStep, plan_from_dict, solve
from .planning.verify import Verification, verify_plan
from .readwrite.config import PartFile, load_part_file

__version__ = "0.1.0"

__all__ = [
    "ConfigError", "DiameterFunction", "ExtendedPSD", "FeederSpec", "FeederplanError", "Friction", "FrictionInterval",
    "GeometryError", "NoPlanError", "Part", "PartFile", "Plan", "PlanStep", "PushFunction",
    "PushStabilityDiagram", "SqueezeFunction", "StableOrientation", "Verification", "VoteCurve", "critical_mu",
    "diameter_function", "effective_direction", "extended_psd", "friction_intervals", "load_part_file", "make_part",
    "plan_from_dict", "push_function", "push_grasp_function", "push_stability_diagram", "radius_function",
    "solve", "squeeze_function",
    "verify_plan", "vote_curve",
]
