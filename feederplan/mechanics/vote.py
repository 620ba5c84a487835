"""The vote transition curve psi(phi) of a part's convex hull.

At orientation phi the hull touches the fence at its lowest point p; psi is
the direction of c - p, anticlockwise from the fence. Mason's voting rule
reduces to comparing psi with the effective force direction tau (see
:mod:`feederplan.geometry.part` for the frames): the part turns anticlockwise where
psi > tau and clockwise where psi < tau.

The curve is stored as knots joined by straight pieces, with a jump allowed
at every knot. For a polygon hull this is exact: each knot is a hull edge
lying flat (psi jumps down from the edge's right end to its left end) and
between knots a vertex pivots, psi = const + phi (slope 1). For a curved
outline the knots are the chords of the densely sampled curve, each taken at
its midpoint (no jump), and the pieces between them interpolate the smooth
curve; true corners still pivot with slope 1.

References
----------
.. [1] M. T. Mason, "Mechanics and planning of manipulator pushing
   operations", IJRR 5(3), 1986.
.. [2] R. C. Brost, "Automatic grasp planning in the presence of
   uncertainty", IJRR 7(1), 1988.
.. [3] The seed paper: "Qualitative transitions in object reorienting
   behaviour, Part 1: the effects of varying friction", sections 2-3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from ..geometry.part import Part

__all__ = ["VoteCurve", "vote_curve", "TWO_PI", "wrap"]

TWO_PI = 2.0 * np.pi


def wrap(x, period: float = TWO_PI):
    """Reduce angles to [0, period), snapping values a hair below the period to 0.

    Examples
    --------
    >>> float(wrap(-1e-18)), float(wrap(7.0, 2.0))
    (0.0, 1.0)
    """
    if isinstance(x, (float, int, np.floating)):       # one angle: Python's % is numpy's mod, bit for bit
        y = float(x) % period
        return np.float64(0.0 if y >= period * (1.0 - 1e-13) else y)
    y = np.mod(np.asarray(x, dtype=float), period)
    if y.ndim == 0:
        return np.where(y >= period * (1.0 - 1e-13), 0.0, y)
    y[y >= period * (1.0 - 1e-13)] = 0.0
    return y


@dataclass(frozen=True, eq=False)
class VoteCurve:
    """psi(phi) as knots with left and right limits, linear in between.

    Attributes
    ----------
    phi : ndarray, shape (k,)
        Knot orientations in [0, 2*pi), ascending (radians).
    psi_minus, psi_plus : ndarray, shape (k,)
        psi just below and just above each knot (radians, in (0, pi)).
    side : ndarray of int, shape (k,)
        The hull side lying flat at each knot.
    flat : ndarray of bool, shape (k,)
        True where the knot is a real flat edge (a jump), False for a chord
        of a curve.
    contact_minus, contact_plus : ndarray, shape (k, 2)
        Contact point (body frame) just below / above each knot.
    exact : bool
        True when the hull is a polygon: then the curve is exact.
    """

    phi: np.ndarray
    psi_minus: np.ndarray
    psi_plus: np.ndarray
    side: np.ndarray
    flat: np.ndarray
    contact_minus: np.ndarray
    contact_plus: np.ndarray
    exact: bool
    segment: np.ndarray = None
    segments: tuple = ()
    com: np.ndarray = None

    def refinable(self, k: int) -> tuple:
        """Indices of the exact curves on the piece from knot k to k+1 (empty if none)."""
        if self.segment is None or not self.segments:
            return ()
        k2 = (k + 1) % len(self.phi)
        return tuple(sorted({int(s) for s in (self.segment[k], self.segment[k2]) if s >= 0}))

    def exact_contact(self, phi: float, segs: tuple, near=None) -> tuple:
        """(psi, contact) at ``phi`` from the exact curves ``segs`` (indices).

        The contact is the point of those curves lowest on the fence, i.e.
        farthest along the body-frame direction u = (-sin phi, -cos phi).
        """
        from ..geometry.support import support_point

        u = np.array([-math.sin(phi), -math.cos(phi)])
        pts = [support_point(self.segments[i], u, near) for i in segs]
        p = pts[0] if len(pts) == 1 else max(pts, key=lambda q: float(q @ u))
        psi = (math.atan2(self.com[1] - p[1], self.com[0] - p[0]) + phi) % TWO_PI
        return psi, p

    @cached_property
    def lengths(self) -> np.ndarray:
        """Length of the piece from knot i to knot i+1 (wrapping), radians (read-only, computed once)."""
        out = np.diff(np.append(self.phi, self.phi[0] + TWO_PI))
        out.flags.writeable = False
        return out

    @property
    def slopes(self) -> np.ndarray:
        """d psi / d phi on each piece."""
        return (np.roll(self.psi_minus, -1) - self.psi_plus) / self.lengths

    def __call__(self, phi) -> np.ndarray:
        """Evaluate psi at orientations ``phi`` (radians, any real values).

        Right-continuous at the knots.

        Examples
        --------
        >>> from feederplan.geometry.part import make_part
        >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
        >>> round(float(np.degrees(vc(0.0))), 2)   # long edge flat, left corner
        26.57
        """
        x = wrap(phi)
        i = np.searchsorted(self.phi, x, side="right") - 1  # -1 wraps to last
        start = self.phi[i]
        dx = np.where(i < 0, x + TWO_PI - self.phi[-1], x - start)
        return self.psi_plus[i] + dx * self.slopes[i]

    def extrema(self, *, tol: float = 1e-9) -> np.ndarray:
        """Local extrema of psi around the circle (radians).

        The curve is walked as the closed polyline of limits
        psi_plus[0], psi_minus[1], psi_plus[1], ...; plateaus are merged and
        wiggles smaller than ``tol`` dropped.
        """
        seq = np.column_stack([self.psi_minus, self.psi_plus]).ravel()
        return _cyclic_extrema(seq, tol)

    def pieces(self):
        """Yield (phi0, length, psi0, psi1, knot) for each linear piece."""
        L = self.lengths
        end = np.roll(self.psi_minus, -1)
        for k in range(len(self.phi)):
            yield self.phi[k], L[k], self.psi_plus[k], end[k], k


def _cyclic_extrema(seq: np.ndarray, tol: float) -> np.ndarray:
    """Values of the strict local extrema of a cyclic sequence."""
    vals = [float(v) for v in seq]
    # merge plateaus
    merged = []
    for v in vals:
        if not merged or abs(v - merged[-1]) > tol:
            merged.append(v)
    if len(merged) > 1 and abs(merged[0] - merged[-1]) <= tol:
        merged.pop()
    if len(merged) < 2:
        return np.array([])
    # keep turning points of the cyclic sequence
    changed = True
    ext = merged
    while changed and len(ext) > 2:
        changed = False
        n = len(ext)
        out = []
        for i in range(n):
            a, b, c = ext[i - 1], ext[i], ext[(i + 1) % n]
            if (b - a) * (c - b) < 0:
                out.append(b)
        # drop pairs of neighbouring extrema closer than tol (noise)
        if len(out) > 2:
            n2 = len(out)
            keep = np.ones(n2, bool)
            for i in range(n2):
                if keep[i] and keep[(i + 1) % n2] and abs(out[i] - out[(i + 1) % n2]) <= tol:
                    keep[i] = keep[(i + 1) % n2] = False
                    changed = True
            out = [v for v, k in zip(out, keep) if k]
        ext = out
    return np.array(ext)


def _corner_knots(part: Part, a, b, e, seg, tol: float = 1e-9):
    """Knots where a real corner's pivot ends and a curve takes over.

    At a corner v where a sampled curve starts or ends, the contact is v
    itself until the curve's own tangent at v lies flat, at phi_t = -arg(t);
    psi = arg(c - v) + phi_t there. Returns (phi, psi, v, segment, side) tuples.
    """
    out = []
    h = len(a)
    c = part.com
    size = part.size
    for i in np.nonzero((seg >= 0) & part.hull_curved)[0]:
        s = part.segments[seg[i]]
        for v, nb in ((a[i], (i - 1) % h), (b[i], (i + 1) % h)):
            if part.hull_curved[nb] and seg[nb] == seg[i]:
                continue     # inside the curve, not at its end
            t = None
            for tt, q in ((0.0, s.start_point), (1.0, s.end_point)):
                if np.hypot(*(q - v)) <= tol * max(1.0, size):
                    t = tt
            if t is None:
                continue
            d = s.derivative(np.array([t]))[0]
            chord = b[i] - a[i]
            if d @ chord < 0:
                d = -d
            phi_t = -np.arctan2(d[1], d[0])
            # only where the curve's tangent differs from the neighbouring side
            if abs(np.mod(phi_t - (-e[nb]) + np.pi, TWO_PI) - np.pi) <= 1e-9:
                continue
            if abs(np.mod(phi_t - (-e[i]) + np.pi, TWO_PI) - np.pi) <= 1e-12:
                continue
            psi = np.mod(np.arctan2(c[1] - v[1], c[0] - v[0]) + phi_t, TWO_PI)
            out.append((phi_t, psi, np.array(v, float), int(seg[i]), int(i)))
    return out


@lru_cache(maxsize=256)
def vote_curve(part: Part) -> VoteCurve:
    """Compute the vote transition curve of ``part``'s hull (cached per part).

    Parameters
    ----------
    part : Part
        The part; its hull and true centre of mass are used.

    Returns
    -------
    VoteCurve

    Notes
    -----
    Hull side i runs from a = hull[i] to b = hull[i+1] (anticlockwise), with
    direction angle e_i. It lies flat at phi_i = -e_i; then a is its left
    end and b its right end, psi jumps from psi_b = arg(c - b) - e_i down to
    psi_a = arg(c - a) - e_i as phi increases through phi_i.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> np.round(np.degrees(vc.phi), 2).tolist()
    [0.0, 90.0, 180.0, 270.0]
    >>> np.round(np.degrees(vc.psi_plus), 2).tolist()
    [26.57, 63.43, 26.57, 63.43]
    """
    a = part.hull
    b = np.roll(a, -1, axis=0)
    c = part.com
    d = b - a
    e = np.arctan2(d[:, 1], d[:, 0])
    phi = wrap(-e)
    ang_a = np.arctan2(c[1] - a[:, 1], c[0] - a[:, 0])
    ang_b = np.arctan2(c[1] - b[:, 1], c[0] - b[:, 0])
    psi_a = np.mod(ang_a - e, TWO_PI)
    psi_b = np.mod(ang_b - e, TWO_PI)
    curved = part.hull_curved
    mid = 0.5 * (a + b)
    seg = part.hull_segment if len(part.hull_segment) == len(a) else np.full(len(a), -1)
    if part.segments:
        # chords of known curves: the exact tangent point for the chord's direction
        from ..geometry.support import support_point
        for i in np.nonzero(curved & (seg >= 0))[0]:
            normal = np.array([np.sin(e[i]), -np.cos(e[i])])
            mid[i] = support_point(part.segments[seg[i]], normal, mid[i])
    ang_m = np.arctan2(c[1] - mid[:, 1], c[0] - mid[:, 0])
    psi_m = np.mod(ang_m - e, TWO_PI)
    psi_minus = np.where(curved, psi_m, psi_b)
    psi_plus = np.where(curved, psi_m, psi_a)
    cm = np.where(curved[:, None], mid, b)
    cp = np.where(curved[:, None], mid, a)
    flat = ~curved
    seg_k = np.where(curved, seg, -1)
    extra = _corner_knots(part, a, b, e, seg) if part.segments else []
    if extra:
        ex = np.array(extra, dtype=object)
        phi = np.concatenate([phi, wrap(ex[:, 0].astype(float))])
        psi_minus = np.concatenate([psi_minus, ex[:, 1].astype(float)])
        psi_plus = np.concatenate([psi_plus, ex[:, 1].astype(float)])
        pts = np.array([x for x in ex[:, 2]], dtype=float)
        cm = np.concatenate([cm, pts])
        cp = np.concatenate([cp, pts])
        flat = np.concatenate([flat, np.zeros(len(extra), bool)])
        seg_k = np.concatenate([seg_k, ex[:, 3].astype(int)])
        sides = np.concatenate([np.arange(len(a)), ex[:, 4].astype(int)])
    else:
        sides = np.arange(len(a))
    order = np.argsort(phi, kind="stable")
    return VoteCurve(phi=phi[order], psi_minus=psi_minus[order], psi_plus=psi_plus[order],
                     side=sides[order], flat=flat[order], contact_minus=cm[order],
                     contact_plus=cp[order], exact=not part.curved,
                     segment=seg_k[order], segments=part.segments,
                     com=np.asarray(c, float))
