"""Lengths as the input resolves them: float noise of computed points rounded away for text.

A centre of mass computed from the outline carries float noise (``4.1e-16``
where the answer is 0). Human-readable text shows lengths to
:data:`LENGTH_DIGITS` significant digits *of the part's size*, so a value
far below the part's size (say 1e-9 of it) prints as 0 and ``-0`` never
appears. JSON and files keep full precision; this is for text only.

Examples
--------
>>> resolve_lengths([4.132e-16, -1.881e-16], size=2.0).tolist()
[0.0, 0.0]
>>> resolve_lengths([13.333333333, 8.6666666667], size=40.0).tolist()
[13.3333, 8.6667]
>>> length_decimals(2.0), length_decimals(40.0), length_decimals(0.003)
(5, 4, 8)
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["LENGTH_DIGITS", "length_decimals", "resolve_lengths"]

#: Significant digits of the part's size kept in human-readable lengths: a
#: length below 10**-LENGTH_DIGITS of the size (far above float noise, ~1e-16
#: of it) prints as 0.
LENGTH_DIGITS = 6


def length_decimals(size: float, digits: int = LENGTH_DIGITS) -> int:
    """Decimals that keep ``digits`` significant digits of a length ``size``.

    Parameters
    ----------
    size : float
        The part's size (:attr:`Part.size`), > 0; 1 is assumed otherwise.
    digits : int
        Significant digits of ``size``.

    Returns
    -------
    int
        May be negative for very large parts (rounding to tens, hundreds...).
    """
    size = float(size)
    if not (math.isfinite(size) and size > 0):
        size = 1.0
    return digits - 1 - math.floor(math.log10(size))


def resolve_lengths(values, size: float, digits: int = LENGTH_DIGITS) -> np.ndarray:
    """Lengths rounded to ``digits`` significant digits of ``size``, without ``-0``.

    Parameters
    ----------
    values : array_like
        Lengths (coordinates) in the part's units.
    size : float
        The part's size, which sets the resolution.
    digits : int
        Significant digits of ``size``.

    Returns
    -------
    ndarray of float
        Same shape as ``values``.
    """
    out = np.round(np.asarray(values, dtype=float), length_decimals(size, digits))
    return out + 0.0          # -0.0 + 0.0 is 0.0: no "-0" in the text
