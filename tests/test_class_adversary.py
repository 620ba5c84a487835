"""Plans proved for a tolerance class hold on the class's boundary: the adversarial check.

:mod:`feederplan.testing.adversary` moves every vertex by the full tolerance in its own direction,
tilts each hull edge as far as the class allows, puts the centre of mass on its circle and searches
for a part that breaks the plan; it runs each part through its own mechanics (no code of the proof)
and confirms a failure by the integrating brute force. These tests hold the planner's proofs against
it: the worked cases of the issue (an L that the old bounds planned unsoundly, its member, a gear),
every bundled polygon part in every model, and seeded random polygons (the longer run is
``benchmarks/bench_class.py``).
"""

import math

import numpy as np
import pytest
from polygons import random_star_polygon
from shared import BUNDLED_YAML

import feederplan as fp
from feederplan.testing import Member, check_class, check_plan, run_member
from feederplan.testing.adversary import convex_hull

L_OUTLINE = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 2], [0, 2]]
#: The issue's member of the L's class (each vertex within 0.02 of the drawing, the CoM as drawn).
L_MEMBER = [[0.005988, 0.003442], [2.984808, 0.011667], [3.017416, 1.000901], [1.018380, 1.005380],
            [0.986250, 1.991915], [-0.002878, 1.994357]]
POLYGONS = [p for p in BUNDLED_YAML if not fp.load_part_file(p).part.curved]


def _L():
    return fp.make_part(L_OUTLINE, name="L")


# --------------------------------------------------------------------------------------------
# the checker itself


def test_the_checker_breaks_the_plan_the_old_bounds_printed():
    """The 3-push plan printed before (tau widened by the contact's turn only, not the resting edge's
    tilt) fails on the L's class, and the checker finds parts on which it does."""
    steps = [{"alpha_deg": 0.0, "delta_deg": 99.72}, {"alpha_deg": 82.55, "delta_deg": 99.72},
             {"alpha_deg": 75.54, "delta_deg": 99.72}]
    L = _L()
    r = check_class(L.outline, L.com, 0.02, 0.0, steps, math.radians(206.565), 2 * np.pi, [0.25])
    assert not r.ok and "starts end elsewhere" in r.details[0]
    member = Member(np.array(L_MEMBER), np.array([1.25, 0.75]), "issue")
    ok, _, why = run_member(member, steps, 0.25, math.radians(206.565), 2 * np.pi)
    assert not ok and "orientations" in why


def test_the_checker_holds_the_drawn_plan_on_the_drawing():
    L = _L()
    plan = fp.solve(L, fp.Friction(0.25), n_starts=1000)
    drawn = Member(L.outline, L.com, "drawn")
    d = plan.to_dict()
    ok, margin, _ = run_member(drawn, d["steps"], 0.25, plan.final, plan.period, math.radians(1e-6))
    assert ok and math.degrees(margin) == pytest.approx(math.degrees(plan.margin), abs=1e-6)


def test_boundary_parts_lie_on_the_boundary():
    from feederplan.testing import boundary_members

    L = _L()
    ms = boundary_members(L.outline, L.com, 0.02, 0.01, np.random.default_rng(3), 5)
    for m in ms:
        d = np.hypot(*(m.outline - L.outline).T)
        assert np.all(d <= 0.02 + 1e-12)
        assert np.hypot(*(m.com - L.com)) == pytest.approx(0.01, abs=1e-12)
    tilts = [m for m in ms if m.kind == "tilt"]
    assert len(tilts) == 2 * 2 * len(convex_hull(L.outline))
    assert any(np.sum(np.isclose(np.hypot(*(m.outline - L.outline).T), 0.02)) == len(L.outline) for m in ms)


def test_the_hull_is_anticlockwise_without_collinear_points():
    h = convex_hull([[0, 0], [1, 0], [2, 0], [2, 2], [1, 1], [0, 2]])
    assert h.tolist() == [[0, 0], [2, 0], [2, 2], [0, 2]]


# --------------------------------------------------------------------------------------------
# the issue's worked cases


def test_the_L_of_the_issue_is_planned_soundly():
    """mu 0.25, tolerance 0.02, CoM exact: the old bounds printed 3 pushes that failed on 29 of 300
    parts of the class; the plan now holds on every part the checker tries."""
    plan = fp.solve(_L(), fp.Friction(0.25), tolerance=fp.Tolerance(0.02, 0.0), n_starts=1000)
    assert plan.verification.proved and plan.length == 3
    r = check_plan(plan)
    assert r.ok, r.details
    assert r.tried > 100 and r.worst_margin_deg > 0.5


def test_the_member_of_the_issue_is_oriented_by_the_class_plan():
    """The member on which the old plan left 4 orientations: every start ends on one edge, within the
    plan's stated "+-" of its final orientation (by the library's step functions and by brute force)."""
    from feederplan.planning.verify import simulate, stratified_starts
    from feederplan.testing.brute import simulate_plan

    plan = fp.solve(_L(), fp.Friction(0.25), tolerance=fp.Tolerance(0.02, 0.0), n_starts=1000)
    member = fp.make_part(L_MEMBER, com=[1.25, 0.75], name="member")
    within = math.radians(plan.to_dict()["final"]["within_deg"])
    starts = stratified_starts(3600)
    x, _ = simulate(fp.vote_curve(member), plan.model, plan.steps, 0.25, starts)
    off = np.abs((x - plan.final + math.pi) % (2 * math.pi) - math.pi)
    assert np.ptp(x) < 1e-9 and np.all(off <= within)
    steps = [s.to_dict() for s in plan.steps]
    phi, ok = simulate_plan(member.hull, member.com, "push", steps, 0.25, starts)
    assert ok.all() and np.all(np.abs((phi - plan.final + math.pi) % (2 * math.pi) - math.pi) <= within + 1e-3)


def _gear(n=24, tip=23.0, root=20.0, bore=5.0):
    """A 24-tooth gear, pointed teeth, with a bore, rounded to 3 decimals (so only 4-fold as drawn)."""
    step = 2 * np.pi / n
    pts = [[round(r * math.cos(k * step + da), 3), round(r * math.sin(k * step + da), 3)]
           for k in range(n) for da, r in ((-0.5 * step, root), (-0.25 * step, root), (0.0, tip),
                                           (0.25 * step, root))]
    hole = [[round(bore * math.cos(t), 3), round(bore * math.sin(t), 3)]
            for t in np.linspace(0, 2 * np.pi, 32, endpoint=False)]
    return fp.make_part(pts, holes=[hole], name="gear")


def test_a_gear_gets_a_plan_not_nothing_to_orient():
    gear = _gear()
    plan = fp.solve(gear, fp.Friction(0.3), tolerance=fp.Tolerance(0.046, 0.046), n_starts=1000)
    assert not plan.to_dict().get("nothing_to_orient") and plan.length == 1
    assert plan.verification.proved and math.degrees(plan.period) == pytest.approx(15.0)
    assert check_plan(plan, n_random=8).ok


def test_no_plan_exists_only_with_a_witness(run_cli, write_part):
    """The 2 x 1 rectangle at mu 0 with one fixed push direction... has no plan as drawn: a witness.
    The L-bracket at a tolerance of 1.5 mm has no proved plan, and says so without claiming none exists."""
    path = write_part("name: rect\noutline:\n  polygon: [[0, 0], [2, 0], [2, 1], [0, 1]]\nfriction: {mu: 3}\n"
                      "feeder: {delta_deg: [10, 20]}\ntolerance: 0.001\n")
    code, _, err = run_cli(["solve", path])
    assert code == 1 and "no plan exists for every part within 0.001 mm" in err
    assert "the drawing itself, a part of the class, has none" in err
    code, _, err = run_cli(["solve", "configs/parts/l-bracket.yaml", "--tolerance", "1.5", "--com-tolerance", "1.5"])
    assert code == 1 and "no plan can be proved for every part within 1.5 mm of the drawing" in err
    assert "no plan exists" not in err
    assert "the largest tolerance with a plan is about --tolerance" in err
    assert "the drawing's own plan (3 pushes, --tolerance 0) holds on" in err


# --------------------------------------------------------------------------------------------
# every bundled polygon part, every model; seeded random polygons


@pytest.mark.parametrize("path", POLYGONS, ids=lambda p: p.stem)
@pytest.mark.parametrize("model", fp.model_names())
@pytest.mark.parametrize("relative", [1e-3, 5e-3])
def test_no_bundled_plan_breaks_on_its_class(path, model, relative):
    pf = fp.load_part_file(path)
    t = relative * pf.part.size
    try:
        plan = fp.solve(pf.part, pf.friction, fp.FeederSpec(model), tolerance=fp.Tolerance(t, t), n_starts=500)
    except fp.NoPlanError:
        pytest.skip("no plan can be proved for this class")
    if plan.length == 0:
        return
    r = check_plan(plan, n_random=12, n_search=1, passes=1)
    assert r.ok, r.details


CASES = [("push", 0.0), ("push", 0.3), ("push", 0.6), ("conveyor", 0.0), ("conveyor", 0.3)]


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("model, mu", CASES)
@pytest.mark.parametrize("relative", [1e-3, 5e-3])
def test_no_plan_for_a_random_polygon_breaks_on_its_class(seed, model, mu, relative):
    rng = np.random.default_rng(seed)
    part = fp.make_part(random_star_polygon(int(rng.integers(6, 17)), 1000 + seed), name=f"star{seed}")
    t = relative * part.size
    spec = fp.FeederSpec(model, tails=False) if model == "conveyor" else fp.FeederSpec(model)
    try:
        plan = fp.solve(part, fp.Friction(mu), spec, tolerance=fp.Tolerance(t, t), n_starts=200)
    except fp.NoPlanError:
        pytest.skip("no plan can be proved for this class")
    r = check_plan(plan, n_random=12, n_search=1, passes=1, seed=seed)
    assert r.ok, r.details


@pytest.mark.parametrize("model, tails", [("push", None), ("conveyor", True), ("conveyor", False), ("push-grasp", None)])
@pytest.mark.parametrize("name", ["l-bracket", "thin-l", "trapezoid"])
def test_no_plan_over_a_friction_range_breaks_on_its_class(name, model, tails):
    """Over mu 0.2:0.4 a part of the class meets every friction value of the range: the checker runs
    both ends (a step's outcome over a range is the union over it, and both ends are its extremes)."""
    pf = fp.load_part_file(f"configs/parts/{name}.yaml")
    t = 1e-3 * pf.part.size
    spec = fp.FeederSpec(model) if tails is None else fp.FeederSpec(model, tails=tails)
    try:
        plan = fp.solve(pf.part, fp.Friction(0.2, 0.4), spec, tolerance=fp.Tolerance(t, t), n_starts=500)
    except fp.NoPlanError:
        pytest.skip("no plan can be proved for this class over the range")
    r = check_plan(plan, n_random=12, n_search=1, passes=1)
    assert r.ok, r.details
