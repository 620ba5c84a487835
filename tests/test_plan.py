"""Tests for feederplan.planning.plan: exact plans on worked examples, every bundled part
verified by an independent brute-force integrator (tests/bruteforce.py),
invariance properties, optimality against an exhaustive grid search, and the
error cases."""

import zlib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from polygons import concave_star_polygon, strictly_convex_polygon
from shared import BUNDLED_YAML, RECT_VERTICES, TRIANGLE_VERTICES, seed_spec

from feederplan.errors import ConfigError, FeederplanError, NoPlanError
from feederplan.geometry.part import make_part
from feederplan.geometry.sampling import sample_segments
from feederplan.geometry.segments import Arc
from feederplan.mechanics.friction import Friction
from feederplan.mechanics.funnels import push_function
from feederplan.mechanics.vote import vote_curve
from feederplan.planning.feeder import FeederSpec
from feederplan.planning.solver import solve
from feederplan.readwrite.config import load_part_file
from feederplan.testing.brute import DEFAULT_STEP, simulate_plan

PART_FILES = [str(p) for p in BUNDLED_YAML]

TRAPEZOID = [[0, 0], [40, 0], [30, 15], [8, 15]]
HEXAGON = [[np.cos(a), np.sin(a)] for a in np.radians(np.arange(0, 360, 60))]

#: Planner verification sample (kept small for speed).
N_STARTS = 2000
#: Brute-force starts for polygons and for densely sampled curved hulls.
N_BRUTE = 1000
N_BRUTE_CURVED = 1000
#: Finals within this of the plan's count as equal (3 integration steps).
FINAL_TOL = 3 * DEFAULT_STEP
#: Curved parts: starts this close to a divergent boundary of the first push are
#: left out of the brute-force check (see :func:`check_brute_force`).
CURVED_START_EXCLUSION = np.radians(1.0)

ATAN_HALF_DEG = float(np.degrees(np.arctan(0.5)))     # 26.565...


def cyclic_distance(x, y, period):
    """|x - y| modulo ``period`` (radians)."""
    return np.abs(np.mod(np.asarray(x) - y + 0.5 * period, period) - 0.5 * period)


def _first_push_input(plan, mu, phi0):
    """Orientation relative to the first fence and the first push's tau."""
    st0 = plan.steps[0]
    theta = np.arctan(mu)
    if plan.model == "push":
        return phi0 + st0.alpha, float(np.clip(st0.delta, 0.5 * np.pi - theta, 0.5 * np.pi + theta))
    if st0.side == "left":
        return phi0 - (np.pi - st0.beta), 0.5 * np.pi - theta
    return phi0 - st0.beta, 0.5 * np.pi + theta


def check_brute_force(part, plan, mus, n, seed, *, where=""):
    """Run ``plan`` by brute force from n random starts at each mu.

    Curved parts: the brute force pushes the densely sampled hull *as a
    polygon*. Where the smooth psi rises slowly through tau (a divergent
    boundary of a curved piece), the sampled polygon's small sawtooth
    (one chord's turn, 0.25 deg) crosses tau several times and creates
    stable chords that the real curved part does not have. Starts within
    CURVED_START_EXCLUSION of a divergent boundary of the *first* push are
    therefore left out for curved parts (later pushes are kept away from
    every boundary by the plan's margin, so nothing else is excluded).
    """
    rng = np.random.default_rng(seed)
    steps = plan.to_dict()["steps"]
    vote = vote_curve(part) if part.curved else None
    for mu in mus:
        phi0 = rng.uniform(0.0, 2 * np.pi, n)
        if part.curved:
            x, tau = _first_push_input(plan, mu, phi0)
            bp = push_function(vote, tau).breakpoints
            near = cyclic_distance(x[:, None], bp[None, :], 2 * np.pi).min(axis=1)
            phi0 = phi0[near > CURVED_START_EXCLUSION]
            assert len(phi0) > 0.9 * n
        fin, ok = simulate_plan(part.hull, part.com, plan.model, steps, float(mu), phi0)
        bad = ~ok
        assert not bad.any(), (
            f"{where} mu={mu}: {bad.sum()} of {len(phi0)} starts rolled or jammed, "
            f"e.g. phi0={np.degrees(phi0[bad][:5]).round(3).tolist()} deg")
        d = cyclic_distance(fin, plan.final, part.period)
        wrong = d > FINAL_TOL
        assert not wrong.any(), (
            f"{where} mu={mu}: {wrong.sum()} of {len(phi0)} starts end elsewhere than "
            f"{np.degrees(plan.final):.4f} deg (mod {np.degrees(part.period):.4g}), e.g. "
            f"phi0={np.degrees(phi0[wrong][:5]).round(3).tolist()} -> "
            f"{np.degrees(fin[wrong][:5]).round(3).tolist()} deg")


def mu_samples(friction):
    if friction.is_range:
        return [friction.mu_lo, 0.5 * (friction.mu_lo + friction.mu_hi), friction.mu_hi]
    return [friction.mu_lo]


# ---------------------------------------------------------------------------
# Worked examples with exact answers
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("mu, length", [(0.0, 2), (0.3, 2), (0.6, 1)])
def test_rectangle_free_pushes(rect, mu, length):
    plan = solve(rect, Friction(mu), n_starts=N_STARTS)
    assert plan.length == length
    assert plan.model == "push"
    assert plan.verification.ok and plan.verification.success_fraction == 1.0
    d = plan.to_dict()
    assert d["length"] == length and len(d["steps"]) == length
    assert set(d["steps"][0]) >= {"alpha_deg", "delta_deg"}
    # the plan ends on a long edge: orientation 0 modulo the half-turn symmetry
    assert rect.period == pytest.approx(np.pi)
    assert cyclic_distance(plan.final, 0.0, rect.period) < 1e-9
    check_brute_force(rect, plan, [mu], N_BRUTE, seed=1, where=f"rectangle mu={mu}")


def test_rectangle_one_oblique_push_above_critical_friction(rect):
    plan = solve(rect, Friction(0.6), n_starts=N_STARTS)
    (step,) = plan.steps
    # outside 90 +- atan(0.5): the short edges are unstable and the part rolls onto a long edge
    assert abs(np.degrees(step.delta) - 90.0) > ATAN_HALF_DEG
    assert abs(plan.to_dict()["steps"][0]["delta_deg"] - 90.0) > ATAN_HALF_DEG
    assert plan.margin == np.inf
    assert plan.to_dict()["margin_deg"] is None


def test_rectangle_margin_at_zero_friction(rect):
    plan = solve(rect, Friction(0.0), n_starts=N_STARTS)
    assert np.degrees(plan.margin) == pytest.approx(45.0 - ATAN_HALF_DEG, abs=1e-6)
    assert plan.to_dict()["margin_deg"] == pytest.approx(45.0 - ATAN_HALF_DEG, abs=1e-6)
    # both pushes are normal pushes (mu = 0: nothing else exists)
    assert [np.degrees(s.delta) for s in plan.steps] == pytest.approx([90.0, 90.0])


def _lifted(p, x):
    """p(x) lifted next to x: the stable orientation of x's funnel, unwrapped into it."""
    b, st_ = np.asarray(p.breakpoints), np.asarray(p.stable)
    j = (np.searchsorted(b, np.mod(x, 2 * np.pi), side="right") - 1) % len(b)
    xw = np.mod(x, 2 * np.pi)
    xw = xw + 2 * np.pi if xw < b[j] else xw
    s = st_[j] + 2 * np.pi if st_[j] < b[j] else st_[j]
    return x + s - xw


def arc_margin(x, p, period, *, every_gap=False):
    """Distance from the ends of an arc holding x to the breakpoints beyond them.

    Orientations inside the arc may lie anywhere: next to a breakpoint between
    two funnels of the run they end in one of two outcomes that are both in
    the image arc. Only the arc's two ends decide whether the arc stays in
    its run of funnels. The arc is the smallest one holding x, or with
    ``every_gap`` the best of the arcs that open at each gap of x and whose
    image does not go all the way round (-inf when there is none).
    """
    v = np.sort(np.mod(np.asarray(x, float), period))
    gaps = np.diff(np.append(v, v[0] + period))
    b = np.mod(p.breakpoints, period)
    best = -np.inf
    for g in (range(len(v)) if every_gap else [int(np.argmax(gaps))]):
        x0 = v[(g + 1) % len(v)]
        x1 = x0 + period - gaps[g] if len(v) > 1 else x0
        if every_gap and _lifted(p, x1) - _lifted(p, x0) >= period - 1e-9:
            continue
        before = np.min(np.mod(x0 - b, period))
        after = np.min(np.mod(b - x1, period))
        best = max(best, min(before, after))
    return best


def test_push_step_margins_are_per_step():
    # trapezoid, mu = 0: each push's margin is how far the arc of orientations it
    # takes stays from the funnel boundaries beyond its ends
    part = make_part(TRAPEZOID)
    vote = vote_curve(part)
    plan = solve(part, Friction(0.0), n_starts=N_STARTS)
    assert plan.steps[0].margin == np.inf
    for prev, st_ in zip(plan.steps, plan.steps[1:]):
        p = push_function(vote, st_.delta)           # mu = 0: tau = delta = 90 deg
        own = arc_margin(np.asarray(prev.orientations) + st_.alpha, p, part.period)
        assert st_.margin == pytest.approx(own, abs=1e-9)
    assert plan.margin == pytest.approx(min(s.margin for s in plan.steps[1:]), abs=1e-12)
    assert np.degrees(plan.margin) == pytest.approx(12.161573, abs=1e-5)


def test_regular_hexagon_one_push():
    hexagon = make_part(HEXAGON)
    assert hexagon.symmetry == 6
    for mu in (0.0, 0.3):
        plan = solve(hexagon, Friction(mu), n_starts=N_STARTS)
        assert plan.length == 1
        check_brute_force(hexagon, plan, [mu], N_BRUTE, seed=2, where="hexagon")


# ---------------------------------------------------------------------------
# Every bundled part, both models, two friction values and a range
# ---------------------------------------------------------------------------

FRICTIONS = {"mu0": Friction(0.0), "mu0.3": Friction(0.3), "mu0.2-0.4": Friction(0.2, 0.4)}
#: feederplan 0.1's (set-based) plan lengths for the bundled parts: the arc planner keeps them.
BUNDLED_LENGTHS = {
    (name, model, fkey): n
    for name, rows in {
        "hexagon": ((1, 1, 1), (1, 1, 1)), "l-bracket": ((4, 3, 3), (4, 4, 4)),
        "off-centre": ((4, 4, 4), (4, 4, 5)), "rectangle": ((2, 2, 2), (2, 2, 2)),
        "right-triangle": ((3, 3, 3), (4, 4, 4)), "rounded-rectangle": ((2, 1, 1), (2, 1, 1)),
        "svg-cam": ((4, 2, 2), (4, 3, 3)), "thin-l": ((3, 3, 3), (3, 3, 5)),
        "trapezoid": ((4, 3, 3), (4, 3, 3)),
    }.items()
    for model, lengths in zip(("push", "conveyor"), rows)
    for fkey, n in zip(FRICTIONS, lengths)
}
BUNDLED = [pytest.param(f, model, fkey, id=f"{Path(f).stem}-{model}-{fkey}")
           for f in PART_FILES for model in ("push", "conveyor") for fkey in FRICTIONS]


def test_bundled_parts_are_there():
    names = {Path(f).stem for f in PART_FILES}
    assert {"rectangle", "right-triangle", "trapezoid", "hexagon", "l-bracket",
            "rounded-rectangle", "svg-cam"} <= names


@pytest.mark.parametrize("path, model, fkey", BUNDLED)
def test_bundled_part_plan_verifies(path, model, fkey):
    part = load_part_file(path).part
    friction = FRICTIONS[fkey]
    plan = solve(part, friction, seed_spec(model), n_starts=N_STARTS)     # the seed paper's model
    assert plan.length == BUNDLED_LENGTHS[(Path(path).stem, model, fkey)]
    assert plan.verification.ok
    assert plan.verification.proved == (not part.curved)
    assert plan.to_dict()["verified"]["method"] == ("sampled" if part.curved else "proof")
    assert plan.verification.success_fraction == 1.0
    assert plan.verification.n_starts == N_STARTS
    if plan.length > 1:
        assert plan.margin > 0
        assert np.isfinite(plan.margin)
    else:
        assert plan.margin == np.inf
    assert 0.0 <= plan.final < part.period
    d = plan.to_dict()
    key = {"alpha_deg", "delta_deg"} if model == "push" else {"side", "beta_deg"}
    assert all(key <= set(s) for s in d["steps"])
    if model == "conveyor":
        assert all(s["side"] in ("left", "right") for s in d["steps"])
        # alternating sides, every fence slides (below the jamming angle)
        sides = [s["side"] for s in d["steps"]]
        assert all(a != b for a, b in zip(sides, sides[1:]))
        jam = 90.0 - np.degrees(friction.theta_hi)
        assert all(0 < s["beta_deg"] < jam for s in d["steps"])
    n = N_BRUTE_CURVED if part.curved else N_BRUTE
    seed = zlib.crc32(f"{Path(path).stem}-{model}-{fkey}".encode())
    check_brute_force(part, plan, mu_samples(friction), n, seed=seed,
                      where=f"{Path(path).stem} {model} {friction}")


# ---------------------------------------------------------------------------
# Friction ranges
# ---------------------------------------------------------------------------


def test_rectangle_conveyor_friction_range(rect):
    plan = solve(rect, Friction(0.2, 0.4), FeederSpec("conveyor"), n_starts=N_STARTS)
    assert plan.verification.ok
    assert len(plan.verification.mu) == 21
    assert plan.verification.mu[0] == pytest.approx(0.2)
    assert plan.verification.mu[-1] == pytest.approx(0.4)
    assert plan.to_dict()["mu"] == [0.2, 0.4]
    check_brute_force(rect, plan, np.linspace(0.2, 0.4, 5), N_BRUTE, seed=3,
                      where="rectangle conveyor [0.2, 0.4]")


# ---------------------------------------------------------------------------
# No plan, bad settings
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("model", ["push", "conveyor"])
def test_circle_has_no_plan(model):
    sampled = sample_segments([Arc((0, 0), 1, 0, 2 * np.pi)])
    circle = make_part(sampled.points, outline_curved=sampled.curved)
    with pytest.raises(NoPlanError) as info:
        solve(circle, Friction(0.3), FeederSpec(model), n_starts=500)
    assert isinstance(info.value, ValueError)


def test_rectangle_every_push_rolls(rect):
    spec = FeederSpec("push", delta_range=(np.radians(5), np.radians(20)))
    with pytest.raises(NoPlanError, match="rolls") as info:
        solve(rect, Friction(3.0), spec, n_starts=500)
    assert info.value.reason == "rolls"


def test_triangle_max_length_one():
    with pytest.raises(NoPlanError, match=r"at most 1 step") as info:
        solve(make_part(TRIANGLE_VERTICES), Friction(0.3), FeederSpec("push", max_length=1), n_starts=500)
    assert info.value.reason == "length"


def test_conveyor_beta_range_is_cut_below_jamming_angle(rect):
    # the hardware allows [10, 80] deg; at mu = 0.3 the part slides only below 73.3 deg
    spec = FeederSpec("conveyor", beta_range=(np.radians(10), np.radians(80)))
    plan = solve(rect, Friction(0.3), spec, n_starts=500)
    assert plan.notes and "beta_deg cut to [10, 71.30]" in plan.notes[0] and "73.3" in plan.notes[0]
    assert all(np.degrees(s.beta) <= 71.3 + 1e-9 for s in plan.steps)
    assert plan.to_dict()["notes"] == list(plan.notes)


def test_conveyor_beta_range_that_only_jams_is_refused(rect):
    spec = FeederSpec("conveyor", beta_range=(np.radians(74), np.radians(80)))
    with pytest.raises(ConfigError, match=r"beta_deg.*73\.3.*every allowed fence jams") as info:
        solve(rect, Friction(0.3), spec, n_starts=500)
    assert "\n" not in str(info.value)
    assert isinstance(info.value, FeederplanError) and isinstance(info.value, ValueError)


def test_unknown_model_did_you_mean():
    with pytest.raises(ConfigError, match=r"model.*'conveyer'.*did you mean 'conveyor'") as info:
        FeederSpec("conveyer")
    assert "\n" not in str(info.value)


# ---------------------------------------------------------------------------
# Property tests over random polygons
# ---------------------------------------------------------------------------


def _transform(pts, angle, shift, scale):
    c, s = np.cos(angle), np.sin(angle)
    R = np.array([[c, -s], [s, c]])
    return scale * (np.asarray(pts) @ R.T) + shift


def _outcome(part, model):
    """Plan length, or the NoPlanError reason."""
    try:
        return solve(part, Friction(0.3), FeederSpec(model), n_starts=500).length
    except NoPlanError as err:
        return f"NoPlanError({err.reason})"


POLYGONS = {"convex": strictly_convex_polygon, "star": concave_star_polygon}


@pytest.mark.parametrize("kind", sorted(POLYGONS))
@settings(derandomize=True, max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(4, 9),
       angle=st.floats(0, 2 * np.pi), shift=st.tuples(st.floats(-100, 100), st.floats(-100, 100)),
       log_scale=st.floats(-2, 2))
def test_random_polygon_plans(kind, seed, k, angle, shift, log_scale):
    rng = np.random.default_rng(seed)
    pts = POLYGONS[kind](rng, k)
    part = make_part(pts)
    plan = solve(part, Friction(0.3), FeederSpec("push"), n_starts=N_STARTS)
    assert plan.verification.ok
    if plan.length > 1:
        assert plan.margin > 0
    check_brute_force(part, plan, [0.3], 500, seed=seed, where=f"{kind} {pts.tolist()}")

    scale = 10.0 ** log_scale
    moved = make_part(_transform(pts, angle, np.array(shift), scale))
    assert moved.symmetry == part.symmetry
    assert _outcome(moved, "push") == plan.length
    # the conveyor's world frame is fixed: only translation and scale leave it unchanged
    shifted = make_part(_transform(pts, 0.0, np.array(shift), scale))
    assert _outcome(shifted, "conveyor") == _outcome(part, "conveyor")


# ---------------------------------------------------------------------------
# Optimality: an exhaustive search over a fine grid of actions
# ---------------------------------------------------------------------------
#
# States are sets of orientations (rounded tuples modulo the period); a
# grid plan's margin is the smallest arc margin (:func:`arc_margin`) at
# pushes 2..n. Per state the search keeps the best bottleneck margin, so at the
# first depth with a goal it knows the shortest grid length and the largest
# margin a grid plan of that length has. A grid plan is a real plan, so the
# planner's plan can be no longer, and (among the shortest) its margin no
# smaller.

#: Grid plans may lose up to about half a grid step of margin per step.
GRID_MARGIN_SLACK = np.radians(2.0)


def _key(x, period):
    """Orientations as a sorted tuple, rounded, modulo the period."""
    p = round(period, 9)
    r = np.mod(np.round(np.mod(x, period), 9), p)
    return tuple(np.unique(r))


def _push_grid(theta):
    """Effective directions tau of the grid of deltas (2 deg within the cone, and its edges)."""
    lo, hi = 0.5 * np.pi - theta, 0.5 * np.pi + theta
    grid = np.radians(np.arange(0.0, 180.0, 2.0))
    return np.unique(np.concatenate([[lo, hi, 0.5 * np.pi], grid[(grid > lo) & (grid < hi)]]))


def _breakpoint_distance(x, p, period):
    """Distance (radians) from each row of orientations x to p's nearest breakpoint."""
    d = np.abs(np.mod(x[..., None] - p.breakpoints + np.pi, 2 * np.pi) - np.pi)
    return d.min(axis=(-1, -2))


def _merge(nxt, rows, margins, period):
    """Merge outcome rows (sets of orientations) into nxt, keeping the best margin per state."""
    uniq, inv = np.unique(rows, axis=0, return_inverse=True)
    best = np.full(len(uniq), -np.inf)
    np.maximum.at(best, inv.ravel(), margins)
    for row, m in zip(uniq, best):
        k = _key(row, period)
        if nxt.get(k, -np.inf) < m:
            nxt[k] = m


def exhaustive_push(part, mu, max_depth):
    """(shortest grid length, its best margin) for free pushes, or (None, None).

    alpha every 1 deg, delta every 2 deg within 90 +- theta (and the cone edges).
    """
    vote = vote_curve(part)
    P = part.period
    pfs = [push_function(vote, t) for t in _push_grid(np.arctan(mu))]
    pfs = [p for p in pfs if len(p.stable)]
    alphas = np.radians(np.arange(0.0, 360.0, 1.0))
    level = {_key(p.stable, P): np.inf for p in pfs}
    for depth in range(1, max_depth + 1):
        goals = [m for s, m in level.items() if len(s) == 1]
        if goals:
            return depth, max(goals)
        if depth == max_depth:
            return None, None
        nxt = {}
        for s, m in level.items():
            x = np.asarray(s)[None, :] + alphas[:, None]
            for p in pfs:
                rows = np.round(np.mod(p(x), P), 9)
                margins = np.minimum(m, _breakpoint_distance(x, p, P))
                _merge(nxt, rows, margins, P)
        level = nxt
    return None, None


def exhaustive_conveyor(part, mu, max_depth):
    """(shortest grid length, its best margin) for alternating fences, or (None, None).

    beta on a 1-deg grid within the default (jam-checked) range.
    """
    vote = vote_curve(part)
    P = part.period
    theta = np.arctan(mu)
    blo, bhi = FeederSpec("conveyor").checked_beta_range(Friction(mu))
    betas = np.radians(np.arange(np.ceil(np.degrees(blo)), np.degrees(bhi) + 1e-9, 1.0))
    sides = {"left": (push_function(vote, 0.5 * np.pi - theta), np.pi - betas),
             "right": (push_function(vote, 0.5 * np.pi + theta), betas)}
    # state: (orientations relative to the last fence, its side, index of its offset)
    level = {}
    for side, (p, offs) in sides.items():
        if len(p.stable):
            for j in range(len(offs)):
                level[(_key(p.stable, P), side, j)] = np.inf
    for depth in range(1, max_depth + 1):
        goals = [m for s, m in level.items() if len(s[0]) == 1]
        if goals:
            return depth, max(goals)
        if depth == max_depth:
            return None, None
        nxt = {}
        for (x, last, j), m in level.items():
            o_prev = sides[last][1][j]
            side = "right" if last == "left" else "left"
            p, offs = sides[side]
            xin = np.asarray(x)[None, :] + o_prev - offs[:, None]
            rows = np.round(np.mod(p(xin), P), 9)
            margins = np.minimum(m, _breakpoint_distance(xin, p, P))
            for i, (row, mi) in enumerate(zip(rows, margins)):
                k = (_key(row, P), side, i)
                if nxt.get(k, -np.inf) < mi:
                    nxt[k] = mi
        level = nxt
    return None, None


# Margins are those of arcs (see arc_margin): a grid search over arcs gives the
# largest margin an arc plan of a given length has on the grid of shifts.


def _arc_step(p, x0, L, period):
    """(new start, new span, margin) of the arc [x0, x0 + L] under push function p, or None."""
    y0, y1 = _lifted(p, x0), _lifted(p, x0 + L)
    if y1 - y0 >= period - 1e-9:
        return None
    b = np.mod(p.breakpoints, period)
    m = min(np.min(np.mod(x0 - b, period)), np.min(np.mod(b - (x0 + L), period)))
    return float(np.mod(y0, period)), float(y1 - y0), float(m)


def _gap_arcs(values, period):
    v = np.sort(np.unique(np.round(np.mod(values, period), 9)))
    gaps = np.diff(np.append(v, v[0] + period))
    return [(float(v[(g + 1) % len(v)]), float(period - gaps[g])) for g in range(len(v))]


def grid_arc_push(part, mu, depth):
    """Best arc margin of a free-push arc plan of exactly ``depth`` steps on a 0.5 deg grid of shifts."""
    vote = vote_curve(part)
    P = part.period
    pfs = [q for q in (push_function(vote, t) for t in _push_grid(np.arctan(mu))) if len(q.stable)]
    alphas = np.radians(np.arange(0.0, np.degrees(P), 0.5))
    level = {}
    for q in pfs:
        for _, L in _gap_arcs(q.stable, P):
            level[round(L, 9)] = np.inf
    for _ in range(depth - 1):
        nxt = {}
        for L, m in level.items():
            for q in pfs:
                for a in alphas:
                    r = _arc_step(q, a, L, P)
                    if r is not None and r[2] > 1e-9:
                        k = round(r[1], 9)
                        nxt[k] = max(nxt.get(k, -np.inf), min(m, r[2]))
        level = nxt
    return level.get(0.0)


def grid_arc_conveyor(part, mu, depth):
    """Best arc margin of an alternating fence design of exactly ``depth`` fences (beta every 1 deg)."""
    vote = vote_curve(part)
    P = part.period
    theta = np.arctan(mu)
    blo, bhi = FeederSpec("conveyor").checked_beta_range(Friction(mu))
    betas = np.radians(np.arange(np.ceil(np.degrees(blo)), np.degrees(bhi) + 1e-9, 1.0))
    sides = {"left": (push_function(vote, 0.5 * np.pi - theta), np.pi - betas),
             "right": (push_function(vote, 0.5 * np.pi + theta), betas)}
    level = {}
    for side, (q, offs) in sides.items():
        for x0, L in _gap_arcs(q.stable, P):
            for j in range(len(offs)):
                level[(round(x0, 9), round(L, 9), side, j)] = np.inf
    for _ in range(depth - 1):
        nxt = {}
        for (x0, L, last, j), m in level.items():
            side = "right" if last == "left" else "left"
            q, offs = sides[side]
            for i, o in enumerate(offs):
                r = _arc_step(q, x0 + sides[last][1][j] - o, L, P)
                if r is not None and r[2] > 1e-9:
                    k = (round(r[0], 9), round(r[1], 9), side, i)
                    nxt[k] = max(nxt.get(k, -np.inf), min(m, r[2]))
        level = nxt
    goals = [m for (x0, L, _, _), m in level.items() if L == 0.0]
    return max(goals) if goals else None


def test_exhaustive_search_sanity(rect):
    # the test's own search on the worked example: 2 normal pushes, margin 45 - 26.57 deg
    n, m = exhaustive_push(rect, 0.0, 3)
    assert n == 2 and np.degrees(m) == pytest.approx(45.0 - ATAN_HALF_DEG, abs=1e-6)
    assert np.degrees(grid_arc_push(rect, 0.0, 2)) == pytest.approx(45.0 - ATAN_HALF_DEG, abs=1e-6)
    assert exhaustive_push(rect, 0.6, 3)[0] == 1
    assert exhaustive_conveyor(rect, 0.3, 3)[0] == 2


@pytest.mark.parametrize("mu", [0.0, 0.3])
@pytest.mark.parametrize("name, pts", [("rectangle", RECT_VERTICES), ("triangle", TRIANGLE_VERTICES),
                                        ("trapezoid", TRAPEZOID)])
def test_push_plan_is_shortest_with_largest_margin(name, pts, mu):
    part = make_part(pts)
    plan = solve(part, Friction(mu), FeederSpec("push"), n_starts=N_STARTS)
    # up to plan.length - 1 the grid finds nothing: no shorter plan exists
    assert exhaustive_push(part, mu, plan.length - 1) == (None, None), (
        f"{name} mu={mu}: a grid plan shorter than {plan.length} exists")
    # at plan.length the grid finds plans too (the grid is fine enough), none with a larger margin
    n, _ = exhaustive_push(part, mu, plan.length)
    assert n == plan.length
    m = grid_arc_push(part, mu, plan.length)
    if plan.length > 1:
        assert m <= plan.margin + 1e-9, (
            f"{name} mu={mu}: a grid plan of length {n} has margin {np.degrees(m):.4f} deg "
            f"> the plan's {np.degrees(plan.margin):.4f} deg")
        assert m >= plan.margin - GRID_MARGIN_SLACK


@pytest.mark.parametrize("name, pts", [("rectangle", RECT_VERTICES), ("triangle", TRIANGLE_VERTICES)])
def test_conveyor_plan_is_shortest(name, pts):
    part = make_part(pts)
    plan = solve(part, Friction(0.3), seed_spec("conveyor"), n_starts=N_STARTS)
    assert exhaustive_conveyor(part, 0.3, plan.length - 1) == (None, None), (
        f"{name}: a grid conveyor plan shorter than {plan.length} exists")
    assert exhaustive_conveyor(part, 0.3, plan.length)[0] == plan.length


@pytest.mark.parametrize("name, pts", [
    ("rectangle", RECT_VERTICES),
    pytest.param("triangle", TRIANGLE_VERTICES),
])
def test_conveyor_plan_has_largest_margin(name, pts):
    part = make_part(pts)
    plan = solve(part, Friction(0.3), seed_spec("conveyor"), n_starts=N_STARTS)
    m = grid_arc_conveyor(part, 0.3, plan.length)
    assert m is not None
    assert m >= plan.margin - GRID_MARGIN_SLACK
    assert m <= plan.margin + 1e-9, (
        f"{name}: a grid conveyor plan of length {plan.length} has margin {np.degrees(m):.4f} deg "
        f"> the plan's {np.degrees(plan.margin):.4f} deg")


# ---------------------------------------------------------------------------
# a minimum margin trades length for safety
# ---------------------------------------------------------------------------


def test_min_margin_gives_a_safer_longer_plan(bundled_part):
    thin_l = bundled_part("thin-l")
    short = solve(thin_l, Friction(0.3), FeederSpec("push"), n_starts=2000)
    safe = solve(thin_l, Friction(0.3), FeederSpec("push", min_margin=np.radians(3)), n_starts=2000)
    assert short.margin < np.radians(1)
    assert safe.length > short.length
    assert safe.margin >= np.radians(3)
    assert all(s.margin >= np.radians(3) for s in safe.steps[1:])
    assert safe.verification.ok


def test_min_margin_too_large_says_so(rect):
    with pytest.raises(NoPlanError, match="margins of at least 40 deg|keeping 40 deg"):
        solve(rect, Friction(0.0), FeederSpec("push", min_margin=np.radians(40), max_length=4),
              n_starts=1000)


def test_min_margin_holds_for_conveyor_fences_too(bundled_part):
    thin_l = bundled_part("thin-l")
    safe = solve(thin_l, Friction(0.3), seed_spec("conveyor", min_margin=np.radians(3)), n_starts=2000)
    assert safe.margin >= np.radians(3) - 1e-9
    assert safe.verification.ok and safe.verification.min_margin >= np.radians(3) - 1e-6
    finals, ok = simulate_plan(thin_l.hull, thin_l.com, "conveyor", safe.to_dict()["steps"], 0.3,
                               np.random.default_rng(3).uniform(0, 2 * np.pi, 500))
    assert ok.all()
    d = np.abs((finals - safe.final + np.pi) % (2 * np.pi) - np.pi)
    assert np.all(d < FINAL_TOL)


@pytest.mark.parametrize("name", ["bracket.dxf", "cam.svg"])
@pytest.mark.parametrize("model", ["push", "conveyor", "squeeze", "push-grasp"])
def test_bundled_cad_parts_get_verified_plans(bundled_part_file, name, model):
    pf = bundled_part_file(name)
    plan = solve(pf.part, Friction(0.3), FeederSpec(model), n_starts=N_STARTS)
    assert plan.verification.ok and plan.verification.success_fraction == 1.0
    # arcs stay arcs: both CAD parts have curved hulls, so they are re-simulated, not proved
    assert plan.verification.method == ("sampled" if pf.part.curved else "proof")


# ---------------------------------------------------------------------------
# The two margins: the planner's (margin_deg) and the re-simulation's closest boundary
# ---------------------------------------------------------------------------

def _l_bracket_plan(model="push", **kw):
    pf = load_part_file(Path(__file__).resolve().parents[1] / "configs" / "parts" / "l-bracket.yaml")
    kw.setdefault("tolerance", pf.tolerance_class())
    return solve(pf.part, pf.friction, pf.feeder.with_model(model), n_starts=1000, **kw)


def test_the_two_margins_are_named_for_what_they_measure():
    from feederplan.geometry.tolerance import Tolerance

    plan = _l_bracket_plan(tolerance=Tolerance())       # the drawing: its arc before step 2 holds 180 deg too
    d = plan.to_dict()
    assert "min_margin_deg" not in d["verified"]
    assert d["margin_deg"] == pytest.approx(13.799, abs=1e-3)
    # an orientation inside the arc lies next to a boundary inside it: closer than the margin
    assert d["verified"]["closest_boundary_deg"] == pytest.approx(5.855, abs=1e-3)


@pytest.mark.parametrize("model", ["push", "conveyor", "push-grasp"])
def test_a_plan_read_back_keeps_the_planners_margin(model):
    from feederplan.readwrite.plan_file import plan_from_dict

    plan = _l_bracket_plan(model)
    again = plan_from_dict(plan.tolerance.drawn, plan.to_dict(), n_starts=1000)
    assert again.verification.ok
    assert again.margin == pytest.approx(plan.margin, abs=1e-7)      # the file keeps 9 decimals of a degree
    assert [s.margin for s in again.steps] == pytest.approx([s.margin for s in plan.steps], abs=1e-7)
    assert again.to_dict()["margin_deg"] == pytest.approx(plan.to_dict()["margin_deg"], abs=1e-6)


def test_a_bitmap_plans_margin_is_measured_as_the_arc_planners():
    from feederplan.planning.margins import plan_margins

    rect = make_part(RECT_VERTICES)
    plan = solve(rect, Friction(0.0), FeederSpec(), n_starts=1000, planner="bitmap")
    m = plan_margins(rect, vote_curve(rect), plan.period, "push", plan.steps, plan.friction)
    assert plan.margin == pytest.approx(min(m[1:]))
    assert plan.margin <= plan.verification.min_margin + 1e-9 or plan.length == 1
