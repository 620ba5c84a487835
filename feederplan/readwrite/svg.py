"""Reading a part's outline and holes from an SVG file (with svgelements).

:func:`read_svg_file` reads every shape of the file (path, rect, circle,
ellipse, polygon, polyline, line) into the exact segments of
:mod:`feederplan.geometry.segments`, in the part's units and flipped to y
up, then chains and classifies them (:mod:`feederplan.readwrite.cad_loops`).
Path data goes through :func:`feederplan.readwrite.svg_path.svg_subpaths`.
:func:`feederplan.readwrite.cad.read_cad` chooses this reader for a ``.svg``
file.

Conventions
-----------
* Every shape with all its transforms, the viewBox and the root's width and
  height applied, then y flipped (y up from the page's bottom edge), so that
  the part looks as it does in a browser (the ``svg:`` key of a part file, by
  contrast, reads path data as written).
* When the root's width and height carry a real unit (mm, cm, in, pt, pc,
  px = 1/96 in) lengths are real; otherwise one user unit is one unit of the
  part file (``units:``, mm by default).
* svgelements is imported only when an SVG file is read (see
  :mod:`feederplan.readwrite.cad` for why this library).

References
----------
.. [1] W3C, "Scalable Vector Graphics (SVG) 1.1 (Second Edition)", 2011,
   sections 7 (coordinate systems, viewBox, units) and 9 (basic shapes).

Examples
--------
>>> import tempfile, os
>>> path = os.path.join(tempfile.mkdtemp(), "plate.svg")
>>> with open(path, "w") as f:
...     _ = f.write('<svg xmlns="http://www.w3.org/2000/svg" width="20mm" height="10mm" '
...                 'viewBox="0 0 20 10"><rect width="20" height="10"/><circle cx="5" cy="5" r="2"/></svg>')
>>> cad = read_svg_file(path)
>>> cad.units, cad.outline.area, len(cad.holes)
('mm', 200.0, 1)
"""

from __future__ import annotations

import math
import os
import re

import numpy as np

from ..errors import ConfigError
from ..geometry.segments import Arc, EllipticalArc, Line
from ..geometry.transform import transform_segments
from .cad_checks import _MM, MAX_ENTITIES, _check_file, _first_line
from .cad_loops import CadOutline, _finish, _Piece

__all__ = ["read_svg_file"]

id_ = id     # the builtin, before `read_svg_file`'s parameter `id` hides it

# SVG lengths: millimetres per unit
_SVG_MM = {"mm": 1.0, "cm": 10.0, "in": 25.4, "pt": 25.4 / 72, "pc": 25.4 / 6, "q": 0.25, "px": 25.4 / 96}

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
        The id of the outline's shape (its holes are the loops inside it, so
        one part may be picked from a sheet or a drawing frame), or of a
        group whose shapes alone are read.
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
    except OSError as err:
        raise ConfigError(f"{where}: cannot read file ({err.strerror or err})") from None
    except Exception as err:  # noqa: BLE001 - svgelements on a damaged file: an unknown encoding, ... never a traceback
        raise ConfigError(f"{where}: expected an SVG file, got unreadable data "
                          f"({type(err).__name__}: {_first_line(err)})") from None
    if not isinstance(svg, se.SVG):
        raise ConfigError(f"{where}: expected an SVG file (an <svg> root element), got none")
    shapes = [e for e in svg.elements() if isinstance(e, se.Shape)]
    pick = None
    if id is not None:
        target = svg.get_element_by_id(id)
        if target is None:
            ids = [e.id for e in svg.elements() if getattr(e, "id", None) and e is not svg]
            known = ", ".join(map(repr, ids[:10])) or "none"
            raise ConfigError(f"{where}: id: expected the id of an element ({known}), got {id!r}")
        if isinstance(target, se.Shape):
            pick = f"{target.values.get('tag', type(target).__name__.lower())}#{target.id}"
        else:
            shapes = [e for e in target.select() if isinstance(e, se.Shape)] if hasattr(target, "select") else []
    # a shape without an id is picked by the id of the innermost group around it (not the root's)
    group_of = {}
    for e in svg.elements():
        if isinstance(e, se.Group) and e is not svg and getattr(e, "id", None) and hasattr(e, "select"):
            inside = [s for s in e.select() if isinstance(s, se.Shape)]
            if len(inside) < len(shapes):
                group_of.update({id_(s): e.id for s in inside})
    scale, part_units, unit_note = _svg_units(svg, units, where)
    page_height = float(svg.height or 0.0) * scale
    pieces = []
    for k, shape in enumerate(shapes):
        tag = shape.values.get('tag', type(shape).__name__.lower())
        label = f"{tag}#{shape.id}" if shape.id else f"{tag} {k + 1}" + (
            f" in g#{group_of[id_(shape)]}" if id_(shape) in group_of else "")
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
    note = (f"{os.path.basename(os.fspath(path))}: {len(pieces)} shape{'s' * (len(pieces) != 1)}"
            + (f" in {id!r}" if id and pick is None else "") + f", units {part_units} ({unit_note})")
    texts = sum(isinstance(e, se.Text) for e in (svg.elements() if pick is None and id is None else ()))
    return _finish(pieces, where, tolerance, 1.0, part_units, note, pick=pick, pick_hint=hint, pick_key="id",
                   file=os.path.basename(os.fspath(path)), texts=texts)
