"""The architecture contract: the stages are layers that only point down, with no cycles.

The contract lives in pyproject.toml (``[tool.importlinter]``); this test runs
import-linter on the package, and on a copy of it with one upward import
added, to show that the contract does catch a violation.
"""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("importlinter")

ROOT = Path(__file__).resolve().parents[1]
LINT = ("import sys; from importlinter.cli import lint_imports; "
        "sys.exit(lint_imports(config_filename='pyproject.toml', no_cache=True))")


def _lint(cwd: Path) -> subprocess.CompletedProcess:
    env = {"PYTHONPATH": str(cwd), "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-c", LINT], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=300)


def test_contracts_kept():
    r = _lint(ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "BROKEN" not in r.stdout
    assert r.stdout.count("KEPT") == 3


@pytest.mark.parametrize("module, line, broken", [
    ("geometry/part.py", "from ..planning import solve as _upward  # noqa: F401\n", "stages point down"),
    ("planning/arcs.py", "from . import fences as _cycle  # noqa: F401\n", "no import cycles"),
])
def test_a_violation_is_caught(tmp_path, module, line, broken):
    shutil.copytree(ROOT / "feederplan", tmp_path / "feederplan",
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    target = tmp_path / "feederplan" / module
    target.write_text(target.read_text() + "\n" + line)
    r = _lint(tmp_path)
    assert r.returncode != 0
    assert broken in r.stdout and "BROKEN" in r.stdout
