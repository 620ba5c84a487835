"""Tests for reading real drawings: parts picked by handle or id, drawing frames, files recognised
by their content, self-intersections at their crossing point, holes as paths, arcs written back by
``feederplan import``, and the friction note.

Every bad input: one line that names the file, through ``load_part_file`` or the CLI.
"""

from pathlib import Path

import ezdxf
import numpy as np
import pytest

from feederplan.cli.main import main
from feederplan.errors import ConfigError, FeederplanError, GeometryError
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


# ---------------------------------------------------------------------------
# A handle or id names the outline itself: one part from a nesting sheet or a frame
# ---------------------------------------------------------------------------


def _rect(msp, x0, y0, x1, y1, **attribs):
    return msp.add_lwpolyline([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], close=True, dxfattribs=attribs)


def _nesting_sheet(tmp_path):
    """Two bins side by side; in the first a plate with two round holes, in the second a plate with a slot."""
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    bins = [_rect(msp, 0, 0, 50, 40), _rect(msp, 60, 0, 110, 40)]
    plate = _rect(msp, 5, 5, 45, 35)
    holes = [msp.add_circle((15, 20), 3), msp.add_circle((35, 20), 3)]
    other = _rect(msp, 65, 5, 105, 25)
    slot = _rect(msp, 70, 10, 90, 15)
    path = tmp_path / "sheet.dxf"
    doc.saveas(path)
    return path, [b.dxf.handle for b in bins], plate.dxf.handle, [h.dxf.handle for h in holes], other.dxf.handle, \
        slot.dxf.handle


def test_handle_picks_a_part_inside_its_bin(tmp_path):
    path, bins, plate, holes, other, slot = _nesting_sheet(tmp_path)
    yml = tmp_path / "plate.yaml"
    yml.write_text(f"outline: {{dxf: sheet.dxf, handle: '{plate}'}}\nfriction: {{mu: 0.3}}\n", encoding="utf-8")
    part = load_part_file(yml).part
    assert len(part.holes) == 2
    circle = load_part_file(_circle_dxf(tmp_path, 3)).part.area
    assert part.area == pytest.approx(40 * 30 - 2 * circle, rel=1e-12)
    assert part.com.tolist() == pytest.approx([25, 20], abs=1e-9)
    yml.write_text(f"outline: {{dxf: sheet.dxf, handle: '{other.lower()}'}}\n", encoding="utf-8")
    part = load_part_file(yml).part
    assert part.area == pytest.approx(40 * 20 - 20 * 5, rel=1e-12) and len(part.holes) == 1


def test_handle_of_a_hole_is_that_loop_alone(tmp_path):
    path, bins, plate, holes, other, slot = _nesting_sheet(tmp_path)
    from feederplan.readwrite.dxf import read_dxf

    cad = read_dxf(path, handle=slot)
    assert cad.outline.area == 100 and cad.holes == ()


def test_handle_of_a_bin_holds_parts_with_holes(tmp_path):
    path, bins, plate, holes, other, slot = _nesting_sheet(tmp_path)
    from feederplan.readwrite.dxf import read_dxf

    with pytest.raises(ConfigError, match=rf"expected one part, got the outline LWPOLYLINE {bins[0]} that looks like "
                                          rf"a drawing frame or a bin: it holds the closed loops {plate} \(each with "
                                          rf"holes of its own\); give `handle: {plate}` to pick one part \(in a part file: "
                                          rf"`outline: {{dxf: sheet.dxf, handle: {plate}}}`, or `feederplan import "
                                          rf"sheet.dxf --handle {plate}`\)$") as info:
        read_dxf(path, handle=bins[0])
    assert "\n" not in str(info.value)


def test_the_whole_sheet_names_its_outer_loops(tmp_path):
    path, bins, *_ = _nesting_sheet(tmp_path)
    message = _one_line_error(path, ConfigError, "expected one outer loop, got 2")
    assert f"LWPOLYLINE {bins[0]}" in message and f"LWPOLYLINE {bins[1]}" in message and "'handle:'" in message


def _circle_dxf(tmp_path, r):
    doc = ezdxf.new(units=4)
    doc.modelspace().add_circle((0, 0), r)
    path = tmp_path / f"circle-{r}.dxf"
    doc.saveas(path)
    return path


def _svg_sheet(tmp_path):
    path = tmp_path / "sheet.svg"
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="120mm" height="50mm" viewBox="0 0 120 50">'
        '<rect id="bin-a" x="0" y="0" width="50" height="40"/><rect id="bin-b" x="60" y="0" width="50" height="40"/>'
        '<g id="plate-group"><rect id="plate" x="5" y="5" width="40" height="30"/>'
        '<rect id="square-hole" x="20" y="15" width="10" height="10"/></g>'
        '<path id="washer" d="M 65 5 H 105 V 35 H 65 Z M 80 15 h 10 v 10 h -10 z"/></svg>', encoding="utf-8")
    return path


def test_svg_id_picks_a_part_inside_its_bin(tmp_path):
    _svg_sheet(tmp_path)
    yml = tmp_path / "p.yaml"
    yml.write_text("outline: {svg_file: sheet.svg, id: plate}\n", encoding="utf-8")
    part = load_part_file(yml).part
    assert part.area == 40 * 30 - 100 and len(part.holes) == 1
    # a path whose subpaths are outline and hole: its id picks the outer subpath, the inner is its hole
    yml.write_text("outline: {svg_file: sheet.svg, id: washer}\n", encoding="utf-8")
    assert load_part_file(yml).part.area == 40 * 30 - 100
    # a group's id still reads that group's shapes alone
    yml.write_text("outline: {svg_file: sheet.svg, id: plate-group}\n", encoding="utf-8")
    assert load_part_file(yml).part.area == 40 * 30 - 100
    yml.write_text("outline: {svg_file: sheet.svg, id: square-hole}\n", encoding="utf-8")
    assert load_part_file(yml).part.area == 100


# ---------------------------------------------------------------------------
# Drawing frames
# ---------------------------------------------------------------------------


def _framed(tmp_path, *, title_block=True, holes=True):
    """A frame (200 x 150) around a plate (with a hole) and a disc (with a hole), or around one L part
    and a title block in the frame's corner."""
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    frame = _rect(msp, 0, 0, 200, 150)
    handles = {"frame": frame.dxf.handle}
    if holes:
        handles["plate"] = _rect(msp, 10, 40, 70, 100).dxf.handle
        msp.add_circle((40, 70), 5)
        handles["disc"] = msp.add_circle((130, 90), 25).dxf.handle
        msp.add_circle((130, 90), 5)
    else:
        handles["part"] = msp.add_lwpolyline([(20, 50), (80, 50), (80, 70), (40, 70), (40, 120), (20, 120)],
                                             close=True).dxf.handle
    if title_block:
        handles["title"] = _rect(msp, 140, 1, 199, 25).dxf.handle     # 1 mm inside the frame's corner
        msp.add_text("BRACKET  1:1", dxfattribs={"insert": (145, 10)})
    path = tmp_path / "drawing.dxf"
    doc.saveas(path)
    return path, handles


def test_frame_around_parts_with_holes_names_them(tmp_path):
    path, h = _framed(tmp_path, title_block=False)
    message = _one_line_error(path, ConfigError, "looks like a drawing frame")
    assert message == (f"{path}: expected one part, got the outline LWPOLYLINE {h['frame']} that looks like a drawing "
                       f"frame or a bin: it holds the closed loops {h['plate']}, {h['disc']} (each with holes of its "
                       f"own); give `handle: {h['plate']}` to pick one part (in a part file: `outline: {{dxf: "
                       f"drawing.dxf, handle: {h['plate']}}}`, or `feederplan import drawing.dxf --handle {h['plate']}`)")
    yml = tmp_path / "disc.yaml"
    yml.write_text(f"outline: {{dxf: drawing.dxf, handle: '{h['disc']}'}}\n", encoding="utf-8")
    pf = load_part_file(yml)
    assert len(pf.part.holes) == 1 and pf.warnings == ()


def test_frame_with_a_title_block_warns(tmp_path, capsys):
    path, h = _framed(tmp_path, holes=False)
    pf = load_part_file(path)
    (warning,) = pf.warnings
    assert warning == (f"{path}: the outline LWPOLYLINE {h['frame']} looks like a drawing frame: it holds the closed "
                       f"loops {h['part']}, {h['title']}, not all holes of one part (the rectangle LWPOLYLINE "
                       f"{h['title']} at its edge looks like a title block); give `handle: {h['part']}` to pick "
                       f"one part (in a part file: `outline: {{dxf: drawing.dxf, handle: {h['part']}}}`, or "
                       f"`feederplan import drawing.dxf --handle {h['part']}`)")
    assert main(["solve", str(path), "--mu", "0.3"]) in (0, 1)
    err = capsys.readouterr().err
    assert err.splitlines()[0] == f"warning: {warning}"
    yml = tmp_path / "part.yaml"
    yml.write_text(f"outline: {{dxf: drawing.dxf, handle: '{h['part']}'}}\nfriction: {{mu: 0.3}}\n",
                   encoding="utf-8")
    pf = load_part_file(yml)
    assert pf.warnings == () and pf.part.holes == () and pf.part.area == 60 * 20 + 20 * 50


def test_plate_with_holes_is_no_frame(tmp_path):
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    _rect(msp, 0, 0, 100, 60)
    _rect(msp, 20, 20, 40, 40)
    msp.add_circle((70, 30), 8)
    path = tmp_path / "plate.dxf"
    doc.saveas(path)
    pf = load_part_file(path)
    assert pf.warnings == () and len(pf.part.holes) == 2


def test_svg_frame_says_id(tmp_path):
    path = tmp_path / "drawing.svg"
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="200mm" height="150mm" viewBox="0 0 200 150">'
        '<rect id="frame" width="200" height="150"/><rect id="title" x="140" y="125" width="60" height="25"/>'
        '<rect id="part" x="20" y="20" width="60" height="40"/></svg>', encoding="utf-8")
    # the title block shares the frame's edges: the frame is no valid part, and the error says why
    message = _one_line_error(path, GeometryError, "expected holes that do not touch each other")
    assert message.endswith("at its edge looks like a title block); give `id: part` to pick one part (in a part "
                            "file: `outline: {svg_file: drawing.svg, id: part}`, or `feederplan import drawing.svg "
                            "--id part`))")
    assert "(the outline rect#frame looks like a drawing frame: it holds the closed loops title, part," in message


def _sparse_frame(tmp_path, *, text=True):
    """A 15 x 13 frame holding one 2 x 1 loop, and a TEXT "PART 123" beside it (the loop covers 1%)."""
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    frame = _rect(msp, 0, 0, 15, 13)
    part = _rect(msp, 6, 6, 8, 7)
    if text:
        msp.add_text("PART 123", dxfattribs={"insert": (1, 1), "height": 0.5})
    path = tmp_path / "framed.dxf"
    doc.saveas(path)
    return path, frame.dxf.handle, part.dxf.handle


def test_small_loop_in_a_rectangle_with_text_warns_of_a_frame(tmp_path):
    path, frame, part = _sparse_frame(tmp_path)
    (warning,) = load_part_file(path).warnings
    assert warning == (f"{path}: the outline LWPOLYLINE {frame} looks like a drawing frame, not a plate with a hole: "
                       f"its closed loop {part} covers 1% of it, and the drawing holds text (1 text entity); if the "
                       f"part is the loop, give `handle: {part}` to pick one part (in a part file: `outline: {{dxf: "
                       f"framed.dxf, handle: {part}}}`, or `feederplan import framed.dxf --handle {part}`)")


def test_plate_with_a_small_hole_and_no_text_is_no_frame(tmp_path):
    path, frame, part = _sparse_frame(tmp_path, text=False)
    pf = load_part_file(path)
    assert pf.warnings == () and len(pf.part.holes) == 1


def test_svg_sparse_frame_names_the_group_id(tmp_path):
    path = tmp_path / "framed.svg"
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="150mm" height="130mm" viewBox="0 0 150 130">'
        '<rect width="150" height="130"/><g id="part"><path d="M 60 60 h 20 v 10 h -20 Z"/></g>'
        '<text x="10" y="120">PART 123</text></svg>', encoding="utf-8")
    (warning,) = load_part_file(path).warnings
    assert "<an id" not in warning
    assert warning.endswith("give `id: part` to pick one part (in a part file: `outline: {svg_file: framed.svg, "
                            "id: part}`, or `feederplan import framed.svg --id part`)")
    assert "the outline rect 1 looks like a drawing frame, not a plate with a hole: its closed loop part covers 1%" \
        in warning


def test_import_handle_writes_the_part_inside_the_frame(tmp_path, capsys):
    path, frame, part = _sparse_frame(tmp_path)
    out = tmp_path / "part.yaml"
    assert main(["import", str(path), "--handle", part, "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "warning" not in err and f" written to {out}" in err
    pf = load_part_file(out)
    assert pf.part.area == pytest.approx(2.0) and pf.part.holes == () and pf.warnings == ()
    assert pf.part.com.tolist() == pytest.approx([7.0, 6.5])


def test_import_id_writes_the_svg_group(tmp_path, capsys):
    path = tmp_path / "framed.svg"
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="150mm" height="130mm" viewBox="0 0 150 130">'
        '<rect width="150" height="130"/><g id="part"><path d="M 60 60 h 20 v 10 h -20 Z"/></g>'
        '<text x="10" y="120">PART 123</text></svg>', encoding="utf-8")
    assert main(["import", str(path), "--id", "part"]) == 0
    out = capsys.readouterr().out
    yml = tmp_path / "part.yaml"
    yml.write_text(out, encoding="utf-8")
    assert load_part_file(yml).part.area == pytest.approx(200.0)


@pytest.mark.parametrize("argv, match", [
    (["--id", "part"], r"framed.dxf: --id: expected a SVG drawing, got a DXF drawing \(give --handle\)$"),
    (["--handle", "FFFF"], r"framed.dxf: handle: expected the handle of an entity in model space, got 'FFFF'$"),
])
def test_import_bad_picks_are_one_line(tmp_path, capsys, argv, match):
    path, frame, part = _sparse_frame(tmp_path)
    assert main(["import", str(path), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err
    assert __import__("re").search(match, err), err


def test_import_handle_of_a_part_file_says_where_it_goes(tmp_path, capsys):
    yml = tmp_path / "p.yaml"
    yml.write_text("outline: {polygon: [[0, 0], [1, 0], [0, 1]]}\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"p.yaml: --handle: expected a DXF or SVG drawing, got a part file"):
        load_part_file(yml, handle="2F")


# ---------------------------------------------------------------------------
# Holes given as paths
# ---------------------------------------------------------------------------

PLATE = "outline:\n  polygon: [[0, 0], [40, 0], [40, 20], [0, 20]]\nfriction: {mu: 0.3}\n"


def test_holes_as_path_svg_and_polygon(tmp_path):
    path = tmp_path / "plate.yaml"
    path.write_text(PLATE + "holes:\n"
                    "  - path: [{arc: {center: [10, 10], radius: 4, start_deg: 0, end_deg: 360}}]\n"
                    "  - svg: 'M 25 5 h 10 v 10 h -10 Z'\n"
                    "  - polygon: [[20, 16], [22, 16], [21, 18]]\n"
                    "  - [[36, 16], [38, 16], [37, 18]]\n", encoding="utf-8")
    part = load_part_file(path).part
    circle = load_part_file(_circle_dxf(tmp_path, 4)).part.area
    assert len(part.holes) == 4
    assert part.area == pytest.approx(800 - circle - 100 - 2 - 2, rel=1e-12)


@pytest.mark.parametrize("hole, key, expected", [
    ("  - path: [{arc: {center: [10, 10], radius: 4, start_deg: 0, end_deg: 180}}]\n", "holes[0].path",
     "expected a closed"),
    ("  - pth: []\n", "holes[0]", "unknown key 'pth' (did you mean 'path'?)"),
    ("  - {path: [], svg: 'M 0 0'}\n", "holes[0]", "expected exactly one of 'polygon', 'path', 'svg', got 'path', 'svg'"),
    ("  - dxf: hole.dxf\n", "holes[0]", "unknown key 'dxf'"),
    ("  - path: [{arc: {center: [40, 10], radius: 4, start_deg: 0, end_deg: 360}}]\n", "holes[0]",
     "expected a hole strictly inside the outline"),
])
def test_bad_path_holes(tmp_path, hole, key, expected):
    path = tmp_path / "plate.yaml"
    path.write_text(PLATE + "holes:\n" + hole, encoding="utf-8")
    message = _one_line_error(path, FeederplanError, None)
    assert f"{path}: {key}" in message and expected in message, message


# ---------------------------------------------------------------------------
# Friction is never silently zero
# ---------------------------------------------------------------------------

NOTE = ("note: {path} has no friction: planning for mu = 0 (frictionless fences); give friction: {{mu: 0.3}} "
        "in the file or --mu")


@pytest.mark.parametrize("source", ["yaml", "dxf", "svg"])
def test_no_friction_gets_a_note(tmp_path, capsys, source):
    if source == "yaml":
        path = tmp_path / "part.yaml"
        path.write_text("outline:\n  polygon: [[0, 0], [3, 0], [3, 1], [0, 1]]\n", encoding="utf-8")
    else:
        path = BRACKET_DXF if source == "dxf" else CAM_SVG
    assert main(["stable", str(path), "--delta", "90"]) == 0
    err = capsys.readouterr().err
    assert err == NOTE.format(path=path) + "\n"
    assert main(["stable", str(path), "--delta", "90", "--mu", "0.2"]) == 0
    assert capsys.readouterr().err == ""


def test_friction_in_the_file_gets_no_note(tmp_path, capsys):
    path = tmp_path / "part.yaml"
    path.write_text("outline:\n  polygon: [[0, 0], [3, 0], [3, 1], [0, 1]]\nfriction: {mu: 0}\n", encoding="utf-8")
    assert main(["stable", str(path), "--delta", "90"]) == 0
    assert capsys.readouterr().err == ""


def test_import_writes_a_commented_friction_line(tmp_path, capsys):
    assert main(["import", str(BRACKET_DXF)]) == 0
    out, err = capsys.readouterr()
    assert "# friction: {mu: 0.3}   # the fence friction: give it" in out and "mu: 0.0" not in out and err == ""
    written = tmp_path / "b.yaml"
    written.write_text(out, encoding="utf-8")
    assert load_part_file(written).friction_given is False


# ---------------------------------------------------------------------------
# import: circles and arcs as arc: segments, numbers at the drawing's precision
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("drawing", [BRACKET_DXF, CAM_SVG], ids=["bracket.dxf", "cam.svg"])
def test_import_round_trip(tmp_path, capsys, drawing):
    target = tmp_path / "part.yaml"
    assert main(["import", str(drawing), "-o", str(target)]) == 0
    capsys.readouterr()
    text = target.read_text(encoding="utf-8")
    assert "99999" not in text and "00000" not in text and len(text) < 3000
    holes = text[text.index("holes:"):]
    assert "arc: {center:" in holes and "[[" not in holes.split("# com")[0].replace("line: [[", "")
    back, ref = load_part_file(target).part, load_part_file(drawing).part
    assert back.area == pytest.approx(ref.area, rel=1e-6)
    assert back.com == pytest.approx(ref.com, rel=1e-6)
    assert len(back.holes) == len(ref.holes)
    hull = [min(np.hypot(*(ref.hull - p).T)) for p in back.hull]
    assert max(hull) <= 1e-6 * ref.size


def test_bracket_numbers_are_the_drawings():
    from feederplan.readwrite.part_yaml import part_file_yaml

    text = part_file_yaml(load_part_file(BRACKET_DXF))
    assert "- line: [[0, 40], [0, 8]]" in text and "- line: [[8, 0], [60, 0]]" in text
    assert "- arc: {center: [6, 40], radius: 3, start_deg: 0, end_deg: 360}" in text
