"""The array fence search against feederplan 0.2's interval-by-interval search (tests/fence_reference.py).

Same lengths everywhere; margins equal within 2e-4 rad (the reference's
bisection bracket) and never smaller. Bundled parts as drawn and as
tolerance classes, seeded random convex and concave polygons, a minimum
margin, fences on one side only.
"""

from __future__ import annotations

import numpy as np
import polygons
import pytest
import shared
from fence_reference import reference_fence_plan
from hypothesis import given, settings
from hypothesis import strategies as st

from feederplan.errors import NoPlanError
from feederplan.geometry.part import make_part
from feederplan.geometry.tolerance import default_tolerance, tolerant_part
from feederplan.mechanics.friction import Friction
from feederplan.mechanics.vote import vote_curve
from feederplan.planning.feeder import FeederSpec
from feederplan.planning.fences import fence_plan
from feederplan.planning.intervals import difference, intersect, keyed, union
from feederplan.planning.registry import CONVEYOR

#: The reference's bisection stops when its bracket is this narrow.
REFERENCE_BRACKET = 2e-4
#: The fast search's bracket (tolerances.MARGIN_TOL) and rounding: it may be this much below the reference.
BELOW = 1e-7

FRICTIONS = [Friction(0.0), Friction(0.3), Friction(0.2, 0.4)]


def _sides(part, friction, *, tolerant=False, alternate=True, min_margin=0.0):
    spec = FeederSpec("conveyor", min_margin=min_margin, alternate=alternate)
    spec, _ = CONVEYOR.prepare(spec, friction, part)
    bounds = None
    if tolerant:
        tp = tolerant_part(part, default_tolerance(part))
        part, bounds = tp.part, (None if tp.bounds.exact else tp.bounds)
    return CONVEYOR._sides(part, vote_curve(part), friction, spec, bounds), spec


def _compare(sides, spec, label):
    want = reference_fence_plan(sides, alternate=spec.alternate, min_margin=spec.min_margin)
    try:
        got = fence_plan(sides, alternate=spec.alternate, min_margin=spec.min_margin)
    except NoPlanError as err:
        assert want is None, f"{label}: no design ({err.reason}), the reference has {want}"
        return None
    assert want is not None, f"{label}: a design of {got.length} fences, the reference has none"
    length, margin = want
    assert got.length == length, f"{label}: {got.length} fences, the reference {length}"
    if length > 1:
        assert got.margin >= margin - BELOW, f"{label}: margin {got.margin} below the reference's {margin}"
        assert got.margin <= margin + REFERENCE_BRACKET, f"{label}: margin {got.margin}, reference {margin}"
    return got


@pytest.mark.parametrize("path", shared.BUNDLED_YAML, ids=lambda p: p.stem)
@pytest.mark.parametrize("tolerant", [False, True], ids=["exact", "class"])
def test_bundled_parts_match_the_reference(path, tolerant):
    part = shared.bundled_part(path.stem)
    found = 0
    for friction in FRICTIONS:
        sides, spec = _sides(part, friction, tolerant=tolerant)
        found += _compare(sides, spec, f"{path.stem} mu={friction}") is not None
    assert found or path.stem in ("hexagon",), f"{path.stem}: no design at any friction"


@settings(**shared.SEEDED, max_examples=40)
@given(kind=st.sampled_from(["convex", "star"]), n=st.integers(5, 30), seed=st.integers(0, 2**31 - 1))
def test_random_polygons_match_the_reference(kind, n, seed):
    part = make_part(polygons.random_polygon(n, seed, kind))
    for friction in FRICTIONS:
        sides, spec = _sides(part, friction)
        _compare(sides, spec, f"{kind} n={n} seed={seed} mu={friction}")


def test_a_minimum_margin_and_one_side_match_the_reference(bundled_part):
    part = bundled_part("l-bracket")
    for kw in (dict(min_margin=np.radians(5.0)), dict(alternate=False), dict(min_margin=np.radians(30.0))):
        sides, spec = _sides(part, Friction(0.3), **kw)
        _compare(sides, spec, f"l-bracket {kw}")


def test_a_fixed_fence_angle_is_searched_as_points(bundled_part):
    # beta_deg: [30, 30]: every offset interval is one point
    part = bundled_part("right-triangle")
    spec = FeederSpec("conveyor", beta_range=(np.radians(30.0), np.radians(30.0)))
    spec, _ = CONVEYOR.prepare(spec, Friction(0.3), part)
    sides = CONVEYOR._sides(part, vote_curve(part), Friction(0.3), spec, None)
    _compare(sides, spec, "fixed beta")


def test_the_design_is_proved_and_its_margin_is_its_own(bundled_part):
    # the margin reported is the smallest distance of a shift from its cell's ends
    part = bundled_part("l-bracket")
    sides, spec = _sides(part, Friction(0.3))
    plan = fence_plan(sides)
    inner = [min(s.alpha - s.alpha_cell[0], s.alpha_cell[1] - s.alpha) for s in plan.steps[1:]]
    assert plan.margin == pytest.approx(min(inner), abs=1e-12)
    assert len(plan.steps[-1].orientations) == 1


# ---------------------------------------------------------------------------
# the interval sets against Python sets of sample points
# ---------------------------------------------------------------------------

def _random_set(rng, keys=4, per=5):
    k, lo, hi = [], [], []
    for key in range(keys):
        for _ in range(rng.integers(0, per)):
            a = rng.uniform(0, 3.0)
            k.append(key)
            lo.append(a)
            hi.append(min(np.pi, a + rng.uniform(0, 0.6)))
    return keyed(k, lo, hi)


def _members(s, key, x):
    return np.array([np.any((s.key == key) & (s.lo <= v) & (v <= s.hi)) for v in x])


@pytest.mark.parametrize("seed", range(20))
def test_interval_operations_agree_with_membership(seed):
    rng = np.random.default_rng(seed)
    a, b = _random_set(rng), _random_set(rng)
    ua, ub = union(a), union(b)
    x = rng.uniform(0, np.pi, 400)
    d = difference(ua, ub)
    s, i, j = intersect(ua, ub)
    for key in range(4):
        ina, inb = _members(a, key, x), _members(b, key, x)
        assert np.array_equal(_members(ua, key, x), ina)
        # the difference and the intersection, away from the ends (which are in both or neither)
        ends = np.concatenate([a.lo, a.hi, b.lo, b.hi])
        away = np.min(np.abs(x[:, None] - ends[None, :]), axis=1) > 1e-6
        assert np.array_equal(_members(d, key, x)[away], (ina & ~inb)[away])
        assert np.array_equal(_members(s, key, x)[away], (ina & inb)[away])
    # normal form: sorted by (key, lo), disjoint per key
    for u in (ua, ub, d, s):
        same = u.key[1:] == u.key[:-1]
        assert np.all(u.key[1:] >= u.key[:-1])
        assert np.all(u.lo[1:][same] > u.hi[:-1][same])
    assert np.all(ua.key[i] == ub.key[j])
