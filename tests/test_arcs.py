"""Tests for the arc planners (feederplan.planning.arcs, feederplan.planning.fences) and the proof
(feederplan.planning.verify.prove_plan): worked examples, "no plan" as a proof, the
length cap, and seeded random polygons against the set-based oracle
(tests/oracle.py, feederplan 0.1's planner) with every plan proved."""

import os

import numpy as np
import polygons
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from oracle import oracle_length
from shared import TRIANGLE_VERTICES, rect_part, seed_spec

from feederplan.errors import NoPlanError
from feederplan.geometry.part import make_part
from feederplan.mechanics.friction import Friction
from feederplan.mechanics.funnels import push_function
from feederplan.mechanics.vote import vote_curve
from feederplan.planning.arcs import cover, free_plan, span_of, step_map
from feederplan.planning.conveyor import fence_sides
from feederplan.planning.feeder import FeederSpec
from feederplan.planning.fences import fence_plan
from feederplan.planning.push import push_actions
from feederplan.planning.solver import solve
from feederplan.planning.verify import prove_plan

ATAN_HALF = np.arctan(0.5)


def rect_map():
    return step_map([push_function(vote_curve(rect_part()), np.pi / 2)], np.pi)


# ---------------------------------------------------------------------------
# worked examples
# ---------------------------------------------------------------------------


def test_rectangle_step_map_cells_and_outcomes():
    m = rect_map()
    # modulo the half-turn: funnels (63.43, 116.57) -> 90 and (116.57, 243.43) -> 180 = 0
    assert np.degrees(m.lo) == pytest.approx([63.434949, 116.565051], abs=1e-5)
    assert np.degrees(m.hi - m.lo) == pytest.approx([53.130102, 126.869898], abs=1e-5)
    assert np.degrees(m.values) == pytest.approx([0.0, 90.0], abs=1e-9)
    assert np.degrees(m.first_span) == pytest.approx(90.0)


def test_rectangle_runs_width_and_span():
    W, S, i, j = rect_map().runs()
    single = S == 0
    # single cells collapse to one orientation; the widest is the 126.87 deg funnel
    assert np.degrees(W[single].max()) == pytest.approx(180 - 2 * np.degrees(ATAN_HALF))
    # two cells: image span 90 deg
    assert np.degrees(S[~single]) == pytest.approx([90.0, 90.0])


def test_rectangle_two_pushes_with_exact_margin():
    plan = free_plan([rect_map()])
    assert plan.length == 2
    # the 90 deg arc sits in the 126.87 deg funnel: (126.87 - 90) / 2 on both sides
    assert plan.margin == pytest.approx(0.5 * (np.pi - 2 * ATAN_HALF - 0.5 * np.pi), abs=1e-9)
    # with that margin one push collapses exactly the 90 deg the first push leaves
    assert np.degrees(plan.chain[0]) == pytest.approx(90.0, abs=1e-6)
    assert len(plan.steps[-1].orientations) == 1


def test_min_margin_too_large_is_a_proof_of_no_plan():
    with pytest.raises(NoPlanError, match="no plan exists.*keeping 40 deg") as info:
        free_plan([rect_map()], min_margin=np.radians(40))
    assert info.value.reason == "stuck"


def test_max_length_cut_says_the_shortest():
    with pytest.raises(NoPlanError, match=r"no plan of at most 1 step \(the shortest has 2\)") as info:
        free_plan([rect_map()], max_length=1)
    assert info.value.reason == "length"


def test_cover_of_arcs_on_the_circle():
    P = 2 * np.pi
    s, L = cover(np.array([[0.0, 3.0]]), np.array([[1.0, 4.0]]), P)
    assert L[0] == pytest.approx(4.0)        # [0, 4] beats [3, 7]
    s, L = cover(np.array([[0.0, 1.0]]), np.array([[6.0, 7.5]]), P)
    assert L[0] == np.inf                    # the circle is covered
    assert span_of([0.0, np.pi], P)[1] == pytest.approx(np.pi)


def test_triangle_fences_at_mu_03():
    vc = vote_curve(make_part(TRIANGLE_VERTICES))
    fs = fence_sides(vc, 2 * np.pi, Friction(0.3), (np.radians(10), np.radians(70)))
    plan = fence_plan(fs)
    assert plan.length == 4
    assert [s.side for s in plan.steps] in (["left", "right"] * 2, ["right", "left"] * 2)
    assert len(plan.steps[-1].orientations) == 1
    assert plan.margin > np.radians(1)


def test_fences_that_cannot_alternate_have_no_plan(rect):
    # at mu = 3 every left fence rolls the rectangle; alternating fences cannot be built
    vc = vote_curve(rect)
    fs = fence_sides(vc, np.pi, Friction(3.0), (np.radians(5), np.radians(15)))
    assert fs["left"].map is None or fs["right"].map is None
    if fs["left"].map is None and fs["right"].map is None:
        with pytest.raises(NoPlanError, match="rolls"):
            fence_plan(fs)


# ---------------------------------------------------------------------------
# the proof
# ---------------------------------------------------------------------------


def test_proof_rejects_a_broken_plan():
    part = make_part(TRIANGLE_VERTICES)
    plan = solve(part, Friction(0.3), FeederSpec("conveyor"), n_starts=1000)
    assert plan.verification.proved and plan.verification.method == "proof"
    broken = list(plan.steps)
    del broken[1]
    proof = prove_plan(vote_curve(part), part.period, "conveyor", broken, plan.final, Friction(0.3))
    assert not proof.ok and proof.detail.startswith("not proved")


def test_proof_refuses_curved_outlines():
    from feederplan.geometry.sampling import sample_segments
    from feederplan.geometry.segments import Arc
    s = sample_segments([Arc((0, 0), 1, 0, 2 * np.pi)])
    disc = make_part(s.points, outline_curved=s.curved)
    with pytest.raises(ValueError, match="polygon hull"):
        prove_plan(vote_curve(disc), disc.period, "push", [], 0.0, Friction(0.0))


def test_proof_says_when_a_fence_jams():
    part = make_part(TRIANGLE_VERTICES)
    plan = solve(part, Friction(0.3), FeederSpec("conveyor"), n_starts=1000)
    from dataclasses import replace
    steep = [replace(plan.steps[0], beta=np.radians(80))] + list(plan.steps[1:])
    proof = prove_plan(vote_curve(part), part.period, "conveyor", steep, plan.final, Friction(0.3))
    assert not proof.ok and "jams" in proof.detail


# ---------------------------------------------------------------------------
# scale: no cap, every polygon gets its plan
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_200_vertex_polygons_get_their_shortest_push_plan(random_polygon, seed):
    part = make_part(random_polygon(200, seed, "star"))
    plan = solve(part, Friction(0.0), n_starts=2000)
    assert plan.length >= 9            # long plans are normal at mu = 0
    assert plan.verification.proved
    # one step shorter is impossible: the chain with the plan's own margin floor stops short
    with pytest.raises(NoPlanError, match=rf"at most {plan.length - 1} steps \(the shortest has {plan.length}\)"):
        solve(part, Friction(0.0), FeederSpec(max_length=plan.length - 1), n_starts=1000)


def test_a_1000_vertex_polygon_plans_and_proves(random_polygon):
    part = make_part(random_polygon(1000, 5, "star"))
    plan = solve(part, Friction(0.0), n_starts=1000)
    assert plan.verification.proved and plan.length > 10


# ---------------------------------------------------------------------------
# random polygons against the set-based oracle
# ---------------------------------------------------------------------------

FRICTIONS = [Friction(0.0), Friction(0.3), Friction(0.2, 0.4)]
#: The oracle gives up beyond this many states (it is exponential); those cases
#: are checked for a proved plan only.
ORACLE_STATES = 200


def _polygon(kind, n, seed):
    return polygons.random_polygon(n, seed, kind)


@settings(derandomize=True, max_examples=int(os.environ.get("FEEDERPLAN_RANDOM_EXAMPLES", 300)), deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(kind=st.sampled_from(["convex", "star"]), n=st.integers(5, 40), seed=st.integers(0, 2**31 - 1))
def test_random_polygons_arc_length_equals_oracle(kind, n, seed):
    part = make_part(_polygon(kind, n, seed))
    for model in ("push", "conveyor"):
        for friction in FRICTIONS:
            spec = seed_spec(model)
            try:
                plan = solve(part, friction, spec, n_starts=300)
                length = plan.length
                assert plan.verification.proved, plan.verification.proof.detail
            except NoPlanError as err:
                length = None
                ok = ("stuck", "rolls", "not found") if friction.is_range else ("stuck", "rolls")
                assert err.reason in ok, str(err)
            if model == "conveyor" and friction.is_range:
                continue    # see test_conveyor_ranges_are_sound
            want = oracle_length(part, friction, spec, max_length=(length or 12), max_states=ORACLE_STATES)
            if want is not None:
                assert length == want, f"{kind} n={n} seed={seed} {model} mu={friction}: arcs {length}, oracle {want}"


@settings(derandomize=True, max_examples=25, deadline=None)
@given(kind=st.sampled_from(["convex", "star"]), n=st.integers(5, 12), seed=st.integers(0, 2**31 - 1))
def test_conveyor_ranges_are_sound(kind, n, seed):
    # over a friction range a fence's outcome is the union over the range; the arc
    # search is sound (every design is proved) and says when it is not a proof; on
    # these small parts it is not longer than the oracle's
    part = make_part(_polygon(kind, n, seed))
    friction = Friction(0.2, 0.4)
    try:
        plan = solve(part, friction, seed_spec("conveyor"), n_starts=500)
    except NoPlanError as err:
        # never a false proof: over a range the fence search says it is not exhaustive
        assert err.reason in ("not found", "rolls") and ("not a proof" in str(err) or err.reason == "rolls")
        return
    assert plan.verification.proved
    want = oracle_length(part, friction, seed_spec("conveyor"), max_length=plan.length, max_states=ORACLE_STATES)
    assert want is None or plan.length <= want


def test_push_actions_are_friction_proof_when_they_can_be(rect):
    vc = vote_curve(rect)
    maps = push_actions(vc, np.pi, Friction(0.2, 0.4), FeederSpec())
    assert maps and all(m.label.tau_lo == m.label.tau_hi for m in maps)
    th = np.arctan(0.2)
    assert all(abs(m.label.delta - np.pi / 2) <= th + 1e-12 for m in maps)
