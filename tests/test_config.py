"""Tests for feederplan.readwrite.config: loading part files, one clear error per bad input.

Every bad file must give one :class:`~feederplan.errors.FeederplanError`
(a ``ConfigError`` or ``GeometryError``, both ``ValueError``) whose one-line
message starts with the file name, names the key path and says what was
expected.
"""

import math
import re

import numpy as np
import pytest
from shared import BUNDLED_YAML, PARTS, RECT_YAML, write_text_file

from feederplan.errors import ConfigError, FeederplanError, GeometryError
from feederplan.geometry.part import Part
from feederplan.mechanics.friction import Friction
from feederplan.planning.feeder import FeederSpec
from feederplan.readwrite.config import MAX_FILE_BYTES, PartFile, load_part_file

BUNDLED = BUNDLED_YAML

# A 40 x 20 plate whose bottom-right corner is rounded (radius 10, centre (30, 10)),
# written once as a YAML path and once as an SVG path.
ROUNDED_CORNER_PATH = """\
outline:
  path:
    - line: [[0, 0], [30, 0]]
    - arc: {center: [30, 10], radius: 10, start_deg: -90, end_deg: 0}
    - line: [[40, 10], [40, 20]]
    - line: [[40, 20], [0, 20]]
    - line: [[0, 20], [0, 0]]
"""
ROUNDED_CORNER_SVG = 'outline:\n  svg: "M 0 0 H 30 A 10 10 0 0 1 40 10 V 20 H 0 Z"\n'


_write = write_text_file


def _error(path, exc, key, expected):
    """Load `path`, expect `exc`; check the message is one line, starts with
    the file name, names `key` and contains `expected`. Returns the message."""
    with pytest.raises(exc, match=re.escape(key)) as info:
        load_part_file(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: "), message
    assert expected in message, message
    assert isinstance(info.value, FeederplanError)
    assert isinstance(info.value, ValueError)
    return message


def _bad(tmp_path, text, exc, key, expected):
    return _error(_write(tmp_path, text), exc, key, expected)


# ---------------------------------------------------------------------------
# The file itself
# ---------------------------------------------------------------------------


def test_missing_file(tmp_path):
    path = tmp_path / "nope.yaml"
    message = _error(path, ConfigError, "nope.yaml", "no such file")
    assert message == f"{path}: no such file"


def test_directory(tmp_path):
    _error(tmp_path, ConfigError, str(tmp_path), "expected a part file, got a directory")


def test_accepts_a_pathlib_path_and_a_string(tmp_path):
    path = _write(tmp_path, RECT_YAML)
    assert isinstance(load_part_file(path), PartFile)
    assert isinstance(load_part_file(str(path)), PartFile)


def test_yaml_syntax_error_gives_line_and_column(tmp_path):
    text = "name: x\noutline:\n  polygon: [[0, 0], [2, 0]\n"
    message = _bad(tmp_path, text, ConfigError, "YAML syntax error", "line 4, column 1")
    assert "expected ',' or ']'" in message


def test_yaml_tab_indentation_gives_line_and_column(tmp_path):
    _bad(tmp_path, "outline:\n\tpolygon: []\n", ConfigError, "YAML syntax error", "line 2, column 1")


def test_yaml_python_tag_is_refused(tmp_path):
    # safe_load only: no arbitrary objects from a part file
    _bad(tmp_path, "outline: !!python/object:os.system {}\n", ConfigError,
         "YAML syntax error", "line 1, column 10")


@pytest.mark.parametrize("text", ["", "# only a comment\n", "\n\n"], ids=["empty", "comment", "blank"])
def test_empty_file(tmp_path, text):
    _bad(tmp_path, text, ConfigError, "expected a part description", "got an empty file")


@pytest.mark.parametrize("text, got", [("- 1\n- 2\n", "got a YAML list of 2 items"),
                                       ("hello\n", "got a text ('hello')"), ("42\n", "got a YAML int (42)")])
def test_top_level_not_a_mapping(tmp_path, text, got):
    _bad(tmp_path, text, ConfigError, "expected a YAML mapping with outline: ... (a part file)", got)


def test_file_too_large(tmp_path):
    path = tmp_path / "big.yaml"
    path.write_text(RECT_YAML + "# " + "x" * MAX_FILE_BYTES + "\n", encoding="utf-8")
    assert path.stat().st_size > 1 << 20
    _error(path, ConfigError, "file too large to be a part", f"expected at most {MAX_FILE_BYTES}")


def test_binary_file(tmp_path):
    path = tmp_path / "picture.yaml"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe\x00")
    _error(path, ConfigError, "expected a UTF-8 YAML text file", "got binary data")


def test_latin1_file_is_not_utf8(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(("name: pi\xe8ce\n" + RECT_YAML).encode("latin-1"))
    _error(path, ConfigError, "expected a UTF-8 YAML text file", "binary data")


def test_utf8_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + RECT_YAML.encode())
    assert load_part_file(path).part.area == pytest.approx(2.0)


# ---------------------------------------------------------------------------
# Unknown keys, with did-you-mean
# ---------------------------------------------------------------------------


def test_unknown_top_level_key(tmp_path):
    message = _bad(tmp_path, RECT_YAML + "frction: {mu: 0.3}\n", ConfigError,
                   "unknown key 'frction'", "(did you mean 'friction'?)")
    assert ("expected one of 'name', 'units', 'outline', 'holes', 'com', 'tolerance', 'com_tolerance', 'friction', "
            "'feeder'") in message


def test_unknown_outline_key(tmp_path):
    message = _bad(tmp_path, "outline:\n  polygn: [[0, 0], [2, 0], [2, 1]]\n", ConfigError,
                   "outline: unknown key 'polygn'", "(did you mean 'polygon'?)")
    assert "expected one of 'polygon', 'path', 'svg'" in message


def test_unknown_friction_key(tmp_path):
    _bad(tmp_path, RECT_YAML + "friction: {muu: 0.3}\n", ConfigError,
         "friction: unknown key 'muu'", "(did you mean 'mu'?)")


def test_unknown_feeder_key(tmp_path):
    message = _bad(tmp_path, RECT_YAML + "feeder: {modle: push}\n", ConfigError,
                   "feeder: unknown key 'modle'", "(did you mean 'model'?)")
    assert "'delta_deg'" in message and "'max_length'" in message


def test_unknown_key_without_a_close_match(tmp_path):
    message = _bad(tmp_path, RECT_YAML + "colour: red\n", ConfigError, "unknown key 'colour'",
                   "expected one of")
    assert "did you mean" not in message


def test_unknown_segment_kind(tmp_path):
    _bad(tmp_path, "outline:\n  path:\n    - lin: [[0, 0], [1, 0]]\n", ConfigError,
         "outline.path[0]", "got 'lin' (did you mean 'line'?)")


def test_unknown_arc_key(tmp_path):
    text = ("outline:\n  path:\n    - line: [[-10, 0], [10, 0]]\n"
            "    - arc: {centre: [0, 0], radius: 10, start_deg: 0, end_deg: 180}\n")
    _bad(tmp_path, text, ConfigError, "outline.path[1].arc", "unknown key 'centre' (did you mean 'center'?)")


# ---------------------------------------------------------------------------
# The outline
# ---------------------------------------------------------------------------


def test_no_outline(tmp_path):
    _bad(tmp_path, "name: nothing\n", ConfigError,
         "outline", "expected an outline (polygon, path, svg, dxf or svg_file), got nothing")


def test_outline_not_a_mapping(tmp_path):
    _bad(tmp_path, "outline: [[0, 0], [1, 0], [0, 1]]\n", ConfigError, "outline",
         "expected a mapping with one of 'polygon', 'path', 'svg'")


def test_two_outline_kinds(tmp_path):
    text = "outline:\n  polygon: [[0, 0], [2, 0], [2, 1]]\n  svg: 'M 0 0 H 1 V 1 Z'\n"
    _bad(tmp_path, text, ConfigError,
         "outline", "expected exactly one of 'polygon', 'path', 'svg', 'dxf', 'svg_file', got 'polygon', 'svg'")


def test_empty_outline_mapping(tmp_path):
    _bad(tmp_path, "outline: {}\n", ConfigError,
         "outline", "expected exactly one of 'polygon', 'path', 'svg', 'dxf', 'svg_file', got none")


@pytest.mark.parametrize("points", ["[[0, 0], [2, 0]]", "[[0, 0], [2, 0], [2, 0], [0, 0]]", "[]"],
                         ids=["two", "repeated", "none"])
def test_fewer_than_three_points(tmp_path, points):
    _bad(tmp_path, f"outline:\n  polygon: {points}\n", GeometryError,
         "outline.polygon", "expected at least 3 distinct points")


def test_polygon_not_a_list(tmp_path):
    _bad(tmp_path, "outline:\n  polygon: abc\n", ConfigError,
         "outline.polygon", "expected a list of [x, y] points")


@pytest.mark.parametrize("point", ["[2, 0, 1]", "5", "[2]", "{x: 2, y: 0}"])
def test_point_not_a_pair(tmp_path, point):
    _bad(tmp_path, f"outline:\n  polygon: [[0, 0], {point}, [2, 1]]\n", ConfigError,
         "outline.polygon[1]", "expected a point [x, y]")


def test_string_where_a_number_is_expected(tmp_path):
    _bad(tmp_path, "outline:\n  polygon: [[0, 0], [two, 0], [2, 1]]\n", ConfigError,
         "outline.polygon[1][0]", "expected a number, got 'two'")


def test_bool_where_a_number_is_expected(tmp_path):
    _bad(tmp_path, "outline:\n  polygon: [[0, 0], [2, true], [2, 1]]\n", ConfigError,
         "outline.polygon[1][1]", "expected a number, got True")


@pytest.mark.parametrize("value, got", [(".nan", "nan"), (".inf", "inf"), ("-.inf", "-inf")])
def test_non_finite_numbers(tmp_path, value, got):
    _bad(tmp_path, f"outline:\n  polygon: [[0, 0], [{value}, 0], [2, 1]]\n", ConfigError,
         "outline.polygon[1][0]", f"expected a finite number, got {got}")


BIG = "1" + "0" * 400  # a YAML int; float() of it raises OverflowError, not a ValueError
ARC_WITH_RADIUS = ("outline:\n  path:\n    - line: [[-10, 0], [10, 0]]\n"
                   "    - arc: {{center: [0, 0], radius: {r}, start_deg: 0, end_deg: 180}}\n")


@pytest.mark.parametrize("text, key", [
    (f"outline:\n  polygon: [[0, 0], [{BIG}, 0], [2, 1]]\n", "outline.polygon[1][0]"),
    (RECT_YAML + f"com: [{BIG}, 0]\n", "com[0]"),
    (RECT_YAML + f"friction: {{mu: {BIG}}}\n", "friction.mu"),
    (RECT_YAML + f"feeder: {{belt_width: {BIG}}}\n", "feeder.belt_width"),
    (ARC_WITH_RADIUS.format(r=BIG), "outline.path[1].arc.radius"),
], ids=["polygon", "com", "mu", "belt_width", "arc-radius"])
def test_integer_too_large_for_a_float(tmp_path, text, key):
    _bad(tmp_path, text, ConfigError, key, "finite number")


def test_self_intersecting_outline_bow_tie(tmp_path):
    # the classic symmetric bow-tie: its signed (shoelace) area is 0, but the
    # problem is the crossing, and the message must say so
    _bad(tmp_path, "outline:\n  polygon: [[0, 0], [2, 2], [2, 0], [0, 2]]\n", GeometryError,
         "outline.polygon", "expected a simple (not self-intersecting) outline")


def test_self_intersecting_outline_lopsided_bow_tie(tmp_path):
    # a bow-tie with a non-zero signed area
    _bad(tmp_path, "outline:\n  polygon: [[0, 0], [3, 2], [3, 0], [0, 1]]\n", GeometryError,
         "outline.polygon", "expected a simple (not self-intersecting) outline")


def test_self_intersecting_svg_outline(tmp_path):
    _bad(tmp_path, "outline:\n  svg: 'M 0 0 L 3 2 L 3 0 L 0 1 Z'\n", GeometryError,
         "outline.svg", "self-intersecting")


def test_zero_area_collinear_points(tmp_path):
    _bad(tmp_path, "outline:\n  polygon: [[0, 0], [1, 1], [2, 2]]\n", GeometryError,
         "outline.polygon", "expected an outline with positive area")


def test_clockwise_and_closed_polygons_are_accepted(tmp_path):
    cw = load_part_file(_write(tmp_path, "outline:\n  polygon: [[0, 0], [0, 1], [2, 1], [2, 0]]\n",
                               "cw.yaml"))
    closed = load_part_file(_write(tmp_path,
                                   "outline:\n  polygon: [[0, 0], [2, 0], [2, 1], [0, 1], [0, 0]]\n",
                                   "closed.yaml"))
    for pf in (cw, closed):
        assert pf.part.area == pytest.approx(2.0)
        assert pf.part.com.tolist() == pytest.approx([1.0, 0.5])
        assert len(pf.part.outline) == 4


# ---------------------------------------------------------------------------
# SVG and YAML paths
# ---------------------------------------------------------------------------


def test_svg_path_that_does_not_close(tmp_path):
    _bad(tmp_path, "outline:\n  svg: 'M 0 0 L 10 0 L 10 10'\n", ConfigError,
         "outline.svg", "expected a closed SVG path (ending with Z)")


def test_svg_path_with_a_bad_token(tmp_path):
    _bad(tmp_path, "outline:\n  svg: 'M 0 0 L 10 0 X 10 10 Z'\n", ConfigError,
         "outline.svg", "at position 13, got 'X'")


def test_svg_not_a_string(tmp_path):
    _bad(tmp_path, "outline:\n  svg: 42\n", ConfigError, "outline.svg", "expected an SVG path string")


def test_svg_two_subpaths(tmp_path):
    _bad(tmp_path, "outline:\n  svg: 'M 0 0 H 1 V 1 Z M 2 2 H 3 V 3 Z'\n", ConfigError,
         "outline.svg", "expected a single subpath")


def test_path_whose_segments_do_not_meet(tmp_path):
    text = ("outline:\n  path:\n    - line: [[0, 0], [10, 0]]\n    - line: [[10, 1], [10, 10]]\n"
            "    - line: [[10, 10], [0, 0]]\n")
    _bad(tmp_path, text, ConfigError, "outline.path[1]",
         "expected the segment to start where the previous one ends (10, 0), got (10, 1)")


def test_path_that_does_not_close(tmp_path):
    text = "outline:\n  path:\n    - line: [[0, 0], [10, 0]]\n    - line: [[10, 0], [10, 10]]\n"
    _bad(tmp_path, text, ConfigError, "outline.path", "expected a closed chain of segments")


@pytest.mark.parametrize("radius, got", [("-10", "got -10"), ("0", "got 0"), ("ten", "got 'ten'")])
def test_arc_with_a_bad_radius(tmp_path, radius, got):
    text = ("outline:\n  path:\n    - line: [[-10, 0], [10, 0]]\n"
            f"    - arc: {{center: [0, 0], radius: {radius}, start_deg: 0, end_deg: 180}}\n")
    _bad(tmp_path, text, ConfigError,
         "outline.path[1].arc.radius", f"expected a positive finite number, {got}")


def test_path_not_a_list(tmp_path):
    _bad(tmp_path, "outline:\n  path: {line: [[0, 0], [1, 0]]}\n", ConfigError,
         "outline.path", "expected a list of segments")


# ---------------------------------------------------------------------------
# Holes and centre of mass
# ---------------------------------------------------------------------------


def test_hole_outside_the_outline(tmp_path):
    _bad(tmp_path, RECT_YAML + "holes: [[[5, 5], [6, 5], [6, 6]]]\n", GeometryError,
         "holes[0]", "expected a hole strictly inside the outline")


def test_hole_crossing_the_outline(tmp_path):
    _bad(tmp_path, RECT_YAML + "holes: [[[1, 0.5], [3, 0.5], [3, 0.8]]]\n", GeometryError,
         "holes[0]", "expected a hole strictly inside the outline")


def test_hole_with_too_few_points(tmp_path):
    _bad(tmp_path, RECT_YAML + "holes: [[[0.5, 0.5], [1, 0.5]]]\n", GeometryError,
         "holes[0]", "expected at least 3 distinct points")


def test_overlapping_holes(tmp_path):
    text = ("outline:\n  polygon: [[0, 0], [4, 0], [4, 4], [0, 4]]\n"
            "holes: [[[1, 1], [2.5, 1], [2.5, 2.5], [1, 2.5]], [[2, 2], [3, 2], [3, 3], [2, 3]]]\n")
    _bad(tmp_path, text, GeometryError, "outline.polygon", "expected holes that do not touch each other")


def test_holes_not_a_list(tmp_path):
    _bad(tmp_path, RECT_YAML + "holes: 3\n", ConfigError, "holes", "expected a list of holes (polygons, or {path: ...} or {svg: ...})")


def test_com_outside_the_hull(tmp_path):
    _bad(tmp_path, RECT_YAML + "com: [5, 5]\n", GeometryError, "com",
         "expected a centre of mass strictly inside the convex hull (physically possible), got [5, 5]")


@pytest.mark.parametrize("com", ["[2, 0.5]", "[0, 0]", "[1, 0]"], ids=["side", "corner", "bottom"])
def test_com_on_the_hull_boundary(tmp_path, com):
    _bad(tmp_path, RECT_YAML + f"com: {com}\n", GeometryError, "com",
         "expected a centre of mass strictly inside the convex hull")


def test_com_outside_a_concave_hull(tmp_path):
    # inside the L-bracket's bounding box but outside its hull
    text = "outline:\n  polygon: [[0, 0], [30, 0], [30, 10], [10, 10], [10, 20], [0, 20]]\ncom: [20, 15]\n"
    _bad(tmp_path, text, GeometryError, "com", "strictly inside the convex hull")


@pytest.mark.parametrize("com", ["[1, 0.5, 0]", "1", "[1]", "{x: 1, y: 0.5}"])
def test_com_not_a_pair(tmp_path, com):
    _bad(tmp_path, RECT_YAML + f"com: {com}\n", ConfigError, "com", "expected a point [x, y]")


def test_com_not_finite(tmp_path):
    _bad(tmp_path, RECT_YAML + "com: [.nan, 0.5]\n", ConfigError, "com[0]", "expected a finite number")


# ---------------------------------------------------------------------------
# Friction
# ---------------------------------------------------------------------------


def test_negative_mu(tmp_path):
    _bad(tmp_path, RECT_YAML + "friction: {mu: -0.1}\n", ConfigError,
         "friction.mu", "expected a number >= 0, got -0.1")


def test_mu_range_min_above_max(tmp_path):
    _bad(tmp_path, RECT_YAML + "friction: {mu: [0.4, 0.2]}\n", ConfigError, "friction.mu",
         "expected a range [min, max] with min <= max, got [0.4, 0.2]")


@pytest.mark.parametrize("mu", ["[0.1, 0.2, 0.3]", "[0.1]", "[]"])
def test_mu_range_of_the_wrong_length(tmp_path, mu):
    _bad(tmp_path, RECT_YAML + f"friction: {{mu: {mu}}}\n", ConfigError,
         "friction.mu", "expected a range [min, max]")


def test_mu_range_below_zero(tmp_path):
    _bad(tmp_path, RECT_YAML + "friction: {mu: [-0.1, 0.2]}\n", ConfigError,
         "friction.mu", "expected friction >= 0")


@pytest.mark.parametrize("mu, expected", [
    ("lots", "expected a number >= 0 or a range [min, max], got 'lots'"),
    ("true", "expected a number >= 0 or a range [min, max], got True"),
    (".nan", "expected a finite number, got nan"),
])
def test_mu_not_a_number(tmp_path, mu, expected):
    _bad(tmp_path, RECT_YAML + f"friction: {{mu: {mu}}}\n", ConfigError, "friction.mu", expected)


def test_friction_not_a_mapping(tmp_path):
    _bad(tmp_path, RECT_YAML + "friction: 0.3\n", ConfigError, "friction", "expected a mapping with key 'mu'")


def test_friction_without_mu(tmp_path):
    _bad(tmp_path, RECT_YAML + "friction: {}\n", ConfigError, "friction.mu", "got nothing")


# ---------------------------------------------------------------------------
# Name and units
# ---------------------------------------------------------------------------


def test_bad_units(tmp_path):
    message = _bad(tmp_path, RECT_YAML + "units: furlong\n", ConfigError, "units",
                   "expected one of 'mm', 'cm', 'm', 'in', 'um', got 'furlong'")
    assert message.startswith(f"{tmp_path / 'part.yaml'}: units: ")


def test_units_with_a_suggestion(tmp_path):
    _bad(tmp_path, RECT_YAML + "units: inch\n", ConfigError, "units", "got 'inch' (did you mean 'in'?)")


def test_name_not_a_string(tmp_path):
    _bad(tmp_path, RECT_YAML + "name: [a, b]\n", ConfigError, "name", "expected a string")


# ---------------------------------------------------------------------------
# Feeder settings
# ---------------------------------------------------------------------------


def test_feeder_unknown_model(tmp_path):
    _bad(tmp_path, RECT_YAML + "feeder: {model: convayor}\n", ConfigError, "feeder.model",
         "expected one of 'push', 'conveyor', 'squeeze', 'push-grasp', got 'convayor' (did you mean 'conveyor'?)")


def test_feeder_not_a_mapping(tmp_path):
    _bad(tmp_path, RECT_YAML + "feeder: [push]\n", ConfigError, "feeder", "expected a mapping")


JAMS = RECT_YAML + "friction: {mu: 0.3}\nfeeder: {model: conveyor, beta_deg: [10, 80]}\n"


def test_beta_above_the_jamming_angle_is_cut(tmp_path):
    # 90 - atan(0.3) = 73.3 deg: fences steeper than that jam the part; the usable
    # range stops 2 deg below it, and says so
    path = _write(tmp_path, JAMS)
    pf = load_part_file(path)  # the file alone is fine: jamming depends on friction
    (lo, hi), note = pf.feeder.usable_beta_range(pf.friction, where=f"{path}: feeder")
    assert np.degrees([lo, hi]) == pytest.approx([10.0, 90 - np.degrees(np.arctan(0.3)) - 2.0])
    assert note.startswith("beta_deg cut to [10, 71.30]")


def test_beta_entirely_above_the_jamming_angle_is_refused(tmp_path):
    from feederplan.planning.solver import solve

    path = _write(tmp_path, RECT_YAML + "friction: {mu: 0.3}\nfeeder: {model: conveyor, beta_deg: [72, 80]}\n")
    pf = load_part_file(path)
    expected = (f"{path}: feeder.beta_deg: expected fence angles below "
                "90 - theta_max = 73.3 deg (mu up to 0.3), got [72, 80]: every allowed fence jams the part")
    with pytest.raises(ConfigError, match=re.escape(expected)):
        solve(pf.part, pf.friction, pf.feeder, n_starts=1000, where=f"{path}: feeder")


def test_beta_jamming_uses_the_top_of_a_mu_range(tmp_path):
    # 90 - atan(0.4) = 68.2 deg; the lower end (0.2: 78.7 deg) would allow 70
    path = _write(tmp_path, RECT_YAML + "friction: {mu: [0.2, 0.4]}\n"
                            "feeder: {model: conveyor, beta_deg: [10, 70]}\n")
    pf = load_part_file(path)
    (lo, hi), note = pf.feeder.usable_beta_range(pf.friction, where=f"{path}: feeder")
    assert np.degrees(hi) == pytest.approx(90 - np.degrees(np.arctan(0.4)) - 2.0)
    assert "at mu = [0.2, 0.4]" in note and "below 68.2 deg" in note


def test_beta_below_the_jamming_angle_is_accepted(tmp_path):
    pf = load_part_file(_write(tmp_path, RECT_YAML + "friction: {mu: 0.3}\n"
                                         "feeder: {model: conveyor, beta_deg: [10, 70]}\n"))
    lo, hi = pf.feeder.checked_beta_range(pf.friction)
    assert (lo, hi) == pytest.approx((math.radians(10), math.radians(70)))


def test_default_beta_with_no_sliding_fence_angle():
    # mu = 10 jams the part on any fence steeper than 5.7 deg, below the default 10 deg
    with pytest.raises(ConfigError, match=re.escape("part.yaml: feeder.beta_deg: no default fence angle")):
        FeederSpec("conveyor").checked_beta_range(Friction(10.0), where="part.yaml: feeder")


def test_feeder_inverted_delta_range(tmp_path):
    _bad(tmp_path, RECT_YAML + "feeder: {delta_deg: [100, 50]}\n", ConfigError, "feeder.delta_deg",
         "expected a range [min, max] with min <= max, got [100, 50]")


@pytest.mark.parametrize("delta", ["[0, 90]", "[10, 180]", "[-5, 90]"])
def test_feeder_delta_range_not_inside_0_180(tmp_path, delta):
    _bad(tmp_path, RECT_YAML + f"feeder: {{delta_deg: {delta}}}\n", ConfigError, "feeder.delta_deg",
         "expected values strictly between 0 and 180 deg")


@pytest.mark.parametrize("beta", ["[0, 30]", "[10, 90]", "[10, 120]"])
def test_feeder_beta_range_not_inside_0_90(tmp_path, beta):
    _bad(tmp_path, RECT_YAML + f"feeder: {{model: conveyor, beta_deg: {beta}}}\n", ConfigError,
         "feeder.beta_deg", "expected values strictly between 0 and 90 deg")


@pytest.mark.parametrize("value", ["[5]", "5", "[5, 10, 20]", "[a, 10]"])
def test_feeder_delta_not_a_range(tmp_path, value):
    _bad(tmp_path, RECT_YAML + f"feeder: {{delta_deg: {value}}}\n", ConfigError, "feeder.delta_deg", "expected")


@pytest.mark.parametrize("n", ["0", "1001", "2.5", "true", "ten"])
def test_feeder_bad_max_length(tmp_path, n):
    _bad(tmp_path, RECT_YAML + f"feeder: {{max_length: {n}}}\n", ConfigError, "feeder.max_length",
         "expected a whole number from 1 to 1000")


def test_feeder_alternate_not_a_bool(tmp_path):
    _bad(tmp_path, RECT_YAML + 'feeder: {alternate: "yes"}\n', ConfigError, "feeder.alternate",
         "expected true or false, got 'yes'")


@pytest.mark.parametrize("width", ["-1", "0", ".inf"])
def test_feeder_bad_belt_width(tmp_path, width):
    _bad(tmp_path, RECT_YAML + f"feeder: {{belt_width: {width}}}\n", ConfigError,
         "feeder.belt_width", "expected")


def test_feeder_settings_are_read(tmp_path):
    pf = load_part_file(_write(tmp_path, RECT_YAML + "feeder: {model: conveyor, delta_deg: [20, 160], "
                                         "beta_deg: [15, 60], alternate: false, belt_width: 50, "
                                         "max_length: 5}\n"))
    f = pf.feeder
    assert f.model == "conveyor"
    assert f.delta_range == pytest.approx((math.radians(20), math.radians(160)))
    assert f.beta_range == pytest.approx((math.radians(15), math.radians(60)))
    assert f.alternate is False
    assert f.belt_width == 50.0
    assert f.max_length == 5


def test_feeder_defaults(tmp_path):
    pf = load_part_file(_write(tmp_path, RECT_YAML))
    assert pf.feeder == FeederSpec()
    assert pf.friction_given is False
    assert pf.friction.mu_lo == 0.0


# ---------------------------------------------------------------------------
# Good files
# ---------------------------------------------------------------------------


def test_there_are_bundled_parts():
    assert len(BUNDLED) >= 9


@pytest.mark.parametrize("path", BUNDLED, ids=[p.stem for p in BUNDLED])
def test_bundled_part_loads(path):
    from shapely.geometry import Point, Polygon

    pf = load_part_file(path)
    part = pf.part
    assert isinstance(part, Part)
    assert pf.path == str(path)
    assert part.area > 0
    assert part.symmetry >= 1
    assert Polygon(part.hull).contains(Point(part.com))
    assert pf.friction_given and pf.friction.mu_lo == pytest.approx(0.3)


def test_rectangle_part():
    pf = load_part_file(PARTS / "rectangle.yaml")
    assert pf.part.name == "rectangle-2x1"
    assert pf.part.units == "cm"
    assert pf.part.com.tolist() == pytest.approx([1.0, 0.5])
    assert pf.part.area == pytest.approx(2.0)
    assert pf.part.symmetry == 2
    assert not pf.part.com_given


def test_l_bracket_com_is_the_true_centroid_not_the_hull_centroid():
    # [0,30]x[0,10] (area 300, centroid (15, 5)) + [0,10]x[10,20] (area 100, centroid (5, 15))
    part = load_part_file(PARTS / "l-bracket.yaml").part
    assert part.area == pytest.approx(400.0)
    assert part.com.tolist() == pytest.approx([12.5, 7.5])
    assert not np.allclose(part.hull_centroid, part.com)


def test_off_centre_plate_uses_the_given_com():
    part = load_part_file(PARTS / "off-centre.yaml").part
    assert part.com_given
    assert part.com.tolist() == [26.0, 9.0]
    assert len(part.holes) == 1
    assert part.area == pytest.approx(40 * 24 - 36)


def test_curved_bundled_parts():
    rr = load_part_file(PARTS / "rounded-rectangle.yaml")
    assert rr.part.curved
    assert rr.part.area == pytest.approx(1400 + 100 * math.pi, rel=1e-5)
    assert rr.part.com.tolist() == pytest.approx([30.0, 15.0])
    cam = load_part_file(PARTS / "svg-cam.yaml")
    assert cam.part.curved
    assert cam.feeder.model == "conveyor"
    assert cam.feeder.beta_range == pytest.approx((math.radians(15), math.radians(60)))
    assert cam.feeder.belt_width == 120.0


def test_default_com_is_the_centroid_of_outline_minus_holes(tmp_path):
    # 4 x 4 square (area 16, centroid (2, 2)) minus a 1 x 1 hole centred at (1, 1):
    # area 15, centroid (16 * 2 - 1 * 1) / 15 = 31 / 15 in x and in y.
    text = ("outline:\n  polygon: [[0, 0], [4, 0], [4, 4], [0, 4]]\n"
            "holes: [[[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]]]\n")
    part = load_part_file(_write(tmp_path, text)).part
    assert part.area == pytest.approx(15.0)
    assert part.com.tolist() == pytest.approx([31 / 15, 31 / 15])
    assert not part.com_given
    # the hull is still the square: its centroid is not the centre of mass
    assert part.hull_centroid.tolist() == pytest.approx([2.0, 2.0])


def test_given_com_is_used(tmp_path):
    part = load_part_file(_write(tmp_path, RECT_YAML + "com: [0.5, 0.25]\n")).part
    assert part.com.tolist() == [0.5, 0.25]
    assert part.com_given
    assert part.symmetry == 1  # the com breaks the rectangle's 2-fold symmetry


def test_single_mu(tmp_path):
    f = load_part_file(_write(tmp_path, RECT_YAML + "friction: {mu: 0.3}\n")).friction
    assert not f.is_range
    assert f.mu_lo == f.mu_hi == 0.3


def test_mu_range(tmp_path):
    pf = load_part_file(_write(tmp_path, RECT_YAML + "friction: {mu: [0.2, 0.4]}\n"))
    assert pf.friction_given
    assert pf.friction.is_range
    assert (pf.friction.mu_lo, pf.friction.mu_hi) == (0.2, 0.4)


def test_name_defaults_to_the_file_stem(tmp_path):
    assert load_part_file(_write(tmp_path, RECT_YAML, "my-part.yaml")).part.name == "my-part"


def _rounded_corner_expected():
    """Area and centroid of the 40 x 20 plate with one corner rounded, by hand."""
    r = 10.0
    # corner piece removed: the square [30, 40] x [0, 10] minus the quarter disc
    # about (30, 10) whose centroid is 4r/(3 pi) from (30, 10) along (+1, -1)
    quarter, d = math.pi * r * r / 4, 4 * r / (3 * math.pi)
    piece_area = r * r - quarter
    piece_x = (r * r * 35 - quarter * (30 + d)) / piece_area
    piece_y = (r * r * 5 - quarter * (10 - d)) / piece_area
    area = 800 - piece_area
    return area, ((800 * 20 - piece_area * piece_x) / area, (800 * 10 - piece_area * piece_y) / area)


def test_yaml_path_and_svg_give_the_same_rounded_shape(tmp_path):
    from_path = load_part_file(_write(tmp_path, ROUNDED_CORNER_PATH, "path.yaml")).part
    from_svg = load_part_file(_write(tmp_path, ROUNDED_CORNER_SVG, "svg.yaml")).part
    area, com = _rounded_corner_expected()
    for part in (from_path, from_svg):
        assert part.curved
        assert part.area == pytest.approx(area, rel=1e-6)
        assert part.com.tolist() == pytest.approx(com, rel=1e-6)
    assert from_path.area == pytest.approx(from_svg.area, rel=1e-9)
    assert from_path.com.tolist() == pytest.approx(from_svg.com.tolist(), rel=1e-9)
    assert len(from_path.outline) == len(from_svg.outline)


def test_bundled_rounded_rectangle_as_svg(tmp_path):
    svg = ("outline:\n  svg: 'M 10 0 H 50 A 10 10 0 0 1 60 10 V 20 A 10 10 0 0 1 50 30 H 10 "
           "A 10 10 0 0 1 0 20 V 10 A 10 10 0 0 1 10 0 Z'\n")
    from_svg = load_part_file(_write(tmp_path, svg)).part
    bundled = load_part_file(PARTS / "rounded-rectangle.yaml").part
    assert from_svg.area == pytest.approx(bundled.area, rel=1e-9)
    assert from_svg.com.tolist() == pytest.approx(bundled.com.tolist(), abs=1e-9)
    assert from_svg.symmetry == bundled.symmetry == 2


def test_min_margin_deg_is_read_and_checked(tmp_path):
    p = tmp_path / "part.yaml"
    p.write_text(RECT_YAML + "feeder: {min_margin_deg: 2}\n")
    assert load_part_file(p).feeder.min_margin == pytest.approx(math.radians(2))
    _bad(tmp_path, RECT_YAML + "feeder: {min_margin_deg: -1}\n", ConfigError,
         "feeder.min_margin_deg", "expected a number >= 0")
    _bad(tmp_path, RECT_YAML + "feeder: {min_margin_deg: 50}\n", ConfigError,
         "feeder.min_margin_deg", "expected degrees from 0 to 45")
