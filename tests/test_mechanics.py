"""Tests of the mechanics core: vote curve, push functions, PSD, critical friction.

Exact expected answers come from docs/mechanics.md and the seed paper's worked
example (the 2 x 1 rectangle, section 3.2.1); everything else is held
against independent evaluations written here or in :mod:`bruteforce`
(a step-by-step integration of the voting rule sharing no code with
feederplan's vote/funnels/psd modules).
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from polygons import random_convex_part, random_star_part
from polygons import random_part as random_polygon
from scipy.optimize import minimize_scalar
from shared import RECT_VERTICES, SEEDED, TRIANGLE_VERTICES, bundled_part

from feederplan.geometry.part import make_part
from feederplan.geometry.radius import radius_function
from feederplan.geometry.sampling import sample_segments
from feederplan.geometry.segments import Arc, Line
from feederplan.mechanics.critical import critical_mu, friction_intervals
from feederplan.mechanics.friction import Friction
from feederplan.mechanics.funnels import effective_direction, push_function
from feederplan.mechanics.psd import push_stability_diagram
from feederplan.mechanics.vote import vote_curve
from feederplan.planning.feeder import FeederSpec
from feederplan.planning.solver import solve
from feederplan.planning.verify import simulate as library_simulate
from feederplan.testing.brute import DEFAULT_STEP, effective_tau, rest_orientation, simulate_plan

TWO_PI = 2.0 * np.pi

TRAPEZOID_PTS = [[0, 0], [40, 0], [30, 15], [8, 15]]
THIN_L_PTS = [[0, 0], [10, 0], [10, 1], [1, 1], [1, 10], [0, 10]]

#: atan(1/2) and atan(2): psi at the rectangle's corners (26.57 and 63.43 deg).
BETA = np.arctan(0.5)
ALPHA = np.arctan(2.0)
#: Angles (radians) closer than this are the same orientation.
ANGLE_TOL = 1e-9


# ---------------------------------------------------------------------------
# helpers (independent of feederplan's vote/funnels/psd)
# ---------------------------------------------------------------------------


def rad(deg):
    return np.radians(np.asarray(deg, dtype=float))


def circular_distance(a, b):
    """|a - b| on the circle (radians), elementwise."""
    return np.abs(np.mod(np.asarray(a) - np.asarray(b) + np.pi, TWO_PI) - np.pi)


def assert_same_angles(got, expected, tol=ANGLE_TOL):
    """Two sets of orientations are equal on the circle, up to ``tol`` (radians)."""
    got = np.sort(np.mod(np.asarray(got, dtype=float), TWO_PI))
    expected = np.sort(np.mod(np.asarray(expected, dtype=float), TWO_PI))
    assert len(got) == len(expected), (np.degrees(got), np.degrees(expected))
    d = circular_distance(got[:, None], expected[None, :])
    assert np.all(d.min(axis=1) <= tol), (np.degrees(got), np.degrees(expected))
    assert np.all(d.min(axis=0) <= tol), (np.degrees(got), np.degrees(expected))


def shoelace_centroid(points):
    """Area centroid of a simple polygon (either orientation)."""
    p = np.asarray(points, dtype=float)
    x, y = p[:, 0], p[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    area = 0.5 * cross.sum()
    return np.array([((x + x1) * cross).sum(), ((y + y1) * cross).sum()]) / (6.0 * area)


def exact_psi(points, com, phi):
    """psi at orientations ``phi``: rotate the polygon, take its lowest vertex.

    Returns (psi, index of the lowest vertex, second-lowest height gap).
    """
    p = np.asarray(points, dtype=float)
    phi = np.asarray(phi, dtype=float)
    s, c = np.sin(phi)[:, None], np.cos(phi)[:, None]
    x = c * p[:, 0] - s * p[:, 1]
    y = s * p[:, 0] + c * p[:, 1]
    j = np.argmin(y, axis=1)
    rows = np.arange(len(phi))
    cx = np.cos(phi) * com[0] - np.sin(phi) * com[1]
    cy = np.sin(phi) * com[0] + np.cos(phi) * com[1]
    psi = np.arctan2(cy - y[rows, j], cx - x[rows, j])
    ys = np.sort(y, axis=1)
    return psi, j, ys[:, 1] - ys[:, 0]


def edge_end_angles(hull, com):
    """For each hull side a -> b: psi at its ends with the side flat (radians)."""
    a = np.asarray(hull, dtype=float)
    b = np.roll(a, -1, axis=0)
    e = np.arctan2(b[:, 1] - a[:, 1], b[:, 0] - a[:, 0])
    psi_a = np.mod(np.arctan2(com[1] - a[:, 1], com[0] - a[:, 0]) - e, TWO_PI)
    psi_b = np.mod(np.arctan2(com[1] - b[:, 1], com[0] - b[:, 0]) - e, TWO_PI)
    return psi_a, psi_b


def exterior_angles(hull):
    a = np.asarray(hull, dtype=float)
    d = np.roll(a, -1, axis=0) - a
    e = np.arctan2(d[:, 1], d[:, 0])
    return np.mod(e - np.roll(e, 1), TWO_PI)


# the seeded property tests' examples follow their source (hypothesis' derandomize): keep these names
random_convex, random_star = random_convex_part, random_star_part


@pytest.fixture(scope="module")
def rounded():
    return bundled_part("rounded-rectangle")


# ---------------------------------------------------------------------------
# the 2 x 1 rectangle: the seed's worked example
# ---------------------------------------------------------------------------


def test_rectangle_critical_mu_is_half_and_two(rect):
    mu = critical_mu(vote_curve(rect))
    assert mu == pytest.approx([0.5, 2.0], abs=1e-9)


def test_rectangle_normal_push_rests_on_every_edge(rect):
    p = push_function(vote_curve(rect), np.pi / 2)
    assert not p.rolls and not p.translates
    assert_same_angles(p.stable, rad([0, 90, 180, 270]))
    widths = {round(float(np.degrees(o.phi))) % 360: o.width for o in p.orientations}
    assert widths[0] == pytest.approx(2 * ALPHA, abs=1e-12)     # 2 x 63.43 deg
    assert widths[180] == pytest.approx(2 * ALPHA, abs=1e-12)
    assert widths[90] == pytest.approx(2 * BETA, abs=1e-12)     # 2 x 26.57 deg
    assert widths[270] == pytest.approx(2 * BETA, abs=1e-12)
    assert sum(widths.values()) == pytest.approx(TWO_PI)
    # funnel breakpoints: the corners balanced over the contact (psi = 90 deg)
    assert_same_angles(p.breakpoints, [ALPHA, np.pi - ALPHA, np.pi + ALPHA, TWO_PI - ALPHA])
    for o in p.orientations:
        lo, hi = o.funnel
        assert lo < o.phi + (TWO_PI if o.phi < lo else 0.0) < hi


@pytest.mark.parametrize("mu, expected_deg", [
    (0.49, [0, 90, 180, 270]),   # theta below beta = 26.57 deg: all edges stable
    (0.51, [0, 180]),            # just above: the short edges roll away
    (0.6, [0, 180]),
])
def test_rectangle_push_outside_cone_first_topology_change(rect, mu, expected_deg):
    """Seed section 3.2.1: a sliding push (delta outside the cone) acts on the cone edge."""
    theta = np.arctan(mu)
    vote = vote_curve(rect)
    tau = effective_direction(rad(10), theta)
    assert tau == pytest.approx(np.pi / 2 - theta, abs=1e-15)
    assert_same_angles(push_function(vote, tau).stable, rad(expected_deg))
    # the mirror push (delta = 170 deg) sits on the other cone edge: same edges
    tau_left = effective_direction(rad(170), theta)
    assert tau_left == pytest.approx(np.pi / 2 + theta, abs=1e-15)
    assert_same_angles(push_function(vote, tau_left).stable, rad(expected_deg))


@pytest.mark.parametrize("mu", [2.01, 2.5])
def test_rectangle_above_second_critical_value_sliding_pushes_roll(rect, mu):
    theta = np.arctan(mu)
    vote = vote_curve(rect)
    right = push_function(vote, effective_direction(rad(10), theta))      # tau = 90 - atan(mu)
    assert right.tau == pytest.approx(np.pi / 2 - theta)
    assert right.rolls and right.sense == +1      # psi > tau everywhere: anticlockwise
    assert len(right.stable) == 0 and np.all(np.isnan(right(rad([0, 45, 200]))))
    left = push_function(vote, effective_direction(rad(170), theta))
    assert left.rolls and left.sense == -1
    # the long edges are stable exactly for tau in (beta, pi - beta)
    assert_same_angles(push_function(vote, rad(30)).stable, rad([0, 180]))
    assert push_function(vote, np.pi / 2 - theta).rolls
    assert_same_angles(push_function(vote, BETA + 1e-6).stable, [0, np.pi])
    assert push_function(vote, BETA - 1e-6).rolls
    assert_same_angles(push_function(vote, np.pi - BETA - 1e-6).stable, [0, np.pi])
    assert push_function(vote, np.pi - BETA + 1e-6).rolls


def test_rectangle_friction_intervals(rect):
    iv = friction_intervals(vote_curve(rect))
    assert [(i.mu_lo, i.mu_hi) for i in iv] == [
        pytest.approx((0.0, 0.5)), pytest.approx((0.5, 2.0)), (pytest.approx(2.0), np.inf)]
    four, long = rad([0, 90, 180, 270]), rad([0, 180])
    assert_same_angles(iv[0].right_line, four)
    assert_same_angles(iv[0].left_line, four)
    assert_same_angles(iv[1].right_line, long)
    assert_same_angles(iv[1].left_line, long)
    assert iv[2].right_line == () and iv[2].left_line == ()
    assert [i.rolls for i in iv] == [(), (), ("right", "left")]
    for i in iv:
        assert i.mu_lo < i.mu < i.mu_hi
        assert_same_angles(i.normal, four)
        assert_same_angles(i.inside, four)     # the normal push is always inside the cone


# ---------------------------------------------------------------------------
# mu = 0: stable edges are the local minima of the radius function
# ---------------------------------------------------------------------------

RADIUS_GRID = np.radians(0.01)


def radius_minima(part):
    """Local minima of r(phi) on a fine grid, refined by a bounded minimiser."""
    phi = np.arange(0.0, TWO_PI, RADIUS_GRID)
    r = radius_function(part, phi)
    is_min = (r < np.roll(r, 1)) & (r <= np.roll(r, -1))
    out = []
    for x in phi[is_min]:
        res = minimize_scalar(lambda t: float(radius_function(part, t)), method="bounded",
                              bounds=(x - 2 * RADIUS_GRID, x + 2 * RADIUS_GRID),
                              options={"xatol": 1e-11})
        out.append(res.x)
    return np.mod(out, TWO_PI)


def check_mu0_stable_equals_radius_minima(part):
    stable = push_function(vote_curve(part), effective_direction(np.pi / 2, 0.0)).stable
    assert len(stable) >= 1
    assert_same_angles(stable, radius_minima(part), tol=1e-7)


@pytest.mark.parametrize("points", [RECT_VERTICES, TRIANGLE_VERTICES, TRAPEZOID_PTS, THIN_L_PTS],
                         ids=["rectangle", "triangle", "trapezoid", "thin-l"])
def test_mu0_stable_edges_are_radius_minima(points):
    check_mu0_stable_equals_radius_minima(make_part(points))


def test_radius_function_exact_values(rect):
    # resting on the long edge the centre is 0.5 up, on a short edge 1, on a corner |c - v|
    r = radius_function(rect, rad([0, 90, 180, 270, ALPHA * 180 / np.pi]))
    assert r[:4] == pytest.approx([0.5, 1.0, 0.5, 1.0], abs=1e-12)
    assert float(radius_function(rect, ALPHA)) == pytest.approx(np.hypot(1.0, 0.5), abs=1e-12)


@settings(max_examples=25, **SEEDED)
@given(st.integers(0, 2**32 - 1), st.integers(3, 12))
def test_mu0_stable_edges_are_radius_minima_random_convex(seed, n):
    part = random_convex(np.random.default_rng(seed), n)
    psi_a, psi_b = edge_end_angles(part.hull, part.com)
    # a foot of c (almost) on a corner is a tie: both answers are right there
    if np.min(np.abs(np.concatenate([psi_a, psi_b]) - np.pi / 2)) < np.radians(0.2):
        return
    check_mu0_stable_equals_radius_minima(part)


# ---------------------------------------------------------------------------
# a circle about its centre: nothing to orient
# ---------------------------------------------------------------------------


def test_circle_about_its_centre_has_no_stable_orientation():
    s = sample_segments([Arc((0, 0), 1, 0, 2 * np.pi)])
    part = make_part(s.points, outline_curved=s.curved)
    assert np.allclose(part.com, 0.0, atol=1e-12)
    vote = vote_curve(part)
    assert np.allclose(vote(np.linspace(0, TWO_PI, 997)), np.pi / 2, atol=1e-12)
    normal = push_function(vote, np.pi / 2)
    assert normal.translates and not normal.rolls
    assert len(normal.stable) == 0
    start = rad([0, 33, 271])
    assert np.allclose(normal(start), start)        # translating: the orientation is kept
    for tau_deg, sense in ((80, +1), (100, -1), (89.9, +1), (90.1, -1)):
        p = push_function(vote, rad(tau_deg))
        assert p.rolls and p.sense == sense and len(p.stable) == 0


# ---------------------------------------------------------------------------
# the PSD bitmap against an exact pixel-by-pixel evaluation
# ---------------------------------------------------------------------------


def exact_psd(points, com, mu, n_phi, n_delta):
    phi = (np.arange(n_phi) + 0.5) * (TWO_PI / n_phi)
    delta = (np.arange(n_delta) + 0.5) * (np.pi / n_delta)
    psi, _, _ = exact_psi(points, com, phi)
    theta = np.arctan(mu)
    tau = np.clip(delta, np.pi / 2 - theta, np.pi / 2 + theta)
    return np.sign(psi[:, None] - tau[None, :]).astype(int)


def interior(values):
    """Pixels whose 8 neighbours all share their value (phi wraps; delta does not)."""
    padded = np.pad(values, ((0, 0), (1, 1)), mode="edge")
    same = np.ones(values.shape, dtype=bool)
    for di in (-1, 0, 1):
        rolled = np.roll(padded, di, axis=0)
        for dj in (-1, 0, 1):
            same &= rolled[:, 1 + dj: 1 + dj + values.shape[1]] == values
    return same


def check_psd(part, mu):
    com = shoelace_centroid(part.outline)
    assert np.allclose(com, part.com, atol=1e-12 * part.size)
    d = push_stability_diagram(vote_curve(part), mu, resolution=np.radians(1))
    assert d.shape == (360, 180)
    assert np.allclose(d.phi, rad(np.arange(360) + 0.5))
    assert np.allclose(d.delta, rad(np.arange(180) + 0.5))
    exact = exact_psd(part.outline, com, mu, 360, 180)
    inner = interior(exact)
    assert inner.mean() > 0.8
    assert np.array_equal(d.values[inner], exact[inner])
    lib_inner = interior(d.values)
    assert np.array_equal(d.values[lib_inner], exact[lib_inner])
    assert set(np.unique(d.values)) <= {-1, 0, 1}


@pytest.mark.parametrize("mu", [0.0, 0.3, 1.0, 3.0])
def test_psd_rectangle_matches_exact(rect, mu):
    check_psd(rect, mu)


def test_psd_rectangle_exact_pixels(rect):
    # mu = 0: every push is the normal push (tau = 90 deg). Just above phi = 0
    # the left corner of the long edge is the contact, psi = 26.57 + phi: below
    # 90 deg (clockwise) up to phi = 63.43 deg, above it (anticlockwise) up to 90.
    d = push_stability_diagram(vote_curve(rect), 0.0, resolution=np.radians(1))
    assert np.all(d.values[10] == -1) and np.all(d.values[80] == 1)
    assert np.all(d.values[:63] == -1) and np.all(d.values[63:90] == 1)


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("kind", ["convex", "concave"])
def test_psd_random_polygon_matches_exact(kind, seed):
    rng = np.random.default_rng(seed)
    part = random_convex(rng, 9) if kind == "convex" else random_star(rng, 10)
    if kind == "concave":
        assert len(part.hull) < len(part.outline)
        assert not np.allclose(part.com, part.hull_centroid)
    for mu in (0.0, 0.4, 1.5):
        check_psd(part, mu)


# ---------------------------------------------------------------------------
# brute force against the push functions
# ---------------------------------------------------------------------------

N_STARTS = 2000
#: Starts simulated when the library says the push rolls (each turns through 2.2 pi).
N_ROLLING_STARTS = 400
STEP = DEFAULT_STEP


def check_against_bruteforce(part, tau, phi0, p=None):
    p = push_function(vote_curve(part), tau) if p is None else p
    final, rolled = rest_orientation(part.hull, part.com, phi0, tau, step=STEP)
    keep = p.margin(phi0) > 3 * STEP
    assert keep.mean() > 0.9
    assert np.all(rolled[keep] == p.rolls)
    if p.rolls:
        assert np.all(np.isnan(final[keep])) and np.all(np.isnan(p(phi0)))
        return final, rolled
    # polygons: the brute force snaps to the exact flat orientation unless two
    # flat orientations lie within a step of each other
    tol = ANGLE_TOL if np.min(exterior_angles(part.hull)) > 4 * STEP else 2 * STEP
    err = circular_distance(final[keep], p(phi0[keep]))
    assert np.max(err) <= tol, np.degrees(np.max(err))
    return final, rolled


@settings(max_examples=20, **SEEDED)
@given(st.integers(0, 2**32 - 1))
def test_bruteforce_agrees_with_push_functions(seed):
    part, rng = random_polygon(seed)
    tau = float(rng.uniform(np.radians(10), np.radians(170)))
    phi0 = rng.uniform(0.0, TWO_PI, N_STARTS)
    p = push_function(vote_curve(part), tau)
    if p.rolls:
        # every start must turn through 2.2 pi: a smaller sample keeps this fast
        phi0 = phi0[:N_ROLLING_STARTS]
    check_against_bruteforce(part, tau, phi0, p)


@pytest.mark.parametrize("tau_deg", [20, 30, 60, 90, 120, 155])
def test_bruteforce_agrees_on_rectangle(rect, tau_deg):
    phi0 = np.linspace(0.0, TWO_PI, 721)[:-1] + 0.123
    check_against_bruteforce(rect, rad(tau_deg), phi0)


# ---------------------------------------------------------------------------
# concave parts use the true centre of mass
# ---------------------------------------------------------------------------


def test_thin_l_uses_true_centre_of_mass():
    part = make_part(THIN_L_PTS)
    # arms 10 x 1 and 1 x 9: c = (5 * 10 + 0.5 * 9, 0.5 * 10 + 5.5 * 9) / 19
    assert part.com == pytest.approx([54.5 / 19, 54.5 / 19], abs=1e-12)
    assert np.linalg.norm(part.com - part.hull_centroid) > 0.5
    wrong = make_part(THIN_L_PTS, com=part.hull_centroid)
    rng = np.random.default_rng(7)
    phi0 = rng.uniform(0.0, TWO_PI, N_STARTS)
    for tau_deg in (90, 70, 120):
        tau = rad(tau_deg)
        p_true = push_function(vote_curve(part), tau)
        p_hull = push_function(vote_curve(wrong), tau)
        assert (len(p_true.breakpoints) != len(p_hull.breakpoints)
                or not np.allclose(p_true.breakpoints, p_hull.breakpoints))
        final, _ = check_against_bruteforce(part, tau, phi0, p_true)
        # the hull-centroid push function sends some starts to the wrong edge
        wrong_ends = circular_distance(final, p_hull(phi0)) > 1e-6
        assert wrong_ends.sum() >= 50
    # at tau = 70 deg the true c even has a stable edge that the hull centroid lacks
    assert len(push_function(vote_curve(part), rad(70)).stable) == 4
    assert len(push_function(vote_curve(wrong), rad(70)).stable) == 3


# ---------------------------------------------------------------------------
# rotational symmetry
# ---------------------------------------------------------------------------

HEXAGON = [[np.cos(a), np.sin(a)] for a in np.arange(6) * np.pi / 3]


@pytest.mark.parametrize("build, k", [
    (lambda: make_part(RECT_VERTICES), 2),
    (lambda: make_part([[0, 0], [1, 0], [1, 1], [0, 1]]), 4),
    (lambda: make_part(HEXAGON), 6),
    (lambda: make_part(TRIANGLE_VERTICES), 1),
    (lambda: bundled_part("rounded-rectangle"), 2),
    (lambda: make_part(RECT_VERTICES, com=[0.7, 0.5]), 1),
], ids=["rectangle", "square", "hexagon", "triangle", "rounded-rectangle", "off-centre-com"])
def test_symmetry(build, k):
    part = build()
    assert part.symmetry == k
    assert part.period == pytest.approx(TWO_PI / k)


def test_symmetric_part_has_symmetric_push_function():
    part = make_part(HEXAGON)
    p = push_function(vote_curve(part), rad(75))
    stable = np.sort(p.stable)
    assert len(stable) % 6 == 0
    assert_same_angles(stable, np.mod(stable + TWO_PI / 6, TWO_PI))


# ---------------------------------------------------------------------------
# the vote curve of a polygon
# ---------------------------------------------------------------------------


def check_polygon_vote_curve(part):
    vote = vote_curve(part)
    assert vote.exact and np.all(vote.flat)
    assert np.allclose(vote.slopes, 1.0, atol=1e-9)
    assert np.all(vote.psi_minus > vote.psi_plus)          # psi jumps down at every knot
    for arr in (vote.psi_minus, vote.psi_plus):
        assert np.all((arr > 0) & (arr < np.pi))
    assert np.all(np.diff(vote.phi) > 0) and vote.phi[0] >= 0 and vote.phi[-1] < TWO_PI
    phi = np.linspace(0.0, TWO_PI, 7201)[:-1] + 1e-4
    psi = vote(phi)
    assert np.all((psi > 0) & (psi < np.pi))
    ref, _, gap = exact_psi(part.hull, part.com, phi)
    away = gap > 1e-9 * part.size                         # the lowest vertex is unique
    assert np.allclose(psi[away], ref[away], atol=1e-9)
    # the jump at each knot is from psi at the edge's right end to its left end
    psi_a, psi_b = edge_end_angles(part.hull, part.com)
    assert np.allclose(np.sort(vote.psi_plus), np.sort(psi_a), atol=1e-12)
    assert np.allclose(np.sort(vote.psi_minus), np.sort(psi_b), atol=1e-12)


def test_rectangle_vote_curve_exact(rect):
    vote = vote_curve(rect)
    assert np.degrees(vote.phi) == pytest.approx([0, 90, 180, 270], abs=1e-12)
    assert vote.psi_plus == pytest.approx([BETA, ALPHA, BETA, ALPHA], abs=1e-12)
    assert vote.psi_minus == pytest.approx(np.pi - np.array([BETA, ALPHA, BETA, ALPHA]), abs=1e-12)
    check_polygon_vote_curve(rect)


@pytest.mark.parametrize("points", [TRIANGLE_VERTICES, TRAPEZOID_PTS, THIN_L_PTS, HEXAGON],
                         ids=["triangle", "trapezoid", "thin-l", "hexagon"])
def test_polygon_vote_curve(points):
    check_polygon_vote_curve(make_part(points))


@settings(max_examples=15, **SEEDED)
@given(st.integers(0, 2**32 - 1))
def test_polygon_vote_curve_random(seed):
    part, _ = random_polygon(seed)
    check_polygon_vote_curve(part)


# ---------------------------------------------------------------------------
# a curved part: the rounded rectangle of the seed paper
# ---------------------------------------------------------------------------

RHO = 10.0          # corner radius of configs/parts/rounded-rectangle.yaml


def rounded_rectangle_contact(phi):
    """Exact psi and height r of c for the rounded rectangle: the Minkowski sum
    of [10, 50] x [10, 20] with a disc of radius 10, c = (30, 15)."""
    s, c = np.sin(phi), np.cos(phi)
    dx, dy = -s, -c                                  # body direction towards the fence
    px = np.where(dx > 0, 50.0, 10.0) + RHO * dx
    py = np.where(dy > 0, 20.0, 10.0) + RHO * dy
    X, Y = 30.0 - px, 15.0 - py
    xf, yf = c * X - s * Y, s * X + c * Y
    return np.arctan2(yf, xf), yf


def test_rounded_rectangle_vote_curve_matches_brute_force(rounded):
    assert rounded.curved and rounded.com == pytest.approx([30.0, 15.0], abs=1e-9)
    vote = vote_curve(rounded)
    phi = np.radians(np.arange(0.0, 360.0, 0.1) + 0.037)
    # away from the flat sides (phi = 0, 90, 180, 270), where psi jumps
    off_flat = circular_distance(np.mod(phi, np.pi / 2), 0.0) > np.radians(0.5)
    off_flat &= circular_distance(np.mod(phi, np.pi / 2), np.pi / 2) > np.radians(0.5)
    psi = vote(phi)
    sampled, _, _ = exact_psi(rounded.hull, rounded.com, phi)     # lowest point of the sampled hull
    assert np.max(np.abs(psi - sampled)[off_flat]) < np.radians(0.5)
    exact, r = rounded_rectangle_contact(phi)
    assert np.max(np.abs(psi - exact)[off_flat]) < np.radians(0.01)
    assert np.allclose(radius_function(rounded, phi), r, atol=1e-3)
    # at the flat sides psi jumps down from the right end to the left end:
    # long sides (length 40, c 15 above) and short sides (length 10, c 30 above)
    for k, half, height in ((0, 20, 15), (1, 5, 30), (2, 20, 15), (3, 5, 30)):
        knot = np.argmin(circular_distance(vote.phi, k * np.pi / 2))
        assert vote.phi[knot] == pytest.approx(k * np.pi / 2, abs=1e-12)
        assert vote.flat[knot]
        assert vote.psi_plus[knot] == pytest.approx(np.arctan2(height, half), abs=1e-12)
        assert vote.psi_minus[knot] == pytest.approx(np.pi - np.arctan2(height, half), abs=1e-12)


@pytest.mark.parametrize("phi_deg", [20, 45, 70, 110, 160, 200, 250, 300, 340])
def test_rounded_rectangle_slope_on_arcs(rounded, phi_deg):
    """On an arc, d psi / d phi = 1 - (rho / r) sin^2 psi (docs/mechanics.md)."""
    vote = vote_curve(rounded)
    phi, h = rad(phi_deg), np.radians(1.0)
    slope = float(vote(phi + h) - vote(phi - h)) / (2 * h)
    psi = float(vote(phi))
    r = float(radius_function(rounded, phi))
    assert slope == pytest.approx(1.0 - RHO / r * np.sin(psi) ** 2, abs=1e-3)
    assert slope < 1.0 - 0.2                          # the arc makes psi rise slower than a vertex


def test_rounded_rectangle_critical_mu(rounded):
    """psi rises on every arc (slope >= 1 - 10/15 > 0), so the extrema are the flat
    sides' corners: theta = 90 - atan(30/5) (short sides) and 90 - atan(15/20)."""
    assert critical_mu(vote_curve(rounded)) == pytest.approx([1 / 6, 4 / 3], abs=1e-9)


# ---------------------------------------------------------------------------
# stable orientations on a curve: a disc with an off-centre centre of mass
# ---------------------------------------------------------------------------

ECCENTRICITY = 0.3


@pytest.fixture(scope="module")
def eccentric_disc():
    s = sample_segments([Arc((0, 0), 1, 0, 2 * np.pi)])
    return make_part(s.points, outline_curved=s.curved, com=[ECCENTRICITY, 0.0])


@pytest.mark.parametrize("tau_deg", [80, 90, 100, 105])
def test_eccentric_disc_rests_where_the_curve_says(eccentric_disc, tau_deg):
    """Contact below the centre O, c = O + e R(phi) (1, 0): psi = tau where
    e sin(tau - phi) = cos(tau); the root where psi falls is stable."""
    tau = rad(tau_deg)
    a = np.arcsin(np.cos(tau) / ECCENTRICITY)
    stable, divergent = np.mod(tau - np.pi + a, TWO_PI), np.mod(tau - a, TWO_PI)
    p = push_function(vote_curve(eccentric_disc), tau)
    assert_same_angles(p.stable, [stable], tol=1e-5)
    assert_same_angles(p.breakpoints, [divergent], tol=1e-5)
    assert p.orientations[0].edge is None                # a contact on the curve
    # The sampled 1440-gon (chords of 0.25 deg) has a few tiny funnels around
    # the smooth answer: a chord is stable where the smooth psi is within its
    # half-jump J = 0.125 deg * sin^2(psi) / r of tau, i.e. within J / |slope|
    # of the root, slope = 1 - (rho / r) sin^2 psi with rho = 1.
    r = 1.0 + ECCENTRICITY * np.sin(stable)
    s2 = np.sin(tau) ** 2
    spread = np.radians(0.125) * (s2 / r) / abs(1.0 - s2 / r) + np.radians(0.25)
    phi0 = np.random.default_rng(11).uniform(0.0, TWO_PI, N_STARTS)
    final, rolled = rest_orientation(eccentric_disc.hull, eccentric_disc.com, phi0, tau)
    keep = p.margin(phi0) > 2 * spread
    assert not rolled.any() and keep.mean() > 0.9
    assert np.max(circular_distance(final[keep], stable)) < spread


def test_eccentric_disc_rolls_outside_its_psi_range(eccentric_disc):
    # psi stays within 90 +- asin(0.3) = 90 +- 17.46 deg
    vote = vote_curve(eccentric_disc)
    assert push_function(vote, rad(72)).rolls and push_function(vote, rad(72)).sense == +1
    assert push_function(vote, rad(108)).rolls and push_function(vote, rad(108)).sense == -1
    assert not push_function(vote, rad(73)).rolls


# ---------------------------------------------------------------------------
# bugs found by these tests, fixed since
# ---------------------------------------------------------------------------


def test_corner_next_to_curve_pivots_exactly():
    """A D (semicircle on its diameter): the corner (1, 0) is the contact for
    phi in (270.125, 360) deg and balances under c at phi = -90 + atan(h) deg."""
    segs = [Arc((0, 0), 1, 0, np.pi), Line((-1, 0), (1, 0))]
    s = sample_segments(segs)
    part = make_part(s.points, outline_curved=s.curved, segments=segs, outline_segment=s.segment_index)
    h = part.com[1]                                      # ~ 4 / (3 pi)
    p = push_function(vote_curve(part), np.pi / 2)
    # the sampled polygon itself, by brute force, agrees with the exact value
    exact = [np.mod(np.arctan(h) - np.pi / 2, TWO_PI), np.pi / 2 - np.arctan(h)]
    probe = exact[0] - np.radians([0.02, 0.04, 0.06])   # just clockwise of the true breakpoint
    final, _ = rest_orientation(part.hull, part.com, probe, np.pi / 2)
    assert np.all(circular_distance(final, np.pi) < np.radians(0.5))   # they roll onto the arc
    assert_same_angles(p.breakpoints, exact, tol=1e-6)   # library: 292.918 vs 292.997 deg


def test_part_is_translation_invariant(rounded):
    off = np.array([1e4, 1e4])
    moved = make_part(rounded.outline + off, outline_curved=rounded.outline_curved)
    assert len(moved.hull) == len(rounded.hull)
    assert moved.symmetry == rounded.symmetry == 2
    assert np.allclose(moved.com - off, rounded.com, atol=1e-9)


def test_circle_away_from_origin_translates():
    s = sample_segments([Arc((100, 100), 1, 0, 2 * np.pi)])
    part = make_part(s.points, outline_curved=s.curved)
    p = push_function(vote_curve(part), np.pi / 2)
    assert p.translates and len(p.stable) == 0          # library: 294 stable orientations


# ---------------------------------------------------------------------------
# the brute-force plan simulator: conventions and library plans
# ---------------------------------------------------------------------------


def test_bruteforce_tau_matches_library():
    for delta in rad([1, 10, 45, 80, 90, 100, 170, 179]):
        for mu in (0.0, 0.3, 1.0, 2.5):
            assert effective_tau(delta, mu) == pytest.approx(
                float(effective_direction(delta, np.arctan(mu))), abs=1e-15)


def test_simulate_plan_conveyor_conventions(rect):
    omega = rad([3.0, 100.0, 200.0])
    # a left fence: phi = omega - (180 - beta), tau = 90 - theta
    phi, ok = simulate_plan(rect.hull, rect.com, "conveyor",
                            [{"side": "left", "beta_deg": 30.0}], 0.3, omega)
    tau = np.pi / 2 - np.arctan(0.3)
    want, _ = rest_orientation(rect.hull, rect.com, np.mod(omega - rad(150), TWO_PI), tau)
    assert ok.all() and np.allclose(phi, want)
    # a right fence: phi = omega - beta, tau = 90 + theta
    phi, ok = simulate_plan(rect.hull, rect.com, "conveyor",
                            [{"side": "right", "beta_deg": 30.0}], 0.3, omega)
    want, _ = rest_orientation(rect.hull, rect.com, np.mod(omega - rad(30), TWO_PI), np.pi - tau)
    assert ok.all() and np.allclose(phi, want)
    # beta >= 90 - theta jams the part
    _, ok = simulate_plan(rect.hull, rect.com, "conveyor",
                          [{"side": "left", "beta_deg": 74.0}], 0.3, omega)
    assert not ok.any()
    # a part that rolls is not ok: mu = 2.5, a sliding push (delta 10 deg)
    _, ok = simulate_plan(rect.hull, rect.com, "push",
                          [{"alpha_deg": 0.0, "delta_deg": 10.0}], 2.5, omega)
    assert not ok.any()


@pytest.mark.parametrize("points, model, mu", [
    (RECT_VERTICES, "push", 0.3),
    (TRIANGLE_VERTICES, "push", 0.3),
    (TRIANGLE_VERTICES, "conveyor", 0.3),
    (TRAPEZOID_PTS, "conveyor", 0.3),
    (THIN_L_PTS, "push", 0.3),
])
def test_library_plans_orient_under_brute_force(points, model, mu):
    part = make_part(points)
    plan = solve(part, Friction(mu), FeederSpec(model), n_starts=500)
    steps = plan.to_dict()["steps"]
    phi0 = np.random.default_rng(3).uniform(0.0, TWO_PI, N_STARTS)
    final, ok = simulate_plan(part.hull, part.com, model, steps, mu, phi0)
    assert ok.all()
    period = part.period
    err = np.abs(np.mod(final - plan.final + 0.5 * period, period) - 0.5 * period)
    assert np.max(err) <= 2 * STEP
    # and the library's own simulation of the same steps agrees start by start
    lib, _ = library_simulate(vote_curve(part), model, plan.steps, mu, phi0)
    assert np.max(circular_distance(final, lib)) <= 2 * STEP
