"""Reading a part's outline and holes from a DXF file (with ezdxf).

:func:`read_dxf` reads LINE, ARC, CIRCLE, LWPOLYLINE and POLYLINE (with
bulges), ELLIPSE and SPLINE entities into the exact segments of
:mod:`feederplan.geometry.segments` (arcs stay arcs, clamped splines of
degree 1 to 3 become their Bezier pieces), then chains and classifies them
(:mod:`feederplan.readwrite.cad_loops`). :func:`feederplan.readwrite.cad.read_cad`
chooses this reader for a ``.dxf`` file.

Conventions
-----------
* Model space (or one block, ``block:``), world coordinates, y up, in the
  units of ``$INSUNITS``; entities in the XY plane only (an extrusion of -Z,
  a mirrored OCS, is read correctly; anything tilted is 3-D).
* *ezdxf* is the maintained pure-Python DXF library (reads ASCII and binary
  DXF of every AutoCAD version, knows OCS, bulges and B-splines); it is
  imported only when a DXF file is read.

References
----------
.. [1] Autodesk, "DXF Reference" (AutoCAD 2012): LINE, ARC, CIRCLE,
   LWPOLYLINE (bulge = tan(angle / 4)), POLYLINE, ELLIPSE, SPLINE, the
   arbitrary axis algorithm (OCS), header variable $INSUNITS.

Examples
--------
>>> import ezdxf, tempfile, os
>>> doc = ezdxf.new(units=1)  # $INSUNITS 1: inches
>>> _ = doc.modelspace().add_lwpolyline([(0, 0), (2, 0), (2, 1), (0, 1)], close=True)
>>> path = os.path.join(tempfile.mkdtemp(), "plate.dxf")
>>> doc.saveas(path)
>>> cad = read_dxf(path)
>>> cad.units, cad.outline.area, cad.holes
('in', 2.0, ())
"""

from __future__ import annotations

import logging
import math
import os

import numpy as np

from ..errors import ConfigError, FeederplanError
from ..geometry.segments import Arc, CubicBezier, EllipticalArc, Line, QuadraticBezier
from ..geometry.transform import transform_segments
from ..tolerances import FLAT_TOL, PLANE_TOL
from .cad_checks import _MM, MAX_ENTITIES, _check_file, _first_line, sniff_file
from .cad_loops import CadOutline, _finish, _Piece

__all__ = ["read_dxf"]

_BOM = b"\xef\xbb\xbf"

# $INSUNITS code -> (name, millimetres per unit, the part unit it becomes when none is asked for)
_INSUNITS = {
    1: ("in", 25.4, "in"), 2: ("ft", 304.8, "in"), 4: ("mm", 1.0, "mm"), 5: ("cm", 10.0, "cm"),
    6: ("m", 1000.0, "m"), 8: ("microinch", 25.4e-6, "in"), 9: ("mil", 25.4e-3, "in"),
    10: ("yd", 914.4, "in"), 13: ("um", 1e-3, "um"), 14: ("dm", 100.0, "mm"),
}
# entity types that are solids or surfaces, never a flat outline
_DXF_3D = ("3DFACE", "3DSOLID", "BODY", "REGION", "MESH", "SURFACE", "EXTRUDEDSURFACE",
           "LOFTEDSURFACE", "REVOLVEDSURFACE", "SWEPTSURFACE", "PLANESURFACE", "POLYFACE", "POLYMESH")
_DXF_CURVES = ("LINE", "ARC", "CIRCLE", "LWPOLYLINE", "POLYLINE", "ELLIPSE", "SPLINE")


# ---------------------------------------------------------------------------
# Entities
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
    if abs(n[0]) <= PLANE_TOL and abs(n[1]) <= PLANE_TOL:
        return None if n[2] > 0 else np.diag([-1.0, 1.0])
    raise ConfigError(f"{where}: expected a flat drawing in the XY plane, got a 3-D entity: {label} with "
                      f"extrusion ({n[0]:.3g}, {n[1]:.3g}, {n[2]:.3g})")


def _flat(points, where, label, scale):
    z = [float(p[2]) for p in points if len(p) > 2]
    if z and max(z) - min(z) > FLAT_TOL * max(1.0, scale):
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
        if abs(ex[0]) > PLANE_TOL or abs(ex[1]) > PLANE_TOL or abs(float(major[2])) > FLAT_TOL * abs(major):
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


def _guarded_piece(e, where):
    """:func:`_dxf_piece`, with ezdxf's own errors on a damaged entity turned into one line."""
    try:
        return _dxf_piece(e, where)
    except FeederplanError:
        raise
    except Exception as err:  # noqa: BLE001 - a damaged entity: missing groups, bad numbers, ...
        try:
            label = f"{e.dxftype()} {e.dxf.handle}"
        except Exception:  # noqa: BLE001
            label = "an entity"
        raise ConfigError(f"{where}: expected a readable {label}, got a damaged one "
                          f"({type(err).__name__}: {_first_line(err)})") from None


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
        definition; take the loop through the entity with this handle as the
        outline, the loops inside it as its holes (one part of a nesting
        sheet, or inside a drawing frame).
    tolerance : float, optional
        Distance within which ends meet, in the file's units (default
        :data:`~feederplan.readwrite.cad_loops.CHAIN_TOL` times ``max(1, extent)``).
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
        p = _guarded_piece(e, where)
        if p is not None:
            pieces.append(p)
        if len(pieces) > MAX_ENTITIES:
            raise ConfigError(f"{where}: expected at most {MAX_ENTITIES} outline entities, got more")
    hint = _dxf_hint(entities, layer, block)
    if not pieces:     # nothing to pick a handle of: name only the blocks and layers there are
        others = _dxf_hint(entities, layer, block, choose=False)
        raise ConfigError(f"{where}: expected LINE, ARC, CIRCLE, LWPOLYLINE, POLYLINE, ELLIPSE or SPLINE "
                          f"entities in {space_name}{' on layer ' + repr(layer) if layer else ''}, got none{others}")
    note = (f"{os.path.basename(os.fspath(path))}: {len(pieces)} entities in {space_name}"
            + (f" on layer {layer!r}" if layer else "") + f", units {unit_note}")
    return _finish(pieces, where, tolerance, scale, part_units, note,
                   pick=None if handle is None else _handle_label(entities, handle),
                   pick_hint=hint, file=os.path.basename(os.fspath(path)),
                   texts=sum(e.dxftype() in _DXF_TEXTS for e in entities))


def _handle_label(entities, handle):
    for e in entities:
        if e.dxf.handle.upper() == handle.upper():
            return f"{e.dxftype()} {e.dxf.handle}"
    return handle  # pragma: no cover - checked before


#: Entities that are writing on a drawing (a frame's title, a part number), not geometry.
_DXF_TEXTS = frozenset({"TEXT", "MTEXT", "ATTDEF"})


def _dxf_hint(entities, layer, block, *, choose=True):
    """How to choose one part from a sheet: the keys and the choices the file offers.

    With ``choose=False`` (no outline entity to pick a handle of) only the
    other blocks and layers, or nothing.
    """
    layers = sorted({e.dxf.layer for e in entities if e.dxftype() in _DXF_CURVES})
    inserts = [e for e in entities if e.dxftype() == "INSERT"]
    bits = []
    if not block and inserts:
        names = sorted({e.dxf.name for e in inserts})
        bits.append("block: " + ", ".join(names[:6]))
    if not layer and len(layers) > 1:
        bits.append("layer: " + ", ".join(layers[:6]))
    if not choose:
        return ("; read another with " + ", or ".join(bits) + " in a part file's outline: {dxf: ...}") if bits else ""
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
    if not head.startswith(b"AutoCAD Binary DXF") and (b"\x00" in head or sniff_file(path) == "binary"):
        raise ConfigError(f"{where}: expected a DXF file (text or binary DXF), got binary data that is not DXF")
    quiet = logging.getLogger("ezdxf")     # its notes on a damaged file ("Ignored invalid ...") are no part's
    level = quiet.level
    quiet.setLevel(logging.ERROR)
    try:
        if head.startswith(_BOM):     # ezdxf takes the byte-order mark for part of the first group code
            with open(path, encoding="utf-8-sig", errors="surrogateescape") as fh:
                return ezdxf.read(fh)
        return ezdxf.readfile(path)
    except ezdxf.DXFStructureError as err:
        raise ConfigError(f"{where}: expected a DXF file, got a corrupt one ({_first_line(err)})") from None
    except OSError as err:
        if err.errno is None:         # ezdxf's "is not a DXF file": no 0 / SECTION group at the start
            raise ConfigError(f"{where}: expected a DXF file (text starting with the groups 0 and SECTION), "
                              "got a text file that is not DXF") from None
        raise ConfigError(f"{where}: cannot read file ({err.strerror or err})") from None
    except Exception as err:  # noqa: BLE001 - ezdxf on a damaged file: StopIteration, ValueError, ... never a traceback
        raise ConfigError(f"{where}: expected a DXF file, got unreadable data "
                          f"({type(err).__name__}: {_first_line(err)})") from None
    finally:
        quiet.setLevel(level)
