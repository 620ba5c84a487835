"""Parts: outline, holes, convex hull, centre of mass and symmetry.

Conventions (stated once for the whole package; see docs/mechanics.md)
----------------------------------------------------------------
* **Body frame** — the coordinates of the part file. The outline is stored
  anticlockwise.
* **Fence frame** — the fence is the x axis, the part lies above it (y >= 0),
  the fence's inward normal is +y.
* **phi** — the part's orientation: the anticlockwise rotation that takes the
  body frame to the fence frame. Radians inside the library, in [0, 2*pi).
* **delta** — the fence's motion relative to the part, anticlockwise from the
  fence line, in (0, pi). **tau** = clamp(delta, pi/2 - theta, pi/2 + theta)
  is the effective force direction, theta = atan(mu).
* **psi** — direction of c - p (p the contact), anticlockwise from the fence.
* **c** — the centre of mass: by default the area centroid of the true
  outline minus its holes (never the hull's centroid).

Only the convex hull touches a straight fence; a concave part is planned on
its hull with its true centre of mass.

Degrees appear only at the edges: YAML files, the CLI, JSON and plots.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import Point, Polygon
from shapely.geometry.polygon import orient
from shapely.validation import explain_validity

from ..errors import GeometryError
from ..tolerances import COLLINEAR_TOL, INSIDE_TOL, SYMMETRY_TOL

__all__ = [
    "Part",
    "make_part",
    "SYMMETRY_TOL",
    "COLLINEAR_TOL",
    "self_crossing",
]

#: Largest k tried for k-fold symmetry of a curved hull.
MAX_SYMMETRY = 360


@dataclass(frozen=True, eq=False)
class Part:
    """A planar part as the fence sees it.

    Attributes
    ----------
    name : str
        A label, from the part file.
    units : str
        Length unit of all coordinates (``"mm"`` by default).
    outline : ndarray, shape (n, 2)
        The true outline, anticlockwise, first point not repeated.
    outline_curved : ndarray of bool, shape (n,)
        ``outline_curved[i]`` is True when side i -> i+1 is a chord of a curve.
    holes : tuple of ndarray
        Hole polygons, each (m, 2).
    com : ndarray, shape (2,)
        Centre of mass c in the body frame.
    hull : ndarray, shape (h, 2)
        Convex hull vertices, anticlockwise, no collinear vertices.
    hull_curved : ndarray of bool, shape (h,)
        ``hull_curved[i]`` is True when hull side i -> i+1 samples a curve
        (it is then a short chord, not a real flat edge).
    segments : tuple of Segment
        The exact curves of the outline, when it was given as a path.
    hull_segment : ndarray of int, shape (h,)
        For each curved hull side, the index into ``segments`` of the curve
        it samples (-1 for flat sides or when no segments are known).
    area : float
        Area of the outline minus holes.
    symmetry : int
        k of the k-fold rotational symmetry of hull and centre of mass
        together (1 when none): orientations are known modulo 2*pi/k.
    outline_symmetry : int
        The same for the true outline with its holes; divides ``symmetry``.
        When smaller, parts that look alike to the fence are not alike.
    """

    name: str
    units: str
    outline: np.ndarray
    outline_curved: np.ndarray
    holes: tuple
    com: np.ndarray
    hull: np.ndarray
    hull_curved: np.ndarray
    area: float
    symmetry: int
    outline_symmetry: int
    com_given: bool = False
    source: str = field(default="")
    segments: tuple = ()
    hull_segment: np.ndarray = field(default_factory=lambda: np.zeros(0, int))

    @property
    def curved(self) -> bool:
        """True when any side of the hull samples a curve."""
        return bool(np.any(self.hull_curved))

    @property
    def period(self) -> float:
        """Orientation period 2*pi/k in radians."""
        return 2.0 * np.pi / self.symmetry

    @property
    def size(self) -> float:
        """The hull's diameter-like extent (largest bounding-box side)."""
        span = self.hull.max(axis=0) - self.hull.min(axis=0)
        return float(span.max())

    @property
    def hull_centroid(self) -> np.ndarray:
        """Area centroid of the convex hull (NOT the centre of mass)."""
        c = Polygon(self.hull).centroid
        return np.array([c.x, c.y])

    def hull_edges(self) -> np.ndarray:
        """Hull sides as an array (h, 2, 2): side i runs hull[i] -> hull[i+1]."""
        return np.stack([self.hull, np.roll(self.hull, -1, axis=0)], axis=1)

    def polygon(self) -> Polygon:
        """The part as a shapely polygon with its holes."""
        return Polygon(self.outline, [h for h in self.holes])

    def fingerprint(self) -> str:
        """16 hex digits identifying the part as a plan sees it: its hull, centre of mass and units.

        Coordinates are taken to 1e-9 of the part's size, so float noise
        does not change it; a plan file records it, and a plan is refused for
        a part with another.

        Examples
        --------
        >>> a = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
        >>> a.fingerprint() == make_part([[0, 0], [2, 0], [2, 1], [0, 1 + 1e-13]]).fingerprint()
        True
        >>> a.fingerprint() == make_part([[0, 0], [2, 0], [2, 1], [0, 1]], com=[1.2, 0.5]).fingerprint()
        False
        """
        import hashlib

        q = np.round(np.concatenate([np.asarray(self.hull, float).ravel(), np.asarray(self.com, float)])
                     / self.size, 9) + 0.0
        text = f"{len(self.hull)};{self.units};" + ",".join(f"{v:.9f}" for v in q)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _point_text(p) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g})"


def self_crossing(points):
    """Where a closed polygon first crosses itself, in words; None for a simple polygon.

    Two edges that are not neighbours and meet (cross, touch or overlap), or
    two neighbours that overlap beyond their shared vertex. Candidate pairs
    come from shapely's STRtree, so that large sampled outlines stay fast;
    the first pair (in the order of the vertices) is reported.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The vertices in order, first point not repeated.

    Returns
    -------
    str or None
        ``"the edges (0, 0)-(10, 10) and (10, 0)-(0, 10) cross at (5, 5)"``.

    Examples
    --------
    >>> self_crossing([[0, 0], [10, 10], [10, 0], [0, 10]])
    'the edges (0, 0)-(10, 10) and (10, 0)-(0, 10) cross at (5, 5)'
    >>> self_crossing([[0, 0], [1, 0], [0, 1]]) is None
    True
    """
    pts = np.asarray(points, dtype=float)
    n = len(pts)
    if n < 3:
        return None
    ends = np.roll(pts, -1, axis=0)
    edges = shapely.linestrings(np.stack([pts, ends], axis=1))
    i, j = shapely.STRtree(edges).query(edges, predicate="intersects")
    keep = i < j
    i, j = i[keep], j[keep]
    adjacent = (j - i == 1) | ((i == 0) & (j == n - 1))
    if adjacent.any():     # neighbours meet at their shared vertex; they cross only by overlapping
        overlap = shapely.length(shapely.intersection(edges[i], edges[j])) > 0
        keep = ~adjacent | overlap
        i, j = i[keep], j[keep]
    if not len(i):
        return None
    k = int(np.lexsort((j, i))[0])
    a, b = int(i[k]), int(j[k])
    meet = shapely.intersection(edges[a], edges[b])
    where = np.asarray(shapely.get_coordinates(meet))[0]
    verb = "cross at" if shapely.get_type_id(meet) == 0 else "overlap from"
    return (f"the edges {_point_text(pts[a])}-{_point_text(ends[a])} and {_point_text(pts[b])}-"
            f"{_point_text(ends[b])} {verb} {_point_text(where)}")


def _ccw(points: np.ndarray, curved: np.ndarray, segment: np.ndarray):
    """Return points and per-side flags and segment indices in anticlockwise order."""
    x, y = points[:, 0], points[:, 1]
    signed = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    if signed >= 0:
        return points, curved, segment
    n = len(points)
    rev = points[::-1].copy()
    # side j of the reversed list is the original side n-2-j, reversed
    side = (n - 2 - np.arange(n)) % n
    return rev, curved[side], segment[side]


def _drop_collinear(hull: np.ndarray, tol: float = COLLINEAR_TOL) -> np.ndarray:
    """Remove hull vertices at which the boundary does not turn."""
    while len(hull) > 3:
        prev = hull - np.roll(hull, 1, axis=0)
        nxt = np.roll(hull, -1, axis=0) - hull
        cross = prev[:, 0] * nxt[:, 1] - prev[:, 1] * nxt[:, 0]
        dot = np.einsum("ij,ij->i", prev, nxt)
        turn = np.arctan2(cross, dot)
        keep = turn > tol
        if keep.all():
            break
        hull = hull[keep]
    return hull


def _rotational_symmetry(pts: np.ndarray, com: np.ndarray, size: float,
                         tol: float = SYMMETRY_TOL) -> int:
    """Largest k such that rotating the anticlockwise vertex cycle about com
    by 2*pi/k maps vertex i onto vertex i + n/k."""
    n = len(pts)
    rel = pts - com
    best = 1
    for k in range(2, min(n, MAX_SYMMETRY) + 1):
        if n % k:
            continue
        a = 2.0 * np.pi / k
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        moved = rel @ rot.T
        target = np.roll(rel, -(n // k), axis=0)
        if np.max(np.abs(moved - target)) <= tol * size:
            best = k
    return best


def _outline_symmetry(poly: Polygon, com: np.ndarray, k_hull: int) -> int:
    """Largest divisor k of ``k_hull`` for which the true outline (with
    holes) is unchanged by a rotation of 2*pi/k about the centre of mass."""
    from shapely import affinity

    for k in sorted((d for d in range(1, k_hull + 1) if k_hull % d == 0), reverse=True):
        if k == 1:
            return 1
        turned = affinity.rotate(poly, 360.0 / k, origin=(com[0], com[1]))
        if poly.symmetric_difference(turned).area <= 1e-6 * poly.area:
            return k
    return 1


def make_part(outline, *, outline_curved=None, holes=(), com=None, name="part",
              units="mm", where="part", source="", segments=(), outline_segment=None) -> Part:
    """Build and validate a :class:`Part`.

    Parameters
    ----------
    outline : array_like, shape (n, 2)
        Outline vertices (either orientation, first point not repeated).
    outline_curved : array_like of bool, shape (n,), optional
        Which outline sides are chords of curves (default: none).
    segments : sequence of Segment, optional
        The exact curves the outline samples (:mod:`feederplan.geometry.segments`).
    outline_segment : array_like of int, shape (n,), optional
        For each outline side, the index of the segment it samples; with
        ``segments`` it lets contacts on curves be computed exactly.
    holes : sequence of array_like
        Hole polygons; they are subtracted and move the centre of mass.
    com : array_like, shape (2,), optional
        Centre of mass; default the area centroid of outline minus holes.
    name, units : str
        Labels carried along.
    where : str
        Prefix for error messages (file name and key), e.g. ``"l.yaml: outline"``.

    Returns
    -------
    Part

    Raises
    ------
    GeometryError
        Fewer than 3 points, non-finite numbers, a self-intersecting or
        zero-area outline, holes outside the outline, or a centre of mass
        that is not strictly inside the convex hull.

    Examples
    --------
    >>> p = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> p.com.tolist(), p.symmetry, len(p.hull)
    ([1.0, 0.5], 2, 4)
    >>> make_part([[0, 0], [1, 0]])
    Traceback (most recent call last):
    ...
    feederplan.errors.GeometryError: part: expected at least 3 distinct points, got 2
    """
    pts = np.asarray(outline, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise GeometryError(f"{where}: expected a list of [x, y] points, got an array of shape {pts.shape}")
    if not np.all(np.isfinite(pts)):
        raise GeometryError(f"{where}: expected finite coordinates, got NaN or infinity")
    flags = (np.zeros(len(pts), bool) if outline_curved is None
             else np.asarray(outline_curved, dtype=bool).copy())
    seg_index = (np.full(len(pts), -1) if outline_segment is None
                 else np.asarray(outline_segment, dtype=int).copy())
    if len(pts) > 1 and np.array_equal(pts[0], pts[-1]):
        pts, flags, seg_index = pts[:-1], flags[:-1], seg_index[:-1]
    distinct = len({(x, y) for x, y in pts.tolist()})    # not np.unique: it imports numpy.ma
    if distinct < 3:
        raise GeometryError(f"{where}: expected at least 3 distinct points, got {distinct}")
    given_pts = pts
    pts, flags, seg_index = _ccw(pts, flags, seg_index)
    hole_list = []
    for i, h in enumerate(holes):
        h = np.asarray(h, dtype=float)
        hw = f"{where.rsplit(':', 1)[0]}: holes[{i}]" if ":" in where else f"holes[{i}]"
        if h.ndim != 2 or h.shape[1] != 2 or len({(x, y) for x, y in h.tolist()}) < 3:
            raise GeometryError(f"{hw}: expected a polygon of at least 3 [x, y] points, got {h.tolist()!r:.60}")
        if not np.all(np.isfinite(h)):
            raise GeometryError(f"{hw}: expected finite coordinates, got NaN or infinity")
        hole_list.append(h)
    # shapely works relative to a local origin: centroids far from (0, 0) lose digits
    origin = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    pts_abs, pts = pts, pts - origin
    hole_list = [h - origin for h in hole_list]
    shell = Polygon(pts)
    size = float(np.max(pts.max(axis=0) - pts.min(axis=0)))
    if shapely.MultiPoint(pts).convex_hull.area <= 1e-12 * size * size:
        raise GeometryError(f"{where}: expected an outline with positive area, got area 0 "
                            "(all points on one line)")
    if not shell.is_valid:
        crossing = self_crossing(given_pts)
        why = f": {crossing}" if crossing else f", got {explain_validity(shell)}"
        raise GeometryError(f"{where}: expected a simple (not self-intersecting) outline{why}")
    if shell.area <= 1e-12 * size * size:
        raise GeometryError(f"{where}: expected an outline with positive area, got area {shell.area:.3g}")
    for i, h in enumerate(hole_list):
        hp = Polygon(h)
        hw = f"{where.rsplit(':', 1)[0]}: holes[{i}]" if ":" in where else f"holes[{i}]"
        if not hp.is_valid or hp.area <= 0:
            crossing = self_crossing(h + origin) if not hp.is_valid else None
            raise GeometryError(f"{hw}: expected a simple hole polygon with positive area"
                                + (f": {crossing}" if crossing else ""))
        if not shell.contains(hp):
            raise GeometryError(f"{hw}: expected a hole strictly inside the outline, got one that crosses or leaves it")
    poly = Polygon(pts, hole_list)
    if not poly.is_valid:
        why = explain_validity(poly)
        raise GeometryError(f"{where}: expected holes that do not touch each other, got {why}")
    area = float(poly.area)

    hull_poly = orient(shell.convex_hull, 1.0)
    hull = np.asarray(hull_poly.exterior.coords)[:-1]
    hull = _drop_collinear(hull)
    # Which hull sides are chords of curves: the side must be an outline side.
    index = {tuple(p): i for i, p in enumerate(pts)}
    n = len(pts)
    hull_curved = np.zeros(len(hull), bool)
    hull_segment = np.full(len(hull), -1)
    for i, p in enumerate(hull):
        k = index.get(tuple(p))
        q = hull[(i + 1) % len(hull)]
        if k is not None and flags[k] and np.array_equal(pts[(k + 1) % n], q):
            hull_curved[i] = True
            hull_segment[i] = seg_index[k] if segments else -1

    given = com is not None
    if com is None:
        cen = poly.centroid
        c = np.array([cen.x, cen.y])
    else:
        c = np.asarray(com, dtype=float)
        cw = f"{where.rsplit(':', 1)[0]}: com" if ":" in where else "com"
        if c.shape != (2,) or not np.all(np.isfinite(c)):
            raise GeometryError(f"{cw}: expected a finite point [x, y], got {np.asarray(com).tolist()!r}")
        c = c - origin
    hp = Polygon(hull)
    if not hp.contains(Point(c)) or hp.exterior.distance(Point(c)) <= INSIDE_TOL * size:
        cw = f"{where.rsplit(':', 1)[0]}: com" if ":" in where else "com"
        ca = c + origin
        raise GeometryError(
            f"{cw}: expected a centre of mass strictly inside the convex hull "
            f"(physically possible), got [{ca[0]:.6g}, {ca[1]:.6g}]")
    k = _rotational_symmetry(hull, c, size)
    k_out = _outline_symmetry(poly, c, k) if k > 1 else 1
    return Part(name=name, units=units, outline=pts_abs, outline_curved=flags,
                holes=tuple(h + origin for h in hole_list), com=c + origin, hull=hull + origin,
                hull_curved=hull_curved,
                area=area, symmetry=k, outline_symmetry=k_out, com_given=given,
                source=source, segments=tuple(segments), hull_segment=hull_segment)
