"""Affine images and reversal of outline segments.

:func:`transform_segments` maps segments (:mod:`feederplan.geometry.segments`)
through ``p -> matrix @ p + offset``, exactly: lines and Bezier curves
through their points, circular and elliptical arcs to the arc of the image
ellipse (a circle stays a circle under similarities). :func:`reverse_segment`
traverses a segment from its end to its start. The CAD readers use them to
bring a drawing's entities into the part's frame and units and to chain
pieces drawn in either direction.

Examples
--------
>>> quarter = Arc((0, 0), 1.0, 0.0, math.pi / 2)
>>> (image,) = transform_segments([quarter], [[2, 0], [0, 2]], (1, 0))
>>> image.center, image.radius
((1.0, 0.0), 2.0)
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import GeometryError
from ..tolerances import FLAT_TOL
from .segments import Arc, CubicBezier, EllipticalArc, Line, QuadraticBezier

__all__ = ["transform_segments", "reverse_segment", "movable", "with_ends"]



# ---------------------------------------------------------------------------
# Segment geometry: affine images and reversal
# ---------------------------------------------------------------------------


def _map(matrix, offset, p):
    q = matrix @ np.asarray(p, dtype=float) + offset
    return (float(q[0]), float(q[1]))


def _similarity(matrix):
    """``(scale, reflected)`` when the 2x2 matrix is a rotation-and-scale (or its mirror), else None."""
    gram = matrix.T @ matrix
    s2 = 0.5 * (gram[0, 0] + gram[1, 1])
    if s2 <= 0 or np.max(np.abs(gram - s2 * np.eye(2))) > FLAT_TOL * s2:
        return None
    return math.sqrt(s2), bool(np.linalg.det(matrix) < 0)


def _ellipse_image(matrix, offset, center, rx, ry, rotation, start, end):
    """The image of an elliptical arc under an affine map, as an Arc or EllipticalArc."""
    c = _map(matrix, offset, center)
    rot = np.array([[math.cos(rotation), -math.sin(rotation)], [math.sin(rotation), math.cos(rotation)]])
    k = matrix @ rot @ np.diag([rx, ry])
    sim = _similarity(k)
    if sim is not None:  # a circle: c + s * R(theta) Q (cos a, sin a)
        s, reflected = sim
        theta = math.atan2(k[1, 0], k[0, 0])
        if reflected:
            return Arc(c, s, theta - start, theta - end)
        return Arc(c, s, theta + start, theta + end)
    u, sigma, vt = np.linalg.svd(k)
    if np.linalg.det(u) < 0:  # keep U a rotation: K = (U D) S (D V^T), D = diag(1, -1)
        u[:, 1] *= -1.0
        vt[1, :] *= -1.0
    phi = math.atan2(vt[1, 0], vt[0, 0])
    rot2 = math.atan2(u[1, 0], u[0, 0])
    if np.linalg.det(vt) < 0:  # (cos a', sin a') = Q (cos a, sin a), Q a reflection: a' = phi - a
        return EllipticalArc(c, float(sigma[0]), float(sigma[1]), rot2, phi - start, phi - end)
    return EllipticalArc(c, float(sigma[0]), float(sigma[1]), rot2, start + phi, end + phi)


def transform_segments(segments, matrix, offset=(0.0, 0.0)) -> list:
    """Apply the affine map ``p -> matrix @ p + offset`` to outline segments.

    Lines and Bezier curves map through their points; circular and
    elliptical arcs map to the arc of the image ellipse (a circle stays an
    :class:`~feederplan.geometry.segments.Arc` under rotations, uniform scaling
    and reflections, exactly).

    Parameters
    ----------
    segments : sequence of Segment
    matrix : array_like, shape (2, 2)
        Invertible.
    offset : array_like, shape (2,)

    Returns
    -------
    list of Segment

    Examples
    --------
    >>> flip = transform_segments([Arc((1, 0), 1.0, 0.0, math.pi / 2)], [[1, 0], [0, -1]])
    >>> flip[0].center, round(flip[0].end, 12)
    ((1.0, 0.0), -1.570796326795)
    """
    m = np.asarray(matrix, dtype=float)
    b = np.asarray(offset, dtype=float)
    if m.shape != (2, 2) or abs(np.linalg.det(m)) <= 1e-300:
        raise GeometryError(f"transform_segments: expected an invertible 2 x 2 matrix, got {m.tolist()}")
    out = []
    for s in segments:
        if isinstance(s, Line):
            out.append(Line(_map(m, b, s.start), _map(m, b, s.end)))
        elif isinstance(s, (QuadraticBezier, CubicBezier)):
            out.append(type(s)(*[_map(m, b, p) for p in s._control]))
        elif isinstance(s, Arc):
            out.append(_ellipse_image(m, b, s.center, s.radius, s.radius, 0.0, s.start, s.end))
        elif isinstance(s, EllipticalArc):
            out.append(_ellipse_image(m, b, s.center, s.rx, s.ry, s.rotation, s.start, s.end))
        else:
            raise GeometryError(f"transform_segments: expected outline segments, got {type(s).__name__}")
    return out


def reverse_segment(s):
    """The same curve traversed from its end to its start.

    Examples
    --------
    >>> reverse_segment(Line((0, 0), (1, 2)))
    Line(start=(1.0, 2.0), end=(0.0, 0.0))
    """
    if isinstance(s, Line):
        return Line(s.end, s.start)
    if isinstance(s, Arc):
        return Arc(s.center, s.radius, s.end, s.start)
    if isinstance(s, EllipticalArc):
        return EllipticalArc(s.center, s.rx, s.ry, s.rotation, s.end, s.start)
    return type(s)(*[tuple(p) for p in s._control[::-1]])


def with_ends(s, start=None, end=None):
    """A Line or Bezier with its first and/or last point moved (to close a tiny gap)."""
    if isinstance(s, Line):
        return Line(start if start is not None else s.start, end if end is not None else s.end)
    ctrl = [tuple(p) for p in s._control]
    if start is not None:
        ctrl[0] = start
    if end is not None:
        ctrl[-1] = end
    return type(s)(*ctrl)


def movable(s) -> bool:
    """True for a segment whose ends :func:`with_ends` can move (a line or a Bezier)."""
    return isinstance(s, (Line, QuadraticBezier, CubicBezier))
