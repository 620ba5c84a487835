"""Feeder settings: which actions a plan may use (the part file's ``feeder:``).

Two action models (MECHANICS.md, "Plans"):

* ``push`` — free pushes: each step turns the part by alpha relative to the
  fence and pushes in a direction delta within ``delta_range``.
* ``conveyor`` — fixed fences over a belt moving in +x, each on a side
  (left/right) at an angle beta to the belt's motion within ``beta_range``;
  a fence at beta >= pi/2 - theta jams the part, so beta_max must be below
  pi/2 - theta_hi.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ConfigError
from .friction import Friction

__all__ = ["FeederSpec", "MODELS", "DEFAULT_DELTA_DEG", "DEFAULT_BETA_DEG", "JAM_MARGIN"]

MODELS = ("push", "conveyor")
DEFAULT_DELTA_DEG = (5.0, 175.0)
DEFAULT_BETA_DEG = (10.0, 75.0)
#: The default beta range stays this far (radians) below the jamming angle.
JAM_MARGIN = np.radians(2.0)
DEFAULT_MAX_LENGTH = 10


@dataclass(frozen=True)
class FeederSpec:
    """What a plan may do.

    Attributes
    ----------
    model : {"push", "conveyor"}
    delta_range : (float, float)
        Allowed push directions (radians), push model.
    beta_range : (float, float) or None
        Allowed fence angles (radians), conveyor model; None means the
        default [10, 75] deg, cut below the jamming angle of the friction.
    alternate : bool
        Conveyor fences alternate left/right.
    belt_width : float or None
        Belt width in the part's units (default: 4 x the part's size).
    max_length : int
        Longest plan searched.
    min_margin : float
        Smallest margin (radians) a step after the first may have; shifts
        closer than this to a funnel boundary are not used, so the search
        may return a longer plan with a safer margin (default 0).

    Examples
    --------
    >>> s = FeederSpec("conveyor", beta_range=(np.radians(10), np.radians(80)))
    >>> s.checked_beta_range(Friction(0.3), where="f.yaml: feeder")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: f.yaml: feeder.beta_deg: expected fence angles below 90 - theta_max = 73.3 deg (mu up to 0.3), got [10, 80]
    """

    model: str = "push"
    delta_range: tuple = (np.radians(DEFAULT_DELTA_DEG[0]), np.radians(DEFAULT_DELTA_DEG[1]))
    beta_range: tuple | None = None
    alternate: bool = True
    belt_width: float | None = None
    max_length: int = DEFAULT_MAX_LENGTH
    min_margin: float = 0.0

    def __post_init__(self):
        if self.model not in MODELS:
            import difflib
            near = difflib.get_close_matches(str(self.model), MODELS, n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ConfigError(f"feeder.model: expected one of 'push', 'conveyor', got {self.model!r}{hint}")

    def with_model(self, model: str) -> "FeederSpec":
        from dataclasses import replace
        return replace(self, model=model)

    def checked_beta_range(self, friction: Friction, *, where: str = "feeder") -> tuple:
        """The beta range to use, checked against jamming (radians)."""
        jam = 0.5 * np.pi - friction.theta_hi
        if self.beta_range is None:
            lo, hi = np.radians(DEFAULT_BETA_DEG[0]), min(np.radians(DEFAULT_BETA_DEG[1]), jam - JAM_MARGIN)
            if hi <= lo:
                raise ConfigError(
                    f"{where}.beta_deg: no default fence angle lets the part slide: the friction "
                    f"(mu up to {friction.mu_hi:g}) jams it on any fence steeper than "
                    f"{np.degrees(jam):.1f} deg; give beta_deg below that")
            return (lo, hi)
        lo, hi = self.beta_range
        if hi >= jam:
            raise ConfigError(
                f"{where}.beta_deg: expected fence angles below 90 - theta_max = {np.degrees(jam):.1f} deg "
                f"(mu up to {friction.mu_hi:g}), got [{np.degrees(lo):g}, {np.degrees(hi):g}]")
        return (lo, hi)
