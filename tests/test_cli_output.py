"""What the command line prints: the "written to" lines, ``solve --json`` without a plan,
human-readable numbers without float noise, the PSD's memory bound and the part picture.

Called as ``main([...])``, output read with capsys.
"""

import json
from pathlib import Path

import pytest

from feederplan.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
PARTS = ROOT / "configs" / "parts"
RECT = PARTS / "rectangle.yaml"
STARTS = ["--starts", "1000"]


def run(argv, capsys):
    """Call main(argv); return (exit code, stdout, stderr)."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def written_lines(err):
    return [line for line in err.splitlines() if " written to " in line]


# ------------------------------------------------------- one "written to" rule

PICTURE_COMMANDS = [
    ["show"], ["psd", "--resolution", "2"], ["vote"], ["radius"], ["diameter"], ["epsd", "--slices"],
]


@pytest.mark.parametrize("command", PICTURE_COMMANDS, ids=lambda c: c[0])
def test_picture_commands_say_written_on_stderr(tmp_path, capsys, command):
    target = tmp_path / "pic.png"
    code, out, err = run([command[0], RECT, *command[1:], "-o", target], capsys)
    assert code == 0, err
    assert target.is_file()
    assert written_lines(err) == [err.strip()]
    assert err.strip().endswith(f" written to {target}")
    assert "written to" not in out


def test_show_without_output_writes_and_says_nothing(capsys):
    code, out, err = run(["show", RECT], capsys)
    assert code == 0 and err == "" and out.startswith("part ")


def test_solve_says_each_file_written_and_keeps_stdout_json(tmp_path, capsys):
    plan, plot, layout = tmp_path / "plan.yaml", tmp_path / "trace.png", tmp_path / "layout.dxf"
    code, out, err = run(["solve", RECT, "--model", "conveyor", "--json", "-o", plan, "--plot", plot,
                          "--layout", layout, *STARTS], capsys)
    assert code == 0, err
    json.loads(out)                                     # stdout is the JSON, nothing else
    lines = written_lines(err)
    assert len(lines) == 3
    for path in (plan, plot, layout):
        assert path.is_file()
        assert sum(line.endswith(f" written to {path}") for line in lines) == 1


def test_solve_picture_layout_says_written(tmp_path, capsys):
    layout = tmp_path / "layout.png"
    code, out, err = run(["solve", RECT, "--model", "conveyor", "--layout", layout, *STARTS], capsys)
    assert code == 0, err
    assert written_lines(err) == [f"fence layout of rectangle-2x1 written to {layout}"]
    assert "written to" not in out


def test_sweep_says_each_output_written(tmp_path, capsys):
    out_dir, csv, plot = tmp_path / "report", tmp_path / "rows.csv", tmp_path / "sweep.png"
    code, out, err = run(["sweep", RECT, "--mu", "0.3", "--model", "push", "--json", "-o", out_dir,
                          "--csv", csv, "--plot", plot, "--no-progress",
                          *STARTS], capsys)
    assert code == 0, err
    json.loads(out)
    lines = written_lines(err)
    assert len(lines) == 3
    for path in (out_dir, csv, plot):
        assert path.exists()
        assert sum(line.endswith(f" written to {path}") for line in lines) == 1


def test_import_says_written_on_stderr(tmp_path, capsys):
    target = tmp_path / "bracket.yaml"
    code, out, err = run(["import", PARTS / "bracket.dxf", "-o", target], capsys)
    assert code == 0, err
    assert out == ""
    assert written_lines(err) == [err.strip()] and err.strip().endswith(f"written to {target}")


# ------------------------------------------------------- solve --json, no plan

LBRACKET = PARTS / "l-bracket.yaml"


def test_solve_json_without_a_plan_prints_why(capsys):
    code, out, err = run(["solve", LBRACKET, "--max-length", "2", "--json", *STARTS], capsys)
    assert code == 1
    d = json.loads(out)
    assert d == {"part": "l-bracket", "model": "push", "mu": 0.3, "plan": None, "length": None,
                 "reason": "length", "message": "no plan of at most 2 steps (the shortest has 3)"}
    assert err == f"feederplan: no plan: {d['message']}\n"


def test_solve_json_without_a_plan_for_a_friction_range(tmp_path, capsys):
    # mu = 3: the part rolls along every conveyor fence; nothing is written
    target = tmp_path / "plan.yaml"
    code, out, err = run(["solve", RECT, "--model", "conveyor", "--mu", "3", "--json", "-o", target,
                          *STARTS], capsys)
    assert code == 1 and not target.exists()
    d = json.loads(out)
    assert d["plan"] is None and d["length"] is None and d["model"] == "conveyor" and d["mu"] == 3
    assert d["reason"] and err == f"feederplan: no plan: {d['message']}\n"


# ------------------------------------------------------- sweep grid without float noise

def test_sweep_grid_values_are_the_decimals_written(capsys):
    code, out, err = run(["sweep", RECT, "--mu", "0:1:0.05", "--model", "push", "--json", "--no-progress",
                          *STARTS], capsys)
    assert code == 0, err
    mus = sorted({row["mu"] for row in json.loads(out)["rows"]})
    assert mus == [float(f"{k * 5}e-2") for k in range(21)]
    assert 0.2 in mus and 0.19999999999999968 not in mus


@pytest.mark.parametrize("text, n", [("0:9e-10:1e-13", 9001), ("1000:1000.0009:0.0000001", 9001),
                                     ("0.1:0.7:0.1", 7), ("0:1.5:0.01", 151)])
def test_grid_values_are_exact_and_distinct(text, n):
    from decimal import Decimal

    from feederplan.studies.grid import parse_mu_grid

    lo, hi, step = (Decimal(f) for f in text.split(":"))
    g = parse_mu_grid(text)
    assert len(g) == n and len(set(g.tolist())) == n        # steps finer than 1e-12 stay distinct
    assert g.tolist() == [float(lo + k * step) for k in range(n)]


# ------------------------------------------------------- no float noise in text

CENTRED_RECT = "name: centred\nunits: cm\noutline:\n  polygon: [[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]]\n"


def _centre_line(out):
    return next(line for line in out.splitlines() if line.startswith("centre of mass "))


@pytest.mark.parametrize("part", ["centred", "hexagon"])
def test_show_prints_a_centred_part_at_zero(tmp_path, capsys, part):
    if part == "centred":
        path = tmp_path / "centred.yaml"
        path.write_text(CENTRED_RECT, encoding="utf-8")
    else:
        path = PARTS / "hexagon.yaml"           # hull centroid 1.459e-16 before
    code, out, err = run(["show", path], capsys)
    assert code == 0, err
    assert _centre_line(out) == "centre of mass (0, 0) (area centroid); hull centroid (0, 0)"
    assert "e-1" not in out and "-0," not in out and "-0)" not in out


def test_show_keeps_what_the_input_resolves(tmp_path, capsys):
    # an offset of 1e-4 of the part's size is a real offset, not noise
    path = tmp_path / "off.yaml"
    path.write_text(CENTRED_RECT + "com: [0.0002, -0.0001]\n", encoding="utf-8")
    code, out, err = run(["show", path], capsys)
    assert code == 0, err
    assert _centre_line(out).startswith("centre of mass (0.0002, -0.0001) (given)")


def test_show_text_is_otherwise_part_summary(capsys):
    from feederplan.geometry.tolerance import default_tolerance, tolerant_part
    from feederplan.mechanics.vote import vote_curve
    from feederplan.readwrite.config import load_part_file
    from feederplan.readwrite.report import part_summary

    part = load_part_file(str(PARTS / "trapezoid.yaml")).part
    tp = tolerant_part(part, default_tolerance(part))
    code, out, err = run(["show", PARTS / "trapezoid.yaml"], capsys)
    assert code == 0 and out == part_summary(part, vote_curve(tp.part), tp) + "\n"


def test_resolve_lengths_drops_noise_and_negative_zero():
    from feederplan.geometry.resolution import resolve_lengths

    v = resolve_lengths([4.132e-16, -1.881e-16, -1e-12, 12.345678912], size=20.0)
    assert v.tolist() == [0.0, 0.0, 0.0, 12.3457]
    assert [f"{x:.4g}" for x in v[:3]] == ["0", "0", "0"]


# ------------------------------------------------------- psd: memory bounded by the picture

def test_psd_finest_resolution_is_drawn_at_the_pictures_pixels(tmp_path, capsys, monkeypatch):
    import feederplan.mechanics.psd as mpsd
    from feederplan.drawing.psd import psd_pixel_limit

    shapes = []
    real = mpsd.push_stability_diagram

    def spy(*a, **k):
        d = real(*a, **k)
        shapes.append(d.shape)
        return d

    monkeypatch.setattr(mpsd, "push_stability_diagram", spy)
    target = tmp_path / "psd.png"
    code, out, err = run(["psd", RECT, "--resolution", "0.01", "-o", target], capsys)
    assert code == 0, err
    assert target.is_file() and out == ""
    phi, delta = psd_pixel_limit()
    assert shapes == [(round(2 * 3.141592653589793 / phi), round(3.141592653589793 / delta))] == [(1350, 690)]
    assert err == (f"PSD of rectangle-2x1 at mu = 0.3: 1350 x 690 pixels (0.267 x 0.261 deg, the finest "
                   f"the picture shows; 0.01 deg asked) written to {target}\n")


def test_psd_coarse_resolution_is_kept(tmp_path, capsys):
    target = tmp_path / "psd.png"
    code, out, err = run(["psd", RECT, "--resolution", "2", "-o", target], capsys)
    assert code == 0
    assert err == f"PSD of rectangle-2x1 at mu = 0.3: 180 x 90 pixels (2 deg) written to {target}\n"


def test_psd_at_the_documented_minimum_stays_small(tmp_path):
    # peak memory of the whole command (was killed: 4.8 GiB for one float array; 540 MB at 0.1 deg)
    import subprocess
    import sys

    # the peak of this process alone: /proc's VmHWM starts afresh at exec, while ru_maxrss keeps the
    # high-water mark of the (large) pytest process it was forked from
    code = ("import resource, sys; from feederplan.cli.main import main; "
            f"rc = main(['psd', {str(RECT)!r}, '--resolution', '0.01', '-o', {str(tmp_path / 'p.png')!r}]); "
            "hwm = [int(line.split()[1]) for line in open('/proc/self/status') if line.startswith('VmHWM')] "
            "if sys.platform.startswith('linux') else []; "
            "print(rc, hwm[0] if hwm else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    rc, kb = r.stdout.split()
    assert rc == "0", r.stderr
    assert int(kb) < 400_000, f"peak {int(kb) // 1000} MB"


def test_push_stability_diagram_refuses_what_cannot_fit():
    import numpy as np

    from feederplan.errors import FeederplanError
    from feederplan.geometry.part import make_part
    from feederplan.mechanics.psd import push_stability_diagram
    from feederplan.mechanics.vote import vote_curve

    vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    with pytest.raises(FeederplanError, match=r"^resolution: expected at most 64000000 PSD pixels, "
                                              r"got 36000 x 18000 \(0.01 x 0.01 deg pixels"):
        push_stability_diagram(vc, 0.3, resolution=np.radians(0.01))


def test_push_stability_diagram_in_blocks_is_the_whole_array(monkeypatch):
    import numpy as np

    import feederplan.mechanics.psd as mpsd
    from feederplan.geometry.part import make_part
    from feederplan.mechanics.funnels import TIE_TOL, effective_direction
    from feederplan.mechanics.vote import vote_curve

    vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    monkeypatch.setattr(mpsd, "BLOCK_PIXELS", 1000)          # many blocks, a ragged last one
    for mu in (0.0, 0.5, 1.3):
        d = mpsd.push_stability_diagram(vc, mu, resolution=np.radians(0.7))
        diff = d.psi[:, None] - effective_direction(d.delta, np.arctan(mu))[None, :]
        whole = (diff > TIE_TOL).astype(np.int8) - (diff < -TIE_TOL)
        assert d.values.dtype == np.int8 and np.array_equal(d.values, whole)
        assert {-1, 1} <= set(np.unique(d.values).tolist())


# ------------------------------------------------------- the part picture

def _annotation(ax, gid):
    (a,) = [t for t in ax.texts if t.get_gid() == gid]
    return a


@pytest.mark.parametrize("name", ["l-bracket", "off-centre"])
def test_com_and_hull_centroid_labels_sit_by_their_own_markers(name):
    import numpy as np

    from feederplan import drawing
    from feederplan.readwrite.config import load_part_file

    part = load_part_file(str(PARTS / f"{name}.yaml")).part
    ax = drawing.plot_part(part)
    away = part.com - part.hull_centroid                 # from the cross to the dot
    c, hc = _annotation(ax, "com-label"), _annotation(ax, "hull-centroid-label")
    assert c.get_text() == "c" and hc.get_text() == "hull centroid"
    np.testing.assert_allclose(c.xy, part.com)
    np.testing.assert_allclose(hc.xy, part.hull_centroid)
    assert np.dot(c.xyann, away) > 0 and np.dot(hc.xyann, away) < 0
    # drawn: each label's box is nearer its own marker than the other one
    fig = ax.figure
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    to_px = ax.transData.transform
    for label, own, other in ((c, part.com, part.hull_centroid), (hc, part.hull_centroid, part.com)):
        box = label.get_window_extent(r)
        centre = np.array([(box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2])
        assert np.linalg.norm(centre - to_px(own)) < np.linalg.norm(centre - to_px(other))


def test_curved_part_picture_has_no_vertex_numbers(tmp_path, capsys):
    from feederplan import drawing
    from feederplan.readwrite.config import load_part_file

    part = load_part_file(str(PARTS / "rounded-rectangle.yaml")).part
    assert part.curved and len(part.hull) > 1000      # numbers like 361, 722, 1083 before
    ax = drawing.plot_part(part)
    assert [t for t in ax.texts if t.get_gid() == "edge"] == []
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["outline", "convex hull",
                                                                   "centre of mass c"]
    code, out, err = run(["show", PARTS / "rounded-rectangle.yaml", "-o", tmp_path / "p.png"], capsys)
    assert code == 0 and (tmp_path / "p.png").is_file()


def test_polygon_part_picture_numbers_every_hull_edge():
    from feederplan import drawing
    from feederplan.readwrite.config import load_part_file

    part = load_part_file(str(PARTS / "l-bracket.yaml")).part
    ax = drawing.plot_part(part)
    assert sorted(t.get_text() for t in ax.texts if t.get_gid() == "edge") == [str(i) for i in range(5)]
