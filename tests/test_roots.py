"""Brent's method (feederplan.mechanics.roots) against scipy's brentq: the same roots, bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from feederplan.mechanics.roots import brent


@pytest.mark.parametrize("seed", range(5))
def test_brent_finds_brentqs_roots(seed):
    rng = np.random.default_rng(seed)
    checked = 0
    for _ in range(300):
        c = rng.normal(size=3)

        def f(x, c=c):
            return math.sin(3.0 * x + c[0]) + c[1] * x ** 3 + c[2]

        xs = np.linspace(-2.0, 2.0, 40)
        v = [f(x) for x in xs]
        for j in range(39):
            if v[j] * v[j + 1] < 0:
                for xtol in (1e-12, 1e-6):
                    assert brent(f, xs[j], xs[j + 1], xtol=xtol) == brentq(f, xs[j], xs[j + 1], xtol=xtol)
                    # known end values are not evaluated again, and change nothing
                    assert brent(f, xs[j], xs[j + 1], xtol=xtol, fa=v[j], fb=v[j + 1]) == \
                        brentq(f, xs[j], xs[j + 1], xtol=xtol)
                checked += 1
    assert checked > 100


def test_brent_ends_and_errors():
    assert brent(lambda x: x, 0.0, 1.0) == 0.0
    assert brent(lambda x: x - 1.0, 0.0, 1.0) == 1.0
    with pytest.raises(ValueError, match="different signs"):
        brent(lambda x: x * x + 1.0, -1.0, 1.0)
    calls = []

    def f(x):
        calls.append(x)
        return x - 0.3

    brent(f, 0.0, 1.0, fa=-0.3, fb=0.7)
    assert 0.0 not in calls and 1.0 not in calls
