"""planning/classes.py: a push's step map for a whole tolerance class, held against its parts.

For parts on the class's boundary (:func:`feederplan.testing.boundary_members`), each part's own push
function (the independent exact one of :mod:`feederplan.testing.adversary`) must end every
orientation of a free cell of the class's map between the cell's two outcomes, on a rest of the map
give or take that rest's pad.
"""

import math

import numpy as np
import pytest
from polygons import random_star_polygon

import feederplan as fp
from feederplan.geometry.tolerance import tolerant_part
from feederplan.planning.classes import class_step_map
from feederplan.testing import boundary_members
from feederplan.testing.adversary import _PushFn

TWO_PI = 2 * np.pi


def _circ(a, b, period):
    d = np.mod(np.asarray(a) - np.asarray(b), period)
    return np.minimum(d, period - d)


def _check(drawn, e, ec, t0, t1, seed, n_members=16):
    tp = tolerant_part(drawn, fp.Tolerance(e, ec))
    m = class_step_map(fp.vote_curve(tp.part), tp.part.period, t0, t1, tp.bounds)
    if m is None:
        return 0
    P = m.period
    rng = np.random.default_rng(seed)
    checked = 0
    for member in boundary_members(drawn.outline, drawn.com, e, ec, rng, n_members):
        for tau in sorted({t0, t1, 0.5 * (t0 + t1)}):
            f = _PushFn(member.hull(), member.com, tau)
            if f.rolls:
                pytest.fail("the map says no part rolls, but one does")
            for c in range(m.n_cells):
                xs = np.linspace(m.lo[c], m.hi[c], 7)[1:-1]
                out, _ = f.outcome(xs, xs)
                assert np.all(np.isfinite(out))
                low, high = m.outcomes[c]
                # lifted next to the cell: the part's rest lies between the bounds, give or take pads
                lifted = out + TWO_PI * np.round((np.asarray(xs) - out) / TWO_PI)
                lifted = lifted + TWO_PI * np.round((0.5 * (low + high) - lifted) / TWO_PI)
                lo_pad, hi_pad = m.pad_of([low])[0], m.pad_of([high])[0]
                k = np.round((lifted - 0.5 * (low + high)) / P)     # symmetric copies of the rests
                lifted = lifted - k * P
                assert np.all(lifted >= low - lo_pad - 1e-9) and np.all(lifted <= high + hi_pad + 1e-9), (c, out)
                near = np.min(_circ(np.mod(out, P)[:, None], m.values[None, :], P), axis=1)
                assert np.all(near <= np.max(m.pads) + 1e-9)
                checked += len(xs)
    return checked


@pytest.mark.parametrize("mu", [0.0, 0.25, 0.6])
def test_the_L_parts_end_where_the_class_map_says(mu):
    L = fp.make_part([[0, 0], [3, 0], [3, 1], [1, 1], [1, 2], [0, 2]])
    theta = math.atan(mu)
    for tau in np.linspace(0.5 * np.pi - theta, 0.5 * np.pi + theta, 5):
        _check(L, 0.02, 0.01, float(tau), float(tau), 7)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("relative", [1e-3, 5e-3])
def test_random_parts_end_where_the_class_map_says(seed, relative):
    part = fp.make_part(random_star_polygon(8 + 2 * seed, 500 + seed))
    e = relative * part.size
    n = 0
    for t0, t1 in ((0.5 * np.pi, 0.5 * np.pi), (1.3, 1.3), (1.8, 1.8), (1.2, 1.4)):
        n += _check(part, e, e, t0, t1, seed)
    assert n > 0


def test_a_friction_range_is_the_union_over_it():
    """Over tau in [t0, t1] every part at every tau of the range ends within the map's bounds."""
    rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    assert _check(rect, 0.01, 0.01, 0.5 * np.pi - 0.3, 0.5 * np.pi - 0.1, 3) > 0


def test_a_push_that_may_roll_a_part_has_no_map():
    """The rectangle pushed below its smallest psi rolls: no map, for the class as for the drawing."""
    rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    tp = tolerant_part(rect, fp.Tolerance(0.01, 0.01))
    assert class_step_map(fp.vote_curve(tp.part), tp.part.period, 0.3, 0.3, tp.bounds) is None
