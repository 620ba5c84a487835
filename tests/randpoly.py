"""Seeded random polygons for tests and benchmarks (not part of the package).

``star_polygon(n, seed)`` is the issue's test part: a star-shaped polygon of n
vertices about the origin, radii 1 + 0.6 U(0, 1) at jittered angles, with no
symmetry; a 200-vertex one has about 25 hull vertices.
"""

import numpy as np


def star_polygon(n: int, seed: int, *, spread: float = 0.6) -> np.ndarray:
    """n vertices (anticlockwise) of a random star-shaped polygon."""
    rng = np.random.default_rng(seed)
    ang = 2 * np.pi * (np.arange(n) + rng.uniform(-0.3, 0.3, n)) / n
    r = 1.0 + spread * rng.uniform(0, 1, n)
    return np.column_stack([r * np.cos(ang), r * np.sin(ang)])


def convex_polygon(n: int, seed: int) -> np.ndarray:
    """n vertices of a random convex polygon (points on a stretched ellipse)."""
    rng = np.random.default_rng(seed)
    gaps = rng.uniform(0.4, 1.0, n)
    ang = np.cumsum(gaps / gaps.sum() * 2 * np.pi) + rng.uniform(0, 2 * np.pi)
    b = rng.uniform(0.3, 1.0)
    return np.column_stack([np.cos(ang), b * np.sin(ang)])
