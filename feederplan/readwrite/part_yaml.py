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
['- line: [[0.0, 0.0], [20.0, 0.0]]', '- line: [[20.0, 0.0], [20.0, 10.0]]']
"""

from __future__ import annotations

from ..errors import ConfigError
from .segments_yaml import _segment_yaml

__all__ = ["part_file_yaml"]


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
            *(["friction:", f"  mu: {pf.friction.to_json()!r}    # fence friction: a value, or a range [min, max]"]
              if pf.friction_given else
              ["# friction: {mu: 0.3}   # the fence friction: give it (a value, or a range [min, max])"]),
            "# feeder:",
            "#   model: push          # or conveyor",
            "#   delta_deg: [5, 175]  # push directions (push model)",
            "#   beta_deg: [10, 75]   # fence angles (conveyor model)",
            ""]
    return "\n".join(out)
