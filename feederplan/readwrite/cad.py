"""Reading parts from CAD files: DXF drawings (ezdxf) and SVG files (svgelements).

A CAD drawing is rarely one clean polyline: it is a heap of LINE, ARC,
CIRCLE, polyline, ELLIPSE and SPLINE entities (or SVG shapes) drawn in any
order and direction. :func:`read_cad` turns them into the exact outline
segments of :mod:`feederplan.geometry.outline` (arcs stay :class:`~feederplan.geometry.outline.Arc`\\ s,
splines become Bezier pieces), chains loose pieces into closed loops whose
ends meet within a tolerance, and sorts the loops: the one outer loop is the
outline, the loops inside it are holes (they move the centre of mass).

Conventions
-----------
* DXF: model space (or one block, ``block:``), world coordinates, y up, in
  the units of ``$INSUNITS``; entities in the XY plane only (an extrusion of
  -Z, a mirrored OCS, is read correctly; anything tilted is 3-D).
* SVG files: every shape (path, rect, circle, ellipse, polygon, polyline,
  line) with all its transforms, the viewBox and the root's width and height
  applied, then y flipped (y up from the page's bottom edge), so that the
  part looks as it does in a browser (the ``svg:`` key of a part file, by
  contrast, reads path data as written).
  When the root's width and height carry a real unit (mm, cm, in, pt, pc,
  px = 1/96 in) lengths are real; otherwise one user unit is one unit of the
  part file (``units:``, mm by default).
* Tolerances are absolute lengths in the file's units: ``tolerance:``, or
  :data:`CHAIN_TOL` times ``max(1, extent)`` of the drawing.

Why these libraries
-------------------
*ezdxf* is the maintained pure-Python DXF library (reads ASCII and binary
DXF of every AutoCAD version, knows OCS, bulges and B-splines). For SVG,
svgelements, svgpathtools and svg.path were tried:

* **svgelements** (chosen) reads whole files: nested transforms, viewBox,
  units, ``<use>``, CSS, and every basic shape; its path lexer calls back a
  builder object per command, so :mod:`feederplan.geometry.outline` builds its own
  exact segments from it and learns where in the text a malformed path stops
  (svgelements renders "up to the error", as the SVG spec asks, which for a
  part must be an error instead). No dependencies, ~10 ms to import.
* svgpathtools imports scipy (~0.6 s), ignores viewBox and units, and reads
  ``M0 0 R1 1 Z`` silently as a line and ``A1 1 0 2 0 1 1`` with the flag 2
  as true.
* svg.path parses ``d`` strings only (no files, transforms or shapes).

All three compute an arc's centre from SVG's endpoint form with a square
root of a rounded difference (svgelements puts the bundled cam's nose
centre 1.2e-7 mm off); the conversion of SVG 1.1 F.6.5 is therefore kept in
:mod:`feederplan.geometry.outline`, exact when the radius is scaled up.

References
----------
.. [1] Autodesk, "DXF Reference" (AutoCAD 2012): LINE, ARC, CIRCLE,
   LWPOLYLINE (bulge = tan(angle / 4)), POLYLINE, ELLIPSE, SPLINE, the
   arbitrary axis algorithm (OCS), header variable $INSUNITS.
.. [2] W3C, "Scalable Vector Graphics (SVG) 1.1 (Second Edition)", 2011,
   sections 7 (coordinate systems, viewBox, units) and 9 (basic shapes).

Examples
--------
>>> import ezdxf, tempfile, os
>>> doc = ezdxf.new(units=4)  # $INSUNITS 4: millimetres
>>> msp = doc.modelspace()
>>> for a, b in [((0, 0), (20, 0)), ((0, 10), (0, 0)), ((20, 0), (20, 10))]:
...     _ = msp.add_line(a, b)
>>> _ = msp.add_arc((10, 10), 10, 0, 180)     # the top: a half circle
>>> _ = msp.add_circle((10, 5), 2)            # a hole
>>> path = os.path.join(tempfile.mkdtemp(), "d.dxf")
>>> doc.saveas(path)
>>> cad = read_cad(path)
>>> [type(s).__name__ for s in cad.outline.segments], len(cad.holes), cad.units
(['Line', 'Line', 'Arc', 'Line'], 1, 'mm')
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, GeometryError
from ..geometry.sampling import SampledOutline, sample_segments
from ..geometry.segments import Arc, CubicBezier, EllipticalArc, Line, QuadraticBezier

__all__ = [
    "CHAIN_TOL",
    "MAX_CAD_BYTES",
    "MAX_ENTITIES",
    "CAD_SUFFIXES",
    "Loop",
    "CadOutline",
    "read_cad",
    "read_dxf",
    "read_svg_file",
    "transform_segments",
    "reverse_segment",
    "chain_loops",
    "part_file_yaml",
]

#: Ends closer than CHAIN_TOL * max(1, extent) meet (extent: the drawing's
#: largest bounding-box side), unless the part file gives ``tolerance:``.
CHAIN_TOL = 1e-6
#: Larger CAD files are not parts.
MAX_CAD_BYTES = 32 << 20
#: Most drawing entities (pieces) read from one file.
MAX_ENTITIES = 20_000
#: File suffixes read as CAD files.
CAD_SUFFIXES = (".dxf", ".svg")

# millimetres per unit of the part file
_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "um": 1e-3}
# $INSUNITS code -> (name, millimetres per unit, the part unit it becomes when none is asked for)
_INSUNITS = {
    1: ("in", 25.4, "in"), 2: ("ft", 304.8, "in"), 4: ("mm", 1.0, "mm"), 5: ("cm", 10.0, "cm"),
    6: ("m", 1000.0, "m"), 8: ("microinch", 25.4e-6, "in"), 9: ("mil", 25.4e-3, "in"),
    10: ("yd", 914.4, "in"), 13: ("um", 1e-3, "um"), 14: ("dm", 100.0, "mm"),
}
# SVG lengths: millimetres per unit
_SVG_MM = {"mm": 1.0, "cm": 10.0, "in": 25.4, "pt": 25.4 / 72, "pc": 25.4 / 6, "q": 0.25, "px": 25.4 / 96}
# entity types that are solids or surfaces, never a flat outline
_DXF_3D = ("3DFACE", "3DSOLID", "BODY", "REGION", "MESH", "SURFACE", "EXTRUDEDSURFACE",
           "LOFTEDSURFACE", "REVOLVEDSURFACE", "SWEPTSURFACE", "PLANESURFACE", "POLYFACE", "POLYMESH")
_DXF_CURVES = ("LINE", "ARC", "CIRCLE", "LWPOLYLINE", "POLYLINE", "ELLIPSE", "SPLINE")
# a unit normal this close to +-Z is the XY plane
_PLANE_TOL = 1e-9
# relative tolerance of "the same z" and of "a similarity transform"
_FLAT_TOL = 1e-9


# ---------------------------------------------------------------------------
# Results
# ---------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Loop:
    """One closed loop of a drawing.

    Attributes
    ----------
    segments : tuple of Segment
        The loop in order, each starting where the previous one ends (within
        the chaining tolerance).
    sources : tuple of str
        The entity each segment came from, e.g. ``"LINE 2A"`` or
        ``"circle#hole"``.
    sampled : SampledOutline
        The loop sampled into a polygon (:func:`~feederplan.geometry.outline.sample_segments`).
    area : float
        Enclosed area (positive), in the units of the outline.
    """

    segments: tuple
    sources: tuple
    sampled: SampledOutline
    area: float

    @property
    def label(self) -> str:
        """The first entity of the loop, the name used in messages."""
        return self.sources[0]


@dataclass(frozen=True, eq=False)
class CadOutline:
    """The outline and holes read from a CAD file.

    Attributes
    ----------
    outline : Loop
    holes : tuple of Loop
    units : str
        Units of the coordinates (one of the part file's units).
    note : str
        One line for the user: file, entities read, loops, units and where
        they came from.
    close_tol : float
        The relative closing tolerance the loops were sampled with.
    """

    outline: Loop
    holes: tuple
    units: str
    note: str
    close_tol: float


# ---------------------------------------------------------------------------
# Segment geometry: affine images and reversal
# ---------------------------------------------------------------------------


def _map(matrix, offset, p):
    q = matrix @ np.asarray(p, dtype=float) + offset
    return (float(q[0]), float(q[1]))


def _similarity(matrix):
    """``(scale, reflected)`` when the 2x2 matrix is a rotation-and-scale (or its mirror), else None."""
    gram = matrix.T @ matrix
    s2 = 0.5 * (gram[0, 0] + gram[1, 1])
    if s2 <= 0 or np.max(np.abs(gram - s2 * np.eye(2))) > _FLAT_TOL * s2:
        return None
    return math.sqrt(s2), bool(np.linalg.det(matrix) < 0)


def _ellipse_image(matrix, offset, center, rx, ry, rotation, start, end):
    """The image of an elliptical arc under an affine map, as an Arc or EllipticalArc."""
    c = _map(matrix, offset, center)
    rot = np.array([[math.cos(rotation), -math.sin(rotation)], [math.sin(rotation), math.cos(rotation)]])
    k = matrix @ rot @ np.diag([rx, ry])
    sim = _similarity(k)
    if sim is not None:  # a circle: c + s * R(theta) Q (cos a, sin a)
        s, reflected = sim
        theta = math.atan2(k[1, 0], k[0, 0])
        if reflected:
            return Arc(c, s, theta - start, theta - end)
        return Arc(c, s, theta + start, theta + end)
    u, sigma, vt = np.linalg.svd(k)
    if np.linalg.det(u) < 0:  # keep U a rotation: K = (U D) S (D V^T), D = diag(1, -1)
        u[:, 1] *= -1.0
        vt[1, :] *= -1.0
    phi = math.atan2(vt[1, 0], vt[0, 0])
    rot2 = math.atan2(u[1, 0], u[0, 0])
    if np.linalg.det(vt) < 0:  # (cos a', sin a') = Q (cos a, sin a), Q a reflection: a' = phi - a
        return EllipticalArc(c, float(sigma[0]), float(sigma[1]), rot2, phi - start, phi - end)
    return EllipticalArc(c, float(sigma[0]), float(sigma[1]), rot2, start + phi, end + phi)


def transform_segments(segments, matrix, offset=(0.0, 0.0)) -> list:
    """Apply the affine map ``p -> matrix @ p + offset`` to outline segments.

    Lines and Bezier curves map through their points; circular and
    elliptical arcs map to the arc of the image ellipse (a circle stays an
    :class:`~feederplan.geometry.outline.Arc` under rotations, uniform scaling and
    reflections, exactly).

    Parameters
    ----------
    segments : sequence of Segment
    matrix : array_like, shape (2, 2)
        Invertible.
    offset : array_like, shape (2,)

    Returns
    -------
    list of Segment

    Examples
    --------
    >>> flip = transform_segments([Arc((1, 0), 1.0, 0.0, math.pi / 2)], [[1, 0], [0, -1]])
    >>> flip[0].center, round(flip[0].end, 12)
    ((1.0, 0.0), -1.570796326795)
    """
    m = np.asarray(matrix, dtype=float)
    b = np.asarray(offset, dtype=float)
    if m.shape != (2, 2) or abs(np.linalg.det(m)) <= 1e-300:
        raise GeometryError(f"transform_segments: expected an invertible 2 x 2 matrix, got {m.tolist()}")
    out = []
    for s in segments:
        if isinstance(s, Line):
            out.append(Line(_map(m, b, s.start), _map(m, b, s.end)))
        elif isinstance(s, (QuadraticBezier, CubicBezier)):
            out.append(type(s)(*[_map(m, b, p) for p in s._control]))
        elif isinstance(s, Arc):
            out.append(_ellipse_image(m, b, s.center, s.radius, s.radius, 0.0, s.start, s.end))
        elif isinstance(s, EllipticalArc):
            out.append(_ellipse_image(m, b, s.center, s.rx, s.ry, s.rotation, s.start, s.end))
        else:
            raise GeometryError(f"transform_segments: expected outline segments, got {type(s).__name__}")
    return out


def reverse_segment(s):
    """The same curve traversed from its end to its start.

    Examples
    --------
    >>> reverse_segment(Line((0, 0), (1, 2)))
    Line(start=(1.0, 2.0), end=(0.0, 0.0))
    """
    if isinstance(s, Line):
        return Line(s.end, s.start)
    if isinstance(s, Arc):
        return Arc(s.center, s.radius, s.end, s.start)
    if isinstance(s, EllipticalArc):
        return EllipticalArc(s.center, s.rx, s.ry, s.rotation, s.end, s.start)
    return type(s)(*[tuple(p) for p in s._control[::-1]])


def _with_ends(s, start=None, end=None):
    """A Line or Bezier with its first and/or last point moved (to close a tiny gap)."""
    if isinstance(s, Line):
        return Line(start if start is not None else s.start, end if end is not None else s.end)
    ctrl = [tuple(p) for p in s._control]
    if start is not None:
        ctrl[0] = start
    if end is not None:
        ctrl[-1] = end
    return type(s)(*ctrl)


def _movable(s) -> bool:
    return isinstance(s, (Line, QuadraticBezier, CubicBezier))


# ---------------------------------------------------------------------------
# Chaining pieces into loops
# ---------------------------------------------------------------------------


@dataclass
class _Piece:
    segments: list       # an open chain (or a closed loop when `closed`)
    source: str          # "LINE 2A", "path#cam", ...
    closed: bool = False

    @property
    def start(self):
        return self.segments[0].start_point

    @property
    def end(self):
        return self.segments[-1].end_point


def _extent(pieces) -> float:
    pts = np.concatenate([s.point(np.linspace(0.0, 1.0, 5)) for p in pieces for s in p.segments])
    return float(np.ptp(pts, axis=0).max())


def _fmt(p) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g})"


def _join(chain):
    """Close tiny gaps between consecutive segments of a closed chain by moving line or Bezier ends."""
    segs = list(chain)
    n = len(segs)
    for i in range(n):
        a, b = segs[i], segs[(i + 1) % n]
        pa, pb = a.end_point, b.start_point
        if np.array_equal(pa, pb):
            continue
        if _movable(b) and n > 1:
            segs[(i + 1) % n] = _with_ends(b, start=tuple(map(float, pa)))
        elif _movable(a):
            segs[i] = _with_ends(a, end=tuple(map(float, pb)))
    return segs


def chain_loops(pieces, where: str, *, tol: float):
    """Chain open pieces whose ends meet within `tol` into closed loops.

    Parameters
    ----------
    pieces : list of _Piece
        Open chains and closed loops, in any order and direction.
    where : str
        The file, for error messages.
    tol : float
        Absolute distance within which two ends meet.

    Returns
    -------
    list of (list of Segment, list of str)
        Each loop's segments in order and the source of each.

    Raises
    ------
    ConfigError
        An end that meets no other end within `tol` (named with the nearest
        other end and its distance), or three or more ends at one point.
    """
    loops = []
    open_ = []
    for p in pieces:
        gap = float(np.hypot(*(p.end - p.start)))
        if p.closed or (gap <= tol and (len(p.segments) > 1 or not isinstance(p.segments[0], Line))):
            loops.append((p.segments, [p.source] * len(p.segments)))
        else:
            open_.append(p)
    if not open_:
        return loops
    ends = np.array([q for p in open_ for q in (p.start, p.end)])  # end 2k: start of piece k, 2k+1: its end
    cell = max(tol, 1e-300)
    grid = {}
    keys = np.floor(ends / cell).astype(np.int64)
    for i, (kx, ky) in enumerate(keys):
        grid.setdefault((int(kx), int(ky)), []).append(i)
    partner = np.full(len(ends), -1)
    for i, (kx, ky) in enumerate(keys):
        near = [j for dx in (-1, 0, 1) for dy in (-1, 0, 1) for j in grid.get((int(kx) + dx, int(ky) + dy), ())
                if j != i and np.hypot(*(ends[j] - ends[i])) <= tol]
        if len(near) > 1:
            names = ", ".join(sorted({open_[j // 2].source for j in [i, *near]}))
            raise ConfigError(
                f"{where}: expected each end to meet exactly one other, got {len(near) + 1} ends meeting at "
                f"{_fmt(ends[i])} ({names}): a branch or a doubled entity")
        if not near:
            d = np.hypot(*(ends - ends[i]).T)
            d[i] = np.inf
            d[i ^ 1] = np.inf
            j = int(np.argmin(d)) if np.isfinite(d).any() else -1
            nearest = (f"; the nearest other end is {_fmt(ends[j])} of {open_[j // 2].source}, "
                       f"{d[j]:.6g} away" if j >= 0 else "")
            raise ConfigError(
                f"{where}: expected closed loops, got an open end at {_fmt(ends[i])} of "
                f"{open_[i // 2].source} that meets no other end within {tol:.3g}{nearest} "
                "(close the gap in the drawing, or raise 'tolerance:')")
        partner[i] = near[0]
    used = np.zeros(len(open_), bool)
    for k0 in range(len(open_)):
        if used[k0]:
            continue
        segs, srcs = [], []
        k, forward = k0, True
        while not used[k]:
            used[k] = True
            piece = open_[k]
            chain = piece.segments if forward else [reverse_segment(s) for s in piece.segments[::-1]]
            segs += chain
            srcs += [piece.source] * len(chain)
            out_end = 2 * k + 1 if forward else 2 * k
            j = int(partner[out_end])
            k, forward = j // 2, j % 2 == 0
        loops.append((segs, srcs))
    return loops


def _classify(loops, where, close_tol_rel, *, pick=None, pick_hint=""):
    """Sample the loops, find the outer one and the holes inside it."""
    import shapely
    from shapely.geometry import Polygon

    built = []
    for segs, srcs in loops:
        segs = _join(segs)
        try:
            sampled = sample_segments(segs, where=f"{where}: loop of {srcs[0]}", close_tol=close_tol_rel)
        except GeometryError:
            continue  # a loop without area (a line drawn there and back) bounds nothing
        poly = Polygon(sampled.points)
        if not poly.is_valid:
            why = shapely.validation.explain_validity(poly)
            raise GeometryError(f"{where}: expected simple loops, got a self-intersecting loop of "
                                f"{srcs[0]} ({why})")
        if poly.area <= 0:
            continue
        built.append((Loop(tuple(segs), tuple(srcs), sampled, float(poly.area)), poly))
    if not built:
        raise ConfigError(f"{where}: expected a closed outline, got no closed loop with an area")
    inside = [[j for j, (_, q) in enumerate(built) if j != i and q.contains(p)] for i, (_, p) in enumerate(built)]
    roots = [i for i, c in enumerate(inside) if not c]
    if pick is not None:
        chosen = [i for i, (lp, _) in enumerate(built) if pick in lp.sources]
        if not chosen:
            raise ConfigError(f"{where}: expected the handle to lie on a closed loop, got {pick} on none")
        i = chosen[0]
        if inside[i]:
            outer = built[inside[i][0]][0].label
            raise ConfigError(f"{where}: expected the handle of an outer loop, got {pick}, a hole of the loop "
                              f"of {outer}")
        root = i
    elif len(roots) > 1:
        labels = ", ".join(built[i][0].label for i in roots[:8]) + (", ..." if len(roots) > 8 else "")
        raise ConfigError(f"{where}: expected one outer loop, got {len(roots)} ({labels}){pick_hint}")
    else:
        root = roots[0]
    holes = []
    for i, c in enumerate(inside):
        if root in c:
            if len(c) > 1:
                raise GeometryError(f"{where}: expected holes in the outline, got a loop of {built[i][0].label} "
                                    "inside a hole (a part inside a part)")
            holes.append(built[i][0])
    return built[root][0], tuple(holes)


# ---------------------------------------------------------------------------
# DXF
# ---------------------------------------------------------------------------


def _arc_pieces_from_bulge(p1, p2, bulge):
    if bulge == 0.0:
        return Line(p1, p2)
    theta = 4.0 * math.atan(bulge)              # included angle, anticlockwise when > 0
    (x1, y1), (x2, y2) = p1, p2
    dx, dy = x2 - x1, y2 - y1
    d = math.hypot(dx, dy)
    if d == 0.0:
        return None
    # the centre lies left of the chord for theta > 0, at d/2 / tan(theta/2) = d/2 (1 - b^2) / (2 b)
    off = 0.25 * d * (1.0 - bulge * bulge) / bulge
    cx = 0.5 * (x1 + x2) - dy / d * off
    cy = 0.5 * (y1 + y2) + dx / d * off
    a1 = math.atan2(y1 - cy, x1 - cx)
    return Arc((cx, cy), math.hypot(x1 - cx, y1 - cy), a1, a1 + theta)


def _polyline_segments(points, closed):
    """Segments of polyline vertices ``(x, y, bulge)``; the bulge belongs to the side after the vertex."""
    segs = []
    n = len(points)
    for i in range(n if closed else n - 1):
        x1, y1, b = points[i]
        x2, y2, _ = points[(i + 1) % n]
        if (x1, y1) == (x2, y2):
            continue
        s = _arc_pieces_from_bulge((float(x1), float(y1)), (float(x2), float(y2)), float(b))
        if s is not None:
            segs.append(s)
    return segs


def _ocs_mirror(e, where, label):
    """None for an entity in the XY plane seen from +Z; a mirror matrix for -Z; else a 3-D error."""
    ex = e.dxf.get("extrusion", (0.0, 0.0, 1.0))
    n = np.asarray(tuple(ex), dtype=float)
    n = n / np.linalg.norm(n)
    if abs(n[0]) <= _PLANE_TOL and abs(n[1]) <= _PLANE_TOL:
        return None if n[2] > 0 else np.diag([-1.0, 1.0])
    raise ConfigError(f"{where}: expected a flat drawing in the XY plane, got a 3-D entity: {label} with "
                      f"extrusion ({n[0]:.3g}, {n[1]:.3g}, {n[2]:.3g})")


def _flat(points, where, label, scale):
    z = [float(p[2]) for p in points if len(p) > 2]
    if z and max(z) - min(z) > _FLAT_TOL * max(1.0, scale):
        raise ConfigError(f"{where}: expected a flat drawing in the XY plane, got a 3-D entity: {label} with z "
                          f"from {min(z):.6g} to {max(z):.6g}")


def _xy(v):
    return (float(v[0]), float(v[1]))


def _spline_segments(e, where, label):
    tool = e.construction_tool()
    pts = list(tool.control_points)
    _flat(pts, where, label, max(1.0, float(np.ptp(np.array([_xy(p) for p in pts]), axis=0).max())))
    weights = list(tool.weights()) if tool.is_rational else []
    rational = bool(weights) and max(weights) - min(weights) > 1e-12 * max(weights)
    if not rational and tool.degree in (1, 2, 3) and tool.is_clamped:
        cls = {1: Line, 2: QuadraticBezier, 3: CubicBezier}[tool.degree]
        out = []
        for ctrl in tool.bezier_decomposition():
            ctrl = [_xy(p) for p in ctrl]
            if len(set(ctrl)) > 1:
                out.append(cls(*ctrl))
        return out
    # rational (NURBS) or unusual splines: cubic Bezier pieces that approximate it closely
    return [CubicBezier(*[_xy(p) for p in b.control_points])
            for b in tool.cubic_bezier_approximation(level=7)]


def _dxf_piece(e, where):
    """A _Piece (or None for an entity that is no part of an outline)."""
    kind = e.dxftype()
    label = f"{kind} {e.dxf.handle}"
    if kind in _DXF_3D:
        raise ConfigError(f"{where}: expected a flat drawing in the XY plane, got a 3-D entity: {label}")
    if kind not in _DXF_CURVES:
        return None
    if kind == "LINE":
        a, b = e.dxf.start, e.dxf.end
        _flat([a, b], where, label, max(abs(a[0]), abs(a[1]), abs(b[0]), abs(b[1]), 1.0))
        if _xy(a) == _xy(b):
            return None
        return _Piece([Line(_xy(a), _xy(b))], label)
    if kind == "POLYLINE":
        mode = e.get_mode()
        if mode in ("AcDbPolyFaceMesh", "AcDbPolygonMesh"):
            raise ConfigError(f"{where}: expected a flat drawing in the XY plane, got a 3-D entity: {label} "
                              f"(a {'polyface' if 'Face' in mode else 'polygon'} mesh)")
        verts = [v for v in e.vertices if not v.dxf.flags & 16]   # skip spline frame control points
        locs = [v.dxf.location for v in verts]
        if mode == "AcDb3dPolyline":
            _flat(locs, where, label, 1.0)
            pts = [(p[0], p[1], 0.0) for p in locs]
            mirror = None
        else:
            mirror = _ocs_mirror(e, where, label)
            pts = [(p[0], p[1], v.dxf.get("bulge", 0.0)) for p, v in zip(locs, verts)]
        segs = _polyline_segments(pts, e.is_closed)
        closed = e.is_closed
    elif kind == "LWPOLYLINE":
        mirror = _ocs_mirror(e, where, label)
        segs = _polyline_segments(list(e.get_points("xyb")), e.closed)
        closed = e.closed
    elif kind in ("ARC", "CIRCLE"):
        mirror = _ocs_mirror(e, where, label)
        c, r = _xy(e.dxf.center), float(e.dxf.radius)
        if r <= 0:
            return None
        if kind == "CIRCLE":
            segs, closed = [Arc(c, r, 0.0, 2.0 * math.pi)], True
        else:
            a0 = float(e.dxf.start_angle)
            sweep = (float(e.dxf.end_angle) - a0) % 360.0 or 360.0
            start = math.radians(a0)
            segs, closed = [Arc(c, r, start, start + math.radians(sweep))], sweep == 360.0
    elif kind == "ELLIPSE":
        ex = np.asarray(tuple(e.dxf.extrusion), dtype=float)
        ex = ex / np.linalg.norm(ex)
        major = e.dxf.major_axis
        if abs(ex[0]) > _PLANE_TOL or abs(ex[1]) > _PLANE_TOL or abs(float(major[2])) > _FLAT_TOL * abs(major):
            raise ConfigError(f"{where}: expected a flat drawing in the XY plane, got a 3-D entity: {label}")
        rx = math.hypot(float(major[0]), float(major[1]))
        ry = rx * float(e.dxf.ratio)
        rot = math.atan2(float(major[1]), float(major[0]))
        t0, t1 = float(e.dxf.start_param), float(e.dxf.end_param)
        span = (t1 - t0) % (2.0 * math.pi)
        if span <= 1e-12:
            span = 2.0 * math.pi
        sense = 1.0 if ex[2] > 0 else -1.0   # seen from -Z the parameter runs clockwise
        segs = [EllipticalArc(_xy(e.dxf.center), rx, ry, rot, sense * t0, sense * (t0 + span))]
        closed = span >= 2.0 * math.pi - 1e-12
        mirror = None
    else:  # SPLINE
        segs = _spline_segments(e, where, label)
        closed = bool(e.closed)
        mirror = None
    if not segs:
        return None
    if mirror is not None:
        segs = transform_segments(segs, mirror)
    return _Piece(segs, label, closed=closed)


def _dxf_entities(doc, where, *, layer=None, block=None, handle=None):
    if block is not None:
        blk = doc.blocks.get(block)
        if blk is None:
            names = sorted(b.name for b in doc.blocks if not b.name.startswith("*"))
            raise ConfigError(f"{where}: block: expected one of the file's blocks "
                              f"({', '.join(names) or 'none'}), got {block!r}")
        space, space_name = blk, f"block {block!r}"
    else:
        space, space_name = doc.modelspace(), "model space"
    entities = list(space)
    if handle is not None:
        if not any(e.dxf.handle.upper() == handle.upper() for e in entities):
            raise ConfigError(f"{where}: handle: expected the handle of an entity in {space_name}, got "
                              f"{handle!r}")
    if layer is not None:
        layers = sorted({e.dxf.layer for e in entities if e.dxftype() in _DXF_CURVES})
        entities = [e for e in entities if e.dxf.layer.lower() == layer.lower()]
        if not any(e.dxftype() in _DXF_CURVES for e in entities):
            raise ConfigError(f"{where}: layer: expected a layer with outline entities (one of "
                              f"{', '.join(layers) or 'none'}), got {layer!r}, which holds none")
    return entities, space_name


def read_dxf(path, *, layer=None, block=None, handle=None, tolerance=None, units=None,
             where=None) -> CadOutline:
    """Read a part's outline and holes from a DXF file (with ezdxf).

    Parameters
    ----------
    path : str
        The DXF file (ASCII or binary).
    layer, block, handle : str, optional
        Read only the entities on one layer, or those of one block
        definition; take the outer loop through the entity with this handle
        (for a sheet of several parts).
    tolerance : float, optional
        Distance within which ends meet, in the file's units (default
        :data:`CHAIN_TOL` times ``max(1, extent)``).
    units : str, optional
        Units wanted for the part ("mm", "cm", "m", "in", "um"); default: the
        file's ``$INSUNITS`` (imperial units other than inches become inches;
        unitless files are millimetres).
    where : str, optional
        Prefix of error messages (default: the path).

    Returns
    -------
    CadOutline

    Raises
    ------
    ConfigError
        A file that is not DXF (binary data, a DWG) or is corrupt, a 3-D
        entity, an empty layer, an unknown block or handle, an open gap
        larger than the tolerance (where it is), several outer loops (their
        handles, and how to choose one), no closed loop.
    GeometryError
        A self-intersecting loop, a loop inside a hole.
    """
    import ezdxf

    where = where or os.fspath(path)
    doc = _read_dxf_doc(path, where)
    insunits = int(doc.header.get("$INSUNITS", 0) or 0)
    if insunits == 0:
        part_units, scale = units or "mm", 1.0
        unit_note = f"unitless ($INSUNITS 0), taken as {part_units}"
    elif insunits in _INSUNITS:
        name, mm_per, default = _INSUNITS[insunits]
        part_units = units or default
        scale = mm_per / _MM[part_units]
        unit_note = f"{part_units} from $INSUNITS {insunits} ({name})"
        if scale != 1:
            unit_note += f", scaled by {scale:g}"
    else:
        raise ConfigError(f"{where}: expected drawing units the part file knows (in, ft, mm, cm, m, um, ...), "
                          f"got $INSUNITS {insunits} ({ezdxf.units.unit_name(insunits)})")
    entities, space_name = _dxf_entities(doc, where, layer=layer, block=block, handle=handle)
    pieces = []
    for e in entities:
        p = _dxf_piece(e, where)
        if p is not None:
            pieces.append(p)
        if len(pieces) > MAX_ENTITIES:
            raise ConfigError(f"{where}: expected at most {MAX_ENTITIES} outline entities, got more")
    hint = _dxf_hint(entities, layer, block)
    if not pieces:
        raise ConfigError(f"{where}: expected LINE, ARC, CIRCLE, LWPOLYLINE, POLYLINE, ELLIPSE or SPLINE "
                          f"entities in {space_name}{' on layer ' + repr(layer) if layer else ''}, got none{hint}")
    note = (f"{os.path.basename(os.fspath(path))}: {len(pieces)} entities in {space_name}"
            + (f" on layer {layer!r}" if layer else "") + f", units {unit_note}")
    return _finish(pieces, where, tolerance, scale, part_units, note,
                   pick=None if handle is None else _handle_label(entities, handle),
                   pick_hint=hint)


def _handle_label(entities, handle):
    for e in entities:
        if e.dxf.handle.upper() == handle.upper():
            return f"{e.dxftype()} {e.dxf.handle}"
    return handle  # pragma: no cover - checked before


def _dxf_hint(entities, layer, block):
    """How to choose one part from a sheet: the keys and the choices the file offers."""
    layers = sorted({e.dxf.layer for e in entities if e.dxftype() in _DXF_CURVES})
    inserts = [e for e in entities if e.dxftype() == "INSERT"]
    bits = []
    if not block and inserts:
        names = sorted({e.dxf.name for e in inserts})
        bits.append("block: " + ", ".join(names[:6]))
    if not layer and len(layers) > 1:
        bits.append("layer: " + ", ".join(layers[:6]))
    choose = "; choose one part with 'handle:' (the handle of one of its entities)"
    return choose + ("".join(f", or {b}" for b in bits)) + " in a part file's outline: {dxf: ...}"


def _read_dxf_doc(path, where):
    import ezdxf

    _check_file(path, where)
    with open(path, "rb") as fh:
        head = fh.read(32)
    if head.startswith(b"AC10") and head[4:6].isdigit():
        raise ConfigError(f"{where}: expected a DXF file, got a DWG drawing (binary AutoCAD format); "
                          "export it as DXF")
    if not head.startswith(b"AutoCAD Binary DXF") and b"\x00" in head:
        raise ConfigError(f"{where}: expected a DXF file (text or binary DXF), got binary data")
    try:
        return ezdxf.readfile(path)
    except ezdxf.DXFStructureError as err:
        raise ConfigError(f"{where}: expected a DXF file, got a corrupt one ({_first_line(err)})") from None
    except (UnicodeDecodeError, ValueError, IndexError, KeyError, TypeError) as err:
        raise ConfigError(f"{where}: expected a DXF file, got unreadable data ({_first_line(err)})") from None
    except OSError as err:
        raise ConfigError(f"{where}: cannot read file ({err.strerror or err})") from None


def _first_line(err) -> str:
    text = str(err).strip().splitlines()
    return (text[0] if text else type(err).__name__)[:120]


def _check_file(path, where):
    path = os.fspath(path)
    if not os.path.exists(path):
        raise ConfigError(f"{where}: no such file")
    if os.path.isdir(path):
        raise ConfigError(f"{where}: expected a CAD file, got a directory")
    size = os.path.getsize(path)
    if size > MAX_CAD_BYTES:
        raise ConfigError(f"{where}: file too large to be a part ({size} bytes; expected at most {MAX_CAD_BYTES})")
    if size == 0:
        raise ConfigError(f"{where}: expected a drawing, got an empty file")


def _finish(pieces, where, tolerance, scale, units, note, *, pick=None, pick_hint="", matrix=None):
    """Scale the pieces to the part's units, chain, classify; the CadOutline."""
    m = np.diag([scale, scale]) if matrix is None else matrix
    if not np.allclose(m, np.eye(2), rtol=0, atol=0):
        for p in pieces:
            p.segments = transform_segments(p.segments, m)
    extent = _extent(pieces)
    if tolerance is None:
        tol = CHAIN_TOL * max(1.0, extent)
    else:
        tol = float(tolerance) * abs(np.linalg.det(m)) ** 0.5
    loops = chain_loops(pieces, where, tol=tol)
    rel = max(tol / max(1.0, extent), 1e-12)
    outer, holes = _classify(loops, where, rel, pick=pick, pick_hint=pick_hint)
    note += f"; outline of {len(outer.segments)} segments" + (f", {len(holes)} hole{'s' * (len(holes) != 1)}"
                                                               if holes else ", no holes")
    return CadOutline(outer, holes, units, note, rel)


# ---------------------------------------------------------------------------
# SVG files
# ---------------------------------------------------------------------------

_LENGTH = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Z%]*)\s*$")


def _svg_shape_segments(shape, where, label):
    """A shape's own (untransformed) segments and whether it is closed; None for no geometry."""
    import svgelements as se

    from .svg_path import svg_subpaths

    if isinstance(shape, se.Path):
        d = shape.values.get("d") or ""
        if not d.strip():
            return []
        return [(segs, closed) for segs, closed in svg_subpaths(d, f"{where}: {label}")]
    if isinstance(shape, se.Rect):
        x, y, w, h = (float(v or 0.0) for v in (shape.x, shape.y, shape.width, shape.height))
        if w <= 0 or h <= 0:
            return []
        rx, ry = float(shape.rx or 0.0), float(shape.ry or 0.0)
        if rx <= 0 and ry <= 0:
            pts = [(x, y), (x + w, y), (x + w, y + h), (x, y + h)]
            return [([Line(pts[i], pts[(i + 1) % 4]) for i in range(4)], True)]
        rx, ry = min(rx or ry, 0.5 * w), min(ry or rx, 0.5 * h)
        h2 = 0.5 * math.pi

        def corner(cx, cy, a):
            if rx == ry:
                return Arc((cx, cy), rx, a, a + h2)
            return EllipticalArc((cx, cy), rx, ry, 0.0, a, a + h2)

        segs = [corner(x + w - rx, y + ry, -h2), corner(x + w - rx, y + h - ry, 0.0),
                corner(x + rx, y + h - ry, h2), corner(x + rx, y + ry, math.pi)]
        out = []
        for i, s in enumerate(segs):
            out.append(s)
            nxt = segs[(i + 1) % 4]
            a, b = tuple(map(float, s.end_point)), tuple(map(float, nxt.start_point))
            if np.hypot(a[0] - b[0], a[1] - b[1]) > 1e-12 * max(w, h):
                out.append(Line(a, b))
        return [(out, True)]
    if isinstance(shape, (se.Ellipse, se.Circle)):
        cx, cy = float(shape.cx or 0.0), float(shape.cy or 0.0)
        rx, ry = float(shape.rx or 0.0), float(shape.ry or 0.0)
        if rx <= 0 or ry <= 0:
            return []
        if rx == ry:
            return [([Arc((cx, cy), rx, 0.0, 2.0 * math.pi)], True)]
        return [([EllipticalArc((cx, cy), rx, ry, 0.0, 0.0, 2.0 * math.pi)], True)]
    if isinstance(shape, (se.Polygon, se.Polyline)):
        pts = [(float(p.x), float(p.y)) for p in shape.points]
        closed = isinstance(shape, se.Polygon)
        n = len(pts)
        segs = [Line(pts[i], pts[(i + 1) % n]) for i in range(n if closed else n - 1) if pts[i] != pts[(i + 1) % n]]
        return [(segs, closed)] if segs else []
    if isinstance(shape, se.SimpleLine):
        a = (float(shape.x1 or 0.0), float(shape.y1 or 0.0))
        b = (float(shape.x2 or 0.0), float(shape.y2 or 0.0))
        return [([Line(a, b)], False)] if a != b else []
    return []


def _svg_units(svg, asked, where):
    """(scale from svgelements' px to the part's units, part units, note)."""
    width = str(svg.values.get("width", "") or "")
    m = _LENGTH.match(width)
    unit = m.group(2).lower() if m else ""
    if unit in _SVG_MM and svg.width:
        units = asked or (unit if unit in _MM else "mm")
        # the root's width in part units over its width in svgelements' px (its own px per mm is
        # rounded: 3.7795296), so that the viewBox maps exactly
        return (float(m.group(1)) * _SVG_MM[unit] / _MM[units]) / float(svg.width), units, f"width {width.strip()}"
    # no real unit: one user unit (of the viewBox, else px) is one part unit
    units = asked or "mm"
    vb = svg.viewbox
    user_per_px = 1.0
    if vb is not None and svg.width:
        user_per_px = float(vb.width) / float(svg.width)
    what = "no width with a unit" if not width else f"width {width.strip()!r} without a unit"
    return user_per_px, units, f"{what}: user units taken as {units}"


def read_svg_file(path, *, id=None, tolerance=None, units=None, where=None) -> CadOutline:
    """Read a part's outline and holes from an SVG file (with svgelements).

    Every path (all its subpaths), rect, circle, ellipse, polygon, polyline
    and line is read with its transforms, then scaled to the part's units and
    flipped to y up. Closed shapes are loops; open ones are chained like the
    loose entities of a DXF file.

    Parameters
    ----------
    path : str
    id : str, optional
        Read only the element with this id (a shape, or a group whose shapes
        are read).
    tolerance : float, optional
        Distance within which ends meet, in the part's units.
    units : str, optional
        Units wanted for the part (default: the root's width unit, else mm).
    where : str, optional
        Prefix of error messages.

    Returns
    -------
    CadOutline

    Raises
    ------
    ConfigError
        Not an SVG file (binary data, bad XML), an unknown id, no shapes,
        open ends, several outer loops (with their ids), no closed loop.
    """
    import xml.etree.ElementTree as ET

    import svgelements as se

    where = where or os.fspath(path)
    _check_file(path, where)
    with open(path, "rb") as fh:
        raw = fh.read()
    if b"\x00" in raw[:4096]:
        raise ConfigError(f"{where}: expected an SVG text file, got binary data")
    try:
        svg = se.SVG.parse(path, reify=False)
    except ET.ParseError as err:
        raise ConfigError(f"{where}: expected an SVG file, got malformed XML ({_first_line(err)})") from None
    except (ValueError, TypeError, AttributeError, IndexError, KeyError) as err:
        raise ConfigError(f"{where}: expected an SVG file, got unreadable data ({_first_line(err)})") from None
    if not isinstance(svg, se.SVG):
        raise ConfigError(f"{where}: expected an SVG file (an <svg> root element), got none")
    shapes = [e for e in svg.elements() if isinstance(e, se.Shape)]
    if id is not None:
        target = svg.get_element_by_id(id)
        if target is None:
            ids = [e.id for e in svg.elements() if getattr(e, "id", None) and e is not svg]
            known = ", ".join(map(repr, ids[:10])) or "none"
            raise ConfigError(f"{where}: id: expected the id of an element ({known}), got {id!r}")
        if isinstance(target, se.Shape):
            shapes = [target]
        else:
            shapes = [e for e in target.select() if isinstance(e, se.Shape)] if hasattr(target, "select") else []
    scale, part_units, unit_note = _svg_units(svg, units, where)
    page_height = float(svg.height or 0.0) * scale
    pieces = []
    for k, shape in enumerate(shapes):
        label = f"{shape.values.get('tag', type(shape).__name__.lower())}#{shape.id}" if shape.id \
            else f"{shape.values.get('tag', type(shape).__name__.lower())} {k + 1}"
        t = shape.transform
        matrix = np.array([[t.a, t.c], [t.b, t.d]], dtype=float)
        offset = np.array([t.e, t.f], dtype=float)
        if abs(np.linalg.det(matrix)) <= 1e-300:
            continue
        # element coordinates -> px -> part units, y flipped about the page's middle (y up from its bottom)
        flip = np.diag([scale, -scale])
        for segs, closed in _svg_shape_segments(shape, where, label):
            segs = transform_segments(segs, flip @ matrix, flip @ offset + [0.0, page_height])
            pieces.append(_Piece(segs, label, closed=closed))
        if len(pieces) > MAX_ENTITIES:
            raise ConfigError(f"{where}: expected at most {MAX_ENTITIES} shapes, got more")
    ids = [s.id for s in shapes if s.id]
    hint = ("; choose one with 'id:' (" + ", ".join(map(repr, ids[:8])) + ") in a part file's outline: "
            "{svg_file: ...}") if ids else "; choose one with 'id:' in a part file's outline: {svg_file: ...}"
    if not pieces:
        raise ConfigError(f"{where}: expected a path, rect, circle, ellipse, polygon, polyline or line"
                          f"{' in element ' + repr(id) if id else ''}, got none")
    note = (f"{os.path.basename(os.fspath(path))}: {len(pieces)} shapes"
            + (f" in {id!r}" if id else "") + f", units {part_units} ({unit_note})")
    return _finish(pieces, where, tolerance, 1.0, part_units, note, pick_hint=hint)


# ---------------------------------------------------------------------------
# Both
# ---------------------------------------------------------------------------


def read_cad(path, *, units=None, where=None, **options) -> CadOutline:
    """Read a DXF or SVG file, chosen by the suffix (see :func:`read_dxf`, :func:`read_svg_file`).

    Raises
    ------
    ConfigError
        A suffix other than ``.dxf`` or ``.svg``, and everything the readers raise.
    """
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if suffix == ".dxf":
        return read_dxf(path, units=units, where=where, **options)
    if suffix == ".svg":
        return read_svg_file(path, units=units, where=where, **options)
    raise ConfigError(f"{where or path}: expected a CAD file ending in .dxf or .svg, got {suffix or 'no suffix'!r}")


# ---------------------------------------------------------------------------
# feederplan import: the equivalent part file
# ---------------------------------------------------------------------------


def _segment_yaml(s) -> str:
    import json

    def pt(p):
        return json.dumps([float(p[0]), float(p[1])])

    if isinstance(s, Line):
        return f"line: [{pt(s.start)}, {pt(s.end)}]"
    if isinstance(s, Arc):
        return (f"arc: {{center: {pt(s.center)}, radius: {float(s.radius)!r}, "
                f"start_deg: {math.degrees(s.start)!r}, end_deg: {math.degrees(s.end)!r}}}")
    if isinstance(s, EllipticalArc):
        return (f"ellipse_arc: {{center: {pt(s.center)}, rx: {float(s.rx)!r}, ry: {float(s.ry)!r}, "
                f"rotation_deg: {math.degrees(s.rotation)!r}, start_deg: {math.degrees(s.start)!r}, "
                f"end_deg: {math.degrees(s.end)!r}}}")
    return "bezier: [" + ", ".join(pt(p) for p in s._control) + "]"


def part_file_yaml(part_file) -> str:
    """The part file (YAML text) equivalent to a part read from a CAD file.

    The outline is written as a ``path:`` of ``line:``, ``arc:``,
    ``ellipse_arc:`` and ``bezier:`` segments (arcs stay arcs), the holes as
    the polygons feederplan samples them into, the centre of mass as a
    comment to uncomment and edit, the friction and feeder settings as
    values to edit. Reading the text back gives the same part (to rounding
    of the arcs' angles to degrees and back).

    Parameters
    ----------
    part_file : PartFile
        From :func:`feederplan.readwrite.config.load_part_file` on a ``.dxf`` or
        ``.svg`` file.

    Returns
    -------
    str
    """
    import json

    import yaml

    pf = part_file
    part = pf.part
    if not part.segments:
        raise ConfigError(f"{pf.path}: expected a part read from a DXF or SVG file, got one without segments")
    out = [f"# Imported by 'feederplan import' from {pf.note}.",
           "# The outline keeps the drawing's exact curves; the holes are the polygons feederplan",
           "# samples them into. Edit the centre of mass, the friction and the feeder settings below.",
           yaml.safe_dump({"name": part.name}, default_flow_style=False).strip(),
           f"units: {part.units}",
           "outline:",
           "  path:"]
    out += [f"    - {_segment_yaml(s)}" for s in part.segments]
    if part.holes:
        out.append("holes:")
        for h in part.holes:
            out.append("  - " + json.dumps([[float(x), float(y)] for x, y in h]))
    c = part.com
    out += [f"# com: {json.dumps([float(c[0]), float(c[1])])}   # the area centroid with the holes; "
            "uncomment and edit for a part that is not uniform",
            "friction:",
            f"  mu: {pf.friction.to_json()!r}    # fence friction: a value, or a range [min, max]",
            "# feeder:",
            "#   model: push          # or conveyor",
            "#   delta_deg: [5, 175]  # push directions (push model)",
            "#   beta_deg: [10, 75]   # fence angles (conveyor model)",
            ""]
    return "\n".join(out)
