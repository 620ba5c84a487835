"""The diameter function of a part between parallel jaws, and its extrema.

Frames are those of :mod:`feederplan.geometry.part`: phi is the anticlockwise
rotation of the part file's outline into the jaw frame. The two jaws are
parallel to the x axis (like the fence) and close along y. At orientation
phi the jaws touch the part's convex hull at its lowest and highest points;
the distance between them is the **diameter function** (width)

    d(phi) = max y - min y of the rotated hull,

with period pi: turning the part by half a turn swaps the jaws. For a
polygon d is piecewise sinusoidal: between two orientations at which a hull
edge lies flush with a jaw, the jaws touch one fixed antipodal pair of
vertices (v_top, v_bot) and d(phi) = (v_top - v_bot) . (sin phi, cos phi).
Each piece is concave, and at a flush edge d has a kink whose slope jumps
up. So the local maxima lie inside pieces, where the pair's vector is
perpendicular to the jaws, and the local minima lie at flush edges.

The squeezes and push-grasps built on it are in :mod:`feederplan.mechanics.squeeze`.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
   Algorithmica 10, 1993.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.part import Part
from ..tolerances import KNOT_TOL, REFINE_TOL, SUPPORT_TOL
from .vote import TWO_PI, wrap

__all__ = ["DiameterFunction", "diameter_function", "KNOT_TOL"]

#: many chord sagittas are sampling wiggles, not funnels.
WIGGLE_FACTOR = 4.0



# --------------------------------------------------------------------------
# the diameter function


def diameter_function(part: Part, phi) -> np.ndarray:
    """The distance between the jaws, d(phi), at orientations ``phi``.

    Parameters
    ----------
    part : Part
    phi : array_like
        Orientations (radians, any real values).

    Returns
    -------
    ndarray
        Same shape as ``phi``, in the part's length units. For a curved
        outline the sampled hull is used (short chords, within a chord's
        sagitta of the true width).

    Examples
    --------
    The 2 x 1 rectangle is 1 wide across its long edges, 2 across its short
    edges and sqrt(5) across its diagonal (at phi = atan 2 = 63.43 deg):

    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> diameter_function(rect, np.array([0.0, np.arctan(2.0), np.pi / 2, np.pi])).round(6).tolist()
    [1.0, 2.236068, 2.0, 1.0]
    """
    x = np.asarray(phi, dtype=float)
    rel = part.hull - part.hull.mean(axis=0)
    y = np.multiply.outer(np.sin(x), rel[:, 0]) + np.multiply.outer(np.cos(x), rel[:, 1])
    return y.max(axis=-1) - y.min(axis=-1)




# --------------------------------------------------------------------------
# result types


@dataclass(frozen=True, eq=False)
class DiameterFunction:
    """The diameter function sampled for a picture, with its extrema.

    Attributes
    ----------
    phi : ndarray, shape (k,)
        Orientations (radians, ascending in [0, 2*pi)); the grid contains
        every flush-edge orientation and every extremum.
    d : ndarray, shape (k,)
        d(phi) in ``units``.
    minima : ndarray
        Local minima (stable squeeze orientations), radians in [0, 2*pi).
    maxima : ndarray
        Local maxima (squeeze breakpoints), radians in [0, 2*pi).
    units : str
        Length unit of ``d``.
    name : str
        The part's name.
    """

    phi: np.ndarray
    d: np.ndarray
    minima: np.ndarray
    maxima: np.ndarray
    units: str
    name: str = "part"

    def at(self, phi) -> np.ndarray:
        """d at ``phi`` (radians), interpolated on the grid."""
        x = np.append(self.phi, TWO_PI)
        return np.interp(wrap(phi), x, np.append(self.d, self.d[0]))


# --------------------------------------------------------------------------
# the extrema of d


def _flush_knots(hull: np.ndarray):
    """Orientations in [0, pi) at which a hull edge is flush with a jaw (merged)."""
    d = np.roll(hull, -1, axis=0) - hull
    e = np.arctan2(d[:, 1], d[:, 0])
    k = np.sort(wrap(-e, np.pi))
    keep = np.r_[True, np.diff(k) > KNOT_TOL]
    k = k[keep]
    if len(k) > 1 and k[0] + np.pi - k[-1] <= KNOT_TOL:
        k = k[:-1]
    return k, wrap(-e)


class _Lowest:
    """Index of the lowest hull vertex at any orientation (searchsorted on the
    orientations at which each edge lies flat on the bottom jaw)."""

    def __init__(self, flat_bottom: np.ndarray):
        self.order = np.argsort(flat_bottom, kind="stable")
        self.f = flat_bottom[self.order]

    def __call__(self, phi) -> np.ndarray:
        # just above the orientation at which side i lies flat, its start
        # vertex hull[i] is lowest, until the next side (i - 1) lies flat
        k = np.searchsorted(self.f, wrap(phi), side="right") - 1
        return self.order[k]


def _pieces(hull: np.ndarray):
    """The pieces of d over [0, pi): knots, and per piece the vertex pair."""
    knots, flat_bottom = _flush_knots(hull)
    lowest = _Lowest(flat_bottom)
    start = knots
    end = np.append(knots[1:], knots[0] + np.pi)
    mid = 0.5 * (start + end)
    bot = lowest(mid)
    top = lowest(mid + np.pi)
    return start, end, bot, top


def _before(pieces, knot: int):
    """(bottom, top) vertex just below knot ``knot``: the last piece's pair,
    swapped for knot 0 (the piece ends at pi, where the jaws have swapped)."""
    bot, top = pieces[2], pieces[3]
    if knot == 0:
        return int(top[-1]), int(bot[-1])
    return int(bot[knot - 1]), int(top[knot - 1])


def _slope(w: np.ndarray, x: np.ndarray) -> np.ndarray:
    """d'(x) / |w| of the piece w . (sin x, cos x)."""
    n = np.hypot(w[:, 0], w[:, 1])
    return (w[:, 0] * np.cos(x) - w[:, 1] * np.sin(x)) / n


def _polygon_extrema(hull: np.ndarray, tie_tol: float, ties: str):
    """Extrema of d over [0, pi) of the polygon ``hull``, in cyclic order.

    Returns (x, is_min, knot, pieces): a minimum lies on flush-edge knot
    ``knot``, a maximum inside a piece (knot -1). Along the cycle, the
    minimum at knot j comes before the maximum of piece j.
    """
    start, end, bot, top = _pieces(hull)
    w = hull[top] - hull[bot]
    s0 = _slope(w, start)
    s1 = _slope(w, end)
    if ties == "stall":
        up0 = s0 >= -tie_tol        # a zero slope at a piece's start: increasing (the part stalls)
        up1 = s1 > tie_tol          # ... at its end: decreasing
    else:                           # Goldberg: d monotone through a tie
        up0 = s0 > tie_tol
        up1 = s1 >= -tie_tol
        up1 = np.where(~up0, False, up1)   # (-, +) only on a piece shorter than 2 tie_tol
    has_max = up0 & ~up1
    # the stationary point of w . (sin x, cos x): x + atan2(w_y, w_x) = pi/2
    xs = 0.5 * np.pi - np.arctan2(w[:, 1], w[:, 0])
    off = np.mod(xs - start + np.pi, TWO_PI) - np.pi
    xmax = start + np.clip(off, 0.0, end - start)
    # a minimum at knot j: piece j-1 ends decreasing, piece j starts increasing
    has_min = ~np.roll(up1, 1) & up0
    m = len(start)
    x = np.column_stack([start, xmax]).ravel()
    is_min = np.tile([True, False], m)
    knot = np.column_stack([np.arange(m), np.full(m, -1)]).ravel()
    keep = np.column_stack([has_min, has_max]).ravel()
    return x[keep], is_min[keep], knot[keep], (start, end, bot, top)


def _sagitta(part: Part) -> float:
    """A bound on how far the sampled hull lies inside the true outline."""
    if not part.curved:
        return 0.0
    h = part.hull
    d = np.roll(h, -1, axis=0) - h
    L = np.hypot(d[:, 0], d[:, 1])
    e = np.arctan2(d[:, 1], d[:, 0])
    turn = np.mod(np.diff(np.append(e, e[0])) + np.pi, TWO_PI) - np.pi   # at the end vertex of each side
    turn_in = np.roll(turn, 1)
    t = np.maximum(np.abs(turn), np.abs(turn_in))
    return float(np.max(np.where(part.hull_curved, L * t, 0.0)))


def _drop_wiggles(vals: np.ndarray, is_min: np.ndarray, tol: float) -> np.ndarray:
    """Indices of the extrema that survive a hysteresis of ``tol``.

    ``vals`` are the values of a cyclic, alternating sequence of extrema
    (``is_min`` their kinds). Walking round from the global maximum, an
    extremum of the other kind is accepted only once it lies ``tol`` away
    from the last accepted one; until then a more extreme one of the same
    kind replaces the last accepted. O(k); the result alternates.
    """
    n = len(vals)
    if n < 2 or tol <= 0.0:
        return np.arange(n)
    g = int(np.argmax(np.where(is_min, -np.inf, vals)))
    out = [g]
    for r in range(1, n):
        i = (g + r) % n
        last = out[-1]
        if is_min[i] == is_min[last]:
            if len(out) > 1 and (vals[i] < vals[last] if is_min[i] else vals[i] > vals[last]):
                out[-1] = i
        elif abs(vals[i] - vals[last]) >= tol:
            out.append(i)
    if not is_min[out[-1]]:
        out.pop()                  # a maximum with no deep minimum before the global maximum
    if len(out) < 2:
        return np.array([], dtype=int)
    return np.sort(np.array(out))


def _exact_support(part: Part, u: np.ndarray) -> np.ndarray:
    """The outline's point farthest along ``u`` (body frame), on the exact curves."""
    from ..geometry.support import support_point

    h = part.hull
    j = int(np.argmax(h @ u))
    n = len(h)
    curve = []
    for side in ((j - 2) % n, (j - 1) % n, j, (j + 1) % n):
        s = int(part.hull_segment[side]) if len(part.hull_segment) == n else -1
        if s >= 0 and part.hull_curved[side]:
            curve.append(np.asarray(support_point(part.segments[s], u, h[j]), dtype=float))
    if not curve:
        return np.asarray(h[j], dtype=float)
    best = max(curve, key=lambda q: float(q @ u))
    # the sampled vertex lies on the curve: it wins only as a real corner, not by rounding
    if h[j] @ u > best @ u + SUPPORT_TOL * part.size:
        return np.asarray(h[j], dtype=float)
    return best


def _exact_slope(part: Part, x: float) -> float:
    """d'(x) from the exact support points (envelope theorem)."""
    u = np.array([np.sin(x), np.cos(x)])
    w = _exact_support(part, u) - _exact_support(part, -u)
    return float(w[0] * np.cos(x) - w[1] * np.sin(x))


def _refine(part: Part, xs: np.ndarray, is_min: np.ndarray) -> np.ndarray:
    """Move extrema that involve curves onto the stationary points of the exact d."""
    if not part.segments or len(xs) < 2:
        return xs
    from .roots import brent

    out = xs.copy()
    n = len(xs)
    order = np.argsort(xs)
    xs_s = xs[order]
    for r in range(n):
        i = order[r]
        lo_gap = xs_s[r] - (xs_s[r - 1] - (np.pi if r == 0 else 0.0))
        hi_gap = (xs_s[(r + 1) % n] + (np.pi if r == n - 1 else 0.0)) - xs_s[r]
        h = 0.5 * min(lo_gap, hi_gap, 0.5 * np.pi)
        a, b = xs[i] - h, xs[i] + h
        ga, gb = _exact_slope(part, a), _exact_slope(part, b)
        want = (ga < 0 < gb) if is_min[i] else (ga > 0 > gb)
        if want:
            out[i] = brent(lambda t: _exact_slope(part, t), a, b, xtol=REFINE_TOL, fa=ga, fb=gb)
    return wrap(out, np.pi)
