"""The ``feederplan simulate`` command: a plan checked on a rigid body in MuJoCo.

Reads the part file (and a plan file from ``solve -o``, or solves the part),
runs :func:`feederplan.sim.simulate_plan`, and prints a table (or JSON);
``--movie`` animates one run (:func:`feederplan.sim.write_movie`). The
MuJoCo set-up is described in docs/simulation.md.
"""

from __future__ import annotations

import os

import numpy as np

from ..errors import ConfigError
from ..planning.model import model_names
from .common import add_part_command, add_tolerance_options, check_output, load_part, report_written, tolerance_for

__all__ = ["register"]


def _cmd_simulate(args):
    from ..planning.solver import solve
    from ..readwrite.plan_file import plan_from_dict

    check_output(args.movie, (".gif", ".mp4"), "--movie")
    if args.starts < 1:
        raise ConfigError(f"--starts: expected a whole number >= 1, got {args.starts}")
    if args.jobs < 1:
        raise ConfigError(f"--jobs: expected a whole number >= 1, got {args.jobs}")
    from .. import sim

    sim.require_mujoco()
    pf, friction = load_part(args)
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
        plan = plan_from_dict(pf.part, data, where=args.plan, belt_width=pf.feeder.belt_width)
    else:
        spec = pf.feeder.with_model(args.model) if args.model else pf.feeder
        plan = solve(pf.part, friction, spec, where=f"{args.part}: feeder", tolerance=tolerance_for(args, pf))
    if plan.length == 0:
        raise ConfigError(f"{args.part}: nothing to orient within the tolerance: there is no plan to simulate")
    mus = friction.samples(3) if args.mu is not None else None
    report = sim.simulate_plan(pf.part, plan, starts=args.starts, mu=mus, seed=args.seed, jobs=args.jobs)
    if args.movie:
        sim.write_movie(pf.part, report.first_failure or report.runs[0], args.movie)
        report_written(f"movie of a {pf.part.name} run", args.movie)
    if args.json:
        import json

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


def register(sub) -> None:
    """Add ``simulate`` to the sub-parsers ``sub`` of the main parser."""
    s = add_part_command(sub, "simulate", "run a plan on a rigid body in MuJoCo (needs feederplan[sim])", _cmd_simulate)
    s.add_argument("--plan", help="plan file from 'solve -o' (default: solve the part first)")
    s.add_argument("--model", choices=model_names(), help="action model when solving")
    s.add_argument("--mu", help="fence friction: a value or a range MIN:MAX (overrides the file)")
    add_tolerance_options(s)
    s.add_argument("--starts", type=int, default=20, help="random initial orientations (default 20)")
    s.add_argument("--seed", type=int, default=0, help="seed of the initial orientations")
    s.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    s.add_argument("--movie", help="animate one run (.gif or .mp4): the first failing one, else the first")
    s.add_argument("--json", action="store_true")
