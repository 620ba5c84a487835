"""Sampling outline segments into a polygon: closure checks and :class:`SampledOutline`.

:func:`check_closed` checks that segments (:mod:`feederplan.geometry.segments`)
form one closed chain, and :func:`sample_segments` samples them into a
:class:`SampledOutline`: a polygon whose vertices lie exactly on the outline,
which keeps every corner of the outline as a vertex and remembers which of
its sides are chords of curves.

References
----------
.. [1] "Qualitative Transitions in Object Reorienting Behaviour, Part 1: The
   Effects of Varying Friction" (the seed paper), section 2: the
   push-stability diagram of a curved outline is built by traversing the
   outline densely, keeping vertices exact (docs/mechanics.md, the vote
   transition curve of a curved outline).

Examples
--------
>>> from feederplan.geometry.segments import Line
>>> corners = [(0, 0), (2, 0), (2, 1), (0, 1)]
>>> outline = sample_segments([Line(a, b) for a, b in zip(corners, corners[1:] + corners[:1])])
>>> outline.points.tolist()
[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, GeometryError
from ..tolerances import CLOSE_TOL, DUPLICATE_TOL
from .segments import _SEGMENT_NAMES, Segment, describe_value, finite_number

__all__ = [
    "CLOSE_TOL",
    "MAX_TURN",
    "DUPLICATE_TOL",
    "SampledOutline",
    "check_closed",
    "outline_extent",
    "sample_segments",
]


#: Largest turn of the tangent between two consecutive samples of a curve
#: (radians; 0.25 degrees).
MAX_TURN = float(np.radians(0.25))


# Parameters at which segments are evaluated to estimate an outline's extent.
_EXTENT_T = np.linspace(0.0, 1.0, 9)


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
# Closure and sampling
# ---------------------------------------------------------------------------


def outline_extent(segments) -> float:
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
    feederplan.readwrite.segments_yaml.segments_from_yaml, sample_segments

    Examples
    --------
    >>> from feederplan.geometry.segments import Line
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
                f"{where}[{i}]: expected a segment ({_SEGMENT_NAMES}), got {describe_value(segment)}"
            )
    starts = np.array([segment.start_point for segment in segments])
    ends = np.array([segment.end_point for segment in segments])
    limit = tol * max(1.0, outline_extent(segments))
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

    A :class:`~feederplan.geometry.segments.Line` contributes its start point (one straight side). A curved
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
    check_closed, feederplan.readwrite.segments_yaml.segments_from_yaml,
    feederplan.readwrite.svg_path.parse_svg_path

    Examples
    --------
    A unit square from lines samples to its 4 corners:

    >>> from feederplan.geometry.segments import Arc, Line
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
    max_turn = finite_number(max_turn, "max_turn", positive=True)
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
