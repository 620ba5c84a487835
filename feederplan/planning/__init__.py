"""Planning: the shortest orienting plan for a feeder model, proved before it is returned.

The state of every planner is an arc of orientations, never a set: push
functions are monotone, so arcs map to arcs and the search is polynomial
(docs/planning.md).

Modules
-------
model
    :class:`FeederModel`, the protocol every feeder model follows, and the
    registry the rest of the library asks (:func:`feeder_model`).
registry
    The one place the models are registered.
feeder
    :class:`FeederSpec`: the model's name and every model's settings.
actions
    What one step may do over a friction range, as a step map on the circle.
push, conveyor, jaws
    One module per model (squeeze and push-grasp share one, since they
    differ only in the step function mechanics gives them): its settings,
    typed steps, search, step functions and table columns.
arcs
    Goldberg's chain of widest arcs for freely rotated actions (push,
    squeeze, push-grasp): exact and optimal.
fences
    The exact forward search over arcs and fence offsets for conveyors.
intervals
    Keyed interval sets as sorted arrays (the fence search's offsets).
bitmaps
    The seed paper's bitmap planner, kept as an independent cross-check.
verify
    The proof (exact composition of step functions) and the re-simulation.
layout
    Where each fence of a conveyor plan stands on the belt (units of the part).
plan, solver
    The :class:`Plan` result, and :func:`solve`, which ties the above together.
"""

from .._lazy import lazy_exports

# every name loads its module on first use, and a model's module when the model is first asked for
# (planning.registry): a push plan imports neither the fence search nor the jaws
__getattr__, __dir__, _ = lazy_exports(__name__, {
    "ConveyorStep": "conveyor", "FeederSpec": "feeder", "PushGraspStep": "jaws", "SqueezeStep": "jaws",
    "FeederModel": "model", "feeder_model": "model", "model_names": "model", "registered_models": "model",
    "Plan": "plan", "PushStep": "push",
    "FrictionHint": "solver", "shorter_friction": "solver", "shortest_length": "solver", "solve": "solver",
    "Proof": "verify", "Verification": "verify", "prove_plan": "verify", "verify_plan": "verify",
})

__all__ = ["ConveyorStep", "FeederModel", "FeederSpec", "FrictionHint", "Plan", "Proof", "PushGraspStep",
           "PushStep", "SqueezeStep", "Verification", "feeder_model", "model_names", "prove_plan",
           "registered_models", "shortest_length", "shorter_friction", "solve", "verify_plan"]
