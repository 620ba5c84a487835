"""Tests for reading real drawings: parts picked by handle or id, drawing frames, files recognised
by their content, self-intersections at their crossing point, holes as paths, arcs written back by
``feederplan import``, and the friction note.

Every bad input: one line that names the file, through ``load_part_file`` or the CLI.
"""

import math
from pathlib import Path

import ezdxf
import numpy as np
import pytest

from feederplan.cli.main import main
from feederplan.errors import ConfigError, GeometryError
from feederplan.geometry.part import make_part, self_crossing
from feederplan.readwrite.cad_checks import sniff_file
from feederplan.readwrite.config import load_part_file

ROOT = Path(__file__).resolve().parents[1]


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


# ---------------------------------------------------------------------------
# Files recognised by their content, whatever their name
# ---------------------------------------------------------------------------

BRACKET_DXF = ROOT / "configs" / "parts" / "bracket.dxf"
CAM_SVG = ROOT / "configs" / "parts" / "cam.svg"
DWG_BYTES = b"AC1032\x00\x00\x00\x00\x00\x00" + bytes(range(256))


@pytest.mark.parametrize("name", ["part.txt", "part", "part.yaml", "part.svg"])
def test_dxf_under_any_name(tmp_path, name):
    path = tmp_path / name
    path.write_bytes(BRACKET_DXF.read_bytes())
    assert load_part_file(path).part.area == pytest.approx(load_part_file(BRACKET_DXF).part.area, rel=1e-12)


def test_dxf_text_with_bom_crlf_and_spaces(tmp_path):
    text = BRACKET_DXF.read_text(encoding="utf-8").replace("\r\n", "\n")
    path = tmp_path / "part.dat"
    path.write_bytes(b"\xef\xbb\xbf" + text.replace("\n", "\r\n").encode("utf-8"))
    assert sniff_file(path) == "dxf"
    assert load_part_file(path).part.area == pytest.approx(load_part_file(BRACKET_DXF).part.area, rel=1e-12)


def test_binary_dxf_under_another_name(tmp_path):
    doc = ezdxf.new(units=4)
    doc.modelspace().add_lwpolyline([(0, 0), (4, 0), (4, 2), (0, 2)], close=True)
    path = tmp_path / "plate.bin"
    doc.saveas(path, fmt="bin")
    assert sniff_file(path) == "dxf" and load_part_file(path).part.area == 8


def test_svg_under_another_name(tmp_path):
    path = tmp_path / "cam.xml"
    path.write_bytes(CAM_SVG.read_bytes())
    assert load_part_file(path).part.area == pytest.approx(load_part_file(CAM_SVG).part.area, rel=1e-12)


@pytest.mark.parametrize("name", ["part.dwg", "part.dxf", "part.yaml", "part"])
def test_dwg_says_export_it_as_dxf(tmp_path, name, capsys):
    path = tmp_path / name
    path.write_bytes(DWG_BYTES)
    expected = f"{path}: this is a DWG drawing: export it as DXF (R12 or later) and give that"
    assert _one_line_error(path, ConfigError, "DWG") == expected
    assert main(["solve", str(path)]) == 2
    assert capsys.readouterr().err == f"feederplan: error: {expected}\n"
    assert main(["import", str(path)]) == 2
    assert capsys.readouterr().err == f"feederplan: error: {expected}\n"


def test_dwg_named_in_a_part_file(tmp_path):
    (tmp_path / "part.dxf").write_bytes(DWG_BYTES)
    yml = tmp_path / "p.yaml"
    yml.write_text("outline: {dxf: part.dxf}\n", encoding="utf-8")
    assert "this is a DWG drawing: export it as DXF" in _one_line_error(yml, ConfigError, "outline.dxf: part.dxf")


def test_svg_given_as_dxf_in_a_part_file(tmp_path):
    (tmp_path / "cam.dxf").write_bytes(CAM_SVG.read_bytes())
    yml = tmp_path / "p.yaml"
    yml.write_text("outline: {dxf: cam.dxf}\n", encoding="utf-8")
    _one_line_error(yml, ConfigError, r"outline.dxf: cam.dxf: expected a DXF drawing, got an SVG drawing "
                                      r"\(give it as svg_file:\)$")


@pytest.mark.parametrize("name, text, got", [
    ("README", "# feederplan\n\nSensorless part-orienting plans.\n", "got a text ('Sensorless part-orienting plans.')"),
    ("README.md", "Usage: feederplan solve: part.yaml\n", "got a text that is not YAML (line 1, column 24: mapping values"),
    ("notes.txt", "- one\n- two\n", "got a YAML list of 2 items"),
    ("part.yaml", "42\n", "got a YAML int (42)"),
])
def test_text_that_is_no_part_file(tmp_path, name, text, got):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    message = _one_line_error(path, ConfigError, "expected a YAML mapping")
    assert message.startswith(f"{path}: expected a YAML mapping with outline: ... (a part file), {got}")


def test_yaml_syntax_error_in_a_yaml_file_is_still_a_syntax_error(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("outline: {polygon: [[0, 0], [1, 0]\n", encoding="utf-8")
    _one_line_error(path, ConfigError, "YAML syntax error")


def test_xml_that_is_not_svg(tmp_path):
    path = tmp_path / "part.xml"
    path.write_text("<?xml version='1.0'?><drawing/>", encoding="utf-8")
    _one_line_error(path, ConfigError, r"got an XML file without an <svg> element$")


def test_import_reads_by_content(tmp_path, capsys):
    path = tmp_path / "bracket.txt"
    path.write_bytes(BRACKET_DXF.read_bytes())
    assert main(["import", str(path)]) == 0
    assert "outline:" in capsys.readouterr().out
