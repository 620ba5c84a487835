"""Write configs/parts/bracket.dxf: an L-bracket drawn as loose LINE and ARC entities.

The drawing is what CAD programs hand over: no polyline, the entities in a
shuffled order and half of them drawn backwards, a round hole (a CIRCLE) and
a slot made of two lines and two arcs, a note on another layer. Units are
millimetres ($INSUNITS 4). Run from the repository root:

    python scripts/make_bracket_dxf.py [OUTPUT]

The outline (mm): a 60 x 12 foot and a 12 mm wide upright 40 mm tall, its
top end a half circle of radius 6, the outer corner rounded with radius 8 and
the inner corner with radius 10. Holes: a circle of radius 3 at the centre
of the top end, and a slot 14 mm long and 5 mm wide in the foot.
"""

from __future__ import annotations

import io
import random
import sys
from pathlib import Path

import ezdxf

OUTPUT = Path(__file__).resolve().parents[1] / "configs" / "parts" / "bracket.dxf"

LINES = [((8, 0), (60, 0)), ((60, 0), (60, 12)), ((60, 12), (22, 12)), ((12, 22), (12, 40)),
         ((0, 40), (0, 8)),
         ((36, 3.5), (50, 3.5)), ((50, 8.5), (36, 8.5))]          # the slot's sides
ARCS = [((22, 22), 10, 180, 270),     # inner corner
        ((6, 40), 6, 0, 180),         # top end
        ((8, 8), 8, 180, 270),        # outer corner
        ((50, 6), 2.5, -90, 90),      # slot ends
        ((36, 6), 2.5, 90, 270)]
CIRCLES = [((6, 40), 3)]


def bracket_document(seed: int = 7) -> ezdxf.document.Drawing:
    """The bracket as an ezdxf document (entities shuffled with `seed`)."""
    doc = ezdxf.new("R2010", units=4)
    doc.layers.add("BRACKET", color=7)
    doc.layers.add("NOTES", color=3)
    msp = doc.modelspace()
    rng = random.Random(seed)
    items = [("line", x) for x in LINES] + [("arc", x) for x in ARCS] + [("circle", x) for x in CIRCLES]
    rng.shuffle(items)
    for kind, x in items:
        attribs = {"layer": "BRACKET"}
        if kind == "line":
            a, b = x if rng.random() < 0.5 else x[::-1]
            msp.add_line(a, b, dxfattribs=attribs)
        elif kind == "arc":
            msp.add_arc(*x, dxfattribs=attribs)
        else:
            msp.add_circle(*x, dxfattribs=attribs)
    msp.add_text("BRACKET 60 x 46, 3 mm steel", height=2.5,
                 dxfattribs={"layer": "NOTES"}).set_placement((0, -8))
    return doc


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else OUTPUT
    ezdxf.options.write_fixed_meta_data_for_testing = True   # no time stamps or GUIDs: reproducible
    buf = io.StringIO()
    bracket_document().write(buf)
    text = buf.getvalue()
    out.write_text(text, encoding="utf-8", newline="")
    print(f"wrote {out} ({len(text)} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
