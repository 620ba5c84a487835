"""Checking plans on a rigid body with friction: a MuJoCo push rig.

The quasi-static rules (Mason's voting rule, the push functions, the
conveyor-fence model of MECHANICS.md) are exact on paper. This module asks
whether a plan also works on a rigid body with friction: it pushes an
extruded copy of the part's convex hull across a table with a moving fence
in the MuJoCo physics engine, one push at a time, and chains the pushes of a
plan.

The set-up follows SIMULATION.md (the one that agreed with the rules on
threshold sweeps):

* the world frame is the fence frame of MECHANICS.md at the start of a
  push: the fence's working face is the line y = 0, the part lies above it,
  and the part's yaw is its orientation phi;
* the part is a free body, its hull extruded a few millimetres and scaled to
  about 0.1 m across (:attr:`Rig.scale` metres per part unit), mass about
  0.05 kg with its true centre of mass and inertia; it touches the fence
  with the hull mesh and the table with small spheres at the hull's
  vertices (or a grid);
* the fence is a heavy box on a slide joint along (cos delta, sin delta)
  whose position and velocity are re-imposed every few steps (not a mocap
  body: that hides the fence's tangential velocity from the contact);
* explicit contact pairs, elliptic cones, condim 3, noslip iterations,
  a 1 ms timestep, soft contacts, and fence friction in the horizontal
  plane only.

MuJoCo is an optional dependency (``pip install 'feederplan[sim]'``); it is
imported inside the functions that need it.

What it measured (see SIMULATION.md for the earlier harness): single pushes
agree with the voting rule's first rotation sense and final orientation
away from boundaries; thresholds come out within about 0.5 degree of theory
(a push within half a degree of a voting boundary can go either way), and a
resting edge sits tilted by up to half a degree. Curved outlines can turn
slowly; a conveyor fence must be long enough for the part to finish.

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> r = push_once(rect, np.radians(62.0), np.radians(90), 0.0)    # doctest: +SKIP
>>> round(float(np.degrees(r.phi))) % 180, r.sense, r.rolled     # doctest: +SKIP
(0, -1, False)
>>> from feederplan.planning.plan import solve
>>> from feederplan.mechanics.friction import Friction
>>> plan = solve(rect, Friction(0.3), n_starts=1000)
>>> simulate_plan(rect, plan, starts=4).success_fraction          # doctest: +SKIP
1.0

References
----------
.. [1] M. T. Mason, "Mechanics and planning of manipulator pushing operations", IJRR 5(3), 1986.
.. [2] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10, 1993.
.. [3] E. Todorov, T. Erez, Y. Tassa, "MuJoCo: a physics engine for model-based control", IROS 2012.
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
from ..mechanics.vote import TWO_PI, wrap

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
    "JAW_MODELS",
    "jaw_plan_period",
    "PART_SIZE",
    "PART_MASS",
    "FENCE_SPEED",
    "TIMESTEP",
    "TABLE_MU",
    "MATCH_TOL",
]

# --- the rig (SI units: metres, kilograms, seconds) -------------------------
#: The part is scaled so that its largest bounding-box side is this long (m).
PART_SIZE = 0.1
#: Mass of the part (kg).
PART_MASS = 0.05
#: Height of the extruded hull (m).
THICKNESS = 0.004
#: Radius of the support spheres that touch the table (m).
SUPPORT_RADIUS = 0.001
#: Table/part friction (the rules do not depend on it).
TABLE_MU = 0.3
#: Fence/part friction across the fence's horizontal plane: negligible.
VERTICAL_MU = 1e-4
#: Smallest friction coefficient MuJoCo accepts (its mjMINMU).
MIN_MU = 1e-5
#: Fence speed (m/s) and mass (kg).
FENCE_SPEED = 0.02
FENCE_MASS = 100.0
#: Simulation timestep (s) and how many steps between re-imposing the fence's motion.
TIMESTEP = 1e-3
IMPOSE_EVERY = 10
#: Contact softness: MuJoCo solref (time constant s, damping ratio) and solimp.
SOLREF = (0.02, 1.0)
SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
#: Noslip iterations (without them a sticking contact creeps).
NOSLIP_ITERATIONS = 20
#: Initial gap between the part's lowest point and the fence (m).
GAP = 5e-4
#: Time the part rests on the table before the fence starts (s).
REST_TIME = 0.05

# --- reading the outcome ----------------------------------------------------
#: The push has settled when the orientation changed less than SETTLE_ANGLE
#: (radians) over the last SETTLE_DISTANCE (m) of fence travel after contact.
SETTLE_ANGLE = np.radians(0.05)
SETTLE_DISTANCE = 0.5 * PART_SIZE
#: ... and the hull is flat where it touches the fence: one of the two hull
#: sides at the lowest vertex makes less than FLAT_ANGLE (radians) with the
#: fence (a resting edge, or a curve sampled by short chords). Stable
#: orientations are never on a corner, so a part balancing slowly on a corner
#: near a funnel boundary is not taken as settled.
FLAT_ANGLE = np.radians(2.0)
#: Longest push (m of fence travel) before the part is declared rolling.
MAX_PUSH = 1.0
#: The first rotation sense is read once the part has turned this far (radians).
SENSE_ANGLE = np.radians(1.0)
#: Poses are recorded every this many seconds.
RECORD_EVERY = 0.02
#: Final orientations within this of the plan's count as a match (radians).
#: Soft contacts tilt a resting edge by up to about half a degree.
MATCH_TOL = np.radians(3.0)


class SimulationUnavailable(FeederplanError):
    """The rigid-body simulation needs MuJoCo, which is not installed."""


def require_mujoco():
    """Import and return the ``mujoco`` module.

    Raises
    ------
    SimulationUnavailable
        MuJoCo is not installed; the message says how to install it.
    """
    try:
        import mujoco
    except ImportError:
        mujoco = None
    if mujoco is None:
        raise SimulationUnavailable(
            "the rigid-body simulation needs MuJoCo: pip install 'feederplan[sim]'")
    return mujoco


# ---------------------------------------------------------------------------
# The model
# ---------------------------------------------------------------------------

def _ring_moments(ring: np.ndarray):
    """Area and second moments (int x^2, int y^2, int xy) of a polygon ring,
    taken positive whatever its orientation."""
    x, y = ring[:, 0], ring[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    a = x * y1 - x1 * y
    area = 0.5 * a.sum()
    ixx = (a * (x * x + x * x1 + x1 * x1)).sum() / 12.0
    iyy = (a * (y * y + y * y1 + y1 * y1)).sum() / 12.0
    ixy = (a * (x * y1 + 2 * x * y + 2 * x1 * y1 + x1 * y)).sum() / 24.0
    s = 1.0 if area >= 0 else -1.0
    return s * area, s * ixx, s * iyy, s * ixy


def _slab_inertia(part: Part, scale: float, mass: float, thickness: float) -> np.ndarray:
    """Inertia tensor (kg m^2) about the centre of mass of the true outline
    (holes subtracted), extruded to ``thickness``: (ixx, iyy, izz, ixy, ixz, iyz)."""
    rings = [part.outline] + list(part.holes)
    tot = np.zeros(4)
    for i, r in enumerate(rings):
        m = np.array(_ring_moments((np.asarray(r, float) - part.com) * scale))
        tot += m if i == 0 else -m
    area, sxx, syy, sxy = tot
    rho = mass / area
    t2 = mass * thickness ** 2 / 12.0
    # sxx = int x^2, syy = int y^2 (about the centre of mass)
    return np.array([rho * syy + t2, rho * sxx + t2, rho * (sxx + syy), -rho * sxy, 0.0, 0.0])


def _support_points(hull: np.ndarray, support: str, n_max: int = 16, grid: int = 7) -> np.ndarray:
    """Where the support spheres sit (m, relative to the centre of mass)."""
    if support == "vertices":
        if len(hull) <= n_max:
            return hull.copy()
        # a dense (curved) hull: n_max points evenly along its perimeter
        closed = np.vstack([hull, hull[:1]])
        seg = np.linalg.norm(np.diff(closed, axis=0), axis=1)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        t = np.linspace(0.0, s[-1], n_max, endpoint=False)
        return np.column_stack([np.interp(t, s, closed[:, 0]), np.interp(t, s, closed[:, 1])])
    if support == "grid":
        from shapely.geometry import Point, Polygon

        poly = Polygon(hull).buffer(-SUPPORT_RADIUS)
        lo, hi = hull.min(axis=0), hull.max(axis=0)
        xs = np.linspace(lo[0], hi[0], grid)
        ys = np.linspace(lo[1], hi[1], grid)
        pts = [(x, y) for x in xs for y in ys if poly.contains(Point(x, y))]
        return np.vstack([np.array(pts).reshape(-1, 2), hull])
    raise FeederplanError(f"support: expected 'vertices' or 'grid', got {support!r}")


def _fmt(values) -> str:
    return " ".join(f"{float(v):.9g}" for v in np.ravel(values))


def _part_xml(part: Part, scale: float, support: str, table_mu: float) -> dict:
    """The pieces of MJCF both rigs share: the hull mesh, the part's body and its table contacts.

    Returns a dict with ``hull`` (body-frame hull, metres), ``mesh`` (the
    asset), ``body`` (the free part with its inertia, hull mesh and support
    spheres) and ``pairs`` (sphere-table contact pairs).
    """
    hull = (part.hull - part.com) * scale
    z0, z1 = SUPPORT_RADIUS, SUPPORT_RADIUS + THICKNESS
    verts = np.vstack([np.column_stack([hull, np.full(len(hull), z0)]),
                       np.column_stack([hull, np.full(len(hull), z1)])])
    sup = _support_points(hull, support)
    inertia = _slab_inertia(part, scale, PART_MASS, THICKNESS)
    solref, solimp = _fmt(SOLREF), _fmt(SOLIMP)
    spheres = "\n".join(
        f'      <geom name="s{i}" type="sphere" size="{SUPPORT_RADIUS}" pos="{_fmt(p)} {SUPPORT_RADIUS}"'
        ' contype="0" conaffinity="0" mass="0"/>' for i, p in enumerate(sup))
    pairs = "\n".join(
        f'    <pair geom1="table" geom2="s{i}" condim="3" friction="{table_mu} {table_mu} 0 0 0"'
        f' solref="{solref}" solimp="{solimp}"/>' for i in range(len(sup)))
    body = f"""    <body name="part" pos="0 0.2 0">
      <freejoint name="part"/>
      <inertial pos="0 0 {0.5 * (z0 + z1)}" mass="{PART_MASS}" fullinertia="{_fmt(inertia)}"/>
      <geom name="hull" type="mesh" mesh="hull" contype="0" conaffinity="0" mass="0"/>
{spheres}
    </body>"""
    return {"hull": hull, "mesh": f'<mesh name="hull" vertex="{_fmt(verts)}"/>', "body": body, "pairs": pairs}


class Rig:
    """A compiled MuJoCo model of one part, a table and a fence.

    Build it with :func:`make_rig`; :func:`push_once` sets the push direction
    and the fence friction of the model before each push.

    Attributes
    ----------
    part : Part
    scale : float
        Metres per part unit.
    model : mujoco.MjModel
    support : str
        How the part touches the table ("vertices" or "grid").
    fence_half_length : float
        Half the fence's length (m).
    """

    def __init__(self, part: Part, *, support: str = "vertices", max_push: float = MAX_PUSH,
                 table_mu: float = TABLE_MU):
        mujoco = require_mujoco()
        self.part = part
        self.support = support
        self.scale = PART_SIZE / part.size
        self.max_push = float(max_push)
        px = _part_xml(part, self.scale, support, table_mu)
        self.hull = px["hull"]
        half = self.max_push + 2.0 * PART_SIZE
        self.fence_half_length = half
        solref, solimp = _fmt(SOLREF), _fmt(SOLIMP)
        xml = f"""
<mujoco model="feederplan-push">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="{TIMESTEP}" cone="elliptic" noslip_iterations="{NOSLIP_ITERATIONS}"
          gravity="0 0 -9.81"/>
  <asset>
    {px["mesh"]}
  </asset>
  <worldbody>
    <geom name="table" type="plane" size="{half + 1} {half + 1} 0.01" contype="0" conaffinity="0"/>
    <body name="fence" pos="0 0 0">
      <joint name="slide" type="slide" axis="0 1 0" damping="0"/>
      <inertial pos="0 -0.02 0.01" mass="{FENCE_MASS}" diaginertia="1 1 1"/>
      <geom name="fence" type="box" size="{half} 0.02 0.01" pos="0 -0.02 0.01"
            contype="0" conaffinity="0" mass="0"/>
    </body>
{px["body"]}
  </worldbody>
  <contact>
    <pair name="fence" geom1="fence" geom2="hull" condim="3" friction="1 1 0 0 0"
          solref="{solref}" solimp="{solimp}"/>
{px["pairs"]}
  </contact>
</mujoco>
"""
        self.xml = xml
        self.model = mujoco.MjModel.from_xml_string(xml)
        m = self.model
        self._mujoco = mujoco
        self.fence_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "fence")
        self.hull_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "hull")
        self.slide = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "slide")
        self.fence_pair = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_PAIR, "fence")
        self.slide_qpos = int(m.jnt_qposadr[self.slide])
        self.slide_dof = int(m.jnt_dofadr[self.slide])
        j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "part")
        self.part_qpos = int(m.jnt_qposadr[j])
        self.part_dof = int(m.jnt_dofadr[j])
        self.data = mujoco.MjData(m)


@functools.lru_cache(maxsize=8)
def _cached_rig(part: Part, support: str, max_push: float, table_mu: float) -> Rig:
    return Rig(part, support=support, max_push=max_push, table_mu=table_mu)


def make_rig(part: Part, *, support: str = "vertices", max_push: float = MAX_PUSH,
             table_mu: float = TABLE_MU) -> Rig:
    """The (cached) MuJoCo rig of ``part``.

    Parameters
    ----------
    part : Part
    support : {"vertices", "grid"}
        Support spheres at the hull's vertices (at most 16, spread along a
        curved hull) or on a grid inside the hull as well.
    max_push : float
        Longest push (m of fence travel); the fence is made long enough.
    table_mu : float
        Table/part friction.

    Raises
    ------
    SimulationUnavailable
        MuJoCo is not installed.
    """
    return _cached_rig(part, support, float(max_push), float(table_mu))


# ---------------------------------------------------------------------------
# One push
# ---------------------------------------------------------------------------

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
        A rig from :func:`make_rig` (default: the cached rig of ``part``).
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


# ---------------------------------------------------------------------------
# Parallel jaws: squeezes and push-grasps
# ---------------------------------------------------------------------------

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
    holds it. The part is the push rig's (:class:`Rig`): hull mesh against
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
        xml = f"""
<mujoco model="feederplan-jaws">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="{TIMESTEP}" cone="elliptic" noslip_iterations="{NOSLIP_ITERATIONS}"
          gravity="0 0 -9.81"/>
  <asset>
    {px["mesh"]}
  </asset>
  <worldbody>
    <geom name="table" type="plane" size="{half + 2} {half + 2} 0.01" contype="0" conaffinity="0"/>
    <body name="jaw0" pos="0 0 0">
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
    </body>
{px["body"]}
  </worldbody>
  <contact>
    <pair name="jaw0" geom1="jaw0" geom2="hull" condim="3" friction="1 1 0 0 0"
          solref="{jaw_ref}" solimp="{solimp}"/>
    <pair name="jaw1" geom1="jaw1" geom2="hull" condim="3" friction="1 1 0 0 0"
          solref="{jaw_ref}" solimp="{solimp}"/>
{px["pairs"]}
  </contact>
</mujoco>
"""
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
    until its orientation settles on a flat side (as :func:`push_once`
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


# ---------------------------------------------------------------------------
# A plan
# ---------------------------------------------------------------------------

def _deg(x) -> Optional[float]:
    x = float(x)
    return None if not math.isfinite(x) else float(np.round(np.degrees(x), 6))


def _mod_distance(a: float, b: float, period: float) -> float:
    """|a - b| modulo ``period`` (radians)."""
    d = (a - b) % period
    return min(d, period - d)


@dataclass(frozen=True, eq=False)
class StepRun:
    """One simulated step of a plan.

    Attributes
    ----------
    index : int
        Step number (0-based).
    phi_in : float
        Orientation relative to this step's fence when the push starts (radians).
    delta : float
        Push direction the step has (radians): the plan's delta, or beta /
        pi - beta at a left / right conveyor fence.
    measured : float
        Orientation after the push, relative to this step's fence (radians;
        NaN when the part jammed on a conveyor fence).
    predicted : float
        What the quasi-static rules predict from the run's initial
        orientation (:func:`feederplan.planning.verify.simulate`; NaN where they say
        the part rolls or jams).
    possible : tuple of float
        The orientations the plan allows after this step (``PlanStep.orientations``).
    sense : int
        First rotation sense seen (+1, -1, 0).
    rolled, jammed : bool
        The orientation did not settle / a conveyor fence at beta >=
        90 deg - theta jams the part (no push is simulated).
    push : PushResult or None
    action : str
        "squeeze" or "push-grasp" for a parallel-jaw step ("" otherwise).
    squeeze : SqueezeResult or None
        The simulated squeeze or push-grasp of a parallel-jaw step.
    """

    index: int
    phi_in: float
    delta: float
    measured: float
    predicted: float
    possible: tuple
    sense: int
    rolled: bool
    jammed: bool = False
    push: Optional[PushResult] = field(default=None, repr=False)
    action: str = ""
    squeeze: Optional["SqueezeResult"] = field(default=None, repr=False)

    def to_dict(self) -> dict:
        d = {"measured_deg": _deg(self.measured), "predicted_deg": _deg(self.predicted),
             "possible_deg": [_deg(v) for v in self.possible], "start_deg": _deg(self.phi_in),
             "delta_deg": _deg(self.delta), "sense": self.sense, "rolled": self.rolled,
             "jammed": self.jammed,
             "slide": None if self.push is None else round(self.push.slide, 6)}
        if self.action:
            d["action"] = self.action
        if self.squeeze is not None:
            d["pushed_deg"] = _deg(self.squeeze.pushed)
            d["opening"] = round(self.squeeze.opening, 6)
        return d


@dataclass(frozen=True, eq=False)
class PlanRun:
    """A plan simulated from one initial orientation.

    Attributes
    ----------
    model : {"push", "conveyor"}
    mu : float
    phi0 : float
        Initial orientation (radians): relative to the first fence for free
        pushes, the world orientation omega for conveyor fences.
    steps : tuple of StepRun
    final : float
        Measured final orientation relative to the last fence (radians, NaN
        if the part jammed).
    predicted : float
        The rules' final orientation from ``phi0`` (radians, NaN if they say
        it rolls or jams).
    target : float
        The plan's final orientation (``Plan.final``).
    period : float
        The part's symmetry period (radians).
    error : float
        |final - target| modulo the period (radians; inf if no final).
    matched : bool
        Every step settled and ``error <= tol``.
    tol : float
    cpu_time : float
    """

    model: str
    mu: float
    phi0: float
    steps: tuple
    final: float
    predicted: float
    target: float
    period: float
    error: float
    matched: bool
    tol: float = MATCH_TOL
    cpu_time: float = 0.0

    def to_dict(self) -> dict:
        return {"start_deg": _deg(self.phi0), "mu": float(self.mu), "final_deg": _deg(self.final),
                "predicted_deg": _deg(self.predicted), "target_deg": _deg(self.target),
                "error_deg": _deg(self.error), "matched": self.matched,
                "cpu_seconds": round(self.cpu_time, 3), "steps": [s.to_dict() for s in self.steps]}


def _fence_offset(step) -> float:
    """omega - phi at a conveyor fence (MECHANICS.md)."""
    return math.pi - step.beta if step.side == "left" else step.beta


def run_plan(part: Part, plan, mu: float, phi0: float, *, tol: float = MATCH_TOL,
             fence_length_limit: bool = True, **push_options) -> PlanRun:
    """Simulate ``plan`` on ``part`` at fence friction ``mu`` from ``phi0``.

    Every step is a fresh :func:`push_once`: a free push starts at
    phi = (measured orientation after the previous push) + alpha_k and is
    pushed at delta_k; a conveyor fence takes the world orientation omega
    (unchanged between fences) to phi = omega - (pi - beta) at a left fence
    or omega - beta at a right fence and pushes at delta = beta (left) or
    pi - beta (right). A conveyor fence is only as long as the plan says
    (``PlanStep.fence_length``, across the plan's belt): by default its push
    ends when the part has slid that far along it, settled or not, so a
    fence too short to finish turning the part fails the run.

    Parameters
    ----------
    part : Part
    plan : Plan
        A plan from :func:`feederplan.planning.plan.solve` (``plan.model`` "push",
        "conveyor", "squeeze" or "push-grasp"; the last two are run by
        :func:`squeeze_once`, see :func:`jaw_plan_period`).
    mu : float
        Fence/part friction for every step.
    phi0 : float
        Initial orientation (radians): relative to the first fence (push),
        or the world orientation (conveyor).
    tol : float
        Largest final error (radians, modulo the symmetry period) counted
        as a match.
    fence_length_limit : bool
        Conveyor plans: stop each push at the fence's length (see above).
    **push_options
        Passed to :func:`push_once` (``speed``, ``max_push``, ...).

    Returns
    -------
    PlanRun
    """
    if plan.model in JAW_MODELS:
        return _run_jaw_plan(part, plan, mu, phi0, tol=tol, **push_options)
    from ..mechanics.vote import vote_curve
    from ..planning.verify import simulate as rules

    if plan.model not in ("push", "conveyor"):
        raise FeederplanError(f"plan.model: expected 'push', 'conveyor', 'squeeze' or 'push-grasp', "
                              f"got {plan.model!r}")
    cpu0 = time.process_time()
    scale = PART_SIZE / part.size
    max_push = float(push_options.pop("max_push", MAX_PUSH))
    slides = [None] * len(plan.steps)
    if plan.model == "conveyor" and fence_length_limit:
        slides = [None if st.fence_length is None else st.fence_length * scale for st in plan.steps]
        # the fence travel that slides the part along the whole fence
        need = [s / max(abs(math.cos(st.beta)), 0.05) for s, st in zip(slides, plan.steps) if s]
        max_push = max([max_push] + need)
    rig = make_rig(part, max_push=max_push)
    vote = vote_curve(part)
    theta = math.atan(mu)
    steps = []
    x = float(phi0)             # push: phi after the last push; conveyor: omega
    jammed = False
    rolled = False
    for k, st in enumerate(plan.steps):
        pred = float(rules(vote, plan.model, plan.steps[:k + 1], mu, np.array([phi0]))[0][0])
        possible = tuple(float(v) for v in st.orientations)
        if plan.model == "push":
            phi_in = float(wrap(x + (st.alpha if k else 0.0)))
            delta = float(st.delta)
        else:
            off = _fence_offset(st)
            phi_in = float(wrap(x - off))
            delta = float(st.beta if st.side == "left" else math.pi - st.beta)
            if st.beta >= 0.5 * math.pi - theta:
                steps.append(StepRun(index=k, phi_in=phi_in, delta=delta, measured=math.nan,
                                     predicted=pred, possible=possible, sense=0, rolled=False,
                                     jammed=True))
                jammed = True
                break
        r = push_once(part, phi_in, delta, mu, rig=rig, max_push=max_push, max_slide=slides[k],
                      **push_options)
        rolled = rolled or r.rolled
        steps.append(StepRun(index=k, phi_in=phi_in, delta=delta, measured=r.phi, predicted=pred,
                             possible=possible, sense=r.sense, rolled=r.rolled, push=r))
        x = r.phi if plan.model == "push" else float(wrap(r.phi + off))
    final = math.nan if jammed else steps[-1].measured
    predicted = steps[-1].predicted if not jammed else math.nan
    if len(steps) < len(plan.steps):
        predicted = float(rules(vote, plan.model, plan.steps, mu, np.array([phi0]))[0][0])
    err = math.inf if not math.isfinite(final) else _mod_distance(final, plan.final, part.period)
    matched = bool((not jammed) and (not rolled) and err <= tol)
    return PlanRun(model=plan.model, mu=float(mu), phi0=float(phi0), steps=tuple(steps), final=final,
                   predicted=predicted, target=float(plan.final), period=part.period, error=err,
                   matched=matched, tol=tol, cpu_time=time.process_time() - cpu0)


#: Plan models run on the jaw rig.
JAW_MODELS = ("squeeze", "push-grasp")
#: Step actions of a parallel-jaw plan.
JAW_ACTIONS = ("squeeze", "push-grasp")


def jaw_plan_period(part: Part, plan) -> float:
    """Period (radians) of a parallel-jaw plan's final orientation.

    A plan that ends with a squeeze leaves the part known modulo pi and its
    symmetry period 2*pi/k together, 2*pi/lcm(k, 2); one that ends with a
    push-grasp modulo 2*pi/k (the push saw the centre of mass). A plan
    may state it as ``plan.final_period``.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> from feederplan.geometry.part import make_part
    >>> tri = make_part([[0, 0], [4, 0], [0, 3]])
    >>> plan = SimpleNamespace(steps=[SimpleNamespace(alpha=0.0, action="squeeze")])
    >>> round(math.degrees(jaw_plan_period(tri, plan)), 6)
    180.0
    >>> plan.steps[0].action = "push-grasp"
    >>> round(math.degrees(jaw_plan_period(tri, plan)), 6)
    360.0
    """
    given = getattr(plan, "final_period", None)
    if given is not None:
        return float(given)
    if plan.steps and plan.steps[-1].action == "push-grasp":
        return part.period
    return TWO_PI / math.lcm(int(part.symmetry), 2)


def _jaw_rules(part: Part, action: str, delta: float, mu: float):
    """The squeeze or push-grasp function of a step (feederplan.mechanics.squeeze)."""
    from ..mechanics.funnels import effective_direction
    from ..mechanics.squeeze import push_grasp_function, squeeze_function

    if action == "squeeze":
        return squeeze_function(part)
    tau = float(effective_direction(delta, math.atan(mu)))
    return push_grasp_function(part, tau)


def _run_jaw_plan(part: Part, plan, mu: float, phi0: float, *, tol: float = MATCH_TOL,
                  **squeeze_options) -> PlanRun:
    """Simulate a squeeze or push-grasp plan: phi_k = step_k(phi_{k-1} + alpha_k)."""
    cpu0 = time.process_time()
    rig = make_jaw_rig(part)
    steps = []
    x = float(phi0)            # the part's orientation relative to the jaws, measured
    pred = float(phi0)         # ... as the rules predict it from phi0
    rolled = False
    for k, st in enumerate(plan.steps):
        action = st.action
        if action not in JAW_ACTIONS:
            raise FeederplanError(f"plan.steps[{k}].action: expected 'squeeze' or 'push-grasp', "
                                  f"got {action!r}")
        delta = float(getattr(st, "delta", None) or 0.5 * math.pi)
        alpha = float(st.alpha)
        phi_in = float(wrap(x + alpha))
        f = _jaw_rules(part, action, delta, mu)
        pred = float(f(np.array([wrap(pred + alpha)]))[0])
        r = squeeze_once(part, phi_in, push_first=action == "push-grasp", delta=delta, mu=mu, rig=rig,
                         **squeeze_options)
        rolled = rolled or not r.settled
        sense = 0 if abs(r.turned) < SENSE_ANGLE else (1 if r.turned > 0 else -1)
        possible = tuple(float(v) for v in getattr(st, "orientations", ()))
        steps.append(StepRun(index=k, phi_in=phi_in, delta=delta if action == "push-grasp" else math.nan,
                             measured=r.phi, predicted=pred, possible=possible, sense=sense,
                             rolled=not r.settled, action=action, squeeze=r))
        x = r.phi
    period = jaw_plan_period(part, plan)
    final = steps[-1].measured if steps else float(phi0)
    err = _mod_distance(final, plan.final, period)
    matched = bool(not rolled and err <= tol)
    return PlanRun(model=plan.model, mu=float(mu), phi0=float(phi0), steps=tuple(steps), final=final,
                   predicted=pred, target=float(plan.final), period=period, error=err, matched=matched,
                   tol=tol, cpu_time=time.process_time() - cpu0)


@dataclass(frozen=True, eq=False)
class SimulationReport:
    """A plan simulated from many random initial orientations.

    Attributes
    ----------
    part_name, model : str
    starts : int
        Number of initial orientations.
    mu : tuple of float
        Friction values, cycled through across the starts.
    seed : int
    runs : tuple of PlanRun
        One per start (:meth:`to_dict` gives them as dicts).
    tol : float
        Match tolerance (radians).
    cpu_time, wall_time : float
        Seconds: CPU summed over the worker processes, and elapsed.
    """

    part_name: str
    model: str
    starts: int
    mu: tuple
    seed: int
    runs: tuple
    tol: float = MATCH_TOL
    cpu_time: float = 0.0
    wall_time: float = 0.0

    @property
    def successes(self) -> int:
        return sum(1 for r in self.runs if r.matched)

    @property
    def success_fraction(self) -> float:
        return self.successes / len(self.runs) if self.runs else 0.0

    @property
    def disagreements(self) -> int:
        """Steps whose measured orientation is not the rules' prediction."""
        n = 0
        for r in self.runs:
            for s in r.steps:
                if not (math.isfinite(s.measured) and math.isfinite(s.predicted)) or \
                        _mod_distance(s.measured, s.predicted, r.period) > r.tol:
                    n += 1
        return n

    def to_dict(self) -> dict:
        """A JSON-ready description (degrees)."""
        return {"part": self.part_name, "model": self.model, "starts": self.starts,
                "mu": [float(m) for m in self.mu], "seed": self.seed,
                "successes": self.successes, "success_fraction": self.success_fraction,
                "step_disagreements": self.disagreements,
                "match_tol_deg": _deg(self.tol), "cpu_seconds": round(self.cpu_time, 3),
                "wall_seconds": round(self.wall_time, 3),
                "simulator": _simulator_settings(),
                "runs": [r.to_dict() for r in self.runs]}


def _simulator_settings() -> dict:
    return {"engine": "mujoco", "timestep_s": TIMESTEP, "fence_speed_m_s": FENCE_SPEED,
            "part_size_m": PART_SIZE, "part_mass_kg": PART_MASS, "table_mu": TABLE_MU,
            "solref": list(SOLREF), "noslip_iterations": NOSLIP_ITERATIONS, "cone": "elliptic"}


def _run_start(args):
    part, plan, mu, phi0, tol, push_options = args
    return run_plan(part, plan, mu, phi0, tol=tol, **push_options)


def simulate_plan(part: Part, plan, *, starts: int = 20, mu=None, seed: int = 0, jobs: int = 1,
                  tol: float = MATCH_TOL, **push_options) -> SimulationReport:
    """Run ``plan`` in MuJoCo from ``starts`` random initial orientations.

    Parameters
    ----------
    part : Part
    plan : Plan
    starts : int
        Number of initial orientations, drawn uniformly on the circle with
        ``np.random.default_rng(seed)``.
    mu : float or sequence of float, optional
        Fence friction values, cycled through across the starts. Default:
        ``plan.friction.samples(3)`` for a range, else its single value.
    seed : int
    jobs : int
        Worker processes (1: run here).
    tol : float
        Match tolerance (radians, modulo the symmetry period).
    **push_options
        Passed to :func:`push_once`.

    Returns
    -------
    SimulationReport

    Raises
    ------
    SimulationUnavailable
        MuJoCo is not installed.
    FeederplanError
        ``starts`` or ``jobs`` below 1, or a negative friction value.
    """
    require_mujoco()
    if int(starts) != starts or starts < 1:
        raise FeederplanError(f"starts: expected a whole number >= 1, got {starts!r}")
    if int(jobs) != jobs or jobs < 1:
        raise FeederplanError(f"jobs: expected a whole number >= 1, got {jobs!r}")
    if mu is None:
        mus = tuple(float(m) for m in plan.friction.samples(3))
    else:
        mus = tuple(float(m) for m in np.atleast_1d(np.asarray(mu, dtype=float)))
    if not mus or any(not (math.isfinite(m) and m >= 0) for m in mus):
        raise FeederplanError(f"mu: expected friction values >= 0, got {mu!r}")
    rng = np.random.default_rng(seed)
    phi0 = rng.uniform(0.0, TWO_PI, int(starts))
    tasks = [(part, plan, mus[i % len(mus)], float(p), tol, push_options) for i, p in enumerate(phi0)]
    wall0, cpu0 = time.perf_counter(), time.process_time()
    if jobs == 1:
        runs = [_run_start(t) for t in tasks]
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        # fork where there is one: no ``if __name__ == "__main__"`` guard needed
        methods = multiprocessing.get_all_start_methods()
        ctx = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
        with ProcessPoolExecutor(max_workers=int(jobs), mp_context=ctx) as pool:
            runs = list(pool.map(_run_start, tasks))
    cpu = time.process_time() - cpu0 if jobs == 1 else sum(r.cpu_time for r in runs)
    return SimulationReport(part_name=part.name, model=plan.model, starts=int(starts), mu=mus,
                            seed=int(seed), runs=tuple(runs), tol=tol, cpu_time=cpu,
                            wall_time=time.perf_counter() - wall0)


# ---------------------------------------------------------------------------
# Movies
# ---------------------------------------------------------------------------

#: Most frames drawn for one push in a movie.
MOVIE_FRAMES_PER_STEP = 40


def _step_title(plan_model: str, k: int, n: int, s: StepRun) -> str:
    what = f"push at delta = {np.degrees(s.delta):.1f} deg"
    head = f"step {k + 1}/{n}: {what}" if plan_model == "push" else f"fence {k + 1}/{n}: {what}"
    meas = "jammed" if s.jammed else ("did not settle" if s.rolled else
                                      f"-> {np.degrees(s.measured):.1f} deg")
    pred = "" if not math.isfinite(s.predicted) else f" (rules: {np.degrees(s.predicted):.1f})"
    return f"{head}\nfrom {np.degrees(s.phi_in):.1f} deg {meas}{pred}"


def write_movie(part: Part, run, path, *, fps: int = 20, dpi: int = 80,
                frames_per_step: int = MOVIE_FRAMES_PER_STEP):
    """Animate a simulated run seen from above (GIF or MP4).

    Each push is drawn in the frame of its own fence at the push's start:
    the part's true outline (with its holes) moves and turns, the fence
    (grey) advances in direction delta, and the title names the step, its
    push direction and the measured and predicted orientations.

    Parameters
    ----------
    part : Part
    run : PlanRun or PushResult
        A run from :func:`run_plan` / :func:`simulate_plan` (``report.runs[i]``)
        or a single push from :func:`push_once`.
    path : str or path-like
        ``.gif`` (Pillow) or ``.mp4`` (needs ffmpeg on the PATH).
    fps, dpi : int
    frames_per_step : int
        Poses are subsampled to at most this many frames per push.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    FeederplanError
        An unknown suffix, ``.mp4`` without ffmpeg, or a run without poses.
    """
    from pathlib import Path

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise FeederplanError(f"movie: expected a .gif or .mp4 file name, got {str(path)!r}")
    from matplotlib import animation
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon as PolygonPatch

    if suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise FeederplanError(f"movie: writing {str(path)!r} needs ffmpeg on the PATH; "
                                  "install it or write a .gif")
        writer = animation.FFMpegWriter(fps=fps)
    else:
        writer = animation.PillowWriter(fps=fps)

    if isinstance(run, PushResult):
        fake = StepRun(index=0, phi_in=run.phi0, delta=run.delta, measured=run.phi,
                       predicted=math.nan, possible=(), sense=run.sense, rolled=run.rolled, push=run)
        steps, model = [fake], "push"
    else:
        steps, model = [s for s in run.steps if s.push is not None], run.model
    if not steps or any(len(s.push.poses) == 0 for s in steps):
        raise FeederplanError("movie: expected a run with recorded poses, got none")

    size = part.size
    rings = [np.asarray(part.outline, float) - part.com] + [np.asarray(h, float) - part.com
                                                           for h in part.holes]
    fig = Figure(figsize=(6.0, 5.0))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    ax.set_xlabel(f"x ({part.units}, fence frame at the push's start)")
    ax.set_ylabel(f"y ({part.units})")
    fence = PolygonPatch(np.zeros((4, 2)), closed=True, facecolor="0.6", edgecolor="0.3")
    shell = PolygonPatch(np.zeros((3, 2)), closed=True, facecolor="tab:blue", alpha=0.6,
                         edgecolor="navy")
    holes = [PolygonPatch(np.zeros((3, 2)), closed=True, facecolor="white", edgecolor="navy")
             for _ in part.holes]
    for patch in (fence, shell, *holes):
        ax.add_patch(patch)
    (com_dot,) = ax.plot([], [], "k+", ms=8)
    title = ax.set_title("\n", fontsize=10)
    fig.subplots_adjust(left=0.12, right=0.97, bottom=0.11, top=0.86)
    with writer.saving(fig, str(path), dpi):
        for k, s in enumerate(steps):
            P, F = s.push.poses, s.push.fence
            idx = np.unique(np.linspace(0, len(P) - 1, min(frames_per_step, len(P))).astype(int))
            # axes: everything the part and the fence's working face visit
            xs = np.concatenate([P[:, 1] - size, P[:, 1] + size])
            ys = np.concatenate([P[:, 2] - size, P[:, 2] + size, F[:, 1] - 0.3 * size])
            ax.set_xlim(xs.min(), xs.max())
            ax.set_ylim(ys.min(), ys.max())
            title.set_text(_step_title(model, k, len(steps), s))
            half = 10.0 * (xs.max() - xs.min())
            for i in idx:
                t, x, y, a = P[i]
                c, sn = math.cos(a), math.sin(a)
                rot = np.array([[c, -sn], [sn, c]])
                placed = [r @ rot.T + (x, y) for r in rings]
                shell.set_xy(placed[0])
                for patch, h in zip(holes, placed[1:]):
                    patch.set_xy(h)
                fx, fy = F[i]
                fence.set_xy([(fx - half, fy), (fx + half, fy), (fx + half, fy - 0.3 * size),
                              (fx - half, fy - 0.3 * size)])
                com_dot.set_data([x], [y])
                writer.grab_frame()
    return path
