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
from .planning.model import FeederModel, feeder_model, model_names
from .planning.plan import Plan
from .planning.solver import solve
from .planning.verify import Verification, verify_plan
from .readwrite.config import PartFile, load_part_file
from .readwrite.plan_file import plan_from_dict

__version__ = "0.1.0"

# the friction study loads on first use: reading a part file or solving need none of it
__getattr__, __dir__, _ = lazy_exports(__name__, {"sweep": "studies"})

__all__ = [
    "ConfigError", "DiameterFunction", "ExtendedPSD", "FeederModel", "FeederSpec", "FeederplanError",
    "Friction", "FrictionInterval", "GeometryError", "InternalError", "NoPlanError", "Part", "PartFile",
    "Plan", "PushFunction", "PushStabilityDiagram", "SqueezeFunction", "StableOrientation", "Verification",
    "VoteCurve", "critical_mu", "diameter_function", "effective_direction", "extended_psd", "feeder_model",
    "friction_intervals", "load_part_file", "make_part", "model_names", "plan_from_dict", "push_function",
    "push_grasp_function", "push_stability_diagram", "radius_function", "solve", "squeeze_function", "sweep",
    "verify_plan", "vote_curve",
]
