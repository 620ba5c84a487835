"""feederplan: sensorless part-orienting plans from push-stability diagrams.

The package is laid out by stage of the pipeline; each stage imports only
the stages below it (an import-linter contract in pyproject.toml keeps it so):

geometry
    Outline segments and sampling, the :class:`Part` (hull, centre of mass,
    symmetry), the radius function.
mechanics
    Mason's voting rule: vote curve, push functions, PSD, critical friction
    and the extended PSD; the diameter, squeeze and push-grasp functions.
planning
    One module per model (push, conveyor, parallel jaws), the exact planners
    over arcs, the bitmap cross-check, the proof, the :class:`Plan`.
studies
    Friction sweeps and the recommended fence friction.
sim
    The MuJoCo check (optional extra ``feederplan[sim]``).
readwrite
    Part files, CAD drawings (DXF, SVG), plan files, tables and JSON.
drawing
    Every picture, and the HTML sweep report (matplotlib imported lazily).
cli
    The ``feederplan`` command, one module per command.

The names below are the public API; :mod:`feederplan.drawing`,
:mod:`feederplan.sim` and the other subpackages re-export theirs.

Examples
--------
>>> import feederplan as fp
>>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> fp.critical_mu(fp.vote_curve(rect)).round(9).tolist()
[0.5, 2.0]
>>> fp.solve(rect, fp.Friction(0.6), n_starts=1000).length
1
"""

from ._lazy import lazy_exports
from .errors import ConfigError, FeederplanError, GeometryError, InternalError, NoPlanError

__version__ = "0.1.0"

# every name loads its module on first use: the command line imports only what its command needs
__getattr__, __dir__, _ = lazy_exports(__name__, {
    "Part": "geometry.part", "make_part": "geometry.part", "radius_function": "geometry.radius",
    "Tolerance": "geometry.tolerance",
    "ExtendedPSD": "mechanics.critical", "FrictionInterval": "mechanics.critical",
    "critical_mu": "mechanics.critical", "extended_psd": "mechanics.critical",
    "friction_intervals": "mechanics.critical",
    "DiameterFunction": "mechanics.diameter", "diameter_function": "mechanics.diameter",
    "Friction": "mechanics.friction",
    "PushFunction": "mechanics.funnels", "StableOrientation": "mechanics.funnels",
    "effective_direction": "mechanics.funnels", "push_function": "mechanics.funnels",
    "PushStabilityDiagram": "mechanics.psd", "push_stability_diagram": "mechanics.psd",
    "SqueezeFunction": "mechanics.squeeze", "push_grasp_function": "mechanics.squeeze",
    "squeeze_function": "mechanics.squeeze",
    "VoteCurve": "mechanics.vote", "vote_curve": "mechanics.vote",
    "FeederSpec": "planning.feeder",
    "FeederModel": "planning.model", "feeder_model": "planning.model", "model_names": "planning.model",
    "Plan": "planning.plan", "solve": "planning.solver",
    "Verification": "planning.verify", "verify_plan": "planning.verify",
    "PartFile": "readwrite.config", "load_part_file": "readwrite.config",
    "plan_from_dict": "readwrite.plan_file",
    "sweep": "studies",
})

__all__ = [
    "ConfigError", "DiameterFunction", "ExtendedPSD", "FeederModel", "FeederSpec", "FeederplanError",
    "Friction", "FrictionInterval", "GeometryError", "InternalError", "NoPlanError", "Part", "PartFile",
    "Plan", "PushFunction", "PushStabilityDiagram", "SqueezeFunction", "StableOrientation", "Tolerance", "Verification",
    "VoteCurve", "critical_mu", "diameter_function", "effective_direction", "extended_psd", "feeder_model",
    "friction_intervals", "load_part_file", "make_part", "model_names", "plan_from_dict", "push_function",
    "push_grasp_function", "push_stability_diagram", "radius_function", "solve", "squeeze_function", "sweep",
    "verify_plan", "vote_curve",
]
