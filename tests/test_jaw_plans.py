"""Squeeze and push-grasp plans (models ``squeeze`` and ``push-grasp`` on the arc planner).

Worked examples with known answers, Goldberg's O(n) bound on random polygons,
squeeze lengths against an independent set-based search (Goldberg's
algorithm as the peer runs it), push-grasp plans for concave parts proved with
the true centre of mass (and a hull-centroid plan that is not), plan files,
JSON and the CLI; and, with MuJoCo, a bundled squeeze plan at full size.
"""

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from polygons import convex_polygon, star_polygon
from shared import TRIANGLE_VERTICES

from feederplan.cli.main import main
from feederplan.errors import ConfigError
from feederplan.geometry.part import make_part
from feederplan.mechanics.friction import Friction
from feederplan.mechanics.squeeze import (
    jaw_period,
    squeeze_function,
)
from feederplan.mechanics.vote import vote_curve
from feederplan.planning.feeder import FeederSpec
from feederplan.planning.solver import solve
from feederplan.planning.verify import prove_plan
from feederplan.readwrite.config import load_part_file
from feederplan.readwrite.plan_file import plan_from_dict

TRIANGLE = make_part(TRIANGLE_VERTICES, name="triangle")


def test_rectangle_has_a_two_step_squeeze_plan(rect):
    plan = solve(rect, Friction(0.3), FeederSpec("squeeze"), n_starts=2000)
    assert plan.length == 2 and plan.verification.proved
    assert [s.action for s in plan.steps] == ["squeeze", "squeeze"]
    # the long edges: orientation 0 modulo the half turn (symmetry and squeeze agree)
    assert plan.period == pytest.approx(np.pi)
    assert min(plan.final, np.pi - plan.final) < 1e-9
    assert plan.jaw_ambiguity == ()
    # 45 deg apart: the 90 deg arc sits in the 126.87 deg squeeze funnel, 18.43 deg from each end
    assert np.degrees(plan.margin) == pytest.approx(18.434949, abs=1e-5)


def test_a_triangle_squeeze_plan_leaves_a_half_turn_open():
    plan = solve(TRIANGLE, Friction(0.0), FeederSpec("squeeze"), n_starts=2000)
    assert plan.verification.proved and plan.period == pytest.approx(np.pi)
    a, b = plan.jaw_ambiguity
    assert abs(b - a) == pytest.approx(np.pi)
    d = plan.to_dict()
    assert d["final"]["modulo_deg"] == pytest.approx(180.0)
    assert sorted(d["final"]["either_deg"]) == pytest.approx(sorted(np.degrees([a, b]) % 360))
    assert np.shape(d["final"]["jaw_contacts"]) == (2, 2)
    assert all(set(s) >= {"alpha_deg", "action"} for s in d["steps"])
    # a push-grasp sees the centre of mass: the same part is oriented modulo 360
    pg = solve(TRIANGLE, Friction(0.0), FeederSpec("push-grasp"), n_starts=2000)
    assert pg.period == pytest.approx(2 * np.pi) and pg.jaw_ambiguity == ()
    assert pg.verification.proved


def test_squeeze_plans_do_not_depend_on_friction():
    lengths = {solve(TRIANGLE, Friction(mu), FeederSpec("squeeze"), n_starts=1000).length
               for mu in (0.0, 0.3, 1.0)}
    assert len(lengths) == 1


# ---------------------------------------------------------------------------
# Goldberg: O(n) squeezes; lengths as Goldberg's algorithm finds them
# ---------------------------------------------------------------------------


def _set_search(f, period, max_depth=12):
    """Breadth-first over SETS of orientations under shifted copies of f (Goldberg 1993).

    The outcome of a shift is constant between the shifts where a point of
    the set meets a breakpoint, so the middles of those cells are tried.
    """
    b = np.mod(np.asarray(f.breakpoints), period)

    def key(x):
        return tuple(np.unique(np.round(np.mod(x, period), 7)))

    level = {key(f.stable)}
    for depth in range(1, max_depth + 1):
        if any(len(s) == 1 for s in level):
            return depth
        nxt = set()
        for s in level:
            x = np.asarray(s)
            ev = np.sort(np.mod(b[None, :] - x[:, None], period).ravel())
            mids = 0.5 * (ev + np.append(ev[1:], ev[0] + period))
            for a in mids:
                nxt.add(key(f(x + a)))
        level = nxt
    return None


@settings(derandomize=True, max_examples=40, deadline=None)
@given(n=st.integers(3, 9), seed=st.integers(0, 2**31 - 1))
def test_squeeze_lengths_equal_goldbergs_on_convex_polygons(n, seed):
    part = make_part(convex_polygon(n, seed))
    plan = solve(part, Friction(0.0), FeederSpec("squeeze"), n_starts=500)
    assert plan.verification.proved
    assert plan.length == _set_search(squeeze_function(part), jaw_period(part))


@settings(derandomize=True, max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kind=st.sampled_from(["convex", "star"]), n=st.integers(3, 40), seed=st.integers(0, 2**31 - 1))
def test_squeeze_plans_are_at_most_2n_long(kind, n, seed):
    pts = (convex_polygon if kind == "convex" else star_polygon)(n, seed)
    part = make_part(pts)
    plan = solve(part, Friction(0.0), FeederSpec("squeeze"), n_starts=500)
    assert plan.verification.proved
    assert plan.length <= 2 * len(part.hull)


# ---------------------------------------------------------------------------
# push-grasp with the true centre of mass
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["thin-l", "l-bracket"])
def test_push_grasp_plans_for_concave_parts_use_the_true_centre_of_mass(bundled_part_file, name):
    pf = bundled_part_file(name)
    part = pf.part
    plan = solve(part, pf.friction, FeederSpec("push-grasp"), n_starts=5000)
    assert plan.verification.proved and plan.verification.success_fraction == 1.0
    # the true centre of mass is not the hull's centroid for these parts
    assert np.linalg.norm(part.com - part.hull_centroid) > 0.5


def test_a_hull_centroid_push_grasp_plan_fails_on_a_concave_part(bundled_part_file):
    # the peer's mistake: plan about the hull's centroid, run on the real part
    failures = 0
    for name in ("thin-l", "l-bracket"):
        pf = bundled_part_file(name)
        real = pf.part
        wrong = make_part(real.outline, com=real.hull_centroid, name=name)
        plan = solve(wrong, pf.friction, FeederSpec("push-grasp"), n_starts=1000)
        proof = prove_plan(vote_curve(real), real.period, "push-grasp", plan.steps, plan.final, pf.friction,
                           part=real)
        failures += not proof.ok
    assert failures >= 1


# ---------------------------------------------------------------------------
# files and the command line
# ---------------------------------------------------------------------------


def test_jaw_plan_files_round_trip(bundled_part_file):
    pf = bundled_part_file("l-bracket")
    for model in ("squeeze", "push-grasp"):
        plan = solve(pf.part, pf.friction, FeederSpec(model), n_starts=1000)
        again = plan_from_dict(pf.part, json.loads(json.dumps(plan.to_dict())), n_starts=1000)
        assert again.verification.ok and again.verification.proved
        assert again.length == plan.length and again.model == model


@pytest.mark.parametrize("step, msg", [
    ({"alpha_deg": 0.0}, "steps[0].action: expected 'squeeze', got None"),
    ({"alpha_deg": 0.0, "action": "push-grasp"}, "steps[0].action: expected 'squeeze'"),
    ({"action": "squeeze"}, "steps[0].alpha_deg: expected a number, got nothing"),
])
def test_bad_jaw_plan_files(rect, step, msg):
    data = {"model": "squeeze", "mu": 0.3, "steps": [step], "final": {"orientation_deg": 0.0}}
    with pytest.raises(ConfigError, match=msg.replace("[", r"\[").replace("]", r"\]")):
        plan_from_dict(rect, data, where="plan.yaml", n_starts=1000)


@pytest.mark.parametrize("model", ["squeeze", "push-grasp"])
def test_cli_solves_jaw_models(parts_dir, model, capsys, tmp_path):
    out_file = tmp_path / "plan.yaml"
    code = main(["solve", str(parts_dir / "l-bracket.yaml"), "--model", model, "--starts", "1000",
                 "-o", str(out_file)])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert f"plan for l-bracket: 3 {model}" in out and "proved: every orientation" in out
    assert "between the jaws: " in out and "resting on" not in out
    if model == "squeeze":
        assert "a squeeze cannot tell these apart" in out
    assert out_file.exists()
    code = main(["solve", str(parts_dir / "l-bracket.yaml"), "--model", model, "--json", "--starts", "1000"])
    d = json.loads(capsys.readouterr()[0])
    assert d["model"] == model and {s["action"] for s in d["steps"]} == {model}


def _jaw_heights(part, phi, points):
    """Heights of body-frame points with the part at orientation phi (the jaw frame)."""
    p = np.atleast_2d(np.asarray(points, dtype=float))
    return p[:, 0] * math.sin(phi) + p[:, 1] * math.cos(phi)


@pytest.mark.parametrize("name, line", [
    ("right-triangle", "between the jaws: edge (0, 3) - (4, 0) on one jaw, vertex (0, 0) on the other"),
    ("thin-l", "between the jaws: edge (1, 10) - (10, 1) on one jaw, vertex (0, 0) on the other"),
])
def test_squeeze_final_names_what_touches_each_jaw(parts_dir, capsys, name, line):
    """Between jaws nothing rests: the final line names the edge flush with one jaw and the vertex on the
    other, and the JSON's ``final.jaws`` says which jaw, each checked against the rotated hull."""
    code = main(["solve", str(parts_dir / f"{name}.yaml"), "--model", "squeeze", "--starts", "1000"])
    out = capsys.readouterr().out
    assert code == 0
    (final,) = [t for t in out.splitlines() if t.startswith("final: ")]
    assert final.endswith(line) and "resting on" not in out
    assert main(["solve", str(parts_dir / f"{name}.yaml"), "--model", "squeeze", "--starts", "1000", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)["final"]
    part = load_part_file(parts_dir / f"{name}.yaml").part
    phi = math.radians(d["orientation_deg"])
    hull_y = _jaw_heights(part, phi, part.hull)
    jaws = d["jaws"]
    assert set(jaws) == {"lower", "upper"}
    for which, level in (("lower", hull_y.min()), ("upper", hull_y.max())):
        ((kind, pts),) = jaws[which].items()
        assert np.allclose(_jaw_heights(part, phi, pts), level, atol=1e-9 * part.size), which
    assert "edge" in jaws["upper"] and "vertex" in jaws["lower"]     # as the plan picture draws it
    assert d["edge"] == jaws["upper"]["edge"]                          # the highlighted edge is the upper jaw's
    assert jaws["lower"]["vertex"] == [0.0, 0.0]


def test_push_grasp_final_names_the_lower_and_upper_jaw(parts_dir, capsys):
    """A push-grasp knows the part's half: the jaws are named."""
    assert main(["solve", str(parts_dir / "right-triangle.yaml"), "--model", "push-grasp", "--starts", "1000"]) == 0
    out = capsys.readouterr().out
    (final,) = [t for t in out.splitlines() if t.startswith("final: ")]
    assert final.endswith("between the jaws: edge (4, 0) - (0, 3) on the lower jaw, vertex (0, 0) on the upper one")


def test_cli_rejects_the_bitmap_planner_for_jaws(parts_dir, capsys):
    code = main(["solve", str(parts_dir / "rectangle.yaml"), "--model", "squeeze", "--planner", "bitmap"])
    err = capsys.readouterr()[1]
    assert code == 2 and err.count("\n") == 1 and "bitmap planner plans pushes and fences" in err
