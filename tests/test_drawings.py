"""Tests for reading real drawings: parts picked by handle or id, drawing frames, files recognised
by their content, self-intersections at their crossing point, holes as paths, arcs written back by
``feederplan import``, and the friction note.

Every bad input: one line that names the file, through ``load_part_file`` or the CLI.
"""

import math

import ezdxf
import numpy as np
import pytest

from feederplan.errors import ConfigError, GeometryError
from feederplan.geometry.part import make_part, self_crossing
from feederplan.readwrite.config import load_part_file


def _one_line_error(path, exc, match):
    with pytest.raises(exc, match=match) as info:
        load_part_file(path)
    message = str(info.value)
    assert "\n" not in message and message.startswith(str(path))
    return message


# ---------------------------------------------------------------------------
# Self-intersections: the two edges and where they cross
# ---------------------------------------------------------------------------


def test_bow_tie_names_its_edges_and_the_crossing(tmp_path):
    path = tmp_path / "bow.yaml"
    path.write_text("outline:\n  polygon: [[0, 0], [10, 10], [10, 0], [0, 10]]\n", encoding="utf-8")
    message = _one_line_error(path, GeometryError, "outline.polygon")
    assert message == (f"{path}: outline.polygon: expected a simple (not self-intersecting) outline: "
                       "the edges (0, 0)-(10, 10) and (10, 0)-(0, 10) cross at (5, 5)")


@pytest.mark.parametrize("points, expected", [
    ([[0, 0], [3, 2], [3, 0], [0, 1]], "the edges (0, 0)-(3, 2) and (3, 0)-(0, 1) cross at (1, 0.666667)"),
    # far from the origin: the point is where it is, not shifted
    ([[100, 100], [110, 110], [110, 100], [100, 110]],
     "the edges (100, 100)-(110, 110) and (110, 100)-(100, 110) cross at (105, 105)"),
    # a vertex that touches an edge
    ([[0, 0], [4, 0], [4, 4], [2, 4], [2, 0], [1, -1]], "the edges (0, 0)-(4, 0) and (2, 4)-(2, 0) cross at (2, 0)"),
    # a spike back along its own edge: neighbours that overlap
    ([[0, 0], [4, 0], [2, 0], [2, 3]], "the edges (0, 0)-(4, 0) and (4, 0)-(2, 0) overlap from (2, 0)"),
    ([[0, 0], [1, 0], [0, 1]], None),
])
def test_self_crossing_cases(points, expected):
    assert self_crossing(points) == expected


def test_self_crossing_agrees_with_a_brute_force_loop():
    rng = np.random.default_rng(7)
    for _ in range(40):
        pts = rng.uniform(-10, 10, size=(int(rng.integers(4, 9)), 2))
        n = len(pts)
        pairs = []
        for i in range(n):
            for j in range(i + 2, n):
                if i == 0 and j == n - 1:
                    continue
                p, r = pts[i], pts[(i + 1) % n] - pts[i]
                q, s = pts[j], pts[(j + 1) % n] - pts[j]
                den = r[0] * s[1] - r[1] * s[0]
                t = ((q - p)[0] * s[1] - (q - p)[1] * s[0]) / den
                u = ((q - p)[0] * r[1] - (q - p)[1] * r[0]) / den
                if 0 <= t <= 1 and 0 <= u <= 1:
                    pairs.append((i, j, p + t * r))
        text = self_crossing(pts)
        assert (text is None) == (not pairs)
        if pairs:
            i, j, x = pairs[0]
            assert text.endswith(f"cross at ({x[0]:.6g}, {x[1]:.6g})")


def test_large_sampled_outline_is_fast():
    t = np.linspace(0, 2 * np.pi, 20_000, endpoint=False)
    pts = np.c_[np.cos(t), np.sin(t)] * 10
    pts[[5000, 15000]] = pts[[15000, 5000]]     # swap two vertices: two long edges cross
    assert "cross at" in self_crossing(pts)


def test_hole_that_crosses_itself():
    with pytest.raises(GeometryError, match=r"holes\[0\]: expected a simple hole polygon with positive area: "
                                            r"the edges \(1, 1\)-\(5, 5\) and \(5, 1\)-\(1, 5\) cross at \(3, 3\)$"):
        make_part([[0, 0], [10, 0], [10, 10], [0, 10]], holes=[[[1, 1], [5, 5], [5, 1], [1, 5]]],
                  where="p.yaml: outline.polygon")


def test_self_intersecting_dxf_loop_says_where(tmp_path):
    doc = ezdxf.new(units=4)
    e = doc.modelspace().add_lwpolyline([(0, 0), (10, 10), (10, 0), (0, 10)], close=True)
    path = tmp_path / "bow.dxf"
    doc.saveas(path)
    _one_line_error(path, GeometryError, rf"self-intersecting loop of LWPOLYLINE {e.dxf.handle} \(the edges "
                                         r"\(0, 0\)-\(10, 10\) and \(10, 0\)-\(0, 10\) cross at \(5, 5\)\)$")
