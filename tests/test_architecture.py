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
    assert r.stdout.count("KEPT") == 5


@pytest.mark.parametrize("module, line, broken", [
    ("geometry/part.py", "from ..planning import solve as _upward  # noqa: F401\n", "stages point down"),
    ("planning/arcs.py", "from . import fences as _cycle  # noqa: F401\n", "no import cycles"),
    ("tolerances.py", "from .errors import ConfigError as _upward  # noqa: F401\n", "named tolerances"),
    ("testing/adversary.py", "from ..mechanics import vote as _shared  # noqa: F401\n", "share no code"),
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


def _imports(path: Path):
    """(line, imported module, names) of every ``from ... import`` of a module, resolved to the package."""
    import ast

    rel = path.relative_to(ROOT / "feederplan").with_suffix("")
    package = ["feederplan", *rel.parts[:-1]]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package[:len(package) - node.level + 1]
            target = ".".join(base + ([node.module] if node.module else []))
            yield node.lineno, target, [a.name for a in node.names]


def _stage(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 2 else module


def test_no_private_name_crosses_a_stage():
    """What one stage uses of another has a public name (a leading underscore stays in its stage)."""
    crossing = []
    for path in sorted((ROOT / "feederplan").rglob("*.py")):
        here = _stage(".".join(["feederplan", *path.relative_to(ROOT / "feederplan").with_suffix("").parts]))
        for line, target, names in _imports(path):
            private = [n for n in names if n.startswith("_") and not n.startswith("__")]
            if private and _stage(target) != here:
                crossing.append(f"{path.relative_to(ROOT)}:{line} {target} {private}")
    assert crossing == []


def test_no_module_compares_model_names():
    """Models are objects asked through the registry, never names compared (docs/planning.md)."""
    import re

    pattern = re.compile(r"""\bmodel\s*(==|!=|in|not in)\s*[("']""")
    found = [f"{p.relative_to(ROOT)}:{i}" for p in sorted((ROOT / "feederplan").rglob("*.py"))
             for i, line in enumerate(p.read_text().splitlines(), 1) if pattern.search(line)]
    assert found == []
