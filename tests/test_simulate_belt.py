"""The belt rig (feederplan.sim.belt): a whole conveyor design in MuJoCo, and ``simulate --belt``.

A few starts per part, at twice the default belt speed (the rig's outcomes
did not change between 0.02 and 0.1 m/s, docs/simulation.md), keep this file
to about a minute. The >= 95% benchmark over all bundled parts is
``benchmarks/bench_simulate.py --belt-sweep``.
"""

import json
import math
import os

import numpy as np
import pytest
from shared import assert_one_line_error, bundled_path

from feederplan.geometry.part import make_part
from feederplan.mechanics.friction import Friction
from feederplan.planning import solve
from feederplan.planning.feeder import FeederSpec
from feederplan.readwrite.config import load_part_file

FAST = 0.1          # belt speed (m/s) of these tests


def _design(name, mu):
    """A straight design on a belt four part sizes wide: the rig's mechanics, fence by fence."""
    pf = load_part_file(bundled_path(name))
    return pf.part, solve(pf.part, Friction(mu), FeederSpec("conveyor", tails=False, belt_width=4 * pf.part.size))


# --- the convex pieces (no MuJoCo needed) -------------------------------------------------------

@pytest.mark.parametrize("name", ["hexagon", "l-bracket", "off-centre", "thin-l", "trapezoid", "svg-cam"])
def test_convex_pieces_cover_the_outline(name):
    from shapely.geometry import Polygon
    from shapely.ops import unary_union

    from feederplan.sim.pieces import MAX_PIECES, MAX_SIMPLIFY, convex_pieces, is_convex

    part = load_part_file(bundled_path(name)).part
    pieces = convex_pieces(part)
    assert 1 <= len(pieces) <= MAX_PIECES
    assert all(is_convex(p) for p in pieces)
    union = unary_union([Polygon(p) for p in pieces])
    true = part.polygon()
    # exact for polygons; a dense curve is simplified by at most MAX_SIMPLIFY of the size
    tol = 1e-9 * true.area if len(part.outline) <= 64 else MAX_SIMPLIFY * part.size * true.length
    assert union.symmetric_difference(true).area <= tol
    # the pieces do not overlap
    assert sum(Polygon(p).area for p in pieces) == pytest.approx(union.area, rel=1e-9)


def test_a_convex_part_is_one_piece_and_a_notch_is_cut():
    from feederplan.sim.pieces import convex_pieces

    assert len(convex_pieces(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))) == 1
    ell = make_part([[0, 0], [30, 0], [30, 10], [10, 10], [10, 20], [0, 20]])
    assert len(convex_pieces(ell)) == 2


# --- the CLI's errors (no MuJoCo needed for most) -----------------------------------------------

@pytest.mark.parametrize("argv, names", [
    (["--belt", "--model", "push"], ("--belt", "conveyor", "push")),
    (["--belt"], ("--belt", "conveyor", "'push'", "feeder.model")),      # l-bracket.yaml says model: push
    (["--belt", "--model", "conveyor", "--belt-speed", "0"], ("--belt-speed", "> 0")),
    (["--belt", "--model", "conveyor", "--belt-speed", "-1"], ("--belt-speed",)),
    (["--belt-speed", "0.1"], ("--belt-speed", "--belt")),
    (["--belt", "--model", "conveyor", "--jobs", "2", "--dask", "tcp://127.0.0.1:1"], ("--dask", "--jobs")),
])
def test_belt_flag_errors(run_cli, argv, names):
    pytest.importorskip("mujoco")
    assert_one_line_error(*run_cli(["simulate", bundled_path("l-bracket"), "--starts", "1", *argv]), *names)


def test_dask_without_distributed(run_cli, monkeypatch):
    import sys

    pytest.importorskip("mujoco")
    monkeypatch.setitem(sys.modules, "distributed", None)
    assert_one_line_error(*run_cli(["simulate", bundled_path("rectangle"), "--model", "conveyor", "--belt",
                                    "--starts", "1", "--dask", "tcp://127.0.0.1:1"]), "--dask", "feederplan[dask]")


# --- the rig ------------------------------------------------------------------------------------

def test_fences_stand_where_the_layout_draws_them():
    pytest.importorskip("mujoco")
    import mujoco

    from feederplan.sim.belt import FENCE_THICKNESS, make_belt_rig

    part, plan = _design("l-bracket", 0.3)
    rig = make_belt_rig(part, plan)
    m, d = rig.model, mujoco.MjData(rig.model)
    mujoco.mj_forward(m, d)
    s = rig.scale
    for i, f in enumerate(rig.fences):
        g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"f{i}_0")
        half = m.geom_size[g]
        R = d.geom_xmat[g].reshape(3, 3)
        centre = d.geom_xpos[g][:2]
        # the working face: the box's face on the side of n, from start to end
        face_mid = centre + R[:2, 1] * half[1] * np.sign(R[:2, 1] @ f["n"])
        assert np.allclose(face_mid / s, 0.5 * (f["start"] + f["end"]), atol=1e-6 * part.size)
        assert 2 * half[0] / s == pytest.approx(f["length"], rel=1e-8)      # MJCF keeps 9 digits
        assert 2 * half[1] == pytest.approx(FENCE_THICKNESS)
        assert abs(R[:2, 0] @ f["d"]) == pytest.approx(1.0)
    assert len(rig.pieces) == 2
    # every piece meets every fence and both edges in an explicit pair
    assert len(rig.pairs) == len(rig.pieces) * (len(rig.fences) + 2)


def test_friction_goes_along_the_face_whatever_its_angle():
    from feederplan.sim.belt import _pair_friction
    from feederplan.sim.rig import VERTICAL_MU

    assert _pair_friction((0.0, 1.0), 0.3) == (VERTICAL_MU, 0.3)        # frame: first tangent vertical
    n = (-math.sin(1.2), math.cos(1.2))                                   # |n_y| < 0.5: first tangent horizontal
    assert _pair_friction(n, 0.3) == (0.3, VERTICAL_MU)


@pytest.fixture(scope="module")
def rect_report():
    pytest.importorskip("mujoco")
    from feederplan.sim.belt import simulate_belt

    part, plan = _design("rectangle", 0.3)
    return part, plan, simulate_belt(part, plan, starts=3, mu=0.3, seed=1, speed=FAST)


def _caught_start(part, plan, mu, omega0):
    """A start a quarter of the belt from its centre, towards the first fence's edge: the first fence
    catches the part well before its tip (a start near the far edge can pass it untouched)."""
    from feederplan.sim.belt import run_belt

    y0 = (0.25 if plan.steps[0].side == "left" else -0.25) * plan.belt_width
    return run_belt(part, plan, mu, omega0, y0, speed=FAST)


@pytest.mark.parametrize("name, mu, omega0", [("rectangle", 0.3, 1.0), ("right-triangle", 0.0, 2.0),
                                              ("l-bracket", 0.3, 4.0)])
def test_a_design_runs_fence_after_fence(name, mu, omega0):
    pytest.importorskip("mujoco")
    part, plan = _design(name, mu)
    r = _caught_start(part, plan, mu, omega0)
    assert r.exited
    assert all(f.touched for f in r.fences)
    times = [(f.first_contact, f.last_contact) for f in r.fences]
    assert all(a <= b for a, b in times)
    assert all(times[i][1] < times[i + 1][0] for i in range(len(times) - 1))    # one fence after another
    # the first fence takes any orientation: it ends in one the plan allows, turned to the end
    assert r.fences[0].finished
    assert math.isfinite(r.final) and math.isfinite(r.exit_orientation)
    assert r.poses is not None and r.poses[-1, 1] > r.poses[0, 1]


def test_json_keys(rect_report):
    part, plan, rep = rect_report
    assert len(rep.runs) == 3 and all(r.exited for r in rep.runs) and rep.cpu_time > 0
    d = json.loads(json.dumps(rep.to_dict()))
    assert d["rig"] == "belt"
    assert 0.0 <= d["success_fraction"] <= 1.0
    assert len(d["fences"]) == plan.length
    for f in d["fences"]:
        assert set(f["departure_rotation_deg"]) == {"median", "max"}
        assert 0.0 <= f["finished_fraction"] <= 1.0
    assert {"orientation_deg", "lateral"} <= set(d["exit"])
    assert {"median", "spread"} <= set(d["exit"]["lateral"])
    assert len(d["runs"]) == 3 and {"fences", "exit_y", "matched"} <= set(d["runs"][0])


def test_determinism_from_the_seed(rect_report):
    from feederplan.sim.belt import simulate_belt

    part, plan, rep = rect_report
    again = simulate_belt(part, plan, starts=2, mu=0.3, seed=1, speed=FAST, jobs=2, keep_poses=False)
    assert len(again.runs) == 2
    for a, b in zip(rep.runs, again.runs):         # the first starts do not depend on how many there are
        assert (a.start_orientation, a.start_y) == (b.start_orientation, b.start_y)
        np.testing.assert_array_equal([a.final, a.exit_y, *(f.departure for f in a.fences)],
                                      [b.final, b.exit_y, *(f.departure for f in b.fences)])     # NaN == NaN here


def test_cli_belt_table_json_and_movie(run_cli, tmp_path):
    pytest.importorskip("mujoco")
    pytest.importorskip("PIL")
    movie = tmp_path / "belt.gif"
    code, out, err = run_cli(["simulate", bundled_path("rectangle"), "--model", "conveyor", "--mu", "0.3",
                              "--belt", "--belt-speed", FAST, "--starts", "1", "--json", "--movie", movie])
    assert code == 0, err
    d = json.loads(out)
    assert d["rig"] == "belt" and d["belt_speed_m_s"] == FAST and d["plan"]["model"] == "conveyor"
    assert movie.stat().st_size > 0
    code, out, err = run_cli(["simulate", bundled_path("rectangle"), "--model", "conveyor", "--mu", "0.3",
                              "--belt", "--belt-speed", FAST, "--starts", "1"])
    assert code == 0, err
    assert "belt rig" in out and "departure" in out and "exit" in out and "s per start" in out


# --- the planner's belt bounds against the rig ---------------------------------------------------

def _belt_design(name, mu, *, tails, width=None):
    from dataclasses import replace

    pf = load_part_file(bundled_path(name))
    spec = replace(pf.feeder.with_model("conveyor"), tails=tails)
    if width is not None:
        spec = replace(spec, belt_width=float(width))
    return pf.part, solve(pf.part, Friction(mu), spec)


#: The rig's resolution for a rotation: a resting edge sits tilted by up to half a degree, and the
#: part is read at samples of the belt's travel (docs/simulation.md).
ROTATION_TOL = math.radians(1.5)


@pytest.mark.parametrize("name, mu, tails, width", [("rectangle", 0.3, False, None), ("rectangle", 0.3, True, 16),
                                                    ("trapezoid", 0.3, True, None)])
def test_departures_lie_within_the_planners_bound(name, mu, tails, width):
    """The rotation from a fence's end to the next fence is inside ``Departure.interval``: 0 to beta off a
    straight tip, beta - TAIL_END to beta along a tail (wherever the fence had finished turning the part)."""
    pytest.importorskip("mujoco")
    from feederplan.planning.belt import departures
    from feederplan.sim.belt import simulate_belt

    part, plan = _belt_design(name, mu, tails=tails, width=width)
    deps = departures(plan)
    rep = simulate_belt(part, plan, starts=6, mu=mu, seed=3, speed=FAST, keep_poses=False)
    seen = 0
    for run in rep.runs:
        for rec, dep in zip(run.fences[:-1], deps[:-1]):
            if not (rec.finished and math.isfinite(rec.departure)):
                continue
            lo, hi = dep.interval
            assert lo - ROTATION_TOL <= rec.departure <= hi + ROTATION_TOL, (rec.index, rec.departure, dep.interval)
            seen += 1
    assert seen >= 3


def test_a_belt_narrower_than_the_planner_says_fails_and_the_suggested_one_works():
    pytest.importorskip("mujoco")
    from feederplan.planning.belt import belt_check
    from feederplan.sim.belt import simulate_belt

    part, narrow = _belt_design("rectangle", 0.3, tails=True, width=3.0)
    chk = belt_check(narrow)
    assert chk.narrow and any("too narrow" in w for w in chk.warnings())
    bad = simulate_belt(part, narrow, starts=6, mu=0.3, seed=0, speed=FAST, keep_poses=False)
    assert bad.success_fraction < 1.0
    part, wide = _belt_design("rectangle", 0.3, tails=True, width=math.ceil(chk.width_needed))
    assert not belt_check(wide).narrow
    good = simulate_belt(part, wide, starts=6, mu=0.3, seed=0, speed=FAST, keep_poses=False)
    assert good.success_fraction == 1.0


def test_tails_shrink_the_exit_spread():
    """Off a straight last fence the part leaves anywhere in its departure interval; off a tail, within
    TAIL_END of the planned exit."""
    pytest.importorskip("mujoco")
    from feederplan.sim.belt import simulate_belt

    spreads = {}
    for tails in (False, True):
        part, plan = _belt_design("rectangle", 0.3, tails=tails, width=16)
        rep = simulate_belt(part, plan, starts=6, mu=0.3, seed=2, speed=FAST, keep_poses=False)
        spreads[tails] = rep.to_dict(runs=False)["exit"]["orientation_deg"]["spread"]
    assert spreads[True] < 1.0 < spreads[False]


def _on_the_suggested_belt(name, mu):
    """``solve --tails``'s design, on the narrowest belt the planner says suffices."""
    from feederplan.planning.belt import belt_check

    part, plan = _belt_design(name, mu, tails=True)
    chk = belt_check(plan)
    if chk.narrow:
        part, plan = _belt_design(name, mu, tails=True, width=math.ceil(chk.width_needed * 1.01))
    return part, plan


#: A few starts per tailed design in the suite; the >= 95% benchmark runs 50
#: (``bench_simulate.py --belt-sweep --tails --width needed``, docs/simulation.md).
TAILED_STARTS = 4 if os.environ.get("FEEDERPLAN_SIM_FULL") else 2


@pytest.mark.parametrize("name, mu", [("rectangle", 0.0), ("rectangle", 0.3), ("hexagon", 0.3),
                                      ("trapezoid", 0.3), ("right-triangle", 0.0), ("right-triangle", 0.3)])
def test_tailed_designs_orient_the_part_on_the_belt(name, mu):
    """Among them the right triangle at 0.3, whose fences stand as a staircase on one side."""
    pytest.importorskip("mujoco")
    from feederplan.planning.belt import belt_check
    from feederplan.sim.belt import simulate_belt

    part, plan = _on_the_suggested_belt(name, mu)
    chk = belt_check(plan)
    assert not chk.uncovered and not chk.narrow            # the planner has nothing left to flag
    rep = simulate_belt(part, plan, starts=TAILED_STARTS, mu=mu, seed=5, speed=FAST, keep_poses=False)
    assert rep.success_fraction == 1.0, [r.to_dict() for r in rep.runs]
    assert all(r.exited for r in rep.runs)
