"""Reading parts from CAD files: DXF drawings (ezdxf) and SVG files (svgelements).

A CAD drawing is rarely one clean polyline: it is a heap of LINE, ARC,
CIRCLE, polyline, ELLIPSE and SPLINE entities (or SVG shapes) drawn in any
order and direction. :func:`read_cad` turns them into the exact outline
segments of :mod:`feederplan.geometry.segments` (arcs stay :class:`~feederplan.geometry.segments.Arc`\\ s,
splines become Bezier pieces), chains loose pieces into closed loops whose
ends meet within a tolerance, and sorts the loops: the one outer loop is the
outline, the loops inside it are holes (they move the centre of mass).

This module is the entry point; the work is done by

* :mod:`feederplan.readwrite.dxf` -- DXF files (:func:`~feederplan.readwrite.dxf.read_dxf`),
* :mod:`feederplan.readwrite.svg` -- SVG files (:func:`~feederplan.readwrite.svg.read_svg_file`),
* :mod:`feederplan.readwrite.cad_loops` -- chaining pieces into loops, outline and holes,
* :mod:`feederplan.readwrite.cad_checks` -- the limits and file checks both readers share,
* :mod:`feederplan.readwrite.part_yaml` -- the part file of a drawing (``feederplan import``).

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
  :data:`~feederplan.readwrite.cad_loops.CHAIN_TOL` times ``max(1, extent)`` of the drawing.

Why these libraries
-------------------
*ezdxf* is the maintained pure-Python DXF library (reads ASCII and binary
DXF of every AutoCAD version, knows OCS, bulges and B-splines). For SVG,
svgelements, svgpathtools and svg.path were tried:

* **svgelements** (chosen) reads whole files: nested transforms, viewBox,
  units, ``<use>``, CSS, and every basic shape; its path lexer calls back a
  builder object per command, so :mod:`feederplan.readwrite.svg_path` builds its own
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
:mod:`feederplan.readwrite.svg_path`, exact when the radius is scaled up.

Both libraries are imported only inside the functions that read a file.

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

import os

from ..errors import ConfigError
from .cad_checks import _check_file, describe_kind, dwg_error, sniff_file
from .cad_loops import CadOutline
from .dxf import read_dxf
from .svg import read_svg_file

__all__ = [
    "CAD_SUFFIXES",
    "read_cad",
]

#: The usual file suffixes of CAD files (files are recognised by their content, whatever the name).
CAD_SUFFIXES = (".dxf", ".svg")


#: The part-file key of each kind of drawing.
_KEYS = {"dxf": "dxf", "svg": "svg_file"}


def read_cad(path, *, units=None, where=None, kind=None, **options) -> CadOutline:
    """Read a DXF or SVG file, recognised by its content (not its name).

    See :func:`~feederplan.readwrite.dxf.read_dxf` and :func:`~feederplan.readwrite.svg.read_svg_file`.

    Parameters
    ----------
    path : str
    units, where, **options
        As the readers take them.
    kind : {"dxf", "svg"}, optional
        The kind of drawing expected (a part file's ``dxf:`` or
        ``svg_file:``); default: either.

    Raises
    ------
    ConfigError
        A DWG file (export it as DXF), a file that is neither DXF nor SVG, a
        drawing of the other kind than `kind`, and everything the readers raise.
    """
    where = where or os.fspath(path)
    _check_file(path, where)
    found = sniff_file(path)
    if found == "dwg":
        raise dwg_error(where)
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if found not in _KEYS:
        # not a drawing: the reader of the kind asked for (or named) says what is wrong in its words
        found = kind or {".dxf": "dxf", ".svg": "svg"}.get(suffix)
        if found is None:
            raise ConfigError(f"{where}: expected a DXF or SVG drawing, got {describe_kind(sniff_file(path))}")
    elif kind is not None and found != kind:
        raise ConfigError(f"{where}: expected {describe_kind(kind)}, got {describe_kind(found)} "
                          f"(give it as {_KEYS[found]}:)")
    if found == "dxf":
        return read_dxf(path, units=units, where=where, **options)
    return read_svg_file(path, units=units, where=where, **options)
