"""Fence friction: one value or a range.

A plan for a range must work for every mu in [mu_lo, mu_hi].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError

__all__ = ["Friction"]


@dataclass(frozen=True)
class Friction:
    """Coulomb friction between part and fence, mu in [mu_lo, mu_hi].

    Examples
    --------
    >>> f = Friction(0.2, 0.4)
    >>> f.is_range, round(float(np.degrees(f.theta_hi)), 2)
    (True, 21.8)
    >>> Friction(0.3).samples(3).tolist()
    [0.3]
    >>> Friction(0.5, 0.2)
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: friction.mu: expected a range [min, max] with min <= max, got [0.5, 0.2]
    """

    mu_lo: float
    mu_hi: float | None = None

    def __post_init__(self):
        hi = self.mu_lo if self.mu_hi is None else self.mu_hi
        object.__setattr__(self, "mu_hi", float(hi))
        object.__setattr__(self, "mu_lo", float(self.mu_lo))
        for v in (self.mu_lo, self.mu_hi):
            if not np.isfinite(v) or v < 0:
                raise ConfigError(f"friction.mu: expected a finite number >= 0, got {v!r}")
        if self.mu_lo > self.mu_hi:
            raise ConfigError("friction.mu: expected a range [min, max] with min <= max, "
                              f"got [{self.mu_lo:g}, {self.mu_hi:g}]")

    @property
    def is_range(self) -> bool:
        return self.mu_hi > self.mu_lo

    @property
    def theta_lo(self) -> float:
        """Smallest friction-cone half-angle (radians)."""
        return float(np.arctan(self.mu_lo))

    @property
    def theta_hi(self) -> float:
        """Largest friction-cone half-angle (radians)."""
        return float(np.arctan(self.mu_hi))

    def samples(self, n: int = 21) -> np.ndarray:
        """n friction values evenly across the range (one when not a range)."""
        if not self.is_range:
            return np.array([self.mu_lo])
        return np.linspace(self.mu_lo, self.mu_hi, n)

    def __str__(self) -> str:
        return f"{self.mu_lo:g}" if not self.is_range else f"[{self.mu_lo:g}, {self.mu_hi:g}]"

    def to_json(self):
        return self.mu_lo if not self.is_range else [self.mu_lo, self.mu_hi]
