"""The friction grid of a sweep: ``LO:HI:STEP`` parsed, checked, and placed among critical values.

:func:`parse_mu_grid` turns the ``--mu`` text into the ascending grid;
``_grid`` accepts that text or the values themselves; ``_critical_place``
says which open interval between neighbouring critical friction values
(:func:`feederplan.mechanics.critical.critical_mu`) a grid mu lies in, or
that it lies on one (within :data:`CRITICAL_MATCH_TOL`).

Examples
--------
>>> parse_mu_grid("0:1:0.25").tolist()
[0.0, 0.25, 0.5, 0.75, 1.0]
>>> import numpy as np
>>> _critical_place(0.3, np.array([0.5, 2.0])), _critical_place(0.5, np.array([0.5, 2.0]))
((0.0, 0.5, False), (0.5, 0.5, True))
"""

from __future__ import annotations

import math
from decimal import ROUND_FLOOR, Decimal, InvalidOperation, localcontext

import numpy as np

from ..errors import ConfigError

__all__ = ["CRITICAL_MATCH_TOL", "DEFAULT_MU_GRID", "DEFAULT_MU_STEP", "GRID_PRECISION", "MAX_GRID", "parse_mu_grid"]

#: The --mu default.
DEFAULT_MU_GRID = "0:1.5:0.01"
#: The step of a grid given as ``LO:HI`` (the default grid's).
DEFAULT_MU_STEP = "0.01"
#: Most grid values a sweep takes.
MAX_GRID = 10_000
#: Significant digits of the decimal arithmetic that places the grid values
#: (``LO + k * STEP`` exactly as written, so 0.05 * 4 is 0.2, not 0.19999999999999968).
GRID_PRECISION = 60
#: A grid mu this close (relative) to a critical value lies on it.
CRITICAL_MATCH_TOL = 1e-9


def parse_mu_grid(text, *, flag: str = "--mu") -> np.ndarray:
    """The friction grid of ``LO:HI:STEP``, ``LO:HI`` or one value, ascending.

    ``LO:HI`` takes the step :data:`DEFAULT_MU_STEP`, the default grid's (as
    ``solve --mu LO:HI`` is a range, ``sweep --mu LO:HI`` is that range sampled).
    Values are ``LO + k * STEP`` for k = 0, 1, ... up to HI (included when
    the step lands on it), computed in decimal arithmetic from the text as
    written, then each made the float nearest to it: no step accumulates
    float noise, and steps finer than 1e-12 stay distinct.

    Parameters
    ----------
    text : str
        ``"0:1.5:0.01"``, ``"0:1.5"`` (step :data:`DEFAULT_MU_STEP`), or one number.
    flag : str
        Named at the start of error messages.

    Returns
    -------
    ndarray, shape (n,)

    Raises
    ------
    ConfigError
        Not numbers, LO > HI, STEP <= 0, negative friction, or more than
        :data:`MAX_GRID` values.

    Examples
    --------
    >>> parse_mu_grid("0:1:0.25").tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> parse_mu_grid("0:1:0.05")[[4, 10, 19]].tolist()
    [0.2, 0.5, 0.95]
    >>> len(parse_mu_grid("0:1")), parse_mu_grid("0:1")[[0, 30, -1]].tolist()
    (101, [0.0, 0.3, 1.0])
    >>> parse_mu_grid("0.3").tolist()
    [0.3]
    >>> parse_mu_grid("1:0:0.1")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: --mu: expected LO:HI:STEP with LO <= HI, got '1:0:0.1'
    >>> parse_mu_grid("abc")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: --mu: expected LO:HI:STEP or LO:HI (numbers, e.g. 0:1.5:0.01) or a number, got 'abc'
    """
    s = str(text).strip()
    fields = s.split(":")
    try:
        vals = [float(f) for f in fields]
        exact = [Decimal(f.strip()) for f in fields]
    except (ValueError, InvalidOperation):
        vals = None
    if vals is None or len(vals) not in (1, 2, 3):
        raise ConfigError(f"{flag}: expected LO:HI:STEP or LO:HI (numbers, e.g. 0:1.5:0.01) "
                          f"or a number, got {s!r}")
    if not all(math.isfinite(v) for v in vals):
        raise ConfigError(f"{flag}: expected finite numbers, got {s!r}")
    if len(vals) == 1:
        lo = hi = exact[0]
        step = Decimal(1)
    elif len(vals) == 2:
        lo, hi = exact
        step = Decimal(DEFAULT_MU_STEP)
    else:
        lo, hi, step = exact
    if lo < 0:
        raise ConfigError(f"{flag}: expected friction >= 0, got {s!r}")
    if lo > hi:
        raise ConfigError(f"{flag}: expected LO:HI:STEP with LO <= HI, got {s!r}")
    if step <= 0:
        raise ConfigError(f"{flag}: expected LO:HI:STEP with STEP > 0, got {s!r}")
    with localcontext() as ctx:   # exact decimal arithmetic: no float step accumulates
        ctx.prec = GRID_PRECISION
        ratio = (hi - lo) / step
        if not ratio < MAX_GRID:
            raise ConfigError(f"{flag}: expected at most {MAX_GRID} friction values, got "
                              f"{int(ratio) + 1 if ratio < 10 * MAX_GRID else 'more'} from {s!r}")
        n = int(ratio.to_integral_value(rounding=ROUND_FLOOR)) + 1
        values = [float(lo + k * step) for k in range(n)]
    return np.array(values, dtype=float)


def _grid(mu, flag="--mu") -> np.ndarray:
    if isinstance(mu, str):
        return parse_mu_grid(mu, flag=flag)
    g = np.atleast_1d(np.asarray(mu, dtype=float)).ravel()
    if len(g) == 0:
        raise ConfigError(f"{flag}: expected at least one friction value, got none")
    if not np.all(np.isfinite(g)) or np.any(g < 0):
        raise ConfigError(f"{flag}: expected finite friction values >= 0, got {g.tolist()!r:.80}")
    if np.any(np.diff(g) <= 0):
        raise ConfigError(f"{flag}: expected strictly ascending friction values, got {g.tolist()!r:.80}")
    if len(g) > MAX_GRID:
        raise ConfigError(f"{flag}: expected at most {MAX_GRID} friction values, got {len(g)}")
    return g


def _critical_place(mu: float, crit: np.ndarray):
    """(lo, hi, on_critical): the critical-mu interval that contains mu."""
    for c in crit:
        if abs(mu - c) <= CRITICAL_MATCH_TOL * max(1.0, c):
            return float(c), float(c), True
    below = crit[crit < mu]
    above = crit[crit > mu]
    lo = float(below[-1]) if len(below) else 0.0
    hi = float(above[0]) if len(above) else math.inf
    return lo, hi, False
