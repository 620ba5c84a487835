"""``feederplan solve``: the shortest proved plan, printed, and written as a plan file or pictures.

With ``--json`` stdout is always one JSON object: the plan, or, when there is
none (exit code 1), :func:`no_plan_json`'s object saying why.
"""

from __future__ import annotations

import sys

import numpy as np

from ..errors import ConfigError, NoPlanError
from ..planning.feeder import check_max_length, check_min_margin
from ..planning.model import model_names
from .common import (
    PICTURE_SUFFIXES,
    add_part_command,
    add_tails_option,
    add_tolerance_options,
    check_output,
    load_part,
    report_written,
    save_picture,
    tails_for,
    tolerance_for,
)

__all__ = ["no_plan_json", "register"]


def no_plan_json(part_name: str, model: str, friction, err: NoPlanError) -> str:
    """The ``solve --json`` object when no plan exists (exit code 1).

    Parameters
    ----------
    part_name : str
    model : str
        The action model searched (``"push"``, ``"conveyor"``, ...).
    friction : Friction
        The friction the plan was sought for.
    err : NoPlanError
        Why there is none.

    Returns
    -------
    str
        ``{"part", "model", "mu": m | [lo, hi], "plan": null, "length": null,
        "reason", "message"}``: the keys of a plan's object that still make
        sense, ``plan`` and ``length`` null, ``reason`` a short word
        (``"rolls"``, ``"stuck"``, ``"length"``, ``"unverified"``,
        ``"internal"``) and ``message`` the one line printed on stderr.

    Examples
    --------
    >>> from feederplan.mechanics.friction import Friction
    >>> print(no_plan_json("block", "push", Friction(0.3), NoPlanError("no plan of at most 2 steps", "length")))
    {
      "part": "block",
      "model": "push",
      "mu": 0.3,
      "plan": null,
      "length": null,
      "reason": "length",
      "message": "no plan of at most 2 steps"
    }
    """
    import json

    return json.dumps({"part": part_name, "model": model, "mu": friction.to_json(), "plan": None,
                       "length": None, "reason": err.reason, "message": str(err)}, indent=2)


def _cmd_solve(args):
    from ..readwrite.mesh_sniff import is_solid_file

    if is_solid_file(args.part):        # a mesh, or a part file with solid: (trimesh only then)
        from .solve_solid import solve_solid
        return solve_solid(args)
    for flag in ("pose", "fence_height", "support_mu"):
        if getattr(args, flag) is not None:
            raise ConfigError(f"--{flag.replace('_', '-')}: an option for solids (a mesh or solid: part file), "
                              f"got the planar part {args.part}")
    from ..planning.solver import solve
    from ..readwrite.report import plan_json, plan_table, plan_yaml, write_atomic

    check_output(args.plot, PICTURE_SUFFIXES, "--plot")
    check_output(args.layout, PICTURE_SUFFIXES + (".dxf",), "--layout")
    check_output(args.output, (".yaml", ".yml", ".json"), "-o")
    if args.starts < 1000:
        raise ConfigError(f"--starts: expected at least 1000 initial orientations, got {args.starts}")
    pf, friction = load_part(args)
    spec = pf.feeder
    if args.model:
        spec = spec.with_model(args.model)
    if args.max_length is not None:
        from dataclasses import replace
        spec = replace(spec, max_length=check_max_length(args.max_length, "--max-length"))
    resolution = None
    if args.resolution is not None:
        if args.planner != "bitmap":
            raise ConfigError("--resolution: the grid is the bitmap planner's (add --planner bitmap), "
                              f"got --planner {args.planner}")
        if not (np.isfinite(args.resolution) and 0.01 <= args.resolution <= 5):
            raise ConfigError(f"--resolution: expected degrees from 0.01 to 5, got {args.resolution:g}")
        resolution = np.radians(args.resolution)
    if args.min_margin is not None:
        from dataclasses import replace
        spec = replace(spec, min_margin=check_min_margin(args.min_margin, "--min-margin"))
    spec = tails_for(args, spec)
    if args.layout and not spec.feeder.uses_belt:
        raise ConfigError(f"--layout: a fence layout is drawn for conveyor plans, got model {spec.model!r} "
                          "(add --model conveyor)")
    tolerance = tolerance_for(args, pf)
    if args.planner == "bitmap":    # a cross-check of the exact planner on the drawing as drawn
        if (args.tolerance or 0) > 0 or (args.com_tolerance or 0) > 0:
            raise ConfigError("--planner bitmap: the bitmap planner plans the drawing as exact, got a tolerance "
                              "(drop --tolerance and --com-tolerance)")
        from ..geometry.tolerance import Tolerance
        tolerance = Tolerance()
    try:
        plan = solve(pf.part, friction, spec, n_starts=args.starts, where=f"{args.part}: feeder",
                     planner=args.planner, resolution=resolution, tolerance=tolerance)
    except NoPlanError as err:
        if args.planner == "arcs":      # the next step: a sub-range, a margin that can be met
            from ..planning.tradeoff import dead_end_hints

            hints = dead_end_hints(pf.part, friction, spec, tolerance, err)
            if hints:
                err = NoPlanError(f"{err} (next: {'; '.join(hints)})", reason=err.reason)
        if args.json:   # stdout stays JSON; main still says why on stderr and exits 1
            print(no_plan_json(pf.part.name, spec.model, friction, err))
        raise err from None
    hint = None
    if not args.json:
        from ..planning.plan import LONG_PLAN, SMALL_MARGIN
        from ..planning.solver import shorter_friction
        if plan.length >= LONG_PLAN or plan.margin < SMALL_MARGIN:
            hint = shorter_friction(plan)
    figures = []
    if plan.length == 0 and (args.plot or args.layout):
        print(f"feederplan: note: {plan.part.name} has nothing to orient: no plan trace or fence layout is drawn",
              file=sys.stderr)
        args.plot = args.layout = None
    layout_dxf = args.layout if args.layout and args.layout.lower().endswith(".dxf") else None
    if layout_dxf:  # ezdxf only when a drawing is asked for; built before anything is written
        from ..readwrite.layout_dxf import layout_dxf_text
        layout_text = layout_dxf_text(plan)
    if args.plot or (args.layout and not layout_dxf):
        from .. import drawing
        if args.plot:
            figures.append((drawing.plot_plan(plan), args.plot, "plan trace"))
        if args.layout and not layout_dxf:
            figures.append((drawing.plot_layout(plan).figure, args.layout, "fence layout"))
    name = pf.part.name
    if args.output:
        text = plan_json(plan) if args.output.endswith(".json") else plan_yaml(plan)
        write_atomic(args.output, text)
        report_written(f"plan file of {name}", args.output)
    if layout_dxf:
        write_atomic(layout_dxf, layout_text)
        report_written(f"fence layout drawing of {name}", layout_dxf)
    for fig, path, what in figures:
        save_picture(fig, path)
        report_written(f"{what} of {name}", path)
    print(plan_json(plan) if args.json else plan_table(plan, hint=hint))
    return 0


def register(sub) -> None:
    """Add ``solve`` to the subparsers ``sub``."""
    s = add_part_command(sub, "solve", "shortest verified orienting plan", _cmd_solve)
    s.add_argument("--mu", help="friction: a value or a range MIN:MAX (overrides the file)")
    s.add_argument("--model", choices=model_names(), help="action model (overrides the file)")
    s.add_argument("--max-length", type=int, help="longest plan wanted (default: no limit, the shortest is found)")
    s.add_argument("--planner", choices=("arcs", "bitmap"), default="arcs",
                   help="exact arc planner (default), or the seed paper's bitmap planner as a cross-check")
    s.add_argument("--resolution", type=float, metavar="DEG",
                   help="grid cell of the bitmap planner in degrees (default 0.5)")
    s.add_argument("--min-margin", type=float, metavar="DEG",
                   help="keep every step at least DEG from a funnel boundary (may lengthen the plan)")
    add_tolerance_options(s)
    add_tails_option(s, "conveyor fences end in curved tails that leave the part aligned with the belt "
                        "(--no-tails: straight fences; default: tails where a design with them exists)")
    s.add_argument("--starts", type=int, default=10_000, help="initial orientations verified (default 10000)")
    s.add_argument("--pose", type=int, metavar="N", help="solids: the stable pose to design for (default: the "
                   "likeliest with a plan)")
    s.add_argument("--fence-height", type=float, metavar="LENGTH",
                   help="solids: the fences' height above the belt (default: the part's whole height)")
    s.add_argument("--support-mu", type=float, metavar="MU", help="solids: belt friction, for toppling (default 0.5)")
    s.add_argument("--json", action="store_true", help="print the plan as JSON")
    s.add_argument("-o", "--output", help="write the plan (.yaml or .json)")
    s.add_argument("--plot", help="draw the plan trace (.png, .svg, .pdf)")
    s.add_argument("--layout", help="draw the conveyor's fences to scale (.png, .svg, .pdf; .dxf: a drawing "
                   "for the workshop)")
