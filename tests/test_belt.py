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
from shared import ROOT, assert_one_line_error

import feederplan as fp
from feederplan.geometry.tolerance import Tolerance
from feederplan.mechanics.funnels import push_function
from feederplan.planning.belt import FIRST_MARGIN, TAIL_END, belt_check, departures, push_lengths, tails
from feederplan.planning.conveyor import tail_exits_offset
from feederplan.planning.layout import START_ORIENTATION, layout_geometry
from feederplan.readwrite.config import load_part_file
from feederplan.readwrite.plan_file import plan_from_dict

POLYGONS = ("rectangle", "l-bracket", "right-triangle", "trapezoid", "off-centre", "hexagon", "thin-l")


def _spec(name, tails_on=True, alternate=True):
    pf = load_part_file(f"{ROOT}/configs/parts/{name}.yaml")
    return pf.part, replace(pf.feeder.with_model("conveyor"), tails=tails_on, alternate=alternate)


def _plan(name, mu, tails_on=True, alternate=True):
    part, spec = _spec(name, tails_on, alternate)
    return fp.solve(part, fp.Friction(mu), spec, n_starts=1000, tolerance=Tolerance())


def _world_trip(plan, omegas):
    """Orientations after every fence, from world orientations ``omegas``, by the push functions alone."""
    vote = fp.vote_curve(plan.part)
    w = np.asarray(omegas, float)
    for st in plan.steps:
        p = push_function(vote, float(st.tau_range[0]))
        o = math.pi - st.beta if st.side == "left" else st.beta
        out = tail_exits_offset(st.side) if st.tail else o
        w = np.mod(p(np.mod(w - o, 2 * math.pi)) + out, 2 * math.pi)
    return w


def _brute_length(part, mu, beta_range, limit, step_deg=0.5, any_sides=False):
    """The shortest tailed design on a grid of fence angles: BFS over sets of world orientations
    (fences alternating sides, or on any side with ``any_sides``)."""
    vote = fp.vote_curve(part)
    theta = math.atan(mu)
    P = part.period
    funcs = {"left": push_function(vote, 0.5 * math.pi - theta), "right": push_function(vote, 0.5 * math.pi + theta)}
    exits = {side: tail_exits_offset(side) for side in funcs}
    floor = 0.5 * TAIL_END          # the exit is known to within TAIL_END / 2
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
                if new == side and not any_sides:
                    continue
                offs = math.pi - betas if new == "left" else betas
                for o in offs:
                    rel = np.mod(np.asarray(world) - o, 2 * math.pi)
                    if np.any(funcs[new].margin(rel) < floor):
                        continue
                    out = funcs[new](rel) + exits[new]
                    k = (new, key(out))
                    if k not in seen:
                        seen.add(k)
                        nxt[k] = True
        frontier = nxt
    return None


TAILED = [("rectangle", 0.0), ("rectangle", 0.3), ("l-bracket", 0.0), ("l-bracket", 0.3), ("trapezoid", 0.0),
          ("trapezoid", 0.3),
          ("off-centre", 0.0), ("off-centre", 0.3), ("hexagon", 0.3), ("right-triangle", 0.0)]


@pytest.mark.parametrize("name, mu", TAILED)
def test_tailed_designs_orient_every_start(name, mu):
    plan = _plan(name, mu)
    assert all(st.tail for st in plan.steps)
    starts = np.linspace(0, 2 * math.pi, 3000, endpoint=False) + 1e-4
    final = _world_trip(plan, starts)
    want = plan.feeder.world_orientation(plan)
    d = np.mod(final - want + 0.5 * plan.part.period, plan.part.period) - 0.5 * plan.part.period
    # the funnel boundaries themselves are measure zero; every other start ends in the plan's orientation
    assert np.mean(np.abs(d) < 1e-6) > 0.995


@pytest.mark.parametrize("name, mu", [t for t in TAILED if t[0] != "hexagon"])
def test_tailed_length_is_the_shortest(name, mu):
    """No design on a 0.5 deg grid of fence angles is shorter than the exact planner's, and the grid
    finds one as short (the planner's windows are wide enough here)."""
    plan = _plan(name, mu)
    part, spec = _spec(name)
    rng, _ = spec.usable_beta_range(fp.Friction(mu))
    brute = _brute_length(part, mu, rng, plan.length)
    assert brute == plan.length


def test_tails_change_the_exit_and_agree_with_the_bitmap_planner():
    part, spec = _spec("trapezoid")
    exact = fp.solve(part, fp.Friction(0.3), spec, n_starts=1000, tolerance=Tolerance())
    grid = fp.solve(part, fp.Friction(0.3), spec, n_starts=1000, planner="bitmap", tolerance=Tolerance())
    assert exact.length == grid.length
    # a tail leaves the part with its resting edge TAIL_END / 2 from the belt's motion, on average
    last = exact.steps[-1]
    want = tail_exits_offset(last.side) + exact.final
    assert abs(math.remainder(exact.feeder.world_orientation(exact) - want, 2 * math.pi)) < 1e-9


@pytest.mark.parametrize("name, mu", [("thin-l", 0.0), ("thin-l", 0.3), ("right-triangle", 0.3)])
def test_a_part_with_no_tailed_design_says_so(name, mu):
    """Tails fix each side's exit, so fewer shifts are possible: the search proves there is none."""
    part, spec = _spec(name)
    with pytest.raises(fp.NoPlanError, match="no plan exists"):
        fp.solve(part, fp.Friction(mu), spec, n_starts=1000, tolerance=Tolerance())
    assert _brute_length(part, mu, spec.usable_beta_range(fp.Friction(mu))[0], 6) is None


@pytest.mark.parametrize("name, mu", [("thin-l", 0.0), ("thin-l", 0.3), ("right-triangle", 0.3)])
def test_without_an_alternating_design_the_fences_stand_as_a_staircase(name, mu):
    """Left to the planner, the sides may repeat where no alternating tailed design exists: the
    length is the brute force's over any sides, each run of fences on one side reaches further
    across the belt, and every fence is long enough on the belt chosen."""
    part, spec = _spec(name, tails_on=None, alternate=None)
    plan = fp.solve(part, fp.Friction(mu), spec, n_starts=1000, tolerance=Tolerance())
    assert all(st.tail for st in plan.steps)
    assert any(n.startswith("no design with alternating sides: every state") for n in plan.notes)
    rng, _ = spec.usable_beta_range(fp.Friction(mu))
    assert _brute_length(part, mu, rng, plan.length, any_sides=True) == plan.length
    reach = [st.drawn_length * math.sin(st.beta) for st in plan.steps]
    for k in range(1, plan.length):
        if plan.steps[k].side == plan.steps[k - 1].side:
            assert reach[k] > reach[k - 1] + part.size
    chk = belt_check(plan)
    assert chk.same_side and all(f.enough for f in chk.lengths) and not chk.uncovered
    final = _world_trip(plan, np.linspace(0, 2 * math.pi, 3000, endpoint=False) + 1e-4)
    d = np.mod(final - plan.feeder.world_orientation(plan) + math.pi, 2 * math.pi) - math.pi
    assert np.mean(np.abs(d) < 1e-6) > 0.995


@pytest.mark.parametrize("name", ["rectangle", "l-bracket", "trapezoid", "right-triangle"])
@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_departure_room_is_what_the_next_funnels_hold(name, mu):
    """Turning each possible orientation by less than the room keeps the next fence's outcomes
    among those the plan holds after it; a little more than the room takes one outside."""
    plan = _plan(name, mu, tails_on=False)
    vote = fp.vote_curve(plan.part)
    P = plan.part.period

    def held(out, allowed):
        return all(min(abs(math.remainder(float(v) - a, P)) for a in allowed) < 1e-6 for v in out)

    for d in departures(plan)[:-1]:
        st, nxt = plan.steps[d.index], plan.steps[d.index + 1]
        assert d.bound == pytest.approx(st.beta)
        assert d.sense == (1 if st.side == "left" else -1)
        p = push_function(vote, float(nxt.tau_range[0]))
        phis = np.array([o + st.offset - nxt.offset for o in st.orientations])
        assert held(p(phis), nxt.orientations)
        for r in np.linspace(0.0, d.room - 1e-4, 200):
            assert held(p(phis + d.sense * r), nxt.orientations)
        if math.isfinite(d.room):
            assert not held(p(phis + d.sense * (d.room + 1e-4)), nxt.orientations)
        assert d.covered == (d.room >= st.beta)


def test_tails_leave_a_small_known_departure():
    plan = _plan("rectangle", 0.3)
    deps = departures(plan)
    for d, st in zip(deps, plan.steps):
        assert d.bound == pytest.approx(TAIL_END)
        assert d.turn == pytest.approx(st.beta - TAIL_END)
        lo, hi = d.interval           # from beta - TAIL_END to beta, in the fence's sense
        assert (lo, hi) == pytest.approx(tuple(sorted((d.sense * (st.beta - TAIL_END), d.sense * st.beta))))
    # the planner keeps every later fence TAIL_END / 2 inside its funnels, so the departure is covered
    assert all(d.covered for d in deps)
    assert all(st.margin >= 0.5 * TAIL_END - 1e-9 for st in plan.steps[1:])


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
def test_layout_tails_turn_the_fence_towards_the_belt(mu):
    plan = _plan("rectangle", mu)
    fences, path, ghosts, _ = layout_geometry(plan, START_ORIENTATION)
    for st, f, tl in zip(plan.steps, fences, tails(plan)):
        tail = np.vstack([f["end"], f["tail"]])
        seg = np.diff(tail, axis=0)
        ang = np.arctan2(seg[:, 1], seg[:, 0]) * (1.0 if st.side == "right" else -1.0)   # angle to +x
        # tangent to the fence at its straight end, turning steadily to TAIL_END
        assert ang[0] == pytest.approx(st.beta, abs=0.05)
        assert ang[-1] == pytest.approx(TAIL_END, abs=0.02)
        assert np.all(np.diff(ang) < 1e-12)
        # its length is the closed form's, and it stays inside the belt
        assert np.linalg.norm(seg, axis=1).sum() == pytest.approx(tl.length, rel=2e-3)
        assert np.all(np.abs(tail[:, 1]) < 0.5 * plan.belt_width)
        assert f["turn"] == pytest.approx(tl.turn)
    # the part's exit orientation in the layout is the plan's
    P = plan.part.period
    assert abs(math.remainder(ghosts[-1][0] - plan.feeder.world_orientation(plan), P)) < 1e-9


def test_a_tail_is_the_curve_the_part_is_sure_to_follow():
    """Along the tail, the turn per unit slide equals the slowest rate times the advance per slide."""
    from feederplan.planning.belt import tail_shape

    beta, rate, theta = math.radians(50.0), 0.3, math.atan(0.3)
    pts, length = tail_shape(beta, rate, theta)
    pts = np.vstack([[0.0, 0.0], pts])
    seg = np.diff(pts, axis=0)
    ang = np.arctan2(seg[:, 1], seg[:, 0])
    ds = np.linalg.norm(seg, axis=1)
    mid = 0.5 * (ang[1:] + ang[:-1])
    curvature = -np.diff(ang) / (0.5 * (ds[1:] + ds[:-1]))
    want = rate * np.sin(mid) * math.cos(theta) / np.cos(mid + theta)
    assert np.allclose(curvature, want, rtol=0.03)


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
    assert "curved tails (length, reach across the belt" in r.stdout
    assert (tmp_path / "l.dxf").read_text().count("SPLINE") >= 2
    r = _run("solve", "configs/parts/rectangle.yaml", "--model", "conveyor", "--mu", "0.3", "--no-tails")
    assert "straight tip can turn the part up to 59.2 deg" in r.stdout and "(--tails)" in r.stdout
    r = _run("solve", "configs/parts/rectangle.yaml", "--model", "conveyor", "--mu", "0.3")
    assert "straight tip" not in r.stdout and "curved tails (length, reach across the belt" in r.stdout
    r = _run("solve", "configs/parts/rectangle.yaml", "--tails")
    assert_one_line_error(r.returncode, r.stdout, r.stderr, "--tails", "conveyor")
    r = _run("solve", "configs/parts/rectangle.yaml", "--no-tails")
    assert_one_line_error(r.returncode, r.stdout, r.stderr, "--no-tails", "conveyor")


def test_solve_json_has_the_belt_check():
    import json

    r = _run("solve", "configs/parts/l-bracket.yaml", "--model", "conveyor", "--mu", "0.3", "--json")
    d = json.loads(r.stdout)
    belt = d["belt"]
    assert [x["fence"] for x in belt["departures"]] == [1, 2, 3, 4]
    assert belt["width_needed"] > 0 and belt["belt_width"] == d["belt_width"]


def test_many_uncovered_departures_make_one_warning():
    plan = _plan("l-bracket", 0.3, tails_on=False)
    chk = belt_check(plan)
    assert len(chk.uncovered) == 3
    lines = [w for w in chk.warnings("mm") if "fences can turn the part as it leaves" in w]
    assert len(lines) == 1 and "3 of 4 fences" in lines[0]
    assert all(f"{d.index + 1}: {math.degrees(d.bound):.1f}/" in lines[0] for d in chk.uncovered)


def test_solve_says_what_it_chose_for_the_belt(tmp_path):
    """By default: tails, a staircase where no alternating design exists, the belt that suffices;
    each fallback in a note, nothing flagged, and the layout and plan file keep the staircase."""
    import json

    r = _run("solve", "configs/parts/right-triangle.yaml", "--model", "conveyor", "--mu", "0.3", "--json",
             "-o", str(tmp_path / "plan.yaml"))
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert [s["side"] for s in d["steps"]] == ["left"] * 3 and all(s.get("tail") for s in d["steps"])
    assert any(n.startswith("no design with alternating sides: every state") for n in d["notes"])
    assert any(n.startswith(f"belt {d['belt_width']:g} cm wide: the narrowest") for n in d["notes"])
    assert d["belt"]["same_side"] == [1, 2] and d["belt"]["width_needed"] <= d["belt_width"]
    assert all(x["covered"] for x in d["belt"]["departures"]) and all(x["enough"] for x in d["belt"]["lengths"])
    reach = [s["drawn_length"] * math.sin(math.radians(s["beta_deg"])) for s in d["steps"]]
    assert reach == sorted(reach) and len(set(round(x, 6) for x in reach)) == 3
    # the plan file read back stands the same way on the same belt
    pf = load_part_file(f"{ROOT}/configs/parts/right-triangle.yaml")
    import yaml

    back = plan_from_dict(pf.part, yaml.safe_load((tmp_path / "plan.yaml").read_text()), where="plan.yaml")
    assert back.belt_width == d["belt_width"]
    assert [round(st.drawn_length, 6) for st in back.steps] == [round(s["drawn_length"], 6) for s in d["steps"]]
    r = _run("solve", "configs/parts/right-triangle.yaml", "--model", "conveyor", "--mu", "0.3", "--no-tails")
    assert r.returncode == 0 and "straight tip" in r.stdout and "no design with" not in r.stdout
