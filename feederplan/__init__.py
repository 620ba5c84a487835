"""feederplan: sensorless part-orienting plans from push-stability diagrams.

The pipeline, one module per concept: :mod:`~feederplan.geometry.outline` (segments,
SVG, sampling) -> :mod:`~feederplan.geometry.part` (hull, centre of mass, symmetry) ->
:mod:`~feederplan.mechanics.vote` (vote transition curve) -> :mod:`~feederplan.mechanics.psd` and
:mod:`~feederplan.mechanics.funnels` (push functions), :mod:`~feederplan.mechanics.squeeze`
(parallel jaws: squeeze and push-grasp functions) -> :mod:`~feederplan.mechanics.critical`
(critical friction, extended PSD) -> :mod:`~feederplan.planning.actions` (step maps)
-> :mod:`~feederplan.planning.arcs` and :mod:`~feederplan.planning.fences` (the exact planners
over arcs) -> :mod:`~feederplan.planning.verify` (proof, re-simulation) -> :mod:`~feederplan.planning.plan`
-> :mod:`~feederplan.readwrite.report`. Pictures live in :mod:`feederplan.drawing`,
friction studies in :mod:`feederplan.studies.sweep`, the MuJoCo check in
:mod:`feederplan.sim` (optional extra); none of them is imported here.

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
from .mechanics.diameter import DiameterFunction, diameter_function
from .mechanics.friction import Friction
from .mechanics.funnels import PushFunction, StableOrientation, effective_direction, push_function
from .mechanics.psd import PushStabilityDiagram, push_stability_diagram
from .mechanics.squeeze import SqueezeFunction, push_grasp_function, squeeze_function
from .mechanics.vote import VoteCurve, vote_curve
from .planning.feeder import FeederSpec
from .planning.plan import Plan, PlanStep
from .planning.solver import solve
from .planning.verify import Verification, verify_plan
from .readwrite.config import PartFile, load_part_file
from .readwrite.plan_file import plan_from_dict
from .studies import sweep

__version__ = "0.1.0"

__all__ = [
    "ConfigError", "DiameterFunction", "ExtendedPSD", "FeederSpec", "FeederplanError", "Friction", "FrictionInterval",
    "GeometryError", "NoPlanError", "Part", "PartFile", "Plan", "PlanStep", "PushFunction",
    "PushStabilityDiagram", "SqueezeFunction", "StableOrientation", "Verification", "VoteCurve", "critical_mu",
    "diameter_function", "effective_direction", "extended_psd", "friction_intervals", "load_part_file", "make_part",
    "plan_from_dict", "push_function", "push_grasp_function", "push_stability_diagram", "radius_function",
    "solve", "squeeze_function", "sweep",
    "verify_plan", "vote_curve",
]
