"""Conveyor designs on a belt: curved tails in the planner, departure bounds, push distances, belt width.

The planner's tails are checked against a brute force that shares no code
with the fence search: a breadth-first search over the sets of world
orientations that fences on a grid of angles can leave, using only the push
functions. The departure room is checked by turning the part in small steps
and pushing it with the next fence's push functions.
"""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

import feederplan as fp
from feederplan.geometry.tolerance import Tolerance
from feederplan.mechanics.funnels import push_function
from feederplan.planning.belt import FIRST_MARGIN, belt_check, departures, push_lengths, tails
from feederplan.planning.layout import START_ORIENTATION, layout_geometry
from feederplan.readwrite.config import load_part_file
from feederplan.readwrite.plan_file import plan_from_dict

from shared import ROOT, assert_one_line_error

POLYGONS = ("rectangle", "l-bracket", "right-triangle", "trapezoid", "off-centre", "hexagon", "thin-l")


def _spec(name, tails_on=True):
    pf = load_part_file(f"{ROOT}/configs/parts/{name}.yaml")
    return pf.part, replace(pf.feeder.with_model("conveyor"), tails=tails_on)


def _plan(name, mu, tails_on=True):
    part, spec = _spec(name, tails_on)
    return fp.solve(part, fp.Friction(mu), spec, n_starts=1000, tolerance=Tolerance())


def _world_trip(plan, omegas):
    """Orientations after every fence, from world orientations ``omegas``, by the push functions alone."""
    vote = fp.vote_curve(plan.part)
    w = np.asarray(omegas, float)
    for st in plan.steps:
        p = push_function(vote, float(st.tau_range[0]))
        o = math.pi - st.beta if st.side == "left" else st.beta
        out = (math.pi if st.side == "left" else 0.0) if st.tail else o
        w = np.mod(p(np.mod(w - o, 2 * math.pi)) + out, 2 * math.pi)
    return w


def _brute_length(part, mu, beta_range, limit, step_deg=0.5):
    """The shortest tailed design on a grid of fence angles: BFS over sets of world orientations."""
    vote = fp.vote_curve(part)
    theta = math.atan(mu)
    P = part.period
    funcs = {"left": push_function(vote, 0.5 * math.pi - theta), "right": push_function(vote, 0.5 * math.pi + theta)}
    exits = {"left": math.pi, "right": 0.0}
    betas = np.radians(np.arange(math.degrees(beta_range[0]), math.degrees(beta_range[1]) + 1e-9, step_deg))

    def key(values):
        return tuple(sorted({round(float(v) % P, 6) % round(P, 6) for v in values}))

    frontier = {}
    for side, p in funcs.items():        # the first fence: every stable orientation, leaving along the belt
        frontier[(side, key(np.asarray(p.stable) + exits[side]))] = True
    seen = set(frontier)
    for depth in range(1, limit + 1):
        if any(len(k[1]) == 1 for k in frontier):
            return depth
        nxt = {}
        for side, world in frontier:
            for new in ("left", "right"):
                if new == side:
                    continue
                offs = math.pi - betas if new == "left" else betas
                for o in offs:
                    out = funcs[new](np.mod(np.asarray(world) - o, 2 * math.pi)) + exits[new]
                    k = (new, key(out))
                    if k not in seen:
                        seen.add(k)
                        nxt[k] = True
        frontier = nxt
    return None


@pytest.mark.parametrize("name", ["rectangle", "l-bracket", "trapezoid", "off-centre", "hexagon"])
@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_tailed_designs_orient_every_start(name, mu):
    plan = _plan(name, mu)
    assert all(st.tail for st in plan.steps)
    starts = np.linspace(0, 2 * math.pi, 3000, endpoint=False) + 1e-4
    final = _world_trip(plan, starts)
    want = plan.feeder.world_orientation(plan)
    d = np.mod(final - want + 0.5 * plan.part.period, plan.part.period) - 0.5 * plan.part.period
    # the funnel boundaries themselves are measure zero; every other start ends in the plan's orientation
    assert np.mean(np.abs(d) < 1e-6) > 0.995


@pytest.mark.parametrize("name", ["rectangle", "l-bracket", "trapezoid", "off-centre"])
@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_tailed_length_is_the_shortest(name, mu):
    """No design on a 0.5 deg grid of fence angles is shorter than the exact planner's, and the grid
    finds one as short (the planner's windows are wide enough here)."""
    plan = _plan(name, mu)
    part, spec = _spec(name)
    rng, _ = spec.usable_beta_range(fp.Friction(mu))
    brute = _brute_length(part, mu, rng, plan.length)
    assert brute == plan.length


def test_tails_change_the_exit_and_agree_with_the_bitmap_planner():
    part, spec = _spec("l-bracket")
    exact = fp.solve(part, fp.Friction(0.3), spec, n_starts=1000, tolerance=Tolerance())
    grid = fp.solve(part, fp.Friction(0.3), spec, n_starts=1000, planner="bitmap", tolerance=Tolerance())
    assert exact.length == grid.length
    # a tail leaves the part with its resting edge along the belt: the exit is pi + final on the left
    last = exact.steps[-1]
    want = (math.pi if last.side == "left" else 0.0) + exact.final
    assert abs(math.remainder(exact.feeder.world_orientation(exact) - want, 2 * math.pi)) < 1e-9


def test_a_part_with_no_tailed_design_says_so():
    part, spec = _spec("thin-l")
    with pytest.raises(fp.NoPlanError, match="no plan exists"):
        fp.solve(part, fp.Friction(0.3), spec, n_starts=1000, tolerance=Tolerance())


@pytest.mark.parametrize("name", ["rectangle", "l-bracket", "trapezoid", "right-triangle"])
@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_departure_room_is_what_the_next_funnels_hold(name, mu):
    """Turning each possible orientation by less than the room keeps the next fence's outcome; a
    little more than the room changes it for some orientation."""
    plan = _plan(name, mu, tails_on=False)
    vote = fp.vote_curve(plan.part)
    for d in departures(plan)[:-1]:
        st, nxt = plan.steps[d.index], plan.steps[d.index + 1]
        assert d.bound == pytest.approx(st.beta)
        assert d.sense == (1 if st.side == "left" else -1)
        p = push_function(vote, float(nxt.tau_range[0]))
        phis = np.array([o + st.offset - nxt.offset for o in st.orientations])
        base = p(phis)
        inside = np.linspace(0.0, d.room - 1e-4, 200)
        for r in inside:
            assert np.allclose(p(phis + d.sense * r), base)
        assert not np.allclose(p(phis + d.sense * (d.room + 1e-4)), base)
        assert d.covered == (d.room >= st.beta)


def test_tails_have_no_departure_interval():
    plan = _plan("rectangle", 0.3)
    assert [d.bound for d in departures(plan)] == [0.0, 0.0]


def test_the_narrowest_belt_is_enough_and_no_narrower_one():
    plan = _plan("l-bracket", 0.3, tails_on=False)
    chk = belt_check(plan)
    w = chk.width_needed
    assert math.isfinite(w) and w > 0
    assert all(f.enough for f in push_lengths(plan, w * 1.001))
    assert not all(f.enough for f in push_lengths(plan, w * 0.99))
    assert chk.narrow == (w > plan.belt_width)
    assert 0 < chk.first_uncovered < 0.2
    assert FIRST_MARGIN > 0


def test_push_distance_grows_near_a_funnel_boundary():
    """Peshkin and Sanderson's bound diverges as the start nears an unstable orientation."""
    from feederplan.planning.belt import _advance, support_radius

    rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    a = support_radius(rect)
    b = math.atan2(1.0, 2.0)            # the funnel boundary of the long edge at tau = 90 deg
    far = _advance(rect, a, b - math.radians(10), 0.0, 0.5 * math.pi)
    near = _advance(rect, a, b - math.radians(0.5), 0.0, 0.5 * math.pi)
    assert near > far > 0


@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_layout_tails_turn_the_fence_to_run_with_the_belt(mu):
    plan = _plan("rectangle", mu)
    fences, path, ghosts, _ = layout_geometry(plan, START_ORIENTATION)
    for st, f, tl in zip(plan.steps, fences, tails(plan)):
        tail = f["tail"]
        assert len(tail) >= 2
        # tangent to the fence at its straight end, along the belt at the tail's end
        first = (tail[0] - f["end"]) / np.linalg.norm(tail[0] - f["end"])
        last = (tail[-1] - tail[-2]) / np.linalg.norm(tail[-1] - tail[-2])
        assert float(first @ f["d"]) > 0.99
        assert last[0] > 0.999
        # on the arc of the tail's radius, inside the belt
        r = np.linalg.norm(tail - f["centre"], axis=1)
        assert np.allclose(r, tl.radius)
        assert np.all(np.abs(tail[:, 1]) < 0.5 * plan.belt_width)
        assert f["turn"] == pytest.approx(st.tail_turn)
    # the part's exit orientation in the layout is the plan's
    P = plan.part.period
    assert abs(math.remainder(ghosts[-1][0] - plan.feeder.world_orientation(plan), P)) < 1e-9


def test_plan_file_keeps_the_tails(tmp_path):
    plan = _plan("rectangle", 0.3)
    back = plan_from_dict(plan.part, plan.to_dict(), where="plan", n_starts=1000, belt_width=plan.belt_width)
    assert [st.tail for st in back.steps] == [True, True]
    assert back.verification.success_fraction == 1.0
    d = plan.to_dict()
    d["steps"][0]["tail"] = "yes"
    with pytest.raises(fp.ConfigError, match=r"tail: expected true or false"):
        plan_from_dict(plan.part, d, where="plan", n_starts=1000, belt_width=plan.belt_width)


def _run(*args):
    return subprocess.run([sys.executable, "-m", "feederplan", *args], capture_output=True, text=True, cwd=ROOT)


def test_solve_tails_cli(tmp_path):
    r = _run("solve", "configs/parts/rectangle.yaml", "--model", "conveyor", "--mu", "0.3", "--tails",
             "--layout", str(tmp_path / "l.dxf"))
    assert r.returncode == 0, r.stderr
    assert "curved tails (radius, arc length)" in r.stdout
    assert (tmp_path / "l.dxf").read_text().count("ARC") >= 2
    r = _run("solve", "configs/parts/rectangle.yaml", "--model", "conveyor", "--mu", "0.3")
    assert "straight tip can turn the part up to 59.2 deg" in r.stdout
    r = _run("solve", "configs/parts/rectangle.yaml", "--tails")
    assert_one_line_error(r.returncode, r.stdout, r.stderr, "--tails", "conveyor")


def test_solve_json_has_the_belt_check():
    import json

    r = _run("solve", "configs/parts/l-bracket.yaml", "--model", "conveyor", "--mu", "0.3", "--json")
    d = json.loads(r.stdout)
    belt = d["belt"]
    assert [x["fence"] for x in belt["departures"]] == [1, 2, 3, 4]
    assert belt["width_needed"] > 0 and belt["belt_width"] == d["belt_width"]
