"""Outline segments: straight lines, circular and elliptical arcs, Bezier curves.

A part's outline is a closed chain of segments -- straight :class:`Line`\\ s,
circular :class:`Arc`\\ s, :class:`EllipticalArc`\\ s (from SVG ``A``
commands) and quadratic or cubic Bezier curves -- written in the part's body
frame, in the units of the part file. Each segment is a small frozen
dataclass that checks its fields on construction, gives its points and
derivatives at parameters ``t``, bounds the turning of its tangent and
chooses where it is sampled. :func:`feederplan.geometry.sampling.sample_segments`
joins a closed chain of them into a polygon; the files that hold segments are
read by :mod:`feederplan.readwrite.segments_yaml` (part files) and
:mod:`feederplan.readwrite.svg_path` (SVG path data).

Conventions
-----------
* Points are ``(x, y)`` in the body frame; nothing is flipped or rounded.
  SVG paths are read as written, although SVG's y axis points down (see
  :func:`feederplan.readwrite.svg_path.parse_svg_path`).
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
   section 8.3 (path data: lines, elliptical arcs, quadratic and cubic
   Bezier curves).

Examples
--------
A half disc: a line, then a semicircle from where the line ends back to its start.

>>> chain = [Line((2, 0), (0, 0)), Arc((1, 0), 1.0, np.pi, 2 * np.pi)]
>>> [segment.curved for segment in chain], chain[1].start_point.round(12).tolist()
([False, True], [0.0, 0.0])
"""

from __future__ import annotations

import math
import numbers
import reprlib
from dataclasses import dataclass, fields

import numpy as np

from ..errors import ConfigError, GeometryError
from ..tolerances import SWEEP_TOL

__all__ = [
    "Line",
    "Arc",
    "EllipticalArc",
    "QuadraticBezier",
    "CubicBezier",
    "Segment",
    "TWO_PI",
    "describe_value",
    "finite_number",
    "is_sequence",
    "point_value",
]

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

TWO_PI = 2.0 * math.pi


# ---------------------------------------------------------------------------
# Validation helpers (shared by the constructors and the YAML reader)
# ---------------------------------------------------------------------------


def describe_value(value) -> str:
    """Short one-line description of a received value for an error message."""
    if isinstance(value, (bool, np.bool_)):
        return repr(bool(value))
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    return reprlib.repr(value)


def finite_number(value, path: str, *, positive: bool = False, error=ConfigError) -> float:
    """Return ``value`` as a finite float (``> 0`` if `positive`), else raise."""
    expected = "a positive finite number" if positive else "a finite number"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise error(f"{path}: expected {expected}, got {describe_value(value)}")
    try:
        number = float(value)
    except OverflowError:
        raise error(f"{path}: expected {expected}, got an integer too large for a float") from None
    if not math.isfinite(number) or (positive and number <= 0.0):
        raise error(f"{path}: expected {expected}, got {describe_value(value)}")
    return number


def is_sequence(value) -> bool:
    """True for a list, tuple or array (a YAML sequence read as one)."""
    return isinstance(value, (list, tuple, np.ndarray))


def point_value(value, path: str, *, error=ConfigError) -> tuple[float, float]:
    """Return ``value`` as an ``(x, y)`` tuple of finite floats, else raise."""
    if not is_sequence(value) or len(value) != 2:
        raise error(f"{path}: expected a point [x, y], got {describe_value(value)}")
    return (
        finite_number(value[0], f"{path}[0]", error=error),
        finite_number(value[1], f"{path}[1]", error=error),
    )


def _freeze_fields(obj, error=GeometryError) -> None:
    """Coerce and check a segment's fields in place (``__post_init__``)."""
    name = type(obj).__name__
    for field in fields(obj):
        value = getattr(obj, field.name)
        path = f"{name}.{field.name}"
        if str(field.type) == "tuple[float, float]":
            clean = point_value(value, path, error=error)
        else:
            positive = field.name in ("radius", "rx", "ry")
            clean = finite_number(value, path, positive=positive, error=error)
        object.__setattr__(obj, field.name, clean)


def _check_sweep(arc, error=GeometryError) -> None:
    """Raise unless ``|arc.end - arc.start| <= 2*pi``."""
    if abs(arc.end - arc.start) > TWO_PI + SWEEP_TOL:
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
