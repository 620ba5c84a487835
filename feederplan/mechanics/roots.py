"""Brent's method for one root in a bracket, without scipy, with end values the caller may already know.

The mechanics refines where psi(phi) = tau on a curved outline's exact
curves (:func:`feederplan.mechanics.funnels.push_function`) and where a
curved outline's diameter is extremal (:mod:`feederplan.mechanics.diameter`).
This is the algorithm of scipy's ``brentq`` (R. P. Brent, "Algorithms for
Minimization Without Derivatives", 1973, ch. 4; the same steps, tolerances
and defaults), written out so that

* a caller who knows f at an end (a neighbouring tau's crossing, where f is
  the difference of the two taus) passes it and saves the evaluation, and
* the CLI does not import ``scipy.optimize`` (about 0.55 s) to plan a curved
  part.

Examples
--------
>>> round(brent(lambda x: x * x - 2.0, 0.0, 2.0), 12)
1.414213562373
"""

from __future__ import annotations

import math
from typing import Callable, Optional

__all__ = ["brent", "RTOL", "MAXITER"]

#: Relative tolerance (scipy's default for brentq: 4 machine epsilons).
RTOL = 4.0 * 2.220446049250313e-16
#: Most iterations before giving up.
MAXITER = 100


def brent(f: Callable[[float], float], a: float, b: float, *, xtol: float = 2e-12,
          fa: Optional[float] = None, fb: Optional[float] = None) -> float:
    """A root of ``f`` in [a, b], where f(a) and f(b) differ in sign, to ``xtol + RTOL |x|``.

    ``fa`` and ``fb`` are f(a) and f(b) when the caller knows them (they
    are then not evaluated). An end where f is 0 is returned as is.

    Raises
    ------
    ValueError
        When f(a) and f(b) have the same sign.

    Examples
    --------
    >>> brent(math.cos, 0.0, 3.0) == math.pi / 2
    True
    >>> brent(lambda x: x - 1.0, 0.0, 2.0, fa=-1.0, fb=1.0)
    1.0
    """
    xpre, xcur = float(a), float(b)
    fpre = f(xpre) if fa is None else float(fa)
    fcur = f(xcur) if fb is None else float(fb)
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    if math.copysign(1.0, fpre) == math.copysign(1.0, fcur):
        raise ValueError("f(a) and f(b) must have different signs")
    xblk = fblk = spre = scur = 0.0
    for _ in range(MAXITER):
        if fpre != 0.0 and fcur != 0.0 and math.copysign(1.0, fpre) != math.copysign(1.0, fcur):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = 0.5 * (xtol + RTOL * abs(xcur))
        sbis = 0.5 * (xblk - xcur)
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:        # interpolate
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:                   # extrapolate
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                spre, scur = scur, stry     # a good short step
            else:
                spre = scur = sbis          # bisect
        else:
            spre = scur = sbis              # bisect
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = f(xcur)
    return xcur
