"""The README's examples are today's output: every ```-fenced ``$ feederplan ...`` command is run and
what it prints compared with the lines the README shows, numbers included (a ``...`` line stands for
lines left out). A change to what a command prints regenerates them:

    python scripts/readme_examples.py --write
"""

import importlib.util
import sys

import pytest
from shared import ROOT

_spec = importlib.util.spec_from_file_location("readme_examples", ROOT / "scripts" / "readme_examples.py")
readme_examples = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("readme_examples", readme_examples)     # its dataclass looks its module up
_spec.loader.exec_module(readme_examples)

EXAMPLES = readme_examples.find_examples(readme_examples.README.read_text(encoding="utf-8"))


def test_the_readme_has_examples():
    commands = [ex.command for ex in EXAMPLES]
    assert "feederplan solve configs/parts/l-bracket.yaml" in commands
    assert "feederplan solve configs/parts/bracket.dxf --mu 0.4" in commands
    assert all(ex.shown for ex in EXAMPLES)


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda ex: ex.command.removeprefix("feederplan "))
def test_readme_example_shows_todays_output(example):
    actual = readme_examples.run_example(example)
    shown = readme_examples.expected_view(example.shown, actual)
    assert example.shown == shown, (f"README.md line {example.start + 1} ($ {example.command}) is stale: "
                                    "run python scripts/readme_examples.py --write")


def test_examples_are_parsed_with_their_elisions():
    text = ("x\n```\n$ feederplan show a.yaml\none\n...\nlast\n$ feederplan solve a.yaml\nplan\n```\n"
            "```yaml\n$ not feederplan\n```\n")
    ex = readme_examples.find_examples(text)
    assert [(e.command, e.shown, e.start, e.end) for e in ex] == [
        ("feederplan show a.yaml", ["one", "...", "last"], 2, 6), ("feederplan solve a.yaml", ["plan"], 6, 8)]
    assert ex[0].argv == ["show", "a.yaml"]
    assert readme_examples.expected_view(["one", "...", "last"], ["one", "two", "three", "end"]) == \
        ["one", "...", "end"]
    assert readme_examples.expected_view(["a", "b"], ["a", "c", "d"]) == ["a", "c", "d"]


def test_write_regenerates_in_place(tmp_path, monkeypatch):
    md = tmp_path / "README.md"
    md.write_text("intro\n```\n$ feederplan show x\nold\n...\nold tail\n```\nafter\n", encoding="utf-8")
    monkeypatch.setattr(readme_examples, "run_example", lambda ex: ["new 1", "new 2", "new 3"])
    assert readme_examples.check(md)
    assert readme_examples.write(md) == 1
    assert md.read_text(encoding="utf-8") == "intro\n```\n$ feederplan show x\nnew 1\n...\nnew 3\n```\nafter\n"
    assert readme_examples.check(md) == [] and readme_examples.write(md) == 0
