"""Tests for feederplan.mechanics.squeeze: diameter, squeeze and push-grasp functions.

Worked examples with answers by hand first, then a brute force that shares
no code with the fast path (it rotates the outline's points in tiny steps
and walks downhill on the sampled width), then seeded hypothesis properties.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from polygons import random_part
from shared import SEEDED, bundled_part, rect_part

from feederplan.geometry.part import make_part
from feederplan.mechanics.diameter import DiameterFunction, diameter_function
from feederplan.mechanics.funnels import PushFunction, push_function
from feederplan.mechanics.squeeze import (
    SqueezeFunction,
    diameter_curve,
    push_grasp_function,
    squeeze_function,
)
from feederplan.mechanics.vote import vote_curve
from feederplan.readwrite.config import part_file_from_mapping
from feederplan.testing.brute import BruteSqueeze, rest_orientation

TWO_PI = 2 * np.pi
SQUARE = make_part([[0, 0], [1, 0], [1, 1], [0, 1]], name="square")
TRI345 = make_part([[0, 0], [4, 0], [0, 3]], name="3-4-5")
HEXAGON = make_part([[np.cos(a), np.sin(a)] for a in np.arange(6) * np.pi / 3], name="hexagon")
#: Brute-force grid step (radians) and the tolerance of its answers.
GRID = np.radians(0.005)
BRUTE_TOL = 3 * GRID
#: The brute force's part stalls where d falls by less than this (times its size) per radian.
STALL = 2 * GRID


def deg(x):
    return np.degrees(np.asarray(x, dtype=float))


def circ(a, b, period=TWO_PI):
    d = np.mod(np.asarray(a) - np.asarray(b), period)
    return np.minimum(d, period - d)


# --------------------------------------------------------------------------
# brute force (no feederplan code: points, sin/cos, max - min, walk downhill)


# --------------------------------------------------------------------------
# worked examples


def test_rectangle_by_hand(rect):
    """2 x 1: d = 2 |sin phi| + |cos phi|; minima 1 (0, 180) and 2 (90, 270),
    maxima sqrt 5 at atan 2 = 63.43 deg and its mirror images."""
    phi = np.radians([0, 30, 90, 150, 200])
    assert diameter_function(rect, phi) == pytest.approx(
        2 * np.abs(np.sin(phi)) + np.abs(np.cos(phi)), abs=1e-12)
    s = squeeze_function(rect)
    a = np.arctan(2.0)
    assert s.breakpoints == pytest.approx([a, np.pi - a, np.pi + a, TWO_PI - a], abs=1e-12)
    assert s.stable == pytest.approx([np.pi / 2, np.pi, 1.5 * np.pi, 0.0], abs=1e-12)
    assert s.widths == pytest.approx([2, 1, 2, 1], abs=1e-12)
    assert [o.width for o in s.orientations] == pytest.approx([np.pi - 2 * a, 2 * a] * 2, abs=1e-12)
    assert isinstance(s, PushFunction) and s.action == "squeeze" and s.period == np.pi
    assert math.isnan(s.tau) and not s.rolls and not s.translates
    # long edges flush: jaws on the edge midpoints (1, 0) and (1, 1)
    o = s.orientations[3]
    assert o.phi == 0.0 and o.funnel == pytest.approx((-a, a))
    assert o.contact == pytest.approx([1.0, 0.0]) and o.edge == pytest.approx(np.array([[0, 0], [2, 0]]))
    assert s.contacts[3] == pytest.approx(np.array([[1.0, 0.0], [1.0, 1.0]]))
    assert s.jaw_edges[3][1] == pytest.approx(np.array([[0, 1], [2, 1]]))      # top edge, left to right
    # at 180 deg the jaws have swapped
    assert s.contacts[1] == pytest.approx(np.array([[1.0, 1.0], [1.0, 0.0]]))


def test_rectangle_two_step_squeeze_plan(rect):
    """Squeeze, turn the gripper by 45 deg, squeeze: a long edge flush (0 or 180 deg)."""
    s = squeeze_function(rect)
    start = np.linspace(0, TWO_PI, 3601)[:-1]
    start = start[s.margin(start) > 1e-6]
    first = s(start)
    assert set(np.round(deg(first), 9) % 360) == {0.0, 90.0, 180.0, 270.0}
    final = s(first + np.pi / 4)
    assert np.all(circ(final, 0.0, rect.period) < 1e-12)
    # a single squeeze does not do it
    assert np.ptp(np.mod(first, rect.period)) > 1


def test_square_and_hexagon():
    s = squeeze_function(SQUARE)
    assert deg(s.breakpoints) == pytest.approx([45, 135, 225, 315], abs=1e-9)
    assert deg(s.stable) == pytest.approx([90, 180, 270, 0], abs=1e-9)
    assert diameter_function(SQUARE, np.pi / 4) == pytest.approx(np.sqrt(2))
    h = squeeze_function(HEXAGON)
    # width sqrt 3 across flats (edges flush at 0, 60, ...), 2 across corners (30, 90, ...)
    assert deg(h.breakpoints) == pytest.approx([30, 90, 150, 210, 270, 330], abs=1e-9)
    assert np.sort(deg(h.stable) % 360) == pytest.approx([0, 60, 120, 180, 240, 300], abs=1e-9)
    assert h.widths == pytest.approx([np.sqrt(3)] * 6)
    assert diameter_function(HEXAGON, np.radians(30)) == pytest.approx(2.0)


def test_right_triangle_ties_at_the_right_angle():
    """3-4-5: a flush leg puts the right angle's vertex under the opposite corner
    (a stationary point on the knot). Goldberg: d is monotone through it, so only
    the hypotenuse (altitude 2.4) is stable; maxima 5 (hypotenuse across)."""
    g = squeeze_function(TRI345, ties="goldberg")
    hyp = np.mod(-np.arctan2(3, -4), TWO_PI)          # 216.87 deg
    assert np.sort(g.stable) == pytest.approx(np.sort(np.mod([hyp, hyp - np.pi], TWO_PI)), abs=1e-12)
    assert g.widths == pytest.approx([2.4, 2.4])
    assert np.sort(g.breakpoints) == pytest.approx(np.sort(np.mod([hyp + np.pi / 2, hyp - np.pi / 2], TWO_PI)))
    assert diameter_function(TRI345, g.breakpoints) == pytest.approx([5.0, 5.0])
    assert diameter_function(TRI345, [0.0, np.pi / 2]) == pytest.approx([3.0, 4.0])


def test_right_triangle_stalls_on_its_legs(rect):
    """Real jaws stall where d stops falling at first order: on a leg reached
    from its falling side. The base (0 deg) is reached from below 0: funnel
    (-53.13, 0]; the long leg (90 deg) from above: [90, 126.87)."""
    s = squeeze_function(TRI345)
    a = np.degrees(np.arctan2(3, 4))                  # 36.87
    assert deg(s.breakpoints) == pytest.approx([0, 90, 90 + a, 180, 270, 270 + a], abs=1e-9)
    assert deg(s.stable) == pytest.approx([a, 90, 180, 180 + a, 270, 0], abs=1e-9)
    funnels = [tuple(deg(o.funnel)) for o in s.orientations]
    assert funnels[5] == pytest.approx((a - 90, 0.0), abs=1e-9)        # ends on its orientation
    assert funnels[1] == pytest.approx((90.0, 90 + a), abs=1e-9)       # starts on it
    assert s(np.radians([-20.0, 20.0, 100.0, 60.0])) == pytest.approx(np.radians([0.0, a, 90.0, a]))
    assert squeeze_function(TRI345, ties="goldberg")(np.radians([-20.0])) == pytest.approx(np.radians([a]))
    assert s.fragile.tolist() == [False, True, True, False, True, True]
    assert not squeeze_function(TRI345, ties="goldberg").fragile.any() and not squeeze_function(rect).fragile.any()


def test_l_bracket_stalls_on_its_hull_diagonal(bundled_part):
    """The L-bracket's hull edge (30, 10)-(10, 20) has the corner (0, 0) exactly
    above its end (10, 20): a tie at 206.57 deg (and 26.57)."""
    part = bundled_part("l-bracket")
    t = np.mod(-np.arctan2(10, -20), TWO_PI)
    s, g = squeeze_function(part), squeeze_function(part, ties="goldberg")
    assert np.isin(np.round(np.mod([t, t - np.pi], TWO_PI), 9), np.round(s.stable, 9)).all()
    assert not np.isin(np.round(np.mod([t, t - np.pi], TWO_PI), 9), np.round(g.stable, 9)).any()
    assert s(np.array([t + 0.3])) == pytest.approx([t])
    assert g(np.array([t + 0.3])) == pytest.approx([np.pi])
    # a push that lays the diagonal on the pushing jaw leaves the part on the tie
    pg = push_grasp_function(part, np.pi / 2)
    on_tie = np.abs(np.mod(pg.push.stable - t + np.pi, TWO_PI) - np.pi) < 1e-9
    assert on_tie.any()
    assert pg(pg.push.stable[on_tie]) == pytest.approx([t] * int(on_tie.sum()))
    assert pg.fragile[np.abs(np.mod(pg.stable - t + np.pi, TWO_PI) - np.pi) < 1e-9].all()
    assert pg.fragile.sum() == 1


def test_ties_must_be_named(rect):
    with pytest.raises(ValueError, match="ties: expected one of stall, goldberg, got 'sticky'"):
        squeeze_function(rect, ties="sticky")


def test_acute_triangle_every_edge_is_stable():
    tri = make_part([[0, 0], [4, 0], [1.5, 3]])
    s = squeeze_function(tri)
    assert len(s.stable) == 6
    # at each flush edge the width is the altitude on it: 2 area / edge length
    area = 6.0
    lengths = sorted([4.0, np.hypot(2.5, 3), np.hypot(1.5, 3)])
    assert sorted(set(np.round(s.widths, 9))) == pytest.approx(sorted(2 * area / L for L in lengths))


def test_constant_width_disc_translates():
    disc = part_file_from_mapping({"name": "disc", "outline": {"svg": "M 10 0 A 10 10 0 0 1 -10 0 "
                                                                      "A 10 10 0 0 1 10 0 Z"}}, where="x").part
    s = squeeze_function(disc)
    assert s.translates and not s.rolls and len(s.breakpoints) == 0
    assert s(np.array([0.3, 2.0])) == pytest.approx([0.3, 2.0])
    assert s.jaws(np.array([0.3])).shape == (1, 2, 2)


def test_ellipse_refined_on_the_exact_curve():
    ell = part_file_from_mapping({"name": "ellipse", "outline": {"svg": "M 20 0 A 20 10 0 0 1 -20 0 "
                                                                         "A 20 10 0 0 1 20 0 Z"}}, where="x").part
    s = squeeze_function(ell)
    # minor axis (20) across the jaws at 0 and 180 deg, major axis (40) at 90 and 270
    assert np.sort(circ(s.stable, 0.0, np.pi)) == pytest.approx([0, 0], abs=1e-9)
    assert np.sort(s.breakpoints) == pytest.approx([np.pi / 2, 1.5 * np.pi], abs=1e-9)
    assert s.widths == pytest.approx([20, 20], abs=1e-6)
    assert all(o.edge is None for o in s.orientations)
    for c in s.contacts:     # the jaws touch the ends of the minor axis
        assert np.sort(np.abs(c[:, 1])) == pytest.approx([10, 10], abs=1e-6)


def test_rounded_rectangle_maxima_across_the_corner_arcs(bundled_part):
    """60 x 30 with radius-10 corners: the widest orientation puts the arc centres
    (10, 10) and (50, 20) on one vertical line: phi = 90 - atan(10/40) = 75.96 deg."""
    part = bundled_part("rounded-rectangle")
    s = squeeze_function(part)
    x = np.pi / 2 - np.arctan2(10, 40)
    assert np.sort(s.breakpoints) == pytest.approx(np.sort(np.mod([x, np.pi - x, np.pi + x, -x], TWO_PI)),
                                                   abs=1e-9)
    assert deg(s.stable) == pytest.approx([90, 180, 270, 0], abs=1e-9)
    assert all(o.edge is not None for o in s.orientations)      # real flat sides
    assert diameter_function(part, s.breakpoints) == pytest.approx([np.hypot(40, 10) + 20] * 4, rel=1e-5)


def test_diameter_curve_for_pictures():
    rect = rect_part(name="rectangle")        # in mm, make_part's default units
    dc = diameter_curve(rect)
    assert isinstance(dc, DiameterFunction) and dc.units == "mm" and dc.name == "rectangle"
    assert np.all(np.diff(dc.phi) > 0) and dc.phi[0] == 0.0 and dc.phi[-1] < TWO_PI
    assert np.isin(dc.maxima, dc.phi).all() and np.isin(dc.minima, dc.phi).all()
    assert dc.d == pytest.approx(diameter_function(rect, dc.phi))
    assert dc.at(np.arctan(2.0)) == pytest.approx(np.sqrt(5))


# --------------------------------------------------------------------------
# brute force


def check_against_brute_force(part, s, starts, stall=True):
    brute = BruteSqueeze(part.outline, stall=stall)
    far = s.margin(starts) > np.radians(0.1)
    assert far.mean() > 0.5
    got = s(starts[far])
    want = brute(starts[far])
    err = circ(got, want)
    assert err.max() < BRUTE_TOL, (deg(starts[far][np.argmax(err)]), deg(got[np.argmax(err)]),
                                   deg(want[np.argmax(err)]))


@pytest.mark.parametrize("part", [rect_part(name="rectangle"), SQUARE, TRI345, HEXAGON,
                                  make_part([[0, 0], [4, 0], [1.5, 3]]),
                                  bundled_part("thin-l"),
                                  bundled_part("l-bracket"),
                                  bundled_part("trapezoid")],
                         ids=lambda p: p.name)
@pytest.mark.parametrize("ties", ["stall", "goldberg"])
def test_squeeze_matches_brute_force(part, ties):
    starts = np.random.default_rng(1).uniform(0, TWO_PI, 3000)
    check_against_brute_force(part, squeeze_function(part, ties=ties), starts, stall=ties == "stall")


def test_curved_squeeze_matches_brute_force(bundled_part):
    part = bundled_part("svg-cam")
    starts = np.random.default_rng(2).uniform(0, TWO_PI, 2000)
    check_against_brute_force(part, squeeze_function(part), starts, stall=False)


@settings(max_examples=40, **SEEDED)
@given(st.integers(0, 2**32 - 1))
def test_squeeze_matches_brute_force_random(seed):
    part, rng = random_part(seed)
    s = squeeze_function(part)
    check_against_brute_force(part, s, rng.uniform(0, TWO_PI, 2000))
    # random polygons have no ties: both models agree
    g = squeeze_function(part, ties="goldberg")
    assert np.array_equal(s.breakpoints, g.breakpoints) and np.array_equal(s.stable, g.stable)


# --------------------------------------------------------------------------
# properties


@settings(max_examples=100, **SEEDED)
@given(st.integers(0, 2**32 - 1))
def test_squeeze_properties_random(seed):
    part, rng = random_part(seed)
    s = squeeze_function(part)
    m = len(s.breakpoints)
    assert m >= 2 and m % 2 == 0 and len(s.stable) == m == len(s.orientations) == len(s.contacts)
    assert np.all(np.diff(s.breakpoints) > 0) and s.breakpoints[0] >= 0 and s.breakpoints[-1] < TWO_PI
    # period pi
    x = rng.uniform(0, TWO_PI, 500)
    x = x[s.margin(x) > 1e-9]
    assert circ(s(x + np.pi), s(x) + np.pi).max() < 1e-12
    # every stable orientation a local minimum of d in its funnel, every breakpoint a maximum
    eps = 1e-6
    d0 = diameter_function(part, s.stable)
    assert np.all(diameter_function(part, s.stable - eps) > d0 - 1e-12)
    assert np.all(diameter_function(part, s.stable + eps) > d0 - 1e-12)
    b0 = diameter_function(part, s.breakpoints)
    assert np.all(diameter_function(part, s.breakpoints + eps) < b0 + 1e-12)
    assert np.all(diameter_function(part, s.breakpoints - eps) < b0 + 1e-12)
    # and d falls from each end of a funnel to its stable orientation
    for o in s.orientations:
        lo, hi = o.funnel
        inside = np.linspace(lo, hi, 41)[1:-1]
        dd = diameter_function(part, inside)
        left, right = inside < o.phi, inside > o.phi
        assert np.all(np.diff(dd[left]) < 1e-12) and np.all(np.diff(dd[right]) > -1e-12)
    for i, o in enumerate(s.orientations):
        lo, hi = o.funnel
        assert lo < o.phi < hi and o.phi == s.stable[i]
        assert circ(lo, s.breakpoints[i]) < 1e-12
        assert circ(hi, s.breakpoints[(i + 1) % m]) < 1e-12
    assert sum(o.width for o in s.orientations) == pytest.approx(TWO_PI)
    # the contacts are the lowest and highest points of the rotated hull
    for phi, c in zip(s.stable, s.contacts):
        y = c[:, 0] * np.sin(phi) + c[:, 1] * np.cos(phi)
        hy = part.hull[:, 0] * np.sin(phi) + part.hull[:, 1] * np.cos(phi)
        assert y == pytest.approx([hy.min(), hy.max()], abs=1e-9)


@settings(max_examples=40, **SEEDED)
@given(st.integers(0, 2**32 - 1), st.floats(-np.pi, np.pi))
def test_funnels_do_not_change_when_the_part_file_is_rotated(seed, gamma):
    part, _ = random_part(seed)
    c, sn = np.cos(gamma), np.sin(gamma)
    turned = make_part(part.outline @ np.array([[c, sn], [-sn, c]]) + [3.0, -2.0])
    a, b = squeeze_function(part), squeeze_function(turned)
    assert len(a.stable) == len(b.stable)
    # phi of the turned file = phi - gamma
    ia, ib = np.argsort(np.mod(a.stable - gamma, TWO_PI)), np.argsort(b.stable)
    assert circ(np.mod(a.stable - gamma, TWO_PI)[ia], b.stable[ib]).max() < 1e-9
    wa = np.array([o.width for o in a.orientations])[ia]
    wb = np.array([o.width for o in b.orientations])[ib]
    assert wa == pytest.approx(wb, abs=1e-9)


def test_speed_scales_to_many_vertices():
    """Not a timing test: a 200-gon gives one funnel per edge pair, and no wrong ones."""
    a = np.sort(np.random.default_rng(0).uniform(0, TWO_PI, 200))
    part = make_part(np.column_stack([np.cos(a), np.sin(a)]))
    s = squeeze_function(part)
    assert len(s.stable) > 100
    check_against_brute_force(part, s, np.random.default_rng(3).uniform(0, TWO_PI, 2000))


# --------------------------------------------------------------------------
# push-grasps


def brute_push_grasp(part, com, tau, starts):
    pushed, rolled = rest_orientation(part.hull, com, starts, tau)
    assert not rolled.any()
    return BruteSqueeze(part.outline)(pushed), pushed


def test_push_grasp_rectangle_by_hand(rect):
    pg = push_grasp_function(rect, np.pi / 2)
    assert isinstance(pg, SqueezeFunction) and pg.action == "push-grasp" and pg.period == TWO_PI
    assert pg.tau == np.pi / 2 and isinstance(pg.push, PushFunction)
    # the normal push's funnels (breakpoints at the diagonals, from the centre of mass)
    assert pg.breakpoints == pytest.approx(push_function(vote_curve(rect), np.pi / 2).breakpoints)
    assert deg(pg.stable) == pytest.approx([90, 180, 270, 0], abs=1e-9)
    # pushed at 60 deg only the long edges are stable: the squeeze keeps them
    pg60 = push_grasp_function(rect, np.radians(60))
    assert np.sort(deg(pg60.stable)) == pytest.approx([0, 180], abs=1e-9)
    assert len(pg60.breakpoints) == 2
    assert pg60.contacts[pg60.stable == 0.0][0] == pytest.approx(np.array([[1, 0], [1, 1]]))


def test_push_grasp_that_rolls(rect):
    pg = push_grasp_function(rect, np.radians(20))
    assert pg.rolls and len(pg.stable) == 0 and np.isnan(pg(np.array([0.5]))).all()


@pytest.mark.parametrize("tau_deg", [90.0, 70.0, 110.0])
@pytest.mark.parametrize("name", ["thin-l", "l-bracket", "trapezoid", "right-triangle"])
def test_push_grasp_matches_brute_force(bundled_part, name, tau_deg):
    part = bundled_part(name)
    tau = np.radians(tau_deg)
    pg = push_grasp_function(part, tau)
    if pg.rolls:
        pytest.skip("the push rolls")
    starts = np.random.default_rng(4).uniform(0, TWO_PI, 2000)
    far = (pg.margin(starts) > np.radians(0.2)) & (pg.push.margin(starts) > np.radians(0.2))
    want, _ = brute_push_grasp(part, part.com, tau, starts[far])
    assert circ(pg(starts[far]), want).max() < BRUTE_TOL


@settings(max_examples=25, **SEEDED)
@given(st.integers(0, 2**32 - 1), st.floats(np.radians(60), np.radians(120)))
def test_push_grasp_matches_brute_force_random(seed, tau):
    part, rng = random_part(seed)
    pg = push_grasp_function(part, tau)
    if pg.rolls:
        return
    starts = rng.uniform(0, TWO_PI, 1000)
    far = (pg.margin(starts) > np.radians(0.2)) & (pg.push.margin(starts) > np.radians(0.2))
    want, pushed = brute_push_grasp(part, part.com, tau, starts[far])
    # the push leaves an edge flush: it may sit right on a squeeze breakpoint only by a tie
    ok = pg.squeeze.margin(pushed) > np.radians(0.05)
    assert circ(pg(starts[far])[ok], want[ok]).max() < BRUTE_TOL
    # monotone: the outcome changes only at breakpoints, each outcome is one of the squeeze's
    assert np.isin(pg.stable, pg.squeeze.stable).all()
    assert np.all(pg.stable != np.roll(pg.stable, 1)) or len(pg.stable) == 1


@pytest.mark.parametrize("name", ["thin-l", "l-bracket"])
def test_push_grasp_uses_the_true_centre_of_mass(bundled_part, name):
    """A concave part's centre of mass is not its hull's centroid; a planner that
    used the hull's centroid would assume a different push-grasp. The brute force
    (true centre of mass) agrees with the true function, not the other."""
    part = bundled_part(name)
    hc = part.hull_centroid
    assert np.hypot(*(hc - part.com)) > 0.04 * part.size
    wrong_part = make_part(part.outline, com=hc)
    tau = np.radians(70)
    true, wrong = push_grasp_function(part, tau), push_grasp_function(part, tau, vote_curve(wrong_part))
    starts = np.random.default_rng(5).uniform(0, TWO_PI, 4000)
    far = (true.margin(starts) > np.radians(0.2)) & (true.push.margin(starts) > np.radians(0.2))
    want, _ = brute_push_grasp(part, part.com, tau, starts[far])
    assert circ(true(starts[far]), want).max() < BRUTE_TOL
    disagree = circ(wrong(starts[far]), want) > np.radians(1)
    assert disagree.mean() > 0.02          # 3 to 6 % of all starts end elsewhere
    assert not (len(true.breakpoints) == len(wrong.breakpoints)
                and np.allclose(true.breakpoints, wrong.breakpoints))


def test_push_grasp_tells_phi_from_phi_plus_pi(bundled_part):
    """The thin L: a squeeze leaves pairs 180 deg apart, the push-grasp does not."""
    part = bundled_part("thin-l")
    s, pg = squeeze_function(part), push_grasp_function(part, np.pi / 2)
    x = np.random.default_rng(6).uniform(0, TWO_PI, 500)
    x = x[(pg.margin(x) > 1e-6) & (pg.margin(x + np.pi) > 1e-6)]
    assert circ(s(x + np.pi), s(x) + np.pi).max() < 1e-12
    assert circ(pg(x + np.pi), pg(x) + np.pi).max() > 0.1
