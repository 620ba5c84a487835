"""Feeder settings: which actions a plan may use (the part file's ``feeder:``).

Four action models (docs/planning.md, "Action models"; docs/parallel-jaws.md):

* ``push`` — free pushes: each step turns the part by alpha relative to the
  fence and pushes in a direction delta within ``delta_range``.
* ``conveyor`` — fixed fences over a belt moving in +x, each on a side
  (left/right) at an angle beta to the belt's motion within ``beta_range``;
  a fence at beta >= pi/2 - theta jams the part, so beta_max must be below
  pi/2 - theta_hi.
* ``squeeze`` — a parallel-jaw gripper: each step turns the gripper by alpha
  and closes its (frictionless) jaws on the part.
* ``push-grasp`` — the same, but one jaw first pushes the part (in a
  direction within ``delta_range``, as a fence would) and then both close.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from ..mechanics.friction import Friction

__all__ = ["FeederSpec", "MODELS", "JAW_MODELS", "DEFAULT_DELTA_DEG", "DEFAULT_BETA_DEG", "JAM_MARGIN", "MAX_LENGTH_LIMIT"]

MODELS = ("push", "conveyor", "squeeze", "push-grasp")
#: The parallel-jaw models: step k turns the gripper by alpha_k, then squeezes (or push-grasps).
JAW_MODELS = ("squeeze", "push-grasp")
DEFAULT_DELTA_DEG = (5.0, 175.0)
DEFAULT_BETA_DEG = (10.0, 75.0)
#: The default beta range stays this far (radians) below the jamming angle.
JAM_MARGIN = np.radians(2.0)
#: The largest ``max_length`` a user may ask for (the planner itself has no cap).
MAX_LENGTH_LIMIT = 1000


@dataclass(frozen=True)
class FeederSpec:
    """What a plan may do.

    Attributes
    ----------
    model : {"push", "conveyor", "squeeze", "push-grasp"}
    delta_range : (float, float)
        Allowed push directions (radians), push model.
    beta_range : (float, float) or None
        Allowed fence angles (radians), conveyor model; None means the
        default [10, 75] deg, cut below the jamming angle of the friction.
    alternate : bool
        Conveyor fences alternate left/right.
    belt_width : float or None
        Belt width in the part's units (default: 4 x the part's size).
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
    """

    model: str = "push"
    delta_range: tuple = (np.radians(DEFAULT_DELTA_DEG[0]), np.radians(DEFAULT_DELTA_DEG[1]))
    beta_range: tuple | None = None
    alternate: bool = True
    belt_width: float | None = None
    max_length: int | None = None
    min_margin: float = 0.0

    def __post_init__(self):
        if self.model not in MODELS:
            import difflib
            near = difflib.get_close_matches(str(self.model), MODELS, n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ConfigError(f"feeder.model: expected one of {', '.join(repr(m) for m in MODELS)}, "
                              f"got {self.model!r}{hint}")

    def with_model(self, model: str) -> "FeederSpec":
        from dataclasses import replace
        return replace(self, model=model)

    def usable_beta_range(self, friction: Friction, *, where: str = "feeder") -> tuple:
        """(beta range, note): the allowed fence angles that let the part slide (radians).

        A fence at beta >= 90 deg - theta_max jams the part. The user states
        what the hardware allows and the physics narrows it: the range is cut
        to ``JAM_MARGIN`` below the jamming angle, with a note saying so
        (None when nothing was cut).

        Raises
        ------
        ConfigError
            When no allowed angle lets the part slide.

        Examples
        --------
        >>> s = FeederSpec("conveyor", beta_range=(np.radians(10), np.radians(75)))
        >>> r, note = s.usable_beta_range(Friction(0.3))
        >>> np.degrees(r).round(2).tolist(), note
        ([10.0, 71.3], 'beta_deg cut to [10, 71.30]: steeper fences jam the part at mu = 0.3 (it slides only below 73.3 deg)')
        >>> FeederSpec("conveyor", beta_range=(np.radians(75), np.radians(80))).usable_beta_range(
        ...     Friction(0.3), where="f.yaml: feeder")
        Traceback (most recent call last):
        ...
        feederplan.errors.ConfigError: f.yaml: feeder.beta_deg: expected fence angles below 90 - theta_max = 73.3 deg (mu up to 0.3), got [75, 80]: every allowed fence jams the part
        """
        jam = 0.5 * np.pi - friction.theta_hi
        top = jam - JAM_MARGIN
        if self.beta_range is None:
            lo, hi = np.radians(DEFAULT_BETA_DEG[0]), min(np.radians(DEFAULT_BETA_DEG[1]), top)
            if hi <= lo:
                raise ConfigError(
                    f"{where}.beta_deg: no default fence angle lets the part slide: the friction "
                    f"(mu up to {friction.mu_hi:g}) jams it on any fence steeper than "
                    f"{np.degrees(jam):.1f} deg; give beta_deg below that")
            return (float(lo), float(hi)), None
        lo, hi = self.beta_range
        if hi < jam:
            return (float(lo), float(hi)), None
        if top <= lo:
            raise ConfigError(
                f"{where}.beta_deg: expected fence angles below 90 - theta_max = {np.degrees(jam):.1f} deg "
                f"(mu up to {friction.mu_hi:g}), got [{np.degrees(lo):g}, {np.degrees(hi):g}]: "
                "every allowed fence jams the part")
        note = (f"beta_deg cut to [{np.degrees(lo):g}, {np.degrees(top):.2f}]: steeper fences jam the part "
                f"at mu = {friction} (it slides only below {np.degrees(jam):.1f} deg)")
        return (float(lo), float(top)), note

    def checked_beta_range(self, friction: Friction, *, where: str = "feeder") -> tuple:
        """The usable beta range (radians), see :meth:`usable_beta_range`."""
        return self.usable_beta_range(friction, where=where)[0]
