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
