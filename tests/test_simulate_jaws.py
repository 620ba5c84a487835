"""MuJoCo parallel-jaw rig: squeezes and push-grasps against feederplan.mechanics.squeeze.

As docs/simulation.md advises, the rig is tested across a known threshold (the
2 x 1 rectangle's squeeze breakpoint at atan 2 = 63.43 deg), not only on
random samples. The plan check runs 20 starts with FEEDERPLAN_SIM_FULL=1
and 5 otherwise.
"""

import math
import os
from dataclasses import fields
from types import SimpleNamespace

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from feederplan import sim  # noqa: E402
from feederplan.errors import FeederplanError  # noqa: E402
from feederplan.geometry.part import make_part  # noqa: E402
from feederplan.mechanics.friction import Friction  # noqa: E402
from feederplan.mechanics.squeeze import push_grasp_function, squeeze_function  # noqa: E402

FULL = os.environ.get("FEEDERPLAN_SIM_FULL") == "1"
#: Measured orientations within this of the rules' count as agreeing (soft contacts tilt an edge).
AGREE = math.radians(1.0)


def circ(a, b, period=2 * np.pi):
    d = (a - b) % period
    return min(d, period - d)


def same_result(a, b):
    """Two results of squeeze_once are equal in every field but the CPU time."""
    return all(np.array_equal(getattr(a, f.name), getattr(b, f.name), equal_nan=True)
               for f in fields(a) if f.name != "cpu_time")


def test_jaw_rig_follows_simulation_md(rect):
    rig = sim.make_jaw_rig(rect)
    m = rig.model
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert m.opt.timestep == pytest.approx(1e-3) and m.opt.noslip_iterations == 20
    assert m.nmocap == 0 and m.nu == 0
    assert all(m.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE for j in rig.slides)
    assert np.all(m.geom_contype == 0) and np.all(m.geom_conaffinity == 0)
    assert m.npair == 2 + 4 and np.all(m.pair_dim == 3)
    assert m.body_mass[m.body("part").id] == pytest.approx(sim.PART_MASS)
    assert rig.jaw_half_length > sim.MAX_JAW_PUSH + sim.PART_SIZE


@pytest.mark.parametrize("phi0", [10.0, 40.0, 62.9, 64.0, 100.0, 116.0, 117.1, 200.0, 300.0])
def test_squeeze_matches_the_squeeze_function(rect, phi0):
    """Both sides of the rectangle's breakpoints at 63.43 and 116.57 deg."""
    phi0 = math.radians(phi0)
    want = float(squeeze_function(rect)(np.array([phi0]))[0])
    r = sim.squeeze_once(rect, phi0)
    assert r.settled and not r.rolled and math.isnan(r.pushed)
    assert circ(r.phi, want) < AGREE
    # the jaws hold it across the width d(want): 1 on the long edges, 2 on the short ones
    assert r.opening == pytest.approx(1.0 if circ(want, 0.0, np.pi) < 0.1 else 2.0, abs=0.01)
    assert r.poses.shape[1] == 4 and r.jaws.shape == (len(r.poses), 2)
    assert np.all(np.diff(r.jaws[:, 1] - r.jaws[:, 0]) <= 1e-9)       # the jaws only close
    assert r.cpu_time > 0


def test_squeeze_stalls_at_a_tie(bundled_part):
    """The L-bracket from 230 deg: d falls towards 206.57 deg, where its hull's
    diagonal is flush and d stops falling at first order; the part stalls
    there (feederplan.mechanics.squeeze, ties='stall'), not at 180 deg (Goldberg)."""
    part = bundled_part("l-bracket")
    tie = math.degrees(math.atan2(10, 20)) + 180.0
    s, g = squeeze_function(part), squeeze_function(part, ties="goldberg")
    x = np.radians([230.0])
    assert math.degrees(s(x)[0]) == pytest.approx(tie) and math.degrees(g(x)[0]) == pytest.approx(180.0)
    r = sim.squeeze_once(part, float(x[0]))
    assert r.settled and circ(r.phi, math.radians(tie)) < AGREE


@pytest.mark.parametrize("name, phi0", [("rectangle", 30.0), ("rectangle", 70.0), ("thin-l", 100.0),
                                        ("thin-l", 200.0), ("l-bracket", 300.0)])
def test_push_grasp_matches_the_push_grasp_function(bundled_part, rect, name, phi0):
    part = rect if name == "rectangle" else bundled_part(name)
    phi0 = math.radians(phi0)
    pg = push_grasp_function(part, math.pi / 2)
    assert pg.margin(np.array([phi0]))[0] > math.radians(5)
    r = sim.squeeze_once(part, phi0, push_first=True, mu=0.3)
    assert r.settled and r.push_first
    assert circ(r.pushed, float(pg.push(np.array([phi0]))[0])) < AGREE
    assert circ(r.phi, float(pg(np.array([phi0]))[0])) < AGREE


@pytest.mark.parametrize("kw, msg", [
    (dict(delta=0.0), r"delta: expected a push direction in \(0, 180\) deg, got 0 deg"),
    (dict(mu=-0.1), "mu: expected a finite friction coefficient >= 0, got -0.1"),
    (dict(squeeze_mu=float("nan")), "squeeze_mu: expected a finite friction coefficient >= 0, got nan"),
])
def test_squeeze_once_rejects_bad_input(rect, kw, msg):
    with pytest.raises(FeederplanError, match=msg):
        sim.squeeze_once(rect, 0.3, **kw)


def test_squeeze_once_rejects_another_parts_rig(rect):
    other = make_part([[0, 0], [3, 0], [3, 1], [0, 1]], name="other")
    with pytest.raises(FeederplanError, match="rig: expected a rig built for part 'rectangle', got one for 'other'"):
        sim.squeeze_once(rect, 0.3, rig=sim.make_jaw_rig(other))


def test_one_jaw_rig_serves_concurrent_calls(rect):
    """The cached jaw rig is reentrant: a squeeze and push-grasps with other
    directions and frictions, run at once from threads, give exactly the serial results."""
    from concurrent.futures import ThreadPoolExecutor

    rig = sim.make_jaw_rig(rect)
    axis, friction = rig.model.jnt_axis.copy(), rig.model.pair_friction.copy()
    cases = [dict(phi0=math.radians(40.0)),
             dict(phi0=math.radians(30.0), push_first=True, delta=math.radians(80.0), mu=0.3),
             dict(phi0=math.radians(250.0), push_first=True, delta=math.radians(100.0), mu=0.8)]

    def squeeze(kw):
        return sim.squeeze_once(rect, rig=rig, max_time=2.0, **kw)

    serial = [squeeze(kw) for kw in cases]
    with ThreadPoolExecutor(max_workers=len(cases)) as pool:
        threaded = list(pool.map(squeeze, cases))
    assert all(same_result(a, b) for a, b in zip(serial, threaded))
    assert np.array_equal(rig.model.jnt_axis, axis) and np.array_equal(rig.model.pair_friction, friction)


# --------------------------------------------------------------------------
# plans


def rectangle_plan(rect):
    """Squeeze, turn the gripper by 45 deg, squeeze: checked on the squeeze function first."""
    s = squeeze_function(rect)
    alphas = [0.0, math.radians(45.0)]
    x = np.linspace(0, 2 * np.pi, 7201)[:-1]
    for a in alphas:
        x = s(x + a)
    assert max(circ(v, 0.0, np.pi) for v in x) < 1e-12          # 0 deg modulo 180 (and the symmetry)
    steps = [SimpleNamespace(alpha=a, action="squeeze") for a in alphas]
    return SimpleNamespace(model="squeeze", part=rect, friction=Friction(0.3), final=0.0, steps=steps)


def test_jaw_plan_period(bundled_part, rect):
    plan = rectangle_plan(rect)
    assert sim.jaw_plan_period(rect, plan) == pytest.approx(np.pi)
    tri = make_part([[0, 0], [4, 0], [0, 3]])
    assert sim.jaw_plan_period(tri, plan) == pytest.approx(np.pi)
    hexagon = bundled_part("hexagon")
    assert sim.jaw_plan_period(hexagon, plan) == pytest.approx(np.pi / 3)
    plan.final_period = 0.5
    assert sim.jaw_plan_period(rect, plan) == 0.5


def test_rectangle_squeeze_plan_orients_it(rect):
    """The issue's 2-step squeeze plan: 20 starts with FEEDERPLAN_SIM_FULL=1, 5 otherwise, >= 90 %."""
    plan = rectangle_plan(rect)
    starts = 20 if FULL else 5
    rep = sim.simulate_plan(rect, plan, starts=starts, jobs=2 if FULL else 1)
    assert rep.model == "squeeze" and len(rep.runs) == starts
    assert rep.success_fraction >= 0.9, [r.to_dict() for r in rep.runs if not r.matched]
    run = rep.runs[0]
    assert run.period == pytest.approx(np.pi) and len(run.steps) == 2
    assert [s.action for s in run.steps] == ["squeeze", "squeeze"]
    # the second squeeze starts where the first ended, turned by 45 deg
    assert run.steps[1].phi_in == pytest.approx((run.steps[0].measured + math.radians(45)) % (2 * np.pi))
    d = rep.to_dict()
    assert d["runs"][0]["steps"][0]["action"] == "squeeze" and "opening" in d["runs"][0]["steps"][0]
    assert rep.disagreements == 0


def test_one_squeeze_does_not_orient_the_rectangle(rect):
    plan = rectangle_plan(rect)
    plan.steps = plan.steps[:1]
    rep = sim.simulate_plan(rect, plan, starts=6, seed=2)
    assert rep.success_fraction < 0.9
    for r in rep.runs:               # the rules foresee every failure
        assert r.matched == (circ(r.predicted, 0.0, np.pi) < sim.MATCH_TOL)


def test_push_grasp_plan_step_runs_the_push_first(rect):
    plan = rectangle_plan(rect)
    plan.model = "push-grasp"
    plan.steps[0].action, plan.steps[0].delta = "push-grasp", np.pi / 2     # a plan file's default delta
    run = sim.run_plan(rect, plan, 0.3, math.radians(35.0))
    assert run.steps[0].action == "push-grasp" and run.steps[0].squeeze.push_first
    assert not math.isnan(run.steps[0].squeeze.pushed) and run.steps[0].delta == pytest.approx(np.pi / 2)
    assert run.matched


def test_jaw_plan_with_an_unknown_action(rect):
    plan = rectangle_plan(rect)
    plan.steps[1].action = "pinch"
    with pytest.raises(FeederplanError, match=r"plan.steps\[1\].action: expected 'squeeze' or 'push-grasp', got 'pinch'"):
        sim.run_plan(rect, plan, 0.3, 0.2)


def test_unknown_plan_model(rect):
    plan = rectangle_plan(rect)
    plan.model = "grasp"
    with pytest.raises(FeederplanError, match="plan.model: expected one of 'push', 'conveyor', 'squeeze', "
                       "'push-grasp', got 'grasp' \\(did you mean 'push-grasp'\\?\\)"):
        sim.run_plan(rect, plan, 0.3, 0.2)


@pytest.mark.parametrize("name", ["l-bracket", "trapezoid"])
def test_bundled_squeeze_plan_from_solve_orients_the_part(bundled_part_file, name):
    """A bundled part's squeeze plan from ``solve``: 20 starts with FEEDERPLAN_SIM_FULL=1, >= 90 %."""
    from feederplan.planning import solve
    from feederplan.planning.feeder import FeederSpec

    pf = bundled_part_file(name)
    plan = solve(pf.part, pf.friction, FeederSpec("squeeze"), n_starts=2000)
    assert plan.verification.proved
    starts = 20 if FULL else 5
    rep = sim.simulate_plan(pf.part, plan, starts=starts, jobs=2 if FULL else 1)
    assert len(rep.runs) == starts
    assert rep.success_fraction >= 0.9, [r.to_dict() for r in rep.runs if not r.matched]
