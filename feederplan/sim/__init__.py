"""Checking plans on a rigid body with friction, in the MuJoCo physics engine.

The quasi-static rules are exact on paper; this package pushes, squeezes
and push-grasps an extruded copy of the part in MuJoCo, runs whole plans
from random starts, and compares every step with the rules. The set-up is
described in docs/simulation.md. MuJoCo is an optional dependency
(``pip install 'feederplan[sim]'``), imported only inside the functions that
need it: importing this package is cheap.

Modules
-------
rig
    The push rig's constants, the part's MJCF model (mass, inertia, support
    spheres), the rig base :class:`~feederplan.sim.rig.BaseRig`, :class:`Rig`
    and :func:`make_rig`; :func:`require_mujoco`.
loop
    The simulation loop both rigs share: one call's :class:`~feederplan.sim.loop.Episode`
    (a per-call copy of the rig's model, stepping, contacts, yaw unwrapping),
    the argument checks and the settling tests.
push
    One push of the fence until the part settles: :func:`push_once`, :class:`PushResult`.
jaws
    Parallel jaws: :class:`JawRig`, one squeeze or push-grasp (:func:`squeeze_once`,
    :class:`SqueezeResult`).
runs
    One plan from one initial orientation: :func:`run_plan`, :class:`PlanRun`, :class:`StepRun`.
report
    One plan from many random initial orientations: :func:`simulate_plan`,
    :class:`SimulationReport`.
movie
    A run animated from above (GIF or MP4): :func:`write_movie`.

Examples
--------
>>> import math
>>> import feederplan.sim as sim
>>> sim.PART_SIZE, round(math.degrees(sim.MATCH_TOL), 6)    # part size (m), match tolerance (deg)
(0.1, 3.0)
>>> from feederplan.geometry.part import make_part
>>> from feederplan.planning import solve
>>> from feederplan.mechanics.friction import Friction
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> plan = solve(rect, Friction(0.3), n_starts=1000)
>>> sim.simulate_plan(rect, plan, starts=4).success_fraction      # doctest: +SKIP
1.0

References
----------
.. [1] M. T. Mason, "Mechanics and planning of manipulator pushing operations", IJRR 5(3), 1986.
.. [2] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10, 1993.
.. [3] E. Todorov, T. Erez, Y. Tassa, "MuJoCo: a physics engine for model-based control", IROS 2012.
"""

from .jaws import JAW_FORCE, JAW_SPEED, MAX_JAW_PUSH, JawRig, SqueezeResult, make_jaw_rig, squeeze_once
from .movie import write_movie
from .push import PushResult, push_once
from .report import SimulationReport, simulate_plan
from .rig import (
    FENCE_SPEED,
    MATCH_TOL,
    MAX_PUSH,
    PART_MASS,
    PART_SIZE,
    TABLE_MU,
    TIMESTEP,
    Rig,
    SimulationUnavailable,
    _slab_inertia,  # noqa: F401  (private; tests check the inertia of a known plate)
    make_rig,
    require_mujoco,
)
from .runs import RIG_STEPS, PlanRun, StepRun, jaw_plan_period, run_plan

__all__ = [
    "SimulationUnavailable",
    "require_mujoco",
    "Rig",
    "make_rig",
    "PushResult",
    "push_once",
    "StepRun",
    "PlanRun",
    "run_plan",
    "SimulationReport",
    "simulate_plan",
    "write_movie",
    "JawRig",
    "make_jaw_rig",
    "SqueezeResult",
    "squeeze_once",
    "JAW_SPEED",
    "JAW_FORCE",
    "RIG_STEPS",
    "jaw_plan_period",
    "PART_SIZE",
    "PART_MASS",
    "FENCE_SPEED",
    "TIMESTEP",
    "TABLE_MU",
    "MATCH_TOL",
    "MAX_PUSH",
    "MAX_JAW_PUSH",
]
