"""Stable poses of a solid dropped on a flat belt, and their quasi-static odds.

A rigid solid at rest on a plane touches it with a facet of its convex hull
(:func:`~feederplan.geometry.solid.hull_facets`). It rests there when the
centre of mass c projects, along the facet's normal, strictly inside the
facet: a **rest**. A facet that is not a rest tips over the facet edge
that the projection lies beyond (the edge nearest to it) onto the facet
across that edge; the centre of mass gets lower at every tip (it passes
over the edge and falls), so following tips always ends on a rest.

Quasi-static odds (a part that lands slowly, without bouncing): the part
falls first onto the facet that the downward direction from c, in the
part's frame, points through; for a uniformly random orientation that
direction is uniform on the sphere, so a facet is met first with
probability Omega / (4 pi), Omega its solid angle seen from c. A rest's odds
are the solid angles of every facet that tips to it, summed (its
**basin**): for a solid all of whose facets are rests, the facet's own
solid angle. Solid angles are exact (the triangle formula of Van Oosterom
and Strackee on a fan of each facet); :func:`sampled_odds` is the same
model sampled on a Fibonacci sphere, an independent check.

A rest's **tipping margin** is the smallest tilt about one of its edges that
takes c over that edge: ``atan(r / z)``, r the distance from c's projection
to the edge, z the height of c above the facet.

Angles in radians; the part's units for lengths.

Examples
--------
>>> from feederplan.geometry.solid import box_mesh, make_solid
>>> poses = stable_poses(make_solid(*box_mesh(30, 20, 10)))
>>> [round(p.probability, 4) for p in poses]
[0.3225, 0.3225, 0.1214, 0.1214, 0.0561, 0.0561]
>>> round(float(np.degrees(poses[0].tipping_margin)), 3)     # on its 30 x 20 face: atan(10 / 5)
63.435

References
----------
.. [1] A. Van Oosterom, J. Strackee, "The solid angle of a plane triangle",
   IEEE Trans. Biomed. Eng. 30(2), 1983.
.. [2] K. Goldberg, B. Mirtich, Y. Zhuang, J. Craig, B. Carlisle, J. Canny,
   "Part pose statistics: estimators and experiments", IEEE Trans. Robotics
   and Automation 15(5), 1999 (the quasi-static estimate by solid angles).
.. [3] J. A. Wiegley, K. Goldberg, M. Peshkin, M. Brokowski, "A complete
   algorithm for designing passive fences to orient parts", ICRA 1996.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.solid import Facet, Hull, Solid, belt_rotation, hull_facets

__all__ = ["Pose", "stable_poses", "merge_alike", "facet_solid_angle", "solid_angles", "rest_of", "sampled_odds",
           "fibonacci_sphere", "ALIKE_TOL", "REST_TOL"]

#: A facet is a rest when c's projection lies farther than this (times the size) inside every edge.
REST_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class Pose:
    """A stable pose: the solid resting on one facet of its hull.

    Attributes
    ----------
    facet : int
        Index into :func:`~feederplan.geometry.solid.hull_facets`.
    normal : ndarray, shape (3,)
        The resting facet's outward normal, in the solid frame.
    probability : float
        Quasi-static odds of landing in this pose (sum 1 over the poses).
    solid_angle : float
        The facet's own solid angle seen from the centre of mass (steradians).
    basin : tuple of int
        The facets that tip to this one (itself included).
    tipping_margin : float
        Smallest tilt (radians) that takes the centre of mass over an edge.
    com_height : float
        Height of the centre of mass above the belt.
    rotation : ndarray, shape (3, 3)
        Solid frame to belt frame (:func:`~feederplan.geometry.solid.belt_rotation`).
    com_belt : ndarray, shape (3,)
        The centre of mass in the belt frame (x, y as the rotation leaves them; z = com_height).
    support : ndarray, shape (k, 2)
        The resting facet in the belt plane (x, y), anticlockwise seen from above.
    alike : tuple of ndarray
        The normals of the other facets on which the solid rests alike (a rotation of the solid onto
        itself, centre of mass included, takes one pose to the other); ``probability`` is the
        sum over them (:func:`merge_alike`).
    """

    facet: int
    normal: np.ndarray
    probability: float
    solid_angle: float
    basin: tuple
    tipping_margin: float
    com_height: float
    rotation: np.ndarray
    com_belt: np.ndarray
    support: np.ndarray
    alike: tuple = ()


def _triangle_solid_angle(a, b, c) -> np.ndarray:
    """Solid angles of triangles (rows of a, b, c: corners seen from the origin), Van Oosterom-Strackee."""
    la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
    num = np.abs(np.einsum("ij,ij->i", a, np.cross(b, c)))
    den = (la * lb * lc + np.einsum("ij,ij->i", a, b) * lc + np.einsum("ij,ij->i", a, c) * lb
           + np.einsum("ij,ij->i", b, c) * la)
    return 2.0 * np.arctan2(num, den)


def facet_solid_angle(facet: Facet, point) -> float:
    """The solid angle (steradians) of a convex facet seen from ``point``.

    Examples
    --------
    >>> from feederplan.geometry.solid import box_mesh, make_solid, hull_facets
    >>> s = make_solid(*box_mesh(2, 2, 2))
    >>> round(facet_solid_angle(hull_facets(s)[0], s.com) / (4 * np.pi), 12)   # a cube's face: a sixth
    0.166666666667
    """
    P = facet.polygon - np.asarray(point, dtype=float)
    a = np.repeat(P[:1], len(P) - 2, axis=0)
    return float(_triangle_solid_angle(a, P[1:-1], P[2:]).sum())


def solid_angles(hull: Hull, point) -> np.ndarray:
    """Every facet's solid angle seen from ``point`` (a fan of triangles per facet, all at once)."""
    P = hull.corners - np.asarray(point, dtype=float)
    first = hull.start[hull.facet_of]
    nxt = hull.next_corner
    fan = (np.arange(len(P)) != first) & (nxt != first)
    om = _triangle_solid_angle(P[first[fan]], P[fan], P[nxt[fan]])
    return np.bincount(hull.facet_of[fan], om, len(hull))


def _edge_distances(hull: Hull, com):
    """For every edge (corner to next corner): the signed distance (inside positive) from c's projection to its
    line in the facet's plane and the distance to the segment; and every facet's height of c above it."""
    n = hull.normals[hull.facet_of]
    A = hull.corners
    B = A[hull.next_corner]
    d = B - A
    length = np.linalg.norm(d, axis=1)
    inward = np.cross(n, d) / length[:, None]       # anticlockwise about n: the left is inside
    z = hull.offsets - hull.normals @ com
    p = com + z[hull.facet_of, None] * n            # c projected on the facet's plane
    signed = np.einsum("ij,ij->i", p - A, inward)
    t = np.clip(np.einsum("ij,ij->i", p - A, d) / length ** 2, 0.0, 1.0)
    to_segment = np.linalg.norm(A + t[:, None] * d - p, axis=1)
    return signed, to_segment, z


def _rests_and_tips(solid: Solid):
    """(is_rest per facet, the facet each one tips onto (itself for a rest), signed edge distances, heights)."""
    hull = hull_facets(solid)
    size = solid.size
    signed, to_segment, z = _edge_distances(hull, solid.com)
    tol = REST_TOL * size
    is_rest = np.minimum.reduceat(signed, hull.start[:-1]) > tol
    # a facet that is not a rest tips over the edge nearest c's projection among those it lies beyond
    # (at a corner, two are equally near: the one it lies farther beyond)
    beyond = signed <= tol
    score = np.where(beyond, np.round(to_segment / tol), np.inf)
    order = np.lexsort((signed, score, hull.facet_of))
    first = order[np.searchsorted(hull.facet_of[order], np.arange(len(hull)))]
    nxt = np.where(is_rest, np.arange(len(hull)), hull.neighbours[first])
    return is_rest, nxt, signed, z


def rest_of(solid: Solid) -> np.ndarray:
    """For each hull facet, the rest it ends on (itself when it is one), by following the tips.

    Returns
    -------
    ndarray of int, shape (number of facets,)
    """
    is_rest, nxt, _, _ = _rests_and_tips(solid)
    rest = nxt.copy()
    for _ in range(64):             # pointer doubling: 2**64 tips, far more than any chain
        new = rest[rest]
        if np.array_equal(new, rest):
            break
        rest = new
    if not is_rest[rest].all():     # pragma: no cover - each tip lowers c, so a chain cannot cycle
        raise RuntimeError("a chain of tips found no rest")
    return rest


def stable_poses(solid: Solid) -> tuple:
    """The stable poses of ``solid``, likeliest first, with their quasi-static odds and tipping margins.

    Returns
    -------
    tuple of Pose
        Sorted by probability (then by tipping margin), both descending; ties by the normal (-z first).
    """
    hull = hull_facets(solid)
    com = solid.com
    rest = rest_of(solid)
    _, _, signed, z = _rests_and_tips(solid)
    omega = solid_angles(hull, com)
    total = omega.sum()
    odds = np.bincount(rest, omega, len(hull)) / total
    margin = np.minimum.reduceat(signed, hull.start[:-1])
    poses = []
    for r in np.unique(rest):
        f = hull[r]
        R = belt_rotation(f.normal)
        c = R @ com + [0.0, 0.0, f.offset]     # (R x)_z = -n . x = -offset on the facet
        support = (f.polygon @ R.T)[:, :2][::-1]    # seen from above the facet reverses its sense
        poses.append(Pose(facet=int(r), normal=f.normal.copy(), probability=float(odds[r]),
                          solid_angle=float(omega[r]), basin=tuple(int(i) for i in np.flatnonzero(rest == r)),
                          tipping_margin=float(np.arctan2(margin[r], z[r])), com_height=float(z[r]), rotation=R,
                          com_belt=c, support=support))
    # ties (a symmetric solid): the larger margin, then the normal pointing most downwards in the solid's frame
    poses.sort(key=lambda p: (-round(p.probability, 12), -round(p.tipping_margin, 12),
                              *np.round(p.normal[::-1], 9)))
    return tuple(poses)


#: Poses are alike when a rotation maps every vertex within this (times the size) of a vertex.
ALIKE_TOL = 1e-6


def _belt_vertices(solid: Solid, pose: Pose) -> np.ndarray:
    v = (solid.vertices - solid.com) @ pose.rotation.T
    return v


def _alike(a: Pose, b: Pose, va: np.ndarray, tree_b, tol: float) -> bool:
    """Whether a rotation about the vertical through the centre of mass takes pose a's solid onto pose b's."""
    ca, cb = a.support - a.com_belt[:2], b.support - b.com_belt[:2]
    ra, rb = np.linalg.norm(ca, axis=1), np.linalg.norm(cb, axis=1)
    if abs(np.sort(ra) - np.sort(rb)).max() > tol:
        return False
    for j in np.flatnonzero(np.abs(rb - ra[0]) <= tol):
        t = np.arctan2(cb[j, 1], cb[j, 0]) - np.arctan2(ca[0, 1], ca[0, 0])
        Rz = np.array([[np.cos(t), -np.sin(t), 0.0], [np.sin(t), np.cos(t), 0.0], [0.0, 0.0, 1.0]])
        d, _ = tree_b.query(va @ Rz.T, distance_upper_bound=2 * tol)
        if np.all(d <= tol):
            return True
    return False


def merge_alike(solid: Solid, poses) -> tuple:
    """The poses with those alike under the solid's symmetry merged: one per class, odds summed.

    Two poses are alike when a rotation of the solid onto itself (its mesh and its centre of mass,
    within :data:`ALIKE_TOL` of its size) takes one to the other: the part then lies the same way on
    the belt. Mirror images are not alike (the fences see mirrored silhouettes). The first pose of a
    class (in the order given) stands for it, with the others' normals in :attr:`Pose.alike`.
    Candidates are first compared by what a turn about the vertical keeps (odds, margin, the
    heights of the vertices), then vertex by vertex.

    Examples
    --------
    >>> from feederplan.geometry.solid import box_mesh, make_solid
    >>> s = make_solid(*box_mesh(30, 20, 10))
    >>> [(round(p.probability, 4), len(p.alike)) for p in merge_alike(s, stable_poses(s))]
    [(0.645, 1), (0.2427, 1), (0.1123, 1)]
    """
    from dataclasses import replace  # noqa: PLC0415

    from scipy.spatial import cKDTree  # noqa: PLC0415

    tol = ALIKE_TOL * solid.size
    poses = list(poses)
    belt = [_belt_vertices(solid, p) for p in poses]
    heights = [np.sort(v[:, 2]) for v in belt]
    trees = {}
    taken = [False] * len(poses)
    out = []
    for i, a in enumerate(poses):
        if taken[i]:
            continue
        same = []
        for j in range(i + 1, len(poses)):
            b = poses[j]
            if (taken[j] or abs(a.probability - b.probability) > 1e-9 or abs(a.tipping_margin - b.tipping_margin) > 1e-9
                    or len(a.support) != len(b.support) or abs(heights[i] - heights[j]).max() > tol):
                continue
            if j not in trees:
                trees[j] = cKDTree(belt[j])
            if _alike(a, b, belt[i], trees[j], tol):
                taken[j] = True
                same.append(b)
        out.append(replace(a, probability=a.probability + sum(b.probability for b in same),
                           basin=a.basin + tuple(f for b in same for f in b.basin),
                           alike=tuple(b.normal for b in same)))
    out.sort(key=lambda p: -round(p.probability, 12))      # stable: ties keep their order
    return tuple(out)


def fibonacci_sphere(n: int) -> np.ndarray:
    """``n`` nearly uniform unit vectors (a Fibonacci lattice on the sphere), shape (n, 3).

    Examples
    --------
    >>> u = fibonacci_sphere(1000)
    >>> u.shape, bool(np.allclose(np.linalg.norm(u, axis=1), 1)), bool(abs(u.mean(axis=0)).max() < 1e-3)
    ((1000, 3), True, True)
    """
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    r = np.sqrt(1.0 - z * z)
    t = np.pi * (3.0 - np.sqrt(5.0)) * i
    return np.stack([r * np.cos(t), r * np.sin(t), z], axis=1)


def sampled_odds(solid: Solid, n: int = 100_000) -> dict:
    """The quasi-static odds by sampling: ``n`` downward directions on a Fibonacci sphere, each one's first facet
    (the one the ray from c meets) followed to its rest.

    An independent check of :func:`stable_poses` (it shares the tips, not the solid angles); the error of a
    share p is about sqrt(p (1 - p) / n) (less: the lattice is more even than random points).

    Returns
    -------
    dict
        Rest facet index -> share of the directions.
    """
    hull = hull_facets(solid)
    N = hull.normals
    h = hull.offsets - N @ solid.com     # > 0: c is inside
    u = fibonacci_sphere(n)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(u @ N.T > 0, h / (u @ N.T), np.inf)
    first = np.argmin(t, axis=1)
    rest = rest_of(solid)[first]
    ids, counts = np.unique(rest, return_counts=True)
    return {int(i): float(c / n) for i, c in zip(ids, counts)}
