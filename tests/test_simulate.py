"""Tests for feederplan.sim: the MuJoCo push rig against the quasi-static rules.

As docs/simulation.md advises, the rig is tested with sweeps across known
thresholds (the 2 x 1 rectangle of docs/mechanics.md), not only with random samples.
The check of every bundled part's plans (all parts, both models, 20 starts)
takes several minutes; it runs when FEEDERPLAN_SIM_FULL=1 is set, and a
smaller sample runs by default.
"""

import json
import math
import os
import sys
from dataclasses import fields, replace

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from shared import BUNDLED_YAML, TRIANGLE_VERTICES  # noqa: E402

from feederplan import sim  # noqa: E402
from feederplan.errors import FeederplanError  # noqa: E402
from feederplan.geometry.part import make_part  # noqa: E402
from feederplan.mechanics.friction import Friction  # noqa: E402
from feederplan.mechanics.funnels import effective_direction, push_function  # noqa: E402
from feederplan.mechanics.vote import vote_curve  # noqa: E402
from feederplan.planning import solve  # noqa: E402
from feederplan.planning.feeder import FeederSpec  # noqa: E402
from feederplan.planning.verify import simulate as rules  # noqa: E402

TRI = make_part(TRIANGLE_VERTICES, name="triangle-3-4-5", units="cm")
FULL = os.environ.get("FEEDERPLAN_SIM_FULL") == "1"
#: Cases kept this far (radians) from every voting and funnel boundary.
CLEAR = np.radians(5.0)


def rad(*deg):
    return [math.radians(d) for d in deg]


def mod_distance(a, b, period=2 * np.pi):
    d = (a - b) % period
    return min(d, period - d)


def rules_for_push(part, phi0, delta, mu):
    """(first sense, final orientation, push function) by the voting rule."""
    vote = vote_curve(part)
    tau = float(effective_direction(delta, math.atan(mu)))
    psi = float(vote(phi0))
    p = push_function(vote, tau)
    return (1 if psi > tau else -1), float(p(np.array([phi0]))[0]), p, psi - tau


# --------------------------------------------------------------------------
# Without MuJoCo
# --------------------------------------------------------------------------

def test_require_mujoco_without_mujoco(monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)
    with pytest.raises(sim.SimulationUnavailable, match=r"needs MuJoCo: pip install 'feederplan\[sim\]'"):
        sim.require_mujoco()
    with pytest.raises(FeederplanError, match="needs MuJoCo"):
        sim.push_once(make_part([[0, 0], [3, 0], [3, 1], [0, 1]]), 0.3, math.pi / 2, 0.0)
    assert issubclass(sim.SimulationUnavailable, ValueError)


def test_require_mujoco_with_mujoco():
    assert sim.require_mujoco() is mujoco


# --------------------------------------------------------------------------
# The model
# --------------------------------------------------------------------------

def test_rig_follows_simulation_md(rect):
    rig = sim.make_rig(rect)
    m = rig.model
    assert rig.scale == pytest.approx(sim.PART_SIZE / 2.0)
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert m.opt.timestep == pytest.approx(1e-3)
    assert m.opt.noslip_iterations == 20
    assert m.body_mass[m.body("part").id] == pytest.approx(sim.PART_MASS)
    # no mocap fence: a slide joint; every contact an explicit pair of condim 3
    assert m.nmocap == 0
    assert m.jnt_type[rig.slide] == mujoco.mjtJoint.mjJNT_SLIDE
    assert np.all(m.geom_contype == 0) and np.all(m.geom_conaffinity == 0)
    assert m.npair == 1 + 4 and np.all(m.pair_dim == 3)
    # the fence reaches past the longest push
    assert rig.fence_half_length > sim.MAX_PUSH + sim.PART_SIZE


def test_fence_friction_acts_along_the_fence_only(rect):
    """MuJoCo's contact frame for the fence: first tangent vertical, second along x."""
    from feederplan.sim.loop import PushSettling
    from feederplan.sim.push import _start_push
    from feederplan.sim.rig import IMPOSE_EVERY

    rig = sim.make_rig(rect)
    delta, mu, speed = math.radians(70), 0.3, sim.FENCE_SPEED
    ep = _start_push(rig, math.radians(30), delta, mu)
    ep.rest((0.0,), record=False)
    settling = PushSettling(ep, rig.fence_geom, 1.0, 0.0)
    while not settling.contact:                           # push until the fence touches the hull
        assert speed * (ep.time - ep.t0) < 0.01
        ep.move((speed * (ep.time - ep.t0),), (speed,), IMPOSE_EVERY)
        settling.update(speed * (ep.time - ep.t0))
    d = ep.data
    frames = [c.frame.reshape(3, 3) for c in d.contact
              if {int(c.geom[0]), int(c.geom[1])} == {rig.fence_geom, rig.hull_geom}]
    assert frames
    for f in frames:
        assert abs(f[0, 1]) == pytest.approx(1.0, abs=1e-3)          # normal along y
        assert abs(f[1, 2]) == pytest.approx(1.0, abs=1e-3)          # first tangent along z
        assert abs(f[2, 0]) == pytest.approx(1.0, abs=1e-3)          # second along x
    fr = ep.model.pair_friction[rig.fence_pair]
    assert fr[0] <= 1e-3 and fr[1] == pytest.approx(0.3)
    assert ep.model.jnt_axis[rig.slide] == pytest.approx([math.cos(delta), math.sin(delta), 0.0])
    # the push's direction and friction went into the episode's copy, not into the rig
    assert rig.model.pair_friction[rig.fence_pair][:2] == pytest.approx([1.0, 1.0])
    assert rig.model.jnt_axis[rig.slide] == pytest.approx([0.0, 1.0, 0.0])


def same_result(a, b):
    """Two results of push_once or squeeze_once are equal in every field but the CPU time."""
    return all(np.array_equal(getattr(a, f.name), getattr(b, f.name), equal_nan=True)
               for f in fields(a) if f.name != "cpu_time")


def test_one_rig_serves_concurrent_pushes(rect):
    """The cached rig is reentrant: two pushes with other directions and frictions,
    run at once from two threads on it, give exactly the serial results."""
    from concurrent.futures import ThreadPoolExecutor

    rig = sim.make_rig(rect)
    axis, friction = rig.model.jnt_axis.copy(), rig.model.pair_friction.copy()
    cases = [(math.radians(30), math.radians(70), 0.3), (math.radians(200), math.radians(120), 0.8)]

    def push(case):
        return sim.push_once(rect, *case, rig=rig, max_push=0.15)

    serial = [push(c) for c in cases]
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(push, cases))
    assert all(same_result(a, b) for a, b in zip(serial, threaded))
    assert serial[0].phi != serial[1].phi
    assert np.array_equal(rig.model.jnt_axis, axis) and np.array_equal(rig.model.pair_friction, friction)


def test_slab_inertia_of_a_rectangle(rect):
    m = 0.05
    i = sim._slab_inertia(rect, 0.05, m, 0.004)        # a 0.1 x 0.05 m plate
    assert i[2] == pytest.approx(m * (0.1 ** 2 + 0.05 ** 2) / 12)
    assert i[0] == pytest.approx(m * (0.05 ** 2 + 0.004 ** 2) / 12)
    assert i[3] == pytest.approx(0.0, abs=1e-12)


# --------------------------------------------------------------------------
# Single pushes against the voting rule
# --------------------------------------------------------------------------

#: (phi0, delta, mu) in degrees / 1: sliding and sticking contacts, both
#: senses, every edge of the rectangle as the outcome.
SENSE_CASES = [
    (184.26, 162.1, 0.14),
    (341.51, 59.9, 0.42),
    (9.92, 130.6, 0.54),
    (118.70, 136.1, 0.30),
    (163.26, 31.4, 0.40),
    (100.95, 87.6, 0.98),
    (279.61, 108.1, 0.92),
    (297.97, 75.5, 0.55),
]


@pytest.mark.parametrize("phi0, delta, mu", SENSE_CASES)
def test_single_push_matches_voting_rule(rect, phi0, delta, mu):
    phi0, delta = rad(phi0, delta)
    sense, final, p, gap = rules_for_push(rect, phi0, delta, mu)
    assert abs(gap) > CLEAR and p.margin(np.array([phi0]))[0] > CLEAR    # a clear case
    r = sim.push_once(rect, phi0, delta, mu)
    assert not r.rolled
    assert r.sense == sense
    assert mod_distance(r.phi, final) < math.radians(1.0)


@pytest.mark.parametrize("phi0", [62.0, 62.9, 64.0, 64.9])
def test_orientation_threshold_of_the_rectangle(rect, phi0):
    """docs/mechanics.md: under a normal push (mu = 0) the rectangle turns onto
    a long edge below phi = atan(2) = 63.43 deg and onto a short edge above."""
    phi0 = math.radians(phi0)
    sense, final, _, _ = rules_for_push(rect, phi0, math.pi / 2, 0.0)
    assert final == pytest.approx(0.0 if phi0 < math.atan(2.0) else math.pi / 2)
    r = sim.push_once(rect, phi0, math.pi / 2, 0.0)
    assert (r.sense, r.rolled) == (sense, False)
    assert mod_distance(r.phi, final) < math.radians(1.0)


@pytest.mark.parametrize("delta", [55.6, 57.6])
def test_direction_threshold_with_sticking_contact(rect, delta):
    """phi0 = 30 deg, mu = 1 (the contact sticks): psi = 56.57 deg, so a
    push below it turns the part anticlockwise, above it clockwise."""
    phi0, delta = rad(30.0, delta)
    sense, final, _, _ = rules_for_push(rect, phi0, delta, 1.0)
    r = sim.push_once(rect, phi0, delta, 1.0)
    assert (r.sense, r.rolled) == (sense, False)
    assert mod_distance(r.phi, final) < math.radians(1.0)


@pytest.mark.parametrize("mu", [0.62, 0.70])
def test_friction_threshold_with_sliding_contact(rect, mu):
    """phi0 = 30 deg, delta = 30 deg (the contact slides on the cone's edge,
    tau = 90 - theta): the sense changes at theta = 33.43 deg, mu = 0.660."""
    phi0, delta = rad(30.0, 30.0)
    sense, final, _, _ = rules_for_push(rect, phi0, delta, mu)
    r = sim.push_once(rect, phi0, delta, mu)
    assert (r.sense, r.rolled) == (sense, False)
    assert mod_distance(r.phi, final) < math.radians(1.0)


def test_push_without_a_sink_keeps_rolling(rect):
    """mu = 3 > 2 and delta = 10 deg < 90 - theta: no edge of the rectangle is stable."""
    phi0, delta = rad(20.0, 10.0)
    _, _, p, _ = rules_for_push(rect, phi0, delta, 3.0)
    assert p.rolls
    r = sim.push_once(rect, phi0, delta, 3.0, max_push=0.4)
    assert r.rolled and r.sense == p.sense
    assert r.turned * p.sense > math.radians(100)        # past an edge without stopping


def test_push_result_records_poses(rect):
    r = sim.push_once(rect, math.radians(10), math.radians(90), 0.3)
    assert r.poses.shape[1] == 4 and r.fence.shape == (len(r.poses), 2)
    t, x, y, a = r.poses.T
    assert np.all(np.diff(t) > 0) and a[0] == pytest.approx(math.radians(10))
    assert r.fence[-1] == pytest.approx([0.0, r.distance], abs=1e-9)   # delta = 90 deg
    assert y[-1] > y[0]                                    # pushed along +y
    assert r.cpu_time > 0


@pytest.mark.parametrize("kw, msg", [
    (dict(delta=0.0), r"delta: expected a push direction in \(0, 180\) deg, got 0 deg"),
    (dict(mu=-0.1), "mu: expected a finite friction coefficient >= 0, got -0.1"),
])
def test_push_once_rejects_bad_input(rect, kw, msg):
    args = dict(phi0=0.2, delta=1.0, mu=0.3)
    args.update(kw)
    with pytest.raises(FeederplanError, match=msg):
        sim.push_once(rect, **args)


# --------------------------------------------------------------------------
# Plans
# --------------------------------------------------------------------------

def _plan(part, model, mu=0.3):
    return solve(part, Friction(mu), FeederSpec(model), n_starts=2000)


def test_run_plan_records_steps(rect):
    plan = _plan(rect, "push")
    run = sim.run_plan(rect, plan, 0.3, math.radians(40.0))
    assert len(run.steps) == plan.length and run.matched
    for k, s in enumerate(run.steps):
        pred = rules(vote_curve(rect), "push", plan.steps[:k + 1], 0.3, np.array([run.phi0]))[0][0]
        assert s.predicted == pytest.approx(float(pred))
        assert min(mod_distance(s.measured, o, rect.period) for o in s.possible) < sim.MATCH_TOL
    # the second push starts where the first ended, turned by alpha
    assert run.steps[1].phi_in == pytest.approx((run.steps[0].measured + plan.steps[1].alpha)
                                                % (2 * np.pi))
    d = run.to_dict()
    assert set(d) >= {"start_deg", "mu", "final_deg", "predicted_deg", "matched", "steps"}
    assert set(d["steps"][0]) >= {"measured_deg", "predicted_deg"}


def test_run_plan_conveyor_chains_world_orientation():
    plan = _plan(TRI, "conveyor")
    run = sim.run_plan(TRI, plan, 0.3, 1.0)
    assert run.matched
    for prev, st, s in zip(run.steps, plan.steps[1:], run.steps[1:]):
        off_prev = plan.steps[prev.index].exit_offset        # its own frame, or along the belt after a tail
        off = math.pi - st.beta if st.side == "left" else st.beta
        assert s.phi_in == pytest.approx((prev.measured + off_prev - off) % (2 * np.pi))
        assert s.delta == pytest.approx(st.beta if st.side == "left" else math.pi - st.beta)


def test_conveyor_fence_that_jams_is_reported():
    plan = _plan(TRI, "conveyor")
    run = sim.run_plan(TRI, plan, 3.0, 1.0)           # theta = 71.6 deg: every fence jams
    assert run.steps[0].jammed and not run.matched and len(run.steps) == 1
    assert math.isnan(run.final)


ALL_PLANS = [(p.name, m) for p in BUNDLED_YAML for m in ("push", "conveyor")]


@pytest.mark.parametrize("name, model", ALL_PLANS)
def test_bundled_plans_orient_the_part(bundled_part, name, model):
    """Every bundled part, both models: 5 random starts by default, the
    issue's 20 with FEEDERPLAN_SIM_FULL=1."""
    part = bundled_part(name)
    plan = _plan(part, model)
    starts = 20 if FULL else 5
    rep = sim.simulate_plan(part, plan, starts=starts, jobs=2)
    assert rep.starts == starts and len(rep.runs) == starts
    assert rep.success_fraction >= 0.95, json.dumps(rep.to_dict()["runs"], indent=1)


def test_plan_without_its_first_fence_fails():
    plan = _plan(TRI, "conveyor")
    assert plan.length >= 3
    bad = replace(plan, steps=plan.steps[1:])
    rep = sim.simulate_plan(TRI, bad, starts=10, seed=1, jobs=2)
    assert rep.success_fraction <= 0.8
    # the rules foresee the failures
    for r in rep.runs:
        if not r.matched:
            assert mod_distance(r.predicted, r.target, TRI.period) > sim.MATCH_TOL


def test_report_is_json_and_reproducible(bundled_part):
    hexagon = bundled_part("hexagon.yaml")
    plan = _plan(hexagon, "push")
    a = sim.simulate_plan(hexagon, plan, starts=2, seed=3)
    b = sim.simulate_plan(hexagon, plan, starts=2, seed=3, jobs=2)
    d = json.loads(json.dumps(a.to_dict()))
    assert set(d) >= {"starts", "success_fraction", "runs"}
    assert d["starts"] == 2 and d["mu"] == [0.3]
    assert [r.final for r in a.runs] == [r.final for r in b.runs]
    assert [r.phi0 for r in a.runs] == pytest.approx(
        list(np.random.default_rng(3).uniform(0, 2 * np.pi, 2)))


def test_friction_range_cycles_through_samples(rect):
    plan = solve(rect, Friction(0.2, 0.4), FeederSpec("push"), n_starts=1000)
    rep = sim.simulate_plan(rect, plan, starts=3, jobs=2)
    assert [r.mu for r in rep.runs] == pytest.approx([0.2, 0.3, 0.4])
    assert rep.mu == pytest.approx((0.2, 0.3, 0.4))


@pytest.mark.parametrize("kw, msg", [(dict(starts=0), "starts: expected a whole number >= 1, got 0"),
                                     (dict(jobs=0), "jobs: expected a whole number >= 1, got 0"),
                                     (dict(mu=-1.0), "mu: expected friction values >= 0")])
def test_simulate_plan_rejects_bad_input(rect, kw, msg):
    with pytest.raises(FeederplanError, match=msg):
        sim.simulate_plan(rect, _plan(rect, "push"), **kw)


# --------------------------------------------------------------------------
# Movies
# --------------------------------------------------------------------------

def test_write_movie_gif(rect, tmp_path):
    from PIL import Image

    plan = _plan(rect, "push")
    run = sim.run_plan(rect, plan, 0.3, math.radians(40.0))
    out = sim.write_movie(rect, run, tmp_path / "run.gif", frames_per_step=3)
    assert out.stat().st_size > 0
    with Image.open(out) as im:
        assert im.n_frames == 3 * plan.length


def test_write_movie_of_one_push(rect, tmp_path):
    r = sim.push_once(rect, math.radians(20), math.radians(90), 0.0)
    out = sim.write_movie(rect, r, tmp_path / "push.gif", frames_per_step=2)
    assert out.stat().st_size > 0


def test_write_movie_rejects_unknown_suffix(rect, tmp_path):
    r = sim.push_once(rect, math.radians(20), math.radians(90), 0.0)
    with pytest.raises(FeederplanError, match=r"expected a \.gif or \.mp4 file name, got '.*run\.avi'"):
        sim.write_movie(rect, r, tmp_path / "run.avi")
