"""The radius function: height of the centre of mass above the fence.

r(phi) is the distance from c to the fence when the part rests at
orientation phi; with no fence friction (mu = 0) and a normal push the
stable orientations are the local minima of r (Goldberg 1993).

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
   Algorithmica 10, 1993.
"""

from __future__ import annotations

import numpy as np

from .part import Part

__all__ = ["radius_function"]


def radius_function(part: Part, phi) -> np.ndarray:
    """Height of the centre of mass above the fence at orientations ``phi``.

    Parameters
    ----------
    part : Part
    phi : array_like
        Orientations (radians).

    Returns
    -------
    ndarray
        Same shape as ``phi``, in the part's length units.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> r = radius_function(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]), np.radians([0, 90]))
    >>> r.round(6).tolist()
    [0.5, 1.0]
    """
    x = np.asarray(phi, dtype=float)
    rel = part.hull - part.com
    # y of R(phi) (v - c) = x sin(phi) + y cos(phi); height = -min over vertices
    y = np.multiply.outer(np.sin(x), rel[:, 0]) + np.multiply.outer(np.cos(x), rel[:, 1])
    return -y.min(axis=-1)
