"""``feederplan sweep``: the arguments, and the command that reads, sweeps and writes.

:func:`add_arguments` adds the options to the ``sweep`` subparser of
:mod:`feederplan.cli.main`; :func:`run` checks them, reads the part files
(:func:`feederplan.readwrite.config.load_part_file`), calls
:func:`feederplan.studies.sweep`, and prints or writes the result with
:mod:`feederplan.readwrite.sweep_report` and :mod:`feederplan.drawing.htmlreport`.
No computation here.

Examples
--------
>>> import argparse
>>> p = argparse.ArgumentParser(prog="feederplan sweep")
>>> add_arguments(p)
>>> a = p.parse_args(["part.yaml", "--mu", "0:1:0.1", "-j", "2"])
>>> a.parts, a.mu, a.model, a.jobs, a.starts
(['part.yaml'], '0:1:0.1', 'both', 2, 10000)
"""

from __future__ import annotations

import math
import os
import sys

from ..backends import check_dask
from ..errors import ConfigError
from ..planning.feeder import check_min_margin
from ..readwrite.config import load_part_file
from ..readwrite.report import write_atomic
from ..readwrite.sweep_report import sweep_csv, sweep_json, sweep_table
from ..studies import DEFAULT_MU_GRID, DEFAULT_MU_STEP, DEFAULT_STARTS, MIN_MARGIN, parse_mu_grid, sweep
from ..studies.friction_sweep import check_count, sweep_models
from .common import PICTURE_SUFFIXES, check_output, report_written

__all__ = ["add_arguments", "run"]

def add_arguments(parser) -> None:
    """Add the ``sweep`` options to an argparse parser (see :func:`run`)."""
    import argparse

    parser.add_argument("parts", nargs="+", metavar="part", help="part files (YAML); several make a catalogue")
    parser.add_argument("--mu", default=DEFAULT_MU_GRID,
                        help=f"friction grid LO:HI:STEP, or LO:HI in steps of {DEFAULT_MU_STEP} "
                             f"(default {DEFAULT_MU_GRID})")
    parser.add_argument("--model", default="both",
                        help="push, conveyor, squeeze, push-grasp, both (push and conveyor, the default) or all")
    parser.add_argument("--jobs", "-j", type=int, default=1, help="worker processes (default 1)")
    parser.add_argument("--starts", type=int, default=DEFAULT_STARTS,
                        help=f"initial orientations verified per friction value (default {DEFAULT_STARTS})")
    parser.add_argument("--tolerance", type=float, metavar="LENGTH",
                        help="how far each vertex of a real part may lie from the drawing, in each part's units "
                        "(overrides the files; default 1e-3 of each part's size); 0 without --com-tolerance takes "
                        "the drawings as exact (both tolerances 0). With the centre of mass's, below the distance "
                        "from the centre of mass to the nearest hull edge")
    parser.add_argument("--com-tolerance", type=float, metavar="LENGTH",
                        help="how far the real centre of mass may lie from the drawn one (overrides the files; "
                        "default 1e-3 of each part's size, 0 with --tolerance 0)")
    parser.add_argument("--min-margin", type=float, default=math.degrees(MIN_MARGIN), metavar="DEG",
                        help="smallest margin of a recommended plan in degrees "
                        f"(default {math.degrees(MIN_MARGIN):g})")
    parser.add_argument("--json", action="store_true", help="print the sweep as JSON")
    parser.add_argument("--csv", metavar="FILE", help="write the rows as CSV")
    parser.add_argument("-o", "--output", metavar="DIR", help="write an HTML report per part and an index")
    parser.add_argument("--plot", metavar="FILE", help="plan length against mu and the extended PSD "
                        "(.png, .svg, .pdf)")
    parser.add_argument("--dask", metavar="ADDRESS", help="run on a dask.distributed scheduler "
                        "(pip install 'feederplan[dask]')")
    parser.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                        help="progress bar on stderr (default: when stderr is a terminal)")




def _check_dir(path, flag):
    if path is None:
        return
    path = os.fspath(path)
    if os.path.exists(path) and not os.path.isdir(path):
        raise ConfigError(f"{flag} {path}: expected a directory, got a file")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise ConfigError(f"{flag} {path}: the directory {parent} does not exist")


def run(args) -> int:
    """Run ``feederplan sweep`` from parsed arguments; returns the exit code (0).

    ``args`` has ``parts`` (paths), ``mu`` (``"LO:HI:STEP"``), ``model``
    (``"push"``, ``"conveyor"`` or ``"both"``), ``jobs``, ``json``, ``csv``,
    ``output``, ``plot`` and ``dask``; ``starts`` and ``progress`` are
    optional. Outputs are rendered completely before any is written, and
    each is written atomically.

    Raises
    ------
    ConfigError
        One line, naming the flag (``--mu``, ``--model``, ``--jobs``,
        ``--starts``, ``--csv``, ``--plot``, ``-o``, ``--dask``) or the part file.
    """
    mu_text = getattr(args, "mu", None) or DEFAULT_MU_GRID
    grid = parse_mu_grid(mu_text)
    models = sweep_models(getattr(args, "model", None) or "both")
    jobs = check_count(getattr(args, "jobs", 1), "--jobs", 1)
    starts = check_count(getattr(args, "starts", DEFAULT_STARTS), "--starts", 1000)
    mm = getattr(args, "min_margin", None)
    min_margin = check_min_margin(math.degrees(MIN_MARGIN) if mm is None else mm, "--min-margin")
    csv_path = getattr(args, "csv", None)
    plot_path = getattr(args, "plot", None)
    out_dir = getattr(args, "output", None)
    address = getattr(args, "dask", None)
    check_output(csv_path, None, "--csv")
    check_output(plot_path, PICTURE_SUFFIXES, "--plot")
    _check_dir(out_dir, "-o")
    if address is not None:
        check_dask()
    parts = list(getattr(args, "parts", None) or [])
    if not parts:
        raise ConfigError("parts: expected at least one part file, got none")
    part_files = [load_part_file(p) for p in parts]
    o, c = getattr(args, "tolerance", None), getattr(args, "com_tolerance", None)
    if o is not None or c is not None:       # the command line's tolerance for every part file
        from dataclasses import replace

        from ..geometry.tolerance import check_tolerance
        o = None if o is None else check_tolerance(o, "--tolerance")
        c = None if c is None else check_tolerance(c, "--com-tolerance")
        classes = [pf.tolerance_class(o, c) for pf in part_files]     # --tolerance 0 alone: the drawings as exact
        part_files = [replace(pf, tolerance=(t.outline, t.com)) for pf, t in zip(part_files, classes)]
    res = sweep(part_files, grid, models=models, jobs=jobs, n_starts=starts, min_margin=min_margin,
                dask=address,
                progress=getattr(args, "progress", None), grid_text=mu_text, tolerance="file")
    for path, message, bug in res.skipped:       # one line each; the other parts are swept
        what = "internal error (a bug in feederplan; please report it)" if bug else "error"
        message = message.removeprefix(f"{path}: ")
        print(f"feederplan: warning: sweep: {path}: skipped, {what}: {message}", file=sys.stderr)
    # render everything first: nothing is written unless all of it is ready
    plot_bytes = None
    if plot_path:
        from ..drawing.save import figure_bytes
        from ..drawing.sweep import plot_sweep
        plot_bytes = figure_bytes(plot_sweep(res), os.path.splitext(plot_path)[1][1:].lower())
    pages = None
    if out_dir:
        from ..drawing.htmlreport import render_report
        from ..studies.com_map import sweep_knobs
        pages = render_report(res, sweep_knobs(res, jobs=jobs, dask=address))
    csv_text = sweep_csv(res) if csv_path else None
    if csv_text is not None:
        write_atomic(csv_path, csv_text)
        report_written("sweep rows (CSV)", csv_path)
    if plot_bytes is not None:
        write_atomic(plot_path, plot_bytes)
        report_written("sweep picture", plot_path)
    if pages is not None:
        from ..drawing.htmlreport import write_pages
        write_pages(pages, out_dir)
        report_written(f"HTML report ({len(pages)} pages)", out_dir)
    print(sweep_json(res) if getattr(args, "json", False) else sweep_table(res))
    return 0
