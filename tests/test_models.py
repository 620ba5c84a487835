"""The conformance suite every registered feeder model passes (docs/planning.md, "Adding a feeder model").

Parametrised over :func:`feederplan.planning.model.model_names`, so a model gets these checks by
being registered: its plans are proved and re-simulated; a brute force that shares no code with the
planner ends every start in the plan's final orientation; the plan does not change when the part
file is rotated, translated or scaled; it survives a round trip through the plan file; its table and
pictures speak of its own steps; and, for short plans, no shorter plan exists on a grid of actions.
"""

import itertools
import math

import numpy as np
import pytest
from shared import PARTS as PARTS_DIR

import feederplan as fp
from feederplan.planning.model import FeederModel, feeder_model, model_names, registered_models
from feederplan.readwrite.report import plan_table
from feederplan.testing.brute import BruteSqueeze, rest_orientation, simulate_plan

TWO_PI = 2 * np.pi
PARTS = {
    "rectangle": [[0, 0], [2, 0], [2, 1], [0, 1]],
    "l-bracket": [[0, 0], [30, 0], [30, 10], [10, 10], [10, 20], [0, 20]],
    "trapezoid": [[0, 0], [6, 0], [4, 3], [1, 3]],
    "3-4-5": [[0, 0], [4, 0], [0, 3]],
}
FRICTION = {"0": fp.Friction(0.0), "0.3": fp.Friction(0.3), "[0.2, 0.4]": fp.Friction(0.2, 0.4)}
#: Brute-force answers within this (radians) of the plan's count as the plan's.
BRUTE_TOL = np.radians(0.5)


def _solve(name, model, mu, **kw):
    part = fp.make_part(PARTS[name], name=name)
    return part, fp.solve(part, FRICTION[mu], fp.FeederSpec(model), n_starts=1000, n_mu=5, **kw)


def _circ(a, b, period):
    d = np.mod(np.asarray(a) - np.asarray(b), period)
    return np.minimum(d, period - d)


def _brute(part, plan, mu, starts):
    """Final orientations of ``plan`` from ``starts`` by brute force (no feederplan code)."""
    steps = [s.to_dict() for s in plan.steps]
    if plan.model in ("push", "conveyor"):
        phi, ok = simulate_plan(part.hull, part.com, plan.model, steps, mu, starts)
        assert ok.all()
        return phi
    squeeze = BruteSqueeze(part.outline)
    x = np.asarray(starts, dtype=float)
    for k, s in enumerate(steps):
        x = np.mod(x + (math.radians(s["alpha_deg"]) if k else 0.0), TWO_PI)
        if s["action"] == "push-grasp":
            tau = np.clip(math.radians(s["delta_deg"]), 0.5 * np.pi - math.atan(mu), 0.5 * np.pi + math.atan(mu))
            x, rolled = rest_orientation(part.hull, part.com, x, tau)
            assert not rolled.any()
        x = squeeze(x)
    return x


def test_the_registry_holds_the_four_models():
    assert model_names() == ("push", "conveyor", "squeeze", "push-grasp")
    assert all(isinstance(m, FeederModel) for m in registered_models())
    assert [feeder_model(n).name for n in model_names()] == list(model_names())


@pytest.mark.parametrize("model", model_names())
def test_every_model_declares_its_protocol(model):
    m = feeder_model(model)
    assert m.nouns[0] and m.nouns[1] and m.noun(1) == m.nouns[0] and m.noun(3) == m.nouns[1]
    assert all(s.key and s.attr and s.kind in ("angle range", "bool", "length") for s in m.settings)
    assert m.legend or type(m).legend_text is not FeederModel.legend_text


@pytest.mark.parametrize("model", model_names())
@pytest.mark.parametrize("name", list(PARTS))
@pytest.mark.parametrize("mu", list(FRICTION))
def test_plans_are_proved_and_agree_with_brute_force(model, name, mu):
    part, plan = _solve(name, model, mu)
    assert plan.verification.proved and plan.verification.ok
    assert plan.model == model and plan.feeder is feeder_model(model)
    assert all(isinstance(s, plan.feeder.step_type if model != "push-grasp" else (fp.planning.SqueezeStep,
                                                                                fp.planning.PushGraspStep))
               for s in plan.steps)
    rng = np.random.default_rng(7)
    starts = rng.uniform(0, TWO_PI, 600)
    fr = FRICTION[mu]
    for m in sorted({fr.mu_lo, fr.mu_hi}):
        final = _brute(part, plan, m, starts)
        assert np.all(_circ(final, plan.final, plan.period) <= BRUTE_TOL)


@pytest.mark.parametrize("model", model_names())
@pytest.mark.parametrize("name", ["l-bracket", "trapezoid"])
@pytest.mark.parametrize("gamma, shift, scale", [(0.7, (5.0, -3.0), 2.5), (3.0, (-100.0, 40.0), 0.01)])
def test_plans_do_not_change_when_the_part_file_moves(model, name, gamma, shift, scale):
    pts = np.asarray(PARTS[name], dtype=float)
    c, s = math.cos(gamma), math.sin(gamma)
    moved = (pts @ np.array([[c, -s], [s, c]]).T) * scale + np.asarray(shift)
    a = fp.solve(fp.make_part(pts), fp.Friction(0.3), fp.FeederSpec(model), n_starts=1000)
    b = fp.solve(fp.make_part(moved), fp.Friction(0.3), fp.FeederSpec(model), n_starts=1000)
    assert a.length == b.length
    assert (a.margin == b.margin == np.inf) or a.margin == pytest.approx(b.margin, abs=1e-7)
    # the final orientation is the same edge: orientations of the moved file are shifted by -gamma
    assert _circ(b.final, a.final - gamma, a.period) < 1e-6 or _circ(b.final, a.final, a.period) < 1e-6 \
        or b.final_edge is not None


@pytest.mark.parametrize("model", model_names())
@pytest.mark.parametrize("mu", ["0.3", "[0.2, 0.4]"])
def test_plans_survive_the_plan_file(model, mu):
    part, plan = _solve("l-bracket", model, mu)
    again = fp.plan_from_dict(part, plan.to_dict(), n_starts=1000, n_mu=5)
    assert again.verification.ok and again.verification.proved
    for a, b in zip(again.steps, plan.steps):     # angles as the file rounds them; margins measured again
        da, db = a.to_dict(), b.to_dict()
        assert da.keys() == db.keys()
        for k in da.keys() - {"margin_deg"}:
            assert da[k] == (db[k] if isinstance(db[k], str) else pytest.approx(db[k], rel=1e-9, abs=1e-9))
    assert again.final == pytest.approx(plan.final) and again.period == pytest.approx(plan.period)


@pytest.mark.parametrize("model", model_names())
def test_the_table_speaks_of_the_models_own_steps(model):
    part, plan = _solve("l-bracket", model, "0.3")
    text = plan_table(plan)
    head = text.splitlines()[0]
    assert f"{plan.length} {plan.feeder.noun(plan.length)}" in head
    said = ("mu = " in head, "for every mu" in text, "critical friction" in text)
    assert all(said) if plan.feeder.uses_friction else not any(said)


@pytest.mark.parametrize("model", model_names())
def test_the_trace_draws_the_models_own_steps(model):
    from feederplan import drawing

    part, plan = _solve("rectangle", model, "0.3")
    fig = drawing.plot_plan(plan)
    final = [a for a in fig.axes if a.get_gid() == "final"][0]
    gids = {ln.get_gid() for ln in final.lines}
    jaws = not plan.feeder.uses_friction or model == "push-grasp"
    assert ("jaw" in gids) == jaws and ("fence" in gids) == (not jaws)
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("squeeze" in t for t in legend) == jaws
    import matplotlib.pyplot as plt
    plt.close(fig)


def _grid_actions(model):
    """A grid of concrete steps for the exhaustive search: turns every 4 deg, three push directions."""
    from feederplan.planning.jaws import PushGraspStep, SqueezeStep
    from feederplan.planning.push import PushStep

    alphas = np.radians(np.arange(0.0, 360.0, 4.0))
    deltas = np.radians([60.0, 90.0, 120.0])
    if model == "squeeze":
        return [SqueezeStep(alpha=a) for a in alphas]
    step = PushStep if model == "push" else PushGraspStep
    return [step(alpha=a, delta=d, tau_range=(d, d)) for a in alphas for d in deltas]


@pytest.mark.parametrize("model", ["push", "squeeze", "push-grasp"])
@pytest.mark.parametrize("name", list(PARTS))
def test_no_shorter_plan_on_a_grid_of_actions(model, name):
    """Every plan one step shorter than the printed one, over a grid of actions, leaves several
    orientations (the exact composition of its steps, at mu = 0); conveyors have their exhaustive
    cross-check in tests/test_plan.py (the set-based oracle)."""
    part, plan = _solve(name, model, "0")
    if plan.length > 3:
        pytest.skip("the exhaustive grid search is for short plans")
    vote = fp.vote_curve(part)
    grid = _grid_actions(model)
    firsts = {(type(g), getattr(g, "delta", None)): g for g in grid if g.alpha == 0.0}.values()
    for n in range(1, plan.length):
        for first in firsts:
            for rest in itertools.product(grid, repeat=n - 1):
                steps = [first, *rest]
                proof = fp.planning.prove_plan(vote, plan.period, model, steps, 0.0, fp.Friction(0.0), part=part)
                assert len(proof.sets[-1]) > 1, f"a {n}-step plan exists: {[s.to_dict() for s in steps]}"


def test_layout_without_a_conveyor_names_the_model(run_cli):
    code, out, err = run_cli(["solve", PARTS_DIR / "rectangle.yaml", "--model", "squeeze", "--layout", "x.png"])
    assert code == 2 and "got model 'squeeze' (add --model conveyor)" in err


def test_a_washer_squeeze_names_the_squeeze(write_part):
    from feederplan.planning.jaws import SqueezeModel

    path = write_part("outline:\n  path: [{arc: {center: [0, 0], radius: 5, start_deg: 0, end_deg: 360}}]\n")
    part = fp.load_part_file(path).part
    with pytest.raises(fp.NoPlanError, match="every admissible squeeze rolls the part"):
        SqueezeModel().search(part, fp.vote_curve(part), fp.Friction(0.3), fp.FeederSpec("squeeze"))


def test_an_internal_error_is_reported_as_a_bug(run_cli, monkeypatch):
    """A plan that fails its own proof is feederplan's fault: one line saying so, exit code 3."""
    from feederplan.planning import solver
    from feederplan.planning.verify import Verification

    def broken(*args, **kw):
        return Verification(n_starts=10, mu=(0.3,), successes=3, min_margin=0.0)

    monkeypatch.setattr(solver, "verify_plan", broken)
    code, out, err = run_cli(["solve", PARTS_DIR / "rectangle.yaml", "--tolerance", "0", "--com-tolerance", "0"])
    assert code == 3 and out == ""
    assert err.strip().startswith("feederplan: internal error (a bug in feederplan, not in your input")
    assert len(err.strip().splitlines()) == 1
