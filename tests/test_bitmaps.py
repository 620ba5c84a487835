"""The bitmap planner (arcs of cells of shifted funnel bitmaps) against the exact planner.

Checks, in order: the sound cell map against the push function; worked
examples; naive breadth-first searches over every arc of cells (no dominance,
no world frame, no backward chain) on coarse grids; every bundled part
against :func:`feederplan.planning.plan.solve`; every plan re-run by the independent
integrator in ``tests/bruteforce.py``; seeded random polygons.
"""

import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from polygons import random_star_polygon
from shared import BUNDLED_YAML, seed_spec

from feederplan.errors import NoPlanError
from feederplan.geometry.part import make_part
from feederplan.mechanics.friction import Friction
from feederplan.mechanics.funnels import push_function
from feederplan.mechanics.vote import vote_curve
from feederplan.planning.bitmaps import RESOLUTION, BitmapPlan, bitmap_plan, funnel_bitmap
from feederplan.planning.feeder import FeederSpec
from feederplan.planning.solver import solve
from feederplan.readwrite.config import load_part_file
from feederplan.testing.brute import simulate_plan

PARTS = [str(p) for p in BUNDLED_YAML]
FRICTIONS = {"0": Friction(0.0), "0.3": Friction(0.3), "0.2-0.4": Friction(0.2, 0.4)}
HEXAGON = [[np.cos(a), np.sin(a)] for a in np.radians(np.arange(0, 360, 60))]
NO_CAP = dict(max_length=None)


def brute_check(part, plan: BitmapPlan, friction: Friction, n_starts=2000, seed=0, step_deg=0.1):
    """Run the plan's actions with the integrator from many starts at friction values
    across the range; every start must end at plan.final (modulo the period).

    On a curved part the integrator pushes the sampled hull, whose funnel
    breakpoints differ a little from the exact curves': starts within 0.5 deg
    of a breakpoint of the first push (which takes any orientation, with no
    margin) are left out there."""
    if plan.model == "push":
        steps = [{"alpha_deg": np.degrees(a), "delta_deg": np.degrees(d)} for a, d in plan.actions]
    else:
        steps = [{"side": s, "beta_deg": np.degrees(b)} for s, b in plan.actions]
    rng = np.random.default_rng(seed)
    start = (np.arange(n_starts) + rng.uniform(size=n_starts)) * (2 * np.pi / n_starts)
    tol = np.radians(0.1) if part.curved else 1e-6
    P = part.period
    for mu in sorted({friction.mu_lo, 0.5 * (friction.mu_lo + friction.mu_hi), friction.mu_hi}):
        if part.curved:
            th = np.arctan(mu)
            tau = (np.clip(plan.actions[0][1], np.pi / 2 - th, np.pi / 2 + th) if plan.model == "push"
                   else np.pi / 2 + (-th if plan.actions[0][0] == "left" else th))
            off = 0.0 if plan.model == "push" else (
                np.pi - plan.actions[0][1] if plan.actions[0][0] == "left" else plan.actions[0][1])
            b = push_function(vote_curve(part), float(tau)).breakpoints
            d = np.abs(np.mod(start[:, None] - off - b[None, :] + np.pi, 2 * np.pi) - np.pi)
            start = start[d.min(axis=1) > np.radians(0.5)]
        phi, ok = simulate_plan(part.hull, part.com, plan.model, steps, mu, start,
                                step=np.radians(step_deg))
        assert ok.all(), f"mu={mu}: {np.count_nonzero(~ok)} starts rolled or jammed"
        d = np.abs(np.mod(phi - plan.final + 0.5 * P, P) - 0.5 * P)
        assert d.max() <= tol, f"mu={mu}: {np.count_nonzero(d > tol)} of {n_starts} starts missed the final"


# ---------------------------------------------------------------- the cell map

def test_funnel_bitmap_is_the_push_function_on_the_grid():
    part = make_part([[0, 0], [40, 0], [30, 15], [8, 15]])
    vote = vote_curve(part)
    tau = np.radians(97.0)
    n = 720
    fb = funnel_bitmap(vote, tau, n)
    p = push_function(vote, tau)
    h = 2 * np.pi / n
    expected = np.floor(p(fb.phi) / h + 1e-9).astype(int) % n
    assert np.array_equal(fb.target, expected)
    # every target cell holds a stable orientation
    assert set(fb.target) == {int(np.floor(s / h + 1e-9)) % n for s in p.stable}
    # sound: every orientation of a cell (its ends included) ends in [first, last] ...
    x = (np.arange(n)[:, None] + np.linspace(0, 1, 41)[None, :]) * h
    cell = np.floor(p(x) / h + 1e-9).astype(int)
    lifted = cell + n * np.ceil((fb.first[:, None] - cell) / n)   # the lap at or above first
    assert np.all((lifted >= fb.first[:, None]) & (lifted <= fb.last[:, None]))
    # ... and the cells that hold a breakpoint are exactly the ambiguous ones
    holds = np.zeros(n, bool)
    holds[np.floor(p.breakpoints / h).astype(int)] = True
    assert np.array_equal(fb.ambiguous, holds)
    assert np.all(np.diff(fb.first) >= 0) and np.all(np.diff(fb.last) >= 0)   # monotone


def test_a_union_of_taus_covers_each_tau():
    vote = vote_curve(make_part([[0, 0], [40, 0], [30, 15], [8, 15]]))
    taus = np.radians([70.0, 75.0, 80.0])
    u = funnel_bitmap(vote, taus, 360)
    for t in taus:
        one = funnel_bitmap(vote, t, 360)
        assert np.all(u.first <= one.first) and np.all(u.last >= one.last)


def test_a_push_that_rolls_has_no_target(rect):
    fb = funnel_bitmap(vote_curve(rect), np.radians(20), 36)
    assert (fb.target == -1).all() and (fb.first == -1).all()


# ---------------------------------------------------------------- worked examples

def test_rectangle_two_pushes_without_friction_one_with(rect):
    p0 = bitmap_plan(rect, Friction(0.0))
    assert p0.length == 2 and p0.actions[0][0] == 0.0
    assert np.degrees(p0.final) % 180 in (0.0, 90.0)
    p1 = bitmap_plan(rect, Friction(0.6))
    assert p1.length == 1
    # above mu = 0.5 a push outside the cone rolls the rectangle onto a long edge
    assert np.degrees(p1.final) % 180 == pytest.approx(0.0, abs=1e-9)
    assert p1.final_cell == 0 and p1.resolution == pytest.approx(RESOLUTION)
    for plan, mu in ((p0, 0.0), (p1, 0.6)):
        brute_check(rect, plan, Friction(mu))


def test_hexagon_one_push():
    hexa = make_part(HEXAGON)
    for model in ("push", "conveyor"):
        p = bitmap_plan(hexa, Friction(0.0), FeederSpec(model))
        assert p.length == 1
        brute_check(hexa, p, Friction(0.0))


def test_a_cap_that_cuts_and_no_cap(rect):
    with pytest.raises(NoPlanError, match="no plan of at most 1 pushes"):
        bitmap_plan(rect, Friction(0.0), FeederSpec(max_length=1))
    with pytest.raises(NoPlanError, match="no plan of at most 1 fences"):
        bitmap_plan(rect, Friction(0.0), FeederSpec("conveyor", max_length=1))
    assert bitmap_plan(rect, Friction(0.0), FeederSpec(**NO_CAP)).length == 2


def test_no_plan_is_a_proof_on_the_grid():
    # one fence angle only (10 deg): every shift is pi - 20 deg, and the trapezoid
    # cannot be oriented by alternating fences at that shift
    part = make_part([[0, 0], [40, 0], [30, 15], [8, 15]])
    spec = FeederSpec("conveyor", beta_range=(np.radians(10.0), np.radians(10.2)), **NO_CAP)
    with pytest.raises(NoPlanError, match=r"no plan exists on a grid of 0.5 deg: after \d+ fences no new arc"):
        bitmap_plan(part, Friction(0.0), spec)


def test_every_push_rolls(rect):
    spec = FeederSpec(delta_range=(np.radians(5), np.radians(20)))
    with pytest.raises(NoPlanError, match="friction-proof"):
        bitmap_plan(rect, Friction(0.0), spec)


# ---------------------------------------------------------------- naive arc searches

def _naive_maps(part, taus, n):
    vote = vote_curve(part)
    fbs = [funnel_bitmap(vote, t, n) for t in taus]
    stab = [np.floor(push_function(vote, t).stable / (2 * np.pi / n) + 1e-12).astype(int) for t in taus]
    return fbs, stab


def _naive_image(fb, a, c, n):
    b = a + c - 1
    return fb.first[a % n] + n * (a // n), fb.last[b % n] + n * (b // n)


def _naive_single(stab, lo, hi, n):
    return sum(int(((stab + n * q >= lo) & (stab + n * q <= hi)).sum()) for q in (-1, 0, 1, 2)) == 1


def _naive_first(stab, n):
    c = np.unique(stab % n)
    g = np.diff(np.append(c, c[0] + n))
    i = int(np.argmax(g))
    return int(c[(i + 1) % len(c)]), int(n - g[i] + 1)


def _naive_gaps(stab, n):
    """The arc of cells holding every stable cell that opens at each gap."""
    c = np.unique(stab % n)
    g = np.diff(np.append(c, c[0] + n))
    return [(int(c[(i + 1) % len(c)]), int(n - g[i] + 1)) for i in range(len(c))]


def naive_push(part, deltas, n, depth_max=12):
    """Breadth-first over every arc (start, count) of the full circle, every shift."""
    fbs, stabs = _naive_maps(part, deltas, n)
    level = {_naive_first(s, n) for s in stabs}
    if any(len(s) == 1 for s in stabs):
        return 1
    seen = set(level)
    for depth in range(1, depth_max):
        nxt = set()
        for a, c in level:
            for fb, stab in zip(fbs, stabs):
                for shift in range(n):
                    lo, hi = _naive_image(fb, a + shift, c, n)
                    if _naive_single(stab, lo, hi, n):
                        return depth + 1
                    s = (lo % n, min(hi - lo + 1, n))
                    if s not in seen:
                        seen.add(s)
                        nxt.add(s)
        level = nxt
    return None


def naive_conveyor(part, mu, n, betas_deg=(10, 75), depth_max=12):
    """Breadth-first over (arc relative to the last fence, side, beta index), no merging."""
    th = np.arctan(mu)
    fbs, stabs = _naive_maps(part, [np.pi / 2 - th, np.pi / 2 + th], n)
    h = 2 * np.pi / n
    jb = np.arange(int(np.ceil(np.radians(betas_deg[0]) / h - 1e-9)),
                   int(np.floor(np.radians(betas_deg[1]) / h + 1e-9)) + 1)

    def off(side, j):
        return (n // 2 - j) if side == 0 else j

    if any(len(s) == 1 for s in stabs):
        return 1
    level = {(*arc, s, j) for s in (0, 1) for arc in _naive_gaps(stabs[s], n) for j in jb}
    seen = set(level)
    for depth in range(1, depth_max):
        nxt = set()
        for a, c, s, j in level:
            s2 = 1 - s
            for j2 in jb:
                r = (a + off(s, j) - off(s2, j2)) % n
                lo, hi = _naive_image(fbs[s2], r, c, n)
                if _naive_single(stabs[s2], lo, hi, n):
                    return depth + 1
                t = (lo % n, min(hi - lo + 1, n), s2, j2)
                if t not in seen:
                    seen.add(t)
                    nxt.add(t)
        level = nxt
    return None


@pytest.mark.parametrize("name", ["trapezoid", "right-triangle", "l-bracket", "thin-l"])
def test_the_fast_searches_match_naive_arc_searches_on_coarse_grids(bundled_part, name):
    part = bundled_part(name)
    assert part.symmetry == 1
    res = np.radians(10.0)
    n = 36
    assert bitmap_plan(part, Friction(0.0), FeederSpec(**NO_CAP), resolution=res).length == \
        naive_push(part, [np.pi / 2], n)
    for mu in (0.0, 0.3):
        assert bitmap_plan(part, Friction(mu), FeederSpec("conveyor", **NO_CAP), resolution=res).length == \
            naive_conveyor(part, mu, n)


# ---------------------------------------------------------------- against the exact planner

@pytest.mark.parametrize("path", PARTS, ids=[os.path.basename(p)[:-5] for p in PARTS])
@pytest.mark.parametrize("model", ["push", "conveyor"])
@pytest.mark.parametrize("fr", list(FRICTIONS), ids=list(FRICTIONS))
def test_bitmap_and_exact_planners_agree_on_bundled_parts(path, model, fr):
    part = load_part_file(path).part
    exact = solve(part, FRICTIONS[fr], seed_spec(model), n_starts=1000)
    grid = bitmap_plan(part, FRICTIONS[fr], FeederSpec(model, **NO_CAP))
    assert grid.length == exact.length
    brute_check(part, grid, FRICTIONS[fr], n_starts=1000)


def test_fences_need_every_gap_of_the_first_stable_set(bundled_part):
    """The trapezoid's 4 fences collapse the arc that opens at a gap other than the largest.

    After the first fence the part is at one of 4 stable orientations; the
    arc that covers them leaving the largest gap open meets all 4 funnels of
    every second fence, but the arc that opens at another gap does not. The
    bitmap planner tries every gap (as the exact planner does) and finds 4.
    """
    part = bundled_part("trapezoid")
    exact = solve(part, Friction(0.0), seed_spec("conveyor"), n_starts=1000)
    assert exact.length == 4 and exact.margin > np.radians(2.0)
    assert len(exact.steps[0].orientations) == 4
    assert bitmap_plan(part, Friction(0.0), FeederSpec("conveyor", **NO_CAP)).length == 4


@settings(derandomize=True, max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(5, 12), mu=st.sampled_from([0.0, 0.3]))
def test_bitmap_never_beats_the_exact_planner_on_random_polygons(seed, n, mu):
    part = make_part(random_star_polygon(n, seed) * 10)
    for model in ("push", "conveyor"):
        try:
            exact = solve(part, Friction(mu), seed_spec(model), n_starts=500)
        except NoPlanError:
            with pytest.raises(NoPlanError):
                bitmap_plan(part, Friction(mu), FeederSpec(model, **NO_CAP))
            continue
        grid = bitmap_plan(part, Friction(mu), FeederSpec(model, **NO_CAP))
        # sound: the grid cannot beat the optimum, and its plans are true plans
        assert grid.length >= exact.length
        if model == "push" and (exact.length == 1 or exact.margin > 4 * RESOLUTION):
            # free pushes: arcs lose nothing; only margins below the grid cost a push
            assert grid.length == exact.length
        brute_check(part, grid, Friction(mu), n_starts=500, step_deg=0.25)


def test_a_200_vertex_polygon_gets_a_plan_without_a_cap():
    part = make_part(random_star_polygon(200, 1) * 10)
    for model in ("push", "conveyor"):
        for mu in (0.0, 0.3):
            p = bitmap_plan(part, Friction(mu), FeederSpec(model, **NO_CAP))
            assert p.length >= 1 and len(p.actions) == p.length
    p = bitmap_plan(part, Friction(0.0), FeederSpec(**NO_CAP))
    assert p.length == 12           # longer than the old default cap of 10
    brute_check(part, p, Friction(0.0), n_starts=500)


@pytest.mark.parametrize("name", ["l-bracket", "trapezoid"])
def test_fences_on_any_side_are_never_longer_than_alternating_ones(bundled_part, name):
    part = bundled_part(name)
    alt = bitmap_plan(part, Friction(0.3), FeederSpec("conveyor", **NO_CAP))
    free = bitmap_plan(part, Friction(0.3), FeederSpec("conveyor", alternate=False, **NO_CAP))
    sides = [s for s, _ in alt.actions]
    assert all(a != b for a, b in zip(sides, sides[1:]))
    assert free.length <= alt.length
    brute_check(part, free, Friction(0.3), n_starts=1000)
