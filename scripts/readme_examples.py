"""Check or regenerate the example outputs the README shows.

Every ```-fenced block of README.md whose lines start with ``$ feederplan``
is an example: each ``$ feederplan ...`` line is a command, the lines after
it (up to the next ``$`` line or the block's end) what it prints, stdout and
stderr as a terminal shows them. A line ``...`` stands for lines left out:
the lines before it are the output's first lines, those after it its last.

Run from anywhere:

    python scripts/readme_examples.py            # check: exit 1 and a diff if the README is stale
    python scripts/readme_examples.py --write    # rewrite the shown outputs from today's output

``--write`` keeps each example's shape: the command lines and, where a
``...`` leaves lines out, as many first and last lines as the README shows.
``tests/test_readme.py`` runs every example and compares, numbers included,
so whoever changes what a command prints regenerates the README with
``--write`` in the same commit.
"""

from __future__ import annotations

import argparse
import difflib
import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PROMPT = "$ feederplan "
ELISION = "..."
#: Longest a README example may take.
TIMEOUT_S = 300

_FENCE = re.compile(r"^```")


@dataclass
class Example:
    """One ``$ feederplan ...`` command of the README and the output shown under it."""

    command: str        # the line after "$ "
    shown: list         # the output lines as shown (may hold one "...")
    start: int          # index (0-based) of the command's line in the file
    end: int            # index after the last output line

    @property
    def argv(self) -> list:
        return shlex.split(self.command)[1:]


def find_examples(text: str) -> list:
    """The examples of a markdown text, in order."""
    lines = text.split("\n")
    out, inside, current = [], False, None
    for i, line in enumerate(lines):
        if _FENCE.match(line):
            if inside and current is not None:
                current.end = i
                out.append(current)
            inside, current = not inside, None
            continue
        if not inside:
            continue
        if line.startswith("$ "):
            if current is not None:
                current.end = i
                out.append(current)
            current = Example(line[2:], [], i, i + 1) if line.startswith(PROMPT) else None
        elif current is not None:
            current.shown.append(line)
    return out


def run_example(example: Example, *, root: Path = ROOT) -> list:
    """What the example's command prints today (stdout and stderr interleaved), as lines."""
    env = dict(os.environ, PYTHONPATH=str(root) + os.pathsep + os.environ.get("PYTHONPATH", ""),
               MPLBACKEND="Agg", COLUMNS="100")
    done = subprocess.run([sys.executable, "-m", "feederplan", *example.argv], cwd=root, env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=TIMEOUT_S)
    return done.stdout.rstrip("\n").split("\n") if done.stdout.strip() else []


def expected_view(shown: list, actual: list) -> list:
    """The lines of ``actual`` the README would show in the shape of ``shown`` (its ``...`` kept)."""
    if ELISION not in shown:
        return list(actual)
    k = shown.index(ELISION)
    head, tail = k, len(shown) - k - 1
    if head + tail >= len(actual):
        return list(actual)
    return actual[:head] + [ELISION] + (actual[len(actual) - tail:] if tail else [])


def check(path: Path = README) -> list:
    """(example, expected lines) of every example whose shown output is not today's."""
    stale = []
    for ex in find_examples(path.read_text(encoding="utf-8")):
        want = expected_view(ex.shown, run_example(ex))
        if want != ex.shown:
            stale.append((ex, want))
    return stale


def write(path: Path = README) -> int:
    """Rewrite the shown outputs of ``path`` from today's; the number of examples changed."""
    text = path.read_text(encoding="utf-8")
    lines = text.split("\n")
    changed = 0
    for ex in reversed(find_examples(text)):       # from the end: earlier indices stay valid
        want = expected_view(ex.shown, run_example(ex))
        if want != ex.shown:
            lines[ex.start + 1:ex.end] = want
            changed += 1
    if changed:
        path.write_text("\n".join(lines), encoding="utf-8")
    return changed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--write", action="store_true", help="rewrite the README's example outputs in place")
    parser.add_argument("file", nargs="?", default=str(README), help="markdown file (default README.md)")
    args = parser.parse_args(argv)
    path = Path(args.file)
    if args.write:
        n = write(path)
        print(f"{n} example{'s' * (n != 1)} rewritten in {path}")
        return 0
    stale = check(path)
    for ex, want in stale:
        print(f"{path}:{ex.start + 1}: $ {ex.command}")
        sys.stdout.writelines(difflib.unified_diff([s + "\n" for s in ex.shown], [s + "\n" for s in want],
                                                   "shown", "today"))
    if stale:
        print(f"{len(stale)} stale example(s): run python scripts/readme_examples.py --write")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
