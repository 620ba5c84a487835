"""One simulated push: the fence of the MuJoCo push rig moves until the part settles.

:func:`push_once` pushes a part on the rig of :mod:`feederplan.sim.rig`
from one initial orientation in one push direction and reads the outcome
(first rotation sense, final orientation, whether it settled) into a
:class:`PushResult`. The stepping, the contact test, the settling test and
the yaw unwrapping are the simulation loop's (:mod:`feederplan.sim.loop`),
shared with the jaw rig (:mod:`feederplan.sim.jaws`); each push runs on its
own copy of the rig's model, so a cached rig serves concurrent pushes.

What it measured (see docs/simulation.md for the earlier harness): single
pushes agree with the voting rule's first rotation sense and final
orientation away from boundaries; thresholds come out within about 0.5
degree of theory (a push within half a degree of a voting boundary can go
either way), and a resting edge sits tilted by up to half a degree. Curved
outlines can turn slowly; a conveyor fence must be long enough for the part
to finish.

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> r = push_once(rect, np.radians(62.0), np.radians(90), 0.0)    # doctest: +SKIP
>>> round(float(np.degrees(r.phi))) % 180, r.sense, r.rolled     # doctest: +SKIP
(0, -1, False)

References
----------
.. [1] M. T. Mason, "Mechanics and planning of manipulator pushing operations", IJRR 5(3), 1986.
.. [2] E. Todorov, T. Erez, Y. Tassa, "MuJoCo: a physics engine for model-based control", IROS 2012.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from ..geometry.part import Part
from ..mechanics.vote import TWO_PI, wrap
from .loop import Episode, PushSettling, check_direction, check_friction, rig_for
from .rig import (
    FENCE_SPEED,
    GAP,
    IMPOSE_EVERY,
    MAX_PUSH,
    RECORD_EVERY,
    SENSE_ANGLE,
    SETTLE_ANGLE,
    SETTLE_DISTANCE,
    Rig,
    make_rig,
    require_mujoco,
)

__all__ = ["PushResult", "push_once"]


@dataclass(frozen=True, eq=False)
class PushResult:
    """The outcome of one simulated push.

    Attributes
    ----------
    phi0, delta, mu : float
        Initial orientation and push direction (radians), fence friction.
    phi : float
        Final orientation relative to the fence (radians, [0, 2*pi)).
    sense : int
        The rotation sense seen first: +1 anticlockwise (phi increases),
        -1 clockwise, 0 the part turned less than ``SENSE_ANGLE``.
    rolled : bool
        True when the orientation did not settle within the longest push
        or slide (or the part turned through a full turn): the push has no
        stable orientation, or it needs more travel than allowed.
    turned : float
        Total signed rotation (radians).
    distance : float
        Fence travel (part units).
    slide : float
        How far the part slid along the fence (part units, signed along +x).
    poses : ndarray, shape (n, 4)
        Recorded (time s, x, y, angle rad) of the centre of mass in the
        fence frame at the start of the push, x and y in the part's units;
        the angle is continuous (not wrapped).
    fence : ndarray, shape (n, 2)
        Displacement of the fence at the same times (part units).
    cpu_time : float
        CPU seconds the push took.
    """

    phi0: float
    delta: float
    mu: float
    phi: float
    sense: int
    rolled: bool
    turned: float
    distance: float
    slide: float
    poses: np.ndarray = field(repr=False)
    fence: np.ndarray = field(repr=False)
    cpu_time: float = 0.0

    @property
    def settled(self) -> bool:
        return not self.rolled


def push_once(part: Part, phi0: float, delta: float, mu: float, *, rig: Optional[Rig] = None,
              speed: float = FENCE_SPEED, max_push: float = MAX_PUSH,
              max_slide: Optional[float] = None, settle_angle: float = SETTLE_ANGLE,
              settle_distance: float = SETTLE_DISTANCE,
              record_every: float = RECORD_EVERY) -> PushResult:
    """Push ``part`` with a fence in MuJoCo until its orientation settles.

    The part starts at rest on the table at orientation ``phi0`` (the
    anticlockwise rotation of its body frame into the fence frame), its
    lowest point ``GAP`` above the fence. The fence moves at ``speed`` in
    direction ``delta`` (anticlockwise from the fence line) until, after
    contact, the orientation changed less than ``settle_angle`` over
    ``settle_distance`` of fence travel (with a flat side of the hull
    against the fence), the part turned through a full turn, the fence
    travelled ``max_push``, or the part slid ``max_slide`` along it.

    Parameters
    ----------
    part : Part
    phi0 : float
        Initial orientation (radians).
    delta : float
        Push direction (radians, in (0, pi)).
    mu : float
        Fence/part friction coefficient (>= 0).
    rig : Rig, optional
        A rig from :func:`~feederplan.sim.rig.make_rig` (default: the cached rig of ``part``).
    speed : float
        Fence speed (m/s).
    max_push : float
        Longest fence travel (m); at most the rig's ``max_push``.
    max_slide : float, optional
        Longest slide of the part along the fence (m), e.g. a conveyor
        fence's length; default no limit.
    settle_angle, settle_distance : float
        The settling test (radians, m).
    record_every : float
        Pose recording interval (s).

    Returns
    -------
    PushResult

    Raises
    ------
    SimulationUnavailable
        MuJoCo is not installed.
    FeederplanError
        ``delta`` outside (0, pi) or a negative ``mu``.
    """
    require_mujoco()
    check_direction(delta)
    check_friction("mu", mu)
    cpu0 = time.process_time()
    rig = rig_for(part, rig, lambda: make_rig(part, max_push=max(max_push, MAX_PUSH)))
    max_push = min(max_push, rig.max_push)
    cd, sd = math.cos(delta), math.sin(delta)
    s_travel = 0.0

    def fence():
        return s_travel * cd, s_travel * sd

    every = max(1, int(round(record_every / (IMPOSE_EVERY * rig.model.opt.timestep))))
    ep = _start_push(rig, phi0, delta, mu, every=every, columns=fence)
    ep.rest((0.0,), record=False)
    settling = PushSettling(ep, rig.fence_geom, settle_distance, settle_angle)
    sense = 0
    rolled = True
    x_start = ep.xy[0]
    while True:
        ep.tick()
        if s_travel >= max_push or (max_slide is not None and
                                    abs(ep.xy[0] - x_start - s_travel * cd) >= max_slide):
            break
        s_travel = speed * (ep.time - ep.t0)
        ep.move((s_travel,), (speed,), IMPOSE_EVERY)
        s_travel = speed * (ep.time - ep.t0)
        turned = ep.yaw - phi0
        if sense == 0 and abs(turned) >= SENSE_ANGLE:
            sense = 1 if turned > 0 else -1
        if abs(turned) > TWO_PI + SENSE_ANGLE:
            break                                   # a full turn: it rolls
        if settling.update(s_travel):
            rolled = False
            break
    ep.record()
    poses, fence_path = ep.poses()
    inv = 1.0 / rig.scale
    return PushResult(phi0=float(phi0), delta=float(delta), mu=float(mu), phi=float(wrap(ep.yaw)),
                      sense=sense, rolled=rolled, turned=float(ep.yaw - phi0), distance=float(s_travel * inv),
                      slide=float((ep.xy[0] - x_start - s_travel * cd) * inv),
                      poses=poses, fence=fence_path, cpu_time=time.process_time() - cpu0)


def _start_push(rig: Rig, phi0: float, delta: float, mu: float, **options) -> Episode:
    """A push's episode on ``rig``: the part at rest at ``phi0``, ``GAP`` above the fence,
    which slides along (cos delta, sin delta) with friction ``mu`` along its face.

    ``options`` go to :class:`~feederplan.sim.loop.Episode` (``every``, ``columns``).
    """
    return Episode(rig, phi0, GAP, (0.0,), axes={rig.slide: (math.cos(delta), math.sin(delta), 0.0)},
                   friction={rig.fence_pair: mu}, **options)
