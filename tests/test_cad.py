"""Tests for feederplan.readwrite.cad (DXF and SVG files) and feederplan.readwrite.layout_dxf.

Worked examples with known answers first (the bundled bracket and cam,
shapes whose areas and centroids are known in closed form), then brute
force (shapely's own buffers, ezdxf's own flattening), then seeded property
tests (entity order and direction do not matter; affine images of arcs).
Every bad-input case: one line, naming the file, via ``load_part_file``.
"""

import importlib.util
import json
import math

import ezdxf
import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shared import PARTS, ROOT

from feederplan.errors import ConfigError, FeederplanError, GeometryError
from feederplan.geometry.segments import Arc, CubicBezier, EllipticalArc, Line, QuadraticBezier
from feederplan.geometry.transform import reverse_segment, transform_segments
from feederplan.readwrite.cad import read_cad
from feederplan.readwrite.cad_loops import CHAIN_TOL, _Piece, chain_loops
from feederplan.readwrite.config import load_part_file
from feederplan.readwrite.dxf import read_dxf

BRACKET = PARTS / "bracket.dxf"
CAM = PARTS / "cam.svg"


def _script():
    spec = importlib.util.spec_from_file_location("make_bracket_dxf", ROOT / "scripts" / "make_bracket_dxf.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _save(doc, tmp_path, name="part.dxf"):
    path = tmp_path / name
    doc.saveas(path)
    return path


def _svg(tmp_path, body, *, root='width="100mm" height="100mm" viewBox="0 0 100 100"', name="part.svg"):
    path = tmp_path / name
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" {root}>{body}</svg>', encoding="utf-8")
    return path


def _error(path, exc=FeederplanError, match=None):
    """Load `path`: one-line `exc` that starts with the file name and matches `match`."""
    with pytest.raises(exc, match=match) as info:
        load_part_file(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: "), message
    assert isinstance(info.value, ValueError)
    return message


def polygon_area(points):
    x, y = np.asarray(points).T
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def sampled_circle_area(r, n=1440):
    """Area of the regular n-gon inscribed in a circle (the outline sampled at 0.25 degrees)."""
    return 0.5 * n * r * r * math.sin(2 * math.pi / n)


# ---------------------------------------------------------------------------
# The bundled bracket (loose LINEs and ARCs, a CIRCLE and a slot of lines and arcs)
# ---------------------------------------------------------------------------


def _entities(path):
    """The drawing's entities as plain data (the CLASSES section's order varies with the hash seed)."""
    out = []
    for e in ezdxf.readfile(path).modelspace():
        attrs = {k: (tuple(v) if hasattr(v, "__iter__") and not isinstance(v, str) else v)
                 for k, v in e.dxfattribs().items() if k not in ("handle", "owner")}
        out.append((e.dxftype(), sorted(attrs.items())))
    return out


def test_bundled_bracket_is_what_its_script_writes(tmp_path):
    out = tmp_path / "b.dxf"
    assert _script().main([str(out)]) == 0
    assert _entities(out) == _entities(BRACKET)


def test_bracket_outline_keeps_its_arcs():
    cad = read_cad(BRACKET)
    segs = cad.outline.segments
    assert sorted(type(s).__name__ for s in segs) == ["Arc"] * 3 + ["Line"] * 5
    arcs = sorted((s.center, s.radius) for s in segs if isinstance(s, Arc))
    assert arcs == [((6.0, 40.0), 6.0), ((8.0, 8.0), 8.0), ((22.0, 22.0), 10.0)]
    assert cad.units == "mm" and "$INSUNITS 4" in cad.note
    assert len(cad.holes) == 2
    assert sorted(len(h.segments) for h in cad.holes) == [1, 4]       # the circle; the slot


def test_bracket_areas_match_closed_form():
    cad = read_cad(BRACKET)
    pi = math.pi
    outer = 60 * 12 + 12 * 28 + 18 * pi + (100 - 25 * pi) - (64 - 16 * pi)
    # the loops are sampled at 0.25 degrees: a sampled circle is (2 pi / 1440)^2 / 6 = 3.2e-6 short
    assert cad.outline.area == pytest.approx(outer, rel=4e-6)
    assert sorted(h.area for h in cad.holes) == pytest.approx([9 * pi, 70 + 6.25 * pi], rel=4e-6)


def test_bracket_centre_of_mass_against_shapely_buffers():
    # brute force, no code shared with the reader: the bracket from shapely primitives
    from shapely.geometry import Point, box
    res = 256
    shape = box(0, 0, 60, 12).union(box(0, 0, 12, 40)).union(Point(6, 40).buffer(6, res))
    shape = shape.union(box(12, 12, 22, 22).difference(Point(22, 22).buffer(10, res)))
    shape = shape.difference(box(0, 0, 8, 8).difference(Point(8, 8).buffer(8, res)))
    shape = shape.difference(Point(6, 40).buffer(3, res))
    shape = shape.difference(box(36, 3.5, 50, 8.5).union(Point(36, 6).buffer(2.5, res))
                             .union(Point(50, 6).buffer(2.5, res)))
    part = load_part_file(BRACKET).part
    assert part.area == pytest.approx(shape.area, rel=1e-5)
    assert part.com.tolist() == pytest.approx([shape.centroid.x, shape.centroid.y], abs=2e-4)


@settings(derandomize=True, database=None, max_examples=8, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_bracket_does_not_depend_on_entity_order_or_direction(tmp_path_factory, seed):
    tmp = tmp_path_factory.mktemp("order")
    path = _save(_script().bracket_document(seed), tmp)
    part = load_part_file(path).part
    ref = load_part_file(BRACKET).part
    assert part.area == pytest.approx(ref.area, rel=1e-12)
    assert part.com.tolist() == pytest.approx(ref.com.tolist(), abs=1e-9)


def test_solve_bracket_dxf_directly(run_cli):
    code, out, err = run_cli(["solve", BRACKET, "--starts", "1000", "--mu", "0.3", "--json"])
    assert code == 0, err
    plan = json.loads(out)
    assert plan["part"] == "bracket" and plan["units"] == "mm" and plan["model"] == "push"
    assert plan["mu"] == 0.3
    code, out, err = run_cli(["solve", BRACKET, "--starts", "1000", "--model", "conveyor", "--json"])
    assert code == 0, err
    assert json.loads(out)["model"] == "conveyor"


def test_show_says_what_was_read(run_cli):
    code, out, err = run_cli(["show", BRACKET])
    assert code == 0, err
    assert out.splitlines()[-1] == ("read from bracket.dxf: 13 entities in model space, units mm from "
                                    "$INSUNITS 4 (mm); outline of 8 segments, 2 holes")


def test_part_file_pointing_at_the_dxf(tmp_path):
    (tmp_path / "bracket.dxf").write_bytes(BRACKET.read_bytes())
    yml = tmp_path / "b.yaml"
    yml.write_text("name: b\noutline: {dxf: bracket.dxf}\nfriction: {mu: 0.4}\n", encoding="utf-8")
    pf = load_part_file(yml)
    direct = load_part_file(BRACKET)
    assert pf.part.name == "b" and pf.friction.mu_lo == 0.4
    assert pf.part.com.tolist() == direct.part.com.tolist()
    # units: asked for in cm, the drawing (mm) is scaled
    yml.write_text("units: cm\noutline: {dxf: bracket.dxf}\n", encoding="utf-8")
    cm = load_part_file(yml).part
    assert cm.units == "cm"
    assert cm.area == pytest.approx(direct.part.area / 100, rel=1e-12)
    assert cm.com.tolist() == pytest.approx((direct.part.com / 10).tolist(), rel=1e-12)


# ---------------------------------------------------------------------------
# DXF entities
# ---------------------------------------------------------------------------


def test_lwpolyline_bulges_are_arcs(tmp_path):
    doc = ezdxf.new(units=4)
    # a stadium: straight sides 20 long, ends half circles of radius 5 (bulge 1)
    doc.modelspace().add_lwpolyline([(0, 0, 0, 0, 0), (20, 0, 0, 0, 1), (20, 10, 0, 0, 0), (0, 10, 0, 0, 1)],
                                    format="xyseb", close=True)
    cad = read_cad(_save(doc, tmp_path))
    arcs = [s for s in cad.outline.segments if isinstance(s, Arc)]
    assert sorted((s.center, s.radius) for s in arcs) == [((0.0, 5.0), 5.0), ((20.0, 5.0), 5.0)]   # exact
    assert cad.outline.area == pytest.approx(200 + sampled_circle_area(5), rel=1e-12)


def test_negative_bulge_is_a_clockwise_arc(tmp_path):
    doc = ezdxf.new(units=4)
    # a 20 x 10 rectangle whose top side bows inwards (a half circle of radius 5 cut out)
    doc.modelspace().add_lwpolyline([(0, 0, 0), (20, 0, 0), (20, 10, 0), (15, 10, -1), (5, 10, 0), (0, 10, 0)],
                                    format="xyb", close=True)
    cad = read_cad(_save(doc, tmp_path))
    (arc,) = [s for s in cad.outline.segments if isinstance(s, Arc)]
    assert arc.center == pytest.approx((10, 10)) and arc.radius == pytest.approx(5)
    assert arc.end - arc.start == pytest.approx(-math.pi)   # clockwise from (15, 10) to (5, 10), through (10, 5)
    assert cad.outline.area == pytest.approx(200 - 0.5 * sampled_circle_area(5), rel=1e-12)


def test_polyline_2d_with_bulge_and_flat_3d_polyline(tmp_path):
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    msp.add_polyline2d([(0, 0), (10, 0), (10, 10), (0, 10)], close=True)
    msp.add_polyline3d([(2, 2, 5), (4, 2, 5), (4, 4, 5), (2, 4, 5)], close=True)   # a hole, flat at z = 5
    cad = read_cad(_save(doc, tmp_path))
    assert cad.outline.area == 100 and [h.area for h in cad.holes] == [4]


def test_full_and_partial_ellipses(tmp_path):
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    msp.add_ellipse((0, 0), major_axis=(0, 4), ratio=0.5)                     # rx 4 along y, ry 2
    cad = read_cad(_save(doc, tmp_path))
    (e,) = cad.outline.segments
    assert isinstance(e, EllipticalArc) and (e.rx, e.ry) == (4.0, 2.0)
    assert e.rotation == pytest.approx(math.pi / 2)
    assert cad.outline.area == pytest.approx(math.pi * 8, rel=1e-5)
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    msp.add_ellipse((0, 0), major_axis=(4, 0), ratio=0.5, start_param=0, end_param=math.pi)   # upper half
    msp.add_line((-4, 0), (4, 0))
    cad = read_cad(_save(doc, tmp_path, "half.dxf"))
    assert cad.outline.area == pytest.approx(math.pi * 4, rel=1e-5)
    assert load_part_file(tmp_path / "half.dxf").part.com[1] == pytest.approx(4 * 2 / (3 * math.pi), rel=1e-5)


def test_spline_matches_ezdxf_flattening(tmp_path):
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    fit = [(0, 0), (10, -2), (20, 0), (22, 10), (10, 14), (-2, 8)]
    spline = msp.add_cad_spline_control_frame(fit)
    start, end = spline.control_points[0], spline.control_points[-1]
    msp.add_line(end, start)
    path = _save(doc, tmp_path)
    cad = read_cad(path)
    assert {type(s) for s in cad.outline.segments} == {CubicBezier, Line}
    # brute force: ezdxf's own evaluation of the spline, closed by the line
    pts = [tuple(p)[:2] for p in ezdxf.readfile(path).modelspace().query("SPLINE")[0]
           .construction_tool().approximate(20_000)]
    # (our Bezier pieces are sampled at 0.25 degrees of turning: 6e-6 of this area short)
    assert cad.outline.area == pytest.approx(shapely.Polygon(pts).area, rel=1e-5)


def test_mirrored_ocs_arc(tmp_path):
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    arc = msp.add_arc((-5, 0), 5, 0, 180, dxfattribs={"extrusion": (0, 0, -1)})
    # ezdxf says where its ends are in world coordinates
    a, b = (tuple(p)[:2] for p in (arc.start_point, arc.end_point))
    msp.add_line(b, a)
    cad = read_cad(_save(doc, tmp_path))
    (arc_seg,) = [s for s in cad.outline.segments if isinstance(s, Arc)]
    assert arc_seg.center == pytest.approx((5, 0))
    ends = sorted(map(tuple, np.round([arc_seg.start_point, arc_seg.end_point], 12)))
    assert ends == sorted(map(tuple, np.round([a, b], 12)))
    assert cad.outline.area == pytest.approx(0.5 * sampled_circle_area(5), rel=1e-12)


@pytest.mark.parametrize("insunits, asked, units, scale", [
    (1, None, "in", 1.0), (2, None, "in", 12.0), (4, None, "mm", 1.0), (6, None, "m", 1.0),
    (0, None, "mm", 1.0), (0, "cm", "cm", 1.0), (1, "mm", "mm", 25.4), (13, None, "um", 1.0)])
def test_units_from_insunits(tmp_path, insunits, asked, units, scale):
    doc = ezdxf.new(units=insunits)
    doc.modelspace().add_lwpolyline([(0, 0), (2, 0), (2, 1), (0, 1)], close=True)
    cad = read_cad(_save(doc, tmp_path), units=asked)
    assert cad.units == units
    assert cad.outline.area == pytest.approx(2 * scale * scale, rel=1e-12)
    assert (f"$INSUNITS {insunits}" in cad.note) or "unitless" in cad.note


def _sheet(tmp_path):
    """Two rectangles side by side (layers A and B), the second with a round hole; a block and an INSERT."""
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    a = msp.add_lwpolyline([(0, 0), (10, 0), (10, 5), (0, 5)], close=True, dxfattribs={"layer": "A"})
    b = msp.add_lwpolyline([(20, 0), (40, 0), (40, 10), (20, 10)], close=True, dxfattribs={"layer": "B"})
    msp.add_circle((30, 5), 2, dxfattribs={"layer": "B"})
    msp.add_text("sheet", dxfattribs={"layer": "NOTES"})
    blk = doc.blocks.new("TRIANGLE")
    blk.add_line((0, 0), (6, 0))
    blk.add_line((6, 0), (0, 3))
    blk.add_line((0, 3), (0, 0))
    msp.add_blockref("TRIANGLE", (100, 100))
    return _save(doc, tmp_path, "sheet.dxf"), a.dxf.handle, b.dxf.handle


def test_sheet_of_parts_names_the_choices(tmp_path):
    path, ha, hb = _sheet(tmp_path)
    msg = _error(path, ConfigError, "expected one outer loop, got 2")
    assert f"LWPOLYLINE {ha}" in msg and f"LWPOLYLINE {hb}" in msg
    assert "'handle:'" in msg and "layer: A, B" in msg and "block: TRIANGLE" in msg


def test_choose_by_handle_layer_or_block(tmp_path):
    path, ha, hb = _sheet(tmp_path)
    assert read_dxf(path, handle=hb).outline.area == 200 and len(read_dxf(path, handle=hb).holes) == 1
    assert read_dxf(path, handle=ha.lower()).outline.area == 50
    assert read_dxf(path, layer="a").outline.area == 50
    assert read_dxf(path, block="TRIANGLE").outline.area == 9
    yml = tmp_path / "b.yaml"
    yml.write_text(f"outline: {{dxf: sheet.dxf, handle: '{hb}'}}\n", encoding="utf-8")
    assert load_part_file(yml).part.area == pytest.approx(200 - sampled_circle_area(2), rel=1e-12)


def test_handle_of_a_hole_picks_that_loop(tmp_path):
    # a handle names the outline itself: the circle, a hole of the rectangle, is then the part
    path, ha, hb = _sheet(tmp_path)
    circle = [e for e in ezdxf.readfile(path).modelspace() if e.dxftype() == "CIRCLE"][0].dxf.handle
    cad = read_dxf(path, handle=circle)
    assert cad.outline.label == f"CIRCLE {circle}" and cad.holes == ()
    assert cad.outline.area == pytest.approx(sampled_circle_area(2), rel=1e-12)


# ---------------------------------------------------------------------------
# Chaining
# ---------------------------------------------------------------------------


def _square_lines(gap=0.0):
    return [_Piece([Line((0, 0), (1, 0))], "LINE 1"), _Piece([Line((1, 1), (1, 0))], "LINE 2"),
            _Piece([Line((1, 1), (0, 1 + gap))], "LINE 3"), _Piece([Line((0, 0), (0, 1))], "LINE 4")]


def test_chain_loops_orders_and_reverses():
    ((segs, srcs),) = chain_loops(_square_lines(), "f.dxf", tol=1e-9)
    assert srcs == ["LINE 1", "LINE 2", "LINE 3", "LINE 4"]
    for a, b in zip(segs, segs[1:] + segs[:1]):
        assert a.end_point.tolist() == b.start_point.tolist()


def test_gap_within_tolerance_is_closed(tmp_path):
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    for a, b in [((0, 0), (10, 0)), ((10, 0), (10, 10)), ((10, 10), (0, 10)), ((0, 10.0004), (0, 0))]:
        msp.add_line(a, b)
    path = _save(doc, tmp_path)
    _error(path, ConfigError, r"open end at \(0, 10\) of LINE .* meets no other end within 1e-05; the nearest "
                              r"other end is \(0, 10.0004\) of LINE .*, 0.0004 away \(close the gap")
    cad = read_dxf(path, tolerance=1e-3)
    assert cad.outline.area == pytest.approx(100, abs=1e-2)


def test_branch_is_an_error(tmp_path):
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    for a, b in [((0, 0), (10, 0)), ((10, 0), (10, 10)), ((10, 10), (0, 0)), ((10, 0), (20, 0)), ((20, 0), (10, 10))]:
        msp.add_line(a, b)
    _error(_save(doc, tmp_path), ConfigError, r"expected each end to meet exactly one other, got 3 ends meeting at")


def test_doubled_line_is_a_loop_without_area(tmp_path):
    doc = ezdxf.new(units=4)
    doc.modelspace().add_line((0, 0), (5, 0))
    doc.modelspace().add_line((5, 0), (0, 0))
    _error(_save(doc, tmp_path), ConfigError, "expected a closed outline, got no closed loop")


def test_self_intersecting_loop(tmp_path):
    doc = ezdxf.new(units=4)
    doc.modelspace().add_lwpolyline([(0, 0), (3, 2), (3, 0), (0, 1)], close=True)
    _error(_save(doc, tmp_path), GeometryError, r"expected simple loops, got a self-intersecting loop of LWPOLYLINE")


def test_loop_inside_a_hole(tmp_path):
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    msp.add_circle((0, 0), 10)
    msp.add_circle((0, 0), 5)
    msp.add_circle((0, 0), 2)
    _error(_save(doc, tmp_path), GeometryError, "inside a hole")


# ---------------------------------------------------------------------------
# Bad DXF input (one line each, naming the file)
# ---------------------------------------------------------------------------


def test_dxf_3d_entities(tmp_path):
    doc = ezdxf.new(units=4)
    msp = doc.modelspace()
    msp.add_lwpolyline([(0, 0), (2, 0), (2, 1), (0, 1)], close=True)
    msp.add_3dface([(0, 0, 0), (1, 0, 1), (0, 1, 0)])
    _error(_save(doc, tmp_path, "face.dxf"), ConfigError, r"expected a flat drawing in the XY plane, got a 3-D entity: 3DFACE")
    doc = ezdxf.new(units=4)
    doc.modelspace().add_line((0, 0, 0), (1, 0, 2))
    _error(_save(doc, tmp_path, "line.dxf"), ConfigError, r"3-D entity: LINE .* with z from 0 to 2")
    doc = ezdxf.new(units=4)
    doc.modelspace().add_circle((0, 0), 1, dxfattribs={"extrusion": (0, 1, 0)})
    _error(_save(doc, tmp_path, "tilted.dxf"), ConfigError, r"3-D entity: CIRCLE .* with extrusion \(0, 1, 0\)")


def test_dxf_empty_layer_and_no_entities(tmp_path):
    path, _, _ = _sheet(tmp_path)
    with pytest.raises(ConfigError, match=r"layer: expected a layer with outline entities \(one of A, B\), got 'NOTES', which holds none$"):
        read_dxf(path, layer="NOTES")
    yml = tmp_path / "p.yaml"
    yml.write_text("outline: {dxf: sheet.dxf, layer: NOTES}\n", encoding="utf-8")
    msg = _error(yml, ConfigError, "layer")
    assert msg.startswith(f"{yml}: outline.dxf: sheet.dxf: layer: ")
    doc = ezdxf.new(units=4)
    doc.modelspace().add_text("nothing to see")
    _error(_save(doc, tmp_path, "text.dxf"), ConfigError, "expected LINE, ARC, CIRCLE, LWPOLYLINE, POLYLINE, "
                                                          "ELLIPSE or SPLINE entities in model space, got none")


def test_dxf_unknown_block_and_handle(tmp_path):
    path, _, _ = _sheet(tmp_path)
    with pytest.raises(ConfigError, match=r"block: expected one of the file's blocks \(TRIANGLE\), got 'NOPE'$"):
        read_dxf(path, block="NOPE")
    with pytest.raises(ConfigError, match=r"handle: expected the handle of an entity in model space, got 'FFFF'$"):
        read_dxf(path, handle="FFFF")


def test_dxf_binary_dwg_and_corrupt_files(tmp_path):
    binary = tmp_path / "noise.dxf"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(range(256)))
    _error(binary, ConfigError, r"expected a DXF file \(text or binary DXF\), got binary data that is not DXF$")
    dwg = tmp_path / "drawing.dxf"
    dwg.write_bytes(b"AC1032\x00\x00\x00\x00\x00\x00" + bytes(100))
    assert _error(dwg, ConfigError) == f"{dwg}: this is a DWG drawing: export it as DXF (R12 or later) and give that"
    good = BRACKET.read_text(encoding="utf-8")
    corrupt = tmp_path / "corrupt.dxf"
    corrupt.write_text(good[: len(good) // 2], encoding="utf-8")
    _error(corrupt, ConfigError, "expected a DXF file, got")
    empty = tmp_path / "empty.dxf"
    empty.write_bytes(b"")
    _error(empty, ConfigError, "empty file")
    _error(tmp_path / "missing.dxf", ConfigError, "no such file$")


@pytest.mark.parametrize("seed", range(5))
def test_random_bytes_named_dxf_are_binary_not_text(tmp_path, seed):
    # 2000 random bytes, no NUL among them: still binary data, never "a text"
    rng = np.random.default_rng(seed)
    noise = tmp_path / "noise.dxf"
    noise.write_bytes(rng.integers(1, 256, size=2000, dtype=np.uint8).tobytes())
    message = _error(noise, ConfigError, r"expected a DXF file \(text or binary DXF\), got binary data that is not DXF$")
    assert "text" not in message.split("expected", 1)[1].replace("text or binary DXF", "")


def test_text_that_is_not_dxf_says_text_file(tmp_path):
    note = tmp_path / "notes.dxf"
    note.write_text("this drawing is on the server\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"got a text file that is not DXF$"):
        read_dxf(note)


def test_empty_dxf_gives_no_handle_hint(tmp_path):
    doc = ezdxf.new()
    path = _save(doc, tmp_path, "empty.dxf")
    message = _error(path, ConfigError, r"entities in model space, got none$")
    assert "handle:" not in message and message.endswith("got none")


def test_open_loop_names_join_gap_not_tolerance(tmp_path):
    doc = ezdxf.new()
    msp = doc.modelspace()
    for a, b in [((0, 0), (1, 0)), ((1, 0), (1, 1)), ((1, 1), (0, 1))]:
        msp.add_line(a, b)
    message = _error(_save(doc, tmp_path, "open.dxf"), ConfigError, "expected closed loops")
    assert message.endswith("(close the gap in the drawing, or raise 'join_gap:' in a part file's outline)")
    assert "'tolerance:'" not in message


def test_unknown_outline_key_lists_join_gap_not_the_old_tolerance(tmp_path):
    yml = tmp_path / "typo.yaml"
    yml.write_text("outline:\n  polygon: [[0, 0], [1, 0], [0, 1]]\n  toleranse: 1\n", encoding="utf-8")
    message = _error(yml, ConfigError, r"outline: unknown key 'toleranse'")
    assert message == (f"{yml}: outline: unknown key 'toleranse' (did you mean 'join_gap', once called 'tolerance'?); "
                       "expected one of 'polygon', 'path', 'svg', 'dxf', 'svg_file', 'block', 'handle', 'id', "
                       "'join_gap', 'layer'")
    yml.write_text("outline:\n  polygon: [[0, 0], [1, 0], [0, 1]]\n  joingap: 1\n", encoding="utf-8")
    assert "(did you mean 'join_gap'?)" in _error(yml, ConfigError, "unknown key 'joingap'")


def test_bad_cad_keys(tmp_path):
    yml = tmp_path / "p.yaml"
    for text, match in [
        ("outline: {dxf: part.step}\n", r"outline.dxf: expected a file name ending in .dxf, got 'part.step'"),
        ("outline: {dxf: 3}\n", r"outline.dxf: expected a file name ending in .dxf, got 3"),
        ("outline: {svg_file: cam.svg, layer: x}\n", r"outline.layer: expected only with 'dxf', got it with 'svg_file'"),
        ("outline: {polygon: [[0, 0], [1, 0], [0, 1]], tolerance: 1}\n",
         r"outline.tolerance: expected only with 'dxf' or 'svg_file', got it with 'polygon'"),
        ("outline: {dxf: b.dxf, tolerance: -1}\n", r"outline.tolerance: expected a number > 0"),
        ("outline: {dxf: b.dxf, handel: 2A}\n", r"unknown key 'handel' \(did you mean 'handle'\?\)"),
        ("outline: {dxf: missing.dxf}\n", r"outline.dxf: missing.dxf: no such file$"),
    ]:
        yml.write_text(text, encoding="utf-8")
        _error(yml, ConfigError, match)


# ---------------------------------------------------------------------------
# SVG files
# ---------------------------------------------------------------------------


def test_bundled_cam_is_svg_cam_moved(tmp_path):
    yml = tmp_path / "c.yaml"
    (tmp_path / "cam.svg").write_bytes(CAM.read_bytes())
    yml.write_text("outline: {svg_file: cam.svg, id: cam-outline}\n", encoding="utf-8")
    moved = load_part_file(yml).part
    ref = load_part_file(PARTS / "svg-cam.yaml").part
    # the group's transform flips y back: the cam lies as svg-cam.yaml draws it, shifted by (5, 5);
    # the id names the outline, and the bore inside it is its hole
    assert len(moved.holes) == 1
    assert moved.area == pytest.approx(ref.area - sampled_circle_area(4), rel=1e-12)
    bore = tmp_path / "bore.yaml"
    bore.write_text("outline: {svg_file: cam.svg, id: bore}\n", encoding="utf-8")
    assert load_part_file(bore).part.area == pytest.approx(sampled_circle_area(4), rel=1e-12)
    a_bore = sampled_circle_area(4)
    com = (ref.area * (ref.com + 5) - a_bore * np.array([17.0, 15.0])) / (ref.area - a_bore)
    assert moved.com.tolist() == pytest.approx(com.tolist(), abs=1e-9)
    (nose,) = [s for s in moved.segments if isinstance(s, Arc)]
    (ref_nose,) = [s for s in ref.segments if isinstance(s, Arc)]
    assert nose.radius == pytest.approx(ref_nose.radius, rel=1e-14)
    assert nose.center == pytest.approx(tuple(np.add(ref_nose.center, 5)), abs=1e-12)


def test_bundled_cam_with_its_bore():
    pf = load_part_file(CAM)
    ref = load_part_file(PARTS / "svg-cam.yaml").part
    assert pf.part.units == "mm" and pf.part.name == "cam"
    assert len(pf.part.holes) == 1
    assert pf.part.area == pytest.approx(ref.area - sampled_circle_area(4), rel=1e-12)
    bore = pf.part.holes[0]
    assert np.hypot(*(bore - [17, 15]).T) == pytest.approx(4, rel=1e-12)
    assert "width 60mm" in pf.note


@pytest.mark.parametrize("root, area, units", [
    ('width="20mm" height="20mm" viewBox="0 0 10 10"', 200.0, "mm"),      # 2 mm per user unit
    ('width="2cm" height="2cm" viewBox="0 0 10 10"', 2.0, "cm"),
    ('width="1in" height="1in" viewBox="0 0 10 10"', 50 * 0.01, "in"),
    ('viewBox="0 0 10 10"', 50.0, "mm"),                                   # no unit: user units
    ('width="200" height="200" viewBox="0 0 10 10"', 50.0, "mm"),
    ('width="96px" height="96px"', 50 * (25.4 / 96) ** 2, "mm"),           # px are 1/96 in
])
def test_svg_units_and_viewbox(tmp_path, root, area, units):
    path = _svg(tmp_path, '<rect x="1" y="1" width="10" height="5"/>', root=root)
    cad = read_cad(path)
    assert cad.units == units
    assert cad.outline.area == pytest.approx(area, rel=1e-9)


def test_svg_shapes_and_transforms(tmp_path):
    body = ('<g transform="rotate(30 50 50)"><rect x="20" y="20" width="60" height="40" rx="5"/></g>'
            '<circle cx="35" cy="40" r="5"/><ellipse cx="60" cy="40" rx="6" ry="3"/>'
            '<polygon points="40,50 50,50 45,55"/>')
    cad = read_cad(_svg(tmp_path, body))
    assert cad.outline.area == pytest.approx(60 * 40 - (4 - math.pi) * 25, rel=1e-5)
    areas = sorted(h.area for h in cad.holes)
    assert areas == pytest.approx(sorted([sampled_circle_area(5), math.pi * 18, 25.0]), rel=1e-5)
    assert {type(s) for h in cad.holes for s in h.segments} == {Arc, EllipticalArc, Line}


def test_svg_scaled_circle_becomes_an_ellipse(tmp_path):
    cad = read_cad(_svg(tmp_path, '<circle cx="10" cy="10" r="5" transform="scale(2 1)"/>'))
    (e,) = cad.outline.segments
    assert isinstance(e, EllipticalArc) and (e.rx, e.ry) == pytest.approx((10, 5))
    assert e.center == pytest.approx((20, 90))      # y up from the page's bottom (100 mm)


def test_svg_path_with_a_hole_subpath_and_loose_lines(tmp_path):
    body = ('<path d="M0 0 H30 V20 H0 Z M5 5 h5 v5 h-5 z"/>'
            '<line x1="20" y1="5" x2="25" y2="5"/><line x1="25" y1="5" x2="25" y2="10"/>'
            '<polyline points="25,10 20,10 20,5"/>')
    cad = read_cad(_svg(tmp_path, body))
    assert cad.outline.area == 600 and sorted(h.area for h in cad.holes) == [25, 25]


def test_svg_bad_files(tmp_path):
    bad = tmp_path / "bad.svg"
    bad.write_text("<svg xmlns='http://www.w3.org/2000/svg'><rect", encoding="utf-8")
    _error(bad, ConfigError, r"expected an SVG file, got malformed XML")
    binary = tmp_path / "bin.svg"
    binary.write_bytes(b"\x00\x01\x02<svg>")
    _error(binary, ConfigError, "expected an SVG text file, got binary data$")
    _error(_svg(tmp_path, "<text>hi</text>", name="empty.svg"), ConfigError,
           "expected a path, rect, circle, ellipse, polygon, polyline or line, got none$")
    two = _svg(tmp_path, '<rect id="a" width="5" height="5"/><rect id="b" x="10" width="5" height="5"/>', name="two.svg")
    msg = _error(two, ConfigError, r"expected one outer loop, got 2 \(rect#a, rect#b\); choose one with 'id:' \('a', 'b'\)")
    assert "svg_file" in msg
    openp = _svg(tmp_path, '<path d="M0 0 L10 0 L10 10"/>', name="open.svg")
    _error(openp, ConfigError, r"open end at \(0, 100\) of path 1 that meets no other end")
    yml = tmp_path / "p.yaml"
    yml.write_text("outline: {svg_file: two.svg, id: c}\n", encoding="utf-8")
    _error(yml, ConfigError, r"outline.svg_file: two.svg: id: expected the id of an element \('a', 'b'\), got 'c'$")
    yml.write_text("outline: {svg_file: two.svg, id: b}\n", encoding="utf-8")
    assert load_part_file(yml).part.area == 25
    malformed = _svg(tmp_path, '<path id="p" d="M0 0 L10 0 L10 x Z"/>', name="mal.svg")
    _error(malformed, ConfigError, r"path#p: expected a number at position 15, got 'x'$")


# ---------------------------------------------------------------------------
# Segment geometry (seeded properties)
# ---------------------------------------------------------------------------

coord = st.floats(-50, 50, allow_nan=False)
matrices = st.tuples(*[st.floats(-3, 3, allow_nan=False)] * 4).filter(
    lambda m: abs(m[0] * m[3] - m[1] * m[2]) > 0.05)


@settings(derandomize=True, database=None, max_examples=80, deadline=None)
@given(m=matrices, b=st.tuples(coord, coord), c=st.tuples(coord, coord), r=st.floats(0.1, 20),
       ry=st.floats(0.1, 20), rot=st.floats(-4, 4), start=st.floats(-7, 7),
       sweep=st.floats(-6.2, 6.2).filter(lambda s: abs(s) > 0.01), elliptic=st.booleans())
def test_affine_image_of_an_arc_is_the_image_of_its_points(m, b, c, r, ry, rot, start, sweep, elliptic):
    seg = EllipticalArc(c, r, ry, rot, start, start + sweep) if elliptic else Arc(c, r, start, start + sweep)
    matrix = np.array(m).reshape(2, 2)
    (image,) = transform_segments([seg], matrix, b)
    t = np.linspace(0, 1, 17)
    np.testing.assert_allclose(image.point(t), seg.point(t) @ matrix.T + b, atol=1e-9 * (1 + r + ry) * 9)


def test_similarity_keeps_a_circle_an_arc_exactly():
    (a,) = transform_segments([Arc((1, 2), 3.0, 0.5, 2.0)], [[0, -2], [2, 0]], [1, 1])
    assert isinstance(a, Arc) and a.radius == 6.0 and a.center == (-3.0, 3.0)
    assert (a.start, a.end) == pytest.approx((0.5 + math.pi / 2, 2.0 + math.pi / 2))


@pytest.mark.parametrize("seg", [Line((0, 0), (1, 2)), Arc((0, 0), 1.0, 0.2, 2.0),
                                 EllipticalArc((1, 1), 2.0, 1.0, 0.3, -1.0, 1.0),
                                 QuadraticBezier((0, 0), (1, 2), (3, 0)), CubicBezier((0, 0), (1, 2), (2, 2), (3, 0))])
def test_reverse_segment(seg):
    t = np.linspace(0, 1, 9)
    np.testing.assert_allclose(reverse_segment(seg).point(t), seg.point(1 - t), atol=1e-14)


def test_chain_tolerance_is_relative_to_the_drawing():
    assert CHAIN_TOL == 1e-6
    pieces = _square_lines(gap=5e-7)
    ((segs, _),) = chain_loops(pieces, "f.dxf", tol=CHAIN_TOL)
    assert len(segs) == 4
    with pytest.raises(ConfigError, match=r"^f.dxf: expected closed loops, got an open end"):
        chain_loops(_square_lines(gap=5e-6), "f.dxf", tol=CHAIN_TOL)


# ---------------------------------------------------------------------------
# feederplan import
# ---------------------------------------------------------------------------


def _same_part(a, b):
    # import writes numbers at the drawing's precision (1e-9 of its extent): the same part to that
    tol = 1e-7 * b.size
    assert len(a.holes) == len(b.holes)
    np.testing.assert_allclose(a.com, b.com, atol=tol)
    assert a.area == pytest.approx(b.area, rel=1e-7)
    assert [type(s) for s in a.segments] == [type(s) for s in b.segments]


def test_import_writes_an_equivalent_part_file(run_cli, tmp_path):
    out = tmp_path / "bracket.yaml"
    code, text, err = run_cli(["import", BRACKET, "-o", out])
    assert code == 0, err
    written = out.read_text(encoding="utf-8")
    assert "- arc: {center: [22, 22], radius: 10, start_deg: 270, end_deg: 180}" in written
    assert "# com: [" in written and "\n# friction: {mu: 0.3}   # the fence friction: give it" in written
    assert "mu: 0.0" not in written
    _same_part(load_part_file(out).part, load_part_file(BRACKET).part)
    assert load_part_file(out).part.name == "bracket"


def test_import_ellipse_and_spline_to_stdout(run_cli, tmp_path):
    doc = ezdxf.new(units=1)
    msp = doc.modelspace()
    msp.add_ellipse((0, 0), major_axis=(3, 3), ratio=0.5, start_param=0, end_param=math.pi)
    msp.add_spline([(-3, -3), (-1, -4), (1, -4), (3, 3)])
    path = _save(doc, tmp_path, "odd.dxf")
    code, text, err = run_cli(["import", path])
    assert code == 0, err
    assert "ellipse_arc:" in text and "bezier:" in text and "units: in" in text
    yml = tmp_path / "odd.yaml"
    yml.write_text(text, encoding="utf-8")
    _same_part(load_part_file(yml).part, load_part_file(path).part)


def test_import_bad_input(run_cli, tmp_path):
    code, out, err = run_cli(["import", PARTS / "rectangle.yaml"])
    assert code == 2 and err.count("\n") == 1
    assert "expected a DXF or SVG drawing, got a text file (a part file is YAML already)" in err
    code, out, err = run_cli(["import", BRACKET, "-o", tmp_path / "b.json"])
    assert code == 2 and "-o" in err and list(tmp_path.iterdir()) == []
    code, out, err = run_cli(["import", tmp_path / "none.dxf", "-o", tmp_path / "b.yaml"])
    assert code == 2 and "no such file" in err and list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------
# Fence layouts as DXF
# ---------------------------------------------------------------------------


def test_layout_dxf_matches_the_plan(run_cli, tmp_path):
    target = tmp_path / "fences.dxf"
    code, out, err = run_cli(["solve", CAM, "--model", "conveyor", "--mu", "0.3", "--starts", "1000", "--no-tails",
                              "--layout", target, "--json"])     # straight fences: one LINE each, all reaching alike
    assert code == 0, err
    plan = json.loads(out)
    doc = ezdxf.readfile(target)
    assert doc.header["$INSUNITS"] == 4
    msp = doc.modelspace()
    fences = list(msp.query('LINE[layer=="FENCES"]'))
    assert len(fences) == plan["length"] == len(plan["steps"])
    W = plan["belt_width"]
    edges = sorted(e.dxf.start[1] for e in msp.query('LINE[layer=="BELT"]'))
    assert edges == pytest.approx([-W / 2, W / 2])
    reach = []
    for line, step in zip(fences, plan["steps"]):
        (x0, y0, _), (x1, y1, _) = line.dxf.start, line.dxf.end
        beta = math.radians(step["beta_deg"])
        sign = -1 if step["side"] == "left" else 1
        assert y0 == pytest.approx(-sign * W / 2)                       # mounted on its own edge
        assert math.atan2(y1 - y0, x1 - x0) == pytest.approx(sign * beta, abs=1e-10)
        length = math.hypot(x1 - x0, y1 - y0)
        assert length <= step["fence_length"] + 1e-9
        reach.append(length * math.sin(beta))
    assert reach == pytest.approx([reach[0]] * len(reach)) and reach[0] < W    # all stop short of the far edge
    labels = [t.dxf.text for t in msp.query('TEXT[layer=="FENCE_LABELS"]')]
    for k, step in enumerate(plan["steps"], start=1):
        assert any(t.startswith(f"{k}: {step['side']}, beta = {step['beta_deg']:.2f} deg, length ") for t in labels)
    for layer in ("PART_ENTRY", "PART_EXIT"):
        rings = list(msp.query(f'LWPOLYLINE[layer=="{layer}"]'))
        assert len(rings) == 2 and all(r.closed for r in rings)          # the cam and its bore


def test_layout_dxf_bad_input(run_cli, tmp_path):
    code, out, err = run_cli(["solve", CAM, "--layout", tmp_path / "f.dxf"])
    assert code == 2 and "--layout" in err and "conveyor" in err and list(tmp_path.iterdir()) == []
    code, out, err = run_cli(["solve", CAM, "--model", "conveyor", "--layout", tmp_path / "f.dwg"])
    assert code == 2 and ".png, .svg, .pdf, .dxf" in err
