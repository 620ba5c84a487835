"""Write feederplan/parts/l-bracket.stl: the bundled L-bracket as a solid, 8 mm thick, with a through hole.

The outline is configs/parts/l-bracket.yaml's (mm): a 30 x 10 foot and a
10 x 10 upright, extruded 8 mm along z, with a round hole of radius 3
(48 sides) through the foot at (20, 5). A binary STL, written with numpy
(no mesh library needed to make it). Run from the repository root:

    python scripts/make_bracket_stl.py [OUTPUT]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from feederplan.geometry.solid import make_solid, prism_mesh

OUTPUT = Path(__file__).resolve().parents[1] / "feederplan" / "parts" / "l-bracket.stl"
OUTLINE = [[0, 0], [30, 0], [30, 10], [10, 10], [10, 20], [0, 20]]
THICKNESS = 8.0
HOLE_CENTRE, HOLE_RADIUS, HOLE_SIDES = (20.0, 5.0), 3.0, 48


def binary_stl(vertices: np.ndarray, faces: np.ndarray, header: bytes = b"feederplan l-bracket") -> bytes:
    """The bytes of a binary STL of the triangles (normals from the winding)."""
    tri = vertices[faces].astype(np.float32)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    rec = np.zeros(len(faces), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    rec["n"], rec["v"] = n, tri
    return header.ljust(80, b" ") + np.uint32(len(faces)).tobytes() + rec.tobytes()


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else OUTPUT
    t = np.linspace(0, 2 * np.pi, HOLE_SIDES, endpoint=False)
    hole = np.c_[HOLE_CENTRE[0] + HOLE_RADIUS * np.cos(t), HOLE_CENTRE[1] + HOLE_RADIUS * np.sin(t)]
    v, f = prism_mesh(OUTLINE, THICKNESS, holes=[hole])
    solid = make_solid(v, f)
    out.write_bytes(binary_stl(v, solid.faces))
    print(f"{out}: {len(f)} triangles, volume {solid.volume:.2f} mm^3")
    return 0


if __name__ == "__main__":
    sys.exit(main())
