"""The ``feederplan simulate`` command: wiring, plan files, bad input, no MuJoCo."""

import json
import sys

import pytest
import yaml
from shared import bundled_path

RECT = str(bundled_path("rectangle"))
TRI = str(bundled_path("right-triangle"))


def one_line_error(code, out, err, *fragments):
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("feederplan: error: ")
    for f in fragments:
        assert f in lines[0]


def test_without_mujoco_says_how_to_install(run_cli, monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)
    one_line_error(*run_cli(["simulate", RECT, "--starts", "1"]), "pip install 'feederplan[sim]'")


def test_missing_plan_file(run_cli, tmp_path):
    pytest.importorskip("mujoco")
    one_line_error(*run_cli(["simulate", RECT, "--plan", str(tmp_path / "nope.yaml")]),
                   "nope.yaml", "no such plan file")


@pytest.mark.parametrize("text, fragments", [
    ("[1, 2]", ("expected a plan mapping",)),
    ("model: push\nmu: 0.3\nfinal: {orientation_deg: 0}\n", ("steps",)),
    ("model: pusher\nmu: 0.3\nsteps: [{alpha_deg: 0, delta_deg: 90}]\nfinal: {orientation_deg: 0}\n",
     ("model", "expected one of 'push', 'conveyor', 'squeeze', 'push-grasp'", "got 'pusher'")),
    ("model: push\nmu: 0.3\nsteps: [{alpha_deg: 0, delta_deg: 190}]\nfinal: {orientation_deg: 0}\n",
     ("steps[0].delta_deg", "between 0 and 180")),
    ("model: conveyor\nmu: 0.3\nsteps: [{side: up, beta_deg: 30}]\nfinal: {orientation_deg: 0}\n",
     ("steps[0].side",)),
    ("model: push\nmu: 0.3\nsteps: [{alpha_deg: x, delta_deg: 90}]\nfinal: {orientation_deg: 0}\n",
     ("steps[0].alpha_deg", "finite number")),
    ("model: [unclosed\n", ("expected a plan file",)),
])
def test_bad_plan_files(run_cli, tmp_path, text, fragments):
    pytest.importorskip("mujoco")
    path = tmp_path / "plan.yaml"
    path.write_text(text)
    one_line_error(*run_cli(["simulate", RECT, "--plan", str(path), "--starts", "1"]),
                   str(path), *fragments)


def test_bad_flags(run_cli, tmp_path):
    one_line_error(*run_cli(["simulate", RECT, "--starts", "0"]), "--starts")
    one_line_error(*run_cli(["simulate", RECT, "--jobs", "0"]), "--jobs")
    one_line_error(*run_cli(["simulate", RECT, "--movie", str(tmp_path / "m.png")]), "--movie")
    assert list(tmp_path.iterdir()) == []


def test_plan_file_round_trip_and_a_broken_plan(run_cli, tmp_path):
    pytest.importorskip("mujoco")
    good = tmp_path / "tri.yaml"
    assert run_cli(["solve", TRI, "--model", "conveyor", "--starts", "1000", "-o", str(good)])[0] == 0
    code, out, _ = run_cli(["simulate", TRI, "--plan", str(good), "--starts", "3", "--json"])
    assert code == 0
    d = json.loads(out)
    assert d["starts"] == 3 and len(d["runs"]) == 3 and d["success_fraction"] == 1.0
    assert d["plan"]["verified"]["success_fraction"] == 1.0
    # one fence removed: the paper check and the simulator both see it fail
    plan = yaml.safe_load(good.read_text())
    plan["steps"] = plan["steps"][1:]
    bad = tmp_path / "tri-bad.yaml"
    bad.write_text(yaml.safe_dump(plan))
    code, out, _ = run_cli(["simulate", TRI, "--plan", str(bad), "--starts", "8", "--json",
                            "--movie", str(tmp_path / "run.gif")])
    assert code == 0
    d = json.loads(out)
    assert d["plan"]["verified"]["success_fraction"] < 1.0
    assert d["success_fraction"] < 1.0
    assert (tmp_path / "run.gif").stat().st_size > 1000


def _plan_file(run_cli, tmp_path, part, name="plan.yaml"):
    path = tmp_path / name
    code, _, err = run_cli(["solve", part, "-o", str(path), "--starts", "1000"])
    assert code == 0, err
    return path


def test_a_plan_for_another_part_is_refused(run_cli, tmp_path):
    """An L-bracket plan once ran on the rectangle without a word."""
    plan = _plan_file(run_cli, tmp_path, bundled_path("l-bracket"))
    one_line_error(*run_cli(["simulate", RECT, "--plan", str(plan), "--starts", "1"]),
                   f"{plan}: expected a plan for the part 'rectangle-2x1' ({RECT}), got one for 'l-bracket'")


def test_a_plan_for_a_part_of_the_same_name_with_another_centre_of_mass_is_refused(run_cli, tmp_path):
    plan = _plan_file(run_cli, tmp_path, RECT)
    moved = tmp_path / "moved.yaml"
    moved.write_text(bundled_path("rectangle").read_text() + "com: [1.2, 0.5]\n")
    one_line_error(*run_cli(["simulate", str(moved), "--plan", str(plan), "--starts", "1"]),
                   f"{plan}: expected a plan for the part 'rectangle-2x1' ({moved}), got one for a part of the "
                   "same name with another hull or centre of mass (part_fingerprint")
    code, _, err = run_cli(["com-map", str(moved), "--plan", str(plan)])
    assert code == 2 and "got one for a part of the same name with another hull or centre of mass" in err


def test_a_plan_file_without_a_fingerprint_is_read_by_its_name(tmp_path):
    """Plan files written before fingerprints are still read (their part is checked by name)."""
    import feederplan as fp

    pf = fp.load_part_file(RECT)
    d = fp.solve(pf.part, pf.friction, n_starts=1000).to_dict()
    assert d["part_fingerprint"] == pf.part.fingerprint()
    del d["part_fingerprint"]
    assert fp.plan_from_dict(pf.part, d, n_starts=1000).verification.ok
    with pytest.raises(fp.ConfigError, match=r"^plan: expected a plan for the part 'rectangle-2x1', got one for 'x'$"):
        fp.plan_from_dict(pf.part, {**d, "part": "x"}, n_starts=1000)
