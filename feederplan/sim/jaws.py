"""Parallel jaws in MuJoCo: the jaw rig, one squeeze, one push-grasp.

:class:`JawRig` puts the push rig's part (:mod:`feederplan.sim.rig`)
between two jaw boxes on slide joints; :func:`squeeze_once` closes them on
the part (a squeeze), or first pushes it with the bottom jaw like a fence
(a push-grasp), and reads the outcome into a :class:`SqueezeResult`. The
rules it is checked against are those of :mod:`feederplan.mechanics.squeeze`.
The stepping, contact test, settling tests and yaw unwrapping are the
simulation loop's (:mod:`feederplan.sim.loop`), shared with the push rig;
each call runs on its own copy of the rig's model, so a cached rig serves
concurrent calls.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10, 1993.
.. [2] E. Todorov, T. Erez, Y. Tassa, "MuJoCo: a physics engine for model-based control", IROS 2012.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from ..geometry.part import Part
from ..mechanics.vote import wrap
from .loop import Episode, PushSettling, SettleWindow, check_direction, check_friction, hull_heights, rig_for
from .rig import (
    FENCE_MASS,
    FENCE_SPEED,
    IMPOSE_EVERY,
    MIN_MU,
    PART_SIZE,
    RECORD_EVERY,
    SETTLE_ANGLE,
    SETTLE_DISTANCE,
    SOLIMP,
    TABLE_MU,
    BaseRig,
    _fmt,
    cached_rig,
    require_mujoco,
)

__all__ = [
    "JawRig",
    "make_jaw_rig",
    "SqueezeResult",
    "squeeze_once",
    "JAW_SPEED",
    "JAW_FORCE",
    "MAX_JAW_PUSH",
]


#: Jaw closing speed (m/s), the same slow speed as the fence.
JAW_SPEED = FENCE_SPEED
#: A closing jaw stops (holds its position) while the part pushes back on it
#: with more than this force (N), and closes again when the force drops: the
#: jaws close at constant speed until they hold the part. Far above the table
#: friction on the part (about 0.15 N), so the part turns wherever d can fall.
JAW_FORCE = 20.0
#: Mass of a jaw (kg): heavy, its motion is re-imposed like the fence's.
JAW_MASS = FENCE_MASS
#: Simulation steps between re-imposing the jaws' motion during a squeeze.
JAW_IMPOSE_EVERY = 2
#: Jaw/part friction during the squeeze (frictionless jaws, see feederplan.mechanics.squeeze).
SQUEEZE_MU = MIN_MU
#: Contact softness of the jaws (stiffer than the fence: they hold the part
#: with JAW_FORCE, and a soft contact would let them sink into it).
JAW_SOLREF = (0.002, 1.0)
#: Initial gap between each jaw and the part (m).
JAW_GAP = 2e-3
#: Where the top jaw waits during a push-grasp's push (m above the table's origin).
JAW_PARK = 1.5
#: A squeeze has settled when, with both jaws touching, the opening changed
#: less than SETTLE_OPENING (m) and the orientation less than SETTLE_ANGLE
#: over the last SETTLE_TIME seconds.
SETTLE_OPENING = 2e-5
SETTLE_TIME = 0.25
#: Longest squeeze (s of simulated time) before it counts as not settled.
MAX_SQUEEZE_TIME = 12.0
#: Longest push of a push-grasp (m of jaw travel).
MAX_JAW_PUSH = 0.5
#: The jaws' indices: the bottom jaw (it pushes in a push-grasp) and the top jaw.
JAWS = (0, 1)


class JawRig(BaseRig):
    """A compiled MuJoCo model of one part, a table and two parallel jaws.

    The world frame is the jaw frame: the jaws are boxes parallel to the x
    axis, the bottom jaw's working face starts on y = 0, and the part's yaw
    is its orientation phi. Each jaw is a body on a slide joint (bottom
    along +y, or along (cos delta, sin delta) while it pushes; top along
    -y) driven by a force-limited velocity servo: it closes at constant
    speed until the part resists with more than ``JAW_FORCE``, and then
    holds it. The part is the push rig's (:class:`~feederplan.sim.rig.Rig`): hull mesh against
    the jaws, support spheres on the table, true centre of mass and
    inertia, explicit pairs, elliptic cones, noslip iterations.

    Attributes
    ----------
    part, scale, support, hull, xml, model, hull_geom, part_qpos, part_dof, slide_joints, drives
        As in :class:`~feederplan.sim.rig.BaseRig`.
    jaw_half_length : float
        Half a jaw's length (m).
    jaw_geoms, pairs, slides : tuple of int
        Ids of the bottom and top jaws' geoms, their contact pairs with the
        hull and their slide joints.
    slide_qpos, slide_dof : tuple of int
        Addresses of the two slide joints in qpos and qvel.
    """

    model_name = "feederplan-jaws"
    slide_names = ("slide0", "slide1")
    #: The table reaches this far (m) past the jaws' ends (the top jaw waits at JAW_PARK).
    table_margin = 2.0

    def __init__(self, part: Part, *, support: str = "vertices", table_mu: float = TABLE_MU):
        self.jaw_half_length = MAX_JAW_PUSH + 2.0 * PART_SIZE
        super().__init__(part, support=support, table_mu=table_mu, half_length=self.jaw_half_length)
        self.jaw_geoms = tuple(self._id("geom", f"jaw{i}") for i in JAWS)
        self.pairs = tuple(self._id("pair", f"jaw{i}") for i in JAWS)
        self.slides = self.slide_joints
        self.slide_qpos = tuple(q for q, _ in self.drives)
        self.slide_dof = tuple(v for _, v in self.drives)

    def _rig_xml(self, half: float) -> tuple:
        solimp, jaw_ref = _fmt(SOLIMP), _fmt(JAW_SOLREF)
        jaw = f'<inertial pos="0 0 0.01" mass="{JAW_MASS}" diaginertia="1 1 1"/>'
        bodies = f"""    <body name="jaw0" pos="0 0 0">
      <joint name="slide0" type="slide" axis="0 1 0" damping="0"/>
      {jaw}
      <geom name="jaw0" type="box" size="{half} 0.02 0.01" pos="0 -0.02 0.01"
            contype="0" conaffinity="0" mass="0"/>
    </body>
    <body name="jaw1" pos="0 {JAW_PARK} 0">
      <joint name="slide1" type="slide" axis="0 -1 0" damping="0"/>
      {jaw}
      <geom name="jaw1" type="box" size="{half} 0.02 0.01" pos="0 0.02 0.01"
            contype="0" conaffinity="0" mass="0"/>
    </body>"""
        pairs = "\n".join(f"""    <pair name="jaw{i}" geom1="jaw{i}" geom2="hull" condim="3" friction="1 1 0 0 0"
          solref="{jaw_ref}" solimp="{solimp}"/>""" for i in JAWS)
        return bodies, pairs


def make_jaw_rig(part: Part, *, support: str = "vertices", table_mu: float = TABLE_MU) -> JawRig:
    """The (cached) MuJoCo jaw rig of ``part`` (see :class:`JawRig`).

    Raises
    ------
    SimulationUnavailable
        MuJoCo is not installed.
    """
    return cached_rig(JawRig, part, support=support, table_mu=float(table_mu))


@dataclass(frozen=True, eq=False)
class SqueezeResult:
    """The outcome of one simulated squeeze or push-grasp.

    Attributes
    ----------
    phi0 : float
        Initial orientation (radians).
    phi : float
        Final orientation between the jaws (radians, [0, 2*pi)).
    settled : bool
        Both jaws hold the part and neither the opening nor the orientation
        changes any more (within ``MAX_SQUEEZE_TIME``; for a push-grasp the
        push settled too).
    pushed : float
        Orientation after a push-grasp's push (radians; NaN for a squeeze).
    opening : float
        Final distance between the jaws' working faces (part units).
    push_first : bool
    delta, mu : float
        The pushing jaw's direction and friction (push-grasp only).
    turned : float
        Total signed rotation (radians).
    poses : ndarray, shape (n, 4)
        (time s, x, y, angle rad) of the centre of mass in the jaw frame
        (part units; the angle continuous).
    jaws : ndarray, shape (n, 2)
        y of the bottom and top jaws' working faces at the same times (part units).
    cpu_time : float
    """

    phi0: float
    phi: float
    settled: bool
    pushed: float
    opening: float
    push_first: bool
    delta: float
    mu: float
    turned: float
    poses: np.ndarray = field(repr=False)
    jaws: np.ndarray = field(repr=False)
    cpu_time: float = 0.0

    @property
    def rolled(self) -> bool:
        return not self.settled


def _jaw_y(rig: JawRig, ep: Episode) -> tuple:
    """y (m) of the bottom and top jaws' working faces in the episode ``ep``."""
    q = ep.data.qpos
    s0 = q[rig.slide_qpos[0]] * ep.model.jnt_axis[rig.slides[0]][1]
    s1 = JAW_PARK - q[rig.slide_qpos[1]]
    return float(s0), float(s1)


def squeeze_once(part: Part, phi0: float, *, push_first: bool = False, delta: float = 0.5 * math.pi,
                 mu: float = 0.0, rig: Optional[JawRig] = None, speed: float = JAW_SPEED,
                 squeeze_mu: float = SQUEEZE_MU, max_time: float = MAX_SQUEEZE_TIME,
                 record_every: float = RECORD_EVERY) -> SqueezeResult:
    """Squeeze ``part`` between two parallel jaws in MuJoCo, or push-grasp it.

    The part starts at rest at orientation ``phi0`` (the anticlockwise
    rotation of its body frame into the jaw frame). A **squeeze** starts
    with the part centred, ``JAW_GAP`` from each jaw, and closes both jaws
    at ``speed``. A **push-grasp** (``push_first``) first pushes the part
    with the bottom jaw along (cos delta, sin delta) at jaw friction ``mu``
    until its orientation settles on a flat side (as :func:`~feederplan.sim.push.push_once`
    does with a fence), then brings the top jaw down while the bottom jaw
    holds. Either way the squeeze ends when both jaws touch and hold the
    part still (:data:`SETTLE_OPENING`, :data:`SETTLE_ANGLE` over
    :data:`SETTLE_TIME`), or after ``max_time`` seconds.

    During the squeeze the jaws are frictionless (``squeeze_mu``, the
    model of :mod:`feederplan.mechanics.squeeze`); the jaws' velocity servos stall at
    :data:`JAW_FORCE`.

    Parameters
    ----------
    part : Part
    phi0 : float
        Initial orientation (radians).
    push_first : bool
        Push-grasp instead of squeeze.
    delta : float
        Direction of the pushing jaw's motion (radians, in (0, pi)); pi/2
        pushes along the jaw's normal.
    mu : float
        Friction of the pushing jaw during the push (>= 0).
    rig : JawRig, optional
        Default: the cached rig of ``part``.
    speed : float
        Jaw speed (m/s).
    squeeze_mu : float
        Jaw friction during the squeeze.
    max_time : float
        Longest squeeze (s).
    record_every : float
        Pose recording interval (s).

    Returns
    -------
    SqueezeResult

    Raises
    ------
    SimulationUnavailable
        MuJoCo is not installed.
    FeederplanError
        ``delta`` outside (0, pi), a negative ``mu``, or a rig of another part.
    """
    require_mujoco()
    check_direction(delta)
    check_friction("mu", mu)
    check_friction("squeeze_mu", squeeze_mu)
    cpu0 = time.process_time()
    rig = rig_for(part, rig, lambda: make_jaw_rig(part))
    y = hull_heights(rig.hull, phi0)
    # the top jaw: JAW_GAP above the part for a squeeze, parked during a push
    pos = [0.0, 0.0 if push_first else JAW_PARK - (2 * JAW_GAP + float(y.max()) - float(y.min()))]
    axis = (math.cos(delta), math.sin(delta), 0.0) if push_first else (0.0, 1.0, 0.0)
    every = max(1, int(round(record_every / (JAW_IMPOSE_EVERY * rig.model.opt.timestep))))
    ep = Episode(rig, phi0, JAW_GAP, pos, axes={rig.slides[0]: axis},
                 friction={rig.pairs[0]: mu if push_first else squeeze_mu, rig.pairs[1]: squeeze_mu},
                 every=every, columns=lambda: _jaw_y(rig, ep))

    def advance(vel, nstep):
        ep.tick()
        ep.move(pos, vel, nstep)
        for i in JAWS:
            pos[i] += vel[i] * nstep * ep.dt

    ep.rest(pos, record=True)
    pushed = math.nan
    ok = True
    if push_first:
        # the bottom jaw pushes like a fence until the orientation settles on a flat side
        settling = PushSettling(ep, rig.jaw_geoms[0], SETTLE_DISTANCE, SETTLE_ANGLE)
        ok = False
        while pos[0] < MAX_JAW_PUSH:
            advance((speed, 0.0), IMPOSE_EVERY)
            if settling.update(pos[0]):
                ok = True
                break
        pushed = float(wrap(ep.yaw))
        # the bottom jaw holds; the top jaw comes down to JAW_GAP above the part
        top = float(np.max(hull_heights(rig.hull, ep.yaw))) + ep.xy[1]
        pos[1] = JAW_PARK - (top + JAW_GAP)
        ep.impose(pos, (0.0, 0.0))
        ep.forward()
    # the squeeze: each closing jaw moves at constant speed while the part
    # pushes back with less than JAW_FORCE, and holds otherwise
    closing = (0.0 if push_first else speed, speed)
    t_sq = ep.time
    window = SettleWindow(SETTLE_TIME)
    settled = False
    while ep.time - t_sq < max_time:
        f = [ep.normal_force(g) for g in rig.jaw_geoms]
        held = max(f) >= JAW_FORCE
        advance((0.0, 0.0) if held else closing, JAW_IMPOSE_EVERY)
        if not (f[0] > 0 and f[1] > 0):
            window.clear()
            continue
        if window.start is None:
            window.open(ep.time)
        j0, j1 = _jaw_y(rig, ep)
        window.add(ep.time, j1 - j0, ep.yaw)
        if window.still(ep.time, (SETTLE_OPENING, SETTLE_ANGLE)):
            settled = True
            break
    ep.record()
    j0, j1 = _jaw_y(rig, ep)
    poses, jaws = ep.poses()
    inv = 1.0 / rig.scale
    return SqueezeResult(phi0=float(phi0), phi=float(wrap(ep.yaw)), settled=bool(settled and ok),
                         pushed=pushed, opening=float((j1 - j0) * inv), push_first=bool(push_first),
                         delta=float(delta), mu=float(mu), turned=float(ep.yaw - phi0),
                         poses=poses, jaws=jaws, cpu_time=time.process_time() - cpu0)
