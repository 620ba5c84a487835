"""Feeder settings: which actions a plan may use (the part file's ``feeder:``).

Four action models (docs/planning.md, "Action models"; docs/parallel-jaws.md),
each one :class:`~feederplan.planning.model.FeederModel` in its own module:

* ``push`` (:mod:`~feederplan.planning.push`) — free pushes: each step turns
  the part by alpha relative to the fence and pushes in a direction delta
  within ``delta_range``.
* ``conveyor`` (:mod:`~feederplan.planning.conveyor`) — fixed fences over a
  belt moving in +x, each on a side (left/right) at an angle beta to the
  belt's motion within ``beta_range``; a fence at beta >= pi/2 - theta jams
  the part, so beta_max must be below pi/2 - theta_hi.
* ``squeeze`` (:mod:`~feederplan.planning.jaws`) — a parallel-jaw gripper:
  each step turns the gripper by alpha and closes its (frictionless) jaws.
* ``push-grasp`` — the same, but one jaw first pushes the part (in a
  direction within ``delta_range``, as a fence would) and then both close.

:class:`FeederSpec` holds the settings of every model (so that one part
file serves several); each model declares the keys it reads
(:attr:`FeederModel.settings`), and :func:`feeder_keys` is their union.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import ConfigError
from ..mechanics.friction import Friction
from ..tolerances import MAX_MIN_MARGIN_DEG
from .model import check_model_name, feeder_model, registered_models

__all__ = ["FeederSpec", "DEFAULT_DELTA_DEG", "MAX_LENGTH_LIMIT", "COMMON_KEYS", "feeder_keys",
           "check_min_margin", "check_max_length"]

DEFAULT_DELTA_DEG = (5.0, 175.0)
#: The largest ``max_length`` a user may ask for (the planner itself has no cap).
MAX_LENGTH_LIMIT = 1000
#: The ``feeder:`` keys every model reads.
COMMON_KEYS = ("model", "max_length", "min_margin_deg")


def feeder_keys() -> tuple:
    """Every ``feeder:`` key some registered model reads, in a stable order.

    Examples
    --------
    >>> feeder_keys()
    ('model', 'delta_deg', 'beta_deg', 'alternate', 'belt_width', 'tails', 'max_length', 'min_margin_deg')
    """
    keys = [COMMON_KEYS[0]]
    for m in registered_models():
        keys += [s.key for s in m.settings if s.key not in keys]
    return tuple(keys) + COMMON_KEYS[1:]


def check_min_margin(deg, where: str) -> float:
    """A minimum margin given in degrees, in radians: from 0 up to (not including) 45 deg.

    One cap for every input (part files, ``solve``, ``sweep``).

    Examples
    --------
    >>> round(check_min_margin(2, "--min-margin"), 6)
    0.034907
    >>> check_min_margin(50, "--min-margin")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: --min-margin: expected degrees from 0 to 45, got 50
    """
    if isinstance(deg, bool) or not isinstance(deg, (int, float)) or not (math.isfinite(deg)
                                                                          and 0 <= deg < MAX_MIN_MARGIN_DEG):
        shown = f"{deg:g}" if isinstance(deg, (int, float)) and not isinstance(deg, bool) else repr(deg)
        raise ConfigError(f"{where}: expected degrees from 0 to {MAX_MIN_MARGIN_DEG:g}, got {shown}")
    return math.radians(deg)


def check_max_length(n, where: str) -> int:
    """A plan-length limit: a whole number from 1 to :data:`MAX_LENGTH_LIMIT`.

    Examples
    --------
    >>> check_max_length(0, "--max-length")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: --max-length: expected a whole number from 1 to 1000, got 0
    """
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_LENGTH_LIMIT:
        raise ConfigError(f"{where}: expected a whole number from 1 to {MAX_LENGTH_LIMIT}, got {n!r}")
    return n


@dataclass(frozen=True)
class FeederSpec:
    """What a plan may do.

    Attributes
    ----------
    model : {"push", "conveyor", "squeeze", "push-grasp"}
        A registered model's name (:attr:`feeder` is the model object).
    delta_range : (float, float)
        Allowed push directions (radians), push and push-grasp models.
    beta_range : (float, float) or None
        Allowed fence angles (radians), conveyor model; None means the
        default [10, 75] deg, cut below the jamming angle of the friction.
    alternate : bool or None
        Conveyor fences alternate left/right (True), or may follow one on the
        same side, standing as a staircase (False). None (the default):
        alternating where such a design exists, else either.
    belt_width : float or None
        Belt width in the part's units (default: 4 x the part's size).
    tails : bool or None
        Conveyor fences end in curved tails that turn the part, aligned,
        until its resting edge runs with the belt (:mod:`feederplan.planning.belt`).
        None (the default): tails when a design with them exists, else
        straight fences, with a note saying why; True: tails or no design;
        False: straight fences (the seed paper's model).
    max_length : int or None
        Longest plan wanted; None (the default) for no limit: the optimum
        decides the length.
    min_margin : float
        Smallest margin (radians) a step after the first may have; shifts
        closer than this to a funnel boundary are not used, so the search
        may return a longer plan with a safer margin (default 0).

    Examples
    --------
    >>> s = FeederSpec("conveyor", beta_range=(np.radians(10), np.radians(80)))
    >>> np.degrees(s.checked_beta_range(Friction(0.3))).round(2).tolist()   # cut below jamming
    [10.0, 71.3]
    >>> s.feeder.nouns
    ('fence', 'fences')
    """

    model: str = "push"
    delta_range: tuple = (np.radians(DEFAULT_DELTA_DEG[0]), np.radians(DEFAULT_DELTA_DEG[1]))
    beta_range: tuple | None = None
    alternate: bool | None = None
    belt_width: float | None = None
    tails: bool | None = None
    max_length: int | None = None
    min_margin: float = 0.0

    def __post_init__(self):
        check_model_name(self.model)

    @property
    def feeder(self):
        """The :class:`~feederplan.planning.model.FeederModel` of :attr:`model`."""
        return feeder_model(self.model)

    def with_model(self, model: str) -> "FeederSpec":
        return replace(self, model=model)

    def usable_beta_range(self, friction: Friction, *, where: str = "feeder") -> tuple:
        """(beta range, note): the allowed fence angles that let the part slide (radians).

        See :func:`feederplan.planning.conveyor.usable_beta_range`.

        Examples
        --------
        >>> r, note = FeederSpec("conveyor").usable_beta_range(Friction(0.3))
        >>> np.degrees(r).round(2).tolist(), note
        ([10.0, 71.3], None)
        """
        from .conveyor import usable_beta_range  # the conveyor's module only when a conveyor is planned

        return usable_beta_range(self.beta_range, friction, where=where)

    def checked_beta_range(self, friction: Friction, *, where: str = "feeder") -> tuple:
        """The usable beta range (radians), see :meth:`usable_beta_range`."""
        return self.usable_beta_range(friction, where=where)[0]
