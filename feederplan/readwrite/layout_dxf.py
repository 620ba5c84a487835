"""Conveyor fence layouts as DXF drawings for the workshop (written with ezdxf).

The drawing is the picture of :func:`feederplan.drawing.layout.plot_layout` as
geometry, in the part's real units (``$INSUNITS`` from the part file's
``units``), from the same layout geometry (fence positions and lengths,
the part's trip): the belt runs in +x, a left fence hangs from the +y edge,
a right fence from the -y edge, each sloping into the belt at its angle
beta to the motion and reaching to a clearance from the far edge.

Layers
------
``BELT``
    The two belt edges (LINE).
``FENCES``
    One LINE per fence, in plan order, from its mount on the belt edge to
    its tip: its length is the fence's length, its angle to +x is ``-beta``
    (left fence) or ``+beta`` (right fence).
``FENCE_LABELS``
    Per fence: its number at its middle, and "k: side, beta = .. deg,
    length .. unit" beside its mount (TEXT).
``PART_ENTRY``, ``PART_EXIT``
    The part's outline and holes (closed LWPOLYLINE) where it enters, in the
    start orientation, and where it leaves, in the plan's final world
    orientation.
``PATH``
    The path of the part's centre of mass for that start (LWPOLYLINE).
``NOTES``
    A title: part, number of fences, belt width, friction, units.

Angles are degrees in the drawing's text only; the library works in radians.

References
----------
.. [1] Autodesk, "DXF Reference": LINE, LWPOLYLINE, TEXT, header variable
   $INSUNITS.
"""

from __future__ import annotations

import io

import numpy as np

from ..errors import FeederplanError

__all__ = ["LAYERS", "INSUNITS", "layout_document", "layout_dxf_text", "write_layout_dxf"]

#: Layer names and their AutoCAD colour numbers.
LAYERS = {"BELT": 8, "FENCES": 1, "FENCE_LABELS": 1, "PART_ENTRY": 5, "PART_EXIT": 3, "PATH": 6, "NOTES": 7}
#: $INSUNITS code of each part unit.
INSUNITS = {"in": 1, "mm": 4, "cm": 5, "m": 6, "um": 13}
# text height, relative to the belt width
_TEXT = 0.025


def layout_document(plan, *, start=None):
    """The fence layout of a conveyor plan as an ezdxf document.

    Parameters
    ----------
    plan : Plan
        A conveyor plan from :func:`feederplan.planning.plan.solve`.
    start : float, optional
        World orientation (radians) of the part drawn at the entry (default
        the picture's, :data:`feederplan.planning.layout.START_ORIENTATION`).

    Returns
    -------
    ezdxf.document.Drawing

    Raises
    ------
    FeederplanError
        When ``plan`` is not a conveyor plan.

    Examples
    --------
    >>> import feederplan as fp
    >>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> doc = layout_document(fp.solve(rect, fp.Friction(0.0), fp.FeederSpec("conveyor"), n_starts=500))
    >>> len(doc.modelspace().query('LINE[layer=="FENCES"]')), doc.header["$INSUNITS"]
    (2, 4)
    """
    import ezdxf

    from ..planning.layout import START_ORIENTATION, layout_geometry, rotation

    if not plan.feeder.uses_belt:
        raise FeederplanError("layout_document: a fence layout is drawn for conveyor plans, "
                              f"got a {plan.model!r} plan")
    start = START_ORIENTATION if start is None else float(start)
    part = plan.part
    units = part.units
    W = float(plan.belt_width)
    half = 0.5 * W
    h = _TEXT * W
    fences, path, ghosts, (belt_lo, belt_hi) = layout_geometry(plan, start)

    doc = ezdxf.new("R2010", units=INSUNITS.get(units, 0))
    for name, color in LAYERS.items():
        doc.layers.add(name, color=color)
    msp = doc.modelspace()
    for y in (-half, half):
        msp.add_line((belt_lo, y), (belt_hi, y), dxfattribs={"layer": "BELT"})
    for k, (st, f) in enumerate(zip(plan.steps, fences), start=1):
        a, b = f["start"], f["end"]
        msp.add_line(tuple(a), tuple(b), dxfattribs={"layer": "FENCES"})
        if len(f["tail"]):      # the curved tail: a spline through its points, tangent to the fence
            pts = [tuple(map(float, b))] + [tuple(map(float, q)) for q in f["tail"]]
            msp.add_spline(pts, dxfattribs={"layer": "FENCES"})
        beta = float(np.degrees(st.beta))
        label = f"{k}: {st.side}, beta = {beta:.2f} deg, length {f['length']:.4g} {units}"
        y = f["sgn"] * (half + 0.8 * h) - (h if f["sgn"] < 0 else 0.0)
        msp.add_text(label, height=h, dxfattribs={"layer": "FENCE_LABELS"}).set_placement((float(a[0]), y))
        mid = a + 0.5 * f["length"] * f["d"] - 2.0 * h * f["n"]
        msp.add_text(str(k), height=1.4 * h, dxfattribs={"layer": "FENCE_LABELS"}).set_placement(
            (float(mid[0]), float(mid[1])), align=ezdxf.enums.TextEntityAlignment.MIDDLE_CENTER)

    body = part.outline - part.com
    holes = [hh - part.com for hh in part.holes]
    for omega, at, layer in ((start, path[0], "PART_ENTRY"), (float(plan.final_world), path[-1], "PART_EXIT")):
        R = rotation(omega)
        for ring in [body, *holes]:
            pts = ring @ R.T + at
            msp.add_lwpolyline([tuple(map(float, p)) for p in pts], close=True, dxfattribs={"layer": layer})
        what = "entry" if layer == "PART_ENTRY" else "exit"
        msp.add_text(f"{what}: omega = {np.degrees(omega) % 360:.2f} deg", height=h,
                     dxfattribs={"layer": layer}).set_placement(
            (float(at[0]) - 0.5 * part.size, float(at[1]) + 0.7 * part.size))
    msp.add_lwpolyline([tuple(map(float, p)) for p in path], dxfattribs={"layer": "PATH"})
    n = len(plan.steps)
    title = (f"Conveyor layout for {part.name}: {n} fence{'s' if n != 1 else ''}, belt width {W:g} {units}, "
             f"mu = {plan.friction}; belt moves in +x; units {units}")
    msp.add_text(title, height=1.2 * h, dxfattribs={"layer": "NOTES"}).set_placement(
        (belt_lo, half + 4.0 * h))
    return doc


def layout_dxf_text(plan, *, start=None) -> str:
    """The DXF file's text (see :func:`layout_document`)."""
    buf = io.StringIO()
    layout_document(plan, start=start).write(buf)
    return buf.getvalue()


def write_layout_dxf(plan, path, *, start=None) -> None:
    """Write the fence layout of a conveyor plan to a DXF file, completely or not at all."""
    from .report import write_atomic

    write_atomic(path, layout_dxf_text(plan, start=start))
