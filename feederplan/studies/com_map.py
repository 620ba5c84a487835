"""The centre of mass as a design parameter: plan length over a grid of centres of mass, and a plan's CoM region.

Where a part's centre of mass lies is often a choice (an insert, a counterweight, a
hole drilled to move it) or an uncertainty (porosity, a coating). Two studies:

* :func:`com_map` puts the centre of mass c at every point of an N x N grid over
  the part's **convex hull** (a concave part's c may lie outside its material, as a
  thin L's does, but never outside its hull: only grid points strictly inside the
  hull are cells) and plans each model there with the existing planner
  (:meth:`~feederplan.planning.model.FeederModel.search`: the shortest plan with the
  largest margin, for the tolerance class if one is given); no per-cell
  re-simulation is run, the search's length and margin are what the map needs.
  The result (:class:`ComMap`) also holds the **loci** where the push-stability
  diagram's topology changes (:func:`com_loci`), the plan at the part's own c, and
  the nearest c with the shortest plan and a margin (:meth:`ComMap.best`).
* :func:`com_region` finds the centres of mass for which one given plan, its steps
  as written, still takes every orientation to its final orientation
  (:class:`ComRegion`).

The critical loci of a polygon
------------------------------
Hull side i runs from a to b (anticlockwise), direction angle e_i
(:func:`feederplan.mechanics.vote.vote_curve`). While it lies flat, psi jumps from
psi_b = arg(c - b) - e_i down to psi_a = arg(c - a) - e_i, and between flat sides a
vertex pivots with slope +1: every psi_a is a local minimum of the vote curve and
every psi_b a local maximum, and there are no other extrema. The PSD's topology
changes where an extremum psi meets a friction-cone line, psi = pi/2 +- theta
(:mod:`feederplan.mechanics.critical`). For the vertex v (a or b) of side i that is

    arg(c - v) = e_i + pi/2 +- theta,

a ray from v at angle theta to either side of the side's inward normal
(e_i + pi/2, since the hull is anticlockwise). The part of that ray inside the hull
is a **locus**: a centre of mass on it has theta among its critical values, so
mu = tan(theta) is critical for it. At theta = 0 the two rays are the normal to the
side through v: there the side stops (or starts) holding the foot of c under a
normal push, and the normal push's stable orientations change. Plan lengths can
change only across loci (or where the symmetry changes, at isolated points); with
a tolerance class the changes lie within the class's bounds of them. A curved
outline's extrema move along curves, so no lines are drawn for it: each cell keeps
a topology signature instead (:attr:`ComMap.signature`, how many extrema lie below
and above each cone line) and :meth:`ComMap.topology_borders` gives the cell
borders where it changes.

The CoM region of a plan
------------------------
Rays are cast from the part's centre of mass in ``rays`` directions; along each
the plan is checked at steps of ``step`` x the part's size to the first centre of
mass where it fails or the ray leaves the hull, and that step is bisected to
``tol`` x the size. The polygon of the last points that hold is **star-shaped
about the centre of mass by construction**: it is exact along each ray (to the
bisection tolerance) and an approximation between rays, where the true region,
bounded by lines through hull vertices for a polygon, may be narrower at a corner
that no ray meets. The check at each point is the exact composition of the plan's
step functions (:func:`feederplan.planning.verify.prove_plan`) for polygon hulls,
and a re-simulation from stratified starts at sampled friction values
(:func:`feederplan.planning.verify.simulate`) for curved outlines, whose stable
orientations move with the centre of mass: a sampled check, said so in
:attr:`ComRegion.method`. The distance from the centre of mass to the polygon's
boundary is the largest centre-of-mass tolerance (``com_tolerance``) the plan
holds for, along the sampled rays.

Parallel runs
-------------
``jobs > 1`` spreads the cells (or rays) over worker processes, ``dask=ADDRESS``
over a dask.distributed cluster, as a friction sweep does
(:mod:`feederplan.backends`); results do not depend on where they ran.

References
----------
.. [1] M. T. Mason, "Mechanics and planning of manipulator pushing operations",
   IJRR 5(3), 1986 (the voting rule).
.. [2] R. C. Brost, "Automatic grasp planning in the presence of uncertainty",
   IJRR 7(1), 1988 (the push-stability diagram).
.. [3] The seed paper, sections 3.2-3.3 (critical friction, the extended PSD).
.. [4] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10, 1993.

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> from feederplan.mechanics.friction import Friction
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")
>>> m = com_map(rect, Friction(0.3), models=("push",), grid=4)
>>> int(m.inside.sum()), m.current["push"].length
(16, 2)
>>> sorted({r["length"] for r in m.rows()})     # off the centre the 2-fold symmetry is gone
[2, 3, 4]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Optional

import numpy as np

from ..backends import NoBar, Progress, backend_for, run_all
from ..errors import ConfigError, GeometryError, NoPlanError
from ..geometry.part import Part
from ..mechanics.friction import Friction
from ..mechanics.vote import TWO_PI, vote_curve, wrap
from ..planning.feeder import FeederSpec
from ..planning.model import deg, feeder_model
from ..tolerances import FINAL_TOL, INSIDE_TOL
from .friction_sweep import check_count, sweep_models
from .recommendation import MIN_MARGIN

__all__ = ["DEFAULT_GRID", "MAX_GRID", "REGION_RAYS", "REGION_STEP", "REGION_TOL", "REGION_STARTS",
           "TASKS_PER_WORKER", "ModelCell", "LocusLine", "BestCom", "ComMap", "ComRegion",
           "part_with_com", "com_grid", "com_loci", "com_map", "plan_holds", "com_region", "REPORT_GRID", "PartKnobs",
           "sweep_knobs"]

#: Grid points per side of a CoM map.
DEFAULT_GRID = 30
#: The largest grid a map takes (a 200 x 200 map plans up to 40,000 cells per model).
MAX_GRID = 200
#: Directions of the rays of a CoM region.
REGION_RAYS = 72
#: The step along a ray, as a fraction of the part's size.
REGION_STEP = 1.0 / 64.0
#: The bisection's end, as a fraction of the part's size.
REGION_TOL = 1e-4
#: Initial orientations of the sampled check of a curved outline's plan at one centre of mass.
REGION_STARTS = 2000
#: Friction values of that check across a range.
REGION_MU = 5
#: Tasks per worker (cells or rays), for a balanced end.
TASKS_PER_WORKER = 4


def part_with_com(part: Part, com) -> Part:
    """``part`` with its centre of mass at ``com`` (the part's units), symmetry recomputed.

    The outline, holes, hull and exact curves were validated when ``part``
    was made and do not depend on the centre of mass, so they are kept (not
    validated again, which would cost more than a cell's plan); the centre
    of mass is checked by :func:`~feederplan.geometry.part.make_part`'s rule
    (strictly inside the hull) and the symmetry recomputed as it does. The
    result equals ``make_part(outline, holes=holes, com=com)`` for a polygon
    (the tests check it). A moved centre of mass usually breaks the part's
    symmetry: that is the physics, the fence tells the orientations apart again.

    Raises
    ------
    GeometryError
        ``com`` not strictly inside the convex hull.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> part_with_com(rect, [1.0, 0.5]).symmetry, part_with_com(rect, [0.5, 0.5]).symmetry
    (2, 1)
    >>> try:
    ...     part_with_com(rect, [3.0, 0.5])
    ... except GeometryError as err:
    ...     print(str(err).replace("(physically possible), ", "(physically possible),\\n"))
    com: expected a centre of mass strictly inside the convex hull (physically possible),
    got [3, 0.5]
    """
    from ..geometry import part as geometry_part

    c = np.asarray(com, dtype=float)
    if c.shape != (2,) or not np.all(np.isfinite(c)) or not _inside_hull(part, c[None, :])[0]:
        raise GeometryError("com: expected a centre of mass strictly inside the convex hull (physically possible), "
                            f"got [{c[0]:.6g}, {c[1]:.6g}]")
    k = geometry_part._rotational_symmetry(part.hull, c, part.size)
    k_out = geometry_part._outline_symmetry(part.polygon(), c, k) if k > 1 else 1
    return replace(part, com=c, com_given=True, symmetry=int(k), outline_symmetry=int(k_out))


def _inside_hull(part: Part, points: np.ndarray, tol: float = INSIDE_TOL) -> np.ndarray:
    """Which points lie strictly inside the hull, farther than ``tol`` x size from its boundary
    (the rule :func:`make_part` applies to a centre of mass)."""
    a = part.hull
    d = np.roll(a, -1, axis=0) - a
    length = np.hypot(d[:, 0], d[:, 1])
    # signed distance to each side's line, positive inside (the hull is anticlockwise)
    rel = points[:, None, :] - a[None, :, :]
    dist = (d[None, :, 0] * rel[..., 1] - d[None, :, 1] * rel[..., 0]) / length[None, :]
    return np.all(dist > tol * part.size, axis=1)


def com_grid(part: Part, n: int) -> tuple:
    """(x, y, inside): the centres of an n x n grid of cells over the hull's bounding box.

    ``x`` and ``y`` (shape (n,), the part's units) are the cell centres,
    ``inside[j, i]`` (shape (n, n)) says whether (x[i], y[j]) lies strictly
    inside the convex hull: only those points are cells of a map.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> x, y, inside = com_grid(make_part([[0, 0], [2, 0], [0, 2]]), 2)
    >>> x.tolist(), y.tolist(), inside.tolist()
    ([0.5, 1.5], [0.5, 1.5], [[True, False], [False, False]])
    """
    lo, hi = part.hull.min(axis=0), part.hull.max(axis=0)
    x = lo[0] + (np.arange(n) + 0.5) * (hi[0] - lo[0]) / n
    y = lo[1] + (np.arange(n) + 0.5) * (hi[1] - lo[1]) / n
    X, Y = np.meshgrid(x, y)
    inside = _inside_hull(part, np.column_stack([X.ravel(), Y.ravel()])).reshape(n, n)
    return x, y, inside


@dataclass(frozen=True)
class ModelCell:
    """One model's plan at one centre of mass.

    Attributes
    ----------
    length : int or None
        The shortest plan's length (None: no plan; 0: nothing to orient).
    margin : float
        Its margin (radians): the smallest step margin after the first step,
        inf for a one-step plan, NaN without a plan.
    direction_margin : float
        How far a push direction may be off (radians; inf when no push can
        change a stable orientation, NaN without a plan).
    reason : str or None
        Why there is no plan (the planner's message).
    """

    length: Optional[int]
    margin: float = math.nan
    direction_margin: float = math.nan
    reason: Optional[str] = None

    @property
    def safety(self) -> float:
        """The smaller of the two margins (radians; NaN without a plan): what ``--min-margin`` bounds."""
        return min(self.margin, self.direction_margin) if self.length is not None else math.nan

    def to_dict(self) -> dict:
        """``{"length", "margin_deg", "direction_margin_deg"}`` (+ ``"reason"``), degrees, null for infinite."""
        d = {"length": self.length,
             "margin_deg": deg(self.margin) if self.length is not None else None,
             "direction_margin_deg": deg(self.direction_margin) if self.length is not None else None}
        if self.reason is not None:
            d["reason"] = self.reason
        return d


@dataclass(frozen=True)
class LocusLine:
    """A critical locus of a polygon: centres of mass for which mu = tan(theta) is critical.

    Attributes
    ----------
    vertex : int
        The hull vertex the locus starts at (``part.hull[vertex]``).
    side : int
        The hull side (``part.hull_edges()[side]``) whose corner psi meets the cone line.
    end : {"a", "b"}
        Which end of the side the vertex is (a: its start, psi_a a minimum; b: its end, psi_b a maximum).
    theta : float
        The friction-cone half-angle (radians); 0 for the normal push's locus.
    sign : int
        +1: psi = pi/2 + theta (the left cone line), -1: pi/2 - theta (the right one); 0 for theta = 0.
    start, stop : ndarray, shape (2,)
        The segment of the locus inside the hull (the part's units): from the vertex to where it leaves.
    """

    vertex: int
    side: int
    end: str
    theta: float
    sign: int
    start: np.ndarray
    stop: np.ndarray

    @property
    def kind(self) -> str:
        """``"cone"`` (a friction-cone line) or ``"normal"`` (theta = 0)."""
        return "normal" if self.sign == 0 else "cone"

    def to_dict(self) -> dict:
        return {"vertex": self.vertex, "side": self.side, "end": self.end, "kind": self.kind,
                "theta_deg": deg(self.theta), "sign": self.sign,
                "segment": [[float(v) for v in self.start], [float(v) for v in self.stop]]}


def _ray_exit(part: Part, origin: np.ndarray, direction: np.ndarray) -> float:
    """How far (the part's units) the ray origin + t * direction (unit) runs inside the convex hull."""
    a = part.hull
    d = np.roll(a, -1, axis=0) - a
    normal = np.column_stack([d[:, 1], -d[:, 0]])          # outward (the hull is anticlockwise)
    normal /= np.hypot(normal[:, 0], normal[:, 1])[:, None]
    gap = np.einsum("ij,ij->i", a - origin, normal)        # >= 0 for a point inside
    speed = normal @ direction
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(speed > 1e-15, gap / speed, np.inf)
    return float(np.min(t))


def com_loci(part: Part, thetas, *, normal: bool = True) -> tuple:
    """The critical loci of a polygon hull for the friction-cone half-angles ``thetas`` (radians).

    For every hull side i (a -> b, direction e_i) and each of its ends v, the
    rays from v at angle e_i + pi/2 +- theta, clipped to the hull (see the
    module docstring for the derivation from the vote curve's conventions);
    with ``normal`` also the normals, theta = 0. Rays that leave the hull at
    once (the hull's corner at v is sharper) or run along its boundary (the
    normal at a right-angled corner) are dropped: no centre of mass lies on them.

    Returns
    -------
    tuple of LocusLine

    Raises
    ------
    ConfigError
        A curved outline: its loci are not lines (use the map's signature).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> loci = com_loci(rect, [np.arctan(0.5)])
    >>> len([l for l in loci if l.kind == "normal"]), len([l for l in loci if l.kind == "cone"])  # normals on sides
    (0, 8)
    >>> l = next(l for l in loci if l.kind == "cone" and l.vertex == 0 and l.side == 0)
    >>> l.start.tolist(), np.round(l.stop, 9).tolist()      # psi_a = 90 - 26.57 deg: from (0, 0) to the top side
    ([0.0, 0.0], [0.5, 1.0])
    """
    if part.curved:
        raise ConfigError("loci: a curved outline's critical loci are not lines (see ComMap.topology_borders)")
    a = part.hull
    h = len(a)
    e = np.arctan2(*(np.roll(a, -1, axis=0) - a)[:, ::-1].T)
    angles = []
    for th in sorted({float(t) for t in thetas}):
        if th > 0:
            angles += [(th, +1), (th, -1)]
    if normal:
        angles.append((0.0, 0))
    out = []
    for i in range(h):
        for end, v in (("a", i), ("b", (i + 1) % h)):
            for th, sign in angles:
                ang = e[i] + 0.5 * np.pi + sign * th
                d = np.array([np.cos(ang), np.sin(ang)])
                t = _ray_exit(part, a[v], d)
                if not np.isfinite(t) or t <= 1e-9 * part.size:
                    continue
                if not _inside_hull(part, (a[v] + 0.5 * t * d)[None, :])[0]:
                    continue        # along the hull's boundary (a right-angled corner's normal): no centre of mass
                out.append(LocusLine(vertex=int(v), side=int(i), end=end, theta=th, sign=sign,
                                     start=a[v].copy(), stop=a[v] + t * d))
    return tuple(out)


def _signature(vote, thetas) -> tuple:
    """The PSD's topology at one centre of mass: the number of vote-curve extrema, and for each
    cone line how many extrema lie below pi/2 - theta and above pi/2 + theta."""
    ext = vote.extrema()
    sig = [len(ext)]
    for th in thetas:
        sig += [int(np.count_nonzero(ext < 0.5 * np.pi - th - 1e-12)),
                int(np.count_nonzero(ext > 0.5 * np.pi + th + 1e-12))]
    return tuple(sig)


def _plan_cell(tp, friction: Friction, spec: FeederSpec) -> ModelCell:
    """The shortest plan's length and margins for one model at one centre of mass (``tp``: the
    :class:`~feederplan.geometry.tolerance.TolerantPart` planned, shared by the models)."""
    model = spec.feeder
    if tp.nothing_to_orient:
        return ModelCell(0, math.inf, math.inf)
    bounds = None if tp.bounds.exact else tp.bounds
    try:
        s, _ = model.prepare(spec, friction, tp.part)
        found = model.search(tp.part, vote_curve(tp.part), friction, s, bounds=bounds)
    except (NoPlanError, ConfigError) as err:
        return ModelCell(None, reason=str(err))
    steps = found.steps
    margin = min((st.margin for st in steps[1:]), default=math.inf)
    dm = min((getattr(st, "direction_margin", math.inf) for st in steps), default=math.inf)
    return ModelCell(len(steps), float(margin), float(dm))


def _cells_task(part: Part, points: np.ndarray, specs: tuple, friction: Friction, tolerance, thetas) -> list:
    """A worker task: [(cells per model, signature)] for the centres of mass ``points`` (k, 2)."""
    from ..geometry.tolerance import tolerant_part

    out = []
    for c in points:
        cp = part_with_com(part, c)
        tp = tolerant_part(cp, tolerance)
        sig = _signature(vote_curve(cp), thetas)
        out.append((tuple(_plan_cell(tp, friction, s) for s in specs), sig))
    return out


@dataclass(frozen=True)
class BestCom:
    """The nearest centre of mass with the shortest plan of a model on the map.

    Attributes
    ----------
    com : ndarray, shape (2,)
        The centre of mass (the part's units): a grid point, or the part's own.
    cell : ModelCell
        Its plan's length and margins.
    distance : float
        From the part's centre of mass (the part's units).
    margin_met : bool
        False when no centre of mass on the map has the required margin: then
        ``com`` is the nearest one with the shortest plan, margin or not.
    """

    com: np.ndarray
    cell: ModelCell
    distance: float
    margin_met: bool

    def to_dict(self) -> dict:
        return {"com": [float(v) for v in self.com], **self.cell.to_dict(), "distance": float(self.distance),
                "margin_met": self.margin_met}


@dataclass(frozen=True, eq=False)
class ComMap:
    """Plan length and margin over a grid of centres of mass (:func:`com_map`).

    Arrays are indexed ``[j, i]``: row j is ``y[j]``, column i is ``x[i]``
    (as :func:`numpy.meshgrid` and ``pcolormesh`` take them).

    Attributes
    ----------
    part : Part
        The part as given (its own centre of mass).
    friction : Friction
    models : tuple of str
    x, y : ndarray, shape (n,)
        The grid's cell centres (the part's units).
    inside : ndarray of bool, shape (n, n)
        Grid points strictly inside the convex hull: the map's cells.
    cells : dict
        ``cells[model]`` is an (n, n) object array of :class:`ModelCell`
        (None outside the hull).
    signature : ndarray of object, shape (n, n)
        Each cell's PSD topology (a tuple: the number of vote-curve extrema,
        then per cone line the extrema below pi/2 - theta and above
        pi/2 + theta); None outside the hull.
    current : dict
        ``current[model]``: the :class:`ModelCell` at the part's own centre of mass.
    loci : tuple of LocusLine
        The critical loci at the friction's cone half-angles and of the normal
        push (polygons; empty for a curved outline).
    min_margin : float
        The margin (radians) :meth:`best` asks for.
    tolerance : Tolerance or None
        The tolerance class every cell was planned for (None: the drawing as exact).
    thetas : tuple of float
        The friction-cone half-angles of the loci and signatures (radians).
    """

    part: Part
    friction: Friction
    models: tuple
    x: np.ndarray
    y: np.ndarray
    inside: np.ndarray
    cells: dict
    signature: np.ndarray
    current: dict
    loci: tuple
    min_margin: float = MIN_MARGIN
    tolerance: object = None
    thetas: tuple = field(default=())

    @property
    def n(self) -> int:
        """Grid points per side."""
        return len(self.x)

    def length(self, model: str) -> np.ndarray:
        """(n, n) float array of plan lengths: NaN outside the hull and where no plan exists."""
        return np.array([[np.nan if c is None or c.length is None else c.length for c in row]
                         for row in self.cells[model]], dtype=float)

    def margin(self, model: str) -> np.ndarray:
        """(n, n) float array of plan margins (radians; inf for one-step plans, NaN without a plan)."""
        return np.array([[np.nan if c is None else c.margin for c in row] for row in self.cells[model]], dtype=float)

    def no_plan(self, model: str) -> np.ndarray:
        """(n, n) bool: cells inside the hull where the model has no plan."""
        return np.array([[c is not None and c.length is None for c in row] for row in self.cells[model]], dtype=bool)

    def best(self, model: str) -> Optional[BestCom]:
        """The nearest centre of mass (to the part's) with the model's shortest plan and the margin.

        Candidates are the cells and the part's own centre of mass. Among
        those whose plans keep :attr:`min_margin` (both the step margin and
        the direction margin), the shortest length wins, then the smallest
        distance to the part's centre of mass, then the larger margin. When
        none keeps the margin, every centre of mass with a plan is a
        candidate and ``margin_met`` is False. None when no plan exists anywhere.
        """
        cands = [(self.part.com, self.current[model])]
        for j, i in zip(*np.nonzero(self.inside)):
            cands.append((np.array([self.x[i], self.y[j]]), self.cells[model][j, i]))
        cands = [(c, cell) for c, cell in cands if cell.length is not None]
        if not cands:
            return None
        safe = [(c, cell) for c, cell in cands if cell.safety >= self.min_margin - 1e-12]
        met = bool(safe)
        pool = safe if met else cands
        com = self.part.com

        def key(item):
            c, cell = item
            return (cell.length, round(float(np.hypot(*(c - com))), 12), -cell.safety)

        c, cell = min(pool, key=key)
        return BestCom(np.asarray(c, dtype=float), cell, float(np.hypot(*(c - com))), met)

    def topology_borders(self) -> np.ndarray:
        """Segments (k, 2, 2) on the cell borders between neighbouring cells whose PSD topology
        (:attr:`signature`) differs: the contours of a curved outline's critical loci."""
        hx = 0.5 * (self.x[1] - self.x[0]) if self.n > 1 else 0.0
        hy = 0.5 * (self.y[1] - self.y[0]) if self.n > 1 else 0.0
        segs = []
        sig, ins = self.signature, self.inside
        for j in range(self.n):
            for i in range(self.n):
                if not ins[j, i]:
                    continue
                if i + 1 < self.n and ins[j, i + 1] and sig[j, i] != sig[j, i + 1]:
                    xm = self.x[i] + hx
                    segs.append([[xm, self.y[j] - hy], [xm, self.y[j] + hy]])
                if j + 1 < self.n and ins[j + 1, i] and sig[j, i] != sig[j + 1, i]:
                    ym = self.y[j] + hy
                    segs.append([[self.x[i] - hx, ym], [self.x[i] + hx, ym]])
        return np.array(segs, dtype=float).reshape(-1, 2, 2)

    def rows(self) -> list:
        """One dict per cell and model: ``{"com": [x, y], "model", "length", "margin_deg",
        "direction_margin_deg"}`` (+ ``"reason"`` without a plan), row by row of the grid."""
        out = []
        for j, i in zip(*np.nonzero(self.inside)):
            for m in self.models:
                out.append({"com": [float(self.x[i]), float(self.y[j])], "model": m,
                            **self.cells[m][j, i].to_dict()})
        return out

    def to_dict(self) -> dict:
        """The JSON form (degrees; see docs/com_map.md)."""
        best = {m: self.best(m) for m in self.models}
        tol = self.tolerance
        return {
            "part": self.part.name, "units": self.part.units, "mu": self.friction.to_json(),
            "models": list(self.models), "grid": self.n,
            "x": [float(v) for v in self.x], "y": [float(v) for v in self.y],
            "cells": int(self.inside.sum()),
            "tolerance": tol.to_dict() if tol is not None else {"outline": 0.0, "com": 0.0},
            "min_margin_deg": deg(self.min_margin),
            "rows": self.rows(),
            "current": {"com": [float(v) for v in self.part.com],
                        **{m: self.current[m].to_dict() for m in self.models}},
            "best": {m: (b.to_dict() if b is not None else None) for m, b in best.items()},
            "loci": [line.to_dict() for line in self.loci],
            "loci_method": ("exact lines through hull vertices" if not self.part.curved else
                            "cell borders where the PSD topology changes (curved outline)"),
        }


def _deal(n: int, workers: int) -> list:
    """Index arrays dealing n items round-robin to about TASKS_PER_WORKER tasks per worker (one task serially):
    neighbouring cells (or rays) cost alike, so dealing them out balances the workers."""
    k = 1 if workers == 1 else max(1, min(n, TASKS_PER_WORKER * workers))
    return [np.arange(t, n, k) for t in range(k) if t < n]


def _undeal(hands: list, results: list, n: int) -> list:
    """The results of :func:`_deal`'s tasks back in item order."""
    out = [None] * n
    for idx, res in zip(hands, results):
        for i, r in zip(idx, res):
            out[int(i)] = r
    return out


def _progress(total: int, progress: Optional[bool], label: str):
    """The progress bar of :mod:`~feederplan.studies.backends`, or none at all for ``progress=False``: tqdm
    then is not even made (its monitor thread would make later process pools start from a fork server)."""
    return NoBar() if progress is False else Progress(total, enabled=progress, label=label)


def _run_tasks(backend, tasks: list, progress: Optional[bool], label: str) -> list:
    """The tasks' results in order, on ``backend`` (closed afterwards), with a progress bar."""
    bar = _progress(len(tasks), progress, label)
    try:
        return run_all(backend, tasks, bar)
    finally:
        bar.close()
        backend.close()


def _thetas(friction: Friction) -> tuple:
    return tuple(sorted({friction.theta_lo, friction.theta_hi}))


def com_map(part: Part, friction: Friction, *, models=("push", "conveyor"), spec: Optional[FeederSpec] = None,
            grid: int = DEFAULT_GRID, tolerance=None, min_margin: float = MIN_MARGIN, jobs: int = 1,
            dask: Optional[str] = None, progress: Optional[bool] = None) -> ComMap:
    """Plan each model with the centre of mass at every point of a grid over the convex hull.

    Parameters
    ----------
    part : Part
        The part; its outline and hull stay, its centre of mass moves.
    friction : Friction
        One value or a range (every cell's plan works for the whole range).
    models : str or sequence of str
        Models (a choice of :func:`~feederplan.studies.friction_sweep.sweep_models`:
        ``"both"``, ``"all"``, a model or a sequence).
    spec : FeederSpec, optional
        The feeder settings (the part file's); the model is set per map panel.
    grid : int
        Grid points per side, from 2 to :data:`MAX_GRID`.
    tolerance : Tolerance, optional
        Plan every cell for this tolerance class about its centre of mass
        (as ``feederplan solve`` does); None: the drawing taken as exact.
    min_margin : float
        The margin (radians) of :meth:`ComMap.best` (1 deg by default, like the sweep's).
    jobs : int
        Worker processes (1: in this process).
    dask : str, optional
        Address of a dask.distributed scheduler to run on instead.
    progress : bool, optional
        A progress bar on stderr (default: when stderr is a terminal).

    Returns
    -------
    ComMap

    Raises
    ------
    ConfigError
        A bad grid, model, job count or margin; dask missing or unreachable.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")
    >>> m = com_map(rect, Friction(0.0), models="push", grid=3)
    >>> m.length("push").tolist()      # 2 pushes modulo 180 deg at the centre, 4 modulo 360 off it
    [[4.0, 4.0, 4.0], [4.0, 2.0, 4.0], [4.0, 4.0, 4.0]]
    >>> com_map(rect, Friction(0.0), grid=1)
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: --grid: expected a whole number from 2 to 200, got 1
    """
    if isinstance(grid, bool) or not isinstance(grid, (int, np.integer)) or not 2 <= grid <= MAX_GRID:
        raise ConfigError(f"--grid: expected a whole number from 2 to {MAX_GRID}, got {grid!r}")
    jobs = check_count(jobs, "--jobs", 1)
    if not (isinstance(min_margin, (int, float)) and 0 <= min_margin < math.pi):
        raise ConfigError(f"--min-margin: expected an angle from 0 to 180 deg, got {min_margin!r}")
    ms = sweep_models(models)
    spec = FeederSpec() if spec is None else spec
    specs = tuple(spec.with_model(m) for m in ms)
    if tolerance is not None and tolerance.exact:
        tolerance = None
    x, y, inside = com_grid(part, int(grid))
    J, I = np.nonzero(inside)
    points = np.column_stack([x[I], y[J]])
    thetas = _thetas(friction)
    backend, workers = backend_for(jobs, dask)
    hands = _deal(len(points), workers)
    tasks = [(_cells_task, (part, points[idx], specs, friction, tolerance, thetas)) for idx in hands]
    tasks.append((_cells_task, (part, part.com[None, :], specs, friction, tolerance, thetas)))
    done = _run_tasks(backend, tasks, progress, "com-map")
    results = _undeal(hands, done[:-1], len(points))
    (here, _), = done[-1]
    n = int(grid)
    cells = {m: np.full((n, n), None, dtype=object) for m in ms}
    signature = np.full((n, n), None, dtype=object)
    for (j, i), (per_model, sig) in zip(zip(J, I), results):
        for m, cell in zip(ms, per_model):
            cells[m][j, i] = cell
        signature[j, i] = sig
    loci = () if part.curved else com_loci(part, thetas)
    return ComMap(part=part, friction=friction, models=ms, x=x, y=y, inside=inside, cells=cells,
                  signature=signature, current=dict(zip(ms, here)), loci=loci, min_margin=float(min_margin),
                  tolerance=tolerance, thetas=thetas)


# -- the CoM region of a plan ------------------------------------------------------------------

def plan_holds(part: Part, model, steps, final: float, period: float, friction: Friction, *,
               n_starts: int = REGION_STARTS) -> bool:
    """Whether the plan's steps take every orientation of ``part`` to ``final`` (modulo ``period``).

    ``period`` is the plan's own (the final orientation is known modulo it);
    the part may be less symmetric than the plan's part (a moved centre of
    mass), so the steps are composed modulo the part's own period and every
    orientation left must be ``final`` modulo ``period``. Polygon hulls: the
    exact composition (:func:`~feederplan.planning.verify.prove_plan`);
    curved outlines: the re-simulation from ``n_starts`` stratified starts at
    :data:`REGION_MU` friction values across the range (sampled, not proved).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.planning.push import PushStep
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> plan = [PushStep(0.0, np.pi / 2, (np.pi / 2,) * 2), PushStep(np.pi / 4, np.pi / 2, (np.pi / 2,) * 2)]
    >>> plan_holds(rect, "push", plan, 0.0, np.pi, Friction(0.0)), plan_holds(rect, "push", plan[:1], 0.0, np.pi,
    ...                                                                        Friction(0.0))
    (True, False)
    """
    from ..planning.verify import prove_plan, simulate, stratified_starts

    model = feeder_model(model)
    vote = vote_curve(part)
    own = model.final_period(part, steps)
    if vote.exact:
        proof = prove_plan(vote, own, model, steps, final, friction, part=part)
        if len(proof.sets) < len(steps):
            return False
        left = np.asarray(proof.sets[-1], dtype=float)
    else:
        start = stratified_starts(n_starts)
        left = []
        for mu in friction.samples(REGION_MU):
            x, _ = simulate(vote, model, steps, float(mu), start, part=part)
            if np.any(np.isnan(x)):
                return False
            left.append(x)
        left = np.concatenate(left)
    if not len(left):
        return False
    d = np.abs(wrap(left - final + 0.5 * period, period) - 0.5 * period)
    return bool(np.all(d <= FINAL_TOL))


def _holds_at(part, c, model, steps, final, period, friction, n_starts) -> bool:
    try:
        cp = part_with_com(part, c)
    except GeometryError:          # the ray left the hull
        return False
    return plan_holds(cp, model, steps, final, period, friction, n_starts=n_starts)


def _rays_task(part, com, directions, model, steps, final, period, friction, step, tol, n_starts) -> list:
    """A worker task: (inner, outer) distances along each ray (the part's units)."""
    out = []
    h, eps = step * part.size, tol * part.size
    for ang in directions:
        d = np.array([math.cos(ang), math.sin(ang)])
        t_exit = _ray_exit(part, com, d)
        good, bad = 0.0, None
        t = h
        while t < t_exit:
            if not _holds_at(part, com + t * d, model, steps, final, period, friction, n_starts):
                bad = t
                break
            good = t
            t += h
        if bad is None:
            bad = t_exit
        while bad - good > eps:
            mid = 0.5 * (good + bad)
            if _holds_at(part, com + mid * d, model, steps, final, period, friction, n_starts):
                good = mid
            else:
                bad = mid
        out.append((good, bad))
    return out


@dataclass(frozen=True, eq=False)
class ComRegion:
    """The centres of mass for which a plan still orients the part (:func:`com_region`).

    Attributes
    ----------
    part : Part
        The part with its own centre of mass (the rays' origin).
    directions : ndarray, shape (k,)
        The rays' directions (radians, anticlockwise from +x).
    radii : ndarray, shape (k,)
        Along each ray, the farthest centre of mass found that holds the plan
        (the part's units).
    outer : ndarray, shape (k,)
        Along each ray, a centre of mass at most ``tol`` x size farther that
        fails (or lies on the hull's boundary).
    contains_current : bool
        The plan holds at the part's own centre of mass (else the region is empty).
    method : str
        How the region was found and each point checked, in words.
    proved : bool
        True when each point was checked by the exact composition (polygons).
    step, tol : float
        The ray step and bisection end (the part's units).
    """

    part: Part
    directions: np.ndarray
    radii: np.ndarray
    outer: np.ndarray
    contains_current: bool
    method: str
    proved: bool
    step: float
    tol: float

    @property
    def polygon(self) -> np.ndarray:
        """(k, 2): the region's vertices, anticlockwise (empty when the plan fails at the centre of mass)."""
        if not self.contains_current:
            return np.zeros((0, 2))
        u = np.column_stack([np.cos(self.directions), np.sin(self.directions)])
        return self.part.com + self.radii[:, None] * u

    @property
    def beyond(self) -> np.ndarray:
        """(k, 2): just beyond each vertex, a centre of mass where the plan fails (or the hull ends)."""
        u = np.column_stack([np.cos(self.directions), np.sin(self.directions)])
        return self.part.com + self.outer[:, None] * u

    @property
    def area(self) -> float:
        """The polygon's area (the part's units squared)."""
        p = self.polygon
        if len(p) < 3:
            return 0.0
        x, y = p[:, 0], p[:, 1]
        return float(0.5 * abs(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)))

    @property
    def com_tolerance(self) -> float:
        """The distance from the centre of mass to the polygon's boundary: the largest centre-of-mass
        tolerance the plan holds for, as far as the rays sampled it (0 when the plan fails there)."""
        p = self.polygon
        if len(p) < 3:
            return 0.0
        a, b = p, np.roll(p, -1, axis=0)
        d = b - a
        t = np.clip(np.einsum("ij,ij->i", self.part.com - a, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-300),
                    0.0, 1.0)
        return float(np.min(np.hypot(*(a + t[:, None] * d - self.part.com).T)))

    def to_dict(self) -> dict:
        """``{"polygon", "area", "contains_current", "com_tolerance", "method", "proved", "rays", ...}``."""
        return {"polygon": [[float(v) for v in p] for p in self.polygon], "area": self.area,
                "contains_current": self.contains_current, "com_tolerance": self.com_tolerance,
                "method": self.method, "proved": self.proved, "rays": int(len(self.directions)),
                "step": float(self.step), "tol": float(self.tol), "com": [float(v) for v in self.part.com]}


def com_region(part: Part, plan, *, rays: int = REGION_RAYS, step: float = REGION_STEP, tol: float = REGION_TOL,
               n_starts: int = REGION_STARTS, jobs: int = 1, dask: Optional[str] = None,
               progress: Optional[bool] = None) -> ComRegion:
    """The centres of mass for which ``plan``, its steps as written, still orients ``part``.

    Parameters
    ----------
    part : Part
        The part as drawn: its outline stays, its centre of mass moves; the
        rays start at its centre of mass.
    plan : Plan
        The plan (from :func:`~feederplan.planning.solver.solve`, or a plan
        file read back by :func:`feederplan.readwrite.plan_file.plan_from_dict`):
        its model, steps, final orientation, period and friction are used.
    rays : int
        Ray directions, evenly spaced (at least 8).
    step, tol : float
        The step along a ray and the bisection's end, fractions of the part's size.
    n_starts : int
        Starts of the sampled check (curved outlines only).
    jobs, dask, progress
        Where the rays run, as for :func:`com_map`.

    Returns
    -------
    ComRegion
        Star-shaped about the centre of mass by construction (see the module
        docstring, "The CoM region of a plan").

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.planning.solver import solve
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> r = com_region(rect, solve(rect, Friction(0.0), n_starts=1000), rays=8)
    >>> r.contains_current, r.proved, round(r.com_tolerance, 3)
    (True, True, 0.354)
    """
    rays = check_count(rays, "rays", 8)
    jobs = check_count(jobs, "--jobs", 1)
    if not (0 < step < 1 and 0 < tol < step):
        raise ConfigError(f"com_region: expected 0 < tol < step < 1 (fractions of the part's size), "
                          f"got step {step!r}, tol {tol!r}")
    model = feeder_model(plan.model)
    steps = tuple(plan.steps)
    period = model.final_period(plan.part, steps)
    final = float(plan.final)
    friction = plan.friction
    com = np.asarray(part.com, dtype=float)
    directions = np.arange(rays) * (TWO_PI / rays)
    proved = not part.curved
    method = (f"rays from the centre of mass in {rays} directions, stepped outwards by {step:g} of the part's size "
              f"to the first centre of mass where the plan fails or the hull ends, bisected to {tol:g} of its size; "
              "the polygon of the last points that hold is star-shaped about the centre of mass (exact along each "
              "ray, an approximation between rays); each point checked by "
              + ("exact composition of the plan's step functions (prove_plan)" if proved else
                 f"re-simulation from {n_starts} starts at {len(friction.samples(REGION_MU))} friction values "
                 "(a curved outline: sampled, not proved)"))
    here = plan_holds(part, model, steps, final, period, friction, n_starts=n_starts)
    if not here:
        z = np.zeros(rays)
        return ComRegion(part, directions, z, z, False, method, proved, step * part.size, tol * part.size)
    backend, workers = backend_for(jobs, dask)
    hands = _deal(rays, workers)
    tasks = [(_rays_task, (part, com, directions[idx], model.name, steps, final, period, friction, step, tol,
                           n_starts)) for idx in hands]
    done = _run_tasks(backend, tasks, progress, "com-region")
    pairs = np.array(_undeal(hands, done, rays), dtype=float)
    return ComRegion(part, directions, pairs[:, 0], pairs[:, 1], True, method, proved, step * part.size,
                     tol * part.size)


#: Grid points per side of the CoM maps in a sweep's HTML report (``feederplan com-map`` defaults to 30).
REPORT_GRID = 16


@dataclass(frozen=True, eq=False)
class PartKnobs:
    """The centre of mass as a knob, for one part of a sweep: what the HTML report shows.

    Attributes
    ----------
    maps : dict of str to ComMap
        Per model with a recommendation, the CoM map over the recommended
        plan's proved friction interval (one value for squeezes).
    regions : dict of str to ComRegion
        Per model, the CoM region of the recommended plan.
    """

    maps: dict
    regions: dict


def sweep_knobs(res, *, grid: int = REPORT_GRID, jobs: int = 1, dask: Optional[str] = None) -> dict:
    """{part label: PartKnobs} for a sweep's recommended plans (the HTML report's CoM section).

    Each model's map is computed over its recommended plan's proved
    friction interval, for the part's tolerance class as the sweep planned
    it; the region is the recommended plan's (:func:`com_region`).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.studies import sweep
    >>> res = sweep([make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="r")], "0:1:0.5", models="push",
    ...             n_starts=1000)
    >>> k = sweep_knobs(res, grid=4)["r"]
    >>> sorted(k.maps), k.regions["push"].contains_current
    (['push'], True)
    """
    out = {}
    for ps in res.parts:
        maps, regions = {}, {}
        for m, rec in ps.recommendations.items():
            if rec.plan is None:
                continue
            fr = rec.plan.friction
            tol = None if rec.plan.tolerance is None else rec.plan.tolerance.tolerance
            maps[m] = com_map(ps.part, fr, models=(m,), spec=ps.spec, grid=grid, tolerance=tol, jobs=jobs, dask=dask,
                              progress=False)
            if rec.plan.length > 0:
                regions[m] = com_region(rec.plan.part, rec.plan, jobs=jobs, dask=dask, progress=False)
        out[ps.label] = PartKnobs(maps=maps, regions=regions)
    return out
