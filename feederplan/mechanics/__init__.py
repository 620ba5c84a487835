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
roots
    Brent's method for the refinements on exact curves (no scipy).
"""

from .._lazy import lazy_exports

# names load their module on first use: importing one module of the package loads no other
__getattr__, __dir__, __all__ = lazy_exports(__name__, {
    "ExtendedPSD": "critical", "FrictionInterval": "critical", "critical_mu": "critical",
    "extended_psd": "critical", "friction_intervals": "critical", "DiameterFunction": "diameter",
    "diameter_function": "diameter", "Friction": "friction", "PushFunction": "funnels",
    "StableOrientation": "funnels", "effective_direction": "funnels", "push_function": "funnels",
    "PushStabilityDiagram": "psd", "push_stability_diagram": "psd", "SqueezeFunction": "squeeze",
    "diameter_curve": "squeeze", "jaw_period": "squeeze", "push_grasp_function": "squeeze",
    "squeeze_function": "squeeze", "VoteCurve": "vote", "vote_curve": "vote", "wrap": "vote",
})

