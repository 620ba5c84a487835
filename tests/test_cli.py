"""Tests for feederplan.cli.main, called as ``main([...])``.

Bad input: exit code 2, exactly one line ``feederplan: error: ...`` on
stderr naming the file (or the flag), no traceback, nothing written.
Good input: the JSON/YAML reports carry the documented keys and the exact
answers of the worked examples (the 2 x 1 rectangle of docs/mechanics.md).
"""

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from shared import RECT_YAML, ROOT, assert_one_line_error, bundled_path

RECT = bundled_path("rectangle")
STARTS = ["--starts", "1000"]

# A D-shaped part: flat side on y = 0, half disc of radius 10 above. Its centre
# of mass (0, 4.24) lies between the arc's centre and the arc, so at phi = 180
# it rests stably on the top of the arc (a curved contact, not an edge).
D_SHAPE = """\
outline:
  path:
    - line: [[-10, 0], [10, 0]]
    - arc: {center: [0, 0], radius: 10, start_deg: 0, end_deg: 180}
"""
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def listing(path):
    return sorted(p.name for p in Path(path).iterdir())


def good_part(tmp_path, name="rect.yaml"):
    p = tmp_path / name
    p.write_text(RECT.read_text(encoding="utf-8"), encoding="utf-8")
    return p


# ---------------------------------------------------------------------------
# Bad part files, every command
# ---------------------------------------------------------------------------

BAD_PARTS = {
    "syntax": ("outline:\n  polygon: [[0, 0], [2, 0]\n", "line 3, column 1"),
    "empty": ("", "empty file"),
    "not-a-mapping": ("- 1\n- 2\n", "expected a YAML mapping"),
    "unknown-key": (RECT_YAML + "frction: {mu: 0.3}\n", "did you mean 'friction'?"),
    "no-outline": ("name: x\n", "outline"),
    "two-points": ("outline:\n  polygon: [[0, 0], [2, 0]]\n", "at least 3 distinct points"),
    "string-number": ("outline:\n  polygon: [[0, 0], [two, 0], [2, 1]]\n", "outline.polygon[1][0]"),
    "nan": ("outline:\n  polygon: [[0, 0], [.nan, 0], [2, 1]]\n", "finite"),
    "bow-tie": ("outline:\n  polygon: [[0, 0], [3, 2], [3, 0], [0, 1]]\n", "self-intersecting"),
    "collinear": ("outline:\n  polygon: [[0, 0], [1, 1], [2, 2]]\n", "positive area"),
    "com-outside": (RECT_YAML + "com: [5, 5]\n", "com"),
    "svg-open": ("outline:\n  svg: 'M 0 0 L 10 0 L 10 10'\n", "outline.svg"),
    "svg-token": ("outline:\n  svg: 'M 0 0 L 10 0 X 10 10 Z'\n", "got 'X'"),
    "arc-radius": ("outline:\n  path:\n    - line: [[-10, 0], [10, 0]]\n"
                   "    - arc: {center: [0, 0], radius: -10, start_deg: 0, end_deg: 180}\n",
                   "outline.path[1].arc.radius"),
    "hole-outside": (RECT_YAML + "holes: [[[5, 5], [6, 5], [6, 6]]]\n", "holes[0]"),
    "mu-negative": (RECT_YAML + "friction: {mu: -1}\n", "friction.mu"),
    "mu-inverted": (RECT_YAML + "friction: {mu: [0.4, 0.2]}\n", "min <= max"),
    "units": (RECT_YAML + "units: furlong\n", "units"),
    "model": (RECT_YAML + "feeder: {model: convayor}\n", "did you mean 'conveyor'?"),
    "alternate": (RECT_YAML + 'feeder: {alternate: "yes"}\n', "feeder.alternate"),
    "max-length": (RECT_YAML + "feeder: {max_length: 0}\n", "feeder.max_length"),
}

COMMANDS = {
    "solve": ["solve", "{part}", *STARTS],
    "show": ["show", "{part}"],
    "critical": ["critical", "{part}", "--json"],
    "stable": ["stable", "{part}", "--delta", "90", "--json"],
}


def _argv(command, part):
    return [str(part) if a == "{part}" else a for a in COMMANDS[command]]


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("case", BAD_PARTS)
def test_bad_part_file(write_part, run_cli, tmp_path, command, case):
    text, fragment = BAD_PARTS[case]
    part = write_part(text, f"{case}.yaml")
    err = assert_one_line_error(*run_cli(_argv(command, part)), part, fragment)
    assert err.startswith(f"feederplan: error: {part}: ")
    assert listing(tmp_path) == [part.name]


@pytest.mark.parametrize("command", COMMANDS)
def test_missing_part_file(run_cli, tmp_path, command):
    part = tmp_path / "missing.yaml"
    err = assert_one_line_error(*run_cli(_argv(command, part)), part)
    assert err == f"feederplan: error: {part}: no such file\n"


@pytest.mark.parametrize("command", COMMANDS)
def test_part_file_is_a_directory(run_cli, tmp_path, command):
    assert_one_line_error(*run_cli(_argv(command, tmp_path)), tmp_path, "directory")


@pytest.mark.parametrize("command", ["solve", "show"])
def test_binary_part_file(run_cli, tmp_path, command):
    part = tmp_path / "binary.yaml"
    part.write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff\xfe\x00")
    assert_one_line_error(*run_cli(_argv(command, part)), part, "UTF-8")


def test_part_file_too_large(run_cli, tmp_path):
    part = tmp_path / "big.yaml"
    part.write_text(RECT_YAML + "# " + "x" * (1 << 20) + "\n", encoding="utf-8")
    assert_one_line_error(*run_cli(["solve", part, *STARTS]), part, "too large")


def test_bad_part_with_pictures_asked_for(write_part, run_cli, tmp_path):
    part = write_part("outline:\n  polygon: [[0, 0], [2, 0]]\n", "bad.yaml")
    for command in (["show", part, "-o", tmp_path / "s.png"],
                    ["psd", part, "-o", tmp_path / "p.png"],
                    ["epsd", part, "-o", tmp_path / "e.png"],
                    ["vote", part, "-o", tmp_path / "v.png"],
                    ["radius", part, "-o", tmp_path / "r.png"]):
        assert_one_line_error(*run_cli(command), part)
    assert listing(tmp_path) == ["bad.yaml"]


# ---------------------------------------------------------------------------
# Conveyor fences that jam the part: found only once the model is known
# ---------------------------------------------------------------------------

JAMS = RECT_YAML + "friction: {mu: 0.3}\nfeeder: {beta_deg: [10, 80]}\n"


def test_jamming_fence_angles_are_cut_with_a_note(write_part, run_cli):
    # the hardware allows [10, 80] deg; the part slides only below 73.3 deg at mu = 0.3
    part = write_part(JAMS)
    code, out, err = run_cli(["solve", part, "--model", "conveyor", *STARTS])
    assert code == 0, err
    notes = [ln for ln in out.splitlines() if ln.startswith("note: beta_deg")]
    assert notes == ["note: beta_deg cut to [10, 71.30]: steeper fences jam the part at mu = 0.3 "
                     "(it slides only below 73.3 deg)"]
    code, out, err = run_cli(["solve", part, "--model", "conveyor", "--json", *STARTS])
    assert all(s["beta_deg"] <= 71.3 for s in json.loads(out)["steps"])


def test_fence_angles_that_all_jam_are_refused(write_part, run_cli):
    part = write_part(RECT_YAML + "friction: {mu: 0.3}\nfeeder: {beta_deg: [75, 80]}\n")
    err = assert_one_line_error(*run_cli(["solve", part, "--model", "conveyor", *STARTS]),
                                part, "feeder.beta_deg", "90 - theta_max = 73.3 deg", "every allowed fence jams")
    assert err.startswith(f"feederplan: error: {part}: feeder.beta_deg: ")


def test_jamming_fence_angle_ignored_by_the_push_model(write_part, run_cli):
    part = write_part(JAMS)
    code, out, err = run_cli(["solve", part, "--json", *STARTS])
    assert code == 0, err
    assert json.loads(out)["model"] == "push"


def test_jamming_fence_angle_from_a_mu_override(write_part, run_cli):
    # beta up to 70 is fine at mu = 0.3 (73.3 deg) but not at mu = 0.5 (63.4 deg)
    part = write_part(RECT_YAML + "friction: {mu: 0.3}\nfeeder: {model: conveyor, beta_deg: [10, 70]}\n")
    code, out, err = run_cli(["solve", part, *STARTS])
    assert code == 0, err
    assert "note: beta_deg" not in out
    code, out, err = run_cli(["solve", part, "--mu", "0.5", *STARTS])
    assert code == 0, err
    assert "note: beta_deg cut to [10, 61.43]" in out and "below 63.4 deg" in out
    part = write_part(RECT_YAML + "friction: {mu: 0.3}\nfeeder: {model: conveyor, beta_deg: [65, 70]}\n")
    assert_one_line_error(*run_cli(["solve", part, "--mu", "0.5", *STARTS]),
                          part, "feeder.beta_deg", "63.4 deg", "mu up to 0.5")


# ---------------------------------------------------------------------------
# Bad flags
# ---------------------------------------------------------------------------

BAD_FLAGS = {
    "mu-negative": (["solve", RECT, "--mu", "-1", *STARTS], ["--mu", "expected friction >= 0"]),
    "mu-inverted": (["solve", RECT, "--mu", "0.5:0.2", *STARTS], ["--mu", "MIN <= MAX"]),
    "mu-text": (["solve", RECT, "--mu", "abc", *STARTS], ["--mu", "expected a number or a range MIN:MAX"]),
    "mu-nan": (["solve", RECT, "--mu", "nan", *STARTS], ["--mu", "finite"]),
    "mu-three": (["solve", RECT, "--mu", "0.1:0.2:0.3", *STARTS], ["--mu"]),
    "stable-mu-negative": (["stable", RECT, "--mu", "-1", "--delta", "90"], ["--mu", ">= 0"]),
    "stable-mu-range": (["stable", RECT, "--mu", "0.2:0.4", "--delta", "90"], ["--mu", "one friction value"]),
    "stable-delta-0": (["stable", RECT, "--delta", "0"], ["--delta", "strictly between 0 and 180"]),
    "stable-delta-200": (["stable", RECT, "--delta", "200"], ["--delta", "got 200"]),
    "stable-delta-180": (["stable", RECT, "--delta", "180"], ["--delta"]),
    "stable-delta-nan": (["stable", RECT, "--delta", "nan"], ["--delta"]),
    "solve-starts": (["solve", RECT, "--starts", "10"], ["--starts", "at least 1000"]),
    "solve-max-length": (["solve", RECT, "--max-length", "0", *STARTS], ["--max-length", "1 to 1000"]),
    "psd-resolution": (["psd", RECT, "--resolution", "0", "-o", "{tmp}/p.png"], ["--resolution"]),
    "psd-mu-range": (["psd", RECT, "--mu", "0.2:0.4", "-o", "{tmp}/p.png"], ["--mu", "one friction value"]),
    "epsd-mu-max": (["epsd", RECT, "--mu-max", "0", "-o", "{tmp}/e.png"], ["--mu-max", "> 0"]),
    "solve-output-suffix": (["solve", RECT, "-o", "{tmp}/plan.txt", *STARTS],
                            ["-o", "plan.txt", ".yaml, .yml, .json", "'.txt'"]),
    "solve-plot-suffix": (["solve", RECT, "--plot", "{tmp}/plan.gif", *STARTS], ["--plot", "'.gif'"]),
    "psd-output-suffix": (["psd", RECT, "-o", "{tmp}/out.jpg"],
                          ["-o", "out.jpg", ".png, .svg, .pdf", "'.jpg'"]),
    "show-output-suffix": (["show", RECT, "-o", "{tmp}/part"], ["-o", "no suffix"]),
    "layout-push-model": (["solve", RECT, "--layout", "{tmp}/l.png", *STARTS],
                          ["--layout", "--model conveyor"]),
}


@pytest.mark.parametrize("case", BAD_FLAGS)
def test_bad_flag(run_cli, tmp_path, case):
    argv, fragments = BAD_FLAGS[case]
    argv = [str(a).replace("{tmp}", str(tmp_path)) for a in argv]
    assert_one_line_error(*run_cli(argv), *fragments)
    assert listing(tmp_path) == []


@pytest.mark.parametrize("argv", [
    ["solve", RECT, "--model", "conveyr"],
    ["stable", RECT, "--delta", "abc"],
    ["stable", RECT],
    ["solve"],
    ["bogus", RECT],
], ids=["model-choice", "delta-not-float", "delta-missing", "part-missing", "unknown-command"])
def test_argparse_errors(run_cli, argv):
    # argparse's own errors: exit 2, one error line pointing to --help; no traceback
    code, out, err = run_cli(argv)
    assert code == 2
    assert out == ""
    assert "Traceback" not in err
    lines = err.rstrip("\n").splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("feederplan: error: ") and "--help" in lines[0]


# ---------------------------------------------------------------------------
# Nothing half-written
# ---------------------------------------------------------------------------


def test_bad_part_writes_nothing(write_part, run_cli, tmp_path):
    part = write_part("outline:\n  polygon: [[0, 0], [two, 0], [2, 1]]\n", "bad.yaml")
    argv = ["solve", part, "-o", tmp_path / "out.yaml", "--plot", tmp_path / "p.png", *STARTS]
    assert_one_line_error(*run_cli(argv), part)
    assert listing(tmp_path) == ["bad.yaml"]


def test_no_plan_writes_nothing(run_cli, tmp_path):
    # mu = 3: the part rolls along every admissible conveyor fence, so there is
    # no plan: exit 1 (not 2), one line, nothing written
    part = good_part(tmp_path)
    code, out, err = run_cli(["solve", part, "--model", "conveyor", "--mu", "3",
                              "-o", tmp_path / "out.yaml", *STARTS])
    assert code == 1
    assert err.startswith("feederplan: no plan: ") and err.count("\n") == 1
    assert "Traceback" not in out + err
    assert listing(tmp_path) == ["rect.yaml"]


@pytest.mark.parametrize("flag", ["-o", "--plot"])
def test_output_in_a_missing_directory(run_cli, tmp_path, flag):
    part = good_part(tmp_path)
    target = tmp_path / "no-such-dir" / ("plan.yaml" if flag == "-o" else "plan.png")
    argv = ["solve", part, flag, target, *STARTS]
    if flag == "--plot":  # a good -o next to it must not be written either
        argv += ["-o", tmp_path / "plan.yaml"]
    assert_one_line_error(*run_cli(argv), flag, target, "does not exist")
    assert listing(tmp_path) == ["rect.yaml"]


@pytest.mark.parametrize("command", ["show", "psd", "epsd", "vote", "radius"])
def test_picture_in_a_missing_directory(run_cli, tmp_path, command):
    target = tmp_path / "no-such-dir" / "x.png"
    assert_one_line_error(*run_cli([command, RECT, "-o", target]), target, "does not exist")
    assert listing(tmp_path) == []


def test_output_is_an_existing_directory(run_cli, tmp_path):
    part = good_part(tmp_path)
    (tmp_path / "plan.yaml").mkdir()
    assert_one_line_error(*run_cli(["solve", part, "-o", tmp_path / "plan.yaml", *STARTS]),
                          tmp_path / "plan.yaml")
    assert listing(tmp_path) == ["plan.yaml", "rect.yaml"]
    assert listing(tmp_path / "plan.yaml") == []


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0,
                    reason="root can write into read-only directories")
def test_output_in_a_read_only_directory(run_cli, tmp_path):
    part = good_part(tmp_path)
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        assert_one_line_error(*run_cli(["solve", part, "-o", locked / "plan.yaml", *STARTS]),
                              locked / "plan.yaml")
        assert listing(locked) == []
    finally:
        locked.chmod(0o700)


# ---------------------------------------------------------------------------
# critical
# ---------------------------------------------------------------------------


def test_critical_json_rectangle(run_cli):
    code, out, err = run_cli(["critical", RECT, "--json"])
    assert code == 0 and err == ""
    d = json.loads(out)
    assert d["part"] == "rectangle-2x1"
    assert d["critical_mu"] == pytest.approx([0.5, 2.0])
    assert d["critical_theta_deg"] == pytest.approx([math.degrees(math.atan(0.5)),
                                                     math.degrees(math.atan(2))])
    ivs = d["intervals"]
    assert len(ivs) == 3
    assert [iv["mu_lo"] for iv in ivs] == pytest.approx([0.0, 0.5, 2.0])
    assert ivs[-1]["mu_hi"] is None


def test_critical_table(run_cli):
    code, out, _ = run_cli(["critical", RECT])
    assert code == 0
    assert out.splitlines()[0] == "critical mu: 0.5, 2"


# ---------------------------------------------------------------------------
# stable
# ---------------------------------------------------------------------------


def _rotate(points, phi_deg):
    a = math.radians(phi_deg)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    return np.asarray(points, float) @ rot.T


def _check_resting_edge(edge, orientation_deg, hull):
    """The edge, turned by the orientation, lies flat on the fence (lowest
    points of the turned hull), left end first."""
    e = _rotate(edge, orientation_deg)
    low = _rotate(hull, orientation_deg)[:, 1].min()
    assert e[0, 1] == pytest.approx(e[1, 1], abs=1e-9)
    assert e[0, 1] == pytest.approx(low, abs=1e-9)
    assert e[0, 0] < e[1, 0]


def test_stable_json_rectangle_frictionless_normal_push(rect_vertices, run_cli):
    code, out, err = run_cli(["stable", RECT, "--mu", "0", "--delta", "90", "--json"])
    assert code == 0 and err == ""
    d = json.loads(out)
    assert d["rolls"] is False
    assert d["mu"] == 0.0 and d["delta_deg"] == 90.0
    stable = d["stable"]
    assert len(stable) == 4
    assert [s["orientation_deg"] for s in stable] == pytest.approx([0, 90, 180, 270])
    hull = rect_vertices
    # funnels: +- atan(2) about resting on a long side, +- atan(1/2) on a short one
    half = {0: math.degrees(math.atan(2)), 90: math.degrees(math.atan(0.5))}
    for s in stable:
        assert set(s) >= {"orientation_deg", "funnel_deg", "edge"}
        assert "contact" not in s
        phi = s["orientation_deg"]
        lo, hi = s["funnel_deg"]
        w = half[round(phi) % 180]
        assert (hi - lo) == pytest.approx(2 * w)
        assert ((lo + hi) / 2 - phi) % 360 == pytest.approx(0, abs=1e-9)
        assert len(s["edge"]) == 2 and all(len(p) == 2 for p in s["edge"])
        _check_resting_edge(s["edge"], phi, hull)
    assert stable[0]["edge"] == [[0.0, 0.0], [2.0, 0.0]]
    assert sum(s["funnel_deg"][1] - s["funnel_deg"][0] for s in stable) == pytest.approx(360)


def test_stable_json_rolls(run_cli):
    code, out, _ = run_cli(["stable", RECT, "--mu", "3", "--delta", "10", "--json"])
    assert code == 0
    d = json.loads(out)
    assert d["rolls"] is True
    assert d["stable"] == []


def test_stable_table(run_cli):
    code, out, _ = run_cli(["stable", RECT, "--mu", "0", "--delta", "90"])
    assert code == 0
    assert "edge (0, 0) - (2, 0)" in out
    code, out, _ = run_cli(["stable", RECT, "--mu", "3", "--delta", "10"])
    assert code == 0 and "rolls" in out


def test_stable_curved_contact(write_part, run_cli):
    part = write_part(D_SHAPE, "d.yaml")
    code, out, err = run_cli(["stable", part, "--mu", "0", "--delta", "90", "--json"])
    assert code == 0, err
    stable = json.loads(out)["stable"]
    assert [s["orientation_deg"] for s in stable] == pytest.approx([0, 180])
    flat, round_ = stable
    assert np.ravel(flat["edge"]).tolist() == pytest.approx([-10, 0, 10, 0])
    assert "contact" not in flat
    assert "edge" not in round_
    assert round_["contact"] == pytest.approx([0, 10], abs=1e-3)


@pytest.mark.parametrize("name", ["rounded-rectangle", "svg-cam"])
@pytest.mark.parametrize("delta", ["30", "90", "150"])
def test_stable_curved_bundled_parts_edge_or_contact(parts_dir, run_cli, name, delta):
    from feederplan.readwrite.config import load_part_file

    path = parts_dir / f"{name}.yaml"
    hull = load_part_file(path).part.hull
    code, out, err = run_cli(["stable", path, "--delta", delta, "--json"])
    assert code == 0, err
    d = json.loads(out)
    assert d["stable"]
    for s in d["stable"]:
        assert ("edge" in s) != ("contact" in s)
        if "edge" in s:
            _check_resting_edge(s["edge"], s["orientation_deg"], hull)


# ---------------------------------------------------------------------------
# solve
# ---------------------------------------------------------------------------


def _solve_json(run_cli, *extra):
    code, out, err = run_cli(["solve", RECT, "--json", *STARTS, *extra])
    assert code == 0, err
    return json.loads(out)


def test_solve_json_push(rect_vertices, run_cli):
    d = _solve_json(run_cli)
    for key in ("model", "length", "symmetry", "margin_deg", "verified", "final", "steps"):
        assert key in d
    assert d["model"] == "push"
    assert d["symmetry"] == 2
    assert d["length"] == len(d["steps"]) == 2  # docs/mechanics.md: two pushes at mu = 0.3
    assert d["verified"]["success_fraction"] == 1.0
    assert d["verified"]["starts"] == 1000
    assert d["margin_deg"] > 0
    final = d["final"]
    assert {"orientation_deg", "edge"} <= set(final)
    # the final edge rests on the fence, modulo the part's symmetry
    hull = rect_vertices
    period = 360 / d["symmetry"]
    turned = [final["orientation_deg"] + k * period for k in range(d["symmetry"])]
    lows = [_rotate(hull, phi)[:, 1].min() for phi in turned]
    assert any(np.allclose(_rotate(final["edge"], phi)[:, 1], low) for phi, low in zip(turned, lows))
    for s in d["steps"]:
        assert {"alpha_deg", "delta_deg"} <= set(s)
        assert 5 <= s["delta_deg"] <= 175


def test_solve_json_conveyor(run_cli):
    d = _solve_json(run_cli, "--model", "conveyor")
    assert d["model"] == "conveyor"
    assert d["verified"]["success_fraction"] == 1.0
    jam = 90 - math.degrees(math.atan(0.3))
    for s in d["steps"]:
        assert s["side"] in ("left", "right")
        assert 0 < s["beta_deg"] < jam
        assert "alpha_deg" not in s
    sides = [s["side"] for s in d["steps"]]
    assert all(a != b for a, b in zip(sides, sides[1:]))  # alternate: true by default
    assert d["belt_width"] > 0


def test_solve_table(run_cli):
    code, out, _ = run_cli(["solve", RECT, *STARTS])
    assert code == 0
    assert out.startswith("plan for rectangle-2x1: 2 pushes")
    assert "verified: 1000/1000 trials" in out


@pytest.mark.parametrize("suffix", [".yaml", ".yml", ".json"])
def test_solve_writes_the_plan(run_cli, tmp_path, suffix):
    target = tmp_path / f"plan{suffix}"
    code, out, err = run_cli(["solve", RECT, "--json", "-o", target, *STARTS])
    assert code == 0, err
    text = target.read_text(encoding="utf-8")
    written = json.loads(text) if suffix == ".json" else yaml.safe_load(text)
    assert written == json.loads(out)
    assert listing(tmp_path) == [target.name]  # no temporary file left behind


def test_solve_output_overwrites(run_cli, tmp_path):
    target = tmp_path / "plan.yaml"
    target.write_text("old\n")
    code, _, _ = run_cli(["solve", RECT, "-o", target, *STARTS])
    assert code == 0
    assert yaml.safe_load(target.read_text())["model"] == "push"


# ---------------------------------------------------------------------------
# show, --help, imports
# ---------------------------------------------------------------------------


def test_show(run_cli):
    code, out, err = run_cli(["show", RECT])
    assert code == 0 and err == ""
    assert out.startswith("part rectangle-2x1: area 2 cm^2")
    assert "centre of mass (1, 0.5) (area centroid)" in out
    assert "critical mu: 0.5, 2" in out


def test_help_in_a_subprocess():
    r = subprocess.run([sys.executable, "-m", "feederplan", "--help"], cwd=ROOT,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("usage: feederplan")
    for command in ("show", "psd", "epsd", "critical", "stable", "solve"):
        assert command in r.stdout


def test_main_module_exit_code_in_a_subprocess(tmp_path):
    r = subprocess.run([sys.executable, "-m", "feederplan", "solve", str(tmp_path / "none.yaml")],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert r.stdout == ""
    assert r.stderr == f"feederplan: error: {tmp_path / 'none.yaml'}: no such file\n"


def test_bad_geometry_in_a_subprocess(write_part):
    # a fresh interpreter: no module imported by other tests can hide a missing import
    part = write_part("outline:\n  polygon: [[0, 0], [3, 2], [3, 0], [0, 1]]\n", "bow.yaml")
    r = subprocess.run([sys.executable, "-m", "feederplan", "solve", str(part), *STARTS],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert "Traceback" not in r.stderr
    assert r.returncode == 2
    assert r.stderr.startswith(f"feederplan: error: {part}: ") and r.stderr.count("\n") == 1


def test_solve_does_not_import_scipy_or_matplotlib():
    # nor the CAD readers (ezdxf, svgelements) or the progress bar (tqdm): a YAML polygon needs none
    code = ("import sys; from feederplan.cli.main import main; "
            "main(['solve', 'configs/parts/rectangle.yaml', '--starts', '1000']); "
            "print(*(m in sys.modules for m in ('scipy', 'matplotlib', 'ezdxf', 'svgelements', 'tqdm')))")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[-1] == "False False False False False"


#: What ``solve`` on a polygon part file has no use for (start-up: each costs milliseconds).
UNUSED_BY_POLYGON_SOLVE = ("numpy.ma", "tempfile", "difflib", "feederplan.readwrite.svg_path",
                           "feederplan.readwrite.segments_yaml", "feederplan.geometry.sampling",
                           "feederplan.mechanics.psd", "feederplan.geometry.radius", "feederplan.studies",
                           "feederplan.drawing", "feederplan.readwrite.plan_file")


def test_solve_on_a_polygon_imports_only_what_it_uses():
    code = ("import sys; from feederplan.cli.main import main; "
            "main(['solve', 'configs/parts/rectangle.yaml', '--starts', '1000']); "
            f"print(*[m for m in {UNUSED_BY_POLYGON_SOLVE!r} if m in sys.modules])")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[-1] == "", f"imported: {r.stdout.splitlines()[-1]}"


# ---------------------------------------------------------------------------
# Pictures (need matplotlib and feederplan.drawing)
# ---------------------------------------------------------------------------


def _assert_png(path):
    data = Path(path).read_bytes()
    assert len(data) > 1000
    assert data.startswith(PNG_MAGIC)


@pytest.mark.parametrize("argv", [
    ["show", RECT],
    ["show", bundled_path("rounded-rectangle")],
    ["psd", RECT, "--resolution", "2"],
    ["epsd", RECT],
    ["epsd", RECT, "--slices"],
    ["vote", RECT],
    ["radius", RECT],
], ids=["show", "show-curved", "psd", "epsd", "epsd-slices", "vote", "radius"])
def test_picture_commands_write_png(run_cli, tmp_path, argv):
    pytest.importorskip("matplotlib")
    target = tmp_path / "picture.png"
    code, out, err = run_cli([*argv, "-o", target])
    assert code == 0, err
    _assert_png(target)
    assert listing(tmp_path) == ["picture.png"]


def test_solve_plot_writes_png(run_cli, tmp_path):
    pytest.importorskip("matplotlib")
    code, _, err = run_cli(["solve", RECT, *STARTS, "--plot", tmp_path / "plan.png",
                            "-o", tmp_path / "plan.yaml"])
    assert code == 0, err
    _assert_png(tmp_path / "plan.png")
    assert listing(tmp_path) == ["plan.png", "plan.yaml"]


def test_solve_layout_writes_png(run_cli, tmp_path):
    pytest.importorskip("matplotlib")
    code, _, err = run_cli(["solve", RECT, *STARTS, "--model", "conveyor",
                            "--layout", tmp_path / "layout.png"])
    assert code == 0, err
    _assert_png(tmp_path / "layout.png")


def test_min_margin_flag(parts_dir, run_cli):
    exact = ["--tolerance", "0", "--com-tolerance", "0"]       # the drawing's 3-push plan, 0.59 deg margin
    code, out, err = run_cli(["solve", parts_dir / "thin-l.yaml", "--starts", "1000", *exact])
    assert code == 0 and "warning: a margin below 1 deg" in out
    code, out, err = run_cli(["solve", parts_dir / "thin-l.yaml", "--starts", "1000", "--min-margin", "3",
                              "--json"])
    assert code == 0 and json.loads(out)["margin_deg"] >= 3
    assert_one_line_error(*run_cli(["solve", str(RECT), "--min-margin", "-2"]), "--min-margin")


# ---------------------------------------------------------------------------
# Planners, proofs, length limits
# ---------------------------------------------------------------------------

LBRACKET = str(bundled_path("l-bracket"))


def test_solve_json_says_the_plan_is_proved(run_cli):
    code, out, err = run_cli(["solve", LBRACKET, "--json", *STARTS])
    assert code == 0, err
    d = json.loads(out)
    assert d["planner"] == "arcs"
    assert d["verified"]["method"] == "proof" and d["verified"]["proved"] is True
    assert d["verified"]["proof"].startswith("proved: every orientation ends at")


@pytest.mark.parametrize("model", ["push", "conveyor"])
def test_bitmap_planner_on_the_cli_agrees_with_the_arc_planner(run_cli, model):
    code, out, err = run_cli(["solve", LBRACKET, "--model", model, "--json", *STARTS])
    exact = json.loads(out)
    code, out, err = run_cli(["solve", LBRACKET, "--model", model, "--planner", "bitmap", "--resolution", "0.25",
                              "--json", *STARTS])
    assert code == 0, err
    grid = json.loads(out)
    assert grid["planner"] == "bitmap" and grid["length"] == exact["length"]
    assert grid["verified"]["proved"] is True
    code, out, err = run_cli(["solve", LBRACKET, "--model", model, "--planner", "bitmap", *STARTS])
    assert "planner: bitmap" in out


@pytest.mark.parametrize("argv, words", [
    (["--resolution", "0.5"], ["--resolution", "add --planner bitmap"]),
    (["--planner", "bitmap", "--resolution", "0"], ["--resolution", "from 0.01 to 5", "got 0"]),
    (["--planner", "bitmap", "--resolution", "nan"], ["--resolution", "from 0.01 to 5"]),
    (["--planner", "grid"], ["--planner", "invalid choice"]),
])
def test_bad_planner_flags(run_cli, argv, words):
    assert_one_line_error(*run_cli(["solve", LBRACKET, *argv, *STARTS]), *words)


def test_max_length_that_cuts_says_the_shortest(run_cli):
    code, out, err = run_cli(["solve", LBRACKET, "--max-length", "2", *STARTS])
    assert code == 1 and out == ""
    assert err.strip() == "feederplan: no plan: no plan of at most 2 steps (the shortest has 3)"


def test_long_plan_warns_and_points_at_a_friction(random_polygon, write_part, run_cli):
    pts = np.round(random_polygon(200, 1, "star"), 9).tolist()
    part = write_part(f"outline: {{polygon: {pts}}}\nfriction: {{mu: 0.0}}\n")
    code, out, err = run_cli(["solve", part, *STARTS, "--tolerance", "0", "--com-tolerance", "0"])
    assert code == 0, err
    assert re.search(r"warning: \d+ pushes is a long plan", out)
    hint = [ln for ln in out.splitlines() if ln.startswith("hint:")]
    assert len(hint) == 1 and "gives a 1-push plan" in hint[0]


# ---------------------------------------------------------------------------
# No internal error on any bundled part, any model, with the centre of mass moved
# ---------------------------------------------------------------------------

BUNDLED = sorted(p.name for p in (ROOT / "configs" / "parts").iterdir() if p.suffix in (".yaml", ".dxf", ".svg"))


def _moved_com_part(tmp_path, name, k):
    """A part file of the bundled part ``name`` with its centre of mass 0.9 of the way to hull vertex k/3 round."""
    from feederplan.readwrite.config import load_part_file

    path = ROOT / "configs" / "parts" / name
    part = load_part_file(path).part
    hull = part.hull
    q = part.com + 0.9 * (hull[(k * len(hull)) // 3] - part.com)
    com = f"com: [{float(q[0])!r}, {float(q[1])!r}]\n"
    if path.suffix == ".yaml":
        text = "".join(line for line in path.read_text().splitlines(keepends=True) if not line.startswith("com:"))
        text = text.rstrip("\n") + "\n" + com
    else:
        key = "dxf" if path.suffix == ".dxf" else "svg_file"
        text = f"name: {path.stem}\noutline: {{{key}: {path}}}\nfriction: {{mu: 0.3}}\n" + com
    out = tmp_path / f"{path.stem}-{k}.yaml"
    out.write_text(text)
    return out


@pytest.mark.parametrize("model", ["push", "conveyor", "squeeze", "push-grasp"])
@pytest.mark.parametrize("name", BUNDLED)
def test_no_internal_error_with_the_centre_of_mass_moved(run_cli, tmp_path, name, model):
    """A curved part's conveyor design once 'did not end in one orientation' (exit 3): the step
    maps of a tolerance class merged outcomes in chains wider than what the class cannot tell
    apart, so the search saw one orientation where the design left several."""
    for k in (1, 2):
        part = _moved_com_part(tmp_path, name, k)
        code, out, err = run_cli(["solve", part, "--model", model, *STARTS])
        assert code in (0, 1), err
        assert "internal error" not in err and "Traceback" not in err


def test_step_map_clusters_are_never_wider_than_the_merge():
    """The outcomes of a tolerance class's step map are merged onto representatives within the merge
    distance, and the map's values are exactly the outcomes it gives."""
    from feederplan.planning.arcs import _clusters

    m, r = _clusters(np.radians([13.352, 13.636, 14.469, 15.022, 15.043, 270.0]), 2 * np.pi, np.radians(1.375))
    assert np.degrees(r).round(3).tolist() == [13.352, 13.352, 13.352, 15.022, 15.022, 270.0]


@pytest.mark.parametrize("mu, near", [
    ("1e300", "2.33333"),          # once 0.142857: every |crit - 1e300| rounds to 1e300
    ("100", "2.33333"),
    ("0.3", "0.2"),                # atan: 16.7 deg, 11.3 (0.2) and 23.2 (0.428571)
    ("0.25:0.45", "0.428571"),     # a critical value inside the range
])
def test_nearest_critical_friction_is_compared_as_friction_angles(run_cli, mu, near):
    code, out, err = run_cli(["solve", bundled_path("l-bracket"), "--mu", mu, *STARTS])
    assert code == 0, err
    assert f"nearest critical friction: mu = {near} (the push-stability diagram changes there)" in out
