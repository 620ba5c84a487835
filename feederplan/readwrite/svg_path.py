"""SVG path data (a ``d`` attribute) read into outline segments.

:func:`parse_svg_path` reads the one closed subpath of a part file's ``svg:``
key, :func:`svg_subpaths` every subpath of a path element in an SVG file
(:mod:`feederplan.readwrite.svg`). svgelements' lexer tokenises the data and
calls back a builder (:class:`_PathBuilder`) that makes the exact segments of
:mod:`feederplan.geometry.segments`; SVG's endpoint arcs are converted to
centre form here (:func:`_svg_arc`), exactly.

Coordinates are kept as written: SVG's y axis points down, so an outline
that looks anticlockwise in an SVG viewer is clockwise here (SVG *files* are
flipped to look as drawn, by :mod:`feederplan.readwrite.svg`).

References
----------
.. [1] W3C, "Scalable Vector Graphics (SVG) 1.1 (Second Edition)", 2011,
   section 8.3 (path data) and appendix F.6 (elliptical arc implementation
   notes).

Examples
--------
>>> from feederplan.geometry.sampling import sample_segments
>>> outline = sample_segments(parse_svg_path("M0 0 H2 V1 H0 Z", "part.svg"))
>>> outline.points.tolist()
[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]
"""

from __future__ import annotations

import math

from ..errors import ConfigError
from ..geometry.sampling import CLOSE_TOL, outline_extent
from ..geometry.segments import (
    TWO_PI,
    Arc,
    CubicBezier,
    EllipticalArc,
    Line,
    QuadraticBezier,
    Segment,
    describe_value,
)

__all__ = ["parse_svg_path", "svg_subpaths"]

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
    this object turns them into exact :class:`~feederplan.geometry.segments.Line`,
    :class:`~feederplan.geometry.segments.Arc`,
    :class:`~feederplan.geometry.segments.EllipticalArc` and Bezier segments,
    one list per subpath.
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
        delta -= TWO_PI
    elif sweep and delta < 0.0:
        delta += TWO_PI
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
        raise ConfigError(f"{where}: expected an SVG path string, got {describe_value(d)}")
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
    read by :mod:`feederplan.readwrite.svg`, are flipped to look as drawn.)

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
        The segments in order. A Z adds a closing :class:`~feederplan.geometry.segments.Line` when the
        current point differs from the start. Zero-length lines and curves
        are dropped; arcs with equal radii become :class:`~feederplan.geometry.segments.Arc`, others
        :class:`~feederplan.geometry.segments.EllipticalArc`; arcs with a zero radius become lines.

    Raises
    ------
    ConfigError
        On an empty path, malformed data (with the position), a command
        before M, a second subpath, anything after the closing Z, or a path
        that does not close.

    See Also
    --------
    feederplan.readwrite.segments_yaml.segments_from_yaml,
    feederplan.geometry.sampling.sample_segments, svg_subpaths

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
        if gap > tol * max(1.0, outline_extent(segments)):
            raise ConfigError(
                f"{where}: expected a closed SVG path (ending with Z), got a path that ends at "
                f"({current[0]:.6g}, {current[1]:.6g}) away from its start "
                f"({start[0]:.6g}, {start[1]:.6g})"
            )
    return segments
