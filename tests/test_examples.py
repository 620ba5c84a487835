"""The scripts in examples/ run and say what they promise."""

import os
import subprocess
import sys

import pytest
from shared import ROOT, bundled_path


def run(script, *args):
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
               MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, str(ROOT / "examples" / script), *map(str, args)],
                         capture_output=True, text=True, env=env, cwd=ROOT, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_quickstart_solves_and_draws(tmp_path):
    pytest.importorskip("matplotlib")
    out = run("quickstart.py", "--out", tmp_path)
    assert "critical mu: 0.1429" in out
    assert "push: 3 steps" in out and "verified 100%" in out
    for name in ("part.png", "psd.png", "plan.png", "fences.png"):
        assert (tmp_path / name).stat().st_size > 5000


def test_centre_of_mass_example_shows_the_hull_centroid_plan_failing():
    out = run("centre_of_mass.py").splitlines()
    true_line = next(line for line in out if "true centre of mass" in line)
    hull_line = next(line for line in out if "with the hull centroid" in line)
    assert "100.0%" in true_line
    assert "100.0%" not in hull_line


def test_friction_study_recommends_a_surface():
    out = run("friction_study.py", bundled_path("rectangle"))
    assert "critical mu of rectangle-2x1: 0.5, 2" in out
    # one push holds from the critical value 0.5 (not from a grid point) but only for a push direction
    # right to 0.005 deg: two pushes over the whole range are recommended
    assert "rectangle-2x1 push: 2 pushes for mu in [0, 1.2]" in out
    assert "rectangle-2x1 conveyor: 1 fence for mu in [0.5, 1.2] (width 0.7; ends: critical, range" in out


def _readme_api_block():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("## Python API")
    return text[text.index("```python\n", start) + len("```python\n"):text.index("```\n", text.index("```python\n", start) + 10)]


def test_readme_api_example_plans_as_the_command_line(tmp_path, monkeypatch, run_cli, capsys):
    """The README's API example gives the CLI's plan of the thin L (once the API planned the drawing as exact)."""
    import json

    pytest.importorskip("matplotlib")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    (tmp_path / "configs").symlink_to(ROOT / "configs")
    monkeypatch.chdir(tmp_path)
    code = _readme_api_block()
    assert "fp.Tolerance()" in code and "tolerance=pf.tolerance_class()" in code
    scope = {}
    exec(compile(code, "README.md", "exec"), scope)
    plan, exact = scope["plan"], scope["exact"]
    assert (tmp_path / "plan.png").stat().st_size > 5000
    printed = capsys.readouterr().out.splitlines()
    assert printed[-3:] == ["3 0.34", "3", "True"]          # what its comments say
    rc, out, err = run_cli(["solve", ROOT / "configs" / "parts" / "thin-l.yaml", "--json"])
    assert rc == 0, err
    cli = json.loads(out)
    assert plan.length == cli["length"] == 3
    assert plan.to_dict()["margin_deg"] == pytest.approx(cli["margin_deg"], abs=1e-9)
    assert plan.to_dict()["tolerance"] == cli["tolerance"]
    assert exact.length == 3 and exact.tolerance is None


def test_tolerance_is_exported():
    import feederplan as fp

    assert "Tolerance" in fp.__all__ and fp.Tolerance(0.1, 0.2).com == 0.2
