"""Solids: a closed triangle mesh, its mass properties, its convex hull's facets and its silhouettes.

A :class:`Solid` is the 3-D part a feeder receives: a closed, consistently
wound triangle mesh (outward normals) in the part's units, its volume and
its centre of mass (the volume centroid of a homogeneous solid, unless one
is given). It rests on the belt on a facet of its convex hull
(:func:`hull_facets`: coplanar hull triangles merged into one convex
polygon); :mod:`feederplan.mechanics.poses` says which facets are rests
and with what odds. What the fences see of a pose is its silhouette on the
belt plane (:func:`silhouette`), a planar :class:`~feederplan.geometry.part.Part`.

Conventions
-----------
* **Solid frame** -- the coordinates of the mesh file, in the part's units.
* **Belt frame** of a pose -- z up from the belt, the resting facet on
  z = 0; :func:`belt_rotation` is the smallest rotation that takes the
  facet's outward normal to -z (a half turn about x when it is +z), so an
  axis-aligned box keeps its axes.
* Facet polygons are anticlockwise seen from outside (about their outward
  normal).

Only numpy, scipy (Qhull, for the hull) and shapely (for the silhouette)
are used here; mesh files are read by :mod:`feederplan.readwrite.solid_file`.

Examples
--------
>>> import numpy as np
>>> v, f = box_mesh(30, 20, 10)
>>> s = make_solid(v, f, name="block")
>>> round(s.volume, 6), s.com.round(6).tolist()
(6000.0, [15.0, 10.0, 5.0])
>>> len(hull_facets(s))
6
>>> p = silhouette(s, belt_rotation(np.array([0.0, 0.0, -1.0])))
>>> round(p.area, 6)
600.0

References
----------
.. [1] B. Mirtich, "Fast and accurate computation of polyhedral mass
   properties", J. Graphics Tools 1(2), 1996 (the divergence theorem on
   triangles, as here for the volume and centroid).
.. [2] C. B. Barber, D. P. Dobkin, H. Huhdanpaa, "The Quickhull algorithm
   for convex hulls", ACM TOMS 22(4), 1996.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import GeometryError

__all__ = [
    "Solid",
    "Facet",
    "Hull",
    "make_solid",
    "hull_facets",
    "belt_rotation",
    "silhouette",
    "box_mesh",
    "prism_mesh",
    "COPLANAR_TOL",
    "MAX_TRIANGLES",
]

#: Hull triangles whose unit normals differ by less than this (and whose planes are this close,
#: relative to the solid's size) are one facet.
COPLANAR_TOL = 1e-9
#: Most triangles a solid may have.
MAX_TRIANGLES = 2_000_000
#: Triangles whose projected area is below this fraction of size**2 are edge-on: no shadow.
EDGE_ON_TOL = 1e-12
#: The grid (times the size) a clipped silhouette is joined on, so that clipped neighbours meet.
GRID_TOL = 1e-9
#: Silhouette holes smaller than this fraction of size**2 are cracks between triangles, not holes.
CRACK_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class Solid:
    """A closed triangle mesh with its mass properties.

    Attributes
    ----------
    name, units : str
    vertices : ndarray, shape (n, 3)
        In the solid frame, the part's units.
    faces : ndarray of int, shape (m, 3)
        Triangles, wound anticlockwise seen from outside (outward normals).
    volume : float
        Enclosed volume (units**3).
    com : ndarray, shape (3,)
        Centre of mass: the volume centroid, unless given.
    com_given : bool
    mass : float or None
        Mass in kg: given, or volume times ``density`` (kg per cubic unit); None if neither.
    warnings : tuple of str
        What looked wrong but was mended (inward normals flipped, an odd scale).
    """

    name: str
    units: str
    vertices: np.ndarray
    faces: np.ndarray
    volume: float
    com: np.ndarray
    com_given: bool = False
    mass: float | None = None
    source: str = ""
    warnings: tuple = ()
    _facets: list = field(default_factory=list, repr=False)

    @property
    def size(self) -> float:
        """The largest side of the bounding box (the part's units)."""
        return float(np.max(self.vertices.max(axis=0) - self.vertices.min(axis=0)))

    @property
    def n_triangles(self) -> int:
        return int(len(self.faces))


@dataclass(frozen=True, eq=False)
class Facet:
    """A facet of the convex hull: coplanar hull triangles merged into one convex polygon.

    Attributes
    ----------
    normal : ndarray, shape (3,)
        Outward unit normal (solid frame).
    offset : float
        ``normal . x = offset`` on the facet's plane.
    polygon : ndarray, shape (k, 3)
        The corners, anticlockwise about ``normal``, no collinear corner.
    neighbours : ndarray of int, shape (k,)
        The facet across edge i (corner i to corner i + 1).
    """

    normal: np.ndarray
    offset: float
    polygon: np.ndarray
    neighbours: np.ndarray


@dataclass(frozen=True, eq=False)
class Hull:
    """Every facet of a convex hull at once, as flat arrays (corners of facet g are ``start[g]:start[g + 1]``).

    Attributes
    ----------
    normals : ndarray, shape (F, 3)
    offsets : ndarray, shape (F,)
    corners : ndarray, shape (K, 3)
        Every facet's corners, facet after facet, each anticlockwise about its normal.
    start : ndarray of int, shape (F + 1,)
    facet_of : ndarray of int, shape (K,)
        The facet of each corner.
    neighbours : ndarray of int, shape (K,)
        The facet across the edge from each corner to the next one of its facet.
    """

    normals: np.ndarray
    offsets: np.ndarray
    corners: np.ndarray
    start: np.ndarray
    facet_of: np.ndarray
    neighbours: np.ndarray

    def __len__(self) -> int:
        return len(self.normals)

    def __getitem__(self, g: int) -> Facet:
        sl = slice(self.start[g], self.start[g + 1])
        return Facet(normal=self.normals[g], offset=float(self.offsets[g]), polygon=self.corners[sl],
                     neighbours=self.neighbours[sl])

    def __iter__(self):
        return (self[g] for g in range(len(self)))

    @property
    def next_corner(self) -> np.ndarray:
        """For each corner, the index of the next corner of its facet (cyclically)."""
        nxt = np.arange(1, len(self.corners) + 1)
        nxt[self.start[1:] - 1] = self.start[:-1]
        return nxt


def _edges_check(faces: np.ndarray, where: str) -> int:
    """The number of directed edges met twice in one direction (0 for consistent winding); refuses open meshes."""
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    lo, hi = np.minimum(e[:, 0], e[:, 1]), np.maximum(e[:, 0], e[:, 1])
    n = int(faces.max()) + 1
    key = lo.astype(np.int64) * n + hi
    order = np.argsort(key, kind="stable")
    ks = key[order]
    starts = np.flatnonzero(np.r_[True, ks[1:] != ks[:-1]])
    counts = np.diff(np.r_[starts, len(ks)])
    if np.any(counts != 2):
        open_ = int(np.sum(counts == 1))
        many = int(np.sum(counts > 2))
        what = (f"{open_} open edge{'s' * (open_ != 1)} (holes in the surface)" if open_
                else f"{many} edge{'s' * (many != 1)} shared by more than two triangles")
        raise GeometryError(f"{where}: expected a closed (watertight) surface, got {what}; repair the mesh "
                            "(e.g. trimesh.repair.fill_holes) or export it closed")
    forward = (e[:, 0] < e[:, 1])[order]
    pairs = forward[starts] == forward[starts + 1]
    return int(np.sum(pairs))


def make_solid(vertices, faces, *, com=None, mass=None, density=None, name="part", units="mm",
               where="part", source="") -> Solid:
    """Build and check a :class:`Solid`.

    Parameters
    ----------
    vertices : array_like, shape (n, 3)
    faces : array_like of int, shape (m, 3)
    com : array_like, shape (3,), optional
        The centre of mass (default: the volume centroid, a homogeneous part).
    mass : float, optional
        kg. Default: ``density`` times the volume, or None.
    density : float, optional
        kg per cubic unit of the part.
    where : str
        Prefix of error messages.

    Raises
    ------
    GeometryError
        No triangles, non-finite coordinates, an open surface, triangles
        wound inconsistently, zero volume, a centre of mass outside the
        convex hull.

    Examples
    --------
    >>> v, f = box_mesh(2, 2, 2)
    >>> make_solid(v, f[:-1])
    Traceback (most recent call last):
    ...
    feederplan.errors.GeometryError: part: expected a closed (watertight) surface, got 3 open edges (holes in the surface); repair the mesh (e.g. trimesh.repair.fill_holes) or export it closed
    >>> make_solid(v, f[:, ::-1]).warnings
    ('part: the triangles faced inwards (their normals are flipped)',)
    """
    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces)
    if v.ndim != 2 or v.shape[1] != 3 or len(v) == 0 or f.ndim != 2 or f.shape[1] != 3 or len(f) == 0:
        raise GeometryError(f"{where}: expected a triangle mesh, got {len(f) if f.ndim == 2 else 0} triangles "
                            f"and {len(v) if v.ndim == 2 else 0} vertices")
    if len(f) > MAX_TRIANGLES:
        raise GeometryError(f"{where}: expected at most {MAX_TRIANGLES} triangles, got {len(f)}")
    if not np.all(np.isfinite(v)):
        raise GeometryError(f"{where}: expected finite coordinates, got NaN or infinity")
    f = f.astype(np.int64)
    if f.min() < 0 or f.max() >= len(v):
        raise GeometryError(f"{where}: expected triangles indexing the {len(v)} vertices, got index {int(f.max())}")
    size = float(np.max(v.max(axis=0) - v.min(axis=0)))
    if size <= 0:
        raise GeometryError(f"{where}: expected a solid of positive size, got every vertex at one point")
    # drop triangles with a repeated corner (degenerate), then check the surface is closed
    f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
    if len(f) < 4:
        raise GeometryError(f"{where}: expected a closed surface of at least 4 triangles, got {len(f)}")
    wrong = _edges_check(f, where)
    if wrong:
        raise GeometryError(f"{where}: expected triangles wound consistently (outward normals), got {wrong} "
                            "edges run the same way by both their triangles; fix the normals "
                            "(e.g. trimesh.repair.fix_normals)")
    origin = 0.5 * (v.min(axis=0) + v.max(axis=0))
    a, b, c = (v[f[:, k]] - origin for k in range(3))
    six = np.einsum("ij,ij->i", a, np.cross(b, c))
    volume = float(six.sum() / 6.0)
    warnings = ()
    if abs(volume) <= 1e-12 * size ** 3:
        raise GeometryError(f"{where}: expected a solid with positive volume, got volume {volume:.3g}")
    if volume < 0:
        f, six, volume = f[:, ::-1].copy(), -six, -volume
        warnings += (f"{where}: the triangles faced inwards (their normals are flipped)",)
    centroid = ((a + b + c) * six[:, None]).sum(axis=0) / (24.0 * volume) + origin
    given = com is not None
    if given:
        cg = np.asarray(com, dtype=float)
        if cg.shape != (3,) or not np.all(np.isfinite(cg)):
            raise GeometryError(f"{where}: com: expected a finite point [x, y, z], "
                                f"got {np.asarray(com).tolist()!r:.60}")
        centroid = cg
    if mass is None and density is not None:
        mass = float(density) * volume
    s = Solid(name=str(name), units=units, vertices=v, faces=f, volume=volume, com=centroid, com_given=given,
              mass=None if mass is None else float(mass), source=source, warnings=warnings)
    hull = hull_facets(s)
    inside = float(np.min(hull.offsets - hull.normals @ centroid))
    if inside <= 1e-9 * size:
        c3 = ", ".join(f"{x:.6g}" for x in centroid)
        raise GeometryError(f"{where}: com: expected a centre of mass strictly inside the convex hull "
                            f"(physically possible), got [{c3}]")
    return s


def hull_facets(solid: Solid) -> Hull:
    """The facets of the solid's convex hull (cached on the solid).

    Coplanar hull triangles (unit normals within :data:`COPLANAR_TOL`, planes
    within it times the size) are merged into one convex polygon, and
    collinear corners dropped. Vectorised over the facets: a finely
    tessellated curved surface has thousands.

    Returns
    -------
    Hull
    """
    if solid._facets:
        return solid._facets[0]
    from scipy.spatial import ConvexHull, QhullError  # noqa: PLC0415  (scipy only for solids)

    pts = solid.vertices[np.unique(solid.faces)]
    origin = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    size = solid.size
    try:
        hull = ConvexHull(pts - origin)
    except QhullError:
        raise GeometryError(f"{solid.source or solid.name}: expected a solid, got a flat mesh (its hull has no "
                            "volume)") from None
    eq = hull.equations
    t = len(eq)
    # merge coplanar neighbours: union-find over the hull's adjacency, the pairs found at once
    i_idx = np.repeat(np.arange(t), 3)
    k_idx = hull.neighbors.ravel()
    same = ((np.einsum("ij,ij->i", eq[i_idx, :3], eq[k_idx, :3]) > 1.0 - COPLANAR_TOL)
            & (np.abs(eq[i_idx, 3] - eq[k_idx, 3]) < COPLANAR_TOL * size) & (k_idx > i_idx))
    from scipy.sparse import coo_matrix  # noqa: PLC0415
    from scipy.sparse.csgraph import connected_components  # noqa: PLC0415

    links = coo_matrix((np.ones(int(same.sum())), (i_idx[same], k_idx[same])), shape=(t, t))
    _, group_of = connected_components(links, directed=False)
    G = int(group_of.max()) + 1
    normals = np.stack([np.bincount(group_of, eq[:, k], G) for k in range(3)], axis=1)
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    # the corners of each group, in a basis of its plane (anticlockwise about its normal)
    nv = len(hull.points)
    key = np.unique(np.repeat(group_of, 3).astype(np.int64) * nv + hull.simplices.ravel())
    cg, cv = key // nv, key % nv
    ref = np.where((np.abs(normals[:, 0]) < 0.9)[:, None], [1.0, 0, 0], [0, 1.0, 0])
    e1 = np.cross(normals, ref)
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    e2 = np.cross(normals, e1)
    P = hull.points[cv]
    q = np.stack([np.einsum("ij,ij->i", P, e1[cg]), np.einsum("ij,ij->i", P, e2[cg])], axis=1)
    count = np.bincount(cg, minlength=G)
    cen = np.stack([np.bincount(cg, q[:, k], G) for k in range(2)], axis=1) / count[:, None]
    ang = np.arctan2(q[:, 1] - cen[cg, 1], q[:, 0] - cen[cg, 0])
    order = np.lexsort((ang, cg))
    cg, cv, q, ang = cg[order], cv[order], q[order], ang[order]
    # drop corners that are not strictly convex (collinear, or inside the facet), a few passes
    for _ in range(8):
        start = np.r_[0, np.cumsum(np.bincount(cg, minlength=G))]
        idx = np.arange(len(cg))
        nxt = idx + 1
        nxt[start[1:] - 1] = start[:-1]
        prv = idx - 1
        prv[start[:-1]] = start[1:] - 1
        d1, d2 = q - q[prv], q[nxt] - q
        turn = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        keep = turn > COPLANAR_TOL * size * np.hypot(*(q[nxt] - q[prv]).T)
        if keep.all():
            break
        keep |= np.bincount(cg, minlength=G)[cg] <= 3      # a triangle stays one
        if keep.all():
            break
        cg, cv, q, ang = cg[keep], cv[keep], q[keep], ang[keep]
    start = np.r_[0, np.cumsum(np.bincount(cg, minlength=G))]
    # boundary segments (between two groups) and the facet across each: each lies on one facet edge,
    # found by its midpoint's angle about the facet's centroid (a convex polygon: angles are in order)
    across = group_of[hull.neighbors]
    own = np.repeat(group_of[:, None], 3, axis=1)
    opp = np.arange(3)
    sa = hull.simplices[np.arange(t)[:, None], (opp + 1) % 3]
    sb = hull.simplices[np.arange(t)[:, None], (opp + 2) % 3]
    bnd = across != own
    sg, so = own[bnd], across[bnd]
    mids = 0.5 * (hull.points[sa[bnd]] + hull.points[sb[bnd]])
    lengths = np.linalg.norm(hull.points[sa[bnd]] - hull.points[sb[bnd]], axis=1)
    mq = np.stack([np.einsum("ij,ij->i", mids, e1[sg]), np.einsum("ij,ij->i", mids, e2[sg])], axis=1)
    mang = np.arctan2(mq[:, 1] - cen[sg, 1], mq[:, 0] - cen[sg, 0])
    ckey = cg * 8.0 + ang
    edge = np.searchsorted(ckey, sg * 8.0 + mang, side="right") - 1
    wrap = edge < start[sg]
    edge[wrap] = start[sg[wrap] + 1] - 1
    neighbours = np.full(len(cg), -1)
    by_length = np.argsort(lengths, kind="stable")
    neighbours[edge[by_length]] = so[by_length]        # the longest segment of an edge is written last
    corners = hull.points[cv]
    offsets = np.bincount(cg, np.einsum("ij,ij->i", corners, normals[cg]), G) / np.bincount(cg, minlength=G)
    result = Hull(normals=normals, offsets=offsets + normals @ origin, corners=corners + origin, start=start,
                  facet_of=cg, neighbours=neighbours)
    solid._facets.append(result)
    return result


def belt_rotation(normal) -> np.ndarray:
    """The rotation (3 x 3) that takes the outward normal ``normal`` to -z: the smallest one.

    Examples
    --------
    >>> belt_rotation([0, 0, 1.0]) @ [0, 0, 1.0]
    array([ 0.,  0., -1.])
    >>> np.allclose(belt_rotation([1.0, 0, 0]) @ [1.0, 0, 0], [0, 0, -1])
    True
    """
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    t = np.array([0.0, 0.0, -1.0])
    c = float(n @ t)
    if c > 1.0 - 1e-15:
        return np.eye(3)
    if c < -1.0 + 1e-15:
        return np.diag([1.0, -1.0, -1.0])       # a half turn about x
    k = np.cross(n, t)
    s = np.linalg.norm(k)
    k /= s
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + s * K + (1 - c) * (K @ K)


def silhouette(solid: Solid, rotation, *, height=None, pieces: bool = False):
    """The solid's shadow on the belt plane, rotated by ``rotation``, up to ``height`` above its lowest point.

    The union of the projections of the triangles that face down (every
    vertical line through the solid enters it through one), clipped below
    ``height`` when it is given (a fence that high sees only that slice).
    Cracks between triangles (holes below :data:`CRACK_TOL` of size**2)
    are closed.

    Parameters
    ----------
    solid : Solid
    rotation : ndarray, shape (3, 3)
        Solid frame to belt frame (e.g. :func:`belt_rotation`).
    height : float, optional
        Fence height above the belt (the part's units); default the whole solid.
    pieces : bool
        Return a shadow in several pieces (a MultiPolygon) instead of refusing it: a slice below a
        fence height may be (the two ends of an arch).

    Returns
    -------
    shapely.Polygon (or MultiPolygon with ``pieces``)
        In belt coordinates (x, y).

    Raises
    ------
    GeometryError
        The shadow is in several pieces (a solid of separate bodies), unless ``pieces``.
    """
    import shapely  # noqa: PLC0415

    R = np.asarray(rotation, dtype=float)
    v = solid.vertices @ R.T
    v[:, 2] -= v[:, 2].min()
    size = solid.size
    tri = v[solid.faces]
    nz = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2]
    down = nz < -EDGE_ON_TOL * size * size
    tri = tri[down]
    if height is not None:
        zmax = tri[:, :, 2].max(axis=1)
        below = tri[zmax <= height]
        cross = tri[(zmax > height) & (tri[:, :, 2].min(axis=1) < height)]
        polys = list(shapely.polygons(below[:, :, :2]))
        for t in cross:
            pts = []
            for i in range(3):
                a, b = t[i], t[(i + 1) % 3]
                if a[2] <= height:
                    pts.append(a[:2])
                if (a[2] - height) * (b[2] - height) < 0:
                    s = (height - a[2]) / (b[2] - a[2])
                    pts.append((a + s * (b - a))[:2])
            if len(pts) >= 3:
                polys.append(shapely.Polygon(pts))
        shadow = shapely.union_all(polys, grid_size=GRID_TOL * size)     # clipped edges meet on the grid
    else:
        shadow = _shadow_from_contour(solid.faces[down], v[:, :2], shapely.polygons(tri[:, :, :2]))
    shadow = _close_cracks(shadow, CRACK_TOL * size * size)
    if shadow.geom_type != "Polygon" and not (pieces and shadow.geom_type == "MultiPolygon"):
        parts = getattr(shadow, "geoms", ())
        raise GeometryError(f"{solid.source or solid.name}: expected one solid body, got a shadow of "
                            f"{len(parts)} separate pieces (several bodies in one file?)")
    return shadow


def _shadow_from_contour(faces: np.ndarray, xy: np.ndarray, triangles):
    """The union of the projected down-facing triangles ``faces``, through their contour.

    The union's boundary lies on the projections of the contour edges (edges of one down-facing
    triangle only: two down-facing neighbours project to both sides of their edge). The noded
    contour is polygonized, and the faces of that arrangement inside some down-facing triangle
    are the shadow: far fewer edges to node than a union of every triangle.
    """
    import shapely  # noqa: PLC0415

    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    key = np.minimum(e[:, 0], e[:, 1]).astype(np.int64) * len(xy) + np.maximum(e[:, 0], e[:, 1])
    uniq, counts = np.unique(key, return_counts=True)
    once = uniq[counts == 1]
    ends = np.stack([once // len(xy), once % len(xy)], axis=1)
    segs = shapely.linestrings(xy[ends])
    noded = shapely.union_all(segs)
    faces_2d = shapely.get_parts(shapely.polygonize([noded]))
    if len(faces_2d) == 0:
        return shapely.union_all(triangles)
    probes = shapely.point_on_surface(faces_2d)
    hit = shapely.STRtree(triangles).query(probes, predicate="intersects")
    inside = np.unique(hit[0])
    return shapely.coverage_union_all(faces_2d[inside])     # the faces of one arrangement: a coverage


def _close_cracks(geom, min_area: float):
    import shapely  # noqa: PLC0415

    def fill(p):
        keep = [r for r in p.interiors if shapely.Polygon(r).area > min_area]
        return shapely.Polygon(p.exterior, keep)

    if geom.geom_type == "Polygon":
        return fill(geom)
    if geom.geom_type == "MultiPolygon":
        pieces = [fill(p) for p in geom.geoms if p.area > min_area]
        return pieces[0] if len(pieces) == 1 else shapely.MultiPolygon(pieces)
    return geom


def box_mesh(a: float, b: float, c: float):
    """The closed mesh of the box [0, a] x [0, b] x [0, c] (12 triangles, outward normals).

    Examples
    --------
    >>> v, f = box_mesh(1, 1, 1)
    >>> v.shape, f.shape
    ((8, 3), (12, 3))
    """
    return prism_mesh([[0, 0], [a, 0], [a, b], [0, b]], c)


def prism_mesh(polygon, height: float, holes=()):
    """The closed mesh of a polygon (convex or not, with holes) extruded from z = 0 to ``height``.

    Parameters
    ----------
    polygon : array_like, shape (n, 2)
        The outline, either orientation.
    height : float
    holes : sequence of array_like
        Hole polygons (through holes).

    Examples
    --------
    >>> v, f = prism_mesh([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], 1.0)
    >>> round(make_solid(v, f).volume, 9)
    3.0
    >>> v, f = prism_mesh([[0, 0], [4, 0], [4, 4], [0, 4]], 1.0, holes=[[[1, 1], [2, 1], [2, 2], [1, 2]]])
    >>> round(make_solid(v, f).volume, 9)
    15.0
    """
    import shapely  # noqa: PLC0415
    from shapely.geometry.polygon import orient  # noqa: PLC0415

    poly = orient(shapely.Polygon(np.asarray(polygon, float), [np.asarray(h, float) for h in holes]), 1.0)
    rings = [np.asarray(poly.exterior.coords)[:-1]] + [np.asarray(r.coords)[:-1] for r in poly.interiors]
    p = np.concatenate(rings)
    n = len(p)
    v = np.concatenate([np.c_[p, np.zeros(n)], np.c_[p, np.full(n, float(height))]])
    index = {tuple(q): i for i, q in enumerate(p.tolist())}
    caps = []
    for t in shapely.constrained_delaunay_triangles(poly).geoms:
        if not poly.contains(t.representative_point()):
            continue
        ids = [index[tuple(q)] for q in np.asarray(t.exterior.coords)[:3].tolist()]
        q = p[ids]
        if (q[1, 0] - q[0, 0]) * (q[2, 1] - q[0, 1]) - (q[1, 1] - q[0, 1]) * (q[2, 0] - q[0, 0]) < 0:
            ids = ids[::-1]
        caps.append(ids)
    caps = np.array(caps)
    faces = [caps[:, ::-1], caps + n]           # bottom faces down, top faces up
    start = 0
    for ring in rings:                          # material on the left of every ring: walls face right (out)
        i = start + np.arange(len(ring))
        j = start + (np.arange(len(ring)) + 1) % len(ring)
        faces.append(np.stack([i, j, j + n], axis=1))
        faces.append(np.stack([i, j + n, i + n], axis=1))
        start += len(ring)
    return v, np.concatenate(faces)
