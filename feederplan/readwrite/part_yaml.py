"""The part file (YAML text) of a part read from a CAD file, for ``feederplan import``.

:func:`part_file_yaml` writes the outline as a ``path:`` of exact segments
(in the form :mod:`feederplan.readwrite.segments_yaml` reads back), the holes
as polygons, and the centre of mass, friction and feeder settings to edit.

Examples
--------
>>> import ezdxf, tempfile, os
>>> from feederplan.readwrite.config import load_part_file
>>> doc = ezdxf.new(units=4)  # $INSUNITS 4: millimetres
>>> msp = doc.modelspace()
>>> _ = msp.add_lwpolyline([(0, 0), (20, 0), (20, 10), (0, 10)], close=True)
>>> path = os.path.join(tempfile.mkdtemp(), "plate.dxf")
>>> doc.saveas(path)
>>> text = part_file_yaml(load_part_file(path))
>>> [line.strip() for line in text.splitlines() if line.startswith("    - ")][:2]
['- line: [[0, 0], [20, 0]]', '- line: [[20, 0], [20, 10]]']
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigError
from ..geometry.segments import Arc, EllipticalArc, Line
from .segments_yaml import _segment_yaml

__all__ = ["part_file_yaml", "drawing_decimals", "PRECISION_REL", "MAX_DECIMALS"]

#: A number written rounded is within this fraction of the drawing's extent (of 360 degrees for angles).
PRECISION_REL = 1e-9
#: Most decimals written.
MAX_DECIMALS = 15


def _numbers(segments):
    """The lengths (coordinates, radii) and the angles (degrees) that define the segments."""
    lengths, angles = [], []
    for s in segments:
        if isinstance(s, Line):
            lengths += [*s.start, *s.end]
        elif isinstance(s, Arc):
            lengths += [*s.center, s.radius]
            angles += [math.degrees(s.start), math.degrees(s.end)]
        elif isinstance(s, EllipticalArc):
            lengths += [*s.center, s.rx, s.ry]
            angles += [math.degrees(s.rotation), math.degrees(s.start), math.degrees(s.end)]
        else:
            lengths += [float(v) for p in s._control for v in p]
    return np.asarray(lengths, float), np.asarray(angles, float)


def drawing_decimals(values, scale) -> int:
    """The fewest decimals that write every value to within ``PRECISION_REL * scale``.

    Examples
    --------
    >>> drawing_decimals([7.999999999999998, 22.0, 0.5], 60.0)
    1
    >>> drawing_decimals([1 / 3], 1.0)
    9
    """
    v = np.asarray(values, float)
    tol = PRECISION_REL * max(float(scale), 1e-300)
    for d in range(MAX_DECIMALS + 1):
        if v.size == 0 or np.max(np.abs(np.round(v, d) - v)) <= tol:
            return d
    return MAX_DECIMALS


class _Writer:
    """Writes lengths with `decimals` and angles with `angle_decimals`, without trailing zeros."""

    def __init__(self, decimals, angle_decimals):
        self.decimals, self.angle_decimals = decimals, angle_decimals

    @staticmethod
    def _text(v, d):
        t = f"{round(float(v), d):.{d}f}"
        t = t.rstrip("0").rstrip(".") if "." in t else t
        return "0" if t in ("-0", "") else t

    def __call__(self, v):
        return self._text(v, self.decimals)

    def angle(self, v):
        return self._text(v, self.angle_decimals)


def _readable_writer(segments, pf, decimals, angle_decimals):
    """The writer with the fewest decimals (from the drawing's) whose outline and holes read back closed."""
    import yaml

    from ..geometry.sampling import check_closed
    from .segments_yaml import segments_from_yaml

    loops = [list(pf.part.segments), *[list(h) for h in pf.hole_segments]]
    for extra in range(MAX_DECIMALS + 1):
        write = _Writer(min(decimals + extra, MAX_DECIMALS), min(angle_decimals + extra, MAX_DECIMALS))
        try:
            for loop in loops:
                items = yaml.safe_load("[" + ", ".join("{" + _segment_yaml(s, write) + "}" for s in loop) + "]")
                check_closed(segments_from_yaml(items, "import"), "import")
        except ConfigError:
            continue
        return write
    return _Writer(MAX_DECIMALS, MAX_DECIMALS)  # pragma: no cover - 15 decimals are exact


def part_file_yaml(part_file) -> str:
    """The part file (YAML text) equivalent to a part read from a CAD file.

    The outline and the holes are written as ``path:`` lists of ``line:``,
    ``arc:``, ``ellipse_arc:`` and ``bezier:`` segments (circles and arcs
    stay arcs), every length with the fewest decimals that write all the
    drawing's lengths to within :data:`PRECISION_REL` of its extent
    (:func:`drawing_decimals`; angles likewise, of 360 degrees), the centre of mass as a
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
           "# The outline and holes keep the drawing's exact curves, numbers rounded to the drawing's",
           "# precision. Edit the centre of mass, the friction and the feeder settings below.",
           yaml.safe_dump({"name": part.name}, default_flow_style=False).strip(),
           f"units: {part.units}",
           "outline:",
           "  path:"]
    every = list(part.segments) + [s for h in pf.hole_segments for s in h]
    lengths, angles = _numbers(every)
    extent = float(np.ptp(part.outline, axis=0).max())
    write = _readable_writer(every, pf, drawing_decimals(lengths, max(1.0, extent)),
                             drawing_decimals(angles, 360.0))
    out += [f"    - {_segment_yaml(s, write)}" for s in part.segments]
    if part.holes:
        out.append("holes:")
        if len(pf.hole_segments) == len(part.holes):
            for h in pf.hole_segments:
                out.append("  - path:")
                out += [f"      - {_segment_yaml(s, write)}" for s in h]
        else:
            for h in part.holes:
                out.append("  - " + json.dumps([[float(x), float(y)] for x, y in h]))
    c = part.com
    out += [f"# com: {json.dumps([float(c[0]), float(c[1])])}   # the area centroid with the holes; "
            "uncomment and edit for a part that is not uniform",
            *(["friction:", f"  mu: {pf.friction.to_json()!r}    # fence friction: a value, or a range [min, max]"]
              if pf.friction_given else
              ["# friction: {mu: 0.3}   # the fence friction: give it (a value, or a range [min, max])"]),
            "# feeder:",
            "#   model: push          # or conveyor",
            "#   delta_deg: [5, 175]  # push directions (push model)",
            "#   beta_deg: [10, 75]   # fence angles (conveyor model)",
            ""]
    return "\n".join(out)
