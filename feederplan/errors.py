"""One family of errors for feederplan.

Every error the library raises on bad input is a :class:`FeederplanError`,
which also subclasses :class:`ValueError`, so callers may catch either.
Messages are one line: where (file and key path), what was expected, what
was received. A failure of feederplan itself (a plan found but not proved,
a search that contradicts itself) is an :class:`InternalError`: a bug,
never the input's fault; the CLI says so and exits with code 3.

Examples
--------
>>> try:
...     raise ConfigError("part.yaml: friction.mu: expected a number >= 0, got -1")
... except ValueError as err:
...     print(err)
part.yaml: friction.mu: expected a number >= 0, got -1
"""

from __future__ import annotations

__all__ = [
    "FeederplanError",
    "ConfigError",
    "GeometryError",
    "NoPlanError",
    "InternalError",
    "close_matches",
]


class FeederplanError(ValueError):
    """Base class of every error feederplan raises on bad input."""


class ConfigError(FeederplanError):
    """A part or feeder file is missing, malformed, or has a bad value."""


class GeometryError(FeederplanError):
    """An outline is not a valid part (too few points, self-intersecting, ...)."""


class NoPlanError(FeederplanError):
    """No orienting plan exists within the search limits; ``reason`` says why."""

    def __init__(self, message: str, reason: str = ""):
        super().__init__(message)
        self.reason = reason or message


class InternalError(RuntimeError):
    """feederplan contradicted itself (a bug, not bad input): the CLI exits with code 3.

    It is not a :class:`FeederplanError`, so code that catches bad input does
    not take a bug for it.
    """


def close_matches(word: str, choices, n: int = 1) -> list:
    """The choices closest to ``word`` for a did-you-mean hint (difflib, imported only for the message).

    >>> close_matches("conveyer", ["push", "conveyor"])
    ['conveyor']
    """
    import difflib

    return difflib.get_close_matches(str(word), list(choices), n=n)
