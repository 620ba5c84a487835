"""``feederplan critical | stable``: the part's critical friction values and one push's funnels, as tables."""

from __future__ import annotations

import json

import numpy as np

from ..errors import ConfigError
from .common import add_part_command, load_part

__all__ = ["register"]


def _cmd_critical(args):
    from ..mechanics.vote import vote_curve
    from ..readwrite.report import critical_dict, critical_table

    pf, _ = load_part(args)
    d = critical_dict(pf.part, vote_curve(pf.part))
    print(json.dumps(d, indent=2) if args.json else critical_table(d))
    return 0


def _cmd_stable(args):
    from ..mechanics.funnels import effective_direction, push_function
    from ..mechanics.vote import vote_curve
    from ..readwrite.report import stable_dict, stable_table

    if not (np.isfinite(args.delta) and 0 < args.delta < 180):
        raise ConfigError(f"--delta: expected a push direction strictly between 0 and 180 deg, got {args.delta:g}")
    pf, friction = load_part(args)
    if friction.is_range:
        raise ConfigError(f"--mu: stable orientations are for one friction value, got the range {friction}")
    delta = np.radians(args.delta)
    tau = float(effective_direction(delta, friction.theta_lo))
    p = push_function(vote_curve(pf.part), tau)
    d = stable_dict(pf.part, p, friction.mu_lo, delta)
    print(json.dumps(d, indent=2) if args.json else stable_table(d))
    return 0


def register(sub) -> None:
    """Add the table commands to the subparsers ``sub``."""
    s = add_part_command(sub, "critical", "critical friction values and what pushes can do between them",
                         _cmd_critical)
    s.add_argument("--json", action="store_true")
    s = add_part_command(sub, "stable", "stable orientations and funnels of one push", _cmd_stable)
    s.add_argument("--mu", help="friction coefficient (overrides the file)")
    s.add_argument("--delta", type=float, required=True, help="push direction in degrees (0..180)")
    s.add_argument("--json", action="store_true")
