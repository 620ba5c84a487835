"""The ``feederplan simulate`` command: a plan checked on a rigid body in MuJoCo.

Reads the part file (and a plan file from ``solve -o``, or solves the part),
runs :func:`feederplan.sim.simulate_plan`, and prints a table (or JSON);
``--movie`` animates one run (:func:`feederplan.sim.write_movie`). With
``--belt`` a conveyor design runs whole on the belt rig instead
(:func:`feederplan.sim.belt.simulate_belt`: every fence as the layout draws
it, one simulation per start), on worker processes (``--jobs``) or a dask
cluster (``--dask``). The MuJoCo set-up is described in docs/simulation.md.
"""

from __future__ import annotations

import os

import numpy as np

from ..errors import ConfigError
from ..planning.model import model_names
from .common import (
    add_part_command,
    add_tails_option,
    add_tolerance_options,
    check_output,
    load_part,
    report_written,
    tails_for,
    tolerance_for,
)

__all__ = ["register"]


def _cmd_simulate(args):
    from ..planning.solver import solve
    from ..readwrite.plan_file import plan_from_dict

    check_output(args.movie, (".gif", ".mp4"), "--movie")
    if args.starts < 1:
        raise ConfigError(f"--starts: expected a whole number >= 1, got {args.starts}")
    if args.jobs < 1:
        raise ConfigError(f"--jobs: expected a whole number >= 1, got {args.jobs}")
    _check_belt_flags(args)
    from .. import sim

    pf, friction = load_part(args)       # the part and its plan checked before MuJoCo is asked for
    if args.plan:
        import yaml

        from ..readwrite.config import strict_loader  # the same strict YAML reader as part files

        if not os.path.isfile(args.plan):
            raise ConfigError(f"{args.plan}: no such plan file")
        try:
            with open(args.plan, encoding="utf-8") as fh:
                data = yaml.load(fh, Loader=strict_loader())
        except (yaml.YAMLError, UnicodeDecodeError) as err:
            raise ConfigError(f"{args.plan}: expected a plan file (YAML or JSON), got unreadable "
                              f"text ({str(err).splitlines()[0]})") from None
        plan = plan_from_dict(pf.part, data, where=args.plan, belt_width=pf.feeder.belt_width, part_file=args.part)
        sim.require_mujoco()
    else:
        sim.require_mujoco()
        spec = pf.feeder.with_model(args.model) if args.model else pf.feeder
        spec = tails_for(args, spec)
        if args.belt:
            _check_belt_model(spec.model, f"{args.part}: feeder.model")
        plan = solve(pf.part, friction, spec, where=f"{args.part}: feeder", tolerance=tolerance_for(args, pf))
    if plan.length == 0:
        raise ConfigError(f"{args.part}: nothing to orient within the tolerance: there is no plan to simulate")
    if args.belt:
        return _belt(args, pf, plan, friction)
    mus = friction.samples(3) if args.mu is not None else None
    report = sim.simulate_plan(pf.part, plan, starts=args.starts, mu=mus, seed=args.seed, jobs=args.jobs)
    if args.movie:
        sim.write_movie(pf.part, report.first_failure or report.runs[0], args.movie)
        report_written(f"movie of a {pf.part.name} run", args.movie)
    return _print_report(args, plan, report, _simulation_table)


def _check_belt_flags(args) -> None:
    """The belt rig's flags, checked before anything is solved or simulated."""
    from ..planning.model import feeder_model
    from ..planning.registry import CONVEYOR

    belt_only = [flag for flag, given in (("--belt-speed", args.belt_speed is not None),
                                          ("--dask", args.dask is not None)) if given]
    if not args.belt:
        if belt_only:
            raise ConfigError(f"{belt_only[0]}: expected it with --belt (the belt rig), got it without")
        return
    if args.model is not None and feeder_model(args.model) is not CONVEYOR:
        raise ConfigError(f"--belt: expected the conveyor model (the belt rig runs conveyor designs), "
                          f"got --model {args.model}")
    if args.belt_speed is not None and not (args.belt_speed > 0 and np.isfinite(args.belt_speed)):
        raise ConfigError(f"--belt-speed: expected a belt speed > 0 m/s, got {args.belt_speed:g}")
    if args.dask is not None and args.jobs > 1:
        raise ConfigError(f"--dask: expected either --jobs or --dask, got both (--jobs {args.jobs} --dask {args.dask})")
    if args.dask is not None:
        from ..backends import check_dask

        check_dask()


def _print_report(args, plan, report, table) -> int:
    """Print a simulation report: its JSON with the plan (``--json``), else ``table(plan, report)``."""
    if args.json:
        import json

        d = report.to_dict()
        d["plan"] = plan.to_dict()
        print(json.dumps(d, indent=2))
    else:
        print(table(plan, report))
    return 0


def _check_belt_model(model: str, where: str) -> None:
    from ..planning.model import feeder_model
    from ..planning.registry import CONVEYOR

    if feeder_model(model) is not CONVEYOR:
        raise ConfigError(f"--belt: expected the conveyor model (the belt rig runs conveyor fences), "
                          f"got {model!r} from {where}; add --model conveyor")


def _belt(args, pf, plan, friction) -> int:
    """``simulate --belt``: the whole design on the belt rig."""
    from ..sim import belt, movie

    _check_belt_model(plan.model, args.plan or f"{args.part}: feeder.model")
    mus = friction.samples(3) if args.mu is not None else None
    speed = belt.BELT_SPEED if args.belt_speed is None else float(args.belt_speed)
    report = belt.simulate_belt(pf.part, plan, starts=args.starts, mu=mus, seed=args.seed, speed=speed,
                                jobs=args.jobs, dask=args.dask, keep_poses=bool(args.movie))
    if args.movie:
        movie.write_belt_movie(pf.part, plan, report.first_failure or report.runs[0], args.movie)
        report_written(f"movie of a {pf.part.name} belt run", args.movie)
    return _print_report(args, plan, report, _belt_table)


def _belt_table(plan, report) -> str:
    """The belt rig's text report: one line per start, then per fence, then the exit."""
    def deg(x):
        return f"{np.degrees(x) % 360.0:6.1f}" if np.isfinite(x) else "     -"

    units = report.units
    lines = [f"MuJoCo belt rig: the {plan.length}-fence conveyor design for {plan.part.name}, belt "
             f"{report.belt_width:g} {units} wide at {report.speed:g} m/s "
             f"(plan verified on paper: {plan.verification.success_fraction:.2%}):"]
    lines.append(f"{'start':>7} {'y':>7} {'mu':>5} {'final':>6} {'error':>6}  result  "
                 "per fence: at tip / departure (deg)")
    for r in report.runs:
        fences = "  ".join(f"{deg(f.at_tip).strip()}/{np.degrees(f.departure):+.1f}" if f.touched else "missed"
                           for f in r.fences)
        err = f"{np.degrees(r.error):6.2f}" if np.isfinite(r.error) else "     -"
        lines.append(f"{deg(r.start_orientation)} {r.start_y:7.2f} {r.mu:5.3g} {deg(r.final)} {err}  "
                     f"{'ok  ' if r.matched else 'FAIL'}    {fences}")
    lines.append(f"{'fence':>7} {'side':>6} {'beta':>6} {'departure median':>17} {'max':>6} {'finished':>9}")
    for i, st in enumerate(plan.steps):
        dep = np.degrees(report.departure(i))
        med = f"{np.median(dep):17.1f}" if len(dep) else f"{'-':>17}"
        mx = f"{dep.max():6.1f}" if len(dep) else f"{'-':>6}"
        lines.append(f"{i + 1:7d} {st.side:>6} {np.degrees(st.beta):6.2f} {med} {mx} "
                     f"{report.finished_fraction(i):9.0%}")
    dev = np.degrees(report.exit_deviation())
    ys = np.array([r.exit_y for r in report.runs if r.exited])
    if len(dev):
        lines.append(f"exit ({len(dev)}/{report.starts} starts): world orientation "
                     f"{np.degrees(report.planned_exit):.1f} deg planned, {np.median(dev):+.1f} deg median "
                     f"(spread {np.ptp(dev):.1f} deg); lateral y {np.median(ys):.2f} {units} median "
                     f"(from {ys.min():.2f} to {ys.max():.2f})")
    else:
        lines.append(f"exit: no start left the belt past the last fence (0/{report.starts})")
    lines.append(f"{report.successes}/{report.starts} starts ended in the plan's final orientation at the last "
                 f"fence's tip ({report.success_fraction:.0%}); {report.cpu_time:.1f} s CPU "
                 f"({report.cpu_per_start:.2f} s per start)")
    return "\n".join(lines)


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


def register(sub) -> None:
    """Add ``simulate`` to the sub-parsers ``sub`` of the main parser."""
    s = add_part_command(sub, "simulate", "run a plan on a rigid body in MuJoCo (needs feederplan[sim])", _cmd_simulate)
    s.add_argument("--plan", help="plan file from 'solve -o' (default: solve the part first)")
    s.add_argument("--model", choices=model_names(), help="action model when solving")
    add_tails_option(s, "when solving a conveyor: fences with curved tails (--no-tails: straight; "
                        "default: tails where a design with them exists)")
    s.add_argument("--mu", help="fence friction: a value or a range MIN:MAX (overrides the file)")
    add_tolerance_options(s)
    s.add_argument("--starts", type=int, default=20, help="random initial orientations (default 20)")
    s.add_argument("--seed", type=int, default=0, help="seed of the initial orientations")
    s.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    s.add_argument("--dask", metavar="ADDRESS", help="with --belt: run the starts on a dask.distributed "
                   "scheduler (pip install 'feederplan[dask]')")
    s.add_argument("--belt", action="store_true", help="run the whole conveyor design on the belt rig "
                   "(every fence as --layout draws it, one simulation per start)")
    s.add_argument("--belt-speed", type=float, metavar="V", help="with --belt: belt speed in m/s "
                   "(default 0.05)")
    s.add_argument("--movie", help="animate one run (.gif or .mp4): the first failing one, else the first")
    s.add_argument("--json", action="store_true")
