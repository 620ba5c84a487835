"""Mechanics: how a pushed or squeezed part turns, as functions of its orientation.

Everything here follows Mason's voting rule and the quasi-static model of
docs/mechanics.md; it knows nothing of plans.

Modules
-------
friction
    :class:`Friction`, one coefficient or a range, and its cone half-angles.
vote
    The vote transition curve psi(phi) of Mason's rule (exact for polygons).
funnels
    Push functions: stable orientations, funnel breakpoints, the effective
    push direction tau.
psd
    Brost's push-stability diagram on a (phi, delta) grid.
critical
    Critical friction values and the extended PSD over friction.
diameter
    The diameter function between parallel jaws, and its extrema.
squeeze
    Squeeze and push-grasp functions of a parallel-jaw gripper.
"""

from .critical import ExtendedPSD, FrictionInterval, critical_mu, extended_psd, friction_intervals
from .diameter import DiameterFunction, diameter_function
from .friction import Friction
from .funnels import PushFunction, StableOrientation, effective_direction, push_function
from .psd import PushStabilityDiagram, push_stability_diagram
from .squeeze import SqueezeFunction, diameter_curve, jaw_period, push_grasp_function, squeeze_function
from .vote import VoteCurve, vote_curve, wrap

__all__ = [
    "DiameterFunction", "ExtendedPSD", "Friction", "FrictionInterval", "PushFunction",
    "PushStabilityDiagram", "SqueezeFunction", "StableOrientation", "VoteCurve", "critical_mu",
    "diameter_curve", "diameter_function", "effective_direction", "extended_psd", "friction_intervals",
    "jaw_period", "push_function", "push_grasp_function", "push_stability_diagram", "squeeze_function",
    "vote_curve", "wrap",
]
