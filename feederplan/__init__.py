"""feederplan: sensorless part-orienting plans from push-stability diagrams.

The pipeline, one module per concept: :mod:`~feederplan.outline` (segments,
SVG, sampling) -> :mod:`~feederplan.part` (hull, centre of mass, symmetry) ->
:mod:`~feederplan.vote` (vote transition curve) -> :mod:`~feederplan.psd` and
:mod:`~feederplan.funnels` (push functions), :mod:`~feederplan.squeeze`
(parallel jaws: squeeze and push-grasp functions) -> :mod:`~feederplan.critical`
(critical friction, extended PSD) -> :mod:`~feederplan.actions` (step maps)
-> :mod:`~feederplan.arcs` and :mod:`~feederplan.fences` (the exact planners
over arcs) -> :mod:`~feederplan.verify` (proof, re-simulation) -> :mod:`~feederplan.plan`
-> :mod:`~feederplan.report`. Pictures live in :mod:`feederplan.plotting`,
friction studies in :mod:`feederplan.sweep`, the MuJoCo check in
:mod:`feederplan.simulate` (optional extra); none of them is imported here.

Examples
--------
>>> import feederplan as fp
>>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> fp.critical_mu(fp.vote_curve(rect)).round(9).tolist()
[0.5, 2.0]
>>> fp.solve(rect, fp.Friction(0.6), n_starts=1000).length
1
"""

from .config import PartFile, load_part_file
from .critical import ExtendedPSD, FrictionInterval, critical_mu, extended_psd, friction_intervals
from .errors import ConfigError, FeederplanError, GeometryError, NoPlanError
from .feeder import FeederSpec
from .friction import Friction
from .funnels import PushFunction, StableOrientation, effective_direction, push_function
from .part import Part, make_part
from .plan import Plan, PlanStep, plan_from_dict, solve
from .psd import PushStabilityDiagram, push_stability_diagram
from .radius import radius_function
from .squeeze import DiameterFunction, SqueezeFunction, diameter_function, push_grasp_function, squeeze_function
from .verify import Verification, verify_plan
from .vote import VoteCurve, vote_curve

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
