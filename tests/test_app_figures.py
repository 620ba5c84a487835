"""The app's Plotly figures (feederplan.app.figures): their data, not their pixels."""

import math

import numpy as np
import pytest

pytest.importorskip("plotly")

from shared import bundled_part_file, rect_part  # noqa: E402

import feederplan as fp  # noqa: E402
from feederplan.app import figures as F  # noqa: E402
from feederplan.errors import ConfigError  # noqa: E402
from feederplan.mechanics.vote import wrap  # noqa: E402
from feederplan.planning.belt import tails  # noqa: E402
from feederplan.planning.feeder import FeederSpec  # noqa: E402
from feederplan.planning.verify import simulate  # noqa: E402
from feederplan.studies.com_map import com_map  # noqa: E402


@pytest.fixture(scope="module")
def bracket():
    return bundled_part_file("l-bracket").part


@pytest.fixture(scope="module")
def plans(bracket):
    out = {m: fp.solve(bracket, fp.Friction(0.3), FeederSpec(m), n_starts=1000)
           for m in ("push", "conveyor", "squeeze", "push-grasp")}
    out["range"] = fp.solve(bracket, fp.Friction(0.2, 0.4), n_starts=1000)
    return out


def one(fig, role):
    traces = F.traces_by_role(fig, role)
    assert len(traces) == 1, (role, len(traces))
    return traces[0]


def test_part_figure_outline_hull_and_com_shape(bracket):
    fig = F.part_figure(bracket, com_tolerance=1.5)
    outline = one(fig, "outline")
    xy = np.column_stack([outline.x, outline.y])
    assert np.array_equal(xy[:-1], bracket.outline) and np.array_equal(xy[-1], xy[0])
    assert outline.fill == "toself"
    hull = one(fig, "hull")
    assert np.array_equal(np.column_stack([hull.x, hull.y])[:-1], bracket.hull) and hull.line.dash == "dash"
    assert [float(v) for v in one(fig, "com").x] == [bracket.com[0]]
    shape = fig.layout.shapes[F.COM_SHAPE_INDEX]
    assert (shape.name, shape.type, shape.editable) == ("com", "circle", True)
    assert np.allclose([(shape.x0 + shape.x1) / 2, (shape.y0 + shape.y1) / 2], bracket.com)
    assert np.isclose((shape.x1 - shape.x0) / 2, 1.5) and np.isclose((shape.y1 - shape.y0) / 2, 1.5)
    assert fig.layout.yaxis.scaleanchor == "x" and "mm" in fig.layout.xaxis.title.text
    assert fig.layout.uirevision
    assert [t.text for t in F.traces_by_role(fig, "edges")][0] == tuple(str(i) for i in range(len(bracket.hull)))


def test_part_figure_holes_and_a_zero_tolerance_handle():
    part = fp.make_part([[0, 0], [4, 0], [4, 4], [0, 4]], holes=[[[1, 1], [2, 1], [2, 2], [1, 2]]])
    fig = F.part_figure(part, editable=False)
    holes = one(fig, "holes")
    assert np.array_equal(np.column_stack([holes.x, holes.y])[:-1], part.holes[0])
    shape = fig.layout.shapes[F.COM_SHAPE_INDEX]
    assert not shape.editable and np.isclose(shape.x1 - shape.x0, 2 * F.COM_HANDLE * part.size)
    assert F.traces_by_role(fig, "hull centroid")      # the hole moves c off the hull's centroid


def test_com_from_relayout_round_trips_a_moved_shape(bracket):
    fig = F.part_figure(bracket, com_tolerance=1.0)
    s = fig.layout.shapes[F.COM_SHAPE_INDEX]
    dx, dy = 2.5, -1.25
    relayout = {f"shapes[{F.COM_SHAPE_INDEX}].{k}": v for k, v in
                (("x0", s.x0 + dx), ("x1", s.x1 + dx), ("y0", s.y0 + dy), ("y1", s.y1 + dy))}
    assert np.allclose(F.com_from_relayout(relayout, bracket), bracket.com + [dx, dy])
    full = {"shapes": [dict(s.to_plotly_json(), x0=s.x0 + dx, x1=s.x1 + dx)]}
    assert np.allclose(F.com_from_relayout(full, bracket), bracket.com + [dx, 0.0])
    assert F.com_from_relayout({"xaxis.range[0]": 1, "xaxis.range[1]": 2}, bracket) is None
    assert F.com_from_relayout({"shapes[1].x0": 1.0, "shapes[1].x1": 2.0}, bracket) is None
    assert F.com_from_relayout({}, bracket) is None


def test_drawn_polygon_from_relayout_parses_paths():
    new = {"shapes": [{"type": "rect", "x0": 0}, {"type": "path", "path": "M1,2L3,4L5,6Z", "name": "drawn"}]}
    assert F.drawn_polygon_from_relayout(new) == [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]
    edited = {"shapes[0].path": "M-1.5,2e1 L 30,0.5L30,10L-1.5,20Z"}
    assert F.drawn_polygon_from_relayout(edited) == [[-1.5, 20.0], [30.0, 0.5], [30.0, 10.0]]
    assert F.drawn_polygon_from_relayout({"shapes": [{"type": "path", "path": "M0,0L1,1Z"}]}) is None
    assert F.drawn_polygon_from_relayout({"shapes": [{"type": "path", "path": "M0,0Q1,1,2,0Z"}]}) is None
    assert F.drawn_polygon_from_relayout({"dragmode": "zoom"}) is None
    pts = F.drawn_polygon_from_relayout({"shapes": [{"type": "path", "path": "M0,0L10,0L10,5L0,5Z"}]})
    assert fp.make_part(pts).area == pytest.approx(50.0)


def test_empty_canvas_is_a_drawing_canvas():
    fig = F.empty_canvas_figure(80)
    assert fig.layout.dragmode == "drawclosedpath" and list(fig.layout.yaxis.range) == [0.0, 80.0]
    assert fig.layout.yaxis.scaleanchor == "x" and "Draw" in fig.layout.title.text and not fig.data


def test_psd_figure_is_the_library_psd(bracket):
    vc = fp.vote_curve(bracket)
    fig = F.psd_figure(vc, 0.3, resolution_deg=2.0)
    heat = one(fig, "psd")
    psd = fp.push_stability_diagram(vc, 0.3, resolution=np.radians(2.0))
    z = np.asarray(heat.z)
    assert z.shape == (90, 180) and np.array_equal(z, psd.values.T)
    assert np.allclose(heat.x, np.degrees(psd.phi)) and np.allclose(heat.y, np.degrees(psd.delta))
    assert list(fig.layout.xaxis.range) == [0.0, 360.0] and list(fig.layout.yaxis.range) == [0.0, 180.0]
    theta = np.degrees(np.arctan(0.3))
    assert np.allclose(one(fig, "cone right").y, 90 - theta) and np.allclose(one(fig, "cone left").y, 90 + theta)
    # the boundaries: lines through the library's stable orientations and breakpoints, row by row, as
    # drawing.plot_psd joins them, and markers where a point is joined to no neighbour
    from feederplan.mechanics.funnels import effective_direction, push_function

    for role, attr in (("convergent", "stable"), ("divergent", "breakpoints")):
        line, points = one(fig, role), one(fig, f"{role} points")
        assert line.mode == "lines" and points.mode == "markers"
        x = np.concatenate([np.asarray(line.x, float), np.asarray(points.x, float)])
        y = np.concatenate([np.asarray(line.y, float), np.asarray(points.y, float)])
        ok = np.isfinite(x)
        assert ok.sum() and np.all((x[ok] >= 0) & (x[ok] < 360))
        got = sorted(zip(np.round(x[ok], 9), np.round(y[ok], 9)))
        deltas = np.arange(0.5 * F.PSD_BOUNDARY_STEP_DEG, 180.0, F.PSD_BOUNDARY_STEP_DEG)
        taus = effective_direction(np.radians(deltas), np.arctan(0.3))
        want = sorted((round(float(v), 9), round(float(d), 9)) for d, tau in zip(deltas, taus)
                      for v in np.degrees(getattr(push_function(vc, float(tau)), attr)))
        assert got == want          # every point once, none added


def test_vote_figure_is_the_library_psi(bracket):
    vc = fp.vote_curve(bracket)
    fig = F.vote_figure(vc, fp.Friction(0.3))
    psi = one(fig, "psi")
    x, y = np.asarray(psi.x, float), np.asarray(psi.y, float)
    ok = np.isfinite(x)
    assert np.isnan(y[~ok]).all() and (~ok).sum() >= 1         # broken at the jumps
    knots = np.degrees(vc.phi)
    away = ok & (np.min(np.abs(x[:, None] - knots[None, :]), axis=1) > 1e-6)
    assert np.allclose(y[away], np.degrees(vc(np.radians(x[away]))), atol=1e-9)
    assert one(fig, "cone left").y[0] == pytest.approx(90 + np.degrees(np.arctan(0.3)))
    ext = one(fig, "extrema")
    assert ext.meta["critical_mu"] == pytest.approx(fp.critical_mu(vc).tolist())
    assert np.allclose(np.sort(np.unique(np.round(ext.y, 9))), np.sort(np.round(np.degrees(vc.extrema()), 9)))


def test_vote_figure_range_draws_both_ends(bracket):
    fig = F.vote_figure(fp.vote_curve(bracket), (0.2, 0.4))
    left = F.traces_by_role(fig, "cone left")
    assert sorted(t.meta["mu"] for t in left) == [0.2, 0.4] and len(F.traces_by_role(fig, "cone right")) == 2
    assert len(fig.layout.shapes) == 2          # the bands between the ends
    with pytest.raises(ConfigError, match="expected one number or a range"):
        F.vote_figure(fp.vote_curve(bracket), (0.1, 0.2, 0.3))


@pytest.mark.parametrize("mu_now, kind", [(0.3, "surface"), ((0.2, 0.4), "mesh3d")])
def test_epsd_figure(bracket, mu_now, kind):
    vc = fp.vote_curve(bracket)
    fig = F.epsd_figure(vc, 1.5, mu_now, n_mu=11)
    e = fp.extended_psd(vc, 1.5, n_mu=11)
    assert one(fig, "critical").meta["critical_mu"] == pytest.approx(list(e.critical_mu))
    right = one(fig, "right crossings")
    assert len(right.x) == sum(len(c) for c in e.right)
    now = one(fig, "current friction")
    assert now.type == kind and now.opacity < 0.5
    lo, hi = (mu_now, mu_now) if np.isscalar(mu_now) else mu_now
    assert now.meta["mu"] == [lo, hi] and np.isclose(np.min(now.z), lo) and np.isclose(np.max(now.z), hi)
    assert tuple(fig.layout.scene.zaxis.range) == (0.0, 1.5)


def _exact_per_step(plan, vote, start):
    """The exact orientation before and after each step, through the library's simulate."""
    model = plan.feeder
    out = []
    x = np.array([start])
    for k, st in enumerate(plan.steps):
        before = wrap(x + model.shift(plan.steps[k - 1] if k else None, st))
        x, _ = simulate(vote, model, plan.steps[:k + 1], plan.friction.mu_lo, np.array([start]), part=plan.part)
        out.append((float(before[0]), float(x[0])))
    return out


def _circle_close(a, b, period=2 * np.pi, tol=1e-9):
    return abs(float(wrap(a - b + 0.5 * period, period)) - 0.5 * period) <= tol


@pytest.mark.parametrize("model", ["push", "conveyor", "squeeze", "push-grasp", "range"])
def test_plan_animation_frames_are_the_exact_outcomes(plans, model):
    plan = plans[model]
    vote = fp.vote_curve(plan.part)
    start = np.radians(37.0)
    fig = F.plan_animation(plan, vote, frames_per_step=6)
    metas = [fr.data[2].meta for fr in fig.frames]
    assert all(m["role"] == "part" for m in metas)
    exact = _exact_per_step(plan, vote, start)
    for k, (before, after) in enumerate(exact, start=1):
        push = [m for m in metas if m["step"] == k and m["phase"] == "push"]
        assert len(push) == 6 and push[0]["exact"] and push[-1]["exact"] and not push[1]["exact"]
        assert _circle_close(push[0]["orientation"], before) and _circle_close(push[-1]["orientation"], after)
    last = metas[-1]["orientation"]
    assert _circle_close(last, plan.final, plan.period, 1e-6)
    titles = [F.traces_by_role(go_figure(fr.data), "label")[0].text[0] for fr in fig.frames]
    n = plan.length
    assert titles[-1].startswith(f"step {n} of {n}: ") and titles[-1].endswith(f"orientation {np.degrees(last):.1f}°")
    # each frame's title says which step it shows (a trace: the layout's title is not changed by a frame)
    for fr, title in zip(fig.frames, titles):
        m = fr.data[2].meta
        assert title.startswith(f"step {m['step']} of {n}: ") and title.endswith(f"orientation {m['orientation_deg']:.1f}°")
        assert not fr.layout.title.text and not fr.layout.annotations
    assert len(set(titles)) > n
    # the part rests on the fence (y = 0) in every frame, and the buttons and slider play the frames
    for fr in fig.frames:
        assert np.isclose(np.nanmin(fr.data[2].y), 0.0, atol=1e-9)
    assert [b.label for b in fig.layout.updatemenus[0].buttons] == ["▶ Play", "❚❚ Pause"]
    assert len(fig.layout.sliders[0].steps) == len(fig.frames)
    assert fig.layout.updatemenus[0].buttons[0].args[1]["frame"]["duration"] == F.FRAME_MS


def test_plan_animation_start_and_jaws(plans):
    plan = plans["squeeze"]
    vote = fp.vote_curve(plan.part)
    fig = F.plan_animation(plan, vote, start_deg=100.0, frames_per_step=4)
    first = fig.frames[0].data[2].meta
    assert first["step"] == 1 and np.isclose(first["orientation_deg"], 100.0)
    top = F.traces_by_role(go_figure(fig.frames[-1].data), "top jaw")[0]
    assert np.isclose(top.y[0], np.nanmax(fig.frames[-1].data[2].y))    # the top jaw touches the part
    with pytest.raises(ConfigError, match="frames_per_step"):
        F.plan_animation(plan, vote, frames_per_step=1)


@pytest.mark.parametrize("model", ["push", "conveyor", "squeeze"])
def test_plan_animation_first_frame_alone(plans, model):
    plan = plans[model]
    vote = fp.vote_curve(plan.part)
    full = F.plan_animation(plan, vote, frames_per_step=6, as_dict=True)
    first = F.plan_animation(plan, vote, frames_per_step=6, as_dict=True, frames=False)
    assert first["frames"] == [] and full["frames"]
    assert first["data"] == full["frames"][0]["data"] == full["data"]
    label = [t for t in first["data"] if t["meta"]["role"] == "label"]
    assert len(label) == 1 and label[0]["text"][0].startswith("step 1 of ")
    assert "updatemenus" not in first["layout"] and "sliders" not in first["layout"]
    assert first["layout"]["xaxis"] == full["layout"]["xaxis"] and first["layout"]["yaxis"] == full["layout"]["yaxis"]


def go_figure(data):
    import plotly.graph_objects as go

    return go.Figure(data=data)


def test_layout_figure_has_one_line_per_fence(plans):
    plan = plans["conveyor"]
    fig = F.layout_figure(plan)
    fences = F.traces_by_role(fig, "fence")
    assert len(fences) == plan.length
    for st, tr, tl in zip(plan.steps, fences, tails(plan)):
        x, y = np.asarray(tr.x, float), np.asarray(tr.y, float)
        slope = (y[1] - y[0]) / (x[1] - x[0])
        assert np.isclose(slope, (-1 if st.side == "left" else 1) * np.tan(st.beta))
        assert tr.meta["beta_deg"] == pytest.approx(np.degrees(st.beta)) and tr.meta["side"] == st.side
        drop = tl.drop / np.sin(st.beta) if tl is not None else 0.0       # a tail takes its reach off the line
        assert np.isclose(np.hypot(x[1] - x[0], y[1] - y[0]), st.drawn_length - drop)
        assert np.isclose(abs(y[0]), plan.belt_width / 2)
    assert len(F.traces_by_role(fig, "part at fence")) == plan.length + sum(st.tail for st in plan.steps)
    assert one(fig, "exit part").meta["omega_deg"] == pytest.approx(np.degrees(plan.final_world))
    assert fig.layout.shapes[0].name == "belt" and fig.layout.yaxis.scaleanchor == "x"
    other = F.layout_figure(plans["push"])
    assert not other.data and "conveyor" in other.layout.title.text


def test_layout_figure_draws_the_curved_tails(bracket):
    from dataclasses import replace

    from feederplan.planning.belt import tails

    plan = fp.solve(bracket, fp.Friction(0.3), replace(FeederSpec("conveyor"), tails=True), n_starts=1000)
    fig = F.layout_figure(plan)
    drawn = F.traces_by_role(fig, "fence tail")
    assert [tr.meta["k"] for tr in drawn] == list(range(1, plan.length + 1))
    for tr, f, tl in zip(drawn, F.traces_by_role(fig, "fence"), tails(plan)):
        x, y = np.asarray(tr.x, float), np.asarray(tr.y, float)
        assert (x[0], y[0]) == pytest.approx((f.x[1], f.y[1]))          # from the straight section's end
        assert np.hypot(np.diff(x), np.diff(y)).sum() == pytest.approx(tl.length, rel=2e-3)
        assert abs(math.atan2(y[-1] - y[-2], x[-1] - x[-2])) < math.radians(3.0)    # ends along the belt


def test_com_map_figure_holds_the_map():
    part = rect_part(name="rect")
    m = com_map(part, fp.Friction(0.3), models=("push",), grid=5, progress=False)
    fig = F.com_map_figure(m, "push")
    cells = one(fig, "cells")
    assert np.array_equal(np.asarray(cells.z, float), m.length("push"), equal_nan=True)
    assert np.allclose(cells.x, m.x) and np.allclose(cells.y, m.y)
    assert np.allclose(np.column_stack([one(fig, "current com").x, one(fig, "current com").y])[0], part.com)
    best = m.best("push")
    assert np.allclose([one(fig, "best com").x[0], one(fig, "best com").y[0]], best.com)
    loci = one(fig, "loci")
    n_cone = sum(line.kind == "cone" for line in m.loci)
    assert np.isnan(np.asarray(loci.x, float)).sum() == n_cone - 1
    ring = one(fig, "outline")
    assert np.array_equal(np.column_stack([ring.x, ring.y])[:-1], part.outline)
    with pytest.raises(ConfigError, match="expected one of the map's models"):
        F.com_map_figure(m, "conveyor")


def test_com_map_figure_marks_cells_without_a_plan(bracket):
    m = com_map(bracket, fp.Friction(0.3), models=("conveyor",), grid=4, progress=False)
    fig = F.com_map_figure(m, "conveyor")
    none = m.no_plan("conveyor")
    assert len(one(fig, "no plan").x) == int(none.sum())
    z = np.asarray(one(fig, "cells").z, float)
    assert np.isnan(z[~m.inside]).all() and np.isnan(z[none]).all()


def test_plan_animation_of_a_curved_part_draws_what_a_pixel_shows():
    """A sampled curve's outline is decimated for display: within DRAW_TOL of the part's reach, resting exactly."""
    part = bundled_part_file("rounded-rectangle").part
    plan = fp.solve(part, fp.Friction(0.3), n_starts=500)
    fig = F.plan_animation(plan, fp.vote_curve(plan.part), frames_per_step=4)
    drawn = plan.part
    reach = float(np.max(np.hypot(*(drawn.hull - drawn.com).T)))
    for fr in fig.frames:
        x, y = np.asarray(fr.data[2].x, float), np.asarray(fr.data[2].y, float)
        assert len(x) < len(drawn.outline) / 4
        assert np.isclose(np.nanmin(y), 0.0, atol=1e-9)          # it rests on the fence as the exact part does
        exact, _, _ = F._placed(drawn, fr.data[2].meta["orientation"])
        a, b = np.column_stack([x, y])[:-1], np.column_stack([x, y])[1:]
        d = b - a
        t = np.clip(np.einsum("pkj,kj->pk", exact[:, None, :] - a[None], d) / np.einsum("kj,kj->k", d, d), 0, 1)
        gap = np.min(np.hypot(*(a[None] + t[..., None] * d[None] - exact[:, None, :]).transpose(2, 0, 1)), axis=1)
        assert gap.max() <= F.DRAW_TOL * reach * (1 + 1e-9)


def _decoded(spec) -> np.ndarray:
    """A plotly.js typed-array spec decoded as plotly.js does: base64 bytes, little-endian, row-major shape."""
    import base64

    a = np.frombuffer(base64.b64decode(spec["bdata"]), dtype=np.dtype(spec["dtype"]).newbyteorder("<"))
    return a.reshape([int(n) for n in spec["shape"].split(",")]) if "shape" in spec else a


def _plain(value):
    """A trace's value as plotly.js reads it: a typed array decoded, anything else as it is."""
    return _decoded(value) if isinstance(value, dict) and "bdata" in value else value


def _same_traces(sent: list, made: list) -> None:
    assert len(sent) == len(made)
    for a, b in zip(sent, made):
        assert set(a) == set(b)
        for key in a:
            if isinstance(b[key], np.ndarray):
                got, want = _plain(a[key]), b[key]
                assert got.shape == want.shape and np.array_equal(got, want, equal_nan=True), key
            else:
                assert a[key] == b[key], key


def test_for_page_keeps_the_pictures_data(bracket, plans):
    """What the page sends: every value as it was, numeric arrays exactly (the PSD's cells as one-byte integers)."""
    vc = fp.vote_curve(bracket)
    psd = fp.push_stability_diagram(vc, 0.3, resolution=np.radians(2.0))
    made = F.psd_figure(vc, 0.3, resolution_deg=2.0, as_dict=True)
    sent = F.for_page(made)
    heat = next(t for t in sent["data"] if t["meta"]["role"] == "psd")
    assert heat["z"]["dtype"] == "i1" and np.array_equal(_decoded(heat["z"]), psd.values.T)
    _same_traces(sent["data"], made["data"])        # the boundaries' NaN gaps too
    # a go.Figure's heatmap of floats (the CoM map's lengths, NaN where no plan)
    m = com_map(bracket, fp.Friction(0.3), models=("push",), grid=4, progress=False)
    cells = next(t for t in F.for_page(F.com_map_figure(m, "push"))["data"] if t["meta"]["role"] == "cells")
    assert np.array_equal(_plain(cells["z"]), m.length("push"), equal_nan=True)
    # integers beyond one byte go as two or four, beyond four as doubles
    for z, dtype in (([[0, 300], [-7, 2]], "i2"), ([[0, 70000]], "i4"), ([[0, 2**40]], "f8")):
        got = F.for_page({"data": [{"type": "heatmap", "z": np.array(z)}], "layout": {}})["data"][0]["z"]
        assert got["dtype"] == dtype and _decoded(got).tolist() == z
    # an animation: its layout as it was, with plotly's template cut to what the figures use; its frames exact
    anim = F.plan_animation(plans["push"], vc, frames_per_step=3, as_dict=True)
    got = F.for_page(anim)
    assert {k: v for k, v in got["layout"].items() if k != "template"} == \
        {k: v for k, v in anim["layout"].items() if k != "template"}
    assert len(got["frames"]) == len(anim["frames"])
    for a, b in zip(got["frames"], anim["frames"]):
        assert {k: v for k, v in a.items() if k != "data"} == {k: v for k, v in b.items() if k != "data"}
        _same_traces(a["data"], b["data"])


def test_the_page_template_holds_what_every_figure_draws(bracket, plans):
    """The cut template has every trace type and layout part the figures use, each as plotly's default has it."""
    import plotly.graph_objects as go

    vc = fp.vote_curve(bracket)
    m = com_map(bracket, fp.Friction(0.3), models=("push",), grid=3, progress=False)
    figs = [F.part_figure(bracket, com_tolerance=0.1), F.psd_figure(vc, 0.3, resolution_deg=4.0),
            F.vote_figure(vc, fp.Friction(0.2, 0.4)), F.epsd_figure(vc, 1.0, 0.3, n_mu=5),
            F.epsd_figure(vc, 1.0, (0.2, 0.4), n_mu=5), F.layout_figure(plans["conveyor"]),
            F.com_map_figure(m, "push"), go.Figure(F.plan_animation(plans["squeeze"], vc, frames_per_step=2))]
    whole = go.Figure().layout.template.to_plotly_json()
    for fig in figs:
        sent = F.for_page(fig)["layout"]["template"]
        assert {t.type for t in fig.data} <= set(sent["data"])
        for kind, defaults in sent["data"].items():
            assert defaults == whole["data"][kind]
        assert {k: v for k, v in whole["layout"].items() if k in sent["layout"]} == sent["layout"]
        used = set(fig.to_plotly_json()["layout"]) - {"template"}
        subplots = {"xaxis", "yaxis", "scene", "polar", "ternary", "geo", "mapbox", "map"}
        assert {k for k in used if k.rstrip("0123456789") in subplots} <= set(sent["layout"]), used
