"""The diameter-function picture (drawing.plot_diameter) and `feederplan diameter`.

Artist data, not pixels.
"""


import numpy as np
import pytest

pytest.importorskip("matplotlib")

from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from feederplan import drawing  # noqa: E402
from feederplan.mechanics.squeeze import diameter_function, squeeze_function  # noqa: E402


def by_gid(artists, gid):
    return [a for a in artists if a.get_gid() == gid]


def test_plot_diameter_of_the_rectangle(rect):
    ax = drawing.plot_diameter(rect)
    (line,) = by_gid(ax.lines, "diameter")
    x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
    assert x[0] == 0.0 and x[-1] == 360.0
    np.testing.assert_allclose(y, 2 * np.abs(np.sin(np.radians(x))) + np.abs(np.cos(np.radians(x))),
                               atol=1e-12)
    (mins,) = by_gid(ax.lines, "minima")
    np.testing.assert_allclose(mins.get_xdata(), [0, 90, 180, 270, 360], atol=1e-9)
    np.testing.assert_allclose(mins.get_ydata(), [1, 2, 1, 2, 1], atol=1e-9)
    (maxs,) = by_gid(ax.lines, "maxima")
    a = np.degrees(np.arctan(2.0))
    np.testing.assert_allclose(maxs.get_xdata(), [a, 180 - a, 180 + a, 360 - a], atol=1e-9)
    np.testing.assert_allclose(maxs.get_ydata(), [np.sqrt(5)] * 4, atol=1e-6)
    assert ax.get_ylabel().endswith("(cm)")
    (twin,) = by_gid(ax.figure.axes, "squeeze-axes")
    (stairs,) = by_gid(twin.lines, "squeeze")
    sx, sy = np.asarray(stairs.get_xdata()), np.asarray(stairs.get_ydata())
    # the staircase's level at the middle of each funnel is its stable orientation
    for probe, level in [(30, 360), (90, 90), (150, 180), (270, 270), (330, 360)]:
        i = np.nonzero((sx[:-1] <= probe) & (sx[1:] >= probe) & (sy[:-1] == sy[1:]))[0]
        assert len(i) and sy[i[0]] % 360 == pytest.approx(level % 360), (probe, sy[i])


def test_plot_diameter_on_given_axes_of_a_curved_part(bundled_part):
    fig = Figure()
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    part = bundled_part("svg-cam")
    assert drawing.plot_diameter(part, ax) is ax
    (line,) = by_gid(ax.lines, "diameter")
    x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
    np.testing.assert_allclose(y, diameter_function(part, np.radians(x)), atol=1e-9)
    (mins,) = by_gid(ax.lines, "minima")
    want = np.sort(np.degrees(squeeze_function(part).stable))
    got = np.asarray(mins.get_xdata())
    np.testing.assert_allclose(got[got < 360 - 1e-9], want, atol=1e-6)


def test_cli_diameter_writes_png(run_cli, parts_dir, tmp_path):
    target = tmp_path / "d.png"
    code, out, err = run_cli(["diameter", parts_dir / "thin-l.yaml", "-o", target])
    assert code == 0, err
    assert target.read_bytes().startswith(b"\x89PNG\r\n\x1a\n") and target.stat().st_size > 1000
    assert out == "" and err == f"diameter function of thin-l written to {target}\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.png"]


@pytest.mark.parametrize("name, what", [("d.jpg", "expected a file ending in .png, .svg, .pdf, got '.jpg'"),
                                        ("no-such-dir/d.png", "does not exist")])
def test_cli_diameter_bad_output(run_cli, parts_dir, tmp_path, name, what):
    target = tmp_path / name
    code, out, err = run_cli(["diameter", parts_dir / "thin-l.yaml", "-o", target])
    assert code == 2 and out == "" and "Traceback" not in err
    assert err.count("\n") == 1 and err.startswith(f"feederplan: error: -o {target}: ")
    assert what in err
    assert list(tmp_path.iterdir()) == []


def test_cli_diameter_bad_part(run_cli, tmp_path):
    part = tmp_path / "bad.yaml"
    part.write_text("outline:\n  polygon: [[0, 0], [2, 0]]\n", encoding="utf-8")
    code, out, err = run_cli(["diameter", part, "-o", tmp_path / "d.png"])
    assert code == 2 and err.count("\n") == 1 and str(part) in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]


def test_a_tie_is_one_marker_explained(bundled_part):
    """The L-bracket's d has a minimum and a maximum at 26.6 deg (and 206.6): not two triangles on top of each
    other without a word, but one tie marker, labelled, and a legend entry saying what a tie is."""
    part = bundled_part("l-bracket")
    ax = drawing.plot_diameter(part)
    (ties,) = by_gid(ax.lines, "ties")
    tie_x = np.asarray(ties.get_xdata())
    np.testing.assert_allclose(tie_x, [np.degrees(np.arctan(0.5)), 180 + np.degrees(np.arctan(0.5))], atol=1e-6)
    (mins,) = by_gid(ax.lines, "minima")
    (maxs,) = by_gid(ax.lines, "maxima")
    shown_min = np.asarray(mins.get_xdata())[mins.get_markevery()]
    shown_max = np.asarray(maxs.get_xdata())[maxs.get_markevery()]
    for x in tie_x:              # the data keep every extremum; no triangle is drawn at a tie
        assert np.min(np.abs(np.asarray(mins.get_xdata()) - x)) < 1e-6
        assert np.min(np.abs(shown_min - x)) > 1 and np.min(np.abs(shown_max - x)) > 1
    labels = [t.get_text() for t in ax.texts]
    assert "26.6° tie" in labels and "206.6° tie" in labels
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(t.startswith("tie: a minimum and a maximum at once") for t in legend)


def test_no_tie_no_tie_marker(rect):
    ax = drawing.plot_diameter(rect)
    assert by_gid(ax.lines, "ties") == []
    assert not any("tie" in t.get_text() for t in ax.get_legend().get_texts())
