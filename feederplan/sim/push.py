"""One simulated push: the fence of the MuJoCo push rig moves until the part settles.

:func:`push_once` pushes a part on the rig of :mod:`feederplan.sim.rig`
from one initial orientation in one push direction and reads the outcome
(first rotation sense, final orientation, whether it settled) into a
:class:`PushResult`; the contact helpers here are shared with the jaw rig
(:mod:`feederplan.sim.jaws`).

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

import bisect
import math
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from ..errors import FeederplanError
from ..geometry.part import Part
from ..mechanics.vote import TWO_PI, wrap
from .rig import (
    FENCE_SPEED,
    FLAT_ANGLE,
    GAP,
    IMPOSE_EVERY,
    MAX_PUSH,
    MIN_MU,
    RECORD_EVERY,
    REST_TIME,
    SENSE_ANGLE,
    SETTLE_ANGLE,
    SETTLE_DISTANCE,
    VERTICAL_MU,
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


def _yaw(q) -> float:
    w, x, y, z = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _angle_diff(a: float, b: float) -> float:
    """a - b reduced to (-pi, pi]."""
    d = (a - b) % TWO_PI
    return d - TWO_PI if d > math.pi else d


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
    mujoco = require_mujoco()
    if not 0.0 < delta < math.pi:
        raise FeederplanError(f"delta: expected a push direction in (0, 180) deg, "
                              f"got {math.degrees(delta):g} deg")
    if not (mu >= 0 and math.isfinite(mu)):
        raise FeederplanError(f"mu: expected a finite friction coefficient >= 0, got {mu!r}")
    cpu0 = time.process_time()
    if rig is None:
        rig = make_rig(part, max_push=max(max_push, MAX_PUSH))
    elif rig.part is not part:
        raise FeederplanError(f"rig: expected a rig built for part {part.name!r}, "
                              f"got one for {rig.part.name!r}")
    max_push = min(max_push, rig.max_push)
    m, d = rig.model, rig.data
    mujoco.mj_resetData(m, d)
    cd, sd = math.cos(delta), math.sin(delta)
    m.jnt_axis[rig.slide] = (cd, sd, 0.0)
    # Contact frame for a normal along +-y: first tangent vertical, second
    # along the fence (see _fence_friction); friction only along the fence.
    m.pair_friction[rig.fence_pair, :2] = _fence_friction(mu)
    c, s = math.cos(phi0), math.sin(phi0)
    ymin = float(np.min(rig.hull[:, 0] * s + rig.hull[:, 1] * c))
    qp = rig.part_qpos
    d.qpos[qp:qp + 3] = (0.0, GAP - ymin, 0.0)
    d.qpos[qp + 3:qp + 7] = (math.cos(0.5 * phi0), 0.0, 0.0, math.sin(0.5 * phi0))
    d.qpos[rig.slide_qpos] = 0.0
    d.qvel[:] = 0.0
    mujoco.mj_forward(m, d)
    dt = m.opt.timestep
    # let the part settle on the table
    n_rest = max(1, int(round(REST_TIME / dt)))
    for _ in range(0, n_rest, IMPOSE_EVERY):
        d.qpos[rig.slide_qpos] = 0.0
        d.qvel[rig.slide_dof] = 0.0
        mujoco.mj_step(m, d, nstep=IMPOSE_EVERY)
    t0 = d.time
    chunk = IMPOSE_EVERY * dt
    every = max(1, int(round(record_every / chunk)))
    inv = 1.0 / rig.scale
    yaw = float(phi0)           # continuous angle
    last = _yaw(d.qpos[qp + 3:qp + 7])
    yaw += _angle_diff(last, phi0)
    rec = []
    hist_s, hist_yaw = [], []
    sense = 0
    contact_at = None
    rolled = True
    pair = {rig.fence_geom, rig.hull_geom}
    x_start = float(d.qpos[qp])
    k = 0
    s_travel = 0.0
    while True:
        if k % every == 0:
            x, y = d.qpos[qp], d.qpos[qp + 1]
            rec.append((d.time - t0, x * inv, y * inv, yaw, s_travel * cd * inv, s_travel * sd * inv))
        if s_travel >= max_push or (max_slide is not None and
                                    abs(d.qpos[qp] - x_start - s_travel * cd) >= max_slide):
            break
        s_travel = speed * (d.time - t0)
        d.qpos[rig.slide_qpos] = s_travel
        d.qvel[rig.slide_dof] = speed
        mujoco.mj_step(m, d, nstep=IMPOSE_EVERY)
        k += 1
        s_travel = speed * (d.time - t0)
        now = _yaw(d.qpos[qp + 3:qp + 7])
        yaw += _angle_diff(now, last)
        last = now
        turned = yaw - phi0
        if sense == 0 and abs(turned) >= SENSE_ANGLE:
            sense = 1 if turned > 0 else -1
        if abs(turned) > TWO_PI + SENSE_ANGLE:
            break                                   # a full turn: it rolls
        if contact_at is None:
            if d.ncon and _touching(d, pair):
                contact_at = s_travel
            else:
                continue
        hist_s.append(s_travel)
        hist_yaw.append(yaw)
        if s_travel - contact_at >= settle_distance:
            lo = bisect.bisect_left(hist_s, s_travel - settle_distance)
            w = hist_yaw[lo:]
            if max(w) - min(w) < settle_angle and _flat_contact(rig.hull, yaw):
                rolled = False
                break
    x, y = d.qpos[qp], d.qpos[qp + 1]
    rec.append((d.time - t0, x * inv, y * inv, yaw, s_travel * cd * inv, s_travel * sd * inv))
    rec = np.array(rec)
    return PushResult(phi0=float(phi0), delta=float(delta), mu=float(mu), phi=float(wrap(yaw)),
                      sense=sense, rolled=rolled, turned=float(yaw - phi0), distance=float(s_travel * inv),
                      slide=float((d.qpos[qp] - x_start - s_travel * cd) * inv),
                      poses=rec[:, :4].copy(), fence=rec[:, 4:].copy(),
                      cpu_time=time.process_time() - cpu0)


def _fence_friction(mu: float):
    """Pair friction (first tangent, second tangent) for the fence contact.

    MuJoCo builds the frame of a contact whose normal n has |n_y| >= 0.5
    with the first tangent along z (vertical) and the second along n x z
    (horizontal, along the fence): friction acts along the fence only.
    """
    return (VERTICAL_MU, max(float(mu), MIN_MU))


def _flat_contact(hull: np.ndarray, phi: float, flat: float = FLAT_ANGLE) -> bool:
    """True when a hull side at the lowest vertex lies within ``flat`` of the fence."""
    c, s = math.cos(phi), math.sin(phi)
    y = hull[:, 0] * s + hull[:, 1] * c
    x = hull[:, 0] * c - hull[:, 1] * s
    i = int(np.argmin(y))
    for j in (i - 1, (i + 1) % len(hull)):
        if abs(math.atan2(y[j] - y[i], abs(x[j] - x[i]))) < flat:
            return True
    return False


def _touching(d, pair) -> bool:
    g = d.contact.geom[:d.ncon]
    return any({int(a), int(b)} == pair for a, b in g)
