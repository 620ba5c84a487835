"""Values the tests share that are needed when pytest collects them (in
``@pytest.mark.parametrize`` arguments and module constants), where a fixture
cannot be used. ``tests/conftest.py`` offers the same things as fixtures.

Importable as ``shared`` because ``[tool.pytest.ini_options] pythonpath``
puts ``tests/`` on ``sys.path`` (not part of the package).
"""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck

__all__ = [
    "ROOT", "PARTS", "BUNDLED_YAML", "RECT_VERTICES", "RECT_YAML", "TRIANGLE_VERTICES", "SEEDED",
    "bundled_path", "bundled_part_file", "bundled_part", "rect_part", "write_text_file", "assert_one_line_error",
]

#: The repository's root and its bundled parts (``configs/parts``).
ROOT = Path(__file__).resolve().parents[1]
PARTS = ROOT / "configs" / "parts"
#: Every bundled YAML part file, sorted.
BUNDLED_YAML = sorted(PARTS.glob("*.yaml"))

#: The 2 x 1 rectangle of docs/mechanics.md (critical friction 0.5 and 2), as raw vertices.
RECT_VERTICES = [[0, 0], [2, 0], [2, 1], [0, 1]]
#: The same rectangle as the outline of a part file.
RECT_YAML = "outline:\n  polygon: [[0, 0], [2, 0], [2, 1], [0, 1]]\n"
#: The 3-4-5 right triangle, as raw vertices.
TRIANGLE_VERTICES = [[0, 0], [4, 0], [0, 3]]

#: Seeded hypothesis settings for the property tests: ``@settings(**SEEDED, max_examples=...)``.
SEEDED = dict(derandomize=True, deadline=None, database=None,
              suppress_health_check=[HealthCheck.too_slow])


def bundled_path(name: str) -> Path:
    """The path of a bundled part: ``bundled_path("l-bracket")`` is configs/parts/l-bracket.yaml
    (a name with a suffix, e.g. ``"bracket.dxf"``, is taken as it is)."""
    return PARTS / (name if Path(name).suffix else f"{name}.yaml")


def bundled_part_file(name: str):
    """The :class:`~feederplan.readwrite.config.PartFile` of a bundled part, by name."""
    from feederplan.readwrite.config import load_part_file

    return load_part_file(bundled_path(name))


def bundled_part(name: str):
    """The :class:`~feederplan.geometry.part.Part` of a bundled part, by name."""
    return bundled_part_file(name).part


def rect_part(**labels):
    """The 2 x 1 rectangle as a Part; ``labels`` go to ``make_part`` (e.g. ``name``, ``units``)."""
    from feederplan.geometry.part import make_part

    return make_part(RECT_VERTICES, **labels)


def write_text_file(directory, text: str, name: str = "part.yaml") -> Path:
    """Write ``text`` (UTF-8) to ``directory / name``; return the path."""
    path = Path(directory) / name
    path.write_text(text, encoding="utf-8")
    return path


def assert_one_line_error(code, out, err, *names):
    """A CLI run refused with exit 2, nothing on stdout, one ``feederplan: error:`` line naming ``names``; the line."""
    assert code == 2, (code, err)
    assert "Traceback" not in out + err
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert err.startswith("feederplan: error: "), err
    for name in names:
        assert str(name) in err, err
    return err


def seed_spec(model: str, **fields):
    """A FeederSpec of the seed paper's models: a conveyor with straight fences alternating sides.

    The oracle (tests/oracle.py) and the bitmap planner called directly plan that model; solve's
    default conveyor tries curved tails and repeated sides first (docs/belt.md).
    """
    from feederplan.planning.feeder import FeederSpec

    if model == "conveyor":
        fields = {"tails": False, "alternate": True, **fields}
    return FeederSpec(model, **fields)
