"""``feederplan solve part.stl``: a solid's stable poses, their odds, and a plan for each.

Called by :mod:`feederplan.cli.solve` when the part is a mesh file (STL, OBJ,
PLY, 3MF) or a part file with ``solid:``; the options of ``solve`` apply to
every pose's planar plan, and ``--pose N``, ``--fence-height`` and
``--support-mu`` are the solid's.
"""

from __future__ import annotations

import sys

from ..errors import ConfigError

__all__ = ["solve_solid"]


def solve_solid(args) -> int:
    """Run ``solve`` on a solid; returns the exit code (0: the target pose has a plan, 1: no pose has one)."""
    import numpy as np

    from ..errors import NoPlanError
    from ..geometry.tolerance import check_tolerance
    from ..planning.feeder import check_max_length, check_min_margin
    from ..planning.solids import plan_solid
    from ..readwrite.report import write_atomic
    from ..readwrite.solid_file import load_solid_file
    from ..readwrite.solid_report import solid_dict, solid_json, solid_table
    from .common import check_output, friction_note, parse_mu, report_written

    for flag, value in (("--plot", args.plot), ("--layout", args.layout)):
        if value:
            raise ConfigError(f"{flag}: pictures are drawn for planar parts; for a solid, got {value} "
                              "(plan one pose's silhouette from its JSON instead)")
    if args.planner != "arcs":
        raise ConfigError(f"--planner {args.planner}: a solid's poses are planned by the arc planner")
    check_output(args.output, (".yaml", ".yml", ".json"), "-o")
    if args.starts < 1000:
        raise ConfigError(f"--starts: expected at least 1000 initial orientations, got {args.starts}")
    sf = load_solid_file(args.part)
    for line in sf.warnings:
        print(f"warning: {line}", file=sys.stderr)
    if args.mu is not None:
        friction = parse_mu(args.mu)
    else:
        friction = sf.friction
        if not sf.friction_given:
            print(friction_note(sf.path), file=sys.stderr)
    spec = sf.feeder
    from dataclasses import replace
    if args.model:
        spec = spec.with_model(args.model)
    if args.max_length is not None:
        spec = replace(spec, max_length=check_max_length(args.max_length, "--max-length"))
    if args.min_margin is not None:
        spec = replace(spec, min_margin=check_min_margin(args.min_margin, "--min-margin"))
    if args.tails is not None:
        from .common import tails_for
        spec = tails_for(args, spec)
    solid = sf.solid
    o = args.tolerance if args.tolerance is not None else sf.tolerance[0]
    c = args.com_tolerance if args.com_tolerance is not None else sf.tolerance[1]
    from ..geometry.tolerance import DEFAULT_RELATIVE_TOLERANCE, Tolerance
    default = DEFAULT_RELATIVE_TOLERANCE * solid.size
    tolerance = Tolerance(default if o is None else check_tolerance(o, "--tolerance"),
                          default if c is None else check_tolerance(c, "--com-tolerance"))
    fence = args.fence_height if args.fence_height is not None else sf.fence_height
    if fence is not None and not (np.isfinite(fence) and fence > 0):
        raise ConfigError(f"--fence-height: expected a length > 0 (the part's units), got {fence:g}")
    support = args.support_mu if args.support_mu is not None else sf.support_mu
    if support is not None and not (np.isfinite(support) and support >= 0):
        raise ConfigError(f"--support-mu: expected a number >= 0, got {support:g}")
    kw = {} if support is None else {"support_mu": float(support)}
    if args.pose is not None and args.pose < 1:
        raise ConfigError(f"--pose: expected a pose from 1, got {args.pose}")
    sp = plan_solid(solid, friction, spec, tolerance=tolerance, fence_height=fence, n_starts=args.starts,
                    target=None if args.pose is None else args.pose - 1, where=f"{args.part}: feeder", **kw)
    if args.output:
        import json

        import yaml
        d = solid_dict(sp)
        write_atomic(args.output, json.dumps(d, indent=2) if args.output.endswith(".json")
                     else yaml.safe_dump(d, sort_keys=False))
        report_written(f"poses and plans of {solid.name}", args.output)
    print(solid_json(sp) if args.json else solid_table(sp, pose_asked=args.pose is not None))
    if sp.target is None:
        raise NoPlanError(f"{args.part}: no stable pose of {solid.name} has a plan", reason="stuck")
    return 0
