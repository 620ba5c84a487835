"""The command line: ``feederplan COMMAND part.yaml [options]``.

Thin by design: read the part file, call the public API, print or write
the result. Bad input gives a one-line error and exit code 2; "no plan
exists" gives exit code 1; nothing is written unless the whole result is.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from ..errors import ConfigError, FeederplanError, NoPlanError
from ..planning.feeder import MODELS

__all__ = ["main"]

PICTURE_SUFFIXES = (".png", ".svg", ".pdf")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, no traceback
        where = self.prog.split(" ", 1)[1] + ": " if " " in self.prog else ""
        self.exit(2, f"feederplan: error: {where}{message} (see --help)\n")


def _mu(text: str):
    """Parse --mu: '0.3', '0.2:0.4' or '0.2,0.4'."""
    from ..mechanics.friction import Friction

    parts = text.replace(",", ":").split(":")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise ConfigError(f"--mu: expected a number or a range MIN:MAX, got {text!r}") from None
    if len(vals) not in (1, 2) or not all(np.isfinite(vals)):
        raise ConfigError(f"--mu: expected a finite number or a range MIN:MAX, got {text!r}")
    if any(v < 0 for v in vals):
        raise ConfigError(f"--mu: expected friction >= 0, got {text!r}")
    if len(vals) == 2 and vals[0] > vals[1]:
        raise ConfigError(f"--mu: expected a range MIN:MAX with MIN <= MAX, got {text!r}")
    return Friction(*vals)


def _check_output(path, suffixes, flag):
    if path is None:
        return
    ext = os.path.splitext(path)[1].lower()
    if ext not in suffixes:
        raise ConfigError(f"{flag} {path}: expected a file ending in {', '.join(suffixes)}, got {ext or 'no suffix'!r}")
    if os.path.isdir(path):
        raise ConfigError(f"{flag} {path}: expected a file name, got a directory")
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        what = "is not a directory" if os.path.exists(d) else "does not exist"
        raise ConfigError(f"{flag} {path}: {d} {what}")


def _save_figure(fig, path):
    import io

    from ..readwrite.report import write_atomic

    buf = io.BytesIO()
    fig.savefig(buf, format=os.path.splitext(path)[1][1:].lower(), dpi=150, bbox_inches="tight")
    write_atomic(path, buf.getvalue())


def _load(args):
    from ..readwrite.config import load_part_file

    pf = load_part_file(args.part)
    friction = _mu(args.mu) if getattr(args, "mu", None) is not None else pf.friction
    return pf, friction


def _cmd_show(args):
    from ..mechanics.vote import vote_curve
    from ..readwrite.report import part_summary

    _check_output(args.output, PICTURE_SUFFIXES, "-o")
    pf, _ = _load(args)
    vote = vote_curve(pf.part)
    if args.output:
        from ..drawing import plotting
        ax = plotting.plot_part(pf.part)
        _save_figure(ax.figure, args.output)
    print(part_summary(pf.part, vote))
    if pf.note:
        print(f"read from {pf.note}")
    return 0


def _cmd_psd(args):
    from ..mechanics.psd import push_stability_diagram
    from ..mechanics.vote import vote_curve

    _check_output(args.output, PICTURE_SUFFIXES, "-o")
    if not 0.01 <= args.resolution <= 10:
        raise ConfigError(f"--resolution: expected degrees from 0.01 to 10, got {args.resolution:g}")
    pf, friction = _load(args)
    if friction.is_range:
        raise ConfigError(f"--mu: a PSD is drawn for one friction value, got the range {friction}")
    vote = vote_curve(pf.part)
    psd = push_stability_diagram(vote, friction.mu_lo, resolution=np.radians(args.resolution))
    from ..drawing import plotting
    ax = plotting.plot_psd(psd, vote)
    _save_figure(ax.figure, args.output)
    print(f"PSD of {pf.part.name} at mu = {friction.mu_lo:g}: {psd.shape[0]} x {psd.shape[1]} pixels "
          f"({args.resolution:g} deg) written to {args.output}")
    return 0


def _cmd_vote(args):
    from ..mechanics.vote import vote_curve

    _check_output(args.output, PICTURE_SUFFIXES, "-o")
    pf, friction = _load(args)
    from ..drawing import plotting
    ax = plotting.plot_vote_curve(vote_curve(pf.part), friction.mu_hi)
    _save_figure(ax.figure, args.output)
    print(f"vote transition curve of {pf.part.name} written to {args.output}")
    return 0


def _part_picture(args, plot_name: str, what: str):
    """Draw one picture of the part (``plotting.<plot_name>(part)``) to -o."""
    _check_output(args.output, PICTURE_SUFFIXES, "-o")
    pf, _ = _load(args)
    from ..drawing import plotting
    ax = getattr(plotting, plot_name)(pf.part)
    _save_figure(ax.figure, args.output)
    print(f"{what} of {pf.part.name} written to {args.output}")
    return 0


def _cmd_radius(args):
    return _part_picture(args, "plot_radius", "radius function")


def _cmd_diameter(args):
    return _part_picture(args, "plot_diameter", "diameter function")


def _cmd_epsd(args):
    from ..mechanics.critical import extended_psd
    from ..mechanics.vote import vote_curve

    _check_output(args.output, PICTURE_SUFFIXES, "-o")
    if not (np.isfinite(args.mu_max) and args.mu_max > 0):
        raise ConfigError(f"--mu-max: expected a number > 0, got {args.mu_max:g}")
    pf, _ = _load(args)
    vote = vote_curve(pf.part)
    e = extended_psd(vote, args.mu_max)
    from ..drawing import plotting
    if args.slices:
        mus = np.linspace(0, args.mu_max, 6)
        fig = plotting.plot_epsd_slices(e, vote, mus)
    else:
        fig = plotting.plot_epsd(e).figure
    _save_figure(fig, args.output)
    crit = ", ".join(f"{m:.6g}" for m in e.critical_mu) or "none"
    print(f"extended PSD of {pf.part.name} for mu in [0, {args.mu_max:g}] (critical mu: {crit}) "
          f"written to {args.output}")
    return 0


def _cmd_critical(args):
    from ..mechanics.vote import vote_curve
    from ..readwrite.report import critical_dict, critical_table

    pf, _ = _load(args)
    d = critical_dict(pf.part, vote_curve(pf.part))
    print(json.dumps(d, indent=2) if args.json else critical_table(d))
    return 0


def _cmd_stable(args):
    from ..mechanics.funnels import effective_direction, push_function
    from ..mechanics.vote import vote_curve
    from ..readwrite.report import stable_dict, stable_table

    if not (np.isfinite(args.delta) and 0 < args.delta < 180):
        raise ConfigError(f"--delta: expected a push direction strictly between 0 and 180 deg, got {args.delta:g}")
    pf, friction = _load(args)
    if friction.is_range:
        raise ConfigError(f"--mu: stable orientations are for one friction value, got the range {friction}")
    delta = np.radians(args.delta)
    tau = float(effective_direction(delta, friction.theta_lo))
    p = push_function(vote_curve(pf.part), tau)
    d = stable_dict(pf.part, p, friction.mu_lo, delta)
    print(json.dumps(d, indent=2) if args.json else stable_table(d))
    return 0


def _cmd_solve(args):
    from ..planning.plan import solve
    from ..readwrite.report import plan_json, plan_table, plan_yaml, write_atomic

    _check_output(args.plot, PICTURE_SUFFIXES, "--plot")
    _check_output(args.layout, PICTURE_SUFFIXES + (".dxf",), "--layout")
    _check_output(args.output, (".yaml", ".yml", ".json"), "-o")
    if args.starts < 1000:
        raise ConfigError(f"--starts: expected at least 1000 initial orientations, got {args.starts}")
    pf, friction = _load(args)
    spec = pf.feeder
    if args.model:
        spec = spec.with_model(args.model)
    if args.max_length is not None:
        from ..planning.feeder import MAX_LENGTH_LIMIT
        if not 1 <= args.max_length <= MAX_LENGTH_LIMIT:
            raise ConfigError(f"--max-length: expected a whole number from 1 to {MAX_LENGTH_LIMIT}, "
                              f"got {args.max_length}")
        from dataclasses import replace
        spec = replace(spec, max_length=args.max_length)
    resolution = None
    if args.resolution is not None:
        if args.planner != "bitmap":
            raise ConfigError("--resolution: the grid is the bitmap planner's (add --planner bitmap), "
                              f"got --planner {args.planner}")
        if not (np.isfinite(args.resolution) and 0.01 <= args.resolution <= 5):
            raise ConfigError(f"--resolution: expected degrees from 0.01 to 5, got {args.resolution:g}")
        resolution = np.radians(args.resolution)
    if args.min_margin is not None:
        if not (np.isfinite(args.min_margin) and 0 <= args.min_margin < 45):
            raise ConfigError(f"--min-margin: expected degrees from 0 to 45, got {args.min_margin:g}")
        from dataclasses import replace
        spec = replace(spec, min_margin=np.radians(args.min_margin))
    if args.layout and spec.model != "conveyor":
        raise ConfigError("--layout: a fence layout is drawn for conveyor plans, got model 'push' "
                          "(add --model conveyor)")
    plan = solve(pf.part, friction, spec, n_starts=args.starts, where=f"{args.part}: feeder",
                 planner=args.planner, resolution=resolution)
    hint = None
    if not args.json:
        from ..planning.plan import LONG_PLAN, SMALL_MARGIN, shorter_friction
        if plan.length >= LONG_PLAN or plan.margin < SMALL_MARGIN:
            hint = shorter_friction(plan)
    figures = []
    layout_dxf = args.layout if args.layout and args.layout.lower().endswith(".dxf") else None
    if layout_dxf:  # ezdxf only when a drawing is asked for; built before anything is written
        from ..readwrite.layout_dxf import layout_dxf_text
        layout_text = layout_dxf_text(plan)
    if args.plot or (args.layout and not layout_dxf):
        from ..drawing import plotting
        if args.plot:
            figures.append((plotting.plot_plan(plan), args.plot))
        if args.layout and not layout_dxf:
            figures.append((plotting.plot_layout(plan).figure, args.layout))
    if args.output:
        text = plan_json(plan) if args.output.endswith(".json") else plan_yaml(plan)
        write_atomic(args.output, text)
    if layout_dxf:
        write_atomic(layout_dxf, layout_text)
    for fig, path in figures:
        _save_figure(fig, path)
    print(plan_json(plan) if args.json else plan_table(plan, hint=hint))
    return 0


def _cmd_import(args):
    from ..readwrite.cad import CAD_SUFFIXES
    from ..readwrite.part_yaml import part_file_yaml
    from ..readwrite.report import write_atomic

    if os.path.splitext(args.part)[1].lower() not in CAD_SUFFIXES:
        raise ConfigError(f"{args.part}: expected a DXF or SVG drawing (.dxf, .svg), "
                          f"got {os.path.splitext(args.part)[1] or 'no suffix'!r}")
    _check_output(args.output, (".yaml", ".yml"), "-o")
    pf, _ = _load(args)
    text = part_file_yaml(pf)
    if args.output:
        write_atomic(args.output, text)
        print(f"part file of {pf.part.name} ({pf.note}) written to {args.output}")
    else:
        sys.stdout.write(text)
    return 0


def _cmd_simulate(args):
    from ..planning.plan import plan_from_dict, solve

    _check_output(args.movie, (".gif", ".mp4"), "--movie")
    if args.starts < 1:
        raise ConfigError(f"--starts: expected a whole number >= 1, got {args.starts}")
    if args.jobs < 1:
        raise ConfigError(f"--jobs: expected a whole number >= 1, got {args.jobs}")
    from ..sim import simulate as sim

    sim.require_mujoco()
    pf, friction = _load(args)
    if args.plan:
        import yaml

        from ..readwrite.config import _loader  # the same strict YAML reader as part files

        if not os.path.isfile(args.plan):
            raise ConfigError(f"{args.plan}: no such plan file")
        try:
            with open(args.plan, encoding="utf-8") as fh:
                data = yaml.load(fh, Loader=_loader())
        except (yaml.YAMLError, UnicodeDecodeError) as err:
            raise ConfigError(f"{args.plan}: expected a plan file (YAML or JSON), got unreadable "
                              f"text ({str(err).splitlines()[0]})") from None
        plan = plan_from_dict(pf.part, data, where=args.plan, belt_width=pf.feeder.belt_width)
    else:
        spec = pf.feeder.with_model(args.model) if args.model else pf.feeder
        plan = solve(pf.part, friction, spec, where=f"{args.part}: feeder")
    mus = friction.samples(3) if args.mu is not None else None
    report = sim.simulate_plan(pf.part, plan, starts=args.starts, mu=mus, seed=args.seed, jobs=args.jobs)
    if args.movie:
        i = next((k for k, r in enumerate(report.runs) if not r.matched), 0)
        sim.write_movie(pf.part, report.runs[i], args.movie)
    if args.json:
        d = report.to_dict()
        d["plan"] = plan.to_dict()
        print(json.dumps(d, indent=2))
    else:
        print(_simulation_table(plan, report))
    return 0


def _simulation_table(plan, report) -> str:
    def deg(x):
        return np.round(np.degrees(x), 2) % 360.0 if np.isfinite(x) else float("nan")

    lines = [f"MuJoCo check of the {plan.length}-step {plan.model} plan for {plan.part.name} "
             f"(plan verified on paper: {plan.verification.success_fraction:.2%}):"]
    lines.append(f"{'start':>8} {'mu':>6} {'final':>9} {'predicted':>9} {'error':>7}  result   "
                 "per step: measured / predicted (deg)")
    for r in report.runs:
        steps = "  ".join(f"{deg(s.measured):.1f}/{deg(s.predicted):.1f}" for s in r.steps)
        lines.append(f"{deg(r.phi0):8.2f} {r.mu:6.3g} {deg(r.final):9.2f} {deg(r.predicted):9.2f} "
                     f"{np.degrees(r.error):7.2f}  {'ok  ' if r.matched else 'FAIL'}     {steps}")
    lines.append(f"{report.successes}/{report.starts} starts ended in the plan's final orientation "
                 f"({report.success_fraction:.0%}); {report.disagreements} step(s) disagreed with the rules; "
                 f"{report.cpu_time:.1f} s CPU")
    return "\n".join(lines)


def _parser(sweep: bool = False) -> argparse.ArgumentParser:
    p = _Parser(prog="feederplan", description="Sensorless part-orienting plans from push-stability diagrams.")
    p.add_argument("--version", action="version", version="feederplan 0.1.0")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def cmd(name, help, func):
        s = sub.add_parser(name, help=help, description=help)
        s.add_argument("part", help="part file (YAML), or a DXF or SVG drawing of the part")
        s.set_defaults(func=func)
        return s

    s = cmd("show", "describe a part; draw it with -o", _cmd_show)
    s.add_argument("-o", "--output", help="picture file (.png, .svg, .pdf)")
    s = cmd("psd", "draw the push-stability diagram", _cmd_psd)
    s.add_argument("--mu", help="friction coefficient (overrides the file)")
    s.add_argument("--resolution", type=float, default=0.5, help="pixel size in degrees (default 0.5)")
    s.add_argument("-o", "--output", required=True, help="picture file (.png, .svg, .pdf)")
    s = cmd("vote", "draw the vote transition curve with the friction-cone lines", _cmd_vote)
    s.add_argument("--mu", help="friction coefficient (overrides the file)")
    s.add_argument("-o", "--output", required=True, help="picture file")
    s = cmd("radius", "draw the radius function", _cmd_radius)
    s.add_argument("-o", "--output", required=True, help="picture file")
    s = cmd("diameter", "draw the diameter function and the squeeze function (parallel jaws)", _cmd_diameter)
    s.add_argument("-o", "--output", required=True, help="picture file")
    s = cmd("epsd", "draw the extended PSD over friction", _cmd_epsd)
    s.add_argument("--mu-max", type=float, default=2.5, help="top of the friction axis (default 2.5)")
    s.add_argument("--slices", action="store_true", help="a stack of PSD slices instead of the 3-D view")
    s.add_argument("-o", "--output", required=True, help="picture file")
    s = cmd("critical", "critical friction values and what pushes can do between them", _cmd_critical)
    s.add_argument("--json", action="store_true")
    s = cmd("stable", "stable orientations and funnels of one push", _cmd_stable)
    s.add_argument("--mu", help="friction coefficient (overrides the file)")
    s.add_argument("--delta", type=float, required=True, help="push direction in degrees (0..180)")
    s.add_argument("--json", action="store_true")
    s = cmd("solve", "shortest verified orienting plan", _cmd_solve)
    s.add_argument("--mu", help="friction: a value or a range MIN:MAX (overrides the file)")
    s.add_argument("--model", choices=MODELS, help="action model (overrides the file)")
    s.add_argument("--max-length", type=int, help="longest plan wanted (default: no limit, the shortest is found)")
    s.add_argument("--planner", choices=("arcs", "bitmap"), default="arcs",
                   help="exact arc planner (default), or the seed paper's bitmap planner as a cross-check")
    s.add_argument("--resolution", type=float, metavar="DEG",
                   help="grid cell of the bitmap planner in degrees (default 0.5)")
    s.add_argument("--min-margin", type=float, metavar="DEG",
                   help="keep every step at least DEG from a funnel boundary (may lengthen the plan)")
    s.add_argument("--starts", type=int, default=10_000, help="initial orientations verified (default 10000)")
    s.add_argument("--json", action="store_true", help="print the plan as JSON")
    s.add_argument("-o", "--output", help="write the plan (.yaml or .json)")
    s.add_argument("--plot", help="draw the plan trace (.png, .svg, .pdf)")
    s.add_argument("--layout", help="draw the conveyor's fences to scale (.png, .svg, .pdf; .dxf: a drawing "
                   "for the workshop)")
    s = cmd("import", "write the part file (YAML) of a DXF or SVG drawing, to edit", _cmd_import)
    s.add_argument("-o", "--output", help="part file to write (.yaml); default: print it")
    s = cmd("simulate", "run a plan on a rigid body in MuJoCo (needs feederplan[sim])", _cmd_simulate)
    s.add_argument("--plan", help="plan file from 'solve -o' (default: solve the part first)")
    s.add_argument("--model", choices=MODELS, help="action model when solving")
    s.add_argument("--mu", help="fence friction: a value or a range MIN:MAX (overrides the file)")
    s.add_argument("--starts", type=int, default=20, help="random initial orientations (default 20)")
    s.add_argument("--seed", type=int, default=0, help="seed of the initial orientations")
    s.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    s.add_argument("--movie", help="animate one run (.gif or .mp4): the first failing one, else the first")
    s.add_argument("--json", action="store_true")
    help_ = "plan length, margin and stability across a friction grid; a recommended fence friction"
    s = sub.add_parser("sweep", help=help_, description=help_)
    if sweep:   # its module is imported only when it is the command
        from ..studies import sweep as sw
        sw.add_arguments(s)
        s.set_defaults(func=sw.run)
    else:
        s.add_argument("parts", nargs="+", metavar="part")
    return p


def main(argv=None) -> int:
    """Run the command line; returns the exit code."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = _parser(sweep="sweep" in argv)
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help, --version, usage errors
        return int(exc.code or 0)
    try:
        return args.func(args)
    except NoPlanError as err:
        print(f"feederplan: no plan: {err}", file=sys.stderr)
        return 1
    except FeederplanError as err:
        print(f"feederplan: error: {err}", file=sys.stderr)
        return 2
    except ImportError as err:  # a picture asked for without matplotlib
        if "matplotlib" in str(err):
            print("feederplan: error: pictures need matplotlib: pip install 'feederplan[plot]'", file=sys.stderr)
            return 2
        raise
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
