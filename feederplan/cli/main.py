"""The command line: ``feederplan COMMAND part.yaml [options]``.

Thin by design: read the part file, call the public API, print or write
the result. Bad input gives a one-line error and exit code 2; "no plan
exists" gives exit code 1; nothing is written unless the whole result is.
Each command lives in its own module of :mod:`feederplan.cli`, with a
``register(sub)`` that adds its arguments; this module puts them together.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from ..errors import ConfigError, FeederplanError, NoPlanError
from ..planning.feeder import MODELS
from . import import_cad, pictures, solve, tables
from .common import _check_output, _load, add_part_command

__all__ = ["main"]

class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, no traceback
        where = self.prog.split(" ", 1)[1] + ": " if " " in self.prog else ""
        self.exit(2, f"feederplan: error: {where}{message} (see --help)\n")


def _cmd_simulate(args):
    from ..planning.plan import plan_from_dict, solve

    _check_output(args.movie, (".gif", ".mp4"), "--movie")
    if args.starts < 1:
        raise ConfigError(f"--starts: expected a whole number >= 1, got {args.starts}")
    if args.jobs < 1:
        raise ConfigError(f"--jobs: expected a whole number >= 1, got {args.jobs}")
    from .. import sim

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

    for module in (pictures, tables, solve, import_cad):
        module.register(sub)
    s = add_part_command(sub, "simulate", "run a plan on a rigid body in MuJoCo (needs feederplan[sim])", _cmd_simulate)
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
