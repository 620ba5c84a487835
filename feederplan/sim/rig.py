"""The MuJoCo push rig: a part, a table and a moving fence.

The quasi-static rules (Mason's voting rule, the push functions, the
conveyor-fence model of docs/mechanics.md) are exact on paper. The
simulator asks whether a plan also works on a rigid body with friction: it
pushes an extruded copy of the part's convex hull across a table with a
moving fence in the MuJoCo physics engine. This module holds the rig: its
constants (SI units), the MJCF model of the part that the push rig and the
jaw rig (:mod:`feederplan.sim.jaws`) share, the rig base :class:`BaseRig`
that builds and caches both, and :class:`Rig` / :func:`make_rig`. A rig is
only read once built: each push runs on its own copy of the model
(:class:`~feederplan.sim.loop.Episode`), so a cached rig is reentrant.

The set-up follows docs/simulation.md (the one that agreed with the rules
on threshold sweeps):

* the world frame is the fence frame of docs/mechanics.md at the start of
  a push: the fence's working face is the line y = 0, the part lies above
  it, and the part's yaw is its orientation phi;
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
imported inside the functions that need it (:func:`require_mujoco`).

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> round(PART_SIZE / rect.size, 6)                  # metres per part unit
0.05
>>> rig = make_rig(rect)                                          # doctest: +SKIP
>>> rig.fence_half_length > MAX_PUSH                              # doctest: +SKIP
True

References
----------
.. [1] M. T. Mason, "Mechanics and planning of manipulator pushing operations", IJRR 5(3), 1986.
.. [2] E. Todorov, T. Erez, Y. Tassa, "MuJoCo: a physics engine for model-based control", IROS 2012.
"""

from __future__ import annotations

import functools

import numpy as np

from ..errors import FeederplanError
from ..geometry.part import Part

__all__ = [
    "SimulationUnavailable",
    "require_mujoco",
    "BaseRig",
    "Rig",
    "make_rig",
    "cached_rig",
    "PART_SIZE",
    "PART_MASS",
    "FENCE_SPEED",
    "TIMESTEP",
    "TABLE_MU",
    "MATCH_TOL",
    "MAX_PUSH",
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


def _scene_xml(model: str, px: dict, table_half: float, bodies: str, pairs: str) -> str:
    """The MJCF of a rig: simulator options, the table, the part, and the rig's own bodies.

    ``px`` is :func:`_part_xml`'s mesh, body and contact pairs of the part;
    ``bodies`` and ``pairs`` are the rig's fences or jaws and their contact
    pairs with the hull. Both rigs share every simulator setting this way.
    """
    return f"""
<mujoco model="{model}">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="{TIMESTEP}" cone="elliptic" noslip_iterations="{NOSLIP_ITERATIONS}"
          gravity="0 0 -9.81"/>
  <asset>
    {px["mesh"]}
  </asset>
  <worldbody>
    <geom name="table" type="plane" size="{table_half} {table_half} 0.01" contype="0" conaffinity="0"/>
{bodies}
{px["body"]}
  </worldbody>
  <contact>
{pairs}
{px["pairs"]}
  </contact>
</mujoco>
"""


class BaseRig:
    """A compiled MuJoCo model of one part on a table with the rig's own moving bodies.

    What both rigs share: the part's scale, body and support points
    (:func:`_part_xml`), the scene template (:func:`_scene_xml`), the
    compiled model and the ids and addresses the simulation loop
    (:mod:`feederplan.sim.loop`) needs. A subclass names the model
    (``model_name``), its slide joints (``slide_names``), how far the table
    reaches past its bodies (``table_margin``, m) and writes its bodies and
    contact pairs (:meth:`_rig_xml`).

    A rig is only read once built: each call copies :attr:`model` into its
    own :class:`~feederplan.sim.loop.Episode` with that call's directions
    and frictions, so one (cached) rig can serve concurrent calls.

    Parameters
    ----------
    part : Part
    support : {"vertices", "grid"}
        How the part touches the table.
    table_mu : float
        Table/part friction.
    half_length : float
        Half the length of the rig's fence or jaws (m).

    Attributes
    ----------
    part : Part
    scale : float
        Metres per part unit.
    support : str
    hull : ndarray, shape (n, 2)
        The part's hull in its body frame (m, relative to the centre of mass).
    xml : str
        The MJCF of the model.
    model : mujoco.MjModel
        The compiled model (never changed by a call).
    hull_geom : int
        The hull's geom id.
    part_qpos, part_dof : int
        Addresses of the part's free joint in qpos and qvel.
    slide_joints : tuple of int
        Ids of the slide joints in ``slide_names``.
    drives : tuple of (int, int)
        (qpos address, dof address) of each of them.
    """

    #: Set by each subclass: the MJCF model's name, its slide joints, the table's margin (m).
    model_name: str
    slide_names: tuple
    table_margin: float

    def __init__(self, part: Part, *, support: str, table_mu: float, half_length: float):
        mujoco = require_mujoco()
        self._mujoco = mujoco
        self.part = part
        self.support = support
        self.scale = PART_SIZE / part.size
        px = _part_xml(part, self.scale, support, table_mu)
        self.hull = px["hull"]
        bodies, pairs = self._rig_xml(half_length)
        self.xml = _scene_xml(self.model_name, px, half_length + self.table_margin, bodies, pairs)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        m = self.model
        self.hull_geom = self._id("geom", "hull")
        j = self._id("joint", "part")
        self.part_qpos = int(m.jnt_qposadr[j])
        self.part_dof = int(m.jnt_dofadr[j])
        self.slide_joints = tuple(self._id("joint", n) for n in self.slide_names)
        self.drives = tuple((int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j])) for j in self.slide_joints)

    def _id(self, kind: str, name: str) -> int:
        """The id of the model's object ``name`` of ``kind`` ("geom", "joint", "pair")."""
        mujoco = self._mujoco
        return mujoco.mj_name2id(self.model, getattr(mujoco.mjtObj, f"mjOBJ_{kind.upper()}"), name)

    def _rig_xml(self, half_length: float) -> tuple:
        """The rig's bodies and their contact pairs with the hull (MJCF strings)."""
        raise NotImplementedError


class Rig(BaseRig):
    """A compiled MuJoCo model of one part, a table and a fence.

    Build it with :func:`make_rig`; :func:`~feederplan.sim.push.push_once` sets the push direction
    and the fence friction of its own copy of the model for each push (the rig is not changed).

    Attributes
    ----------
    part, scale, support, hull, xml, model, hull_geom, part_qpos, part_dof, slide_joints, drives
        As in :class:`BaseRig`.
    max_push : float
        Longest push (m of fence travel) the fence is long enough for.
    fence_half_length : float
        Half the fence's length (m).
    fence_geom, fence_pair, slide : int
        Ids of the fence's geom, its contact pair with the hull and its slide joint.
    slide_qpos, slide_dof : int
        Addresses of the slide joint in qpos and qvel.
    """

    model_name = "feederplan-push"
    slide_names = ("slide",)
    #: The table reaches this far (m) past the fence's ends.
    table_margin = 1.0

    def __init__(self, part: Part, *, support: str = "vertices", max_push: float = MAX_PUSH,
                 table_mu: float = TABLE_MU):
        self.max_push = float(max_push)
        self.fence_half_length = self.max_push + 2.0 * PART_SIZE
        super().__init__(part, support=support, table_mu=table_mu, half_length=self.fence_half_length)
        self.fence_geom = self._id("geom", "fence")
        self.fence_pair = self._id("pair", "fence")
        self.slide = self.slide_joints[0]
        self.slide_qpos, self.slide_dof = self.drives[0]

    def _rig_xml(self, half: float) -> tuple:
        solref, solimp = _fmt(SOLREF), _fmt(SOLIMP)
        bodies = f"""    <body name="fence" pos="0 0 0">
      <joint name="slide" type="slide" axis="0 1 0" damping="0"/>
      <inertial pos="0 -0.02 0.01" mass="{FENCE_MASS}" diaginertia="1 1 1"/>
      <geom name="fence" type="box" size="{half} 0.02 0.01" pos="0 -0.02 0.01"
            contype="0" conaffinity="0" mass="0"/>
    </body>"""
        pairs = f"""    <pair name="fence" geom1="fence" geom2="hull" condim="3" friction="1 1 0 0 0"
          solref="{solref}" solimp="{solimp}"/>"""
        return bodies, pairs


#: How many compiled rigs are kept (the least recently used is dropped).
RIG_CACHE_SIZE = 16


@functools.lru_cache(maxsize=RIG_CACHE_SIZE)
def cached_rig(kind: type, part: Part, **options) -> BaseRig:
    """The rig ``kind(part, **options)``, built once and kept (rigs are only read once built)."""
    return kind(part, **options)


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
    return cached_rig(Rig, part, support=support, max_push=float(max_push), table_mu=float(table_mu))
