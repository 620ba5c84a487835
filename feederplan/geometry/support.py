"""Support points: where a straight fence touches an outline segment, exactly.

:func:`support_point` gives the point of a segment
(:mod:`feederplan.geometry.segments`) farthest in a direction: the contact of
a straight fence with that outward normal, in closed form for lines and arcs,
from the roots of the derivative for Bezier curves. The mechanics uses it to
put a curved outline's contacts on the exact curve instead of on its sampled
chords.

Examples
--------
>>> from feederplan.geometry.segments import Line
>>> support_point(Line((0, 0), (2, 1)), [1.0, 1.0]).tolist()
[2.0, 1.0]
"""

from __future__ import annotations

import math

import numpy as np

from .segments import Arc, CubicBezier, EllipticalArc, Line, QuadraticBezier

__all__ = ["support_point"]

# ---------------------------------------------------------------------------
# Support points (exact contacts with a straight fence)
# ---------------------------------------------------------------------------


def _in_sweep(angle: float, start: float, end: float) -> bool:
    """Whether ``angle`` lies on the sweep from ``start`` to ``end`` (either sense)."""
    lo, hi = (start, end) if end >= start else (end, start)
    k = math.ceil((lo - angle) / (2 * math.pi))
    return angle + 2 * math.pi * k <= hi


def _arc_or_line_support(segment, arc: bool, ux: float, uy: float) -> np.ndarray:
    """:func:`support_point` of an Arc or a Line: its ends, and an arc's point of normal u if it is on the sweep."""
    if arc:
        cx, cy = segment.center
        r = segment.radius
        if _in_sweep(math.atan2(uy, ux), segment.start, segment.end):
            h = math.hypot(ux, uy)
            return np.array([cx + r * ux / h, cy + r * uy / h])
        sx, sy = cx + r * math.cos(segment.start), cy + r * math.sin(segment.start)
        ex, ey = cx + r * math.cos(segment.end), cy + r * math.sin(segment.end)
    else:
        (sx, sy), (ex, ey) = segment.start, segment.end
    return np.array([sx, sy] if sx * ux + sy * uy >= ex * ux + ey * uy else [ex, ey])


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
    kind = type(segment)
    if kind is Arc or kind is Line:     # the common cases, in plain floats
        return _arc_or_line_support(segment, kind is Arc, float(u[0]), float(u[1]))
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
