"""Tests for feederplan.studies, feederplan.readwrite.sweep_report, feederplan.cli.sweep and
feederplan.drawing.htmlreport (``feederplan sweep``).

The worked example is the 2 x 1 rectangle of docs/mechanics.md: critical friction
mu = 0.5 and 2; free pushes need 2 steps below mu = 0.5 and 1 above it.
"""

import argparse
import io
import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from shared import RECT_VERTICES, bundled_path, rect_part

from feederplan import backends
from feederplan import studies as sw
from feederplan.cli import sweep as cli_sweep
from feederplan.drawing import htmlreport
from feederplan.drawing import sweep as sweep_pictures
from feederplan.errors import ConfigError
from feederplan.readwrite.config import load_part_file
from feederplan.readwrite.sweep_report import sweep_csv, sweep_json, sweep_table

RECT = str(bundled_path("rectangle"))
TRIANGLE = str(bundled_path("right-triangle"))
SVG_CAM = str(bundled_path("svg-cam"))
GRID = "0:1.0:0.05"
STARTS = 1000


def parse(argv):
    """Parse like ``feederplan sweep ...`` will (feederplan.cli.main calls add_arguments)."""
    p = argparse.ArgumentParser(prog="feederplan sweep")
    cli_sweep.add_arguments(p)
    return p.parse_args(argv)


@pytest.fixture(scope="module")
def rect_sweep():
    return sw.sweep([load_part_file(RECT)], GRID, models="both", n_starts=STARTS)


# --------------------------------------------------------------------------
# the worked example


def test_rectangle_push_length_jumps_at_the_critical_value(rect_sweep):
    grid = sw.parse_mu_grid(GRID)
    push = [(r.mu, r.length("push")) for r in rect_sweep.rows]
    assert [m for m, _ in push] == grid.tolist()
    assert all(n == 2 for m, n in push if m <= 0.5)
    assert all(n == 1 for m, n in push if m > 0.5)
    first_one = min(m for m, n in push if n == 1)
    assert first_one == min(g for g in grid if g > 0.5) == 0.55
    ps = rect_sweep.parts[0]
    assert ps.critical_mu.tolist() == pytest.approx([0.5, 2.0], abs=1e-12)
    by_mu = {r.mu: r for r in rect_sweep.rows}
    assert by_mu[0.5].at_critical and by_mu[0.5].critical_interval == pytest.approx((0.5, 0.5))
    assert by_mu[0.3].critical_interval == pytest.approx((0.0, 0.5)) and not by_mu[0.3].at_critical
    assert by_mu[0.7].critical_interval == pytest.approx((0.5, 2.0))
    # normal push: all 4 edges; cone-line pushes lose the short edges above mu = 0.5
    assert {r.stable_normal for r in rect_sweep.rows} == {4}
    assert all(r.stable_right_line == 4 and r.stable_left_line == 4 for r in rect_sweep.rows if r.mu < 0.5)
    assert all(r.stable_right_line == 2 and r.stable_left_line == 2 for r in rect_sweep.rows if r.mu > 0.5)
    assert not any(r.rolls for r in rect_sweep.rows)
    # margins: the 2-push plan keeps 18.43 deg = 45 deg - atan(1/2); a one-push plan has
    # none (JSON null)
    d = {r["mu"]: r for r in rect_sweep.to_dict()["rows"]}
    assert d[0.3]["push_margin_deg"] == pytest.approx(18.434948823, abs=1e-6)
    assert d[0.7]["push_length"] == 1 and d[0.7]["push_margin_deg"] is None


def test_rectangle_rolls_above_mu_2():
    res = sw.sweep([load_part_file(RECT)], "2.5", models="push", n_starts=STARTS)
    (row,) = res.rows
    assert row.rolls and row.stable_right_line == 0 and row.stable_left_line == 0
    assert row.stable_normal == 4
    assert row.critical_interval == (pytest.approx(2.0), math.inf)
    assert res.to_dict()["rows"][0]["critical_interval"][1] is None


def test_recommendation_is_the_picked_tradeoff_row_reverified_at_every_grid_mu(rect_sweep):
    grid = sw.parse_mu_grid(GRID)
    push = rect_sweep.recommendation("rectangle-2x1", "push")
    rows = push.tradeoff.rows
    # one push holds from the critical value 0.5 on (not from the grid's 0.55), but only for a push
    # direction right to 0.005 deg: the pick is two pushes over the whole range
    assert [(r.length, r.limited_by) for r in rows] == [(1, ("critical", "range")), (2, ("range", "range"))]
    assert rows[0].mu_lo == pytest.approx(0.5, abs=1e-12) and rows[0].direction_margin < math.radians(0.01)
    assert push.length == 2 and push.interval == (0.0, 1.0) and push.proved == (0.0, 1.0)
    conv = rect_sweep.recommendation("rectangle-2x1", "conveyor")
    assert conv.length == 1 and conv.interval == (pytest.approx(0.5, abs=1e-12), 1.0)
    assert conv.limited_by == ("critical", "range") and conv.lower_bound
    assert conv.proved == (pytest.approx(0.5002), 1.0)
    for rec in (push, conv):
        inside = [float(m) for m in grid if rec.proved[0] <= m <= rec.proved[1]]
        assert [m for m, _ in rec.reverification] == inside
        assert all(v.ok and v.trials == STARTS for _, v in rec.reverification)
        assert rec.reverified_ok
        assert (rec.plan.friction.mu_lo, rec.plan.friction.mu_hi) == rec.proved
        d = rec.to_dict()
        assert d["reverification"]["all_ok"] is True and d["reverification"]["grid_mu"] == inside
        assert "min_margin_deg" not in d["reverification"] and "closest_boundary_deg" in d["reverification"]
        assert d["interval"] == list(rec.interval) and d["limited_by"] == list(rec.limited_by)
        assert [r["length"] for r in d["tradeoff"]] == [r.length for r in rec.tradeoff.rows]
        assert set(d["tradeoff"][0]) >= {"length", "mu_lo", "mu_hi", "limited_by", "margin_deg", "plan"}


def test_recommendation_without_a_plan_and_for_frictionless_jaws():
    from feederplan.planning.feeder import FeederSpec

    rect = rect_part(name="r")
    rec = sw.recommend(rect, FeederSpec(), "push", [0.0, 0.2], [None, None])
    assert rec.plan is None and rec.to_dict()["interval"] is None
    sq = sw.recommend(rect, FeederSpec(), "squeeze", [0.0, 0.5, 1.0], [2, 2, 2], n_starts=STARTS)
    assert sq.interval is None and sq.length == 2 and sq.tradeoff is None
    d = sq.to_dict()
    assert d["interval"] is None and d["tradeoff"] is None and "frictionless" in d["note"]
    grasp = sw.recommend(rect, FeederSpec(), "push-grasp", [0.0, 0.5, 1.0], [1, 1, 1], n_starts=STARTS)
    assert grasp.interval is not None and grasp.interval[1] > grasp.interval[0]


# --------------------------------------------------------------------------
# outputs


def test_json_rows_and_recommendation_keys(rect_sweep):
    d = json.loads(sweep_json(rect_sweep))
    assert set(d) >= {"rows", "recommendation", "parts", "mu_grid", "models"}
    row = d["rows"][0]
    for key in ("part", "mu", "push_length", "conveyor_length", "push_margin_deg", "conveyor_margin_deg",
                "stable_normal", "stable_right_line", "stable_left_line", "rolls", "critical_interval"):
        assert key in row
    assert row["part"] == "rectangle-2x1" and row["critical_interval"] == [0.0, 0.5]
    assert d["parts"][0]["critical_mu"] == pytest.approx([0.5, 2.0])
    rec = d["recommendation"]["rectangle-2x1"]
    assert set(rec) == {"push", "conveyor"}
    assert rec["push"]["interval"] == [0.0, 1.0] and rec["push"]["length"] == 2
    assert rec["conveyor"]["interval"] == [pytest.approx(0.5, abs=1e-12), 1.0] and rec["conveyor"]["length"] == 1
    assert rec["conveyor"]["limited_by"] == ["critical", "range"] and rec["conveyor"]["lower_bound"] is True


def test_no_plan_gives_null_length_and_the_reason(bundled_part_file):
    # a hexagon on a conveyor above its critical mu = tan(30 deg): both fences roll it
    res = sw.sweep([bundled_part_file("hexagon")], "1.0", models="conveyor", n_starts=STARTS)
    (r,) = res.to_dict()["rows"]
    assert r["conveyor_length"] is None and r["conveyor_margin_deg"] is None
    assert "rolls" in r["conveyor_reason"] and r["rolls"] is True
    assert r["push_length"] is None and r["push_reason"] is None      # not swept
    assert res.to_dict()["recommendation"]["hexagon"]["conveyor"]["reason"] == "no plan at any grid mu"


def test_fences_that_would_jam_are_cut():
    res = sw.sweep([load_part_file(SVG_CAM)], "1.0", models="conveyor", n_starts=STARTS, recommend_plans=False)
    (r,) = res.to_dict()["rows"]
    assert r["conveyor_note"].startswith("beta_deg cut to [15, 43")   # 90 - 45 - 2 deg
    assert r["conveyor_length"] is not None or r["conveyor_reason"]


def test_no_plan_row_from_the_jamming_rule():
    from feederplan.readwrite.config import part_file_from_mapping

    pf = part_file_from_mapping({"outline": {"polygon": RECT_VERTICES},
                                 "feeder": {"model": "conveyor", "beta_deg": [40, 60]}}, where="r.yaml")
    res = sw.sweep([pf], "0:1.2:1.2", models="conveyor", n_starts=STARTS)
    lo, hi = res.to_dict()["rows"]
    assert lo["conveyor_length"] is not None
    assert hi["conveyor_length"] is None and "jams" in hi["conveyor_reason"]


def test_catalogue_table_csv(rect_sweep, tmp_path):
    res = sw.sweep([load_part_file(RECT), load_part_file(TRIANGLE)], "0:1:0.5", models="push", n_starts=STARTS)
    table = sweep_table(res)
    lines = table.splitlines()
    assert lines[0].split()[:3] == ["part", "mu", "push"]
    assert sum(1 for ln in lines if ln.startswith("rectangle-2x1 ")) == 3
    assert sum(1 for ln in lines if ln.startswith("triangle-3-4-5 ")) == 3
    assert "critical mu of rectangle-2x1: 0.5, 2" in table
    text = sweep_csv(res)
    import csv
    rows = list(csv.DictReader(io.StringIO(text)))
    assert len(rows) == 6 and rows[0]["part"] == "rectangle-2x1" and rows[-1]["part"] == "triangle-3-4-5"
    assert rows[1]["critical_lo"] == "0.5" and rows[1]["critical_hi"] == "0.5"
    assert rows[1]["at_critical"] == "True"


def test_run_writes_every_output(tmp_path, capsys):
    out = tmp_path / "report"
    args = parse([RECT, TRIANGLE, "--mu", "0:1:0.25", "--model", "push", "--starts", "1000", "--json",
                  "--csv", str(tmp_path / "s.csv"), "--plot", str(tmp_path / "s.png"), "-o", str(out)])
    assert cli_sweep.run(args) == 0
    d = json.loads(capsys.readouterr().out)
    assert len(d["rows"]) == 10
    assert (tmp_path / "s.csv").read_text().count("\n") == 11
    assert (tmp_path / "s.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in out.iterdir()) == ["index.html", "rectangle-2x1.html", "triangle-3-4-5.html"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".feederplan")]
    index = (out / "index.html").read_text()
    for href in re.findall(r'href="([^"]+)"', index):
        assert (out / href).is_file(), href
    page = (out / "rectangle-2x1.html").read_text()
    assert page.count("<img ") >= 4 and 'src="data:image/png;base64,' in page
    assert "plan for rectangle-2x1" in page
    # both knobs: the trade-off table and the centre of mass
    assert "<h3>Trade-off: push</h3>" in page and "<tr class=pick>" in page
    assert "The centre of mass as a knob" in page and 'alt="push CoM map"' in page
    assert 'alt="push CoM region"' in page and "it tolerates a centre of mass up to" in page


def test_report_for_conveyors_has_the_layout(rect_sweep):
    pages = htmlreport.render_report(rect_sweep)
    page = pages["rectangle-2x1.html"]
    assert "Recommended conveyor plan" in page and "fence layout" in page
    # every image is embedded: no relative picture to go missing
    srcs = re.findall(r'<img src="([^"]+)"', page)
    assert srcs and all(s.startswith("data:image/png;base64,") for s in srcs)


def test_nothing_is_written_when_rendering_fails(tmp_path, monkeypatch):
    def boom(*a, **k):
        raise RuntimeError("render failed")

    monkeypatch.setattr(htmlreport, "render_index", boom)
    args = parse([RECT, "--mu", "0:1:0.5", "--csv", str(tmp_path / "s.csv"), "-o", str(tmp_path / "rep")])
    with pytest.raises(RuntimeError):
        cli_sweep.run(args)
    assert list(tmp_path.iterdir()) == []


def test_write_pages_into_an_existing_directory(tmp_path):
    (tmp_path / "keep.txt").write_text("x")
    written = htmlreport.write_pages({"a.html": "<p>a</p>", "index.html": "<p>i</p>"}, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.html", "index.html", "keep.txt"]
    assert [p.name for p in written] == ["a.html", "index.html"]
    assert not [p for p in tmp_path.parent.iterdir() if p.name.startswith(".feederplan-report-")]


def test_plots_carry_the_data(rect_sweep):
    ps = rect_sweep.parts[0]
    ax = sweep_pictures.plot_lengths(ps, rect_sweep.mu, rect_sweep.models)
    (steps,) = [ln for ln in ax.lines if ln.get_gid() == "steps push"]
    x, y = steps.get_xdata(), steps.get_ydata()
    jump = [x[k] for k in range(1, len(y)) if y[k] != y[k - 1]]
    assert jump == [pytest.approx(0.5)]          # drawn at the exact critical value
    assert [ln.get_xdata()[0] for ln in ax.lines if ln.get_gid() == "critical"] == [pytest.approx(0.5)]
    assert len([p for p in ax.patches if p.get_gid() == "recommended push"]) == 1
    # a bar per trade-off row, at its length over its interval
    for m in ("push", "conveyor"):
        rows = rect_sweep.recommendation("rectangle-2x1", m).tradeoff.rows
        bars = [ln for ln in ax.lines if ln.get_gid() == f"tradeoff {m}"]
        assert [tuple(b.get_xdata()) for b in bars] == [(r.mu_lo, r.mu_hi) for r in rows]
        assert [round(b.get_ydata()[0]) for b in bars] == [r.length for r in rows]
    # margins on the twin axis, in degrees: the smaller of the orientation margin (18.43 for the
    # 2-push plan; a 1-push plan has none) and the push-direction margin
    (marg,) = [ln for ln in ax.margin_axis.lines if ln.get_gid() == "margin push"]
    by_mu = dict(zip(rect_sweep.mu.tolist(), marg.get_ydata()))
    assert by_mu[0.3] == pytest.approx(18.4349488, abs=1e-6)
    one = next(r for r in ps.rows if r.mu == 0.7).results["push"]
    assert one.length == 1 and by_mu[0.7] == pytest.approx(np.degrees(one.direction_margin))
    ax3 = sweep_pictures.plot_epsd_interval(ps, 1.0, rect_sweep.models)
    slabs = [c for c in ax3.collections if c.get_gid() == "recommended push"]
    assert len(slabs) == 1
    fig = sweep_pictures.plot_sweep(rect_sweep)
    assert len(fig.axes) == 3           # lengths, their margin axis, the extended PSD


def test_grid_values_without_a_plan_are_marked(bundled_part_file):
    res = sw.sweep([bundled_part_file("hexagon")], "0.2:1.0:0.4", models="conveyor", n_starts=STARTS)
    ps = res.parts[0]
    ax = sweep_pictures.plot_lengths(ps, res.mu, res.models)
    (cross,) = [ln for ln in ax.lines if ln.get_gid() == "no plan conveyor"]
    assert cross.get_xdata().tolist() == [m for m, n in zip(res.mu.tolist(), ps.lengths("conveyor")) if n is None]
    assert len(cross.get_xdata()) >= 1


# --------------------------------------------------------------------------
# parallel and distributed runs


def test_jobs_do_not_change_the_result():
    a = sweep_json(sw.sweep([load_part_file(RECT), load_part_file(TRIANGLE)], "0:1:0.1", models="both", jobs=1, n_starts=STARTS))
    b = sweep_json(sw.sweep([load_part_file(RECT), load_part_file(TRIANGLE)], "0:1:0.1", models="both", jobs=2, n_starts=STARTS))
    assert a == b


def test_dask_cluster_gives_the_same_result():
    distributed = pytest.importorskip("distributed")
    serial = sweep_json(sw.sweep([load_part_file(RECT), load_part_file(TRIANGLE)], "0:1:0.2", models="both", n_starts=STARTS))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        res = sw.sweep([load_part_file(RECT), load_part_file(TRIANGLE)], "0:1:0.2", models="both", n_starts=STARTS,
                       dask=cluster.scheduler_address)
    assert sweep_json(res) == serial


def test_dask_missing_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)   # import distributed -> ImportError
    with pytest.raises(ConfigError, match=r"^--dask: .*pip install 'feederplan\[dask\]'"):
        cli_sweep.run(parse([RECT, "--mu", "0.3", "--dask", "tcp://127.0.0.1:1"]))


def test_progress_bar_only_when_asked_or_on_a_terminal():
    buf = io.StringIO()
    bar = backends.Progress(4, stream=buf)             # a StringIO is not a terminal
    bar.update(4)
    bar.close()
    assert buf.getvalue() == ""
    buf = io.StringIO()
    bar = backends.Progress(4, enabled=True, stream=buf, delay=0.0)
    for _ in range(4):
        bar.update()
    bar.close()
    assert "4/4" in buf.getvalue() and "#" * 30 in buf.getvalue() and buf.getvalue().endswith("\n")


# --------------------------------------------------------------------------
# bad input


@pytest.mark.parametrize("argv, match", [
    (["--mu", "1:0:0.1"], r"^--mu: expected LO:HI:STEP with LO <= HI, got '1:0:0.1'$"),
    (["--mu", "abc"], r"^--mu: expected LO:HI:STEP or LO:HI .*got 'abc'$"),
    (["--mu", "0:1:0.1:2"], r"^--mu: expected LO:HI:STEP or LO:HI .*got '0:1:0.1:2'$"),
    (["--mu", "1:0"], r"^--mu: expected LO:HI:STEP with LO <= HI, got '1:0'$"),
    (["--mu", "0:1:0"], r"^--mu: .*STEP > 0"),
    (["--mu=-1:1:0.1"], r"^--mu: expected friction >= 0"),
    (["--mu", "0:1000:0.0001"], r"^--mu: expected at most 10000 friction values"),
    (["--jobs", "0"], r"^--jobs: expected a whole number >= 1, got 0$"),
    (["--model", "pushh"], r"^--model: expected one of 'push', 'conveyor', 'squeeze', 'push-grasp', 'both', 'all', got 'pushh'"),
    (["--starts", "10"], r"^--starts: expected a whole number >= 1000, got 10$"),
    (["--plot", "x.jpg"], r"^--plot x.jpg: expected a file ending in \.png"),
    (["--csv", "/no/such/dir/x.csv"], r"^--csv /no/such/dir/x.csv: the directory"),
])
def test_bad_flags_name_the_flag(argv, match):
    with pytest.raises(ConfigError, match=match):
        cli_sweep.run(parse([RECT] + argv))


def test_mu_lo_hi_is_the_range_in_the_default_step():
    """``sweep --mu 0:1`` reads as ``solve --mu 0:1`` does, a range: sampled in DEFAULT_MU_STEP."""
    grid = sw.parse_mu_grid("0:1")
    assert sw.DEFAULT_MU_STEP == "0.01"
    assert len(grid) == 101 and grid[0] == 0.0 and grid[-1] == 1.0
    assert grid.tolist() == sw.parse_mu_grid("0:1:0.01").tolist()
    args = parse([RECT, "--mu", "0.2:0.25"])
    assert args.mu == "0.2:0.25"
    assert sw.parse_mu_grid(args.mu).tolist() == [0.2, 0.21, 0.22, 0.23, 0.24, 0.25]


def test_sweep_cli_takes_mu_lo_hi(capsys):
    from feederplan.cli.main import main
    code = main(["sweep", RECT, "--mu", "0.3:0.32", "--model", "push", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert json.loads(out)["mu_grid"]["values"] == [0.3, 0.31, 0.32]


def test_bad_part_file_names_the_file(tmp_path):
    with pytest.raises(ConfigError, match="nope.yaml: no such file"):
        cli_sweep.run(parse([str(tmp_path / "nope.yaml"), "--mu", "0.3"]))


def test_sweep_takes_parts_not_paths():
    # the library reads no file: a path is loaded first (the CLI does it)
    with pytest.raises(ConfigError, match=r"^parts\[1\]: expected a Part or a loaded part file "
                                          r"\(load_part_file\(path\)\), got '.*rectangle\.yaml'$"):
        sw.sweep([load_part_file(TRIANGLE), RECT], "0.3", models="push", n_starts=STARTS)
    with pytest.raises(ConfigError, match=r"^parts\[0\]: expected a Part .*, got 3 \(int\)$"):
        sw.sweep([3], "0.3", models="push", n_starts=STARTS)
    with pytest.raises(ConfigError, match=r"^parts\[0\]\.feeder: expected a FeederSpec, got dict$"):
        sw.sweep([SimpleNamespace(part=load_part_file(RECT).part, feeder={"model": "push"})], "0.3",
                 models="push", n_starts=STARTS)


def test_output_must_be_a_directory(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(ConfigError, match=r"^-o .*: expected a directory, got a file$"):
        cli_sweep.run(parse([RECT, "--mu", "0.3", "-o", str(f)]))


# --------------------------------------------------------------------------
# the report in a browser

CHECK_SCRIPT = (
    "<script>window.addEventListener('load', function () {"
    " var im = document.images, bad = 0;"
    " for (var i = 0; i < im.length; i++) { if (!im[i].complete || im[i].naturalWidth === 0) bad++; }"
    " document.title = 'images=' + im.length + ' broken=' + bad; });</script>")


def _browser_count(chromium, page: Path, profile: Path):
    """(images, broken) in ``page`` as a headless Chromium loads it."""
    probe = page.with_name("_probe_" + page.name)
    probe.write_text(page.read_text(encoding="utf-8").replace("</body>", CHECK_SCRIPT + "</body>"),
                     encoding="utf-8")
    try:
        out = subprocess.run(
            [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--no-first-run",
             f"--user-data-dir={profile}", "--virtual-time-budget=5000", "--dump-dom",
             probe.as_uri()], check=False, capture_output=True, text=True, timeout=90).stdout
    finally:
        probe.unlink()
    m = re.search(r"<title>images=(\d+) broken=(\d+)</title>", out)
    assert m, f"no result from the browser for {page.name}: {out[:200]!r}"
    return int(m.group(1)), int(m.group(2))


def test_report_opens_in_a_browser_with_no_missing_image(rect_sweep, tmp_path):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        pytest.skip("no chromium (apt-get install -y chromium)")
    out = tmp_path / "report"
    from feederplan.studies.com_map import sweep_knobs

    htmlreport.write_html_report(rect_sweep, out, sweep_knobs(rect_sweep, grid=4))
    profile = tmp_path / "profile"
    # the probe sees a missing picture (a control for the check itself)
    control = tmp_path / "control.html"
    control.write_text("<!DOCTYPE html><html><head><title>x</title></head><body>"
                       "<img src='missing.png' alt=''></body></html>")
    assert _browser_count(chromium, control, profile) == (1, 1)
    n, broken = _browser_count(chromium, out / "rectangle-2x1.html", profile)
    assert n >= 9 and broken == 0        # part, lengths, PSD, extended PSD, fence layout, CoM maps and regions
    n, broken = _browser_count(chromium, out / "index.html", profile)
    assert n == 1 and broken == 0


# --------------------------------------------------------------------------
# one failing part does not end a catalogue's sweep


def _fail_for(monkeypatch, name, error):
    """Make every solve of the part called ``name`` raise ``error`` (in this process: --jobs 1)."""
    from feederplan.studies import solving

    real = solving._solve

    def solve(part, *args, **kwargs):
        if part.name == name:
            raise error
        return real(part, *args, **kwargs)
    monkeypatch.setattr(solving, "_solve", solve)


def test_a_failing_part_is_reported_in_one_line_and_the_others_swept(tmp_path, monkeypatch, capsys):
    from feederplan.errors import InternalError

    _fail_for(monkeypatch, "triangle-3-4-5", InternalError("the fence design does not end in one orientation"))
    csv = tmp_path / "s.csv"
    args = parse([TRIANGLE, RECT, "--mu", "0:1:0.5", "--model", "push", "--starts", "1000", "--json",
                  "--csv", str(csv)])
    assert cli_sweep.run(args) == 0
    out, err = capsys.readouterr()
    assert err.splitlines() == [f"feederplan: warning: sweep: {TRIANGLE}: skipped, internal error (a bug in "
                                "feederplan; please report it): the fence design does not end in one orientation",
                                f"sweep rows (CSV) written to {csv}"]
    d = json.loads(out)
    assert {r["part"] for r in d["rows"]} == {"rectangle-2x1"}
    assert d["skipped"] == [{"part": TRIANGLE, "message": "the fence design does not end in one orientation",
                             "internal_error": True}]
    assert "triangle" not in csv.read_text()


def test_every_part_failing_is_the_error_of_the_first(monkeypatch):
    from feederplan.errors import InternalError

    _fail_for(monkeypatch, "rectangle-2x1", InternalError("a bug"))
    with pytest.raises(InternalError, match=r"^.*rectangle\.yaml: a bug$"):
        sw.sweep([load_part_file(RECT)], "0:1:0.5", models="push", n_starts=STARTS, recommend_plans=False)


def test_a_tolerance_that_swallows_a_part_is_refused(capsys):
    args = parse([RECT, TRIANGLE, "--mu", "0.3", "--model", "push", "--tolerance", "0.6", "--starts", "1000"])
    with pytest.raises(ConfigError, match=r"^--tolerance: expected a tolerance that, with the centre of mass's "
                                          r"\(0.002\), stays below 0.5 cm, the distance from the centre of mass"):
        cli_sweep.run(args)
