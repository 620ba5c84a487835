"""The YAML form of outline segments (the ``path:`` of a part file's outline).

:func:`segments_from_yaml` reads a list of one-key mappings (``line:``,
``arc:``, ``bezier:``, ``ellipse_arc:``) into the segments of
:mod:`feederplan.geometry.segments`, with one-line errors that name the key
path, what was expected and what was received, and a did-you-mean for
misspelt kinds and keys. :func:`_segment_yaml` writes one segment back in the
same form (for ``feederplan import``, :mod:`feederplan.readwrite.part_yaml`).
Angles are in degrees here, radians in the segments.

Examples
--------
>>> (arc,) = segments_from_yaml(
...     [{"arc": {"center": [0, 0], "radius": 2, "start_deg": 0, "end_deg": 90}}], "outline")
>>> arc
Arc(center=(0.0, 0.0), radius=2.0, start=0.0, end=1.5707963267948966)
>>> _segment_yaml(arc)
'arc: {center: [0.0, 0.0], radius: 2.0, start_deg: 0.0, end_deg: 90.0}'
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from ..errors import ConfigError, close_matches
from ..geometry.segments import (
    Arc,
    CubicBezier,
    EllipticalArc,
    Line,
    QuadraticBezier,
    Segment,
    describe_value,
    finite_number,
    is_sequence,
    point_value,
)

__all__ = ["segments_from_yaml"]


# ---------------------------------------------------------------------------
# Error-message helpers
# ---------------------------------------------------------------------------


def _suggestion(word, choices) -> str:
    """`` (did you mean 'x'?)`` for the closest choice, or ``""``."""
    if not isinstance(word, str):
        return ""
    alias = _ALIASES.get(word.lower())
    if alias in choices:
        return f" (did you mean {alias!r}?)"
    close = close_matches(word, choices)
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


# ---------------------------------------------------------------------------
# YAML
# ---------------------------------------------------------------------------

_YAML_KINDS = ("line", "arc", "bezier", "ellipse_arc")
_ARC_KEYS = ("center", "radius", "start_deg", "end_deg")
_ELLIPSE_KEYS = ("center", "rx", "ry", "rotation_deg", "start_deg", "end_deg")


def _yaml_points(value, path: str, counts: tuple[int, ...], expected: str):
    if not is_sequence(value) or len(value) not in counts:
        got = f"{len(value)} points" if is_sequence(value) else describe_value(value)
        raise ConfigError(f"{path}: expected {expected}, got {got}")
    return [point_value(p, f"{path}[{k}]") for k, p in enumerate(value)]


def _yaml_arc(value, path: str, keys=_ARC_KEYS) -> Arc | EllipticalArc:
    if not isinstance(value, Mapping):
        raise ConfigError(
            f"{path}: expected a mapping with keys {_quoted(keys)}, got {describe_value(value)}"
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
    center = point_value(value["center"], f"{path}.center")
    start = finite_number(value["start_deg"], f"{path}.start_deg")
    end = finite_number(value["end_deg"], f"{path}.end_deg")
    if end == start or abs(end - start) > 360.0:
        raise ConfigError(
            f"{path}.end_deg: expected an angle different from start_deg ({start:g}) "
            f"by at most 360 degrees, got {describe_value(value['end_deg'])}"
        )
    if keys is _ELLIPSE_KEYS:
        rx = finite_number(value["rx"], f"{path}.rx", positive=True)
        ry = finite_number(value["ry"], f"{path}.ry", positive=True)
        rotation = finite_number(value["rotation_deg"], f"{path}.rotation_deg")
        return EllipticalArc(center, rx, ry, math.radians(rotation), math.radians(start), math.radians(end))
    radius = finite_number(value["radius"], f"{path}.radius", positive=True)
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
        parametric angles (see :class:`~feederplan.geometry.segments.EllipticalArc`), its rotation the
        angle of its ``rx`` axis.
    where : str
        Where the list is, for error messages (e.g. ``"part.yaml: outline"``).

    Returns
    -------
    list of Segment
        The segments in order; arc angles in radians. Closure is not checked
        here: see :func:`~feederplan.geometry.sampling.check_closed`.

    Raises
    ------
    ConfigError
        If an item is malformed; the one-line message names its key path,
        what was expected and what was received.

    See Also
    --------
    feederplan.geometry.sampling.check_closed, feederplan.geometry.sampling.sample_segments,
    feederplan.readwrite.svg_path.parse_svg_path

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
        raise ConfigError(f"{where}: expected a list of segments, got {describe_value(items)}")
    if not items:
        raise ConfigError(f"{where}: expected a non-empty list of segments, got an empty list")
    segments: list[Segment] = []
    for i, item in enumerate(items):
        path = f"{where}[{i}]"
        if not isinstance(item, Mapping) or len(item) != 1:
            if not isinstance(item, Mapping):
                got = describe_value(item)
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
# Writing: one segment in the same form
# ---------------------------------------------------------------------------


def _segment_yaml(s, num=None) -> str:
    """One segment in the YAML form; `num` writes a length (default ``repr(float)``), and angles in degrees."""
    num = num or (lambda v: repr(float(v)))
    ang = getattr(num, "angle", num)

    def pt(p):
        return f"[{num(p[0])}, {num(p[1])}]"

    if isinstance(s, Line):
        return f"line: [{pt(s.start)}, {pt(s.end)}]"
    if isinstance(s, Arc):
        return (f"arc: {{center: {pt(s.center)}, radius: {num(s.radius)}, "
                f"start_deg: {ang(math.degrees(s.start))}, end_deg: {ang(math.degrees(s.end))}}}")
    if isinstance(s, EllipticalArc):
        return (f"ellipse_arc: {{center: {pt(s.center)}, rx: {num(s.rx)}, ry: {num(s.ry)}, "
                f"rotation_deg: {ang(math.degrees(s.rotation))}, start_deg: {ang(math.degrees(s.start))}, "
                f"end_deg: {ang(math.degrees(s.end))}}}")
    return "bezier: [" + ", ".join(pt(p) for p in s._control) + "]"
