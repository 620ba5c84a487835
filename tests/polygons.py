"""Seeded random polygons for tests and benchmarks (not part of the package).

Star-shaped polygons: vertex i at angle 2*pi*i/n + a small jitter and radius
1 + 0.6*U(0, 1), so the outline is simple and its hull has many vertices.
"""

from __future__ import annotations

import numpy as np

__all__ = ["random_star_polygon", "star_polygon", "convex_polygon", "random_convex_part", "random_star_part"]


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
