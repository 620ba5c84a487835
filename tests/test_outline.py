"""Tests for the outline: segments (feederplan.geometry), their YAML and SVG-path readers (feederplan.readwrite), sampling."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from feederplan.errors import ConfigError, GeometryError
from feederplan.geometry.sampling import MAX_TURN, SampledOutline, check_closed, sample_segments
from feederplan.geometry.segments import Arc, CubicBezier, EllipticalArc, Line, QuadraticBezier
from feederplan.readwrite.segments_yaml import segments_from_yaml
from feederplan.readwrite.svg_path import parse_svg_path

SQUARE = [
    Line((0, 0), (1, 0)),
    Line((1, 0), (1, 1)),
    Line((1, 1), (0, 1)),
    Line((0, 1), (0, 0)),
]
SQUARE_POINTS = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
TURN_SLACK = 1e-9  # relative slack when comparing turns with MAX_TURN


def exterior_angles(points):
    """Signed turn at each vertex of a closed polygon (radians)."""
    sides = np.roll(points, -1, axis=0) - points
    prev = np.roll(sides, 1, axis=0)
    cross = prev[:, 0] * sides[:, 1] - prev[:, 1] * sides[:, 0]
    dot = (prev * sides).sum(axis=1)
    return np.arctan2(cross, dot)


def signed_area(points):
    x, y = points.T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def piece_turning(segment, t):
    """Tangent turning of `segment` within each [t[k], t[k+1]] (dense check)."""
    s = np.linspace(0.0, 1.0, 33)
    grid = t[:-1, None] + s * np.diff(t)[:, None]  # (pieces, 33)
    d = segment.derivative(grid)
    angle = np.unwrap(np.arctan2(d[..., 1], d[..., 0]), axis=1)
    return np.abs(np.diff(angle, axis=1)).sum(axis=1)


# ---------------------------------------------------------------------------
# Segments
# ---------------------------------------------------------------------------


def test_line_point_derivative_and_endpoints():
    line = Line((1, 2), (3, 6))
    assert line.start == (1.0, 2.0) and isinstance(line.start[0], float)
    np.testing.assert_array_equal(line.point([0, 0.5, 1]), [[1, 2], [2, 4], [3, 6]])
    np.testing.assert_array_equal(line.derivative([0, 1]), [[2, 4], [2, 4]])
    np.testing.assert_array_equal(line.start_point, [1, 2])
    np.testing.assert_array_equal(line.end_point, [3, 6])
    assert line.point(0.5).shape == (2,)
    assert not line.curved and line.total_turning() == 0.0


def test_arc_points_are_exact_at_ends():
    arc = Arc((1, -1), 2.0, 0.25, 2.0)
    np.testing.assert_array_equal(arc.point([0.0, 1.0]), [arc.start_point, arc.end_point])
    np.testing.assert_array_equal(arc.start_point, [1 + 2 * math.cos(0.25), -1 + 2 * math.sin(0.25)])
    assert arc.curved and arc.total_turning() == pytest.approx(1.75)
    # derivative: d/dt of center + r (cos a, sin a) with a = 0.25 + 1.75 t
    t = np.array([0.3])
    a = 0.25 + 1.75 * t
    expected = 2.0 * 1.75 * np.stack([-np.sin(a), np.cos(a)], axis=-1)
    np.testing.assert_allclose(arc.derivative(t), expected)


def test_elliptical_arc_point_derivative_turning():
    arc = EllipticalArc((1, 1), 2.0, 1.0, math.pi / 2, 0.0, math.pi / 4)
    # rotated by 90 degrees: the local x axis points along +y
    np.testing.assert_allclose(arc.start_point, [1, 3], atol=1e-15)
    h = 1e-6
    numeric = (arc.point([0.5 + h]) - arc.point([0.5 - h])) / (2 * h)
    np.testing.assert_allclose(arc.derivative([0.5]), numeric, rtol=1e-8)
    # tangent goes from direction 90 deg to atan2(1, -2) (local frame)
    assert arc.total_turning() == pytest.approx(math.atan2(1, -2) - math.pi / 2)
    quarter = EllipticalArc((0, 0), 5.0, 0.5, 0.3, 0.0, -math.pi / 2)
    assert quarter.total_turning() == pytest.approx(math.pi / 2)


@pytest.mark.parametrize(
    "curve",
    [
        QuadraticBezier((0, 0), (1, 2), (2, 0)),
        CubicBezier((0, 0), (1, 3), (2, -3), (3, 0)),
    ],
)
def test_bezier_endpoints_and_derivative(curve):
    control = [getattr(curve, f.name) for f in dataclasses.fields(curve)]
    np.testing.assert_array_equal(curve.point([0.0, 1.0]), [control[0], control[-1]])
    np.testing.assert_array_equal(curve.start_point, control[0])
    np.testing.assert_array_equal(curve.end_point, control[-1])
    degree = len(control) - 1
    np.testing.assert_allclose(
        curve.derivative([0.0, 1.0]),
        [degree * np.subtract(control[1], control[0]), degree * np.subtract(control[-1], control[-2])],
    )
    h = 1e-6
    numeric = (curve.point([0.3 + h]) - curve.point([0.3 - h])) / (2 * h)
    np.testing.assert_allclose(curve.derivative([0.3]), numeric, rtol=1e-7)
    assert curve.curved


def test_bezier_total_turning_is_the_control_polygon_turning():
    assert CubicBezier((0, 0), (0, 1), (1, 1), (1, 0)).total_turning() == pytest.approx(math.pi)
    # a zero first leg has no direction and is skipped
    assert CubicBezier((0, 0), (0, 0), (1, 1), (2, 0)).total_turning() == pytest.approx(math.pi / 2)
    assert QuadraticBezier((0, 0), (1, 0), (2, 0)).total_turning() == 0.0
    assert QuadraticBezier((1, 1), (1, 1), (1, 1)).total_turning() == 0.0


def test_segments_are_frozen_values():
    line = Line(np.array([0, 0]), [1, 2])
    assert line == Line((0.0, 0.0), (1.0, 2.0))
    assert hash(line) == hash(Line((0, 0), (1, 2)))
    with pytest.raises(dataclasses.FrozenInstanceError):
        line.start = (5, 5)


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: Arc((0, 0), -1.0, 0.0, 1.0), r"^Arc.radius: expected a positive finite number, got -1.0$"),
        (lambda: Arc((0, 0), 1.0, 0.0, 7.0), r"^Arc.end: expected an angle within 2\*pi of start"),
        (lambda: Line((0, float("nan")), (1, 1)), r"^Line.start\[1\]: expected a finite number, got nan$"),
        (lambda: Line((0, 0, 0), (1, 1)), r"^Line.start: expected a point \[x, y\], got \(0, 0, 0\)$"),
        (lambda: EllipticalArc((0, 0), 1.0, 0.0, 0.0, 0.0, 1.0), r"^EllipticalArc.ry: expected a positive"),
        (lambda: CubicBezier((0, 0), (1, 1), (2, 2), (True, 0)), r"^CubicBezier.p3\[0\]: .* got True$"),
    ],
)
def test_segment_constructors_validate(make, match):
    with pytest.raises(GeometryError, match=match):
        make()


# ---------------------------------------------------------------------------
# Sampling
# ---------------------------------------------------------------------------


def test_square_samples_to_its_corners():
    outline = sample_segments(SQUARE)
    assert outline.points.tolist() == SQUARE_POINTS
    assert outline.points.dtype == np.float64
    assert outline.curved.tolist() == [False] * 4
    assert outline.segment_index.tolist() == [0, 1, 2, 3]


def test_zero_length_segment_is_dropped():
    segments = [SQUARE[0], Line((1, 0), (1, 0)), *SQUARE[1:]]
    outline = sample_segments(segments)
    assert outline.points.tolist() == SQUARE_POINTS
    assert outline.segment_index.tolist() == [0, 2, 3, 4]


def test_full_circle_points_lie_on_circle_and_turn_by_at_most_max_turn():
    center, radius = np.array([1.0, 2.0]), 3.0
    outline = sample_segments([Arc(tuple(center), radius, 0.0, 2 * math.pi)])
    assert len(outline.points) == 1440  # 360 / 0.25
    assert outline.points[0].tolist() == [4.0, 2.0]
    distance = np.hypot(*(outline.points - center).T)
    np.testing.assert_allclose(distance, radius, rtol=1e-15)
    turn = exterior_angles(outline.points)
    assert np.all(turn > 0)
    assert np.all(turn <= MAX_TURN * (1 + TURN_SLACK))
    assert turn.sum() == pytest.approx(2 * math.pi)
    assert outline.curved.all() and (outline.segment_index == 0).all()


def test_clockwise_circle_and_custom_max_turn():
    outline = sample_segments([Arc((0, 0), 1.0, 0.0, -2 * math.pi)], max_turn=math.radians(10))
    assert len(outline.points) == 36
    assert signed_area(outline.points) < 0
    angles = np.degrees(np.arctan2(outline.points[:, 1], outline.points[:, 0]))
    np.testing.assert_allclose(angles[:4], [0, -10, -20, -30], atol=1e-12)


def test_small_arc_still_gets_two_sides():
    arc = Arc((0, 0), 1.0, 0.0, math.radians(0.1))
    outline = sample_segments([arc, Line(tuple(arc.end_point), (0, 0)), Line((0, 0), (1, 0))])
    assert outline.curved.tolist() == [True, True, False, False]
    np.testing.assert_array_equal(outline.points[1], arc.point(0.5))


def test_semicircle_plus_line():
    outline = sample_segments([Arc((0, 0), 1.0, 0.0, math.pi), Line((-1, 0), (1, 0))])
    assert len(outline.points) == 721
    assert outline.curved.sum() == 720 and not outline.curved[-1]
    assert outline.points[-1].tolist() == [-1.0, 0.0]  # the line's start, exact
    assert signed_area(outline.points) == pytest.approx(math.pi / 2, rel=1e-5)


def rounded_rectangle_yaml(w=4.0, h=2.0, r=0.5):
    return [
        {"line": [[r, 0], [w - r, 0]]},
        {"arc": {"center": [w - r, r], "radius": r, "start_deg": -90, "end_deg": 0}},
        {"line": [[w, r], [w, h - r]]},
        {"arc": {"center": [w - r, h - r], "radius": r, "start_deg": 0, "end_deg": 90}},
        {"line": [[w - r, h], [r, h]]},
        {"arc": {"center": [r, h - r], "radius": r, "start_deg": 90, "end_deg": 180}},
        {"line": [[0, h - r], [0, r]]},
        {"arc": {"center": [r, r], "radius": r, "start_deg": 180, "end_deg": 270}},
    ]


def test_rounded_rectangle_from_lines_and_arcs():
    w, h, r = 4.0, 2.0, 0.5
    segments = segments_from_yaml(rounded_rectangle_yaml(w, h, r), "part.yaml: outline")
    check_closed(segments, "part.yaml: outline")
    outline = sample_segments(segments)
    assert len(outline.points) == 4 * (1 + 360)
    assert (~outline.curved).sum() == 4
    straight = np.flatnonzero(~outline.curved)
    assert outline.points[straight].tolist() == [[r, 0], [w, r], [w - r, h], [0, h - r]]
    assert outline.segment_index[straight].tolist() == [0, 2, 4, 6]
    for k in (1, 3, 5, 7):
        arc = segments[k]
        on_arc = outline.points[outline.segment_index == k]
        np.testing.assert_allclose(np.hypot(*(on_arc - arc.center).T), r, rtol=1e-15)
    area = w * h - (4 - math.pi) * r * r
    assert signed_area(outline.points) == pytest.approx(area, rel=1e-6)
    assert np.all(exterior_angles(outline.points) <= math.pi / 2 + 1e-12)


@pytest.mark.parametrize(
    ("curve", "x_to_t", "y_of_t"),
    [
        (QuadraticBezier((0, 0), (1, 2), (2, 0)), 2.0, lambda t: 4 * t * (1 - t)),
        (CubicBezier((0, 0), (1, 3), (2, -3), (3, 0)), 3.0, lambda t: 9 * t * (1 - t) * (1 - 2 * t)),
    ],
)
def test_bezier_sampling_is_on_the_curve_and_dense(curve, x_to_t, y_of_t):
    end = tuple(curve.end_point)
    outline = sample_segments([curve, Line(end, (0, 0))])
    assert outline.points[0].tolist() == [0.0, 0.0]
    assert outline.points[-1].tolist() == list(end)  # the line's start
    on_curve = outline.points[outline.segment_index == 0]
    t = on_curve[:, 0] / x_to_t  # x is linear in t for these curves
    assert np.all(np.diff(t) > 0)
    np.testing.assert_allclose(on_curve[:, 1], y_of_t(t), atol=1e-12)
    turning = piece_turning(curve, np.append(t, 1.0))
    assert np.all(turning <= MAX_TURN * (1 + 1e-6))
    assert len(on_curve) >= math.ceil(curve.total_turning() / MAX_TURN / 2)


def test_bezier_with_cusp_terminates_with_a_modest_count():
    cusp = CubicBezier((0, 0), (1, 1), (0, 1), (1, 0))  # cusp at t = 1/2
    outline = sample_segments([cusp, Line((1, 0), (0, 0))])
    assert 3 < len(outline.points) < 2000
    on_curve = outline.points[outline.segment_index == 0]
    # x(t) = t^3 + ... is not linear here: check against a dense evaluation
    dense = cusp.point(np.linspace(0, 1, 200001))
    nearest = np.min(np.hypot(*(on_curve[:, None, :] - dense[None, ::50, :]).transpose(2, 0, 1)), axis=1)
    assert np.all(nearest < 1e-3)


def test_sampled_outline_is_read_only_and_validated():
    outline = sample_segments(SQUARE)
    with pytest.raises(ValueError):
        outline.points[0, 0] = 5.0
    with pytest.raises(GeometryError, match=r"expected no two consecutive equal points, got points\[3\] == points\[0\]"):
        SampledOutline([[0, 0], [1, 0], [1, 1], [0, 0]], [False] * 4, [0] * 4)
    with pytest.raises(GeometryError, match=r"SampledOutline.curved: expected shape \(3,\), got \(2,\)"):
        SampledOutline([[0, 0], [1, 0], [1, 1]], [False] * 2, [0] * 3)
    with pytest.raises(GeometryError, match=r"shape \(N, 2\) with N >= 3, got shape \(2, 2\)"):
        SampledOutline([[0, 0], [1, 0]], [False] * 2, [0] * 2)


def test_sample_segments_errors():
    with pytest.raises(ConfigError, match=r"^max_turn: expected a positive finite number, got 0.0$"):
        sample_segments(SQUARE, max_turn=0.0)
    with pytest.raises(ConfigError, match=r"^max_turn: expected a positive finite number, got nan$"):
        sample_segments(SQUARE, max_turn=float("nan"))
    with pytest.raises(ConfigError, match=r"^part: expected a closed chain of segments"):
        sample_segments(SQUARE[:3], where="part")
    flat = [Line((0, 0), (1, 0)), Line((1, 0), (0, 0))]
    with pytest.raises(GeometryError, match=r"^part: expected an outline that encloses an area .* got 2 distinct points$"):
        sample_segments(flat, where="part")


# ---------------------------------------------------------------------------
# check_closed
# ---------------------------------------------------------------------------


def test_check_closed_accepts_closed_chains():
    check_closed(SQUARE, "outline")
    check_closed([Arc((0, 0), 1.0, 0.0, 2 * math.pi)], "outline")
    nearly = [Line((0, 0), (1, 0)), Line((1, 1e-10), (0, 1)), Line((0, 1), (0, 0))]
    check_closed(nearly, "outline")


def test_check_closed_tolerance_scales_with_size():
    big = [Line((0, 0), (1e6, 0)), Line((1e6, 1e-4), (0, 1e6)), Line((0, 1e6), (0, 0))]
    check_closed(big, "outline")
    gap = [Line((0, 0), (1e6, 0)), Line((1e6, 1e-2), (0, 1e6)), Line((0, 1e6), (0, 0))]
    with pytest.raises(ConfigError, match=r"^outline\[1\]: expected the segment to start"):
        check_closed(gap, "outline")


def test_check_closed_errors():
    gap = [Line((0, 0), (1, 0)), Line((1, 0.5), (0, 1)), Line((0, 1), (0, 0))]
    with pytest.raises(
        ConfigError,
        match=r"^p.yaml: outline\[1\]: expected the segment to start where the previous one ends \(1, 0\), got \(1, 0.5\)$",
    ):
        check_closed(gap, "p.yaml: outline")
    with pytest.raises(
        ConfigError,
        match=r"^outline: expected a closed chain of segments, got a chain that ends at \(0, 1\) but starts at \(0, 0\)$",
    ):
        check_closed(SQUARE[:3], "outline")
    with pytest.raises(ConfigError, match=r"^outline: expected at least one segment, got none$"):
        check_closed([], "outline")
    with pytest.raises(ConfigError, match=r"^outline\[1\]: expected a segment \(Line, .*\), got \[1, 2\]$"):
        check_closed([SQUARE[0], [1, 2]], "outline")


# ---------------------------------------------------------------------------
# YAML
# ---------------------------------------------------------------------------


def test_yaml_segments():
    segments = segments_from_yaml(
        [
            {"line": [[0, 0], [2, 0]]},
            {"bezier": [[2, 0], [3, 1], [2, 2]]},
            {"bezier": [[2, 2], [1, 3], [0, 3], [0, 2]]},
            {"arc": {"center": [0, 1], "radius": 1, "start_deg": 90, "end_deg": 270}},
        ],
        "outline",
    )
    assert segments == [
        Line((0, 0), (2, 0)),
        QuadraticBezier((2, 0), (3, 1), (2, 2)),
        CubicBezier((2, 2), (1, 3), (0, 3), (0, 2)),
        Arc((0, 1), 1.0, math.pi / 2, 3 * math.pi / 2),
    ]
    check_closed(segments, "outline")
    assert sample_segments(segments).points[0].tolist() == [0.0, 0.0]


def test_yaml_full_circle_is_a_whole_outline():
    segments = segments_from_yaml([{"arc": {"center": [0, 0], "radius": 2, "start_deg": 0, "end_deg": 360}}], "o")
    assert segments[0].end - segments[0].start == 2 * math.pi
    assert len(sample_segments(segments).points) == 1440


W = "part.yaml: outline"
GOOD_ARC = {"center": [0, 0], "radius": 1, "start_deg": 0, "end_deg": 90}


@pytest.mark.parametrize(
    ("items", "match"),
    [
        ("line", r"^part.yaml: outline: expected a list of segments, got 'line'$"),
        ([], r"^part.yaml: outline: expected a non-empty list of segments, got an empty list$"),
        ([3], r"^part.yaml: outline\[0\]: expected a mapping with one key \('line', 'arc', 'bezier' or 'ellipse_arc'\), got 3$"),
        (
            [{"line": [[0, 0], [1, 0]], "arc": GOOD_ARC}],
            r"^part.yaml: outline\[0\]: expected a mapping with one key .*, got keys 'line', 'arc'$",
        ),
        (
            [{"line": [[0, 0], [1, 0]]}, {"circle": GOOD_ARC}],
            r"^part.yaml: outline\[1\]: expected one of 'line', 'arc', 'bezier', 'ellipse_arc', got 'circle' \(did you mean 'arc'\?\)$",
        ),
        ([{"lines": []}], r"^part.yaml: outline\[0\]: expected one of .* got 'lines' \(did you mean 'line'\?\)$"),
        ([{"polygon": []}], r"^part.yaml: outline\[0\]: expected one of 'line', 'arc', 'bezier', 'ellipse_arc', got 'polygon'$"),
        ([{"line": [[0, 0]]}], r"^part.yaml: outline\[0\].line: expected 2 points \[\[x, y\], \[x, y\]\], got 1 points$"),
        ([{"line": "0 0 1 1"}], r"^part.yaml: outline\[0\].line: expected 2 points .*, got '0 0 1 1'$"),
        ([{"line": [[0, 0], [1, 2, 3]]}], r"^part.yaml: outline\[0\].line\[1\]: expected a point \[x, y\], got \[1, 2, 3\]$"),
        ([{"line": [[0, float("nan")], [1, 1]]}], r"^part.yaml: outline\[0\].line\[0\]\[1\]: expected a finite number, got nan$"),
        ([{"line": [[0, 0], [float("inf"), 1]]}], r"^part.yaml: outline\[0\].line\[1\]\[0\]: expected a finite number, got inf$"),
        ([{"line": [[True, 0], [1, 1]]}], r"^part.yaml: outline\[0\].line\[0\]\[0\]: expected a finite number, got True$"),
        ([{"line": [["1", 0], [1, 1]]}], r"^part.yaml: outline\[0\].line\[0\]\[0\]: expected a finite number, got '1'$"),
        (
            [{"line": [[0, 0], [1, 0]]}] * 3 + [{"arc": {**GOOD_ARC, "radius": -2}}],
            r"^part.yaml: outline\[3\].arc.radius: expected a positive finite number, got -2$",
        ),
        ([{"arc": {**GOOD_ARC, "radius": 0}}], r"^part.yaml: outline\[0\].arc.radius: expected a positive finite number, got 0$"),
        ([{"arc": {**GOOD_ARC, "radius": False}}], r"\.arc.radius: expected a positive finite number, got False$"),
        ([{"arc": {**GOOD_ARC, "center": [0]}}], r"^part.yaml: outline\[0\].arc.center: expected a point \[x, y\], got \[0\]$"),
        ([{"arc": {**GOOD_ARC, "start_deg": float("nan")}}], r"\[0\].arc.start_deg: expected a finite number, got nan$"),
        (
            [{"arc": {"center": [0, 0], "radius": 1, "start_deg": 0}}],
            r"^part.yaml: outline\[0\].arc: expected keys 'center', 'radius', 'start_deg', 'end_deg', missing 'end_deg'$",
        ),
        (
            [{"arc": {**GOOD_ARC, "start": 0}}],
            r"^part.yaml: outline\[0\].arc: expected keys .*, got unknown key 'start' \(did you mean 'start_deg'\?\)$",
        ),
        ([{"arc": [0, 0, 1]}], r"^part.yaml: outline\[0\].arc: expected a mapping with keys .*, got \[0, 0, 1\]$"),
        (
            [{"arc": {**GOOD_ARC, "end_deg": 400}}],
            r"^part.yaml: outline\[0\].arc.end_deg: expected an angle different from start_deg \(0\) by at most 360 degrees, got 400$",
        ),
        ([{"arc": {**GOOD_ARC, "end_deg": 0}}], r"\.arc.end_deg: expected an angle different from start_deg \(0\)"),
        (
            [{"bezier": [[0, 0]] * 5}],
            r"^part.yaml: outline\[0\].bezier: expected 3 points \(quadratic\) or 4 points \(cubic\) .*, got 5 points$",
        ),
        ([{"bezier": [[0, 0], [1, 1]]}], r"\[0\].bezier: expected 3 points .* got 2 points$"),
        ([{"bezier": [[0, 0], [1, 1], [2, None]]}], r"^part.yaml: outline\[0\].bezier\[2\]\[1\]: expected a finite number, got None$"),
    ],
)
def test_yaml_errors(items, match):
    with pytest.raises(ConfigError, match=match):
        segments_from_yaml(items, W)


# ---------------------------------------------------------------------------
# SVG
# ---------------------------------------------------------------------------


def test_svg_square_variants():
    expected = [Line((0, 0), (1, 0)), Line((1, 0), (1, 1)), Line((1, 1), (0, 1)), Line((0, 1), (0, 0))]
    for d in [
        "M0 0 L1 0 L1 1 L0 1 Z",
        "M0,0 1,0 1,1 0,1 z",  # implicit lineto after M
        "m0 0 l1 0 0 1 -1 0 z",  # implicit relative lineto after m
        "M0 0 H1 V1 H0 Z",
        "M 0 0 h 1 v 1 h -1 v -1",  # closed by coordinates, no Z
        "\n M0 0L1 0L1 1L0 1L0 0Z \t",
    ]:
        assert parse_svg_path(d, "part.svg") == expected, d
    assert sample_segments(parse_svg_path("M0 0 H1 V1 H0 Z", "s")).points.tolist() == SQUARE_POINTS


def test_svg_number_formats():
    assert parse_svg_path("M-.5.5l1-1 1e-3,2z", "s") == [
        Line((-0.5, 0.5), (0.5, -0.5)),
        Line((0.5, -0.5), (0.501, 1.5)),
        Line((0.501, 1.5), (-0.5, 0.5)),
    ]
    assert parse_svg_path("M0,0L+1E1,0,10,1.5e+1Z", "s")[1] == Line((10, 0), (10, 15))


def test_svg_relative_equals_absolute():
    relative = "m10 10 l4 0 a1 1 0 0 1 1 1 v2 q0 1 -1 1 t-1 1 h-2 c-1 0 -2 -1 -2 -2 s1 -2 2 -2 z"
    absolute = "M10 10 L14 10 A1 1 0 0 1 15 11 V13 Q15 14 14 14 T13 15 H11 C10 15 9 14 9 13 S10 11 11 11 Z"
    rel = parse_svg_path(relative, "s")
    assert rel == parse_svg_path(absolute, "s")
    assert [type(s).__name__ for s in rel] == [
        "Line", "Arc", "Line", "QuadraticBezier", "QuadraticBezier", "Line", "CubicBezier", "CubicBezier", "Line",
    ]
    # T reflects the previous quadratic control point about the current point
    assert rel[4] == QuadraticBezier((14, 14), (13, 14), (13, 15))
    # S reflects the previous cubic control point about the current point
    assert rel[7] == CubicBezier((9, 13), (9, 12), (10, 11), (11, 11))
    check_closed(rel, "s")


def test_svg_smooth_commands_without_a_previous_curve_use_the_current_point():
    segments = parse_svg_path("M0 0 L2 0 S 2 2 0 2 T 0 0", "s")
    assert segments[1] == CubicBezier((2, 0), (2, 0), (2, 2), (0, 2))
    assert segments[2] == QuadraticBezier((0, 2), (0, 2), (0, 0))


def test_svg_arc_semicircle_matches_arc_sampling():
    svg = sample_segments(parse_svg_path("M0 0 A1 1 0 0 1 2 0 Z", "s"))
    direct = sample_segments([Arc((1, 0), 1.0, math.pi, 2 * math.pi), Line((2, 0), (0, 0))])
    np.testing.assert_allclose(svg.points, direct.points, atol=1e-14)
    np.testing.assert_array_equal(svg.curved, direct.curved)
    np.testing.assert_array_equal(svg.segment_index, direct.segment_index)
    assert len(svg.points) == 721
    # sweep-flag 1 is "positive angle": below the chord in these (unflipped) coordinates
    assert svg.points[360].tolist() == pytest.approx([1.0, -1.0])


def test_svg_arc_radius_too_small_is_scaled_up():
    (arc, _) = parse_svg_path("M0 0 A .5 .5 0 0 1 2 0 Z", "s")
    assert arc == Arc((1.0, 0.0), 1.0, math.pi, 2 * math.pi)


@pytest.mark.parametrize(
    ("large", "sweep", "center", "start", "end"),
    [
        (0, 1, (0, 0), 0.0, math.pi / 2),
        (1, 1, (1, 1), -math.pi / 2, math.pi),
        (0, 0, (1, 1), -math.pi / 2, -math.pi),
        (1, 0, (0, 0), 0.0, -3 * math.pi / 2),
    ],
)
def test_svg_arc_flags(large, sweep, center, start, end):
    arc = parse_svg_path(f"M1 0 A1 1 0 {large} {sweep} 0 1 Z", "s")[0]
    assert isinstance(arc, Arc)
    assert arc.center == pytest.approx(center, abs=1e-15)
    assert arc.radius == 1.0
    assert (arc.start, arc.end) == pytest.approx((start, end))
    np.testing.assert_allclose([arc.start_point, arc.end_point], [[1, 0], [0, 1]], atol=1e-15)


def test_svg_arc_packed_flags():
    assert parse_svg_path("M1 0a1,1 0 01-1,1z", "s") == parse_svg_path("M1 0 A1 1 0 0 1 0 1 Z", "s")


def test_svg_full_circle_from_two_arcs():
    outline = sample_segments(parse_svg_path("M0 0 A1 1 0 0 1 2 0 A1 1 0 0 1 0 0 Z", "s"))
    assert len(outline.points) == 1440
    np.testing.assert_allclose(np.hypot(outline.points[:, 0] - 1, outline.points[:, 1]), 1.0, rtol=1e-14)


def test_svg_degenerate_arcs():
    # zero radius: a straight line (SVG F.6.2); coincident end points: omitted
    assert parse_svg_path("M0 0 A0 1 0 0 1 1 1 A1 1 0 0 1 1 1 L0 1 Z", "s") == [
        Line((0, 0), (1, 1)),
        Line((1, 1), (0, 1)),
        Line((0, 1), (0, 0)),
    ]


def test_svg_elliptical_arc():
    segments = parse_svg_path("M0 0 A2 1 0 0 1 4 0 Z", "s")
    arc = segments[0]
    assert isinstance(arc, EllipticalArc)
    assert (arc.center, arc.rx, arc.ry, arc.rotation) == ((2.0, 0.0), 2.0, 1.0, 0.0)
    assert (arc.start, arc.end) == pytest.approx((math.pi, 2 * math.pi))
    outline = sample_segments(segments)
    assert len(outline.points) == 721  # the tangent turns by 180 degrees
    p = outline.points
    np.testing.assert_allclose(((p[:, 0] - 2) / 2) ** 2 + p[:, 1] ** 2, 1.0, rtol=1e-14)
    # equal steps of the tangent's direction, each of at most MAX_TURN
    angle = np.unwrap(np.arctan2(p[:-1, 1], (p[:-1, 0] - 2) / 2))
    t = np.append((angle - arc.start) / (arc.end - arc.start), 1.0)
    np.testing.assert_allclose(piece_turning(arc, t), MAX_TURN, rtol=1e-12)
    np.testing.assert_allclose(exterior_angles(p)[1:-1], MAX_TURN, rtol=1e-4)


def test_svg_rotated_elliptical_arc():
    arc = parse_svg_path("M0 0 A3 1 45 0 0 2 2 Z", "s")[0]
    assert isinstance(arc, EllipticalArc)
    assert arc.rotation == pytest.approx(math.pi / 4)
    np.testing.assert_allclose([arc.start_point, arc.end_point], [[0, 0], [2, 2]], atol=1e-14)
    outline = sample_segments([arc, Line((2, 2), (0, 0))])
    local = (outline.points - arc.center) @ np.array(
        [[math.cos(arc.rotation), -math.sin(arc.rotation)], [math.sin(arc.rotation), math.cos(arc.rotation)]]
    )
    np.testing.assert_allclose((local[:, 0] / 3) ** 2 + local[:, 1] ** 2, 1.0, rtol=1e-13)
    t = np.unwrap(np.arctan2(local[:-1, 1], local[:-1, 0] / 3))
    t = np.append((t - arc.start) / (arc.end - arc.start), 1.0)
    assert np.all(piece_turning(arc, t) <= MAX_TURN * (1 + TURN_SLACK))


def test_circular_elliptical_arc_samples_like_arc():
    ellipse = EllipticalArc((0, 0), 1.0, 1.0, 0.3, 0.0, 2.0)
    arc = Arc((0, 0), 1.0, 0.3, 2.3)
    close = Line(tuple(arc.end_point), tuple(arc.start_point))
    a = sample_segments([ellipse, close]).points
    b = sample_segments([arc, close]).points
    np.testing.assert_allclose(a, b, atol=1e-14)


@pytest.mark.parametrize(
    ("d", "match"),
    [
        ("", r"^part.svg: expected an SVG path, got an empty string$"),
        ("   ", r"^part.svg: expected an SVG path, got an empty string$"),
        (None, r"^part.svg: expected an SVG path string, got None$"),
        ("L1 1 Z", r"^part.svg: expected the path to start with 'M' or 'm' at position 0, got 'L'$"),
        ("0 0 1 1", r"^part.svg: expected the path to start with 'M' or 'm' at position 0, got '0'$"),
        ("M0 0 L1 x Z", r"^part.svg: expected a number at position 8, got 'x'$"),
        ("M0 0 R1 1 Z", r"^part.svg: expected an SVG path command .* or a number at position 5, got 'R'$"),
        ("M0 0 L1", r"^part.svg: expected a number at position 7, got the end of the path$"),
        ("M0 0 H", r"^part.svg: expected a finite number for 'H' at position 6, got the end of the path$"),
        ("M0 0 L1 0 L1 1 Z M3 3 L4 3 L4 4 Z", r"^part.svg: expected a single subpath \(no second 'M' or 'm'\), got a second subpath starting at \(3, 3\)$"),
        ("M0 0 L1 0 m1 1", r"expected a single subpath .*, got a second subpath starting at \(2, 1\)$"),
        ("M0 0 L1 0 L1 1 Z L3 3", r"^part.svg: expected the path to end after its closing 'Z' \(one closed subpath\), got more drawing commands ending at position 21$"),
        ("M0 0 L1 0 L1 1 z 3 3", r"expected the path to end after its closing 'Z' .* at position 17, got '3'$"),
        (
            "M0 0 L1 0 L1 1",
            r"^part.svg: expected a closed SVG path \(ending with Z\), got a path that ends at \(1, 1\) away from its start \(0, 0\)$",
        ),
        ("M0 0 A1 1 0 2 0 1 1 Z", r"^part.svg: expected the flags of the arc ending at position 15 to be 0 or 1, got something else$"),
        ("M0 0 L1e999 0 Z", r"^part.svg: expected a point of finite numbers ending at position 13, got \(inf, 0.0\)$"),
        ("M0 0", r"^part.svg: expected a closed SVG path with drawing commands after 'M', got none$"),
        ("M0 0 Z", r"^part.svg: expected a closed SVG path with drawing commands after 'M', got none$"),
        ("M0 0 L1 1e Z", r"^part.svg: expected an SVG path command .* at position 9, got 'e'$"),
    ],
)
def test_svg_errors(d, match):
    with pytest.raises(ConfigError, match=match):
        parse_svg_path(d, "part.svg")


def test_svg_nearly_closed_path_is_closed():
    segments = parse_svg_path("M0 0 L1 0 L1 1 L1e-12 1e-12", "s")
    assert len(segments) == 3
    assert len(sample_segments(segments).points) == 3


def test_svg_z_adds_closing_line_only_when_needed():
    assert len(parse_svg_path("M0 0 L1 0 L1 1 Z", "s")) == 3
    assert len(parse_svg_path("M0 0 L1 0 L1 1 L0 0 Z", "s")) == 3


# ---------------------------------------------------------------------------
# Properties (seeded)
# ---------------------------------------------------------------------------

finite = st.floats(-100, 100, allow_nan=False)


@settings(derandomize=True, database=None, max_examples=60, deadline=None)
@given(
    cx=finite,
    cy=finite,
    radius=st.floats(0.01, 100),
    start=st.floats(-10, 10),
    sweep=st.floats(0.05, 6.2) | st.floats(-6.2, -0.05),
)
def test_arc_sampling_property(cx, cy, radius, start, sweep):
    arc = Arc((cx, cy), radius, start, start + sweep)
    outline = sample_segments([arc, Line(tuple(arc.end_point), tuple(arc.start_point))])
    on_arc = outline.points[outline.segment_index == 0]
    assert len(on_arc) == max(2, math.ceil(abs(sweep) / MAX_TURN - 1e-9))
    np.testing.assert_allclose(np.hypot(on_arc[:, 0] - cx, on_arc[:, 1] - cy), radius, rtol=1e-12)
    assert np.all(np.abs(exterior_angles(outline.points)[1:-1]) <= MAX_TURN * (1 + 1e-6))
    assert outline.points[0].tolist() == arc.start_point.tolist()


points = st.tuples(st.floats(-10, 10), st.floats(-10, 10))


@settings(derandomize=True, database=None, max_examples=60, deadline=None)
@given(st.lists(points, min_size=4, max_size=4))
def test_cubic_bezier_turning_bound_and_density(control):
    curve = CubicBezier(*control)
    t = np.linspace(0, 1, 4001)
    d = curve.derivative(t)
    speed = np.hypot(d[:, 0], d[:, 1])
    assume(speed.min() > 1e-2 * speed.max())  # no cusp (no tangent there)
    angle = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    assert np.abs(np.diff(angle)).sum() <= curve.total_turning() + 1e-6
    samples = curve._sample_t(MAX_TURN)
    assert samples[0] == 0.0 and samples[-1] == 1.0 and np.all(np.diff(samples) > 0)
    assert np.all(piece_turning(curve, samples) <= MAX_TURN * (1 + 1e-6))


@settings(derandomize=True, database=None, max_examples=40, deadline=None)
@given(
    st.tuples(st.integers(-50, 50), st.integers(-50, 50)),
    st.lists(st.tuples(st.integers(-20, 20), st.integers(-20, 20)), min_size=2, max_size=6),
)
def test_svg_relative_lines_match_absolute(origin, steps):
    corners = np.cumsum([origin, *steps], axis=0).tolist()
    relative = f"m{origin[0]} {origin[1]} " + " ".join(f"l{x} {y}" for x, y in steps) + " z"
    absolute = " ".join(f"{'M' if i == 0 else 'L'}{x} {y}" for i, (x, y) in enumerate(corners)) + " Z"
    try:
        expected = parse_svg_path(absolute, "s")
    except ConfigError:
        with pytest.raises(ConfigError):
            parse_svg_path(relative, "s")
        return
    assert parse_svg_path(relative, "s") == expected
