"""Friction sweeps: plans, stable orientations and a robust recommendation over a grid of mu.

:func:`sweep` takes one part or a catalogue of parts and a grid of fence
friction values and, at every grid mu,

* solves the shortest plan for each action model
  (:func:`feederplan.planning.plan.solve` with ``Friction(mu)``; a
  :class:`~feederplan.errors.NoPlanError` gives length None and its reason),
* counts the stable orientations of the normal push (tau = 90 deg) and of
  the pushes on the friction-cone lines (tau = 90 -+ theta), over the whole
  circle of orientations (not modulo the part's symmetry),
* says whether a push rolls the part (a cone-line push with no stable
  orientation, docs/mechanics.md "No sink"),
* places mu among the part's exact critical friction values
  (:func:`feederplan.mechanics.critical.critical_mu`): the open interval between two
  neighbouring critical values, or ``[c, c]`` when mu *is* one.

It then recommends, per part and model, the friction interval over which ONE
plan (one fence design, one push sequence) works for every mu in it:
shortest length first, then the widest interval (in mu), then the largest
margin. The plan is solved for the range, ``Friction(mu_i, mu_j)`` (robust
over it by construction, verified at 21 mu values), and re-verified at EVERY
grid mu inside its interval (:func:`feederplan.studies.recommendation.recommend`,
whose module describes the search).

The parts are :class:`~feederplan.geometry.part.Part` objects or loaded part
files (:class:`~feederplan.readwrite.config.PartFile`, from
``feederplan.load_part_file(path)``): this module reads no file and writes
none. The results are :mod:`feederplan.studies.results`; their text, CSV
and JSON are :mod:`feederplan.readwrite.sweep_report`, their pictures and
HTML pages :mod:`feederplan.drawing.htmlreport`.

Conveyor fences and jamming
---------------------------
A fence steeper than 90 deg - theta jams the part. Where the part file's
``feeder.beta_deg`` reaches that angle at some grid mu, the sweep keeps the
fences it allows that do not jam (cuts the range to 90 - theta - 2 deg, the
library's default margin) and says so in the row's ``conveyor_note``; where
no allowed fence lets the part slide, the conveyor has no plan at that mu.
The part file's other feeder settings (push directions, alternation, belt
width, longest plan) are used as given.

Parallel and distributed runs
-----------------------------
``jobs > 1`` spreads the work over a :class:`concurrent.futures.ProcessPoolExecutor`
(forked workers, or a fork server when this process runs threads); ``dask=ADDRESS`` sends it to an existing
``dask.distributed`` scheduler (the optional extra ``feederplan[dask]``), see
:mod:`feederplan.studies.backends`.
Results are ordered by (part, mu, model) and do not depend on how they were
computed: the JSON of a sweep is the same for any ``jobs``.

References
----------
.. [1] "Qualitative Transitions in Object Reorienting Behaviour, Part 1: The Effects of
   Varying Friction", sections 3.2-3.3 (the extended PSD, critical friction).
.. [2] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10, 1993.

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")
>>> res = sweep([rect], "0:1:0.25", models=("push",), n_starts=1000)
>>> [(r.mu, r.length("push")) for r in res.rows]
[(0.0, 2), (0.25, 2), (0.5, 2), (0.75, 1), (1.0, 1)]
>>> rec = res.recommendation("rect", "push")
>>> rec.interval, rec.length, rec.limited_by, rec.reverified_ok
((0.0, 1.0), 2, ('range', 'range'), True)

A part file's feeder settings are used (any object with ``.part``,
``.feeder`` and ``.path``, such as the PartFile of
``feederplan.load_part_file(path)``); a path is not read here:

>>> from types import SimpleNamespace
>>> pf = SimpleNamespace(part=rect, feeder=FeederSpec("conveyor", beta_range=tuple(np.radians([40, 60]))),
...                      path="r.yaml")
>>> res = sweep([pf], "0:1.2:1.2", models="conveyor", n_starts=1000, recommend_plans=False)
>>> [(r.mu, r.length("conveyor")) for r in res.rows]       # the fences jam at mu = 1.2
[(0.0, 2), (1.2, None)]
>>> sweep(["rect.yaml"], "0.7")
Traceback (most recent call last):
...
feederplan.errors.ConfigError: parts[0]: expected a Part or a loaded part file (load_part_file(path)), got 'rect.yaml'
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..backends import Progress, backend_for, run_all
from ..errors import ConfigError, FeederplanError, InternalError
from ..geometry.part import Part
from ..mechanics.critical import critical_mu
from ..planning.feeder import FeederSpec
from ..planning.model import model_names
from .grid import DEFAULT_MU_GRID, _grid
from .recommendation import MIN_MARGIN, _recommend_task
from .results import PartSweep, SweepResult
from .solving import DEFAULT_STARTS, _grid_chunk, _vote

__all__ = ["GRID_TASKS_PER_WORKER", "sweep", "sweep_models", "model_choices", "check_count"]

#: Grid tasks per worker, over all parts. Fewer, longer tasks keep each part's push functions and
#: step maps in one worker's caches (neighbouring friction values share most of them); more tasks
#: balance the workers better. A part's grid is split only when there are fewer parts than tasks.
GRID_TASKS_PER_WORKER = 2

def model_choices() -> dict:
    """What ``--model`` of a sweep accepts: each model, ``"both"`` (push and conveyor) and ``"all"``."""
    names = model_names()
    return {**{m: (m,) for m in names}, "both": ("push", "conveyor"), "all": names}


@dataclass(frozen=True)
class _PartInput:
    """One part to sweep, with its feeder settings and the file it came from ("" if none)."""

    part: Part
    feeder: FeederSpec
    path: str = ""
    tolerance: object = None


def _as_part_files(parts, tolerance=None) -> list:
    """The parts to sweep: a Part (default feeder settings) or an object that carries one.

    An object with a ``.part`` (a :class:`~feederplan.readwrite.config.PartFile`) gives its
    ``.feeder`` (default: :class:`FeederSpec`'s) and ``.path`` (default: the part's source).
    Paths are not read here: the caller loads them (``feederplan.load_part_file``).
    """
    out = []
    for k, p in enumerate(parts):
        if isinstance(p, Part):
            out.append(_PartInput(part=p, feeder=FeederSpec(), path=p.source or ""))
            continue
        part = getattr(p, "part", None)
        if not isinstance(part, Part):
            got = repr(os.fspath(p)) if isinstance(p, (str, os.PathLike)) else f"{p!r:.60} ({type(p).__name__})"
            raise ConfigError(f"parts[{k}]: expected a Part or a loaded part file (load_part_file(path)), "
                              f"got {got}")
        feeder = getattr(p, "feeder", None)
        if feeder is None:
            feeder = FeederSpec()
        elif not isinstance(feeder, FeederSpec):
            raise ConfigError(f"parts[{k}].feeder: expected a FeederSpec, got {type(feeder).__name__}")
        path = getattr(p, "path", None)
        cls = getattr(p, "tolerance_class", None)
        own = cls() if tolerance == "file" and callable(cls) else None
        out.append(_PartInput(part=part, feeder=feeder, tolerance=tolerance if not isinstance(tolerance, str) else own,
                              path=(part.source or "") if path is None else os.fspath(path)))
    return out


def _labels(pfs):
    names = [pf.part.name for pf in pfs]
    labels = []
    for pf, name in zip(pfs, names):
        label = name if names.count(name) == 1 else f"{name} ({pf.path})"
        if label in labels:
            raise ConfigError(f"parts: the part {label!r} is given twice")
        labels.append(label)
    return labels


def sweep_models(model) -> tuple:
    """The models a sweep's ``model`` argument names (a choice of :func:`model_choices` or a sequence).

    Examples
    --------
    >>> sweep_models("both")
    ('push', 'conveyor')
    """
    choices = model_choices()
    names = model_names()
    if isinstance(model, str):
        if model not in choices:
            import difflib
            near = difflib.get_close_matches(model, list(choices), n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ConfigError(f"--model: expected one of {', '.join(repr(m) for m in choices)}, got {model!r}{hint}")
        return choices[model]
    ms = tuple(model)
    bad = [m for m in ms if m not in names]
    if bad or not ms:
        raise ConfigError(f"--model: expected models among {', '.join(repr(m) for m in names)}, "
                          f"got {list(ms)!r}")
    return tuple(m for m in names if m in ms)


def check_count(v, flag, lo):
    """``v`` as an int if it is a whole number >= ``lo`` (a CLI count), else a ConfigError."""
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
        raise ConfigError(f"{flag}: expected a whole number >= {lo}, got {v!r}")
    return int(v)


def _lengths_margins(rows, model: str) -> tuple:
    """(lengths, margins) of ``model`` along a part's grid rows, in grid order (what a recommendation needs)."""
    ordered = sorted(rows, key=lambda r: r.index)
    return (tuple(r.length(model) for r in ordered),
            tuple(min(r.results[model].margin, r.results[model].direction_margin) for r in ordered))


def _part_task(part, spec, label, where, items, models, n_starts, crit, tolerance, mu_grid, min_margin):
    """A part's whole grid, then its recommendation per model, in one worker task: (rows, {model: rec})."""
    rows = _grid_chunk(part, spec, label, where, items, models, n_starts, crit, tolerance)
    return rows, {m: _recommend_task(part, spec, label, where, m, mu_grid, *_lengths_margins(rows, m), n_starts,
                                     min_margin, crit, tolerance) for m in models}


@dataclass(frozen=True)
class _Failed:
    """What a worker task returns instead of raising: the error of one part (``internal``: a bug)."""

    message: str
    internal: bool


def _guarded(fn, *args):
    """``fn(*args)``, or a :class:`_Failed` when it raises a feederplan error: one part's failure
    must not end a catalogue's sweep (its other parts are swept, and the failure reported)."""
    try:
        return fn(*args)
    except InternalError as err:
        return _Failed(str(err), True)
    except FeederplanError as err:
        return _Failed(str(err), False)


def sweep(parts: Sequence, mu=DEFAULT_MU_GRID, *, models=("push", "conveyor"), jobs: int = 1,
          n_starts: int = DEFAULT_STARTS, min_margin: float = MIN_MARGIN, dask: str | None = None,
          progress: bool | None = None, recommend_plans: bool = True,
          grid_text: str | None = None, tolerance=None) -> SweepResult:
    """Sweep parts over a friction grid: plans, stable orientations, critical mu, recommendation.

    Parameters
    ----------
    parts : sequence of Part or PartFile
        One part or a catalogue. A Part alone uses the default feeder
        settings; a part file its own ``feeder:`` (with the model swept).
        A part file is any object with ``.part`` and, optionally,
        ``.feeder`` and ``.path`` (:class:`~feederplan.readwrite.config.PartFile`):
        read paths first, ``[feederplan.load_part_file(p) for p in paths]``.
    mu : str or array_like
        ``"LO:HI:STEP"`` (see :func:`~feederplan.studies.grid.parse_mu_grid`)
        or ascending values.
    models : str or sequence of str
        ``"push"``, ``"conveyor"``, ``"both"`` or a sequence of models.
    jobs : int
        Worker processes (1: in this process).
    n_starts : int
        Initial orientations verified per friction value (at least 1000).
    min_margin : float
        Smallest margin of a recommended plan (radians), see
        :func:`~feederplan.studies.recommendation.recommend`.
    dask : str, optional
        Address of a dask.distributed scheduler to run on instead.
    progress : bool, optional
        Draw a progress bar on stderr; default: when stderr is a terminal.
    recommend_plans : bool
        Search the recommended interval (the costly part for long grids).
    tolerance : Tolerance, "file" or None
        Plan every part for this tolerance class
        (:mod:`feederplan.geometry.tolerance`); ``"file"``: each part file
        for its own (:meth:`~feederplan.readwrite.config.PartFile.tolerance_class`,
        as the CLI does); None (the default): the drawings taken as exact.

    Returns
    -------
    SweepResult
        A part whose sweep fails (a feederplan error while solving it, or
        an internal error) is left out of ``parts`` and listed in
        ``skipped`` with its error's line; the others are swept.

    Raises
    ------
    ConfigError
        A bad grid, model, job count or part (a path not read); dask
        missing or unreachable; every part failing with bad input.
    InternalError
        Every part failing, one of them with an internal error.

    See Also
    --------
    feederplan.readwrite.sweep_report.sweep_table : The table ``feederplan sweep`` prints.
    feederplan.drawing.htmlreport.write_html_report : The HTML pages.
    """
    grid = _grid(mu)
    if grid_text is None and isinstance(mu, str):
        grid_text = mu
    ms = sweep_models(models)
    jobs = check_count(jobs, "--jobs", 1)
    n_starts = check_count(n_starts, "--starts", 1000)
    if not (isinstance(min_margin, (int, float)) and 0 <= min_margin < math.pi):
        raise ConfigError(f"--min-margin: expected an angle from 0 to 180 deg, got {min_margin!r}")
    if tolerance is not None and tolerance != "file" and not hasattr(tolerance, "outline"):
        raise ConfigError(f"tolerance: expected a Tolerance, 'file' or None, got {tolerance!r:.40}")
    pfs = _as_part_files(parts, tolerance)
    if not pfs:
        raise ConfigError("parts: expected at least one part file, got none")
    labels = _labels(pfs)
    crits = [tuple(float(c) for c in critical_mu(_vote(pf.part))) for pf in pfs]
    wheres = [f"{pf.path or pf.part.name}: feeder" for pf in pfs]

    backend, workers = backend_for(jobs, dask)
    per_part = max(1, math.ceil(GRID_TASKS_PER_WORKER * workers / len(pfs)))
    chunk = 1 if workers == 1 else max(1, math.ceil(len(grid) / per_part))
    items = list(enumerate(float(m) for m in grid))
    grid_tasks, owner = [], []
    for k, pf in enumerate(pfs):
        for c in range(0, len(items), chunk):
            grid_tasks.append((_guarded, (_grid_chunk, pf.part, pf.feeder, labels[k], wheres[k],
                                          tuple(items[c:c + chunk]), ms, n_starts, crits[k], pf.tolerance)))
            owner.append(k)
    # the costliest parts (most vote-curve knots) first, for a balanced end; results
    # are put back in order, so the order of work changes nothing in them
    cost = [len(pf.part.hull) for pf in pfs]
    mu_grid = tuple(float(x) for x in grid)
    # one task per part, its grid and then its recommendations, when the grid is not split: the
    # recommendations' range solves then find the part's push functions in the same worker's caches
    whole = recommend_plans and workers > 1 and len(grid_tasks) == len(pfs)
    n_rec = len(pfs) * len(ms) if recommend_plans and not whole else 0
    bar = Progress(len(grid_tasks) + n_rec, enabled=progress)
    failed = {}         # part index -> its first failure

    def fail(k, res):
        if isinstance(res, _Failed):
            failed.setdefault(k, res)
            return True
        return k in failed

    try:
        rows = [[] for _ in pfs]
        recs = [{} for _ in pfs]
        if whole:
            tasks = [(_guarded, (_part_task,) + args[1:] + (mu_grid, min_margin)) for _, args in grid_tasks]
            for k, out in enumerate(run_all(backend, tasks, bar, order=lambda t: -cost[owner[t]])):
                if not fail(owner[k], out):
                    rows[owner[k]].extend(out[0])
                    recs[owner[k]] = out[1]
        else:
            chunks = run_all(backend, grid_tasks, bar, order=lambda t: -cost[owner[t]])
            for t, res in enumerate(chunks):
                if not fail(owner[t], res):
                    rows[owner[t]].extend(res)
        if recommend_plans and not whole:
            rec_tasks, keys = [], []
            for k, pf in enumerate(pfs):
                if k in failed:
                    continue
                for m in ms:
                    rec_tasks.append((_guarded, (_recommend_task, pf.part, pf.feeder, labels[k], wheres[k], m,
                                                 mu_grid, *_lengths_margins(rows[k], m),
                                                 n_starts, min_margin, crits[k], pf.tolerance)))
                    keys.append((k, m))
            done = run_all(backend, rec_tasks, bar, order=lambda t: -cost[keys[t][0]])
            for (k, m), rec in zip(keys, done):
                if not fail(k, rec):
                    recs[k][m] = rec
    finally:
        bar.close()
        backend.close()
    skipped = tuple((f"{pfs[k].path or labels[k]}", failed[k].message, failed[k].internal) for k in sorted(failed))
    if len(failed) == len(pfs):       # nothing to report: the first part's error, as a single part's sweep has it
        first = failed[min(failed)]
        where = skipped[0][0]
        raise (InternalError if first.internal else ConfigError)(
            first.message if first.message.startswith(where) else f"{where}: {first.message}")
    parts_out = tuple(PartSweep(label=labels[k], part=pf.part, spec=pf.feeder, path=pf.path,
                                critical_mu=np.asarray(crits[k]),
                                rows=tuple(sorted(rows[k], key=lambda r: r.index)),
                                recommendations=recs[k])
                      for k, pf in enumerate(pfs) if k not in failed)
    return SweepResult(mu=grid, models=ms, parts=parts_out, n_starts=n_starts, grid_text=grid_text,
                       skipped=skipped)
