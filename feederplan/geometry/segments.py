"""Outline segments: parse them, check they close, sample them into a polygon.

A part's outline is a closed chain of segments -- straight :class:`Line`\\ s,
circular :class:`Arc`\\ s, :class:`EllipticalArc`\\ s (from SVG ``A``
commands) and quadratic or cubic Bezier curves -- written in the part's body
frame, in the units of the part file. It is read from YAML data
(:func:`segments_from_yaml`) or from an SVG path ``d`` string
(:func:`parse_svg_path`), checked with :func:`check_closed`, and sampled by
:func:`sample_segments` into a :class:`SampledOutline`: a polygon whose
vertices lie exactly on the outline, which keeps every corner of the outline
as a vertex and remembers which of its sides are chords of curves.

Conventions
-----------
* Points are ``(x, y)`` in the body frame; nothing is flipped or rounded.
  SVG paths are read as written, although SVG's y axis points down (see
  :func:`parse_svg_path`).
* Angles are in radians; degrees appear only in the YAML form (``start_deg``,
  ``end_deg``) and in SVG arc commands (the x-axis rotation), as those formats
  define them.
* An arc runs from ``start`` to ``end``: anticlockwise (angle increasing, in a
  frame whose y axis points up) when ``end > start``, clockwise when
  ``end < start``; ``|end - start| <= 2*pi``.
* Every segment is parametrised by ``t`` in ``[0, 1]``: ``point(0)`` is its
  start and ``point(1)`` its end.

References
----------
.. [1] W3C, "Scalable Vector Graphics (SVG) 1.1 (Second Edition)", 2011,
   section 8.3 (path data) and appendix F.6 (elliptical arc implementation
   notes).
.. [2] The seed paper, section 2: the push-stability diagram of a curved
   outline is built by traversing the outline densely, keeping vertices
   exact (MECHANICS.md, "Curved outline").

Examples
--------
>>> outline = sample_segments(parse_svg_path("M0 0 H2 V1 H0 Z", "part.svg"))
>>> outline.points.tolist()
[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]
"""

from __future__ import annotations

import difflib
import math
import numbers
import reprlib
from collections.abc import Mapping
from dataclasses import dataclass, fields

import numpy as np

from ..errors import ConfigError, GeometryError

__all__ = [
    "CLOSE_TOL",
    "MAX_TURN",
    "DUPLICATE_TOL",
    "Line",
    "Arc",
    "EllipticalArc",
    "QuadraticBezier",
    "CubicBezier",
    "Segment",
    "SampledOutline",
    "segments_from_yaml",
    "parse_svg_path",
    "svg_subpaths",
    "support_point",
    "check_closed",
    "sample_segments",
]

#: Relative tolerance for segments meeting end to start, scaled by
#: ``max(1, extent)`` of the outline (its largest bounding-box side).
CLOSE_TOL = 1e-9

#: Largest turn of the tangent between two consecutive samples of a curve
#: (radians; 0.25 degrees).
MAX_TURN = float(np.radians(0.25))

#: Relative tolerance below which two consecutive sampled points are one
#: point, scaled like :data:`CLOSE_TOL`.
DUPLICATE_TOL = 1e-12

# How far |end - start| of an arc may exceed 2*pi (rounding of degrees).
_SWEEP_TOL = 1e-12
# Slack in ceil(turning / max_turn), so that e.g. a semicircle at 0.25 degrees
# is 720 steps and not 721 after rounding.
_STEP_SLACK = 1e-9
# A Bezier piece is not subdivided further once its control polygon is this
# short relative to the whole curve's (only happens at cusps, where the
# tangent reverses and no sampling density bounds the turn).
_BEZIER_MIN_REL = 1e-9
# A control-polygon leg this short relative to the polygon has no direction.
_ZERO_LEG_REL = 1e-12
# Safety bound on Bezier subdivision levels (2**40 pieces is never reached).
_BEZIER_MAX_DEPTH = 40
# Parameters at which segments are evaluated to estimate an outline's extent.
_EXTENT_T = np.linspace(0.0, 1.0, 9)

_TWO_PI = 2.0 * math.pi


# ---------------------------------------------------------------------------
# Validation helpers (shared by the constructors and the YAML reader)
# ---------------------------------------------------------------------------


def _describe(value) -> str:
    """Short one-line description of a received value for an error message."""
    if isinstance(value, (bool, np.bool_)):
        return repr(bool(value))
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    return reprlib.repr(value)


def _number(value, path: str, *, positive: bool = False, error=ConfigError) -> float:
    """Return ``value`` as a finite float (``> 0`` if `positive`), else raise."""
    expected = "a positive finite number" if positive else "a finite number"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise error(f"{path}: expected {expected}, got {_describe(value)}")
    try:
        number = float(value)
    except OverflowError:
        raise error(f"{path}: expected {expected}, got an integer too large for a float") from None
    if not math.isfinite(number) or (positive and number <= 0.0):
        raise error(f"{path}: expected {expected}, got {_describe(value)}")
    return number


def _is_sequence(value) -> bool:
    return isinstance(value, (list, tuple, np.ndarray))


def _point(value, path: str, *, error=ConfigError) -> tuple[float, float]:
    """Return ``value`` as an ``(x, y)`` tuple of finite floats, else raise."""
    if not _is_sequence(value) or len(value) != 2:
        raise error(f"{path}: expected a point [x, y], got {_describe(value)}")
    return (
        _number(value[0], f"{path}[0]", error=error),
        _number(value[1], f"{path}[1]", error=error),
    )


def _suggestion(word, choices) -> str:
    """`` (did you mean 'x'?)`` for the closest choice, or ``""``."""
    if not isinstance(word, str):
        return ""
    alias = _ALIASES.get(word.lower())
    if alias in choices:
        return f" (did you mean {alias!r}?)"
    close = difflib.get_close_matches(word, choices, n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _quoted(names) -> str:
    return ", ".join(repr(name) for name in names)


# Words people write for a segment kind that difflib would not find.
_ALIASES = {
    "circle": "arc",
    "circular_arc": "arc",
    "segment": "line",
    "straight": "line",
    "curve": "bezier",
    "cubic": "bezier",
    "quadratic": "bezier",
    "spline": "bezier",
}


def _freeze_fields(obj, error=GeometryError) -> None:
    """Coerce and check a segment's fields in place (``__post_init__``)."""
    name = type(obj).__name__
    for field in fields(obj):
        value = getattr(obj, field.name)
        path = f"{name}.{field.name}"
        if str(field.type) == "tuple[float, float]":
            clean = _point(value, path, error=error)
        else:
            positive = field.name in ("radius", "rx", "ry")
            clean = _number(value, path, positive=positive, error=error)
        object.__setattr__(obj, field.name, clean)


def _check_sweep(arc, error=GeometryError) -> None:
    """Raise unless ``|arc.end - arc.start| <= 2*pi``."""
    if abs(arc.end - arc.start) > _TWO_PI + _SWEEP_TOL:
        raise error(
            f"{type(arc).__name__}.end: expected an angle within 2*pi of start "
            f"({arc.start:.6g}), got {arc.end!r}"
        )


# ---------------------------------------------------------------------------
# Segments
# ---------------------------------------------------------------------------


def _steps(turning: float, max_turn: float) -> int:
    """Number of sides for a curve that turns by `turning` radians."""
    return max(2, math.ceil(turning / max_turn - _STEP_SLACK))


@dataclass(frozen=True)
class Line:
    """A straight segment from `start` to `end`.

    Parameters
    ----------
    start, end : tuple of float
        End points ``(x, y)``.

    Examples
    --------
    >>> line = Line((0, 0), (2, 1))
    >>> line.point([0.0, 0.5, 1.0]).tolist()
    [[0.0, 0.0], [1.0, 0.5], [2.0, 1.0]]
    >>> line.curved, line.total_turning()
    (False, 0.0)
    """

    start: tuple[float, float]
    end: tuple[float, float]

    curved = False

    def __post_init__(self):
        _freeze_fields(self)

    @property
    def start_point(self) -> np.ndarray:
        """Start point, shape (2,)."""
        return np.array(self.start)

    @property
    def end_point(self) -> np.ndarray:
        """End point, shape (2,)."""
        return np.array(self.end)

    def point(self, t) -> np.ndarray:
        """Points at parameters `t` (array_like), shape ``t.shape + (2,)``."""
        t = np.asarray(t, dtype=float)[..., None]
        return (1.0 - t) * self.start_point + t * self.end_point

    def derivative(self, t) -> np.ndarray:
        """d point / d t at parameters `t`, shape ``t.shape + (2,)``."""
        t = np.asarray(t, dtype=float)
        return np.broadcast_to(self.end_point - self.start_point, t.shape + (2,)).copy()

    def total_turning(self) -> float:
        """Turning of the tangent: 0 for a line."""
        return 0.0

    def _sample_t(self, max_turn: float) -> np.ndarray:
        return np.array([0.0, 1.0])


class _Swept:
    """Methods shared by the arcs: a point ``_at(angle)`` for each angle from
    `start` to `end`, swept linearly in ``t``."""

    curved = True

    def __post_init__(self):
        _freeze_fields(self)
        _check_sweep(self)

    @property
    def start_point(self) -> np.ndarray:
        """Start point, ``_at(start)``, shape (2,)."""
        return self._at(self.start)

    @property
    def end_point(self) -> np.ndarray:
        """End point, ``_at(end)``, shape (2,)."""
        return self._at(self.end)

    def _angle(self, t) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        return (1.0 - t) * self.start + t * self.end  # exact at t = 0 and 1

    def point(self, t) -> np.ndarray:
        """Points at parameters `t` (array_like), shape ``t.shape + (2,)``."""
        return self._at(self._angle(t))


@dataclass(frozen=True)
class Arc(_Swept):
    """A circular arc.

    Parameters
    ----------
    center : tuple of float
        Centre ``(x, y)``.
    radius : float
        Radius, > 0.
    start, end : float
        Polar angles (radians) of the end points about `center`. The arc is
        anticlockwise when ``end > start``, clockwise when ``end < start``;
        ``|end - start| <= 2*pi`` (equal to ``2*pi`` for a full circle).

    Examples
    --------
    >>> arc = Arc((0, 0), 2.0, 0.0, np.pi / 2)
    >>> arc.point([0.0, 1.0]).round(12).tolist()
    [[2.0, 0.0], [0.0, 2.0]]
    >>> float(arc.total_turning() / np.pi)
    0.5
    """

    center: tuple[float, float]
    radius: float
    start: float
    end: float

    def _at(self, angle) -> np.ndarray:
        angle = np.asarray(angle, dtype=float)
        return np.array(self.center) + self.radius * np.stack(
            [np.cos(angle), np.sin(angle)], axis=-1
        )

    def derivative(self, t) -> np.ndarray:
        """d point / d t at parameters `t`, shape ``t.shape + (2,)``."""
        angle = self._angle(t)
        speed = self.radius * (self.end - self.start)
        return speed * np.stack([-np.sin(angle), np.cos(angle)], axis=-1)

    def total_turning(self) -> float:
        """Turning of the tangent, ``|end - start|`` (radians)."""
        return abs(self.end - self.start)

    def _sample_t(self, max_turn: float) -> np.ndarray:
        return np.linspace(0.0, 1.0, _steps(self.total_turning(), max_turn) + 1)


def _ellipse_polar(b, a_axis: float, b_axis: float):
    """Polar angle of ``(a_axis cos b, b_axis sin b)``, unwrapped to lie near `b`."""
    b = np.asarray(b, dtype=float)
    c, s = np.cos(b), np.sin(b)
    return b + np.arctan2((b_axis - a_axis) * s * c, a_axis * c * c + b_axis * s * s)


@dataclass(frozen=True)
class EllipticalArc(_Swept):
    """An arc of an ellipse, as an SVG ``A`` command draws it.

    The point at parametric angle ``a`` is ``center + R(rotation) @ (rx cos a,
    ry sin a)``, with ``R`` the anticlockwise rotation matrix.

    Parameters
    ----------
    center : tuple of float
        Centre ``(x, y)``.
    rx, ry : float
        Semi-axes along the ellipse's own x and y axes, > 0.
    rotation : float
        Anticlockwise angle (radians) from the frame's x axis to the
        ellipse's x axis.
    start, end : float
        Parametric angles (radians) of the end points; same sense rule as
        :class:`Arc`.

    Examples
    --------
    >>> arc = EllipticalArc((0, 0), 2.0, 1.0, 0.0, 0.0, np.pi)
    >>> arc.point([0.0, 0.5, 1.0]).round(12).tolist()
    [[2.0, 0.0], [0.0, 1.0], [-2.0, 0.0]]
    >>> float(arc.total_turning() / np.pi)
    1.0
    """

    center: tuple[float, float]
    rx: float
    ry: float
    rotation: float
    start: float
    end: float

    def _at(self, angle) -> np.ndarray:
        angle = np.asarray(angle, dtype=float)
        lx, ly = self.rx * np.cos(angle), self.ry * np.sin(angle)
        c, s = math.cos(self.rotation), math.sin(self.rotation)
        return np.array(self.center) + np.stack([c * lx - s * ly, s * lx + c * ly], axis=-1)

    def derivative(self, t) -> np.ndarray:
        """d point / d t at parameters `t`, shape ``t.shape + (2,)``."""
        angle = self._angle(t)
        lx, ly = -self.rx * np.sin(angle), self.ry * np.cos(angle)
        c, s = math.cos(self.rotation), math.sin(self.rotation)
        sweep = self.end - self.start
        return sweep * np.stack([c * lx - s * ly, s * lx + c * ly], axis=-1)

    def _tangent_angles(self) -> tuple[float, float]:
        # The tangent at parametric angle a points along (rx cos b, ry sin b)
        # with b = a + pi/2, so its direction is that point's polar angle.
        half = 0.5 * math.pi
        return (
            float(_ellipse_polar(self.start + half, self.rx, self.ry)),
            float(_ellipse_polar(self.end + half, self.rx, self.ry)),
        )

    def total_turning(self) -> float:
        """Turning of the tangent (radians), exact."""
        first, last = self._tangent_angles()
        return abs(last - first)

    def _sample_t(self, max_turn: float) -> np.ndarray:
        # Equal steps of the tangent's direction, mapped back to parameters.
        first, last = self._tangent_angles()
        n = _steps(abs(last - first), max_turn)
        if self.end == self.start:
            return np.linspace(0.0, 1.0, n + 1)
        direction = np.linspace(first, last, n + 1)
        angle = _ellipse_polar(direction, self.ry, self.rx) - 0.5 * math.pi
        t = (angle - self.start) / (self.end - self.start)
        t[0], t[-1] = 0.0, 1.0
        return t


def _bernstein(t, degree: int) -> np.ndarray:
    """Bernstein basis of `degree` at `t`, shape ``t.shape + (degree + 1,)``."""
    t = np.asarray(t, dtype=float)[..., None]
    k = np.arange(degree + 1)
    binomial = np.array([math.comb(degree, i) for i in k], dtype=float)
    return binomial * t**k * (1.0 - t) ** (degree - k)


def _polygon_turning(control: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Total absolute turning and length of control polygons.

    `control` has shape (k, m + 1, 2); legs without a direction (zero length)
    are skipped. Returns two arrays of shape (k,).
    """
    legs = np.diff(control, axis=1)
    length = np.hypot(legs[..., 0], legs[..., 1])
    size = length.sum(axis=1)
    zero = length <= _ZERO_LEG_REL * size[:, None]
    count = legs.shape[1]
    for j in range(1, count):  # carry the last direction over zero legs
        legs[:, j] = np.where(zero[:, j, None], legs[:, j - 1], legs[:, j])
        zero[:, j] &= zero[:, j - 1]
    for j in range(count - 2, -1, -1):  # and the first one back over leading ones
        legs[:, j] = np.where(zero[:, j, None], legs[:, j + 1], legs[:, j])
    a, b = legs[:, :-1], legs[:, 1:]
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    dot = a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]
    return np.abs(np.arctan2(cross, dot)).sum(axis=1), size


def _split_half(control: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """de Casteljau split at t = 1/2 of control polygons of shape (k, m + 1, 2)."""
    left, right = [control[:, 0]], [control[:, -1]]
    level = control
    while level.shape[1] > 1:
        level = 0.5 * (level[:, :-1] + level[:, 1:])
        left.append(level[:, 0])
        right.append(level[:, -1])
    return np.stack(left, axis=1), np.stack(right[::-1], axis=1)


class _Bezier:
    """Methods shared by the Bezier segments (fields ``p0 .. pm``)."""

    curved = True

    def __post_init__(self):
        _freeze_fields(self)

    @property
    def _control(self) -> np.ndarray:
        return np.array([getattr(self, f.name) for f in fields(self)])

    @property
    def start_point(self) -> np.ndarray:
        """Start point `p0`, shape (2,)."""
        return np.array(self.p0)

    @property
    def end_point(self) -> np.ndarray:
        """End point (the last control point), shape (2,)."""
        return self._control[-1]

    def point(self, t) -> np.ndarray:
        """Points at parameters `t` (array_like), shape ``t.shape + (2,)``."""
        control = self._control
        return _bernstein(t, len(control) - 1) @ control

    def derivative(self, t) -> np.ndarray:
        """d point / d t at parameters `t`, shape ``t.shape + (2,)``."""
        control = self._control
        degree = len(control) - 1
        return degree * (_bernstein(t, degree - 1) @ np.diff(control, axis=0))

    def total_turning(self) -> float:
        """Upper bound on the tangent's turning: the control polygon's turning.

        A planar Bezier curve turns no more than its control polygon
        (variation diminishing property); a cusp counts as a turn of pi.
        """
        return float(_polygon_turning(self._control[None])[0][0])

    def _sample_t(self, max_turn: float) -> np.ndarray:
        # Halve pieces, all at once per level, until each piece's control
        # polygon (which bounds the piece's turning) turns by <= max_turn.
        control = self._control
        pieces = np.concatenate(_split_half(control[None]))
        t0, width = np.array([0.0, 0.5]), np.array([0.5, 0.5])
        min_size = _BEZIER_MIN_REL * _polygon_turning(control[None])[1][0]
        for _ in range(_BEZIER_MAX_DEPTH):
            turning, size = _polygon_turning(pieces)
            split = (turning > max_turn) & (size > min_size)
            if not split.any():
                break
            parent = np.repeat(np.arange(len(pieces)), np.where(split, 2, 1))
            right = np.flatnonzero(np.diff(parent, prepend=-1) == 0)  # 2nd half of a split
            left = right - 1
            pieces, t0, width = pieces[parent], t0[parent], width[parent]
            pieces[left], pieces[right] = _split_half(pieces[left])
            width[left] *= 0.5
            width[right] *= 0.5
            t0[right] += width[right]
        return np.append(t0, 1.0)


@dataclass(frozen=True)
class QuadraticBezier(_Bezier):
    """A quadratic Bezier curve with control points `p0`, `p1`, `p2`.

    Examples
    --------
    >>> curve = QuadraticBezier((0, 0), (1, 2), (2, 0))
    >>> curve.point([0.0, 0.5, 1.0]).tolist()
    [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]
    >>> curve.derivative([0.0]).tolist()
    [[2.0, 4.0]]
    """

    p0: tuple[float, float]
    p1: tuple[float, float]
    p2: tuple[float, float]


@dataclass(frozen=True)
class CubicBezier(_Bezier):
    """A cubic Bezier curve with control points `p0`, `p1`, `p2`, `p3`.

    Examples
    --------
    >>> curve = CubicBezier((0, 0), (0, 1), (1, 1), (1, 0))
    >>> curve.point([0.0, 0.5, 1.0]).tolist()
    [[0.0, 0.0], [0.5, 0.75], [1.0, 0.0]]
    >>> float(curve.total_turning() / np.pi)
    1.0
    """

    p0: tuple[float, float]
    p1: tuple[float, float]
    p2: tuple[float, float]
    p3: tuple[float, float]


#: Any outline segment.
Segment = Line | Arc | EllipticalArc | QuadraticBezier | CubicBezier

_SEGMENT_NAMES = "Line, Arc, EllipticalArc, QuadraticBezier or CubicBezier"


# ---------------------------------------------------------------------------
# Sampled outline
# ---------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SampledOutline:
    """A closed polygon sampled from an outline's segments.

    Parameters
    ----------
    points : ndarray, shape (N, 2)
        Vertices in order; the polygon closes from ``points[-1]`` back to
        ``points[0]`` (the first point is not repeated). No two consecutive
        points are equal. N >= 3.
    curved : ndarray of bool, shape (N,)
        ``curved[i]`` is True when the side ``points[i] -> points[(i + 1) % N]``
        is a chord of a curved segment.
    segment_index : ndarray of int, shape (N,)
        Index of the segment that side ``i`` samples.

    Notes
    -----
    The arrays are read-only. Instances compare by identity (arrays have no
    single truth value).

    Raises
    ------
    GeometryError
        If the shapes disagree, a point is not finite, or two consecutive
        points are equal.
    """

    points: np.ndarray
    curved: np.ndarray
    segment_index: np.ndarray

    def __post_init__(self):
        points = np.array(self.points, dtype=np.float64)
        curved = np.array(self.curved, dtype=bool)
        index = np.array(self.segment_index, dtype=np.int_)
        if points.ndim != 2 or points.shape[1] != 2 or len(points) < 3:
            raise GeometryError(
                "SampledOutline.points: expected an array of shape (N, 2) with "
                f"N >= 3, got shape {points.shape}"
            )
        if not np.isfinite(points).all():
            raise GeometryError("SampledOutline.points: expected finite coordinates, got nan or inf")
        for name, array in (("curved", curved), ("segment_index", index)):
            if array.shape != (len(points),):
                raise GeometryError(
                    f"SampledOutline.{name}: expected shape ({len(points)},), got {array.shape}"
                )
        repeated = np.flatnonzero((points == np.roll(points, -1, axis=0)).all(axis=1))
        if repeated.size:
            i = int(repeated[0])
            raise GeometryError(
                f"SampledOutline.points: expected no two consecutive equal points, got "
                f"points[{i}] == points[{(i + 1) % len(points)}]"
            )
        for name, array in (("points", points), ("curved", curved), ("segment_index", index)):
            array.flags.writeable = False
            object.__setattr__(self, name, array)


# ---------------------------------------------------------------------------
# YAML
# ---------------------------------------------------------------------------

_YAML_KINDS = ("line", "arc", "bezier", "ellipse_arc")
_ARC_KEYS = ("center", "radius", "start_deg", "end_deg")
_ELLIPSE_KEYS = ("center", "rx", "ry", "rotation_deg", "start_deg", "end_deg")


def _yaml_points(value, path: str, counts: tuple[int, ...], expected: str):
    if not _is_sequence(value) or len(value) not in counts:
        got = f"{len(value)} points" if _is_sequence(value) else _describe(value)
        raise ConfigError(f"{path}: expected {expected}, got {got}")
    return [_point(p, f"{path}[{k}]") for k, p in enumerate(value)]


def _yaml_arc(value, path: str, keys=_ARC_KEYS) -> Arc | EllipticalArc:
    if not isinstance(value, Mapping):
        raise ConfigError(
            f"{path}: expected a mapping with keys {_quoted(keys)}, got {_describe(value)}"
        )
    for key in value:
        if key not in keys:
            raise ConfigError(
                f"{path}: expected keys {_quoted(keys)}, got unknown key "
                f"{key!r}{_suggestion(key, keys)}"
            )
    missing = [key for key in keys if key not in value]
    if missing:
        raise ConfigError(f"{path}: expected keys {_quoted(keys)}, missing {_quoted(missing)}")
    center = _point(value["center"], f"{path}.center")
    start = _number(value["start_deg"], f"{path}.start_deg")
    end = _number(value["end_deg"], f"{path}.end_deg")
    if end == start or abs(end - start) > 360.0:
        raise ConfigError(
            f"{path}.end_deg: expected an angle different from start_deg ({start:g}) "
            f"by at most 360 degrees, got {_describe(value['end_deg'])}"
        )
    if keys is _ELLIPSE_KEYS:
        rx = _number(value["rx"], f"{path}.rx", positive=True)
        ry = _number(value["ry"], f"{path}.ry", positive=True)
        rotation = _number(value["rotation_deg"], f"{path}.rotation_deg")
        return EllipticalArc(center, rx, ry, math.radians(rotation), math.radians(start), math.radians(end))
    radius = _number(value["radius"], f"{path}.radius", positive=True)
    return Arc(center, radius, math.radians(start), math.radians(end))


def segments_from_yaml(items, where: str) -> list[Segment]:
    """Read outline segments from YAML data.

    Parameters
    ----------
    items : list
        A non-empty list of one-key mappings, each one of::

            {line: [[x, y], [x, y]]}
            {arc: {center: [x, y], radius: r, start_deg: a, end_deg: b}}
            {bezier: [[x, y], [x, y], [x, y]]}          # quadratic
            {bezier: [[x, y], [x, y], [x, y], [x, y]]}  # cubic
            {ellipse_arc: {center: [x, y], rx: a, ry: b, rotation_deg: r,
                           start_deg: a, end_deg: b}}

        Arc angles are in degrees, anticlockwise when ``b > a``, clockwise
        when ``b < a``, with ``0 < |b - a| <= 360``; an ellipse arc's are
        parametric angles (see :class:`EllipticalArc`), its rotation the
        angle of its ``rx`` axis.
    where : str
        Where the list is, for error messages (e.g. ``"part.yaml: outline"``).

    Returns
    -------
    list of Segment
        The segments in order; arc angles in radians. Closure is not checked
        here: see :func:`check_closed`.

    Raises
    ------
    ConfigError
        If an item is malformed; the one-line message names its key path,
        what was expected and what was received.

    See Also
    --------
    check_closed, sample_segments, parse_svg_path

    Examples
    --------
    >>> for segment in segments_from_yaml(
    ...         [{"line": [[1, 0], [-1, 0]]},
    ...          {"arc": {"center": [0, 0], "radius": 1, "start_deg": 180, "end_deg": 360}}],
    ...         "outline"):
    ...     print(segment)
    Line(start=(1.0, 0.0), end=(-1.0, 0.0))
    Arc(center=(0.0, 0.0), radius=1.0, start=3.141592653589793, end=6.283185307179586)
    >>> segments_from_yaml([{"circle": {}}], "part.yaml: outline")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: part.yaml: outline[0]: expected one of 'line', 'arc', 'bezier', 'ellipse_arc', got 'circle' (did you mean 'arc'?)
    """
    if not isinstance(items, (list, tuple)):
        raise ConfigError(f"{where}: expected a list of segments, got {_describe(items)}")
    if not items:
        raise ConfigError(f"{where}: expected a non-empty list of segments, got an empty list")
    segments: list[Segment] = []
    for i, item in enumerate(items):
        path = f"{where}[{i}]"
        if not isinstance(item, Mapping) or len(item) != 1:
            if not isinstance(item, Mapping):
                got = _describe(item)
            else:
                got = f"keys {_quoted(item)}" if item else "an empty mapping"
            raise ConfigError(
                f"{path}: expected a mapping with one key ('line', 'arc', 'bezier' or 'ellipse_arc'), got {got}"
            )
        ((kind, value),) = item.items()
        if kind not in _YAML_KINDS:
            raise ConfigError(
                f"{path}: expected one of {_quoted(_YAML_KINDS)}, got "
                f"{kind!r}{_suggestion(kind, _YAML_KINDS)}"
            )
        path = f"{path}.{kind}"
        if kind == "line":
            segments.append(Line(*_yaml_points(value, path, (2,), "2 points [[x, y], [x, y]]")))
        elif kind == "arc":
            segments.append(_yaml_arc(value, path))
        elif kind == "ellipse_arc":
            segments.append(_yaml_arc(value, path, _ELLIPSE_KEYS))
        else:
            points = _yaml_points(
                value, path, (3, 4), "3 points (quadratic) or 4 points (cubic) [[x, y], ...]"
            )
            segments.append(QuadraticBezier(*points) if len(points) == 3 else CubicBezier(*points))
    return segments


# ---------------------------------------------------------------------------
# SVG
# ---------------------------------------------------------------------------

_SVG_COMMAND_LETTERS = "MmLlHhVvCcSsQqTtAaZz"
_SVG_SEPARATORS = " ,\t\n\r\f"


def _token_at(d: str, pos: int) -> tuple[int, str]:
    """Position and quoted text of the number or character at or after `pos`."""
    from svgelements import num_re

    while pos < len(d) and d[pos] in _SVG_SEPARATORS:
        pos += 1
    if pos >= len(d):
        return pos, "the end of the path"
    match = num_re.match(d, pos)
    return pos, repr(match.group() if match and match.lastgroup == "FLOAT" else d[pos])


class _XY(tuple):
    """A point with ``.x`` and ``.y``, as svgelements' lexer reads the current point."""

    __slots__ = ()

    def __new__(cls, x, y):
        return super().__new__(cls, (float(x), float(y)))

    x = property(lambda self: self[0])
    y = property(lambda self: self[1])


class _PathBuilder:
    """Receives the commands of svgelements' path lexer and builds our segments.

    svgelements (``SVGLexicalParser``) tokenises the path data and calls
    ``move``, ``line``, ``cubic``, ``arc``... with absolute coordinates
    (relative ones already added to ``current_point``, except for H and V);
    this object turns them into exact :class:`Line`, :class:`Arc`,
    :class:`EllipticalArc` and Bezier segments, one list per subpath.
    """

    def __init__(self, where: str, single: bool):
        self.where, self.single = where, single
        self.subpaths = []          # [segments, closed, start] per subpath
        self.current_point = None   # read by the lexer for relative coordinates
        self.start_point = None
        self.previous = ""          # the previous command kind, for S and T
        self.control = None         # its last control point
        self.lexer = None

    # -- the lexer's interface ------------------------------------------------

    def start(self):
        pass

    def end(self):
        pass

    def move(self, coord, relative=False):
        self._finite(coord)
        if self.subpaths:
            if self.single:
                raise ConfigError(
                    f"{self.where}: expected a single subpath (no second 'M' or 'm'), got a second "
                    f"subpath starting at ({coord[0]:.6g}, {coord[1]:.6g})"
                )
        self.subpaths.append([[], False, _XY(*coord)])
        self.current_point = self.start_point = _XY(*coord)
        self.previous = "M"

    def line(self, coord, relative=False):
        if isinstance(coord, str):  # svgelements' "inline close": L ... Z
            self.closed()
            return
        self._add_line(coord)
        self.previous = "L"

    def horizontal(self, x, relative=False):
        self._need_number(x, "H")
        self._add_line((x + self.current_point.x if relative else x, self.current_point.y))
        self.previous = "L"

    def vertical(self, y, relative=False):
        self._need_number(y, "V")
        self._add_line((self.current_point.x, y + self.current_point.y if relative else y))
        self.previous = "L"

    def cubic(self, c1, c2, end, relative=False):
        self._curve(CubicBezier, [c1, c2, end], "C")

    def smooth_cubic(self, c2, end, relative=False):
        self._curve(CubicBezier, [self._mirrored("C"), c2, end], "C")

    def quad(self, c, end, relative=False):
        self._curve(QuadraticBezier, [c, end], "Q")

    def smooth_quad(self, end, relative=False):
        self._curve(QuadraticBezier, [self._mirrored("Q"), end], "Q")

    def arc(self, rx, ry, rotation, large, sweep, end, relative=False):
        self._open()
        if not (isinstance(large, bool) and isinstance(sweep, bool)):
            raise ConfigError(
                f"{self.where}: expected the flags of the arc ending at position {self.lexer.pos} "
                "to be 0 or 1, got something else"
            )
        for value in (rx, ry, rotation):
            self._need_number(value, "A")
        if isinstance(end, str):
            end = self.start_point
        self._finite(end)
        new = _svg_arc(tuple(self.current_point), tuple(end), rx, ry, rotation, large, sweep)
        if new is not None:
            self.subpaths[-1][0].append(new)
        self.current_point = _XY(*end)
        self.previous = "A"

    def closed(self, relative=False):
        self._open()
        sub = self.subpaths[-1]
        if self.current_point != self.start_point:
            sub[0].append(Line(tuple(self.current_point), tuple(self.start_point)))
        sub[1] = True
        self.current_point = self.start_point
        self.previous = "Z"

    # -- helpers ---------------------------------------------------------------

    def _token(self) -> str:
        return _token_at(self.lexer.pathd, self.lexer.pos)[1]

    def _open(self):
        if not self.subpaths:
            raise ConfigError(f"{self.where}: expected the path to start with 'M' or 'm'")
        if self.subpaths[-1][1]:
            if self.single:
                raise ConfigError(
                    f"{self.where}: expected the path to end after its closing 'Z' (one closed subpath), "
                    f"got more drawing commands ending at position {self.lexer.pos}"
                )
            # a command after Z starts a new subpath at the start point (SVG 1.1, 8.3.3)
            self.subpaths.append([[], False, self.start_point])

    def _finite(self, coord):
        if coord is None or not all(math.isfinite(v) for v in coord):
            got = "nothing" if coord is None else f"({coord[0]!r}, {coord[1]!r})"
            raise ConfigError(
                f"{self.where}: expected a point of finite numbers ending at position "
                f"{self.lexer.pos}, got {got}"
            )

    def _need_number(self, value, command):
        if value is None or not math.isfinite(value):
            raise ConfigError(
                f"{self.where}: expected a finite number for '{command}' at position {self.lexer.pos}, "
                f"got {self._token() if value is None else repr(value)}"
            )

    def _add_line(self, end):
        self._open()
        self._finite(end)
        end = _XY(*end)
        if end != self.current_point:
            self.subpaths[-1][0].append(Line(tuple(self.current_point), tuple(end)))
        self.current_point = end

    def _mirrored(self, kind):
        current = self.current_point
        if self.previous == kind and self.control is not None:
            return (2.0 * current.x - self.control[0], 2.0 * current.y - self.control[1])
        return tuple(current)

    def _curve(self, cls, points, kind):
        self._open()
        if any(isinstance(p, str) for p in points):
            points = [tuple(self.start_point) if isinstance(p, str) else p for p in points]
        for p in points:
            self._finite(p)
        points = [tuple(map(float, p)) for p in points]
        current = tuple(self.current_point)
        if any(p != current for p in points):
            self.subpaths[-1][0].append(cls(current, *points))
        self.control = points[-2]
        self.current_point = _XY(*points[-1])
        self.previous = kind


def _angle_between(ux, uy, vx, vy) -> float:
    return math.atan2(ux * vy - uy * vx, ux * vx + uy * vy)


def _svg_arc(p1, p2, rx, ry, rotation_deg, large, sweep) -> Segment | None:
    """SVG endpoint arc parameters to a centre-parametrised segment.

    Follows SVG 1.1 appendix F.6.2 (out-of-range parameters), F.6.5 (the
    conversion) and F.6.6 (scaling up radii that are too small). Returns None
    for an arc whose end points coincide (omitted per F.6.2).
    """
    (x1, y1), (x2, y2) = p1, p2
    if (x1, y1) == (x2, y2):
        return None
    rx, ry = abs(rx), abs(ry)
    if rx == 0.0 or ry == 0.0:
        return Line(p1, p2)
    phi = math.radians(rotation_deg % 360.0)
    cos_phi, sin_phi = math.cos(phi), math.sin(phi)
    hx, hy = 0.5 * (x1 - x2), 0.5 * (y1 - y2)
    x1p = cos_phi * hx + sin_phi * hy
    y1p = -sin_phi * hx + cos_phi * hy
    scale = (x1p / rx) ** 2 + (y1p / ry) ** 2  # Lambda of F.6.6
    if scale >= 1.0:  # radii too small: scale them up, centre at the midpoint
        rx, ry = rx * math.sqrt(scale), ry * math.sqrt(scale)
        coef = 0.0
    else:  # F.6.5.2's square root, divided through by (rx ry)^2
        coef = math.sqrt((1.0 - scale) / scale)
    if large == sweep:
        coef = -coef
    cxp, cyp = coef * rx * y1p / ry, -coef * ry * x1p / rx
    cx = cos_phi * cxp - sin_phi * cyp + 0.5 * (x1 + x2)
    cy = sin_phi * cxp + cos_phi * cyp + 0.5 * (y1 + y2)
    ux, uy = (x1p - cxp) / rx, (y1p - cyp) / ry
    vx, vy = (-x1p - cxp) / rx, (-y1p - cyp) / ry
    theta = _angle_between(1.0, 0.0, ux, uy)
    delta = _angle_between(ux, uy, vx, vy)
    if not sweep and delta > 0.0:
        delta -= _TWO_PI
    elif sweep and delta < 0.0:
        delta += _TWO_PI
    if rx == ry:
        return Arc((cx, cy), rx, theta + phi, theta + phi + delta)
    return EllipticalArc((cx, cy), rx, ry, phi, theta, theta + delta)


def svg_subpaths(d: str, where: str, *, single: bool = False) -> list[tuple[list[Segment], bool]]:
    """Read the subpaths of SVG path data, tokenised by svgelements.

    Parameters
    ----------
    d : str
        The path data (a ``d`` attribute).
    where : str
        Where the path is, for error messages.
    single : bool, optional
        Refuse a second subpath and anything after the closing Z (the
        ``svg:`` key of a part file holds one closed outline).

    Returns
    -------
    list of (list of Segment, bool)
        Each subpath's segments, in the coordinates as written, and whether
        it was closed with Z. Subpaths without drawing commands are dropped.

    Raises
    ------
    ConfigError
        On an empty path, a path that does not start with M, malformed data
        (the message gives the position where the lexer stopped), flags
        other than 0 or 1, numbers that are not finite.

    Examples
    --------
    >>> [(len(s), closed) for s, closed in svg_subpaths("M0 0 H4 V4 H0 Z M1 1 h1 v1 h-1 z", "cam.svg")]
    [(4, True), (4, True)]
    """
    from svgelements import SVGLexicalParser

    if not isinstance(d, str):
        raise ConfigError(f"{where}: expected an SVG path string, got {_describe(d)}")
    text = d.strip()
    if not text:
        raise ConfigError(f"{where}: expected an SVG path, got an empty string")
    if text[0] not in "Mm":
        pos, token = _token_at(d, 0)
        raise ConfigError(f"{where}: expected the path to start with 'M' or 'm' at position {pos}, got {token}")
    builder = _PathBuilder(where, single)
    lexer = SVGLexicalParser()
    builder.lexer = lexer
    try:
        lexer.parse(builder, d)
    except ConfigError:
        raise
    except (ValueError, TypeError):
        pos, token = _token_at(d, lexer.pos)
        if d[:lexer.pos].rstrip(_SVG_SEPARATORS)[-1:] in ("z", "Z"):  # numbers after a Z
            expected = ("the path to end after its closing 'Z' (one closed subpath)" if single
                        else "a command letter after the closing 'Z'")
            raise ConfigError(f"{where}: expected {expected} at position {pos}, got {token}") from None
        raise ConfigError(f"{where}: expected a number at position {pos}, got {token}") from None
    pos, token = _token_at(d, lexer.pos)
    if pos < len(d):
        closed = bool(builder.subpaths) and builder.subpaths[-1][1]
        if single and closed:
            raise ConfigError(f"{where}: expected the path to end after its closing 'Z' (one closed "
                              f"subpath) at position {pos}, got {token}")
        raise ConfigError(f"{where}: expected an SVG path command (M, L, H, V, C, S, Q, T, A, Z or lower "
                          f"case) or a number at position {pos}, got {token}")
    return [(segments, closed) for segments, closed, _ in builder.subpaths if segments]


def parse_svg_path(d: str, where: str, *, tol: float = CLOSE_TOL) -> list[Segment]:
    """Read outline segments from an SVG path ``d`` attribute.

    The path data is tokenised by svgelements' lexer (see
    :func:`svg_subpaths`): commands M, L, H, V, C, S, Q, T, A and Z in
    absolute (upper case) and relative (lower case) form, implicit
    repetition, numbers such as ``1e-3`` or ``-.5.5`` (two numbers). The
    path must be one closed subpath: a single leading M/m, ending with Z/z
    or with its last point equal to its first (within `tol`). Arcs are
    converted here from SVG's endpoint form to centre form (SVG 1.1 F.6.5,
    F.6.6), exactly: a semicircle's centre is the chord's midpoint to the
    last bit.

    Coordinates are kept exactly as written. SVG's y axis points down, so an
    outline that looks anticlockwise in an SVG viewer is clockwise here, and
    an arc drawn with sweep-flag 1 (clockwise on screen) comes out with
    ``end > start`` (anticlockwise in this y-up convention). (SVG *files*,
    read by :mod:`feederplan.readwrite.cad`, are flipped to look as drawn.)

    Parameters
    ----------
    d : str
        The path data.
    where : str
        Where the path is, for error messages (e.g. ``"part.yaml: svg"``).
    tol : float, optional
        Relative closing tolerance, scaled by ``max(1, extent)``.

    Returns
    -------
    list of Segment
        The segments in order. A Z adds a closing :class:`Line` when the
        current point differs from the start. Zero-length lines and curves
        are dropped; arcs with equal radii become :class:`Arc`, others
        :class:`EllipticalArc`; arcs with a zero radius become lines.

    Raises
    ------
    ConfigError
        On an empty path, malformed data (with the position), a command
        before M, a second subpath, anything after the closing Z, or a path
        that does not close.

    See Also
    --------
    segments_from_yaml, sample_segments, svg_subpaths

    References
    ----------
    .. [1] W3C, "Scalable Vector Graphics (SVG) 1.1 (Second Edition)", 2011,
       section 8.3 and appendix F.6.

    Examples
    --------
    >>> for segment in parse_svg_path("M0,0 h2 a1,1 0 0 1 -2,0 z", "part.svg"):
    ...     print(segment)
    Line(start=(0.0, 0.0), end=(2.0, 0.0))
    Arc(center=(1.0, 0.0), radius=1.0, start=0.0, end=3.141592653589793)
    >>> parse_svg_path("M0 0 L1 0 L1 1", "part.svg")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: part.svg: expected a closed SVG path (ending with Z), got a path that ends at (1, 1) away from its start (0, 0)
    """
    subpaths = svg_subpaths(d, where, single=True)
    if not subpaths:
        raise ConfigError(
            f"{where}: expected a closed SVG path with drawing commands after 'M', got none"
        )
    ((segments, closed),) = subpaths
    if not closed:
        start, current = segments[0].start_point, segments[-1].end_point
        gap = math.hypot(*(current - start))
        if gap > tol * max(1.0, _extent(segments)):
            raise ConfigError(
                f"{where}: expected a closed SVG path (ending with Z), got a path that ends at "
                f"({current[0]:.6g}, {current[1]:.6g}) away from its start "
                f"({start[0]:.6g}, {start[1]:.6g})"
            )
    return segments


# ---------------------------------------------------------------------------
# Closure and sampling
# ---------------------------------------------------------------------------


def _extent(segments) -> float:
    """Largest bounding-box side of a few points on each segment."""
    points = np.concatenate([segment.point(_EXTENT_T) for segment in segments])
    return float(np.ptp(points, axis=0).max())


def check_closed(segments, where: str, *, tol: float = CLOSE_TOL) -> None:
    """Check that segments form one closed chain.

    Each segment must start where the previous one ends, and the last must
    end where the first starts, within ``tol * max(1, extent)`` (extent: the
    largest side of the outline's bounding box).

    Parameters
    ----------
    segments : sequence of Segment
        The outline, in order.
    where : str
        Where the outline is, for error messages.
    tol : float, optional
        Relative tolerance.

    Raises
    ------
    ConfigError
        If the list is empty, holds something that is not a segment, has a
        gap between two segments (the message names the second one), or does
        not close.

    See Also
    --------
    segments_from_yaml, sample_segments

    Examples
    --------
    >>> square = [Line((0, 0), (1, 0)), Line((1, 0), (1, 1)),
    ...           Line((1, 1), (0, 1)), Line((0, 1), (0, 0))]
    >>> check_closed(square, "outline")
    >>> check_closed(square[:3], "outline")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: outline: expected a closed chain of segments, got a chain that ends at (0, 1) but starts at (0, 0)
    """
    segments = list(segments)
    if not segments:
        raise ConfigError(f"{where}: expected at least one segment, got none")
    for i, segment in enumerate(segments):
        if not isinstance(segment, Segment):
            raise ConfigError(
                f"{where}[{i}]: expected a segment ({_SEGMENT_NAMES}), got {_describe(segment)}"
            )
    starts = np.array([segment.start_point for segment in segments])
    ends = np.array([segment.end_point for segment in segments])
    limit = tol * max(1.0, _extent(segments))
    gaps = np.hypot(*(starts[1:] - ends[:-1]).T)
    bad = np.flatnonzero(gaps > limit)
    if bad.size:
        i = int(bad[0]) + 1
        (x, y), (sx, sy) = ends[i - 1], starts[i]
        raise ConfigError(
            f"{where}[{i}]: expected the segment to start where the previous one ends "
            f"({x:.6g}, {y:.6g}), got ({sx:.6g}, {sy:.6g})"
        )
    (x, y), (sx, sy) = ends[-1], starts[0]
    if math.hypot(x - sx, y - sy) > limit:
        raise ConfigError(
            f"{where}: expected a closed chain of segments, got a chain that ends at "
            f"({x:.6g}, {y:.6g}) but starts at ({sx:.6g}, {sy:.6g})"
        )


def sample_segments(
    segments,
    *,
    max_turn: float = MAX_TURN,
    where: str = "outline",
    close_tol: float = CLOSE_TOL,
) -> SampledOutline:
    """Sample a closed chain of segments into a polygon.

    A :class:`Line` contributes its start point (one straight side). A curved
    segment contributes the first n of n + 1 samples (its end is the next
    segment's start), all its sides curved: arcs at n = max(2,
    ceil(turning / max_turn)) equal steps of angle, elliptical arcs at equal
    steps of the tangent's direction, Bezier curves subdivided until the
    tangent turns by at most `max_turn` within each side (except at a cusp).
    Every sample lies on its segment (on an arc: exactly ``center + r * (cos,
    sin)``), and each segment's start point is a vertex. Consecutive points
    closer than :data:`DUPLICATE_TOL` (relative) are merged, the later side
    kept.

    Parameters
    ----------
    segments : sequence of Segment
        A closed chain (checked with :func:`check_closed`).
    max_turn : float, optional
        Largest turn of the tangent along one curved side (radians, > 0).
    where : str, optional
        Where the outline is, for error messages.
    close_tol : float, optional
        Relative closing tolerance passed to :func:`check_closed`.

    Returns
    -------
    SampledOutline

    Raises
    ------
    ConfigError
        If `max_turn` is not a positive finite number, or the chain is not
        closed.
    GeometryError
        If fewer than 3 distinct points remain.

    See Also
    --------
    check_closed, segments_from_yaml, parse_svg_path

    Examples
    --------
    A unit square from lines samples to its 4 corners:

    >>> square = [Line((0, 0), (1, 0)), Line((1, 0), (1, 1)),
    ...           Line((1, 1), (0, 1)), Line((0, 1), (0, 0))]
    >>> sample_segments(square).points.tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]

    A semicircle (180 degrees at 0.25 degrees per side) closed by a line:

    >>> half = [Arc((0, 0), 1.0, 0.0, np.pi), Line((-1, 0), (1, 0))]
    >>> outline = sample_segments(half)
    >>> len(outline.points), int(outline.curved.sum()), int(outline.segment_index[-1])
    (721, 720, 1)
    """
    max_turn = _number(max_turn, "max_turn", positive=True)
    segments = list(segments)
    check_closed(segments, where, tol=close_tol)
    points, curved, index = [], [], []
    for i, segment in enumerate(segments):
        t = segment._sample_t(max_turn)[:-1]
        points.append(segment.point(t))
        curved.append(np.full(len(t), segment.curved))
        index.append(np.full(len(t), i))
    points = np.concatenate(points)
    curved = np.concatenate(curved)
    index = np.concatenate(index)

    limit = DUPLICATE_TOL * max(1.0, float(np.ptp(points, axis=0).max()))
    while len(points) > 1:
        step = np.roll(points, -1, axis=0) - points
        keep = np.hypot(step[:, 0], step[:, 1]) > limit  # side i has a length
        if keep.all():
            break
        if not keep.any():
            keep[0] = True
        points, curved, index = points[keep], curved[keep], index[keep]
    if len(points) < 3:
        raise GeometryError(
            f"{where}: expected an outline that encloses an area (at least 3 distinct "
            f"points), got {len(points)} distinct point{'s' if len(points) != 1 else ''}"
        )
    return SampledOutline(points, curved, index)


# ---------------------------------------------------------------------------
# Support points (exact contacts with a straight fence)
# ---------------------------------------------------------------------------

def _in_sweep(angle: float, start: float, end: float) -> bool:
    """Whether ``angle`` lies on the sweep from ``start`` to ``end`` (either sense)."""
    lo, hi = (start, end) if end >= start else (end, start)
    k = math.ceil((lo - angle) / (2 * math.pi))
    return angle + 2 * math.pi * k <= hi


def support_point(segment, u, near=None) -> np.ndarray:
    """The point of ``segment`` farthest in direction ``u`` (a local maximum of p . u).

    This is where a straight fence with outward normal ``u`` touches the
    segment. Closed form for lines and arcs; for Beziers the local maxima of
    p(t) . u are the roots of p'(t) . u, and the one nearest ``near`` (a
    point, e.g. the chord's midpoint) is returned.

    Parameters
    ----------
    segment : Segment
    u : array_like, shape (2,)
        Direction (need not be unit).
    near : array_like, shape (2,), optional
        Preferred neighbourhood when several local maxima exist.

    Examples
    --------
    >>> arc = Arc((0.0, 0.0), 2.0, 0.0, np.pi)
    >>> support_point(arc, [0.0, 1.0]).round(12).tolist()
    [0.0, 2.0]
    >>> support_point(arc, [0.0, -1.0]).round(12).tolist()   # outside the sweep: an end
    [2.0, 0.0]
    """
    u = np.asarray(u, dtype=float)
    ends = [segment.start_point, segment.end_point]
    cands = list(ends)
    if isinstance(segment, Arc):
        a = math.atan2(u[1], u[0])
        if _in_sweep(a, segment.start, segment.end):
            cands.append(np.array(segment.center) + segment.radius * u / np.hypot(*u))
    elif isinstance(segment, EllipticalArc):
        c, s = math.cos(segment.rotation), math.sin(segment.rotation)
        vx, vy = c * u[0] + s * u[1], -s * u[0] + c * u[1]
        a = math.atan2(segment.ry * vy, segment.rx * vx)
        if _in_sweep(a, segment.start, segment.end):
            cands.append(segment._at(a))
    elif isinstance(segment, (QuadraticBezier, CubicBezier)):
        ctrl = np.array(segment._control, dtype=float)
        w = ctrl @ u
        if len(w) == 4:   # d/dt of the cubic's dot product: a t^2 + b t + c
            a = 3 * (-w[0] + 3 * w[1] - 3 * w[2] + w[3])
            b = 6 * (w[0] - 2 * w[1] + w[2])
            cc = 3 * (w[1] - w[0])
        else:
            a, b, cc = 0.0, 2 * (w[0] - 2 * w[1] + w[2]), 2 * (w[1] - w[0])
        roots = []
        if abs(a) > 1e-15 * (abs(b) + abs(cc) + 1e-300):
            disc = b * b - 4 * a * cc
            if disc >= 0:
                sq = math.sqrt(disc)
                roots = [(-b - sq) / (2 * a), (-b + sq) / (2 * a)]
        elif abs(b) > 0:
            roots = [-cc / b]
        for t in roots:
            if 0.0 <= t <= 1.0:
                cands.append(segment.point(np.array([t]))[0])
    pts = np.array(cands)
    if near is not None and len(pts) > 2:
        # the local maximum nearest the hint; ends only if nothing interior is close
        near = np.asarray(near, float)
        best = pts[np.argmax(pts @ u)]
        interior = pts[2:]
        d = np.hypot(*(interior - near).T)
        cand = interior[np.argmin(d)]
        good = cand @ u >= best @ u - 1e-9 * (1 + abs(best @ u))
        return cand if good or np.min(d) < np.hypot(*(best - near)) else best
    return pts[np.argmax(pts @ u)]
