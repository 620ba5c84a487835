"""Toppling: how high a fence may push a resting solid before it tips over instead of sliding.

A fence pushes the part, resting on a facet, horizontally in direction u
(the fence's normal, u a unit vector of the belt plane) with its contact at
height h above the belt. The part either slides (and turns, as the planar
mechanics says) or tips forward about the far edge of its support facet
(Lynch 1999). In the vertical plane through u let

* ``d_far``: the distance along u from the centre of mass to the support
  facet's far edge (its supporting line normal to u),
* ``d_fence``: the distance along u from the fence (the rearmost point of the
  silhouette the fence touches) to the centre of mass,
* ``w = d_far + d_fence``, ``mu_s`` the belt (support) friction, ``mu_f`` the
  fence friction, m g the weight.

Tipping starts with the whole support reaction N at the far edge; the
contact point then rises along the fence, so the fence's friction on the
part points down: the fence force is (F, -mu_f F). Force balance gives
N = m g + mu_f F and a support friction F <= mu_s N; moments about the
far edge give F h - mu_f F w >= m g d_far for the part to turn. Both hold
for some F exactly when (mu_s mu_f < 1)

    h >= h_topple(u) = d_far / mu_s + mu_f d_fence,

and for every h > mu_f w when mu_s mu_f >= 1 (the fence wedges the part).
Below h_topple no fence force consistent with the friction cones tips the
part: it slides first (quasi-statically, the fence force grows until the
support friction, at most mu_s N, gives way). Over every push direction
(every orientation of the part against the fence) the safe heights are
h < min over u of h_topple(u). Both terms are support functions of convex
polygons, so the minimum is at one of their edge normals: it is evaluated
there exactly, and on a ring of directions besides. By default the limit
leaves the fence friction's help out (d_far / mu_s): a simulated block tipped
a little below the limit with it (see :func:`topple_height`).

Assumptions: a quasi-static push (no inertia), Coulomb friction, a rigid
part and belt; the fence's contact force acts at one height h (the
resultant over the contact, at most the fence's height and the part's);
the support reaction may concentrate anywhere on the support facet; the
part tips about a support edge, forward (away from the fence).

Examples
--------
>>> import numpy as np
>>> sq = np.array([[0, 0], [30, 0], [30, 20], [0, 20]], float)
>>> t = topple_height(sq, sq, [15, 10], mu_fence=0.0, mu_support=0.5)
>>> round(t.max_height, 9)            # 10 from the CoM to the nearest edge, over mu_s = 0.5
20.0
>>> round(topple_height(sq, sq, [15, 10], mu_fence=0.3, mu_support=0.5).max_height, 9)   # the fence's help not counted
20.0
>>> round(topple_height(sq, sq, [15, 10], mu_fence=0.3, mu_support=0.5, credit_fence_friction=True).max_height, 9)
23.0

References
----------
.. [1] K. M. Lynch, "Toppling manipulation", IEEE ICRA 1999.
.. [2] M. T. Mason, "Mechanics of robotic manipulation", MIT Press, 2001 (chapter 6, friction cones).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ToppleLimit", "topple_height", "DEFAULT_SUPPORT_MU", "RING"]

#: The belt friction assumed when a part file gives none (rubber-like belts are 0.3 to 1).
DEFAULT_SUPPORT_MU = 0.5
#: Directions of the ring evaluated besides the edge normals.
RING = 90


@dataclass(frozen=True)
class ToppleLimit:
    """How high a fence may push before the part can topple.

    Attributes
    ----------
    max_height : float
        Fence contact heights below this never topple it (the part's units; inf when no height does).
    direction : float
        The push direction (radians, in the belt frame of the pose) where the limit is reached.
    mu_fence, mu_support : float
    """

    max_height: float
    direction: float
    mu_fence: float
    mu_support: float


def _outward_normals(poly: np.ndarray) -> np.ndarray:
    d = np.roll(poly, -1, axis=0) - poly
    area2 = np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    n = np.stack([d[:, 1], -d[:, 0]], axis=1) * (1.0 if area2 > 0 else -1.0)
    length = np.linalg.norm(n, axis=1)
    return n[length > 0] / length[length > 0, None]


def topple_height(support, shadow, com, *, mu_fence: float, mu_support: float,
                  credit_fence_friction: bool = False) -> ToppleLimit:
    """The highest fence contact at which no push direction can topple the part (see the module).

    By default the fence friction's help (the ``mu_f d_fence`` term) is not counted: in MuJoCo
    (benchmarks/bench_toppling.py) a standing block tipped about 0.5 mm below the limit with it
    (the fence friction's downward pull at the onset came out at about two thirds of Coulomb's)
    and at the limit without it. ``d_far / mu_s`` is below the wedging bound too.

    Parameters
    ----------
    support : array_like, shape (k, 2)
        The support facet in the belt plane (convex).
    shadow : array_like, shape (m, 2)
        The silhouette the fence touches (its convex hull is used).
    com : array_like, shape (2,)
        The centre of mass projected on the belt.
    mu_fence, mu_support : float
        Fence/part and belt/part friction.

    Returns
    -------
    ToppleLimit
    """
    import shapely  # noqa: PLC0415

    sup = np.asarray(support, dtype=float)
    c = np.asarray(com, dtype=float)
    if mu_support <= 0:
        return ToppleLimit(np.inf, 0.0, float(mu_fence), float(mu_support))
    ring = np.stack([np.cos(t := np.linspace(0, 2 * np.pi, RING, endpoint=False)), np.sin(t)], axis=1)
    if not credit_fence_friction:   # the support's edge normals (and the ring): the fence's place does not enter
        U = np.concatenate([_outward_normals(sup), ring])
        h = ((sup @ U.T).max(axis=0) - U @ c) / mu_support    # below mu_f (d_far + d_fence) when the fence wedges
        i = int(np.argmin(h))
        return ToppleLimit(float(h[i]), float(np.arctan2(U[i, 1], U[i, 0])), float(mu_fence), float(mu_support))
    hull = np.asarray(shapely.MultiPoint(np.asarray(shadow, dtype=float)).convex_hull.exterior.coords)[:-1]
    U = np.concatenate([_outward_normals(sup), -_outward_normals(hull), ring])
    d_far = (sup @ U.T).max(axis=0) - U @ c
    d_fence = U @ c - (hull @ U.T).min(axis=0)
    if mu_support * mu_fence >= 1:
        h = mu_fence * (d_far + d_fence)
    else:
        h = d_far / mu_support + mu_fence * d_fence
    i = int(np.argmin(h))
    return ToppleLimit(float(h[i]), float(np.arctan2(U[i, 1], U[i, 0])), float(mu_fence), float(mu_support))
