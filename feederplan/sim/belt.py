"""The belt rig: a whole conveyor design run in MuJoCo, fence after fence, in one simulation per start.

A belt at constant speed is an inertial frame, so the rig simulates in the
belt's frame: the table (the belt's surface) is still, and every fence,
with the two belt edges, is one heavy body on a slide joint along x whose
position and velocity are re-imposed at -V (as the push rig re-imposes its
fence). The fences stand exactly where ``--layout`` draws them
(:func:`feederplan.planning.layout.layout_geometry`): positions, angles,
drawn lengths, sides, the belt's width and edges; a fence's curved tail
(``fence["tail"]``, a polyline from its end, when the planner gives one) is a
chain of short boxes. The part collides with its true outline, cut into
convex pieces (:func:`feederplan.sim.pieces.convex_pieces`), so a fence's tip
can enter a concave part's notch.

One start: the part rests upstream of the first fence at a random world
orientation and lateral position; the belt carries it past every fence and
out. :func:`run_belt` reads, for each fence, the orientation when the part
reaches the fence's tip, when contact ends and when the next fence is
reached (the departure rotation), and whether the fence finished turning the
part; after the last fence, the exit orientation and lateral position.
:func:`simulate_belt` runs many starts (in worker processes or on a dask
cluster) into a :class:`BeltReport`. docs/simulation.md has the settings and
what the rig measured.

Units: the rig works in metres (the part scaled to ``PART_SIZE`` across, as
the push rig); records and results are in the part's units and radians
(degrees only in ``to_dict``).

References
----------
.. [1] M. A. Peshkin, A. C. Sanderson, "Planning robotic manipulation strategies for workpieces that
   slide", IEEE J. Robotics and Automation 4(5), 1988.
.. [2] E. Todorov, T. Erez, Y. Tassa, "MuJoCo: a physics engine for model-based control", IROS 2012.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from ..errors import FeederplanError
from ..geometry.part import Part
from ..mechanics.vote import TWO_PI, wrap
from ..planning.layout import START_ORIENTATION, layout_geometry
from .loop import angle_diff, quat_yaw
from .pieces import convex_pieces
from .report import Outcomes
from .rig import (
    FENCE_MASS,
    IMPOSE_EVERY,
    MATCH_TOL,
    MIN_MU,
    NOSLIP_ITERATIONS,
    PART_MASS,
    PART_SIZE,
    REST_TIME,
    SOLIMP,
    SOLREF,
    SUPPORT_RADIUS,
    TABLE_MU,
    THICKNESS,
    TIMESTEP,
    VERTICAL_MU,
    _fmt,
    _slab_inertia,
    _support_points,
    require_mujoco,
)
from .runs import _deg, _mod_distance

__all__ = ["BELT_SPEED", "FENCE_THICKNESS", "STILL_ANGLE", "STILL_SLIDE", "EXIT_DISTANCE", "BeltRig",
           "make_belt_rig", "FenceRecord", "BeltRun", "BeltReport", "run_belt", "belt_starts", "simulate_belt"]

#: Default belt speed (m/s).
BELT_SPEED = 0.05
#: Thickness of a fence box behind its working face, and of the belt's edges (m).
FENCE_THICKNESS = 0.01
#: Height of the fences and edges (m): well above the 4 mm part.
FENCE_HEIGHT = 0.02
#: A fence finished turning the part when its orientation changed less than STILL_ANGLE (radians)
#: over the last STILL_SLIDE (part sizes) of sliding along it before the tip.
STILL_ANGLE = np.radians(0.25)
STILL_SLIDE = 0.5
#: The exit is read once the centre of mass is this many part sizes past the last fence's end (or tail).
EXIT_DISTANCE = 2.0
#: The part starts this many part sizes (beyond its radius) upstream of the first fence.
START_CLEARANCE = 0.3
#: A run stops (jammed) when the part advanced less than JAM_ADVANCE part sizes along the belt
#: while the belt moved JAM_TRAVEL part sizes. A fence close to the jamming angle is slow, not
#: jammed: the part slides along it at V cos(beta + theta) / cos(theta) (3.6% of the belt's speed
#: at beta = 71.3 deg, mu = 0.3), so these are generous, and the time limit allows for it.
JAM_ADVANCE = 0.01
JAM_TRAVEL = 10.0
#: Poses are recorded every this many seconds (kept with each run for movies).
BELT_RECORD_EVERY = 0.02


def _pair_friction(normal, mu: float) -> tuple:
    """Pair friction (first tangent, second tangent) of a face whose outward normal is ``normal``.

    MuJoCo builds a contact's frame from its normal n: the first tangent is
    vertical when |n_y| >= 0.5 and horizontal (along the face) otherwise
    (``mju_makeFrame``). The push rig's fence always has n along y; a belt
    fence at beta > 60 deg does not, so the friction ``mu`` goes on the
    horizontal tangent, whichever that is (the vertical one gets
    ``VERTICAL_MU``).
    """
    mu = max(float(mu), MIN_MU)
    return (VERTICAL_MU, mu) if abs(float(normal[1])) >= 0.5 else (mu, VERTICAL_MU)


def _segments(f: dict) -> list:
    """The straight pieces (a, b, n) of a fence (its straight section, then its tail), in part units."""
    a0, b0 = np.asarray(f["start"], float), np.asarray(f["end"], float)
    # a tail may take the whole reach of a fence on a narrow belt: no straight box then
    out = [(a0, b0, np.asarray(f["n"], float))] if float(np.hypot(*(b0 - a0))) > 1e-9 else []
    tail = f.get("tail")
    if tail is not None and len(tail):
        pts = np.vstack([np.asarray(f["end"], float), np.asarray(tail, float)])
        for a, b in zip(pts[:-1], pts[1:]):
            t = b - a
            L = float(np.hypot(*t))
            if L <= 0:
                continue
            t = t / L
            out.append((a, b, float(f["sgn"]) * np.array([t[1], -t[0]])))
    return out


class BeltRig:
    """A compiled MuJoCo model of one conveyor design: the part's convex pieces, the table, the fences.

    Build it with :func:`make_belt_rig`. A rig is only read once built; each
    start copies :attr:`model` and writes its own fence friction.

    Attributes
    ----------
    part, plan
    scale : float
        Metres per part unit.
    fences : list of dict
        The layout's fences (part units), as :func:`~feederplan.planning.layout.layout_geometry` gives them.
    belt_width : float
    x_range : (float, float)
        The belt's drawn x range (part units).
    start_x : float
        Where the part's centre of mass starts (part units).
    exit_x : float
        The exit is read once the centre of mass passes this x (part units).
    pieces : list of ndarray
        The part's convex pieces in its body frame (part units, relative to the centre of mass).
    reach : ndarray (m, 2)
        The outline relative to the centre of mass (part units), for the tip test.
    radius : float
        Largest distance of the outline from the centre of mass (part units).
    xml : str
    model : mujoco.MjModel
    fence_of_geom : ndarray of int
        For each geom id, the fence it belongs to (0-based; -2 for the belt edges, -1 otherwise).
    pairs : list of (int, (float, float))
        Each fence pair's id and the working face's normal (for :func:`_pair_friction`).
    part_qpos, part_dof, slide_qpos, slide_dof : int
    """

    def __init__(self, part: Part, plan):
        mujoco = require_mujoco()
        self._mujoco = mujoco
        self.part = part
        self.plan = plan
        self.scale = s = PART_SIZE / part.size
        fences, _path, _ghosts, (xlo, xhi) = layout_geometry(plan, START_ORIENTATION)
        self.fences = fences
        self.belt_width = W = float(plan.belt_width)
        body = np.asarray(part.outline, float) - part.com
        self.reach = body
        self.radius = float(np.max(np.hypot(body[:, 0], body[:, 1])))
        size = part.size
        first = min(min(f["start"][0], f["end"][0]) for f in fences)
        self.start_x = float(first - self.radius - START_CLEARANCE * size)
        last = max(max(float(np.max(np.asarray(b)[0])) for a, b, _ in _segments(f)) for f in fences)
        last = max([last] + [float(np.max(np.asarray(f["tail"])[:, 0])) for f in fences
                             if f.get("tail") is not None and len(f["tail"])])
        self.exit_x = float(last + EXIT_DISTANCE * size)
        self.x_range = (float(min(xlo, self.start_x - size)), float(max(xhi, self.exit_x + size)))
        self.pieces = [np.asarray(p, float) - part.com for p in convex_pieces(part)]
        self.xml = self._xml(fences, W, s)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        m = self.model
        obj = mujoco.mjtObj
        self.fence_of_geom = np.full(m.ngeom, -1, dtype=int)
        self.piece_geoms = np.zeros(m.ngeom, dtype=bool)
        for g in range(m.ngeom):
            name = mujoco.mj_id2name(m, obj.mjOBJ_GEOM, g) or ""
            if name.startswith("f") and "_" in name:
                self.fence_of_geom[g] = int(name[1:].split("_")[0])
            elif name.startswith("edge"):
                self.fence_of_geom[g] = -2
            elif name.startswith("piece"):
                self.piece_geoms[g] = True
        self.pairs = [(mujoco.mj_name2id(m, obj.mjOBJ_PAIR, name), normal) for name, normal in self._pair_normals]
        j = mujoco.mj_name2id(m, obj.mjOBJ_JOINT, "part")
        self.part_qpos, self.part_dof = int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j])
        j = mujoco.mj_name2id(m, obj.mjOBJ_JOINT, "belt")
        self.slide_qpos, self.slide_dof = int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j])

    def _box(self, name: str, a, b, n) -> str:
        """A box whose working face is the segment a-b (m), lying behind it (on the side opposite n)."""
        t = (b - a)
        L = float(np.hypot(*t))
        c = 0.5 * (a + b) - 0.5 * FENCE_THICKNESS * n
        yaw = math.atan2(t[1], t[0])
        return (f'      <geom name="{name}" type="box" size="{0.5 * L:.9g} {0.5 * FENCE_THICKNESS:.9g} '
                f'{0.5 * FENCE_HEIGHT:.9g}" pos="{c[0]:.9g} {c[1]:.9g} {0.5 * FENCE_HEIGHT:.9g}" '
                f'euler="0 0 {yaw:.12g}" contype="0" conaffinity="0" mass="0"/>')

    def _xml(self, fences, W, s) -> str:
        z0, z1 = SUPPORT_RADIUS, SUPPORT_RADIUS + THICKNESS
        solref, solimp = _fmt(SOLREF), _fmt(SOLIMP)
        meshes, piece_geoms = [], []
        for k, p in enumerate(self.pieces):
            q = p * s
            verts = np.vstack([np.column_stack([q, np.full(len(q), z0)]), np.column_stack([q, np.full(len(q), z1)])])
            meshes.append(f'<mesh name="piece{k}" vertex="{_fmt(verts)}"/>')
            piece_geoms.append(f'      <geom name="piece{k}" type="mesh" mesh="piece{k}" contype="0" '
                               'conaffinity="0" mass="0"/>')
        hull = (np.asarray(self.part.hull, float) - self.part.com) * s
        sup = _support_points(hull, "vertices")
        inertia = _slab_inertia(self.part, s, PART_MASS, THICKNESS)
        spheres = [f'      <geom name="s{i}" type="sphere" size="{SUPPORT_RADIUS}" pos="{_fmt(p)} {SUPPORT_RADIUS}"'
                   ' contype="0" conaffinity="0" mass="0"/>' for i, p in enumerate(sup)]
        boxes, faces = [], []
        for i, f in enumerate(fences):
            for j, (a, b, n) in enumerate(_segments(f)):
                boxes.append(self._box(f"f{i}_{j}", a * s, b * s, n))
                faces.append((f"f{i}_{j}", n))
        x0, x1 = self.x_range[0] * s, self.x_range[1] * s
        for name, sgn in (("edge_left", 1.0), ("edge_right", -1.0)):
            a, b = np.array([x0, sgn * 0.5 * W * s]), np.array([x1, sgn * 0.5 * W * s])
            n = np.array([0.0, -sgn])
            boxes.append(self._box(name, a, b, n))
            faces.append((name, n))
        pairs, self._pair_normals = [], []
        for k in range(len(self.pieces)):
            for name, n in faces:
                fr = _pair_friction(n, 1.0)
                pairs.append(f'    <pair name="{name}-p{k}" geom1="{name}" geom2="piece{k}" condim="3" '
                             f'friction="{fr[0]:g} {fr[1]:g} 0 0 0" solref="{solref}" solimp="{solimp}"/>')
                self._pair_normals.append((f"{name}-p{k}", (float(n[0]), float(n[1]))))
        pairs += [f'    <pair geom1="table" geom2="s{i}" condim="3" friction="{TABLE_MU} {TABLE_MU} 0 0 0"'
                  f' solref="{solref}" solimp="{solimp}"/>' for i in range(len(sup))]
        half = 0.5 * (x1 - x0) + 1.0
        cx = 0.5 * (x0 + x1)
        nl = "\n"
        return f"""
<mujoco model="feederplan-belt">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="{TIMESTEP}" cone="elliptic" noslip_iterations="{NOSLIP_ITERATIONS}" gravity="0 0 -9.81"/>
  <asset>
    {nl.join(meshes)}
  </asset>
  <worldbody>
    <geom name="table" type="plane" pos="{cx:.9g} 0 0" size="{half:.9g} {half:.9g} 0.01" contype="0" conaffinity="0"/>
    <body name="fences" pos="0 0 0">
      <joint name="belt" type="slide" axis="1 0 0" damping="0"/>
      <inertial pos="0 0 0.01" mass="{FENCE_MASS}" diaginertia="1 1 1"/>
{nl.join(boxes)}
    </body>
    <body name="part" pos="0 0 0">
      <freejoint name="part"/>
      <inertial pos="0 0 {0.5 * (z0 + z1)}" mass="{PART_MASS}" fullinertia="{_fmt(inertia)}"/>
{nl.join(piece_geoms)}
{nl.join(spheres)}
    </body>
  </worldbody>
  <contact>
{nl.join(pairs)}
  </contact>
</mujoco>
"""


def _layout_key(plan) -> tuple:
    return (float(plan.belt_width), tuple((st.side, round(float(st.beta), 12), round(float(st.drawn_length), 12),
                                           bool(getattr(st, "tail", False))) for st in plan.steps))


@functools.lru_cache(maxsize=8)
def _cached_belt_rig(part: Part, key: tuple, plan_ref) -> BeltRig:
    return BeltRig(part, plan_ref.plan)


class _PlanRef:
    """Hashes a plan by its layout, so that rigs are cached per (part, layout)."""

    def __init__(self, plan):
        self.plan = plan
        self.key = _layout_key(plan)

    def __hash__(self):
        return hash(self.key)

    def __eq__(self, other):
        return isinstance(other, _PlanRef) and other.key == self.key


def make_belt_rig(part: Part, plan) -> BeltRig:
    """The (cached) belt rig of ``plan``'s layout for ``part``.

    Raises
    ------
    SimulationUnavailable
        MuJoCo is not installed.
    FeederplanError
        ``plan`` is not a conveyor design (no fence sides and angles).
    """
    if not plan.steps or not all(hasattr(st, "beta") and hasattr(st, "side") for st in plan.steps):
        raise FeederplanError(f"plan: expected a conveyor design, got a {plan.model!r} plan")
    ref = _PlanRef(plan)
    return _cached_belt_rig(part, ref.key, ref)


# ---------------------------------------------------------------------------
# Results
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class FenceRecord:
    """What one fence did in one start (radians; orientations relative to this fence unless named world).

    Attributes
    ----------
    index : int
    touched : bool
        The part touched the fence.
    first_contact, last_contact : float
        Times (s, from the start of the belt's motion) of the first and last contact (NaN if untouched).
    at_tip : float
        Orientation when the part's leading point along the fence reaches its end (the straight
        section's tip; the last contact before it if the part left earlier).
    at_end : float
        Orientation when contact with the fence (and its tail) ends.
    at_next : float
        Orientation when the part first touches the next fence (at the exit, for the last fence).
    departure : float
        Signed rotation from ``at_tip`` to ``at_next`` (unwrapped).
    still : bool
        The orientation changed less than ``STILL_ANGLE`` over the last ``STILL_SLIDE`` part sizes
        of sliding before the tip.
    finished : bool
        ``still`` and ``at_tip`` is one of the orientations the plan allows after this fence.
    """

    index: int
    touched: bool
    first_contact: float
    last_contact: float
    at_tip: float
    at_end: float
    at_next: float
    departure: float
    still: bool
    finished: bool

    def to_dict(self) -> dict:
        return {"fence": self.index + 1, "touched": self.touched,
                "first_contact_s": None if not self.touched else round(self.first_contact, 4),
                "last_contact_s": None if not self.touched else round(self.last_contact, 4),
                "at_tip_deg": _deg(wrap(self.at_tip)) if self.touched else None,
                "at_end_deg": _deg(wrap(self.at_end)) if self.touched else None,
                "at_next_deg": _deg(wrap(self.at_next)) if math.isfinite(self.at_next) else None,
                "departure_rotation_deg": _deg(self.departure), "still": self.still, "finished": self.finished}


@dataclass(frozen=True, eq=False)
class BeltRun:
    """One start of a design on the belt rig.

    Attributes
    ----------
    start_orientation : float
        World orientation at the start (radians).
    start_y : float
        Lateral position of the centre of mass at the start (part units).
    mu : float
    fences : tuple of FenceRecord
    final : float
        Orientation at the last fence's tip relative to it (NaN if the part never reached it); for
        a last fence with a curved tail, the exit orientation relative to the frame the plan says
        the tail leaves the part in (``exit_offset``).
    target : float
        The plan's final orientation.
    period : float
    error : float
        |final - target| modulo the period (inf without a final).
    matched : bool
        ``error <= tol``.
    exited : bool
        The part passed the exit line (else it jammed or the time ran out).
    exit_orientation : float
        World orientation at the exit (radians, [0, 2 pi); NaN if it did not exit).
    exit_y : float
        Lateral position at the exit (part units; NaN if it did not exit).
    poses : ndarray (n, 4)
        Recorded (time s, x, y, yaw) of the centre of mass in the layout's frame (part units; yaw unwrapped).
    belt : ndarray (n,)
        Distance the belt has moved (part units) at the same times.
    cpu_time : float
    """

    start_orientation: float
    start_y: float
    mu: float
    fences: tuple
    final: float
    target: float
    period: float
    error: float
    matched: bool
    exited: bool
    exit_orientation: float
    exit_y: float
    tol: float = MATCH_TOL
    poses: np.ndarray = field(default=None, repr=False)
    belt: np.ndarray = field(default=None, repr=False)
    cpu_time: float = 0.0

    def to_dict(self) -> dict:
        return {"start_deg": _deg(self.start_orientation), "start_y": round(self.start_y, 6), "mu": self.mu,
                "final_deg": _deg(self.final), "target_deg": _deg(self.target), "error_deg": _deg(self.error),
                "matched": self.matched, "exited": self.exited,
                "exit_orientation_deg": _deg(self.exit_orientation),
                "exit_y": None if not math.isfinite(self.exit_y) else round(self.exit_y, 6),
                "cpu_seconds": round(self.cpu_time, 3), "fences": [f.to_dict() for f in self.fences]}


def _stats(values) -> dict:
    v = np.asarray([x for x in values if math.isfinite(x)], float)
    if not len(v):
        return {"median": None, "min": None, "max": None, "spread": None}
    return {"median": float(np.median(v)), "min": float(v.min()), "max": float(v.max()),
            "spread": float(v.max() - v.min())}


def _round(d: dict, k: int = 4) -> dict:
    return {key: (None if v is None else round(v, k)) for key, v in d.items()}


@dataclass(frozen=True, eq=False)
class BeltReport(Outcomes):
    """A design run on the belt rig from many starts.

    Attributes
    ----------
    part_name : str
    starts, seed : int
    mu : tuple of float
        Fence friction values, cycled through across the starts.
    speed : float
        Belt speed (m/s).
    runs : tuple of BeltRun
    planned_exit : float
        The world orientation the plan promises after the last fence (radians, with its tail's turn).
    period : float
    tol : float
    cpu_time, wall_time : float
    """

    part_name: str
    starts: int
    mu: tuple
    seed: int
    speed: float
    runs: tuple
    planned_exit: float
    period: float
    belt_width: float
    units: str = ""
    tol: float = MATCH_TOL
    cpu_time: float = 0.0
    wall_time: float = 0.0

    @property
    def n_fences(self) -> int:
        return len(self.runs[0].fences) if self.runs else 0

    def departure(self, i: int) -> np.ndarray:
        """|departure rotation| (radians) of fence ``i`` over the starts that reached its tip."""
        return np.array([abs(r.fences[i].departure) for r in self.runs if math.isfinite(r.fences[i].departure)])

    def finished_fraction(self, i: int) -> float:
        return sum(1 for r in self.runs if r.fences[i].finished) / len(self.runs) if self.runs else 0.0

    def exit_deviation(self) -> np.ndarray:
        """Exit world orientation minus the planned one (radians, reduced to (-period/2, period/2])."""
        out = []
        for r in self.runs:
            if r.exited:
                d = (r.exit_orientation - self.planned_exit) % self.period
                out.append(d - self.period if d > 0.5 * self.period else d)
        return np.array(out)

    @property
    def cpu_per_start(self) -> float:
        return self.cpu_time / len(self.runs) if self.runs else 0.0

    def to_dict(self, runs: bool = True) -> dict:
        """A JSON-ready description (degrees, part units)."""
        fences = []
        for i in range(self.n_fences):
            dep = np.degrees(self.departure(i))
            med = None if not len(dep) else round(float(np.median(dep)), 4)
            fences.append({"fence": i + 1,
                           "departure_rotation_deg": {"median": med,
                                                      "max": None if not len(dep) else round(float(dep.max()), 4)},
                           "finished_fraction": self.finished_fraction(i),
                           "touched_fraction": sum(1 for r in self.runs if r.fences[i].touched) / len(self.runs)})
        dev = self.exit_deviation()
        ori = _stats(np.degrees(dev))
        ori = {k: (None if v is None else v + (0.0 if k == "spread" else float(np.degrees(self.planned_exit))))
               for k, v in ori.items()}
        d = {"rig": "belt", "part": self.part_name, "starts": self.starts, "mu": [float(m) for m in self.mu],
             "seed": self.seed, "belt_speed_m_s": self.speed, "belt_width": self.belt_width, "units": self.units,
             "successes": self.successes, "success_fraction": self.success_fraction,
             "match_tol_deg": _deg(self.tol), "fences": fences,
             "exit": {"exited_fraction": sum(1 for r in self.runs if r.exited) / len(self.runs),
                      "planned_deg": _deg(self.planned_exit),
                      "orientation_deg": _round(ori),
                      "lateral": _round(_stats([r.exit_y for r in self.runs]))},
             "cpu_seconds": round(self.cpu_time, 3), "cpu_seconds_per_start": round(self.cpu_per_start, 3),
             "wall_seconds": round(self.wall_time, 3), "simulator": belt_settings(self.speed)}
        if runs:
            d["runs"] = [r.to_dict() for r in self.runs]
        return d


def belt_settings(speed: float) -> dict:
    """The belt rig's simulator settings (for JSON)."""
    return {"engine": "mujoco", "timestep_s": TIMESTEP, "belt_speed_m_s": speed, "part_size_m": PART_SIZE,
            "part_mass_kg": PART_MASS, "table_mu": TABLE_MU, "solref": list(SOLREF), "solimp": list(SOLIMP),
            "noslip_iterations": NOSLIP_ITERATIONS, "cone": "elliptic", "fence_thickness_m": FENCE_THICKNESS,
            "part_collision": "convex pieces of the true outline"}


# ---------------------------------------------------------------------------
# One start
# ---------------------------------------------------------------------------

def _fence_records(rig: BeltRig, plan, poses: np.ndarray, touch: np.ndarray, exit_yaw: float) -> list:
    """Per-fence records from the recorded poses and the per-sample fence contacts (bit i: fence i)."""
    size = rig.part.size
    period = rig.part.period
    t, x, y, yaw = poses.T
    com = np.column_stack([x, y])
    out = []
    n = len(rig.fences)
    firsts = []
    for i in range(n):
        idx = np.flatnonzero(touch & (1 << i))
        firsts.append(int(idx[0]) if len(idx) else None)
    for i, (f, st) in enumerate(zip(rig.fences, plan.steps)):
        idx = np.flatnonzero(touch & (1 << i))
        off = float(st.offset)
        if not len(idx):
            out.append(FenceRecord(i, False, math.nan, math.nan, math.nan, math.nan, math.nan, math.nan,
                                   False, False))
            continue
        k0, k1 = int(idx[0]), int(idx[-1])
        d = np.asarray(f["d"], float)
        s = (com - f["start"]) @ d                       # the centre of mass along the fence
        # the part's leading point along the fence, at each sample's orientation
        c, sn = np.cos(yaw), np.sin(yaw)
        bx, by = rig.reach[:, 0], rig.reach[:, 1]
        lead = np.max(np.outer(c, bx * d[0] + by * d[1]) + np.outer(sn, by * d[0] * -1.0 + bx * d[1]), axis=1)
        in_contact = idx
        past = in_contact[s[in_contact] + lead[in_contact] >= f["length"]]
        k_tip = int(past[0]) if len(past) else k1
        window = in_contact[(in_contact <= k_tip) & (s[in_contact] >= s[k_tip] - STILL_SLIDE * size)]
        still = bool(len(window) >= 2 and np.ptp(yaw[window]) < STILL_ANGLE
                     and s[k_tip] - s[window[0]] >= 0.5 * STILL_SLIDE * size)
        nxt = firsts[i + 1] if i + 1 < n else None
        if i + 1 < n:
            yaw_next = yaw[nxt] if nxt is not None else math.nan
        else:
            yaw_next = exit_yaw
        at_tip = float(yaw[k_tip] - off)
        possible = tuple(float(v) for v in st.orientations)
        ok = any(_mod_distance(at_tip, v, period) <= MATCH_TOL for v in possible)
        out.append(FenceRecord(i, True, float(t[k0]), float(t[k1]), at_tip, float(yaw[k1] - off),
                               float(yaw_next - off), float(yaw_next - yaw[k_tip]), still, bool(still and ok)))
    return out


def run_belt(part: Part, plan, mu: float, omega0: float, y0: float, *, rig: Optional[BeltRig] = None,
             speed: float = BELT_SPEED, tol: float = MATCH_TOL, record_every: float = BELT_RECORD_EVERY,
             keep_poses: bool = True) -> BeltRun:
    """Run the whole design once: the part starts at rest at world orientation ``omega0`` and lateral
    position ``y0`` (part units), upstream of the first fence, and the belt carries it out.

    Parameters
    ----------
    part : Part
    plan : Plan
        A conveyor design (``plan.steps`` are ConveyorStep s; ``plan.belt_width``).
    mu : float
        Fence/part friction (the edges get the same).
    omega0, y0 : float
        Start (radians, part units).
    rig : BeltRig, optional
        Default: the cached rig of the plan's layout.
    speed : float
        Belt speed (m/s).
    tol : float
        Match tolerance (radians, modulo the symmetry period).
    record_every : float
        Pose recording interval (s); contacts are read after every ``IMPOSE_EVERY`` steps whatever it is.
    keep_poses : bool
        Keep the recorded poses in the result (for a movie).

    Returns
    -------
    BeltRun
    """
    mujoco = require_mujoco()
    if not (speed > 0 and math.isfinite(speed)):
        raise FeederplanError(f"speed: expected a belt speed > 0 m/s, got {speed!r}")
    cpu0 = time.process_time()
    rig = rig if rig is not None else make_belt_rig(part, plan)
    m = _episode_model(rig, mu)
    d = mujoco.MjData(m)
    s = rig.scale
    qp, sq, sv = rig.part_qpos, rig.slide_qpos, rig.slide_dof
    d.qpos[qp:qp + 3] = (rig.start_x * s, y0 * s, 0.0)
    d.qpos[qp + 3:qp + 7] = (math.cos(0.5 * omega0), 0.0, 0.0, math.sin(0.5 * omega0))
    d.qvel[:] = 0.0
    mujoco.mj_forward(m, d)
    dt = m.opt.timestep
    for _ in range(0, max(1, int(round(REST_TIME / dt))), IMPOSE_EVERY):
        d.qpos[sq] = 0.0
        d.qvel[sv] = 0.0
        mujoco.mj_step(m, d, nstep=IMPOSE_EVERY)
    yaw = float(omega0)
    last = quat_yaw(d.qpos[qp + 3:qp + 7])
    yaw += angle_diff(last, omega0)
    t0 = d.time
    inv = 1.0 / s
    size = part.size
    fence_of = rig.fence_of_geom
    every = max(1, int(round(record_every / (IMPOSE_EVERY * dt))))
    path_len = (rig.exit_x - rig.start_x) * s
    theta = math.atan(max(float(mu), 0.0))
    slides = sum(f["length"] * s / max(math.cos(float(st.beta) + theta) / math.cos(theta), 0.01)
                 for f, st in zip(rig.fences, plan.steps))
    t_max = 2.0 * (path_len + slides) / speed + 1.0
    jam_dt = JAM_TRAVEL * size * s / speed
    rows, touch, belt = [], [], []
    hist_t, hist_x = [], []
    exited = False
    k = 0
    while True:
        tt = d.time - t0
        d.qpos[sq] = -speed * tt
        d.qvel[sv] = -speed
        mujoco.mj_step(m, d, nstep=IMPOSE_EVERY)
        now = quat_yaw(d.qpos[qp + 3:qp + 7])
        yaw += angle_diff(now, last)
        last = now
        tt = d.time - t0
        q = float(d.qpos[sq])
        x, y = (float(d.qpos[qp]) - q) * inv, float(d.qpos[qp + 1]) * inv
        mask = 0
        if d.ncon:
            for g in np.unique(fence_of[d.contact.geom[:d.ncon]]):
                if g >= 0:
                    mask |= 1 << int(g)
        if mask or k % every == 0 or x >= rig.exit_x:
            rows.append((tt, x, y, yaw))
            touch.append(mask)
            belt.append(-q * inv)
        k += 1
        if x >= rig.exit_x:
            exited = True
            break
        if tt > t_max:
            break
        hist_t.append(tt)
        hist_x.append(x)
        if tt > jam_dt and k % 50 == 0:
            j = int(np.searchsorted(hist_t, tt - jam_dt))
            if x - hist_x[j] < JAM_ADVANCE * size:
                break
    poses = np.array(rows)
    touch = np.array(touch, dtype=np.int64)
    exit_yaw = float(yaw) if exited else math.nan
    records = _fence_records(rig, plan, poses, touch, exit_yaw)
    last = plan.steps[-1]
    if getattr(last, "tail", False):
        # a tail turns the part on: it is judged where it leaves the tail, in the frame the plan says
        # it leaves in (within TAIL_END / 2 of where it does)
        final = float(exit_yaw - last.exit_offset) if exited else math.nan
    else:
        final = records[-1].at_tip if records[-1].touched else math.nan
    period = part.period
    err = _mod_distance(final, float(plan.final), period) if math.isfinite(final) else math.inf
    return BeltRun(start_orientation=float(omega0), start_y=float(y0), mu=float(mu), fences=tuple(records),
                   final=float(wrap(final)) if math.isfinite(final) else math.nan, target=float(plan.final),
                   period=period, error=float(err), matched=bool(err <= tol), exited=exited,
                   exit_orientation=float(wrap(exit_yaw)) if exited else math.nan,
                   exit_y=float(poses[-1, 2]) if exited else math.nan, tol=tol,
                   poses=poses if keep_poses else None, belt=np.array(belt) if keep_poses else None,
                   cpu_time=time.process_time() - cpu0)


def _episode_model(rig: BeltRig, mu: float):
    """A copy of the rig's model with fence friction ``mu`` on every fence and edge pair."""
    import copy

    if not (mu >= 0 and math.isfinite(mu)):
        raise FeederplanError(f"mu: expected a finite friction coefficient >= 0, got {mu!r}")
    m = copy.copy(rig.model)
    for pair, normal in rig.pairs:
        m.pair_friction[pair, :2] = _pair_friction(normal, mu)
    return m


# ---------------------------------------------------------------------------
# Many starts
# ---------------------------------------------------------------------------

def belt_starts(rig: BeltRig, starts: int, seed: int) -> list:
    """``starts`` (world orientation, lateral y) pairs from ``np.random.default_rng(seed)``.

    Orientations are uniform on [0, 2 pi). The lateral position is uniform over the infeed lane the
    planner assumes (:data:`feederplan.planning.belt.INFEED`: the part of the belt on the first
    fence's side, as an infeed guide leaves it), less the part's radius from the belt's edge. The
    first k starts are the same for any ``starts >= k``.
    """
    from ..planning.belt import INFEED

    u = np.random.default_rng(seed).random((int(starts), 2))      # row i is start i, whatever ``starts``
    W = rig.belt_width
    sgn = 1.0 if rig.plan.steps[0].side == "left" else -1.0       # the first fence's edge
    near = max(0.5 * W - rig.radius, 0.0)                         # from the centre line to that edge
    far = 0.5 * W - INFEED * W                                    # the lane's other side
    return [(float(TWO_PI * a), float(sgn * (far + (near - far) * b))) for a, b in u]


def _run_one(part, plan, mu, omega0, y0, speed, tol, keep_poses):
    return run_belt(part, plan, mu, omega0, y0, speed=speed, tol=tol, keep_poses=keep_poses)


def _map(tasks: list, jobs: int, dask: Optional[str]) -> list:
    """Run ``_run_one(*task)`` for every task, in order: here, in ``jobs`` processes, or on a dask
    cluster (:func:`feederplan.backends.run_tasks`, the sweep's back-ends)."""
    from ..backends import run_tasks

    return run_tasks(_run_one, tasks, jobs=jobs, dask=dask)


def simulate_belt(part: Part, plan, *, starts: int = 20, mu=None, seed: int = 0, speed: float = BELT_SPEED,
                  jobs: int = 1, dask: Optional[str] = None, tol: float = MATCH_TOL,
                  keep_poses: bool = True) -> BeltReport:
    """Run a conveyor design on the belt rig from ``starts`` random starts.

    Parameters
    ----------
    part : Part
    plan : Plan
        A conveyor design.
    starts : int
        Starts (:func:`belt_starts`), independent of each other.
    mu : float or sequence of float, optional
        Fence friction values, cycled across the starts (default: the plan's, its ends and middle for a range).
    seed : int
    speed : float
        Belt speed (m/s).
    jobs : int
        Worker processes (1: here).
    dask : str, optional
        Address of a dask.distributed scheduler to run the starts on instead.
    tol : float
    keep_poses : bool
        Keep each run's poses (movies need them).

    Returns
    -------
    BeltReport

    Raises
    ------
    SimulationUnavailable
        MuJoCo is not installed.
    FeederplanError
        Bad counts, speed or friction; not a conveyor design.
    ConfigError
        ``dask`` given without dask.distributed, or its scheduler unreachable.
    """
    require_mujoco()
    if int(starts) != starts or starts < 1:
        raise FeederplanError(f"starts: expected a whole number >= 1, got {starts!r}")
    if int(jobs) != jobs or jobs < 1:
        raise FeederplanError(f"jobs: expected a whole number >= 1, got {jobs!r}")
    if not (speed > 0 and math.isfinite(speed)):
        raise FeederplanError(f"speed: expected a belt speed > 0 m/s, got {speed!r}")
    if mu is None:
        mus = tuple(float(v) for v in plan.friction.samples(3))
    else:
        mus = tuple(float(v) for v in np.atleast_1d(np.asarray(mu, dtype=float)))
    if not mus or any(not (math.isfinite(v) and v >= 0) for v in mus):
        raise FeederplanError(f"mu: expected friction values >= 0, got {mu!r}")
    rig = make_belt_rig(part, plan)
    pts = belt_starts(rig, starts, seed)
    tasks = [(part, plan, mus[i % len(mus)], a, b, float(speed), tol, keep_poses) for i, (a, b) in enumerate(pts)]
    wall0, cpu0 = time.perf_counter(), time.process_time()
    runs = _map(tasks, int(jobs), dask)
    cpu = time.process_time() - cpu0 if (jobs == 1 and dask is None) else sum(r.cpu_time for r in runs)
    planned = float(wrap(plan.feeder.world_orientation(plan)))
    return BeltReport(part_name=part.name, starts=int(starts), mu=mus, seed=int(seed), speed=float(speed),
                      runs=tuple(runs), planned_exit=planned, period=part.period, belt_width=rig.belt_width,
                      units=part.units, tol=tol, cpu_time=cpu, wall_time=time.perf_counter() - wall0)
