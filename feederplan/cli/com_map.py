"""``feederplan com-map``: plan length over the centres of mass a part could have, or the CoM region of a plan.

Without ``--plan``: :func:`feederplan.studies.com_map.com_map` over an N x N grid
covering the convex hull, printed as a summary (or ``--json``), drawn with
``-o map.png`` (:func:`feederplan.drawing.com_map.plot_com_map`). With
``--plan plan.yaml`` (a file from ``feederplan solve -o``):
:func:`feederplan.studies.com_map.com_region`, the centres of mass for which that
plan still orients the part. No computation here: options are checked, the part
and plan files read, the study run, the outputs rendered whole and then written.

Examples
--------
>>> import argparse
>>> sub = argparse.ArgumentParser(prog="feederplan").add_subparsers()
>>> register(sub)
>>> a = sub.choices["com-map"].parse_args(["part.yaml", "--grid", "20", "-j", "2"])
>>> a.part, a.grid, a.jobs, a.model, a.min_margin
('part.yaml', '20', 2, None, 1.0)
>>> _grid_count("abc")
Traceback (most recent call last):
...
feederplan.errors.ConfigError: --grid: expected a whole number from 2 to 200, got 'abc'
"""

from __future__ import annotations

import math
import os

from ..errors import ConfigError
from .common import (
    PICTURE_SUFFIXES,
    add_part_command,
    add_tolerance_options,
    check_output,
    load_part,
    report_written,
    tolerance_for,
)

__all__ = ["register"]


def _grid_count(text) -> int:
    """``--grid`` as a whole number from 2 to MAX_GRID, else a one-line ConfigError."""
    from ..studies.com_map import DEFAULT_GRID, MAX_GRID

    if text is None:
        return DEFAULT_GRID
    try:
        n = int(str(text).strip())
    except ValueError:
        n = None
    if n is None or not 2 <= n <= MAX_GRID:
        raise ConfigError(f"--grid: expected a whole number from 2 to {MAX_GRID}, got {text!r}")
    return n


def _read_plan(path, part, belt_width):
    """The plan file ``path`` (YAML or JSON from ``solve -o``), read back for ``part`` and verified."""
    import yaml

    from ..readwrite.config import strict_loader
    from ..readwrite.plan_file import plan_from_dict

    if not os.path.isfile(path):
        what = "a directory" if os.path.isdir(path) else "no such file"
        raise ConfigError(f"--plan {path}: expected a plan file (from 'feederplan solve -o'), got {what}")
    try:
        with open(path, encoding="utf-8") as fh:
            data = yaml.load(fh, Loader=strict_loader())
    except (yaml.YAMLError, UnicodeDecodeError) as err:
        raise ConfigError(f"--plan {path}: expected a plan file (YAML or JSON), got unreadable text "
                          f"({str(err).splitlines()[0]})") from None
    if isinstance(data, dict) and "part" in data and data["part"] != part.name:
        raise ConfigError(f"--plan {path}: expected a plan for the part {part.name!r}, "
                          f"got one for {data['part']!r:.60}")
    plan = plan_from_dict(part, data, where=f"--plan {path}", n_starts=1000, belt_width=belt_width)
    if plan.length == 0:
        raise ConfigError(f"--plan {path}: expected a plan with at least one step, got one with none")
    return plan


def _map_text(m) -> str:
    """The summary table of a CoM map."""
    from ..planning.model import deg

    def cell_text(c):
        if c.length is None:
            return "no plan"
        mg = deg(c.margin)
        return f"{c.length} ({'one step' if mg is None else f'margin {mg:.2f} deg'})"

    p = m.part
    mu = m.friction
    lines = [f"CoM map of {p.name}: {int(m.inside.sum())} centres of mass on a {m.n} x {m.n} grid over the convex "
             f"hull, mu = {mu}" + (f", tolerance {m.tolerance.outline:g}/{m.tolerance.com:g} {p.units}"
                                   if m.tolerance is not None else ", the drawing as exact")]
    lines.append(f"{'model':<11}{'at c':>26}{'best':>26}  {f'best centre of mass ({p.units})':<30}  lengths on the map")
    for name in m.models:
        here = m.current[name]
        b = m.best(name)
        L = m.length(name)
        counts = {}
        for v in L[m.inside]:
            key = "none" if math.isnan(v) else int(v)
            counts[key] = counts.get(key, 0) + 1
        spread = ", ".join(f"{k}: {v}" for k, v in sorted(counts.items(), key=lambda kv: (kv[0] == "none", kv[0])))
        where = "-" if b is None else (f"({b.com[0]:.4g}, {b.com[1]:.4g}), {b.distance:.3g} away"
                                       + ("" if b.margin_met else " (none has the margin)"))
        lines.append(f"{name:<11}{cell_text(here):>26}{'-' if b is None else cell_text(b.cell):>26}  "
                     f"{where:<30}  {spread}")
    lines.append(f"best: the nearest centre of mass with the shortest plan and a margin of at least "
                 f"{math.degrees(m.min_margin):g} deg (step and push-direction margins)")
    if m.loci:
        n_cone = sum(1 for line in m.loci if line.kind == "cone")
        lines.append(f"critical loci: {n_cone} lines where a cone line meets a vote-curve extremum, "
                     f"{len(m.loci) - n_cone} normals where the normal push's stable edges change")
    else:
        lines.append(f"critical loci: a curved outline; {len(m.topology_borders())} cell borders where the PSD "
                     "topology changes")
    return "\n".join(lines)


def _region_text(r, plan, path) -> str:
    p = r.part
    lines = [f"CoM region of the {plan.length}-{plan.feeder.nouns[0]} {plan.model} plan {path} "
             f"for {p.name}, mu = {plan.friction}:"]
    if not r.contains_current:
        lines.append(f"the plan does not orient the part at its centre of mass ({p.com[0]:.6g}, {p.com[1]:.6g}): "
                     "no region")
    else:
        lines.append(f"area {r.area:.4g} {p.units}^2 ({len(r.polygon)} vertices, star-shaped about the centre of "
                     f"mass ({p.com[0]:.6g}, {p.com[1]:.6g}))")
        lines.append(f"com_tolerance: the plan holds for every centre of mass within {r.com_tolerance:.4g} {p.units} "
                     "of the drawn one")
    lines.append(f"method: {r.method}")
    return "\n".join(lines)


def _cmd_com_map(args):
    from ..backends import check_dask
    from ..planning.feeder import check_min_margin
    from ..readwrite.report import write_atomic
    from ..studies.friction_sweep import check_count, sweep_models

    check_output(args.output, PICTURE_SUFFIXES, "-o")
    jobs = check_count(args.jobs, "--jobs", 1)
    if args.dask is not None and jobs > 1:
        raise ConfigError(f"--dask: expected either --jobs or --dask, got both (--jobs {jobs} --dask {args.dask})")
    if args.plan is not None:
        for flag, value in (("--grid", args.grid), ("--model", args.model), ("--mu", args.mu),
                            ("--tolerance", args.tolerance), ("--com-tolerance", args.com_tolerance)):
            if value is not None:
                raise ConfigError(f"{flag}: the plan file fixes the model and friction, and its region is of the "
                                  f"outline as drawn; expected no {flag} with --plan, got {flag} {value}")
        rays = check_count(args.rays, "--rays", 8)
    else:
        grid = _grid_count(args.grid)
        models = sweep_models(args.model or "both")
    min_margin = check_min_margin(args.min_margin, "--min-margin")
    if args.dask is not None:
        check_dask()
    pf, friction = load_part(args)
    if args.plan is not None:
        return _run_region(args, pf, rays, jobs)
    from ..studies.com_map import com_map

    tolerance = tolerance_for(args, pf)
    m = com_map(pf.part, friction, models=models, spec=pf.feeder, grid=grid, tolerance=tolerance,
                min_margin=min_margin, jobs=jobs, dask=args.dask, progress=args.progress)
    picture = None
    if args.output:       # rendered whole before anything is written
        from ..drawing.com_map import plot_com_map
        from ..drawing.save import figure_bytes
        picture = figure_bytes(plot_com_map(m), os.path.splitext(args.output)[1][1:].lower())
    if args.json:
        import json

        text = json.dumps(m.to_dict(), indent=2)
    else:
        text = _map_text(m)
    if picture is not None:
        write_atomic(args.output, picture)
        report_written(f"CoM map of {pf.part.name}", args.output)
    print(text)
    return 0


def _run_region(args, pf, rays, jobs):
    from ..readwrite.report import write_atomic
    from ..studies.com_map import com_region

    plan = _read_plan(args.plan, pf.part, pf.feeder.belt_width)
    r = com_region(pf.part, plan, rays=rays, jobs=jobs, dask=args.dask, progress=args.progress)
    picture = None
    if args.output:
        from ..drawing.com_map import plot_com_region
        from ..drawing.save import figure_bytes
        picture = figure_bytes(plot_com_region(r)["outline"].figure, os.path.splitext(args.output)[1][1:].lower())
    if args.json:
        d = {"part": pf.part.name, "units": pf.part.units,
             "plan": {"file": os.fspath(args.plan), "model": plan.model, "mu": plan.friction.to_json(),
                      "length": plan.length, "final_deg": math.degrees(plan.final)},
             "current": {"com": [float(v) for v in pf.part.com]}, "region": r.to_dict()}
        import json

        text = json.dumps(d, indent=2)
    else:
        text = _region_text(r, plan, args.plan)
    if picture is not None:
        write_atomic(args.output, picture)
        report_written(f"CoM region of {pf.part.name}", args.output)
    print(text)
    return 0


def register(sub) -> None:
    """Add ``com-map`` to the subparsers ``sub``."""
    import argparse

    s = add_part_command(sub, "com-map", "plan length and margin against the centre of mass; a plan's CoM region",
                         _cmd_com_map)
    s.add_argument("--mu", help="friction: a value or a range MIN:MAX (overrides the file)")
    s.add_argument("--model", help="push, conveyor, squeeze, push-grasp, both (push and conveyor, the default) or all")
    s.add_argument("--grid", metavar="N", help="grid points per side over the convex hull (default 30, 2 to 200)")
    s.add_argument("--jobs", "-j", type=int, default=1, help="worker processes (default 1)")
    s.add_argument("--dask", metavar="ADDRESS", help="run on a dask.distributed scheduler "
                   "(pip install 'feederplan[dask]')")
    s.add_argument("--min-margin", type=float, default=1.0, metavar="DEG",
                   help="smallest margin of the best centre of mass's plan in degrees (default 1)")
    add_tolerance_options(s)
    s.add_argument("--plan", metavar="PLAN", help="a plan file from 'feederplan solve -o': the region of centres "
                   "of mass it holds for, instead of the map")
    s.add_argument("--rays", type=int, default=72, help="ray directions of the region (default 72)")
    s.add_argument("--json", action="store_true", help="print the map (or region) as JSON")
    s.add_argument("-o", "--output", metavar="PICTURE", help="draw the map (or region) (.png, .svg, .pdf)")
    s.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar on stderr (default: when stderr is a terminal)")
