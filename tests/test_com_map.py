"""The centre of mass as a design parameter (feederplan.studies.com_map, its picture and ``feederplan com-map``).

- the critical loci: centres of mass on a computed locus line have mu among their critical values (1e-9),
  and neighbouring cells whose PSD topology differs are separated by a locus line;
- brute force: map cells recomputed by ``feederplan solve`` on a part file with ``com:`` written by hand;
- ``part_with_com`` equals ``make_part(..., com=...)``;
- the CoM region of a plan: points inside it hold the plan (an exact proof made here, not by the region code),
  points just beyond its vertices fail, the disc of its ``com_tolerance`` holds;
- JSON shape, pictures (artist data), bad input (one line, exit 2, nothing written).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import shared
from shapely.geometry import Point, Polygon

from feederplan.errors import GeometryError
from feederplan.geometry.part import make_part
from feederplan.mechanics.critical import critical_mu
from feederplan.mechanics.friction import Friction
from feederplan.mechanics.vote import vote_curve
from feederplan.planning.solver import solve
from feederplan.planning.verify import prove_plan
from feederplan.studies.com_map import com_loci, com_map, com_region, part_with_com

LBRACKET = shared.bundled_path("l-bracket")


one_line_error = shared.assert_one_line_error


@pytest.fixture(scope="module")
def lbracket():
    return shared.bundled_part_file("l-bracket")


@pytest.fixture(scope="module")
def lmap(lbracket):
    """The L-bracket's map at its mu = 0.3, 12 x 12, push and conveyor, its default tolerance class."""
    return com_map(lbracket.part, lbracket.friction, spec=lbracket.feeder, grid=12,
                   tolerance=lbracket.tolerance_class(), progress=False)


# ---------------------------------------------------------------------------
# The critical loci
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("name, mu", [("l-bracket", 0.3), ("thin-l", 0.3), ("trapezoid", 0.7), ("right-triangle", 0.1)])
def test_a_com_on_a_locus_line_has_mu_critical(name, mu):
    part = shared.bundled_part(name)
    theta = math.atan(mu)
    loci = com_loci(part, [theta])
    cone = [line for line in loci if line.kind == "cone"]
    assert cone and all(abs(line.theta - theta) < 1e-15 for line in cone)
    checked = 0
    for line in cone:
        for s in (0.1, 0.5, 0.9):
            c = line.start + s * (line.stop - line.start)
            try:
                moved = make_part(part.outline, holes=part.holes, com=c)
            except GeometryError:          # too near the hull's boundary to be a centre of mass
                continue
            assert np.min(np.abs(critical_mu(vote_curve(moved)) - mu)) < 1e-9, (line, s)
            checked += 1
    assert checked >= 2 * len(cone)
    # the normals: an extremum of the vote curve lies exactly on the normal push, psi = 90 deg
    for line in loci:
        if line.kind == "normal":
            c = 0.5 * (line.start + line.stop)
            ext = vote_curve(make_part(part.outline, com=c)).extrema()
            assert np.min(np.abs(ext - 0.5 * np.pi)) < 1e-9


def test_a_com_off_the_loci_has_mu_not_critical(lbracket):
    # the converse, on random centres of mass: mu is critical only on the lines
    part = lbracket.part
    rng = np.random.default_rng(3)
    theta = math.atan(0.3)
    loci = [line for line in com_loci(part, [theta]) if line.kind == "cone"]
    lo, hi = part.hull.min(axis=0), part.hull.max(axis=0)
    hull = Polygon(part.hull)
    for _ in range(200):
        c = rng.uniform(lo, hi)
        if not hull.buffer(-1e-3).contains(Point(c)):
            continue
        near = min(_distance_to_segment(c, line.start, line.stop) for line in loci)
        crit = critical_mu(vote_curve(part_with_com(part, c)))
        if near > 1e-3:
            assert np.min(np.abs(crit - 0.3)) > 1e-9


def _distance_to_segment(p, a, b):
    d = b - a
    t = np.clip(np.dot(p - a, d) / np.dot(d, d), 0.0, 1.0)
    return float(np.hypot(*(a + t * d - p)))


def _crosses(p, q, a, b):
    """Segment pq crosses segment ab (p or q on the line ab counts: a cell centre may lie on a locus)."""
    def side(u, v, w):
        return (v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0])
    sp, sq = side(a, b, p), side(a, b, q)
    return (sp * sq < 0 or min(abs(sp), abs(sq)) < 1e-9) and side(p, q, a) * side(p, q, b) < 0


def test_topology_changes_only_across_locus_lines(lmap):
    # every cell border where the PSD's topology (the curved-outline method) changes is crossed by an exact line
    borders = lmap.topology_borders()
    assert len(borders) > 10
    hx, hy = lmap.x[1] - lmap.x[0], lmap.y[1] - lmap.y[0]
    for seg in borders:
        mid = seg.mean(axis=0)
        vertical = abs(seg[0, 0] - seg[1, 0]) < 1e-12
        p = mid - ([0.5 * hx, 0] if vertical else [0, 0.5 * hy])
        q = mid + ([0.5 * hx, 0] if vertical else [0, 0.5 * hy])
        assert any(_crosses(p, q, line.start, line.stop) for line in lmap.loci), seg


def test_loci_of_a_curved_outline_are_cell_borders():
    pf = shared.bundled_part_file("rounded-rectangle")
    m = com_map(pf.part, Friction(0.3), models="push", grid=5, progress=False)
    assert m.loci == ()
    assert m.topology_borders().shape[1:] == (2, 2)
    assert m.to_dict()["loci_method"].startswith("cell borders")
    assert m.current["push"].length == solve(pf.part, Friction(0.3), n_starts=1000).length


# ---------------------------------------------------------------------------
# Cells against feederplan solve on a part file with the centre of mass written by hand
# ---------------------------------------------------------------------------

def test_part_with_com_equals_make_part(lbracket):
    part = lbracket.part
    rect = shared.rect_part()
    for p, c in ((part, [12.5, 7.5]), (part, [3.0, 17.0]), (rect, [1.0, 0.5]), (rect, [0.4, 0.7])):
        a, b = part_with_com(p, c), make_part(p.outline, holes=p.holes, com=c)
        assert np.allclose(a.com, b.com, rtol=0, atol=0) and np.array_equal(a.hull, b.hull)
        assert (a.symmetry, a.outline_symmetry) == (b.symmetry, b.outline_symmetry)
    with pytest.raises(GeometryError, match="strictly inside the convex hull"):
        part_with_com(part, [30.0, 10.0])


def test_cells_match_solve_on_a_hand_written_part_file(lmap, write_part, run_cli):
    chosen = {}
    for j, i in zip(*np.nonzero(lmap.inside)):
        for m in lmap.models:
            cell = lmap.cells[m][j, i]
            chosen.setdefault((m, cell.length), (lmap.x[i], lmap.y[j], cell))
    assert len({length for _, length in chosen}) >= 3           # cells of several lengths
    picked = sorted(chosen.items(), key=lambda kv: (kv[0][0], kv[0][1] or 0))[:7]
    for (model, length), (x, y, cell) in picked:
        path = write_part("name: l-bracket\noutline:\n  polygon: [[0, 0], [30, 0], [30, 10], [10, 10], [10, 20], "
                          f"[0, 20]]\ncom: [{float(x)!r}, {float(y)!r}]\nfriction: {{mu: 0.3}}\n", f"cell-{model}-{length}.yaml")
        code, out, err = run_cli(["solve", path, "--model", model, "--json", "--starts", "1000"])
        d = json.loads(out)
        if length is None:
            assert code == 1 and d["length"] is None
            continue
        assert code == 0, err
        assert d["length"] == length
        assert d["verified"]["proved"]                     # the cell's plan is one the proof accepts
        if d["margin_deg"] is None:
            assert cell.margin == math.inf
        else:
            assert abs(d["margin_deg"] - math.degrees(cell.margin)) < 1e-6
        if d["direction_margin_deg"] is not None:
            assert abs(d["direction_margin_deg"] - math.degrees(cell.direction_margin)) < 1e-6


def test_current_cell_is_the_part_files_plan(lmap, lbracket):
    for m in lmap.models:
        plan = solve(lbracket.part, lbracket.friction, lbracket.feeder.with_model(m), n_starts=1000,
                     tolerance=lbracket.tolerance_class())
        assert lmap.current[m].length == plan.length
        assert abs(lmap.current[m].margin - plan.margin) < 1e-12


def test_best_is_the_nearest_shortest_with_the_margin(lmap):
    for m in lmap.models:
        b = lmap.best(m)
        assert b.margin_met and b.cell.safety >= lmap.min_margin
        shortest = min(c.length for c in lmap.cells[m][lmap.inside] if c.safety >= lmap.min_margin)
        assert b.cell.length == min(shortest, lmap.current[m].length)
        for j, i in zip(*np.nonzero(lmap.inside)):
            c = lmap.cells[m][j, i]
            if c.length == b.cell.length and c.safety >= lmap.min_margin:
                assert math.hypot(lmap.x[i] - lmap.part.com[0], lmap.y[j] - lmap.part.com[1]) >= b.distance - 1e-12


def test_a_moved_com_breaks_the_symmetry():
    rect = shared.rect_part(name="rect")
    m = com_map(rect, Friction(0.0), models="push", grid=3, progress=False)
    L = m.length("push")
    assert L[1, 1] == 2 and np.all(np.delete(L.ravel(), 4) == 4)   # modulo 180 deg at the centre only


def test_jobs_give_the_same_map(lbracket):
    a = com_map(lbracket.part, Friction(0.3), models="push", grid=5, progress=False)
    b = com_map(lbracket.part, Friction(0.3), models="push", grid=5, jobs=2, progress=False)
    assert a.to_dict() == b.to_dict()


# ---------------------------------------------------------------------------
# The CoM region of a plan
# ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def lregion(lbracket):
    plan = solve(lbracket.part, lbracket.friction, lbracket.feeder, n_starts=1000)
    return plan, com_region(lbracket.part, plan, rays=24, progress=False)


def _proves(part, plan, c):
    """The exact proof, made here: the plan orients the part with its centre of mass at c."""
    try:
        moved = make_part(part.outline, holes=part.holes, com=c)
    except GeometryError:
        return False
    return prove_plan(vote_curve(moved), moved.period, plan.model, plan.steps, plan.final, plan.friction).ok


def test_region_points_inside_hold_and_just_beyond_fail(lbracket, lregion):
    plan, r = lregion
    part = lbracket.part
    assert r.contains_current and r.proved and "star-shaped" in r.method and "prove_plan" in r.method
    poly = Polygon(r.polygon)
    assert poly.is_valid and abs(poly.area - r.area) < 1e-9 * part.size ** 2
    assert np.all(r.outer - r.radii <= r.tol + 1e-12) and np.all(r.outer >= r.radii)
    for v in r.polygon:
        assert _proves(part, plan, v)
    for v in r.beyond:
        assert not _proves(part, plan, v)
    xs = np.linspace(0.0, 30.0, 25)
    ys = np.linspace(0.0, 20.0, 17)
    inside = [(x, y) for x in xs for y in ys if poly.buffer(-1e-3 * part.size).contains(Point(x, y))]
    assert len(inside) >= 5
    for c in inside:
        assert _proves(part, plan, c), c


def test_region_com_tolerance_disc_holds(lbracket, lregion):
    plan, r = lregion
    d = r.com_tolerance
    assert 0 < d < r.radii.min() + 1e-12
    for k in range(16):
        a = 2 * math.pi * (k + 0.5) / 16
        c = lbracket.part.com + 0.999 * d * np.array([math.cos(a), math.sin(a)])
        assert _proves(lbracket.part, plan, c)


def test_region_of_a_squeeze_plan_is_the_whole_hull(lbracket):
    # frictionless jaws do not feel the centre of mass: every ray runs to the hull
    plan = solve(lbracket.part, Friction(0.3), lbracket.feeder.with_model("squeeze"), n_starts=1000)
    r = com_region(lbracket.part, plan, rays=8, progress=False)
    exits = [Polygon(lbracket.part.hull).exterior.distance(Point(p)) for p in r.polygon]
    assert max(exits) <= 2e-4 * lbracket.part.size


def test_region_of_a_curved_outline_is_sampled():
    pf = shared.bundled_part_file("rounded-rectangle")
    plan = solve(pf.part, pf.friction, pf.feeder, n_starts=1000)
    r = com_region(pf.part, plan, rays=8, step=1 / 16, tol=1e-3, n_starts=500, progress=False)
    assert r.contains_current and not r.proved and "sampled" in r.method


# ---------------------------------------------------------------------------
# The command: JSON, picture, bad input
# ---------------------------------------------------------------------------

def test_map_json_shape(run_cli):
    code, out, err = run_cli(["com-map", shared.bundled_path("rectangle"), "--grid", "4", "--model", "both",
                              "--mu", "0.3", "--json"])
    assert code == 0, err
    d = json.loads(out)
    assert d["grid"] == 4 and d["models"] == ["push", "conveyor"] and d["cells"] == 16
    assert len(d["rows"]) == 32
    assert set(d["rows"][0]) >= {"com", "model", "length", "margin_deg"}
    assert set(d["current"]) == {"com", "push", "conveyor"} and set(d["current"]["push"]) >= {"length", "margin_deg"}
    assert set(d["best"]) == {"push", "conveyor"}
    assert set(d["best"]["push"]) >= {"com", "length", "margin_deg", "distance", "margin_met"}
    assert all(set(line) >= {"vertex", "side", "kind", "theta_deg", "segment"} for line in d["loci"])


def test_region_json_and_picture(run_cli, tmp_path):
    plan_file = tmp_path / "plan.yaml"
    assert run_cli(["solve", LBRACKET, "-o", plan_file, "--starts", "1000"])[0] == 0
    code, out, err = run_cli(["com-map", LBRACKET, "--plan", plan_file, "--rays", "12", "--json",
                              "-o", tmp_path / "region.png"])
    assert code == 0, err
    d = json.loads(out)
    reg = d["region"]
    assert set(reg) >= {"polygon", "area", "contains_current", "method", "com_tolerance"}
    assert len(reg["polygon"]) == 12 and reg["contains_current"] and reg["area"] > 0
    assert d["plan"]["length"] == 3 and (tmp_path / "region.png").stat().st_size > 0
    assert "CoM region of l-bracket written to" in err


def test_panel_artists(lmap):
    from feederplan.drawing.com_map import plot_com_map, plot_com_panel

    for m in lmap.models:
        art = plot_com_panel(lmap, m)
        drawn = art["cells"].get_array()
        assert int(drawn.count()) == int(np.isfinite(lmap.length(m)).sum()) == int(lmap.inside.sum())
        assert art["current"].get_xydata().tolist() == [lmap.part.com.tolist()]
        assert np.allclose(art["best"].get_xydata()[0], lmap.best(m).com)
        assert len(art["loci"].get_segments()) == sum(1 for line in lmap.loci if line.kind == "cone")
        assert len(art["no_plan"].get_xdata()) == 0
    fig = plot_com_map(lmap)
    assert [ax.get_title().split(":")[0] for ax in fig.axes[:2]] == ["push", "conveyor"]


def test_no_plan_cells_are_marked(write_part):
    # pushes only far outside the cone roll the rectangle about its centre; off it some cells get a plan
    from feederplan.drawing.com_map import plot_com_panel
    from feederplan.readwrite.config import load_part_file

    pf = load_part_file(write_part(shared.RECT_YAML + "friction: {mu: 3}\nfeeder: {delta_deg: [5, 10]}\n"))
    m = com_map(pf.part, pf.friction, models="push", spec=pf.feeder, grid=6, progress=False)
    none = m.no_plan("push")
    assert m.current["push"].length is None and 0 < none.sum() < m.inside.sum()
    art = plot_com_panel(m, "push")
    assert len(art["no_plan"].get_xdata()) == none.sum()
    assert int(art["cells"].get_array().count()) == m.inside.sum() - none.sum()
    assert m.to_dict()["current"]["push"]["length"] is None


@pytest.mark.parametrize("case, extra, fragments", [
    ("grid-1", ["--grid", "1"], ["--grid", "from 2 to 200", "'1'"]),
    ("grid-abc", ["--grid", "abc"], ["--grid", "'abc'"]),
    ("output-txt", ["-o", "{tmp}/map.txt"], ["-o", "map.txt", ".png", "'.txt'"]),
    ("plan-missing", ["--plan", "{tmp}/nope.yaml"], ["--plan", "nope.yaml", "no such file"]),
    ("plan-other-part", ["--plan", "{rect_plan}"], ["--plan", "'l-bracket'", "'rectangle"]),
    ("plan-and-grid", ["--plan", "{rect_plan}", "--grid", "5"], ["--grid", "--plan"]),
    ("dask-and-jobs", ["--jobs", "2", "--dask", "tcp://127.0.0.1:1"], ["--dask", "--jobs"]),
    ("model", ["--model", "pushh"], ["--model", "'push'"]),
    ("min-margin", ["--min-margin", "90"], ["--min-margin", "90"]),
    ("rays", ["--plan", "{rect_plan}", "--rays", "3"], ["--rays", "3"]),
])
def test_bad_input(run_cli, tmp_path, case, extra, fragments):
    rect_plan = tmp_path / "rect-plan.yaml"
    rect_plan.write_text("part: rectangle\nmodel: push\nmu: 0.3\nsteps: [{alpha_deg: 0, delta_deg: 90}]\n"
                         "final: {orientation_deg: 0}\n", encoding="utf-8")
    argv = ["com-map", LBRACKET, *[a.replace("{tmp}", str(tmp_path)).replace("{rect_plan}", str(rect_plan))
                                   for a in extra]]
    if "-o" not in extra:
        argv += ["-o", tmp_path / "map.png"]
    one_line_error(*run_cli(argv), *fragments)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rect-plan.yaml"]     # nothing written


def test_dask_cluster_gives_the_same_map(lbracket):
    distributed = pytest.importorskip("distributed")
    a = com_map(lbracket.part, Friction(0.3), models="both", grid=4, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        b = com_map(lbracket.part, Friction(0.3), models="both", grid=4, progress=False,
                    dask=cluster.scheduler_address)
    assert a.to_dict() == b.to_dict()



@pytest.mark.parametrize("name", ["rounded-rectangle", "bracket.dxf"])
def test_conveyor_map_of_a_curved_part_has_no_internal_error(run_cli, name):
    """Once exit 3, "the fence design does not end in one orientation", at some centre of mass of the grid."""
    code, out, err = run_cli(["com-map", shared.bundled_path(name), "--model", "conveyor", "--grid", "8"])
    assert code == 0, err
    assert "internal error" not in err and out.startswith("CoM map of ")
