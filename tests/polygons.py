"""Seeded random polygons for tests and benchmarks (not part of the package).

Star-shaped polygons: vertex i at angle 2*pi*i/n + a small jitter and radius
1 + 0.6*U(0, 1), so the outline is simple and its hull has many vertices.
Where a function takes a ``seed``, a ``np.random.Generator`` works too
(``np.random.default_rng`` passes it through). ``tests/conftest.py`` offers
:func:`random_polygon` as the ``random_polygon`` fixture.
"""

from __future__ import annotations

import numpy as np

__all__ = ["random_star_polygon", "star_polygon", "convex_polygon", "random_polygon", "random_convex_part",
           "random_star_part", "random_part", "strictly_convex_polygon", "concave_star_polygon"]


def random_star_polygon(n: int, seed: int, *, spread: float = 0.6, jitter: float = 0.3) -> np.ndarray:
    """Vertices (n, 2) of a random star-shaped polygon, anticlockwise.

    Parameters
    ----------
    n : int
        Number of vertices (>= 3).
    seed : int
        Seed of ``np.random.default_rng``.
    spread : float
        Radii are 1 + spread * U(0, 1).
    jitter : float
        Angles are 2*pi*(i + jitter * U(-0.5, 0.5)) / n, so they stay in order.

    Examples
    --------
    >>> p = random_star_polygon(5, 0)
    >>> p.shape, bool(np.all(np.hypot(*p.T) >= 1.0))
    ((5, 2), True)
    """
    rng = np.random.default_rng(seed)
    t = 2.0 * np.pi * (np.arange(n) + jitter * rng.uniform(-0.5, 0.5, n)) / n
    r = 1.0 + spread * rng.uniform(0.0, 1.0, n)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def star_polygon(n: int, seed: int, *, spread: float = 0.6) -> np.ndarray:
    """The benchmarks' and the arc tests' star polygon: angle jitter of +-0.3 of a step."""
    return random_star_polygon(n, seed, spread=spread, jitter=0.6)


def convex_polygon(n: int, seed: int) -> np.ndarray:
    """n vertices of a random convex polygon (points on a randomly stretched ellipse)."""
    rng = np.random.default_rng(seed)
    gaps = rng.uniform(0.4, 1.0, n)
    ang = np.cumsum(gaps / gaps.sum() * 2 * np.pi) + rng.uniform(0, 2 * np.pi)
    b = rng.uniform(0.3, 1.0)
    return np.column_stack([np.cos(ang), b * np.sin(ang)])


def random_polygon(n: int, seed, kind: str = "star") -> np.ndarray:
    """n vertices of a random polygon: ``kind`` "convex" (:func:`convex_polygon`) or
    "star" (star-shaped, usually concave: :func:`star_polygon`)."""
    if kind == "convex":
        return convex_polygon(n, seed)
    if kind == "star":
        return star_polygon(n, seed)
    raise ValueError(f"kind: expected 'convex' or 'star', got {kind!r}")


def random_convex_part(rng, n):
    """A Part: the convex hull of n random points in the unit square (at least a triangle)."""
    from shapely.geometry import MultiPoint

    from feederplan.geometry.part import make_part

    while True:
        pts = rng.uniform(0.0, 1.0, size=(n, 2))
        hull = MultiPoint([tuple(p) for p in pts]).convex_hull
        if hull.geom_type == "Polygon" and hull.area > 0.05:
            return make_part(np.asarray(hull.exterior.coords)[:-1])


def random_star_part(rng, n):
    """A Part: a star-shaped random polygon (usually concave), random radii at sorted angles."""
    from feederplan.geometry.part import make_part

    gaps = rng.uniform(0.3, 1.0, size=n)
    ang = np.cumsum(gaps) / gaps.sum() * 2 * np.pi
    r = rng.uniform(0.3, 1.0, size=n)
    return make_part(np.column_stack([r * np.cos(ang), r * np.sin(ang)]))


def random_part(seed):
    """(Part, rng): from ``default_rng(seed)`` a coin picks a convex part of 3 to 12 vertices
    (:func:`random_convex_part`) or a star-shaped one of 5 to 12 (:func:`random_star_part`);
    the generator is returned for the test's further draws."""
    rng = np.random.default_rng(seed)
    if rng.integers(2) == 0:
        return random_convex_part(rng, int(rng.integers(3, 13))), rng
    return random_star_part(rng, int(rng.integers(5, 13))), rng


def strictly_convex_polygon(rng, k):
    """k points on a randomly stretched ellipse, with a little radial noise; drawn again until
    the polygon is valid, all k points are on its hull and it is convex."""
    from shapely.geometry import Polygon

    while True:
        gaps = rng.uniform(0.4, 1.0, k)
        ang = np.cumsum(gaps / gaps.sum() * 2 * np.pi) + rng.uniform(0, 2 * np.pi)
        b = rng.uniform(0.3, 1.0)
        r = 1.0 + rng.uniform(-0.05, 0.05, k)
        pts = np.column_stack([r * np.cos(ang), b * r * np.sin(ang)])
        poly = Polygon(pts)
        if poly.is_valid and len(poly.convex_hull.exterior.coords) - 1 == k \
                and poly.area > 0.999999 * poly.convex_hull.area:
            return pts


def concave_star_polygon(rng, k):
    """A concave polygon of k vertices, star-shaped about the origin (drawn again until valid
    and clearly concave)."""
    from shapely.geometry import Polygon

    while True:
        gaps = rng.uniform(0.4, 1.0, k)
        ang = np.cumsum(gaps / gaps.sum() * 2 * np.pi)
        r = rng.uniform(0.3, 1.0, k)
        pts = np.column_stack([r * np.cos(ang), r * np.sin(ang)])
        poly = Polygon(pts)
        if poly.is_valid and poly.area < 0.98 * poly.convex_hull.area:
            return pts
