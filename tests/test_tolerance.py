"""Tolerance classes: plans that hold for every part within a tolerance of the drawing.

Worked cases from the issue (a plate with a corner off by 5e-6 of its size, a hexagonal nut with
rounded coordinates, a washer), rounding and perturbation of every bundled part, plans never shorter
for a larger tolerance, the exact mode, bad input, and the independent check: random parts of the
class re-simulated by the brute force (tests/bruteforce.py and the squeeze's), which shares no code
with the planner.
"""

import json
import math
import os

import numpy as np
import pytest
from shared import BUNDLED_YAML, ROOT

import feederplan as fp
from feederplan.geometry.tolerance import DEFAULT_RELATIVE_TOLERANCE, Tolerance, default_tolerance, tolerant_part
from feederplan.planning.model import model_names
from feederplan.testing.brute import BruteSqueeze, rest_orientation, simulate_plan

TWO_PI = 2 * np.pi
POLYGONS = [p for p in BUNDLED_YAML if not fp.load_part_file(p).part.curved]
#: The independent check's size: random parts of the class and starts on each (the issue's 50 x 2000
#: with FEEDERPLAN_TOLERANCE_FULL=1; CI's everyday run is smaller).
FULL = os.environ.get("FEEDERPLAN_TOLERANCE_FULL") == "1"
N_PARTS, N_STARTS = (50, 2000) if FULL else (8, 400)
#: The brute force's rotation step, and how far a real part may end from the plan's orientation.
BRUTE_STEP = np.radians(0.1)
END_TOL = np.radians(3.0)


def _circ(a, b, period):
    d = np.mod(np.asarray(a) - np.asarray(b), period)
    return np.minimum(d, period - d)


def _solve(part, model="push", mu=0.3, tol="default", **kw):
    tolerance = default_tolerance(part) if tol == "default" else tol
    return fp.solve(part, fp.Friction(mu), fp.FeederSpec(model), tolerance=tolerance, n_starts=1000, **kw)


# --------------------------------------------------------------------------------------------
# worked cases


def test_a_plate_with_a_corner_off_is_a_plate():
    plate = fp.make_part([[0, 0], [20, 0], [20, 10], [0, 10.0001]], name="plate")
    exact = _solve(plate, tol=Tolerance())
    assert plate.symmetry == 1 and exact.length == 4 and np.degrees(exact.margin) < 0.01
    plan = _solve(plate)
    assert plan.length == 2 and plan.part.symmetry == 2 and plan.verification.proved
    assert np.degrees(plan.margin) == pytest.approx(18.43, abs=1.0)
    assert "for every part within 0.02 mm of the drawing" in plan.verification.proof.detail
    assert plan.to_dict()["tolerance"]["outline"] == pytest.approx(0.02)


@pytest.mark.parametrize("decimals", [2, 3, 4])
def test_a_rounded_hexagonal_nut_is_six_fold(decimals):
    pts = [[round(8 * math.cos(a), decimals), round(8 * math.sin(a), decimals)] for a in np.arange(6) * np.pi / 3]
    nut = fp.make_part(pts, name="nut")
    assert nut.symmetry < 6
    plan = _solve(nut)
    assert plan.part.symmetry == 6 and plan.length == 1 and plan.verification.proved
    crit = plan.to_dict()["critical_mu"]
    from feederplan.readwrite.report import critical_within, plan_table
    assert len(critical_within(crit, plan.tolerance)) == 1           # 0.577345 and 0.577353 are one
    assert "6-fold within the tolerance" in plan_table(plan)


def test_a_washer_has_nothing_to_orient(run_cli, write_part):
    path = write_part("name: washer\noutline:\n  path: [{arc: {center: [0, 0], radius: 5, start_deg: 0, "
                      "end_deg: 360}}]\nholes: [[[1, 0], [0, 1], [-1, 0], [0, -1]]]\nfriction: {mu: 0.3}\n")
    code, out, err = run_cli(["solve", path])
    assert code == 0 and "nothing to orient" in out.splitlines()[0]
    code, out, _ = run_cli(["solve", path, "--json"])
    d = json.loads(out)
    assert code == 0 and d["length"] == 0 and d["nothing_to_orient"] is True and d["steps"] == []


def test_the_drawing_taken_as_exact_gives_the_exact_answers(run_cli):
    for path in POLYGONS:
        pf = fp.load_part_file(path)
        a = fp.solve(pf.part, pf.friction, n_starts=1000)
        b = fp.solve(pf.part, pf.friction, n_starts=1000, tolerance=Tolerance(0.0, 0.0))
        assert b.length == a.length and b.margin == a.margin and b.tolerance is None
        assert [s.to_dict() for s in a.steps] == [s.to_dict() for s in b.steps]
    code, out, _ = run_cli(["solve", POLYGONS[0], "--tolerance", "0", "--com-tolerance", "0", "--json",
                            "--starts", "1000"])
    assert code == 0 and json.loads(out)["tolerance"] == {"outline": 0.0, "com": 0.0}


def test_show_and_solve_state_the_tolerance(run_cli):
    path = [p for p in POLYGONS if p.name == "l-bracket.yaml"][0]
    code, out, _ = run_cli(["show", path])
    assert code == 0 and "tolerance: every part within 0.03 mm of the drawing" in out
    code, out, _ = run_cli(["solve", path, "--tolerance", "0.05", "--com-tolerance", "0.1", "--starts", "1000"])
    assert code == 0 and "within 0.05 mm of the drawing and every centre of mass within 0.1 mm" in out
    code, out, _ = run_cli(["solve", path, "--json", "--starts", "1000"])
    assert json.loads(out)["tolerance"]["outline"] == pytest.approx(0.03)


@pytest.mark.parametrize("argv, msg", [
    (["--tolerance", "-1"], "--tolerance: expected a length >= 0 (the part's units), got -1.0"),
    (["--com-tolerance", "nan"], "--com-tolerance: expected a length >= 0 (the part's units), got nan"),
    (["--planner", "bitmap", "--tolerance", "0.1"], "--planner bitmap: the bitmap planner plans the drawing"),
])
def test_bad_tolerances_on_the_command_line(run_cli, argv, msg):
    code, out, err = run_cli(["solve", POLYGONS[0], *argv])
    assert code == 2 and msg in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("text, msg", [
    ("tolerance: -0.1\n", "part.yaml: tolerance: expected a length >= 0 (the part's units), got -0.1"),
    ("com_tolerance: [1]\n", "part.yaml: com_tolerance: expected a length >= 0 (the part's units), got [1]"),
])
def test_bad_tolerances_in_a_part_file(run_cli, write_part, text, msg):
    path = write_part("outline:\n  polygon: [[0, 0], [2, 0], [2, 1], [0, 1]]\n" + text)
    code, out, err = run_cli(["solve", path])
    assert code == 2 and msg in err and out == ""


def test_a_part_file_gives_its_tolerance(write_part):
    path = write_part("outline:\n  polygon: [[0, 0], [20, 0], [20, 10], [0, 10]]\ntolerance: 0.05\n"
                      "com_tolerance: 0.2\n")
    pf = fp.load_part_file(path)
    assert pf.tolerance_class() == Tolerance(0.05, 0.2)
    assert pf.tolerance_class(outline=0.0) == Tolerance(0.0, 0.0)      # --tolerance 0 alone: the drawing as exact
    assert pf.tolerance_class(outline=0.0, com=0.2) == Tolerance(0.0, 0.2)
    pf = fp.load_part_file(write_part("outline:\n  polygon: [[0, 0], [20, 0], [20, 10], [0, 10]]\n"))
    assert pf.tolerance_class() == Tolerance(0.02, 0.02) == default_tolerance(pf.part)


# --------------------------------------------------------------------------------------------
# rounding and noise never change an answer


def _noisy(part, rng, amount):
    """The part with every outline vertex moved by up to ``amount`` (a disc)."""
    r = amount * np.sqrt(rng.uniform(size=len(part.outline)))
    a = rng.uniform(0, TWO_PI, len(part.outline))
    return fp.make_part(part.outline + np.column_stack([r * np.cos(a), r * np.sin(a)]),
                        holes=part.holes, name=part.name, com=part.com if part.com_given else None)


@pytest.mark.parametrize("path", POLYGONS, ids=lambda p: p.stem)
@pytest.mark.parametrize("model", model_names())
def test_rounded_and_perturbed_copies_plan_alike(path, model):
    """Pushes and fences: the same symmetry, length and margin (within a degree). The jaws: a proved
    plan for every copy, at most one step apart: a squeeze's exact tie (a stationary opening at a
    flush edge) and the near-tie of a rounded copy are not yet planned alike (docs/tolerance.md)."""
    jaws = False
    pf = fp.load_part_file(path)
    part = pf.part
    tol = default_tolerance(part)
    try:
        want = fp.solve(part, pf.friction, fp.FeederSpec(model), tolerance=tol, n_starts=1000)
    except fp.NoPlanError:
        want = None
    rng = np.random.default_rng(11)
    copies = [_noisy(part, rng, 1e-4 * part.size) for _ in range(2)]
    copies += [fp.make_part(np.round(part.outline, d), holes=[np.round(h, d) for h in part.holes], name=part.name,
                            com=np.round(part.com, d) if part.com_given else None) for d in (3, 4)]
    for c in copies:
        try:
            got = fp.solve(c, pf.friction, fp.FeederSpec(model), tolerance=tol, n_starts=1000)
        except fp.NoPlanError:
            assert want is None
            continue
        assert want is not None
        assert got.part.symmetry == want.part.symmetry and got.verification.proved
        if jaws:
            assert abs(got.length - want.length) <= 1
            continue
        assert got.length == want.length
        if np.isfinite(want.margin):
            assert abs(np.degrees(got.margin - want.margin)) < 1.0


@pytest.mark.parametrize("path", POLYGONS, ids=lambda p: p.stem)
@pytest.mark.parametrize("model", model_names())
def test_plans_for_a_larger_tolerance_are_never_shorter(path, model):
    pf = fp.load_part_file(path)
    last, symmetry = 0, None
    for f in (0.0, 1e-4, 1e-3, 3e-3, 1e-2):
        t = Tolerance(f * pf.part.size, f * pf.part.size)
        tp = tolerant_part(pf.part, t)
        if symmetry is not None and tp.part.symmetry != symmetry:
            break           # another symmetry within the tolerance: orienting modulo it is another task
        symmetry = tp.part.symmetry
        try:
            n = fp.solve(pf.part, pf.friction, fp.FeederSpec(model), tolerance=t, n_starts=1000).length
        except fp.NoPlanError:
            n = math.inf
        assert n >= last
        last = n


def test_no_plan_for_the_class_names_the_largest_tolerance_with_one(run_cli):
    path = [p for p in POLYGONS if p.name == "l-bracket.yaml"][0]
    code, out, err = run_cli(["solve", path, "--tolerance", "1.5", "--com-tolerance", "1.5"])
    assert code == 1 and "for every part within 1.5 mm of the drawing" in err
    assert "the largest tolerance with a plan is about --tolerance" in err
    best = float(err.split("--tolerance ")[1].split()[0])
    assert 0.03 < best < 1.5
    code, out, err = run_cli(["solve", path, "--tolerance", f"{0.9 * best:g}", "--com-tolerance", f"{0.9 * best:g}"])
    assert code == 0, err


# --------------------------------------------------------------------------------------------
# the independent check: random parts of the class, by brute force


def _random_member(drawn, tol, rng):
    """A random part of the class: each outline vertex in its disc, the centre of mass in its own."""
    def disc(n, radius):
        r = radius * np.sqrt(rng.uniform(size=n))
        a = rng.uniform(0, TWO_PI, n)
        return np.column_stack([r * np.cos(a), r * np.sin(a)])
    outline = drawn.outline + disc(len(drawn.outline), tol.outline)
    com = drawn.com + disc(1, tol.com)[0]
    return fp.make_part(outline, holes=drawn.holes, com=com)


def _brute_final(member, plan, mu, starts):
    steps = [s.to_dict() for s in plan.steps]
    if plan.model in ("push", "conveyor"):
        phi, ok = simulate_plan(member.hull, member.com, plan.model, steps, mu, starts, step=BRUTE_STEP)
        return np.where(ok, phi, np.nan)
    squeeze = BruteSqueeze(member.outline, step=BRUTE_STEP / 4)
    x = np.asarray(starts, dtype=float)
    for k, s in enumerate(steps):
        x = np.mod(x + (math.radians(s["alpha_deg"]) if k else 0.0), TWO_PI)
        if s["action"] == "push-grasp":
            tau = np.clip(math.radians(s["delta_deg"]), 0.5 * np.pi - math.atan(mu), 0.5 * np.pi + math.atan(mu))
            x, rolled = rest_orientation(member.hull, member.com, x, tau, step=BRUTE_STEP)
            x = np.where(rolled, np.nan, x)
        x = squeeze(x)
    return x


@pytest.mark.parametrize("path", POLYGONS, ids=lambda p: p.stem)
@pytest.mark.parametrize("model", model_names())
@pytest.mark.parametrize("relative", [DEFAULT_RELATIVE_TOLERANCE, 3 * DEFAULT_RELATIVE_TOLERANCE])
def test_every_part_of_the_class_ends_where_the_plan_says(path, model, relative):
    pf = fp.load_part_file(path)
    t = relative * pf.part.size
    tol = Tolerance(t, t)
    try:
        plan = fp.solve(pf.part, pf.friction, fp.FeederSpec(model), tolerance=tol, n_starts=1000)
    except fp.NoPlanError:
        pytest.skip("no plan for this class")
    if plan.length == 0:
        return
    rng = np.random.default_rng(int(relative * 1e6) + len(path.name))
    for _ in range(N_PARTS):
        member = _random_member(pf.part, tol, rng)
        starts = rng.uniform(0, TWO_PI, N_STARTS)
        for mu in sorted({pf.friction.mu_lo, pf.friction.mu_hi}):
            final = _brute_final(member, plan, mu, starts)
            assert np.all(np.isfinite(final))
            assert np.all(_circ(final, plan.final, plan.period) <= END_TOL)


def test_the_loop_joining_gap_is_join_gap(run_cli, tmp_path):
    import shutil

    from shared import PARTS

    shutil.copy(PARTS / "bracket.dxf", tmp_path / "b.dxf")
    (tmp_path / "new.yaml").write_text("outline: {dxf: b.dxf, join_gap: 0.001}\n", encoding="utf-8")
    (tmp_path / "old.yaml").write_text("outline: {dxf: b.dxf, tolerance: 0.001}\n", encoding="utf-8")
    (tmp_path / "both.yaml").write_text("outline: {dxf: b.dxf, tolerance: 0.001, join_gap: 0.001}\n", encoding="utf-8")
    code, out, err = run_cli(["show", tmp_path / "new.yaml"])
    assert code == 0 and "join_gap" not in err
    code, out, err = run_cli(["show", tmp_path / "old.yaml"])
    assert code == 0 and "outline.tolerance is the gap at which the drawing's entities join into loops" in err
    code, out, err = run_cli(["show", tmp_path / "both.yaml"])
    assert code == 2 and "expected join_gap alone (tolerance is its old name), got both" in err


def test_stable_marks_what_only_some_parts_of_the_class_do(run_cli):
    from shared import PARTS

    code, out, _ = run_cli(["stable", PARTS / "rectangle.yaml", "--mu", "0.499", "--delta", "45"])
    assert code == 0 and out.count("(only some parts of the tolerance class rest here)") == 2
    assert "5.551e-17" not in out and "e-1" not in out
    code, out, _ = run_cli(["stable", PARTS / "rectangle.yaml", "--mu", "0.499", "--delta", "45", "--json"])
    d = json.loads(out)
    assert [s["for_every_part"] for s in d["stable"]] == [True, False, True, False]
    code, out, _ = run_cli(["stable", PARTS / "rectangle.yaml", "--mu", "0.499", "--delta", "45",
                            "--tolerance", "0", "--com-tolerance", "0"])
    assert code == 0 and "only some parts" not in out


def test_sweep_plans_each_part_file_for_its_class(run_cli, write_part):
    path = write_part("name: plate\noutline:\n  polygon: [[0, 0], [20, 0], [20, 10], [0, 10.0001]]\nfriction: {mu: 0.3}\n")
    code, out, err = run_cli(["sweep", path, "--mu", "0.3:0.3:0.1", "--model", "push", "--json", "--starts", "1000"])
    assert code == 0, err
    assert json.loads(out)["rows"][0]["push_length"] == 2          # a plate within the tolerance
    code, out, err = run_cli(["sweep", path, "--mu", "0.3:0.3:0.1", "--model", "push", "--json", "--starts", "1000",
                              "--tolerance", "0", "--com-tolerance", "0"])
    assert code == 0 and json.loads(out)["rows"][0]["push_length"] == 4


# --------------------------------------------------------------------------------------------
# --tolerance 0 alone takes the drawing as exact; a tolerance that swallows the part is refused

HEXAGON_FILE = str(ROOT / "configs" / "parts" / "hexagon.yaml")
LBRACKET_FILE = str(ROOT / "configs" / "parts" / "l-bracket.yaml")


def test_tolerance_0_alone_takes_the_drawing_as_exact(run_cli):
    """The hex nut once got 'no plan exists' (the default CoM tolerance kept, its critical friction split)."""
    code, out, err = run_cli(["solve", HEXAGON_FILE, "--tolerance", "0", "--json", "--starts", "1000"])
    assert code == 0, err
    d = json.loads(out)
    assert d["tolerance"] == {"outline": 0.0, "com": 0.0} and d["length"] == 1
    code, out, _ = run_cli(["show", HEXAGON_FILE, "--tolerance", "0"])
    assert code == 0 and "tolerance: none (the drawing is taken as exact)" in out
    code, out, _ = run_cli(["stable", HEXAGON_FILE, "--delta", "90", "--tolerance", "0", "--json"])
    assert code == 0 and "for_some_parts_deg" not in json.loads(out)
    code, out, _ = run_cli(["com-map", HEXAGON_FILE, "--tolerance", "0", "--grid", "3", "--model", "push"])
    assert code == 0 and out.splitlines()[0].endswith("the drawing as exact")


def test_tolerance_0_alone_on_sweep_and_simulate(write_part):
    import argparse

    from feederplan.cli import sweep as cli_sweep
    from feederplan.cli.common import tolerance_for

    path = write_part("outline:\n  polygon: [[0, 0], [20, 0], [20, 10], [0, 10]]\ncom_tolerance: 0.2\n")
    pf = fp.load_part_file(path)
    # simulate, solve, show, stable and com-map share this
    assert tolerance_for(argparse.Namespace(tolerance=0.0, com_tolerance=None), pf) == Tolerance(0.0, 0.0)
    assert tolerance_for(argparse.Namespace(tolerance=0.0, com_tolerance=0.1), pf) == Tolerance(0.0, 0.1)
    p = argparse.ArgumentParser()
    cli_sweep.add_arguments(p)
    args = p.parse_args([str(path), "--tolerance", "0", "--mu", "0.3", "--model", "push", "--starts", "1000",
                         "--json"])
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert cli_sweep.run(args) == 0
    rec = json.loads(buf.getvalue())["recommendation"]["part"]["push"]
    assert rec["plan"]["tolerance"] == {"outline": 0.0, "com": 0.0}


@pytest.mark.parametrize("command", ["solve", "show", "stable", "com-map", "simulate"])
def test_help_says_what_tolerance_0_does(run_cli, monkeypatch, command):
    monkeypatch.setenv("COLUMNS", "1000")      # argparse wraps at hyphens otherwise
    code, out, _ = run_cli([command, "--help"])
    assert code == 0
    text = " ".join(out.split())
    assert "0 without --com-tolerance takes the drawing as exact (both tolerances 0)" in text
    assert "default 1e-3 of the part's size, 0 with --tolerance 0" in text


@pytest.mark.parametrize("argv, msg", [
    (["--tolerance", "100"], "--tolerance: expected a tolerance that, with the centre of mass's (0.03), stays below "
                             "7.5 mm, the distance from the centre of mass to the nearest edge of the hull"),
    (["--com-tolerance", "7.5"], "--com-tolerance: expected a tolerance that, with the outline's (0.03), stays "
                                 "below 7.5 mm"),
    (["--tolerance", "4", "--com-tolerance", "4"], "--tolerance: expected a tolerance that, with the centre of "
                                                   "mass's (4), stays below 7.5 mm"),
])
@pytest.mark.parametrize("command", ["solve", "show", "stable", "com-map"])
def test_a_tolerance_that_swallows_the_part_is_refused(run_cli, tmp_path, argv, msg, command):
    extra = {"solve": ["-o", tmp_path / "plan.yaml", "--starts", "1000"], "stable": ["--delta", "90"]}
    code, out, err = run_cli([command, LBRACKET_FILE, *argv, *extra.get(command, [])])
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith(f"feederplan: error: {msg}")
    assert not (tmp_path / "plan.yaml").exists()


def test_a_tolerance_that_swallows_the_part_in_a_part_file(run_cli, write_part):
    path = write_part("outline:\n  polygon: [[0, 0], [20, 0], [20, 10], [0, 10]]\ntolerance: 6\nfriction: {mu: 0.3}\n")
    code, out, err = run_cli(["solve", path, "--starts", "1000"])
    assert code == 2 and out == "" and err.count("\n") == 1
    assert err.startswith(f"feederplan: error: {path}: tolerance: expected a tolerance that, with the centre of "
                          "mass's (0.02), stays below 5 mm")
    with pytest.raises(fp.ConfigError, match=r"com_tolerance: expected a tolerance that, with the outline's \(0.02\)"):
        fp.load_part_file(write_part("outline:\n  polygon: [[0, 0], [20, 0], [20, 10], [0, 10]]\n"
                                     "com_tolerance: 5\n", "b.yaml")).tolerance_class()


def test_a_large_tolerance_is_one_consistent_answer(run_cli, write_part):
    """A tolerance within the limit but too large for a proof says only that, in one line (no 'nothing to
    orient' beside 'orients the part modulo': a polygon always has edges to rest on); a disc drawn with
    an arc at a tolerance that covers its wobble has nothing to orient, and says only that."""
    code, out, err = run_cli(["solve", HEXAGON_FILE, "--tolerance", "3", "--com-tolerance", "1", "--starts", "1000"])
    assert code == 1 and out == "" and err.count("\n") == 1
    assert "no plan can be proved for every part within 3 mm" in err and "nothing to orient" not in err
    disc = write_part("outline:\n  path: [{arc: {center: [0, 0], radius: 5, start_deg: 0, end_deg: 360}}]\n"
                      "com: [0.01, 0]\ntolerance: 0.02\nfriction: {mu: 0.3}\n")
    code, out, err = run_cli(["solve", disc, "--starts", "1000"])
    assert code == 0, err
    assert "nothing to orient" in out and "orients the part modulo" not in out and "merged:" not in out
