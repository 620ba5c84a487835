"""A part's true outline as a few convex pieces, for rigs that collide the real shape.

MuJoCo collides convex geoms only: a mesh geom is replaced by its convex
hull. The push rig collides the part's hull, which is what the quasi-static
rules see; but on a conveyor a fence's tip can enter a concave part's notch,
so the belt rig (:mod:`feederplan.sim.belt`) gives the part its true outline
as several convex mesh geoms. :func:`convex_pieces` cuts the outline (holes
respected) into triangles (``shapely.constrained_delaunay_triangles``) and
merges neighbours greedily while their union stays convex (Hertel and
Mehlhorn's rule: the result has at most four times the fewest pieces). A
convex part is one piece. An outline that needs more than ``max_pieces``
(a densely sampled curve) is simplified a little more each time until it
does not; the simplification is at most ``MAX_SIMPLIFY`` of the part's size.

Examples
--------
>>> import numpy as np
>>> from feederplan.geometry.part import make_part
>>> ell = make_part([[0, 0], [30, 0], [30, 10], [10, 10], [10, 20], [0, 20]])
>>> len(convex_pieces(ell))
2
>>> len(convex_pieces(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])))
1

References
----------
.. [1] S. Hertel, K. Mehlhorn, "Fast triangulation of simple polygons", FCT 1983.
"""

from __future__ import annotations

import numpy as np

from ..errors import FeederplanError
from ..geometry.part import Part

__all__ = ["MAX_PIECES", "MAX_SIMPLIFY", "convex_pieces", "is_convex"]

#: Most convex pieces a part is cut into (each is a mesh geom with a contact pair per fence geom).
MAX_PIECES = 12
#: Largest simplification of the outline (a fraction of the part's size) to stay within MAX_PIECES.
MAX_SIMPLIFY = 0.02
#: Outlines with more vertices than this are simplified before they are cut.
DENSE = 64
#: A union counts as convex when its hull's area exceeds its own by at most this fraction.
CONVEX_TOL = 1e-9


def is_convex(ring: np.ndarray, tol: float = CONVEX_TOL) -> bool:
    """True when the polygon ``ring`` (k, 2) equals its convex hull (up to ``tol`` of its area).

    Examples
    --------
    >>> is_convex(np.array([[0, 0], [1, 0], [1, 1], [0, 1]])), is_convex(np.array([[0, 0], [2, 0], [1, 0.2], [1, 1]]))
    (True, False)
    """
    from shapely.geometry import Polygon

    p = Polygon(ring)
    return bool(p.is_valid and p.convex_hull.area - p.area <= tol * max(p.convex_hull.area, 1e-300))


def _ring(poly) -> np.ndarray:
    """The exterior of a shapely polygon, anticlockwise, without the repeated point or collinear vertices."""
    from shapely.geometry.polygon import orient

    pts = np.asarray(orient(poly.simplify(0.0), 1.0).exterior.coords)[:-1]
    return pts


def _merge(triangles: list) -> list:
    """Greedy merging of neighbouring convex polygons while the union stays convex."""
    from shapely.geometry import Polygon
    from shapely.ops import unary_union

    pieces = [Polygon(t) for t in triangles]
    merged = True
    while merged:
        merged = False
        # try the largest pieces first: they make the fewest, fattest pieces
        order = sorted(range(len(pieces)), key=lambda i: -pieces[i].area)
        for a_i in order:
            a = pieces[a_i]
            best = None
            for b_i, b in enumerate(pieces):
                if b_i == a_i or a.intersection(b).length <= 0.0:
                    continue          # not sharing an edge
                u = unary_union([a, b])
                if u.geom_type != "Polygon" or len(u.interiors):
                    continue
                if u.convex_hull.area - u.area <= CONVEX_TOL * u.convex_hull.area:
                    if best is None or u.area > best[1].area:
                        best = (b_i, u)
            if best is not None:
                b_i, u = best
                pieces = [p for i, p in enumerate(pieces) if i not in (a_i, b_i)] + [u]
                merged = True
                break
    return pieces


def _decompose(poly) -> list:
    import shapely

    tri = shapely.constrained_delaunay_triangles(poly)
    triangles = [np.asarray(t.exterior.coords)[:-1] for t in tri.geoms if t.area > 0]
    return [_ring(p) for p in _merge(triangles)]


def convex_pieces(part: Part, max_pieces: int = MAX_PIECES) -> list:
    """The part's true outline (holes cut out) as convex polygons, in the part's body frame (its units).

    Returns a list of (k, 2) anticlockwise rings whose union is the outline
    minus its holes (exactly, unless the outline had to be simplified, see
    the module docstring). A convex part is returned as its hull, one piece.

    Raises
    ------
    FeederplanError
        The outline needs more than ``max_pieces`` pieces even simplified by ``MAX_SIMPLIFY``.
    """
    from shapely.geometry import Polygon

    poly = part.polygon().buffer(0)
    if not part.holes and is_convex(np.asarray(part.outline, float)):
        return [np.asarray(part.hull, float).copy()]
    step = 1e-3 * part.size
    # a densely sampled curve: simplify from the start (merging is quadratic in the triangles)
    tol = 0.0 if len(part.outline) + sum(len(h) for h in part.holes) <= DENSE else step
    while True:
        p = poly if tol == 0.0 else poly.simplify(tol, preserve_topology=True)
        if isinstance(p, Polygon) and not p.is_empty:
            pieces = _decompose(p)
            if len(pieces) <= max_pieces:
                return pieces
        if tol >= MAX_SIMPLIFY * part.size:
            raise FeederplanError(f"{part.name}: expected an outline that cuts into at most {max_pieces} "
                                  f"convex pieces, got {len(pieces)} even simplified by {tol:g} {part.units}")
        tol = step if tol == 0.0 else min(2.0 * tol, MAX_SIMPLIFY * part.size)
