"""Parallel jaws in MuJoCo: the jaw rig, one squeeze, one push-grasp.

:class:`JawRig` puts the push rig's part (:mod:`feederplan.sim.rig`)
between two jaw boxes on slide joints; :func:`squeeze_once` closes them on
the part (a squeeze), or first pushes it with the bottom jaw like a fence
(a push-grasp), and reads the outcome into a :class:`SqueezeResult`. The
rules it is checked against are those of :mod:`feederplan.mechanics.squeeze`.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10, 1993.
.. [2] E. Todorov, T. Erez, Y. Tassa, "MuJoCo: a physics engine for model-based control", IROS 2012.
"""

from __future__ import annotations

import bisect
import functools
import math
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from ..errors import FeederplanError
from ..geometry.part import Part
from ..mechanics.vote import wrap
from .push import _angle_diff, _fence_friction, _flat_contact, _yaw
from .rig import (
    FENCE_MASS,
    FENCE_SPEED,
    IMPOSE_EVERY,
    MIN_MU,
    PART_SIZE,
    RECORD_EVERY,
    REST_TIME,
    SETTLE_ANGLE,
    SETTLE_DISTANCE,
    SOLIMP,
    TABLE_MU,
    _fmt,
    _part_xml,
    _scene_xml,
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


class JawRig:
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
    part : Part
    scale : float
        Metres per part unit.
    model : mujoco.MjModel
    jaw_half_length : float
        Half a jaw's length (m).
    """

    def __init__(self, part: Part, *, support: str = "vertices", table_mu: float = TABLE_MU):
        mujoco = require_mujoco()
        self.part = part
        self.scale = PART_SIZE / part.size
        px = _part_xml(part, self.scale, support, table_mu)
        self.hull = px["hull"]
        half = MAX_JAW_PUSH + 2.0 * PART_SIZE
        self.jaw_half_length = half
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
          solref="{jaw_ref}" solimp="{solimp}"/>""" for i in (0, 1))
        xml = _scene_xml("feederplan-jaws", px, half + 2, bodies, pairs)
        self.xml = xml
        self.model = mujoco.MjModel.from_xml_string(xml)
        m = self.model
        self._mujoco = mujoco
        obj = mujoco.mjtObj
        self.jaw_geoms = tuple(mujoco.mj_name2id(m, obj.mjOBJ_GEOM, f"jaw{i}") for i in (0, 1))
        self.hull_geom = mujoco.mj_name2id(m, obj.mjOBJ_GEOM, "hull")
        self.slides = tuple(mujoco.mj_name2id(m, obj.mjOBJ_JOINT, f"slide{i}") for i in (0, 1))
        self.pairs = tuple(mujoco.mj_name2id(m, obj.mjOBJ_PAIR, f"jaw{i}") for i in (0, 1))
        self.slide_qpos = tuple(int(m.jnt_qposadr[j]) for j in self.slides)
        self.slide_dof = tuple(int(m.jnt_dofadr[j]) for j in self.slides)
        j = mujoco.mj_name2id(m, obj.mjOBJ_JOINT, "part")
        self.part_qpos = int(m.jnt_qposadr[j])
        self.part_dof = int(m.jnt_dofadr[j])
        self.data = mujoco.MjData(m)


@functools.lru_cache(maxsize=8)
def _cached_jaw_rig(part: Part, support: str, table_mu: float) -> JawRig:
    return JawRig(part, support=support, table_mu=table_mu)


def make_jaw_rig(part: Part, *, support: str = "vertices", table_mu: float = TABLE_MU) -> JawRig:
    """The (cached) MuJoCo jaw rig of ``part`` (see :class:`JawRig`).

    Raises
    ------
    SimulationUnavailable
        MuJoCo is not installed.
    """
    return _cached_jaw_rig(part, support, float(table_mu))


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


def _jaw_y(rig: JawRig, d) -> tuple:
    """y (m) of the bottom and top jaws' working faces."""
    s0 = d.qpos[rig.slide_qpos[0]] * rig.model.jnt_axis[rig.slides[0]][1]
    s1 = JAW_PARK - d.qpos[rig.slide_qpos[1]]
    return float(s0), float(s1)


def _touches(d, rig: JawRig, jaw: int) -> bool:
    pair = {rig.jaw_geoms[jaw], rig.hull_geom}
    g = d.contact.geom[:d.ncon]
    return any({int(a), int(b)} == pair for a, b in g)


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
    mujoco = require_mujoco()
    if not 0.0 < delta < math.pi:
        raise FeederplanError(f"delta: expected a push direction in (0, 180) deg, "
                              f"got {math.degrees(delta):g} deg")
    for name, v in (("mu", mu), ("squeeze_mu", squeeze_mu)):
        if not (v >= 0 and math.isfinite(v)):
            raise FeederplanError(f"{name}: expected a finite friction coefficient >= 0, got {v!r}")
    cpu0 = time.process_time()
    if rig is None:
        rig = make_jaw_rig(part)
    elif rig.part is not part:
        raise FeederplanError(f"rig: expected a rig built for part {part.name!r}, "
                              f"got one for {rig.part.name!r}")
    m, d = rig.model, rig.data
    mujoco.mj_resetData(m, d)
    qp = rig.part_qpos
    c, s = math.cos(phi0), math.sin(phi0)
    y = rig.hull[:, 0] * s + rig.hull[:, 1] * c
    ymin, ymax = float(y.min()), float(y.max())
    (q0, q1), (v0, v1) = rig.slide_qpos, rig.slide_dof
    d.qpos[qp:qp + 3] = (0.0, JAW_GAP - ymin, 0.0)
    d.qpos[qp + 3:qp + 7] = (math.cos(0.5 * phi0), 0.0, 0.0, math.sin(0.5 * phi0))
    m.jnt_axis[rig.slides[0]] = (math.cos(delta), math.sin(delta), 0.0) if push_first else (0.0, 1.0, 0.0)
    m.pair_friction[rig.pairs[0], :2] = _fence_friction(mu if push_first else squeeze_mu)
    m.pair_friction[rig.pairs[1], :2] = _fence_friction(squeeze_mu)
    # the top jaw: JAW_GAP above the part for a squeeze, parked during a push
    pos = [0.0, 0.0 if push_first else JAW_PARK - (2 * JAW_GAP + ymax - ymin)]
    d.qvel[:] = 0.0
    dt = m.opt.timestep
    inv = 1.0 / rig.scale
    every = max(1, int(round(record_every / (JAW_IMPOSE_EVERY * dt))))
    yaw = float(phi0)
    rec = []
    state = {"last": _yaw(d.qpos[qp + 3:qp + 7]), "k": 0}

    def impose(vel):
        for q, v, x, u in ((q0, v0, pos[0], vel[0]), (q1, v1, pos[1], vel[1])):
            d.qpos[q] = x
            d.qvel[v] = u

    def advance(vel, nstep):
        nonlocal yaw
        if state["k"] % every == 0:
            j0, j1 = _jaw_y(rig, d)
            rec.append((d.time, d.qpos[qp] * inv, d.qpos[qp + 1] * inv, yaw, j0 * inv, j1 * inv))
        state["k"] += 1
        impose(vel)
        mujoco.mj_step(m, d, nstep=nstep)
        for i in (0, 1):
            pos[i] += vel[i] * nstep * dt
        now = _yaw(d.qpos[qp + 3:qp + 7])
        yaw += _angle_diff(now, state["last"])
        state["last"] = now

    impose((0.0, 0.0))
    mujoco.mj_forward(m, d)
    for _ in range(0, max(1, int(round(REST_TIME / dt))), IMPOSE_EVERY):     # rest on the table
        advance((0.0, 0.0), IMPOSE_EVERY)
    pushed = math.nan
    ok = True
    if push_first:
        # the bottom jaw pushes like a fence until the orientation settles on a flat side
        hist_s, hist_yaw = [], []
        contact_at = None
        ok = False
        while pos[0] < MAX_JAW_PUSH:
            advance((speed, 0.0), IMPOSE_EVERY)
            if contact_at is None:
                if d.ncon and _touches(d, rig, 0):
                    contact_at = pos[0]
                continue
            hist_s.append(pos[0])
            hist_yaw.append(yaw)
            if pos[0] - contact_at >= SETTLE_DISTANCE:
                lo = bisect.bisect_left(hist_s, pos[0] - SETTLE_DISTANCE)
                w = hist_yaw[lo:]
                if max(w) - min(w) < SETTLE_ANGLE and _flat_contact(rig.hull, yaw):
                    ok = True
                    break
        pushed = float(wrap(yaw))
        # the bottom jaw holds; the top jaw comes down to JAW_GAP above the part
        c, s = math.cos(yaw), math.sin(yaw)
        top = float(np.max(rig.hull[:, 0] * s + rig.hull[:, 1] * c)) + d.qpos[qp + 1]
        pos[1] = JAW_PARK - (top + JAW_GAP)
        impose((0.0, 0.0))
        mujoco.mj_forward(m, d)
    # the squeeze: each closing jaw moves at constant speed while the part
    # pushes back with less than JAW_FORCE, and holds otherwise
    closing = (0.0 if push_first else speed, speed)
    t_sq = d.time
    hist_t, hist_open, hist_yaw = [], [], []
    settled = False
    force = np.zeros(6)
    while d.time - t_sq < max_time:
        f = [0.0, 0.0]
        for i in range(d.ncon):
            g = {int(d.contact.geom[i][0]), int(d.contact.geom[i][1])}
            for j in (0, 1):
                if g == {rig.jaw_geoms[j], rig.hull_geom}:
                    mujoco.mj_contactForce(m, d, i, force)
                    f[j] += float(force[0])
        held = max(f) >= JAW_FORCE
        advance((0.0, 0.0) if held else closing, JAW_IMPOSE_EVERY)
        if not (f[0] > 0 and f[1] > 0):
            hist_t, hist_open, hist_yaw = [], [], []
            continue
        hist_t.append(d.time)
        j0, j1 = _jaw_y(rig, d)
        hist_open.append(j1 - j0)
        hist_yaw.append(yaw)
        if d.time - hist_t[0] >= SETTLE_TIME:
            lo = bisect.bisect_left(hist_t, d.time - SETTLE_TIME)
            wo, wy = hist_open[lo:], hist_yaw[lo:]
            if max(wo) - min(wo) < SETTLE_OPENING and max(wy) - min(wy) < SETTLE_ANGLE:
                settled = True
                break
    j0, j1 = _jaw_y(rig, d)
    rec.append((d.time, d.qpos[qp] * inv, d.qpos[qp + 1] * inv, yaw, j0 * inv, j1 * inv))
    rec = np.array(rec)
    rec[:, 0] -= rec[0, 0]
    return SqueezeResult(phi0=float(phi0), phi=float(wrap(yaw)), settled=bool(settled and ok),
                         pushed=pushed, opening=float((j1 - j0) * inv), push_first=bool(push_first),
                         delta=float(delta), mu=float(mu), turned=float(yaw - phi0),
                         poses=rec[:, :4].copy(), jaws=rec[:, 4:].copy(),
                         cpu_time=time.process_time() - cpu0)
