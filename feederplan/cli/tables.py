"""``feederplan critical | stable``: the part's critical friction values and one push's funnels, as tables."""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError
from .common import add_part_command, add_tolerance_options, load_part, tolerance_for

__all__ = ["register"]


def _cmd_critical(args):
    import json

    from ..mechanics.vote import vote_curve
    from ..readwrite.report import critical_dict, critical_table

    pf, _ = load_part(args)
    d = critical_dict(pf.part, vote_curve(pf.part))
    print(json.dumps(d, indent=2) if args.json else critical_table(d))
    return 0


def _cmd_stable(args):
    import json

    from ..mechanics.funnels import effective_direction, push_function
    from ..mechanics.vote import vote_curve
    from ..readwrite.report import stable_dict, stable_table

    if not (np.isfinite(args.delta) and 0 < args.delta < 180):
        raise ConfigError(f"--delta: expected a push direction strictly between 0 and 180 deg, got {args.delta:g}")
    pf, friction = load_part(args)
    if friction.is_range:
        raise ConfigError(f"--mu: stable orientations are for one friction value, got the range {friction}")
    from ..geometry.tolerance import tolerant_part
    from ..planning.actions import tau_set

    delta = np.radians(args.delta)
    tau = float(effective_direction(delta, friction.theta_lo))
    tp = tolerant_part(pf.part, tolerance_for(args, pf))
    vote = vote_curve(tp.part)
    p = push_function(vote, tau)
    reps, same = (), 0.0
    if not tp.bounds.exact:     # the pushes the class's parts behave as
        reps = tau_set(vote, tau - tp.bounds.tau, tau + tp.bounds.tau).reps
        same = 2.0 * tp.bounds.orientation
    d = stable_dict(tp.part, p, friction.mu_lo, delta, reps, same)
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
    add_tolerance_options(s)
    s.add_argument("--json", action="store_true")
