"""Tests for feederplan.drawing (the picture modules): artist data, not pixels."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from shared import RECT_VERTICES

pytest.importorskip("matplotlib")

from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import feederplan  # noqa: E402
from feederplan import drawing  # noqa: E402
from feederplan.drawing.plan import _plan_grid  # noqa: E402
from feederplan.errors import ConfigError, FeederplanError  # noqa: E402
from feederplan.geometry.part import make_part  # noqa: E402
from feederplan.geometry.radius import radius_function  # noqa: E402
from feederplan.mechanics.critical import extended_psd  # noqa: E402
from feederplan.mechanics.funnels import push_function  # noqa: E402
from feederplan.mechanics.psd import push_stability_diagram  # noqa: E402
from feederplan.mechanics.vote import vote_curve, wrap  # noqa: E402
from feederplan.planning.layout import START_ORIENTATION  # noqa: E402

ELL = [[0, 0], [10, 0], [10, 1], [1, 1], [1, 10], [0, 10]]
LOW_RES = np.radians(4.0)


@pytest.fixture(scope="module")
def ell():
    return make_part(ELL, name="L", holes=[[[0.2, 0.2], [0.8, 0.2], [0.8, 0.8], [0.2, 0.8]]])


@pytest.fixture(scope="module")
def dee():
    """A D shape: a flat bottom and a sampled (curved) half circle on top."""
    a = np.linspace(0.0, np.pi, 13)
    pts = np.column_stack([np.cos(a), np.sin(a)])
    curved = np.r_[np.ones(12, bool), False]   # the closing side is the flat bottom
    return make_part(pts, outline_curved=curved, name="D")


def by_gid(artists, gid):
    return [a for a in artists if a.get_gid() == gid]


def new_ax(**kw):
    fig = Figure()
    FigureCanvasAgg(fig)
    return fig.add_subplot(**kw)


def seg_points(collection):
    """All vertices of a LineCollection's polylines, (n, 2)."""
    segs = collection.get_segments()
    return np.concatenate(segs) if segs else np.empty((0, 2))


# --------------------------------------------------------------------- import


def test_import_does_not_import_matplotlib():
    root = str(Path(feederplan.__file__).resolve().parents[1])
    env = dict(os.environ, PYTHONPATH=root + os.pathsep + os.environ.get("PYTHONPATH", ""))
    code = "import sys, feederplan.drawing; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, check=True)
    assert out.stdout.strip() == "False"


def test_drawing_needs_no_pyplot(tmp_path):
    root = str(Path(feederplan.__file__).resolve().parents[1])
    env = dict(os.environ, PYTHONPATH=root + os.pathsep + os.environ.get("PYTHONPATH", ""))
    code = (
        "import sys, numpy as np\n"
        "from feederplan.geometry.part import make_part\n"
        "from feederplan.mechanics.vote import vote_curve\n"
        "from feederplan.mechanics.psd import push_stability_diagram\n"
        "from feederplan import drawing as P\n"
        f"p = make_part({RECT_VERTICES!r}); v = vote_curve(p)\n"
        "ax = P.plot_psd(push_stability_diagram(v, 0.3, resolution=np.radians(4)), v)\n"
        f"P.save_figure(ax.figure, {str(tmp_path / 'x.png')!r})\n"
        "print('matplotlib.pyplot' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, check=True)
    assert out.stdout.strip() == "False"


# ----------------------------------------------------------------------- part


def test_plot_part_hull_com_and_edges(rect):
    ax = drawing.plot_part(rect)
    (hull,) = by_gid(ax.lines, "hull")
    xy = np.asarray(hull.get_xydata())
    assert xy.shape == (len(rect.hull) + 1, 2)
    np.testing.assert_allclose(xy[:-1], rect.hull)
    np.testing.assert_allclose(xy[-1], rect.hull[0])
    assert hull.get_linestyle() == "--"
    (com,) = by_gid(ax.lines, "com")
    np.testing.assert_allclose(com.get_xydata(), [rect.com])
    assert [t.get_text() for t in by_gid(ax.texts, "com-label")] == ["c"]
    edges = by_gid(ax.texts, "edge")
    assert len(edges) == int(np.sum(~rect.hull_curved)) == 4
    assert sorted(t.get_text() for t in edges) == ["0", "1", "2", "3"]
    # the rectangle's hull centroid is its centre of mass: not drawn
    assert by_gid(ax.lines, "hull centroid") == []
    np.testing.assert_allclose(by_gid(ax.patches, "outline")[0].get_xy()[:4], rect.outline)
    assert ax.get_xlabel() == "x (cm)" and ax.get_ylabel() == "y (cm)"
    assert ax.get_aspect() == 1.0
    assert ax.get_legend() is not None


def test_plot_part_concave_with_hole(ell):
    ax = drawing.plot_part(ell)
    (hc,) = by_gid(ax.lines, "hull centroid")
    np.testing.assert_allclose(hc.get_xydata(), [ell.hull_centroid])
    (com,) = by_gid(ax.lines, "com")
    np.testing.assert_allclose(com.get_xydata(), [ell.com])
    assert not np.allclose(ell.com, ell.hull_centroid)
    assert any(t.get_text() == "hull centroid" for t in ax.texts)
    (hole,) = by_gid(ax.patches, "hole")
    assert hole.get_facecolor()[:3] == (1.0, 1.0, 1.0)
    assert len(by_gid(ax.texts, "edge")) == len(ell.hull) == 5
    assert len(by_gid(ax.lines, "hull")[0].get_xydata()) == len(ell.hull) + 1


def test_plot_part_numbers_no_edges_of_a_curved_part(dee):
    # side indices of a sampled curve refer to nothing the user sees: none drawn
    assert dee.hull_curved.sum() > 0 and np.sum(~dee.hull_curved) == 1
    ax = drawing.plot_part(dee)
    assert by_gid(ax.texts, "edge") == []
    assert all("side index" not in t.get_text() for t in ax.get_legend().get_texts())


def test_plot_part_draws_on_given_axes(rect):
    ax = new_ax()
    assert drawing.plot_part(rect, ax=ax) is ax


# ----------------------------------------------------------------- vote curve


def test_plot_vote_curve_data_and_breaks(rect):
    vote = vote_curve(rect)
    ax = drawing.plot_vote_curve(vote, 0.5)
    (line,) = by_gid(ax.lines, "psi")
    x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
    ok = ~np.isnan(y)
    np.testing.assert_allclose(y[ok], np.degrees(vote(np.radians(x[ok]))), atol=1e-9)
    assert x[ok].min() == 0.0 and x[ok].max() == pytest.approx(359.9)
    assert np.all(np.diff(x[ok]) <= 0.1 + 1e-9)
    # the sawtooth jumps down at 90, 180 and 270 deg: three breaks
    assert (~ok).sum() == 3
    np.testing.assert_allclose(np.sort(x[~ok]), [89.95, 179.95, 269.95])
    assert np.all(np.abs(np.diff(y[ok][:100])) < 1.0)


def test_plot_vote_curve_cone_lines(rect):
    mu = 0.3
    th = np.degrees(np.arctan(mu))
    ax = drawing.plot_vote_curve(vote_curve(rect), mu)
    (left,) = by_gid(ax.lines, "cone left")
    (right,) = by_gid(ax.lines, "cone right")
    (normal,) = by_gid(ax.lines, "normal")
    np.testing.assert_allclose(left.get_ydata(), [90 + th] * 2)
    np.testing.assert_allclose(right.get_ydata(), [90 - th] * 2)
    np.testing.assert_allclose(normal.get_ydata(), [90, 90])
    labels = ax.get_legend_handles_labels()[1]
    assert len(labels) == 4 and any("90° + " in s for s in labels)
    assert ax.get_xlim() == (0.0, 360.0) and ax.get_ylim() == (0.0, 180.0)
    assert "deg" in ax.get_xlabel() and "deg" in ax.get_ylabel()


# ------------------------------------------------------------------------ PSD


def test_plot_psd_image_and_cone(rect):
    psd = push_stability_diagram(vote_curve(rect), 0.5, resolution=LOW_RES)
    ax = drawing.plot_psd(psd)
    (im,) = ax.images
    assert im.get_gid() == "psd"
    arr = np.asarray(im.get_array())
    assert arr.shape == psd.values.T.shape == (psd.shape[1], psd.shape[0])
    np.testing.assert_array_equal(arr, psd.values.T)
    assert list(im.get_extent()) == [0, 360, 0, 180]
    th = np.degrees(psd.theta)
    assert by_gid(ax.lines, "cone right")[0].get_ydata()[0] == pytest.approx(90 - th)
    assert by_gid(ax.lines, "cone left")[0].get_ydata()[0] == pytest.approx(90 + th)
    assert all(ln.get_linestyle() == "--" for ln in ax.lines if ln.get_gid().startswith("cone"))
    # no vote curve: no boundaries
    assert len(ax.collections) == 0
    assert "0.5" in ax.get_title()
    assert ax.get_legend() is not None
    # the dark anticlockwise and light clockwise colours differ from each other
    cw, tr, acw = (im.cmap(im.norm(v)) for v in (-1, 0, 1))
    assert sum(cw[:3]) > sum(acw[:3]) and tr != cw and tr != acw


def test_plot_psd_boundaries_normal_push(rect):
    """mu = 0: every push is the normal push; stable at the four edges,
    divergent where psi = 90 on the pivots."""
    vote = vote_curve(rect)
    psd = push_stability_diagram(vote, 0.0, resolution=LOW_RES)
    ax = drawing.plot_psd(psd, vote, delta_step=np.radians(5))
    (conv,) = by_gid(ax.collections, "convergent")
    (div,) = by_gid(ax.collections, "divergent")
    pc, pd = seg_points(conv), seg_points(div)
    np.testing.assert_allclose(np.unique(pc[:, 0].round(9)), [0, 90, 180, 270, 360])
    p = push_function(vote, np.pi / 2)
    np.testing.assert_allclose(np.unique(pd[:, 0].round(9)),
                               np.sort(np.degrees(p.breakpoints)).round(9))
    # each boundary runs over the whole delta range, as one polyline
    assert len(conv.get_segments()) == 5 and len(div.get_segments()) == 4
    for seg in conv.get_segments():
        assert seg[0, 1] == 0.0 and seg[-1, 1] == 180.0
    assert conv.get_linestyle()[0][1] is None           # solid
    assert div.get_linestyle()[0][1] is not None         # dotted


def test_plot_psd_boundaries_follow_push_functions(rect):
    vote = vote_curve(rect)
    mu = 1.0
    psd = push_stability_diagram(vote, mu, resolution=LOW_RES)
    ax = drawing.plot_psd(psd, vote, delta_step=np.radians(2))
    pts = seg_points(by_gid(ax.collections, "convergent")[0])
    lonely = by_gid(ax.lines, "convergent points")
    if lonely:
        pts = np.vstack([pts, lonely[0].get_xydata()])
    theta = np.arctan(mu)
    for d in (10.0, 60.0, 90.0, 130.0, 170.0):
        row = pts[np.isclose(pts[:, 1], d)]
        tau = np.clip(np.radians(d), np.pi / 2 - theta, np.pi / 2 + theta)
        want = np.degrees(push_function(vote, tau).stable)
        want = np.concatenate([want, want[want <= 1e-9] + 360])
        np.testing.assert_allclose(np.sort(np.unique(row[:, 0].round(9))),
                                   np.sort(want.round(9)))


# ----------------------------------------------------------------------- EPSD


@pytest.fixture(scope="module")
def rect_epsd(rect):
    return extended_psd(vote_curve(rect), 2.5, n_mu=11, resolution=np.radians(1))


def test_plot_epsd_crossings(rect_epsd):
    ax = drawing.plot_epsd(rect_epsd)
    assert hasattr(ax, "get_zlim")
    for name, crossings, sign in (("right", rect_epsd.right, -1), ("left", rect_epsd.left, 1)):
        (line,) = by_gid(ax.lines, f"{name} crossings")
        x, y, z = (np.asarray(a) for a in line.get_data_3d())
        np.testing.assert_allclose(x, np.degrees(np.concatenate(crossings)))
        mu = np.concatenate([np.full(len(c), m) for c, m in zip(crossings, rect_epsd.mu)])
        np.testing.assert_allclose(z, mu)
        np.testing.assert_allclose(y, 90 + sign * np.degrees(np.arctan(mu)))
    curves = by_gid(ax.lines, "psi")
    assert len(curves) == 2
    assert sorted(float(np.nanmax(c.get_data_3d()[2])) for c in curves) == [0.0, 2.5]
    labels = [t.get_text() for t in ax.get_zticklabels() if t.get_gid() == "critical label"]
    assert labels == ["$\\mu$ = 0.5", "$\\mu$ = 2"]
    crit = by_gid(ax.lines, "critical")
    assert sorted({round(float(c.get_data_3d()[2][0]), 9) for c in crit}) == [0.5, 2.0]


def _overlap(a, b) -> bool:
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def test_epsd_mu_labels_never_overlap():
    """The L-bracket's critical friction values 0.143 and 0.2 lie close: one label names both, and no two
    labels of the mu axis, nor its title, overlap."""
    from shared import bundled_path

    from feederplan.readwrite.config import load_part_file

    part = load_part_file(bundled_path("l-bracket")).part
    ax = drawing.plot_epsd(extended_psd(vote_curve(part), 2.5, n_mu=11, resolution=np.radians(1)))
    fig = ax.figure
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    labels = [t for t in ax.get_zticklabels() if t.get_text()]
    texts = [t.get_text() for t in labels]
    assert "$\\mu$ = 0.143, 0.2" in texts and "$\\mu$ = 2.33" in texts
    boxes = [t.get_window_extent(renderer) for t in labels]
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            assert not _overlap(boxes[i], boxes[j]), (texts[i], texts[j])
    title = ax.zaxis.label.get_window_extent(renderer)
    assert not any(_overlap(title, b) for b in boxes)


def test_plot_epsd_rejects_2d_axes(rect_epsd):
    with pytest.raises(FeederplanError, match="expected a 3-D Axes"):
        drawing.plot_epsd(rect_epsd, ax=new_ax())


def test_plot_epsd_slices(rect, rect_epsd):
    vote = vote_curve(rect)
    fig = drawing.plot_epsd_slices(rect_epsd, vote, [0.3, 0.5, 1.0])
    assert isinstance(fig, Figure)
    assert len(fig.axes) == 3
    titles = [a.get_title() for a in fig.axes]
    assert titles == ["$\\mu$ = 0.3", "$\\mu$ = 0.5 (critical)", "$\\mu$ = 1"]
    assert all(a.images[0].get_array().shape == (180, 360) for a in fig.axes)
    assert fig.legends


def test_plot_epsd_slices_needs_a_mu(rect, rect_epsd):
    with pytest.raises(FeederplanError, match="at least one friction value"):
        drawing.plot_epsd_slices(rect_epsd, vote_curve(rect), [])


# --------------------------------------------------------------------- radius


def test_plot_radius(rect, ell):
    ax = drawing.plot_radius(rect)
    (line,) = by_gid(ax.lines, "radius")
    x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
    np.testing.assert_allclose(y, radius_function(rect, np.radians(x)), atol=1e-12)
    assert x[0] == 0.0 and x[-1] == 360.0
    (mins,) = by_gid(ax.lines, "minima")
    np.testing.assert_allclose(mins.get_xdata(), [0, 90, 180, 270, 360], atol=1e-9)
    np.testing.assert_allclose(mins.get_ydata(), [0.5, 1.0, 0.5, 1.0, 0.5])
    assert ax.get_ylabel().endswith("(cm)")

    ax = drawing.plot_radius(ell)
    (mins,) = by_gid(ax.lines, "minima")
    p = push_function(vote_curve(ell), np.pi / 2)   # mu = 0, normal push
    want = np.sort(np.degrees(p.stable))
    got = np.asarray(mins.get_xdata())
    np.testing.assert_allclose(got[got < 360 - 1e-9], want, atol=1e-6)


# ----------------------------------------------------------------------- plans


@pytest.fixture(scope="module")
def rect_push_plan(rect):
    from feederplan import solve
    from feederplan.mechanics.friction import Friction
    return solve(rect, Friction(0.0), n_starts=1000)


@pytest.fixture(scope="module")
def rect_conveyor_plan(rect):
    from feederplan import solve
    from feederplan.mechanics.friction import Friction
    from feederplan.planning.feeder import FeederSpec
    return solve(rect, Friction(0.3), FeederSpec("conveyor"), n_starts=1000)


@pytest.fixture(scope="module")
def bracket_conveyor_plan():
    from feederplan import solve
    from feederplan.mechanics.friction import Friction
    from feederplan.planning.feeder import FeederSpec
    from feederplan.readwrite.config import load_part_file
    path = Path(feederplan.__file__).resolve().parents[1] / "configs" / "parts" / "l-bracket.yaml"
    return solve(load_part_file(path).part, Friction(0.2, 0.4), FeederSpec("conveyor"),
                 n_starts=1000)


def offset(step):
    return np.pi - step.beta if step.side == "left" else step.beta


def copies(orientations, part):
    o = np.asarray(orientations, dtype=float)
    return np.sort(np.concatenate([np.degrees(wrap(o + j * part.period))
                                   for j in range(part.symmetry)]))


def mod(deg, period_deg):
    """Degrees reduced to [0, period), a hair below the period snapped to 0."""
    r = np.round(np.mod(np.asarray(deg, float), period_deg), 6)
    return np.unique(np.where(np.isclose(r, period_deg), 0.0, r))


def stair_levels_and_risers(line):
    x, y = (np.asarray(v, float) for v in (line.get_xdata(), line.get_ydata()))
    flat = (y[:-1] == y[1:]) & ~np.isnan(y[:-1])
    riser = (x[:-1] == x[1:]) & ~np.isnan(y[:-1]) & ~np.isnan(y[1:]) & (y[:-1] != y[1:])
    return np.unique(y[:-1][flat]), np.unique(x[:-1][riser])


def test_plot_plan_one_panel_per_step_and_final(rect_push_plan):
    fig = drawing.plot_plan(rect_push_plan)
    assert isinstance(fig, Figure)
    n = len(rect_push_plan.steps)
    assert n == 2
    assert [a.get_gid() for a in fig.axes] == [f"step {k}" for k in range(1, n + 1)] + ["final"]
    assert fig.legends


def test_plot_plan_step_curve_is_the_push_function(rect, rect_push_plan):
    """mu = 0: the staircase of panel 1 steps at the rectangle's four stable
    orientations and rises at the funnel breakpoints."""
    ax = drawing.plot_plan(rect_push_plan).axes[0]
    step = rect_push_plan.steps[0]
    assert step.tau_range[0] == pytest.approx(np.pi / 2)
    p = push_function(vote_curve(rect), step.tau_range[0])
    (line,) = by_gid(ax.lines, "push function")
    assert by_gid(ax.lines, "push function (tau hi)") == []      # one mu: one curve
    levels, risers = stair_levels_and_risers(line)
    np.testing.assert_allclose(np.sort(np.degrees(p.stable)), [0, 90, 180, 270], atol=1e-9)
    np.testing.assert_allclose(mod(levels, 360), np.sort(np.degrees(p.stable)), atol=1e-6)
    np.testing.assert_allclose(levels, [0, 90, 180, 270, 360], atol=1e-9)
    np.testing.assert_allclose(risers, np.sort(np.degrees(p.breakpoints)), atol=1e-9)
    # the curve is p itself between the breakpoints
    x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
    ok = ~np.isnan(y)
    mid = 0.5 * (x[ok][:-1] + x[ok][1:])[np.diff(x[ok]) > 0]
    want = np.degrees(p(np.radians(mid)))
    got = np.interp(mid, x[ok], y[ok])
    np.testing.assert_allclose(np.mod(got, 360), want, atol=1e-9)
    (brk,) = by_gid(ax.collections, "breakpoints")
    np.testing.assert_allclose(np.sort([s[0, 0] for s in brk.get_segments()]),
                               np.sort(np.degrees(p.breakpoints)))
    # step 1 takes any orientation: a band across the whole input axis
    (band,) = by_gid(ax.patches, "before band")
    assert band.get_x() == 0 and band.get_width() == 360
    assert by_gid(ax.lines, "before") == [] and by_gid(ax.lines, "transition") == []
    (after,) = by_gid(ax.lines, "after")
    np.testing.assert_allclose(mod(after.get_ydata(), 180), np.degrees(step.orientations),
                               atol=1e-6)
    assert "δ = 90.0°" in ax.get_title() and "any start" in ax.get_title()
    assert "deg" in ax.get_xlabel() and "deg" in ax.get_ylabel()


def test_plot_plan_orientations_before_and_after(rect, rect_push_plan):
    fig = drawing.plot_plan(rect_push_plan)
    s1, s2 = rect_push_plan.steps
    ax = fig.axes[1]
    (before,) = by_gid(ax.lines, "before")
    want = copies(np.asarray(s1.orientations) + s2.alpha, rect)
    np.testing.assert_allclose(np.sort(before.get_xdata()), want, atol=1e-9)
    np.testing.assert_allclose(want, [45, 135, 225, 315], atol=1e-9)
    (after,) = by_gid(ax.lines, "after")
    np.testing.assert_allclose(mod(after.get_ydata(), 180), np.degrees(s2.orientations),
                               atol=1e-6)
    assert mod(after.get_ydata(), 180).tolist() == [0.0]
    # one connector per orientation before, from the input axis to the output axis
    trans = by_gid(ax.lines, "transition")
    assert len(trans) == len(want)
    p = push_function(vote_curve(rect), s2.tau_range[0])
    edge = ax.get_xlim()[0]
    for ln in trans:
        (x0, y0), (x1, y1), (x2, y2) = ln.get_xydata()
        assert x0 == x1 and y0 == edge and x2 == edge and y1 == y2
        assert np.mod(y1, 360) == pytest.approx(np.degrees(p(np.radians(x0))))
    title = ax.get_title()
    assert "α = 45.0°" in title and "δ = 90.0°" in title
    assert f"margin {np.degrees(s2.margin):.1f}°" in title


def test_plot_plan_conveyor_shifts_and_final(rect, rect_conveyor_plan):
    plan = rect_conveyor_plan
    fig = drawing.plot_plan(plan)
    steps = plan.steps
    assert len(fig.axes) == len(steps) + 1
    for k in range(1, len(steps)):
        ax = fig.axes[k]
        (before,) = by_gid(ax.lines, "before")
        alpha = steps[k - 1].exit_offset - offset(steps[k])      # a tail leaves the part along the belt
        want = copies(np.asarray(steps[k - 1].orientations) + alpha, rect)
        np.testing.assert_allclose(np.sort(before.get_xdata()), want, atol=1e-9)
        (after,) = by_gid(ax.lines, "after")
        np.testing.assert_allclose(mod(after.get_ydata(), 180),
                                   np.degrees(steps[k].orientations), atol=1e-6)
        title = ax.get_title()
        assert title.startswith(f"fence {k + 1}: {steps[k].side}, β = {np.degrees(steps[k].beta):.1f}°")
        assert f"α = {np.degrees(alpha):+.1f}°" in title
    (last,) = by_gid(fig.axes[len(steps) - 1].lines, "after")
    assert mod(last.get_ydata(), 180).tolist() == mod([np.degrees(plan.final)], 180).tolist()
    assert "world orientation" in fig.axes[-1].get_title()


def test_plot_plan_friction_range_draws_both_ends(bracket_conveyor_plan):
    plan = bracket_conveyor_plan
    fig = drawing.plot_plan(plan)
    vote = vote_curve(plan.part)
    for ax, step in zip(fig.axes, plan.steps):
        lo, hi = step.tau_range
        assert hi > lo
        for gid, tau in (("push function", lo), ("push function (tau hi)", hi)):
            (line,) = by_gid(ax.lines, gid)
            _, risers = stair_levels_and_risers(line)
            np.testing.assert_allclose(risers, np.sort(np.degrees(push_function(vote, tau).breakpoints)),
                                       atol=1e-9)
        assert "…" in ax.get_title()
    assert fig.axes[0].get_title().startswith("fence 1:")
    assert "$\\tau_{hi}$" in [t.get_text() for t in fig.legends[0].get_texts()][1]


def test_plot_plan_final_panel(rect_push_plan, bracket_conveyor_plan):
    for plan in (rect_push_plan, bracket_conveyor_plan):
        ax = drawing.plot_plan(plan).axes[-1]
        (patch,) = by_gid(ax.patches, "final part")
        c, s = np.cos(plan.final), np.sin(plan.final)
        rot = plan.part.outline @ np.array([[c, -s], [s, c]]).T
        want = rot - [0.0, rot[:, 1].min()]
        np.testing.assert_allclose(patch.get_xy()[:len(want)], want, atol=1e-9)
        assert patch.get_xy()[:, 1].min() == pytest.approx(0.0, abs=1e-12)
        (fence,) = by_gid(ax.lines, "fence")
        np.testing.assert_allclose(fence.get_ydata(), [0, 0])
        (edge,) = by_gid(ax.lines, "resting edge")
        np.testing.assert_allclose(edge.get_ydata(), [0, 0], atol=1e-9)
        assert ax.get_aspect() == 1.0


def test_plot_plan_into_given_figure(rect_push_plan):
    fig = Figure()
    FigureCanvasAgg(fig)
    assert drawing.plot_plan(rect_push_plan, fig=fig) is fig
    assert len(fig.axes) == len(rect_push_plan.steps) + 1


@pytest.mark.parametrize("n, shape", [(2, (1, 2)), (3, (1, 3)), (4, (2, 2)), (5, (2, 3)),
                                      (9, (3, 3))])
def test_plan_grid(n, shape):
    rows, cols = _plan_grid(n)
    assert (rows, cols) == shape and rows * cols >= n


# --------------------------------------------------------------------- layout


def test_plot_layout_fences_and_belt(rect_conveyor_plan, bracket_conveyor_plan):
    for plan in (rect_conveyor_plan, bracket_conveyor_plan):
        ax = drawing.plot_layout(plan)
        fences = by_gid(ax.lines, "fence")
        assert len(fences) == len(plan.steps)
        half = 0.5 * plan.belt_width
        prev_end = -np.inf
        for ln, step in zip(fences, plan.steps):
            (x0, y0), (x1, y1) = ln.get_xydata()
            sign = -1.0 if step.side == "left" else 1.0
            assert (y1 - y0) / (x1 - x0) == pytest.approx(sign * np.tan(step.beta))
            assert y0 == pytest.approx(-sign * half)              # attached at its side's edge
            assert abs(y1) < half                                 # ends inside the belt
            assert np.hypot(x1 - x0, y1 - y0) <= step.fence_length + 1e-9
            assert x0 > prev_end                                  # one after another
            prev_end = x1
        (belt,) = by_gid(ax.patches, "belt")
        assert belt.get_height() == pytest.approx(plan.belt_width)
        assert belt.get_y() == pytest.approx(-half)
        labels = [t.get_text() for t in by_gid(ax.texts, "fence label")]
        assert labels == [f"{k}: {s.side}, β = {np.degrees(s.beta):.1f}°"
                          for k, s in enumerate(plan.steps, start=1)]
        assert ax.get_aspect() == 1.0
        assert ax.get_xlabel().endswith(f"({plan.part.units})")
        assert ax.get_ylabel().endswith(f"({plan.part.units})")


def test_plot_layout_parts(bracket_conveyor_plan):
    from feederplan import solve
    from feederplan.planning.feeder import FeederSpec

    # straight fences: each ghost rests on its fence's line (tests/test_belt.py draws tails)
    plan = solve(bracket_conveyor_plan.part, bracket_conveyor_plan.friction, FeederSpec("conveyor", tails=False),
                 n_starts=1000)
    part = plan.part
    ax = drawing.plot_layout(plan)
    (start,) = by_gid(ax.patches, "start part")
    (exit_,) = by_gid(ax.patches, "exit part")
    ghosts = by_gid(ax.patches, "part at fence")
    assert len(ghosts) == len(plan.steps)

    def orientation_of(patch):
        """The rotation taking the body outline onto the patch (a rigid copy: to scale)."""
        xy = patch.get_xy()[:len(part.outline)]
        a = part.outline - part.outline.mean(axis=0)
        b = xy - xy.mean(axis=0)
        ang = np.arctan2((a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum(), (a * b).sum())
        c, s = np.cos(ang), np.sin(ang)
        np.testing.assert_allclose(b, a @ np.array([[c, -s], [s, c]]).T, atol=1e-9)
        return float(wrap(ang))

    assert orientation_of(exit_) == pytest.approx(plan.final_world, abs=1e-9)
    assert orientation_of(start) == pytest.approx(START_ORIENTATION, abs=1e-9)
    assert orientation_of(ghosts[-1]) == pytest.approx(plan.final_world, abs=1e-6)
    # each ghost rests against its fence, on the side the belt drives it to
    for ghost, fence in zip(ghosts, by_gid(ax.lines, "fence")):
        (x0, y0), (x1, y1) = fence.get_xydata()
        d = np.array([x1 - x0, y1 - y0]) / np.hypot(x1 - x0, y1 - y0)
        normal = np.array([-d[1], d[0]]) * (1 if y1 > y0 else -1)   # upstream side
        assert normal[0] < 0
        dist = (ghost.get_xy() - [x0, y0]) @ normal
        assert dist.min() == pytest.approx(0.0, abs=1e-9)
    # the final rest is flat on its resting edge: two vertices on the fence
    dist = np.sort((ghosts[-1].get_xy()[:len(part.outline)] - [x0, y0]) @ normal)
    assert dist[1] == pytest.approx(0.0, abs=1e-9)
    (path,) = by_gid(ax.lines, "path")
    (c0,) = by_gid(ax.lines, "start part com")
    (c1,) = by_gid(ax.lines, "exit part com")
    np.testing.assert_allclose(path.get_xydata()[[0, -1]], [c0.get_xydata()[0], c1.get_xydata()[0]])
    assert np.all(np.diff(path.get_xdata()) >= 0)        # downstream all the way


def test_plot_layout_draws_on_given_axes(rect_conveyor_plan):
    ax = new_ax()
    assert drawing.plot_layout(rect_conveyor_plan, ax=ax) is ax
    assert ax.get_legend() is not None


def test_plot_layout_rejects_push_plans(rect_push_plan):
    msg = "plot_layout: a fence layout is drawn for conveyor plans, got a 'push' plan"
    with pytest.raises(FeederplanError) as err:
        drawing.plot_layout(rect_push_plan)
    assert str(err.value) == msg
    with pytest.raises(ValueError, match="drawn for conveyor plans"):
        drawing.plot_layout(rect_push_plan, ax=new_ax())


# ----------------------------------------------------------------------- save


def test_save_figure_png_svg_pdf(rect, tmp_path):
    ax = drawing.plot_part(rect)
    png = drawing.save_figure(ax.figure, tmp_path / "part.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    svg = drawing.save_figure(ax.figure, str(tmp_path / "part.svg"))
    assert "<svg" in svg.read_text()
    pdf = drawing.save_figure(ax, tmp_path / "part.PDF")  # an Axes: its figure
    assert pdf.read_bytes()[:4] == b"%PDF"


def test_save_figure_rejects_other_suffixes(rect, tmp_path):
    ax = drawing.plot_part(rect)
    path = tmp_path / "part.jpg"
    msg = f"{path}: expected an output file ending in .png, .svg or .pdf, got '.jpg'"
    with pytest.raises(ConfigError) as err:
        drawing.save_figure(ax.figure, path)
    assert str(err.value) == msg
    assert not path.exists()
    with pytest.raises(ValueError, match="got ''"):
        drawing.save_figure(ax.figure, tmp_path / "part")


HEX_NUT = ("name: hex-nut\nunits: mm\n"
           "outline:\n  polygon: [[10, 0], [5, 8.66], [-5, 8.66], [-10, 0], [-5, -8.66], [5, -8.66]]\n"
           "holes:\n  - path: [{arc: {center: [0, 0], radius: 4, start_deg: 0, end_deg: 360}}]\n"
           "friction: {mu: 0.3}\n")


def test_hex_nut_picture_title_agrees_with_solve(tmp_path, monkeypatch, capsys):
    """A hex nut drawn to 0.01 mm is 2-fold symmetric as drawn and 6-fold within the tolerance, as solve plans
    it: the picture's title says 6-fold (and the drawing's 2-fold), not "(2-fold symmetric)" alone."""
    from feederplan.cli import pictures
    from feederplan.cli.main import main

    path = tmp_path / "hex-nut.yaml"
    path.write_text(HEX_NUT, encoding="utf-8")
    assert main(["solve", str(path)]) == 0
    assert "symmetry 6-fold" in capsys.readouterr().out.splitlines()[0]
    figs = []
    monkeypatch.setattr(pictures, "save_picture", lambda fig, out: figs.append(fig))
    assert main(["show", str(path), "-o", str(tmp_path / "nut.png")]) == 0
    (fig,) = figs
    assert fig.axes[0].get_title() == "hex-nut  (6-fold symmetric within the tolerance, 2-fold as drawn)"
    square = make_part([[0, 0], [1, 0], [1, 1], [0, 1]], name="square")
    assert drawing.plot_part(square).get_title() == "square  (4-fold symmetric)"


def test_app_part_figure_title_names_the_planned_symmetry(tmp_path):
    pytest.importorskip("plotly")
    from feederplan.app import figures as app_figures
    from feederplan.geometry.tolerance import tolerant_part
    from feederplan.readwrite.config import load_part_file

    path = tmp_path / "hex-nut.yaml"
    path.write_text(HEX_NUT, encoding="utf-8")
    pf = load_part_file(path)
    k = tolerant_part(pf.part, pf.tolerance_class()).part.symmetry
    fig = app_figures.part_figure(pf.part, symmetry=k)
    assert fig.layout.title.text.startswith("hex-nut (6-fold symmetric within the tolerance, 2-fold as drawn)")
