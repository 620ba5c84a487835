"""Tolerance classes: every real part within a tolerance of the drawing.

A real part is made to a tolerance, and a drawing carries rounding noise.
A :class:`Tolerance` states how far each vertex (or control point) of the
real part may lie from the drawn one (``outline``, a length in the part's
units) and how far its centre of mass may lie from the drawn one (``com``:
porosity, inserts, coatings). The *tolerance class* is every part whose
vertices and centre of mass lie in those discs.

:func:`tolerant_part` turns a drawing and a tolerance into the part the
planner works on (:class:`TolerantPart`):

* hull vertices that the tolerance cannot resolve (closer than ``outline``
  to the chord of their neighbours: a tiny chamfer, a nearly straight
  corner) are merged away, and the tolerance grows by how far they lay from
  the merged hull;
* the part's symmetry is taken *within the tolerance*: when rotating the
  merged hull by 2*pi/k maps its vertices within twice the tolerance of
  vertices, and the centre of mass lies within the tolerance of the
  rotation centre, the hull and centre of mass are made exactly k-fold (the
  average of the rotated copies) and the tolerance grows by how far that
  moved them: no sensorless feeder can tell apart orientations that only
  features smaller than the tolerance distinguish;
* a part whose hull lies within the tolerance of a circle about its centre
  of mass has nothing to orient.

From the part and the grown tolerance, :func:`tolerance_bounds` bounds how
far the real parts' funnels can lie from the drawing's (:class:`ToleranceBounds`):
the direction from a contact to the centre of mass, an edge's direction
and a diagonal's direction each turn by at most the angle a displacement of
that size subtends. The planners use the bounds so that every step's
margin covers the whole class.

With a zero tolerance nothing changes: the part is the drawing and every
bound is 0, so the exact results of the literature keep their meaning.

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> plate = make_part([[0, 0], [20, 0], [20, 10], [0, 10.0001]])     # one corner 1e-4 off
>>> plate.symmetry, tolerant_part(plate, Tolerance(0.02, 0.02)).part.symmetry
(1, 2)
>>> tolerant_part(plate, Tolerance()).part is plate
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Optional

import numpy as np

from ..errors import ConfigError
from .part import Part, make_part

__all__ = ["Tolerance", "TolerantPart", "ToleranceBounds", "DEFAULT_RELATIVE_TOLERANCE", "default_tolerance",
           "tolerant_part", "tolerance_bounds", "check_tolerance", "random_member"]

#: The default tolerance of part files and the CLI, relative to the part's size (for both the
#: outline and the centre of mass). Rounding coordinates to 3 significant decimals of the size moves
#: a vertex by up to 0.71e-3 of it, and float noise (1e-9) and drawing noise are far below: none of
#: them changes an answer. Relative, so that scaling a part changes nothing.
DEFAULT_RELATIVE_TOLERANCE = 1e-3


@dataclass(frozen=True)
class Tolerance:
    """How far a real part may be from its drawing (lengths in the part's units).

    Attributes
    ----------
    outline : float
        Radius of the disc each vertex (or control point of a curve) of the
        real part lies in, about the drawn one.
    com : float
        Radius of the disc the real centre of mass lies in, about the drawn one.

    Examples
    --------
    >>> Tolerance().exact, Tolerance(0.02, 0.05).exact
    (True, False)
    """

    outline: float = 0.0
    com: float = 0.0

    @property
    def exact(self) -> bool:
        """True for the drawing taken as exact (both tolerances zero)."""
        return self.outline == 0.0 and self.com == 0.0

    def to_dict(self) -> dict:
        """The JSON form: ``{"outline": ..., "com": ...}`` (the part's units)."""
        return {"outline": float(self.outline), "com": float(self.com)}


def check_tolerance(value, where: str) -> float:
    """A tolerance given as a number >= 0 (the part's units), else a one-line ConfigError.

    Examples
    --------
    >>> check_tolerance(0.02, "part.yaml: tolerance")
    0.02
    >>> check_tolerance(-1, "--tolerance")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: --tolerance: expected a length >= 0 (the part's units), got -1
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
        raise ConfigError(f"{where}: expected a length >= 0 (the part's units), got {value!r:.40}")
    return float(value)


def default_tolerance(part: Part) -> Tolerance:
    """The default tolerance class of a part: :data:`DEFAULT_RELATIVE_TOLERANCE` of its size, both discs.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> default_tolerance(make_part([[0, 0], [20, 0], [20, 10], [0, 10]]))
    Tolerance(outline=0.02, com=0.02)
    """
    t = DEFAULT_RELATIVE_TOLERANCE * part.size
    return Tolerance(t, t)


@dataclass(frozen=True)
class ToleranceBounds:
    """How far the funnels of the parts of a class lie from the planned part's (radians).

    Attributes
    ----------
    tau : float
        How far psi may move at any flat edge (the contact's turn and the
        edge's tilt, added): the largest of :attr:`knots`' slacks and
        :attr:`direction`. A push behaves as one whose effective direction is
        up to this far off; :meth:`slack` gives what a push of given tau needs.
    orientation : float
        How far an edge may turn: a stable orientation (an edge lying flat)
        moves by at most this.
    width : float
        How far a diagonal may turn: the breakpoints of a squeeze (maxima
        of the jaw opening) move by at most this.
    direction : float
        How far the direction from any contact to the centre of mass may
        turn: every divergent boundary on a vertex's piece of psi moves by
        at most this.
    knots : tuple of (float, float)
        (psi, slack) for both ends of every hull edge lying flat: the value
        psi takes there (where the PSD's topology changes when tau crosses
        it) and how far it may move for the class (that end's turn and the
        edge's own tilt).
    flats : tuple of (float, float, float, float, float)
        (phi, tilt, left, right, turn) of every hull edge: the orientation at
        which it lies flat on a fence, how far a part of the class rests off
        it (the edge's own tilt, :meth:`pad_at`), how far psi at its left and
        at its right end may move there (the end's turn and the tilt), and
        how far the direction from its left end (the contact on the piece of
        psi that starts there) to the centre of mass may turn.
    """

    tau: float = 0.0
    orientation: float = 0.0
    width: float = 0.0
    direction: float = 0.0
    knots: tuple = ()
    flats: tuple = ()

    def pad_at(self, x, period: float) -> np.ndarray:
        """How far (radians) a part of the class rests off each of the rests ``x`` (modulo ``period``):
        the tilt of the edge lying flat there, or :attr:`orientation` for an orientation no edge
        lies flat at.

        Examples
        --------
        >>> b = ToleranceBounds(orientation=0.1, flats=((0.0, 0.02, 0, 0, 0), (np.pi / 2, 0.1, 0, 0, 0)))
        >>> b.pad_at([0.0, np.pi / 2, 1.0], 2 * np.pi).tolist()
        [0.02, 0.1, 0.1]
        """
        x = np.asarray(x, dtype=float)
        if not self.flats:
            return np.full(x.shape, float(self.orientation))
        phi, tilt = (np.asarray(v, dtype=float) for v in list(zip(*self.flats))[:2])
        d = np.abs(np.mod(x[..., None] - phi + 0.5 * period, period) - 0.5 * period)
        near = d <= 1e-7
        return np.where(near.any(axis=-1), np.max(np.where(near, tilt, 0.0), axis=-1), float(self.orientation))

    @property
    def exact(self) -> bool:
        return self.tau == 0.0 and self.orientation == 0.0 and self.width == 0.0

    def slack(self, t0: float, t1: float = None) -> float:
        """How far (radians) a push whose tau runs over [t0, t1] must be widened for the class.

        Every divergent boundary needs :attr:`direction`; a flat edge's psi
        needs its own slack only when tau can reach it, so a push far from
        the short edges' values is not widened by their tilts.

        Examples
        --------
        >>> b = ToleranceBounds(tau=0.3, orientation=0.2, direction=0.01, knots=((1.0, 0.3), (1.5, 0.05)))
        >>> b.slack(1.2), b.slack(1.46), b.slack(0.75, 0.8)
        (0.3, 0.05, 0.3)
        >>> ToleranceBounds().slack(1.0)
        0.0
        """
        t1 = t0 if t1 is None else t1
        if not self.knots:
            return float(self.tau if self.direction == 0.0 else self.direction)
        x, sl = self.__dict__.get("_knots") or self.__dict__.setdefault("_knots", tuple(
            np.asarray(v, dtype=float) for v in zip(*self.knots)))
        reach = (x + sl >= t0) & (x - sl <= t1)
        return float(max(self.direction, float(np.max(sl[reach])) if reach.any() else 0.0))


@dataclass(frozen=True)
class TolerantPart:
    """The part a planner works on for a tolerance class, and what the tolerance did to it.

    Attributes
    ----------
    part : Part
        The drawn part with the merged, symmetrised hull and centre of mass
        (the drawing itself when the tolerance is zero or changed nothing).
    drawn : Part
        The part as drawn.
    tolerance : Tolerance
        The tolerance given.
    outline, com : float
        The tolerance grown by what merging and symmetrising moved: every
        real part's hull vertices lie within ``outline`` of ``part``'s, its
        centre of mass within ``com`` of ``part.com``.
    merged : int
        Hull vertices of the drawing merged away (closer than the tolerance
        to the chord of their neighbours).
    nothing_to_orient : bool
        Every orientation of the part is the same within the tolerance (a
        disc, a washer).
    bounds : ToleranceBounds
    """

    part: Part
    drawn: Part
    tolerance: Tolerance
    outline: float
    com: float
    merged: int
    nothing_to_orient: bool
    bounds: ToleranceBounds

    @property
    def symmetry_gained(self) -> bool:
        """True when the part is more symmetric within the tolerance than as drawn."""
        return self.part.symmetry > self.drawn.symmetry

    def describe(self) -> str:
        """One line: the tolerance class, as the proof line names it.

        Examples
        --------
        >>> from feederplan.geometry.part import make_part
        >>> tp = tolerant_part(make_part([[0, 0], [20, 0], [20, 10], [0, 10]]), Tolerance(0.02, 0.05))
        >>> tp.describe()
        'every part within 0.02 mm of the drawing and every centre of mass within 0.05 mm of (10, 5)'
        """
        u = self.drawn.units
        c = self.drawn.com
        return (f"every part within {_fmt(self.tolerance.outline)} {u} of the drawing and every centre of mass "
                f"within {_fmt(self.tolerance.com)} {u} of ({_fmt(c[0])}, {_fmt(c[1])})")


def _fmt(x: float) -> str:
    return f"{float(x):.6g}".replace("-0", "0") if abs(x) >= 1e-12 else "0"


def _merge_hull(hull: np.ndarray, eps: float) -> tuple:
    """(hull, merged, deviation): hull vertices closer than ``eps`` to the chord of their
    neighbours dropped one at a time, nearest first, and how far the dropped ones lie
    from the merged hull's boundary."""
    keep = list(range(len(hull)))
    while len(keep) > 3:
        pts = hull[keep]
        prev, nxt = np.roll(pts, 1, axis=0), np.roll(pts, -1, axis=0)
        chord = nxt - prev
        length = np.hypot(chord[:, 0], chord[:, 1])
        off = np.abs(chord[:, 0] * (pts[:, 1] - prev[:, 1]) - chord[:, 1] * (pts[:, 0] - prev[:, 0]))
        dev = off / np.maximum(length, 1e-300)
        i = int(np.argmin(dev))
        if dev[i] > eps:
            break
        del keep[i]
    merged = hull[keep]
    dropped = np.delete(hull, keep, axis=0)
    deviation = 0.0
    if len(dropped):
        from shapely.geometry import Point, Polygon

        ring = Polygon(merged).exterior
        deviation = max(ring.distance(Point(p)) for p in dropped)
    return merged, len(hull) - len(merged), float(deviation)


def _symmetry_within(hull: np.ndarray, com: np.ndarray, eps: float, eps_com: float) -> tuple:
    """(k_hull, hull, k, centre of mass): the largest k-fold symmetry of the hull alone within
    ``eps`` (vertex i onto vertex i + n/k about the vertices' mean) and the hull made exactly
    k-fold (the mean of its rotated copies); k is that of hull and centre of mass together (the
    centre of mass within ``eps_com`` of the rotation centre, which it then becomes), else 1."""
    n = len(hull)
    centre = hull.mean(axis=0)
    rel = hull - centre
    best = (1, hull)
    for k in range(2, n + 1):
        if n % k:
            continue
        shift = n // k
        copies = []
        for j in range(k):
            a = -2.0 * np.pi * j / k
            rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
            copies.append(np.roll(rel, -j * shift, axis=0) @ rot.T)
        copies = np.stack(copies)
        mean = copies.mean(axis=0)
        if np.max(np.hypot(*(copies - mean).transpose(2, 0, 1))) <= 2.0 * eps:
            best = (k, mean + centre)
    k_hull, sym = best
    if k_hull > 1 and np.hypot(*(com - centre)) <= eps_com + eps:
        return k_hull, sym, k_hull, centre
    return k_hull, sym, 1, com


def tolerant_part(part: Part, tolerance: Optional[Tolerance]) -> TolerantPart:
    """The part to plan for every part within ``tolerance`` of ``part`` (see the module docstring).

    Curved outlines keep their hull (it samples the exact curves) and their
    symmetry; only "nothing to orient" applies to them, and their plans are
    checked on random parts of the class.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> hexagon = make_part([[round(8 * np.cos(a), 4), round(8 * np.sin(a), 4)] for a in np.arange(6) * np.pi / 3])
    >>> hexagon.symmetry, tolerant_part(hexagon, Tolerance(0.016, 0.016)).part.symmetry
    (2, 6)
    """
    tol = tolerance or Tolerance()
    if tol.exact:
        return TolerantPart(part, part, tol, 0.0, 0.0, 0, False, ToleranceBounds())
    eps, eps_c = float(tol.outline), float(tol.com)
    hull, com = part.hull, part.com
    r = np.hypot(*(hull - com).T)
    # the inradius about the centre of mass: the nearest point of the hull's boundary
    edges = np.roll(hull, -1, axis=0) - hull
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    t = np.clip(np.einsum("ij,ij->i", com - hull, edges) / np.maximum(lengths ** 2, 1e-300), 0.0, 1.0)
    r_in = float(np.min(np.hypot(*(hull + t[:, None] * edges - com).T)))
    # nothing to orient: the hull lies within the class of a circle about the centre of mass and has no
    # flat edge a part of the class could rest on (a polygon always has: its edges stay rests)
    flat = ~np.asarray(part.hull_curved, dtype=bool) if part.curved else np.ones(len(hull), bool)
    rests = bool(np.any(flat & (lengths > 2.0 * (eps + eps_c))))
    nothing = not rests and float(r.max()) - r_in <= 2.0 * (eps + eps_c)
    n_merged, grown, new = 0, eps, part
    if not part.curved:
        # a vertex within twice the tolerance of its neighbours' chord may lie inside it on a part of the
        # class: the hull planned on is the one without it (it stays a candidate, see tolerance_bounds)
        h2, n_merged, deviation = _merge_hull(hull, 2.0 * eps)
        k_hull, h3, k, c3 = _symmetry_within(h2, com, eps + deviation, eps_c)
        if k < part.symmetry:        # merging broke the drawing's exact symmetry: keep the drawn hull
            h2, n_merged, deviation = hull, 0, 0.0
            k_hull, h3, k, c3 = part.symmetry, hull, part.symmetry, com
        # a hull already k-fold as drawn stays as drawn (its mean of turned copies only adds float noise)
        moved = float(np.max(np.hypot(*(h3 - h2).T))) if len(h3) == len(h2) else 0.0
        if n_merged or k != part.symmetry or k_hull > 1 and moved > 1e-9 * part.size:
            grown = eps + float(np.max(np.hypot(*(h3 - h2).T)))
            eps_c += float(np.hypot(*(np.asarray(c3) - com)))
            new = replace(part, hull=h3, com=np.asarray(c3, dtype=float), symmetry=int(k),
                          hull_curved=np.zeros(len(h3), bool), hull_segment=np.full(len(h3), -1),
                          outline_symmetry=_outline_symmetry_within(part, c3, int(k), grown + deviation))
    tp = TolerantPart(new, part, tol, grown, eps_c, n_merged, bool(nothing), ToleranceBounds())
    return replace(tp, bounds=tolerance_bounds(tp))


def _outline_symmetry_within(part: Part, centre, k: int, eps: float) -> int:
    """The largest divisor of k for which the true outline, turned about ``centre``, lies within
    a band of ``2 * eps`` about itself (its features that break the symmetry are smaller)."""
    from shapely import affinity

    poly = part.polygon()
    band = 2.0 * eps * poly.length + 1e-9 * poly.area
    for d in sorted((d for d in range(1, k + 1) if k % d == 0), reverse=True):
        if d == 1:
            return 1
        turned = affinity.rotate(poly, 360.0 / d, origin=(float(centre[0]), float(centre[1])))
        if poly.symmetric_difference(turned).area <= band:
            return d
    return 1


def _candidates(tp: TolerantPart, e: float) -> list:
    """(p, i, distance) of every drawn outline vertex p that is no vertex of the planned hull but lies
    within ``2 e`` of its edge i: a part of the class may have it as a hull vertex (a vertex merged
    away, a reflex or straight corner next to the hull)."""
    hull = tp.part.hull
    pts = np.asarray(tp.drawn.outline, dtype=float)
    edges = np.roll(hull, -1, axis=0) - hull
    lengths = np.maximum(np.hypot(edges[:, 0], edges[:, 1]), 1e-300)
    normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1) / lengths[:, None]     # outward (anticlockwise hull)
    rel = pts[:, None, :] - hull[None, :, :]
    depth = -np.einsum("pij,ij->pi", rel, normals)                                # >= 0 inside
    along = np.einsum("pij,ij->pi", rel, edges) / lengths ** 2
    vertex = np.min(np.hypot(*(pts[:, None, :] - hull[None, :, :]).transpose(2, 0, 1)), axis=1)
    out = []
    for p in range(len(pts)):
        if vertex[p] <= e:          # a hull vertex (as planned: merged, symmetrised) or its double
            continue
        near = np.nonzero((depth[p] <= 2.0 * e) & (depth[p] >= -2.0 * e) & (along[p] > 0) & (along[p] < 1))[0]
        for i in near:
            out.append((pts[p], int(i), float(max(depth[p, i], 0.0))))
    return out


def _turn(u, v) -> float:
    """The angle (radians, [0, pi]) between the directions of u and v."""
    return float(abs(math.atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1])))


def tolerance_bounds(tp: TolerantPart) -> ToleranceBounds:
    """How far the funnels of the class's parts lie from ``tp.part``'s (radians).

    With every hull vertex of a part of the class within e of the planned
    one and its centre of mass within e_c (``tp.outline``, ``tp.com``), and
    its orientation phi the turn of its own body frame (docs/tolerance.md):

    * the direction from a contact v to the centre of mass turns by at most
      asin((e + e_c) / |c - v|); while v is the contact that moves every
      divergent boundary on v's piece of psi by as much;
    * an edge of length L turns by at most asin(2 e / L): its flat
      orientation (a stable orientation, a corner of psi) moves by that;
    * at a flat edge, psi is measured from that edge, which has turned
      with the part: psi there moves by both, added, and so the push's
      effective direction is widened by both (``tau``), so that a rest
      that only some parts of the class have is a possible rest;
    * a drawn vertex that a part of the class may have on its hull (within
      2 e of a hull edge, :func:`_candidates`) splits that edge into pieces:
      each piece's turn against the edge counts as the edge's, and the
      vertex's own direction to the centre of mass as a contact's;
    * a diagonal of length D turns by at most asin(2 e / D), D at least the
      part's smallest width: the **width bound**, how far a squeeze's
      breakpoints (maxima of the jaw opening) move.

    A curved hull's chords only sample its curves, so only its real flat
    edges are bounded so; its plans are checked on parts of the class, not
    proved.
    """
    if tp.tolerance.exact:
        return ToleranceBounds()
    part = tp.part
    e, ec = tp.outline, tp.com
    hull = part.hull
    com = part.com
    r = np.hypot(*(hull - com).T)
    direction = float(np.max(np.arcsin(np.minimum(1.0, (e + ec) / r))))
    edges = np.roll(hull, -1, axis=0) - hull
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    # a curved hull's chords sample its curves: only its real flat edges rest on a fence
    flat = ~np.asarray(part.hull_curved, dtype=bool) if part.curved else np.ones(len(hull), bool)
    orientation = float(np.max(np.arcsin(np.minimum(1.0, 2.0 * e / lengths[flat])))) if flat.any() else 0.0
    edge_tilt = np.arcsin(np.minimum(1.0, 2.0 * e / np.maximum(lengths, 1e-300)))
    edge_turn = {}
    if not part.curved:
        by_edge = {}
        for p, i, depth in _candidates(tp, e):
            by_edge.setdefault(i, []).append(p)
            d = float(np.hypot(*(com - p)))
            t = math.asin(min(1.0, (e + ec + depth) / max(d, 1e-300)))
            direction = max(direction, t)
            edge_turn[i] = max(edge_turn.get(i, 0.0), t)
        for i, pts in by_edge.items():
            a, b = hull[i], hull[(i + 1) % len(hull)]
            chain = [a, *pts, b]
            for j in range(len(chain)):
                for k in range(j + 1, len(chain)):
                    u = chain[k] - chain[j]
                    ell = float(np.hypot(*u))
                    t = 0.5 * np.pi if ell <= 0.0 else _turn(u, edges[i]) + math.asin(min(1.0, 2.0 * e / ell))
                    edge_tilt[i] = min(max(edge_tilt[i], t), 0.5 * np.pi)
            orientation = max(orientation, float(edge_tilt[i]))
    orientation = min(orientation, 0.5 * np.pi)
    normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1) / lengths[:, None]
    widths = [float(np.max((hull - hull[i]) @ normals[i])) for i in range(len(hull))]
    width = float(np.arcsin(min(1.0, 2.0 * e / max(min(widths), 1e-300))))
    # psi at a flat edge is measured from that edge, which tilts with the part: both terms, added, per
    # end of every real flat edge (a vertex's own turn, the edge's own tilt)
    knots, flats = [], []
    if not part.curved:
        turn = np.arcsin(np.minimum(1.0, (e + ec) / r))
        for i in range(len(hull)):
            j = (i + 1) % len(hull)
            tilt, extra = float(edge_tilt[i]), edge_turn.get(i, 0.0)
            ends = []
            for v, t in ((hull[i], turn[i]), (hull[j], turn[j])):
                w = com - v
                psi = math.atan2(edges[i, 0] * w[1] - edges[i, 1] * w[0], edges[i, 0] * w[0] + edges[i, 1] * w[1])
                ends.append(max(float(t), extra) + tilt)
                knots.append((float(psi), ends[-1]))
            flats.append((float(np.mod(-math.atan2(edges[i, 1], edges[i, 0]), 2.0 * np.pi)), tilt, ends[0], ends[1],
                          max(float(turn[i]), extra)))
    tau = max([direction + orientation] if part.curved or not knots else [s for _, s in knots] + [direction])
    flats = tuple(flats)
    return ToleranceBounds(tau=float(tau), orientation=orientation, width=width, direction=direction,
                           knots=tuple(knots), flats=flats)


def random_member(part: Part, tolerance: Tolerance, rng) -> Part:
    """A random part on the boundary of the tolerance class of ``part``.

    The centre of mass moves to a random point of its circle. A polygon's
    outline and hole vertices each move by the full ``tolerance.outline``,
    each in its own random direction: the class's boundary, where plans
    break (two neighbours moved across their edge in opposite directions
    tilt it the most), never a smooth wobble of its interior. A curved
    outline stays smooth: its exact curves go through a random affine map
    close to the identity whose largest displacement of a point of the part
    is the full ``tolerance.outline``, and are sampled again, so the part is
    a curved part of the class, not a polygon with facets (whose facets
    would rest on a fence where the curve does not).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> part = make_part([[0, 0], [20, 0], [20, 10], [0, 10]])
    >>> m = random_member(part, Tolerance(0.02, 0.05), np.random.default_rng(0))
    >>> np.hypot(*(m.outline - part.outline).T).round(12).tolist()
    [0.02, 0.02, 0.02, 0.02]
    >>> round(float(np.hypot(*(m.com - part.com))), 12)
    0.05
    """
    a = rng.uniform(0.0, 2.0 * np.pi)
    com = part.com + float(tolerance.com) * np.array([np.cos(a), np.sin(a)])
    if part.segments:
        from .sampling import sample_segments
        from .transform import transform_segments

        reach = float(np.max(np.hypot(*(part.outline - part.com).T)))
        A = rng.uniform(-1.0, 1.0, (2, 2))
        A *= float(tolerance.outline) / max(reach * float(np.linalg.norm(A, 2)), 1e-300)
        m = np.eye(2) + A
        shift = part.com - m @ part.com                 # the map p -> com + m (p - com)
        sampled = sample_segments(transform_segments(part.segments, m, shift))
        holes = [h @ m.T + shift for h in part.holes]
        return make_part(sampled.points, outline_curved=sampled.curved, holes=holes, com=com, name=part.name,
                         units=part.units, segments=transform_segments(part.segments, m, shift),
                         outline_segment=sampled.segment_index)

    def move(points):
        points = np.asarray(points, dtype=float)
        t = rng.uniform(0.0, 2.0 * np.pi, len(points))
        return points + float(tolerance.outline) * np.column_stack([np.cos(t), np.sin(t)])

    return make_part(move(part.outline), holes=[move(h) for h in part.holes], com=com, name=part.name,
                     units=part.units)
