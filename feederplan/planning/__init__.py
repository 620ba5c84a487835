"""Planning: the shortest orienting plan for a feeder model, proved before it is returned.

The state of every planner is an arc of orientations, never a set: push
functions are monotone, so arcs map to arcs and the search is polynomial
(docs/planning.md).

Modules
-------
feeder
    :class:`FeederSpec`: the model (push, conveyor, squeeze, push-grasp) and its limits.
actions
    What one step may do over a friction range, as a step map on the circle.
push, conveyor, jaws
    One module per model family: free pushes, conveyor fences, and the
    parallel-jaw models (squeeze and push-grasp share one module, since
    they differ only in the step function mechanics gives them).
arcs
    Goldberg's chain of widest arcs for freely rotated actions (push,
    squeeze, push-grasp): exact and optimal.
fences
    The exact forward search over arcs and fence offsets for conveyors.
bitmaps
    The seed paper's bitmap planner, kept as an independent cross-check.
verify
    The proof (exact composition of step functions) and the re-simulation.
layout
    Where each fence of a conveyor plan stands on the belt (units of the part).
plan, solver
    The :class:`Plan` result, and :func:`solve`, which ties the above together.
"""

from .feeder import MODELS, FeederSpec
from .plan import Plan, PlanStep
from .solver import FrictionHint, shorter_friction, shortest_length, solve
from .verify import Proof, Verification, prove_plan, verify_plan

__all__ = ["MODELS", "FeederSpec", "FrictionHint", "Plan", "PlanStep", "Proof", "Verification",
           "prove_plan", "shortest_length", "shorter_friction", "solve", "verify_plan"]
