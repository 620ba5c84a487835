"""The simulation loop both MuJoCo rigs share: one call's state, stepping, contacts and settling.

:func:`~feederplan.sim.push.push_once` (the fence rig) and
:func:`~feederplan.sim.jaws.squeeze_once` (the jaw rig) are thin users of
this module. What they share lives here once:

* the argument checks (:func:`check_direction`, :func:`check_friction`,
  :func:`rig_for`);
* :class:`Episode`, the state of one call: a per-call copy of the rig's
  compiled model carrying that call's slide directions and face frictions,
  a fresh ``MjData``, the part's starting pose, the rest on the table, the
  imposed motion of the rig's slides, stepping, the unwrapped (continuous)
  yaw, the contact test and contact forces against the hull, and the
  recorded poses;
* :class:`SettleWindow`, the settling test over the last stretch of fence
  travel or time, and :class:`PushSettling`, the settling test of a push
  (a face touches the hull, the orientation stops changing, a flat side
  lies against the face).

A rig (:class:`~feederplan.sim.rig.BaseRig`) is never changed by a call:
every per-call parameter goes into the :class:`Episode`, so one cached rig
can serve calls from several threads at once.

Examples
--------
>>> import math
>>> round(angle_diff(0.1, 2 * math.pi - 0.1), 12)        # across the wrap
0.2
>>> w = SettleWindow(1.0)
>>> w.open(0.0); w.add(0.0, 5.0); w.add(1.0, 5.001)
>>> w.still(1.0, (0.01,)), w.still(1.0, (0.0001,))
(True, False)
"""

from __future__ import annotations

import bisect
import copy
import math
from typing import Callable, Mapping, Optional, Sequence

import numpy as np

from ..errors import FeederplanError
from ..geometry.part import Part
from ..mechanics.vote import TWO_PI
from .rig import FLAT_ANGLE, IMPOSE_EVERY, MIN_MU, REST_TIME, VERTICAL_MU

__all__ = [
    "check_direction",
    "check_friction",
    "rig_for",
    "quat_yaw",
    "angle_diff",
    "hull_heights",
    "face_friction",
    "flat_contact",
    "Episode",
    "SettleWindow",
    "PushSettling",
]

#: Length of a contact-force vector from ``mj_contactForce`` (normal, two tangents, three torques).
CONTACT_FORCE_SIZE = 6


# ---------------------------------------------------------------------------
# Argument checks
# ---------------------------------------------------------------------------

def check_direction(delta: float) -> None:
    """Raise unless ``delta`` is a push direction in (0, pi) (radians)."""
    if not 0.0 < delta < math.pi:
        raise FeederplanError(f"delta: expected a push direction in (0, 180) deg, "
                              f"got {math.degrees(delta):g} deg")


def check_friction(name: str, value: float) -> None:
    """Raise unless ``value`` (the argument ``name``) is a finite friction coefficient >= 0."""
    if not (value >= 0 and math.isfinite(value)):
        raise FeederplanError(f"{name}: expected a finite friction coefficient >= 0, got {value!r}")


def rig_for(part: Part, rig, default: Callable[[], object]):
    """The rig a call runs on: ``rig`` if it was built for ``part``, else ``default()``.

    Parameters
    ----------
    part : Part
    rig : BaseRig or None
        The caller's rig; None for the default.
    default : callable
        Returns the cached rig of ``part`` (called only when ``rig`` is None).

    Raises
    ------
    FeederplanError
        ``rig`` was built for another part.
    """
    if rig is None:
        return default()
    if rig.part is not part:
        raise FeederplanError(f"rig: expected a rig built for part {part.name!r}, "
                              f"got one for {rig.part.name!r}")
    return rig


# ---------------------------------------------------------------------------
# Angles and the hull
# ---------------------------------------------------------------------------

def quat_yaw(q) -> float:
    """Rotation about z (radians, (-pi, pi]) of the unit quaternion ``q`` = (w, x, y, z)."""
    w, x, y, z = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def angle_diff(a: float, b: float) -> float:
    """a - b reduced to (-pi, pi]."""
    d = (a - b) % TWO_PI
    return d - TWO_PI if d > math.pi else d


def hull_heights(hull: np.ndarray, phi: float) -> np.ndarray:
    """y (m, relative to the centre of mass) of each hull vertex when the part's yaw is ``phi``."""
    c, s = math.cos(phi), math.sin(phi)
    return hull[:, 0] * s + hull[:, 1] * c


def face_friction(mu: float):
    """Pair friction (first tangent, second tangent) of a face (fence or jaw) against the hull.

    MuJoCo builds the frame of a contact whose normal n has |n_y| >= 0.5
    with the first tangent along z (vertical) and the second along n x z
    (horizontal, along the face): friction acts along the face only.
    """
    return (VERTICAL_MU, max(float(mu), MIN_MU))


def flat_contact(hull: np.ndarray, phi: float, flat: float = FLAT_ANGLE) -> bool:
    """True when a hull side at the lowest vertex lies within ``flat`` (radians) of the face."""
    y = hull_heights(hull, phi)
    x = hull[:, 0] * math.cos(phi) - hull[:, 1] * math.sin(phi)
    i = int(np.argmin(y))
    for j in (i - 1, (i + 1) % len(hull)):
        if abs(math.atan2(y[j] - y[i], abs(x[j] - x[i]))) < flat:
            return True
    return False


# ---------------------------------------------------------------------------
# One call
# ---------------------------------------------------------------------------

class Episode:
    """The state of one call on a rig; the rig itself is only read.

    The episode copies the rig's compiled model, writes this call's slide
    axes and face frictions into the copy, makes a fresh ``MjData``, puts
    the part at rest on the table at orientation ``phi0`` with its lowest
    point ``gap`` above y = 0, and holds the rig's slides at ``hold``.

    Parameters
    ----------
    rig : BaseRig
    phi0 : float
        Initial orientation (radians): the part's yaw.
    gap : float
        Height of the part's lowest point above the line y = 0 (m).
    hold : sequence of float
        Starting position of each of the rig's slides (m, along its axis).
    axes : mapping, optional
        Slide joint id -> (x, y, z) axis for this call.
    friction : mapping, optional
        Contact pair id -> friction coefficient of that face for this call
        (see :func:`face_friction`).
    every : int
        A pose is recorded every this many calls of :meth:`tick`.
    columns : callable, optional
        Returns the two rig-specific values (m) recorded with each pose
        (the fence's displacement, the jaws' faces); default none.

    Attributes
    ----------
    model : mujoco.MjModel
        This call's copy of the rig's model.
    data : mujoco.MjData
    yaw : float
        The part's orientation, continuous (not wrapped).
    t0 : float
        Time origin of the recorded poses (s).
    """

    def __init__(self, rig, phi0: float, gap: float, hold: Sequence[float], *,
                 axes: Optional[Mapping[int, tuple]] = None,
                 friction: Optional[Mapping[int, float]] = None, every: int = 1,
                 columns: Optional[Callable[[], tuple]] = None):
        mujoco = rig._mujoco
        self._mujoco = mujoco
        self.rig = rig
        m = self.model = copy.copy(rig.model)
        for joint, axis in (axes or {}).items():
            m.jnt_axis[joint] = axis
        for pair, mu in (friction or {}).items():
            m.pair_friction[pair, :2] = face_friction(mu)
        d = self.data = mujoco.MjData(m)
        qp = rig.part_qpos
        ymin = float(np.min(hull_heights(rig.hull, phi0)))
        d.qpos[qp:qp + 3] = (0.0, gap - ymin, 0.0)
        d.qpos[qp + 3:qp + 7] = (math.cos(0.5 * phi0), 0.0, 0.0, math.sin(0.5 * phi0))
        self.dt = m.opt.timestep
        self.yaw = float(phi0)
        self._last = quat_yaw(d.qpos[qp + 3:qp + 7])
        self.every = max(1, int(every))
        self.columns = columns or (lambda: ())
        self.k = 0
        self.t0 = 0.0
        self.rows = []
        d.qvel[:] = 0.0
        self.impose(hold, [0.0] * len(hold))
        mujoco.mj_forward(m, d)

    # --- motion -------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time (s)."""
        return self.data.time

    @property
    def xy(self) -> tuple:
        """Position (m) of the part's centre of mass."""
        qp = self.rig.part_qpos
        return float(self.data.qpos[qp]), float(self.data.qpos[qp + 1])

    def impose(self, positions: Sequence[float], velocities: Sequence[float]) -> None:
        """Set the position (m) and velocity (m/s) of each of the rig's slides."""
        d = self.data
        for (q, v), x, u in zip(self.rig.drives, positions, velocities):
            d.qpos[q] = x
            d.qvel[v] = u

    def forward(self) -> None:
        """Recompute the derived quantities after a change of the state (``mj_forward``)."""
        self._mujoco.mj_forward(self.model, self.data)

    def step(self, nstep: int) -> None:
        """Advance ``nstep`` timesteps and follow the part's yaw across the wrap."""
        d = self.data
        self._mujoco.mj_step(self.model, d, nstep=nstep)
        self.k += 1
        qp = self.rig.part_qpos
        now = quat_yaw(d.qpos[qp + 3:qp + 7])
        self.yaw += angle_diff(now, self._last)
        self._last = now

    def move(self, positions: Sequence[float], velocities: Sequence[float], nstep: int) -> None:
        """Impose the slides' motion, then advance ``nstep`` timesteps."""
        self.impose(positions, velocities)
        self.step(nstep)

    def rest(self, hold: Sequence[float], *, record: bool) -> None:
        """Let the part settle on the table for ``REST_TIME`` with the slides held at ``hold``.

        With ``record`` the rest is part of the recording; without it the
        recording (its time origin and pose counter) starts after the rest.
        """
        still = [0.0] * len(hold)
        for _ in range(0, max(1, int(round(REST_TIME / self.dt))), IMPOSE_EVERY):
            if record:
                self.tick()
            self.move(hold, still, IMPOSE_EVERY)
        if not record:
            self.t0 = self.data.time
            self.k = 0

    # --- contacts -----------------------------------------------------------
    def _contacts(self, geom: int):
        """Indices of the contacts between ``geom`` and the part's hull."""
        d = self.data
        pair = {geom, self.rig.hull_geom}
        return [i for i, (a, b) in enumerate(d.contact.geom[:d.ncon]) if {int(a), int(b)} == pair]

    def touching(self, geom: int) -> bool:
        """True when ``geom`` (a fence or jaw) touches the part's hull."""
        return bool(self.data.ncon) and bool(self._contacts(geom))

    def normal_force(self, geom: int) -> float:
        """Total normal force (N) between ``geom`` and the part's hull."""
        force = np.zeros(CONTACT_FORCE_SIZE)
        total = 0.0
        for i in self._contacts(geom):
            self._mujoco.mj_contactForce(self.model, self.data, i, force)
            total += float(force[0])
        return total

    # --- the record ---------------------------------------------------------
    def tick(self) -> None:
        """Record the pose when it is due (every ``every`` steps)."""
        if self.k % self.every == 0:
            self.record()

    def record(self) -> None:
        """Record (time, x, y, yaw, the two rig columns) now; lengths in part units."""
        inv = 1.0 / self.rig.scale
        x, y = self.xy
        self.rows.append((self.data.time - self.t0, x * inv, y * inv, self.yaw,
                          *(v * inv for v in self.columns())))

    def poses(self):
        """The record so far: (poses (n, 4) of time, x, y, yaw; the rig's columns (n, 2))."""
        rec = np.array(self.rows)
        return rec[:, :4].copy(), rec[:, 4:].copy()


# ---------------------------------------------------------------------------
# Settling
# ---------------------------------------------------------------------------

class SettleWindow:
    """Values over the last ``span`` of a progress variable (fence travel or time).

    The window opens at a progress value (:meth:`open`, e.g. the first
    contact); once ``span`` has passed since, it is still when each value
    changed less than its tolerance over the last ``span``.
    """

    def __init__(self, span: float):
        self.span = float(span)
        self.clear()

    def clear(self) -> None:
        """Forget everything: the window is closed."""
        self.start = None
        self._s = []
        self._values = []

    def open(self, s: float) -> None:
        """Open the window at progress ``s``."""
        self.start = s

    def add(self, s: float, *values: float) -> None:
        """Add the values at progress ``s`` (increasing)."""
        self._s.append(s)
        self._values.append(values)

    def still(self, s: float, tolerances: Sequence[float]) -> bool:
        """True when ``span`` has passed since the window opened and each value
        changed less than its tolerance over the last ``span`` before ``s``."""
        if self.start is None or s - self.start < self.span:
            return False
        lo = bisect.bisect_left(self._s, s - self.span)
        window = self._values[lo:]
        for i, tol in enumerate(tolerances):
            w = [v[i] for v in window]
            if not max(w) - min(w) < tol:
                return False
        return True


class PushSettling:
    """The settling test of a push by a face (a fence, or the bottom jaw).

    After the face first touches the hull, the push has settled when the
    orientation changed less than ``angle`` over the last ``span`` of the
    face's travel and a flat side of the hull lies against the face
    (:func:`flat_contact`).

    Parameters
    ----------
    episode : Episode
    geom : int
        The face's geom id.
    span, angle : float
        The settling test (m of travel, radians).
    """

    def __init__(self, episode: Episode, geom: int, span: float, angle: float):
        self.episode = episode
        self.geom = geom
        self.angle = float(angle)
        self.window = SettleWindow(span)

    @property
    def contact(self) -> bool:
        """True once the face has touched the hull."""
        return self.window.start is not None

    def update(self, travel: float) -> bool:
        """Take the state after a step at ``travel`` (m); True when the push has settled."""
        ep = self.episode
        if not self.contact:
            if not ep.touching(self.geom):
                return False
            self.window.open(travel)
        self.window.add(travel, ep.yaw)
        return self.window.still(travel, (self.angle,)) and flat_contact(ep.rig.hull, ep.yaw)
