"""What the app asks the library, cached per (part, model, knobs): no computation of its own.

The page's callbacks and the download routes call these functions with a
:class:`~feederplan.app.state.Knobs`. A part comes from the bundled parts
(by name), the part files given on the command line (by index), an upload
(kept in memory by a key, parsed from a private temporary directory) or a
polygon drawn by hand; nothing the browser sends names a path on disk.
:func:`view` solves the plan as ``feederplan solve`` does and returns what
the pictures need; :func:`tradeoff_view` and :func:`com_map_view` are the
slow design knobs, computed in their own requests. Errors are the library's
(:class:`~feederplan.errors.FeederplanError`), worded as the CLI words them
by :func:`error_line`.
"""

from __future__ import annotations

import hashlib
import math
import os
import tempfile
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, replace
from pathlib import Path

from ..errors import ConfigError, FeederplanError, NoPlanError
from ..mechanics.friction import Friction
from .state import MU_MAX, Knobs

__all__ = ["BUNDLED_DIR", "MAX_UPLOAD_BYTES", "Sources", "View", "bundled_names", "error_line", "view",
           "tradeoff_view", "com_map_view", "knobs_shown", "start_background", "background_result", "N_STARTS",
           "CACHE_SIZE", "TRADEOFF_RANGE", "COM_MAP_GRID", "BACKGROUND_AFTER_S"]

#: The bundled parts: the package's ``parts`` (installed with it; the checkout's ``configs/parts`` links to it).
BUNDLED_DIR = Path(__file__).resolve().parents[1] / "parts"
#: The largest upload accepted (bytes).
MAX_UPLOAD_BYTES = 5 * 1024 * 1024
#: Starts of the re-simulation behind every plan shown (the proof decides; ``solve`` uses 10000).
N_STARTS = 2000
#: Views kept per server.
CACHE_SIZE = 256
#: Suffixes an upload may have.
UPLOAD_SUFFIXES = (".yaml", ".yml", ".dxf", ".svg")


def bundled_names() -> list:
    """The bundled part files' names (``l-bracket``, ...), sorted."""
    return sorted(p.stem for p in BUNDLED_DIR.glob("*.yaml"))


def error_line(err: Exception) -> str:
    """The one line the CLI would print for ``err``."""
    if isinstance(err, NoPlanError):
        return f"feederplan: no plan: {err}"
    return f"feederplan: error: {err}"


class _Cache:
    """A small thread-safe LRU cache (the server answers requests on several threads)."""

    def __init__(self, size: int = CACHE_SIZE):
        self.size, self.data, self.lock = size, OrderedDict(), threading.Lock()

    def get(self, key, make):
        with self.lock:
            if key in self.data:
                self.data.move_to_end(key)
                return self.data[key]
        value = make()      # outside the lock: another thread may compute the same, harmlessly
        with self.lock:
            self.data[key] = value
            while len(self.data) > self.size:
                self.data.popitem(last=False)
        return value


class Sources:
    """Where parts come from: bundled names, command-line files, uploads (by key), drawn polygons.

    Parameters
    ----------
    files : sequence of str
        Part files (YAML, DXF, SVG) given on the command line: ``file:0``, ``file:1``, ...
    """

    def __init__(self, files=()):
        from ..readwrite.config import load_part_file

        self.files = [os.fspath(f) for f in files]
        self.loaded = [load_part_file(f) for f in self.files]     # a bad file stops the server at start
        self.uploads: dict = {}
        self.jobs: dict = {}        # (what, knobs, arg) -> Future of the worker process, or the error
        self.shown: dict = {}       # knobs -> when the page last showed them (time.monotonic())
        self.lock = threading.RLock()
        self.cache = _Cache()

    def choices(self) -> list:
        """(value, label) of every part the page offers."""
        out = [(n, n) for n in bundled_names()]
        out += [(f"file:{k}", f"{pf.part.name} ({os.path.basename(f)})")
                for k, (f, pf) in enumerate(zip(self.files, self.loaded))]
        with self.lock:
            out += [(key, f"{pf.part.name} (uploaded {name})") for key, (name, pf) in self.uploads.items()]
        return out + [("drawn", "the outline drawn below")]

    def add_upload(self, filename: str, data: bytes) -> str:
        """Parse an uploaded file in a private temporary directory; its key (``upload:...``).

        Raises
        ------
        ConfigError
            Too large, a suffix that is not a part file's, or what the file's reader says (with the
            uploaded file's name, not the temporary path).
        """
        from ..readwrite.config import load_part_file

        name = os.path.basename(filename or "upload")
        suffix = os.path.splitext(name)[1].lower()
        if len(data) > MAX_UPLOAD_BYTES:
            raise ConfigError(f"{name}: file too large to be a part ({len(data)} bytes; expected at most "
                              f"{MAX_UPLOAD_BYTES})")
        if suffix not in UPLOAD_SUFFIXES:
            raise ConfigError(f"{name}: expected a part file (.yaml) or a DXF or SVG drawing, got "
                              f"{suffix or 'no suffix'!r}")
        with tempfile.TemporaryDirectory(prefix="feederplan-upload-") as tmp:
            path = os.path.join(tmp, "upload" + suffix)
            with open(path, "wb") as fh:
                fh.write(data)
            try:
                pf = load_part_file(path)
            except FeederplanError as err:
                raise type(err)(str(err).replace(path, name).replace("upload" + suffix, name)) from None
        pf = replace(pf, path=name)
        key = "upload:" + hashlib.sha1(data).hexdigest()[:16]
        with self.lock:
            self.uploads[key] = (name, pf)
        return key

    def part_file(self, knobs: Knobs):
        """The part file of ``knobs.part`` (a moved centre of mass applied)."""
        from ..readwrite.config import load_part_file, part_file_from_mapping

        p = knobs.part
        if p == "drawn":
            pf = self.cache.get(("drawn", knobs.poly), lambda: part_file_from_mapping(
                {"name": "drawn", "outline": {"polygon": [list(v) for v in knobs.poly]}}, where="drawn polygon"))
        elif p.startswith("file:"):
            try:
                pf = self.loaded[int(p[5:])]
            except (ValueError, IndexError):
                raise ConfigError(f"part: expected file:0 to file:{len(self.files) - 1} (the files given to "
                                  f"feederplan app), got {p!r}") from None
        elif p.startswith("upload:"):
            with self.lock:
                got = self.uploads.get(p)
            if got is None:
                raise ConfigError("part: this uploaded file is not on the server any more (upload it again; "
                                  "an uploaded file cannot be shared by its address)")
            pf = got[1]
        else:
            if p not in bundled_names():
                from ..errors import close_matches
                near = close_matches(p, bundled_names(), n=1)
                hint = f" (did you mean {near[0]!r}?)" if near else ""
                raise ConfigError(f"part: expected a bundled part ({', '.join(bundled_names())}), got {p!r}{hint}")
            pf = self.cache.get(("bundled", p), lambda: load_part_file(BUNDLED_DIR / f"{p}.yaml"))
        if knobs.com is not None:
            from ..studies.com_map import part_with_com

            com = knobs.com
            pf = self.cache.get(("com", p, knobs.poly, com),
                                lambda: replace(pf, part=part_with_com(pf.part, com)))
        return pf


@dataclass(frozen=True, eq=False)
class View:
    """What the page shows for one set of knobs.

    Attributes
    ----------
    knobs : Knobs
    part_file : PartFile
    friction : Friction
    tolerance : Tolerance
    critical : tuple of float
        The part's critical friction values (the slider's marks).
    plan : Plan or None
        None when there is none (``error`` says why).
    error : str or None
        The line the CLI would print.
    length_text : str
        As ``solve`` prints it: "3 pushes", "4 fences", "no plan".
    proved : bool
        The plan is proved (exact composition of its step functions).
    table : str
        ``solve``'s plan table.
    """

    knobs: Knobs
    part_file: object
    friction: Friction
    tolerance: object
    critical: tuple
    plan: object = None
    error: str | None = None
    length_text: str = ""
    proved: bool = False
    table: str = ""

    @property
    def part(self):
        return self.part_file.part


def _spec(knobs: Knobs, pf):
    from ..planning.feeder import check_min_margin

    spec = pf.feeder.with_model(knobs.model)
    kw = {}
    if knobs.beta is not None:
        kw["beta_range"] = (math.radians(knobs.beta[0]), math.radians(knobs.beta[1]))
    if knobs.belt is not None:
        kw["belt_width"] = float(knobs.belt)
    if knobs.tails is not None and spec.feeder.uses_belt:
        kw["tails"] = knobs.tails == "on"
    if knobs.margin:
        kw["min_margin"] = check_min_margin(float(knobs.margin), "margin")
    return replace(spec, **kw) if kw else spec


def _friction(knobs: Knobs, pf) -> Friction:
    r = knobs.friction_range
    if r is None:
        return pf.friction
    if r[1] > MU_MAX * 5:
        raise ConfigError(f"mu: expected friction up to {MU_MAX * 5:g}, got {r[1]:g}")
    return Friction(*r) if r[1] > r[0] else Friction(r[0])


def view(sources: Sources, knobs: Knobs) -> View:
    """The plan and what the pictures need, as ``feederplan solve`` computes them (cached).

    Raises
    ------
    FeederplanError
        The part cannot be read or the knobs are out of range (the page
        shows the line). "No plan" is not raised: the view carries it.
    """
    return sources.cache.get(("view", knobs), lambda: _view(sources, knobs))


def _view(sources: Sources, knobs: Knobs) -> View:
    from ..mechanics.critical import critical_mu
    from ..mechanics.vote import vote_curve
    from ..planning.solver import solve
    from ..readwrite.report import plan_table

    pf = sources.part_file(knobs)
    friction = _friction(knobs, pf)
    spec = _spec(knobs, pf)
    tolerance = pf.tolerance_class(knobs.tol, knobs.comtol, names=("tol", "comtol"))
    crit = tuple(float(c) for c in critical_mu(vote_curve(pf.part)))
    try:
        plan = solve(pf.part, friction, spec, n_starts=N_STARTS, where="feeder", tolerance=tolerance)
    except NoPlanError as err:
        return View(knobs, pf, friction, tolerance, crit, error=error_line(err), length_text="no plan")
    except ConfigError as err:
        return View(knobs, pf, friction, tolerance, crit, error=error_line(err), length_text="no plan")
    model = spec.feeder
    text = f"{plan.length} {model.noun(plan.length)}" if plan.length else "nothing to orient"
    proved = plan.verification.proof is not None and plan.verification.proof.ok
    return View(knobs, pf, friction, tolerance, crit, plan=plan, length_text=text, proved=proved,
                table=plan_table(plan))


_POOL = None
_POOL_LOCK = threading.Lock()
#: The worker process's niceness: it yields the cores to the server answering the page (and to the browser).
WORKER_NICENESS = 19


def _worker_start() -> None:
    """In the worker process: run at the lowest priority (a CoM map of a curved part takes 20 s of a core)."""
    try:
        os.nice(WORKER_NICENESS)
    except (AttributeError, OSError):      # not on this platform, or not allowed: run as it is
        pass


def _background():
    """The worker process of the slow knobs (one, started on first use by spawning a fresh interpreter).

    The trade-off table and the CoM map take seconds; computed in the server's threads they would
    hold the interpreter's lock against the plan the user is waiting for. In a process of their own
    they do not, and at the lowest priority (:data:`WORKER_NICENESS`) they do not take a core from
    it either: on a machine of two cores the worker, the server and the browser share them.
    """
    global _POOL
    with _POOL_LOCK:
        if _POOL is None:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            _POOL = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"),
                                        initializer=_worker_start)
            import atexit
            atexit.register(_POOL.shutdown, wait=False, cancel_futures=True)
        return _POOL


def _submit(task, *args):
    """A future of ``task(*args)`` in the worker process; a worker that has died is replaced first.

    Raises
    ------
    FeederplanError
        No worker process could be started, or the server is shutting down (the worker has been
        told to stop; a request still arriving gets this line, not a traceback).
    """
    from concurrent.futures.process import BrokenProcessPool

    global _POOL
    for _ in range(2):
        pool = _background()
        try:
            return pool.submit(task, *args)
        except BrokenProcessPool:
            with _POOL_LOCK:
                if _POOL is pool:
                    _POOL = None
        except RuntimeError:        # "cannot schedule new futures after shutdown" (the interpreter is exiting)
            raise FeederplanError("the server is shutting down: no background work is started") from None
    raise FeederplanError("the background worker process could not be started")


def _tradeoff_task(pf, knobs, mu_range):
    from ..planning.tradeoff import tradeoff

    return tradeoff(pf.part, _spec(knobs, pf), knobs.model, mu_range, min_margin=math.radians(max(knobs.margin, 1.0)),
                    tolerance=pf.tolerance_class(knobs.tol, knobs.comtol, names=("tol", "comtol")))


def _com_map_task(pf, knobs, grid):
    from ..studies.com_map import com_map

    return com_map(pf.part, _friction(knobs, pf), models=(knobs.model,), spec=_spec(knobs, pf), grid=grid,
                   tolerance=pf.tolerance_class(knobs.tol, knobs.comtol, names=("tol", "comtol")), progress=False)


#: The friction range of the page's trade-off table.
TRADEOFF_RANGE = (0.0, 1.0)
#: Grid points per side of the page's CoM map.
COM_MAP_GRID = 16


#: Seconds the page's knobs must stay as they are before their background work starts: a slider being
#: moved starts none (the worker's seconds of work on a position already left would take CPU from the
#: plans of the next positions; on two cores even at the lowest priority, 20 to 40 ms a change).
BACKGROUND_AFTER_S = 0.5


def knobs_shown(sources: Sources, knobs: Knobs) -> None:
    """Note that the page shows ``knobs`` now: their background work waits :data:`BACKGROUND_AFTER_S` from here."""
    with sources.lock:
        sources.shown.pop(knobs, None)
        sources.shown[knobs] = time.monotonic()
        if len(sources.shown) > CACHE_SIZE:
            sources.shown.pop(next(iter(sources.shown)))


def start_background(sources: Sources, knobs: Knobs) -> None:
    """Start the trade-off table and the CoM map of ``knobs`` in the worker process; return at once.

    :func:`background_result` then says whether they are ready. Nothing is started twice.
    """
    k = knobs.with_(com=None)
    jobs = (("tradeoff", knobs, TRADEOFF_RANGE, _tradeoff_task), ("com-map", k, COM_MAP_GRID, _com_map_task))
    wanted = {(what, kk, arg) for what, kk, arg, _ in jobs}
    with sources.lock:      # jobs of earlier knobs that have not started are dropped: a slider moved
        for key in [key for key, job in sources.jobs.items()        # quickly must not queue its whole path
                    if key not in wanted and not isinstance(job, FeederplanError) and job.cancel()]:
            del sources.jobs[key]
    for what, kk, arg, task in jobs:
        key = (what, kk, arg)
        with sources.lock:
            if key in sources.jobs:
                continue
            try:
                sources.jobs[key] = _submit(task, sources.part_file(kk), kk, arg)
            except FeederplanError as err:
                sources.jobs[key] = err
                continue
            if len(sources.jobs) > CACHE_SIZE:
                sources.jobs.pop(next(iter(sources.jobs)))


def background_result(sources: Sources, knobs: Knobs, what: str):
    """The trade-off table (``what="tradeoff"``) or CoM map (``"com-map"``) of ``knobs`` if ready, else None.

    Their work is started here (:func:`start_background`) once the knobs have stayed as the page
    last showed them (:func:`knobs_shown`) for :data:`BACKGROUND_AFTER_S`; knobs never shown start
    at once.

    Raises
    ------
    FeederplanError
        What the computation raised, or that the worker process died while making it (those knobs
        are then not tried again; the next knobs get a new worker).
    """
    key = (what, knobs, TRADEOFF_RANGE) if what == "tradeoff" else (what, knobs.with_(com=None), COM_MAP_GRID)
    with sources.lock:
        job = sources.jobs.get(key)
    if job is None:
        with sources.lock:
            since = sources.shown.get(knobs)
        if since is None or time.monotonic() - since >= BACKGROUND_AFTER_S:
            start_background(sources, knobs)
        return None
    if isinstance(job, FeederplanError):
        raise job
    if not job.done():
        return None
    from concurrent.futures.process import BrokenProcessPool

    try:
        return job.result()
    except BrokenProcessPool:
        err = FeederplanError(f"{what}: the background worker process stopped while making it")
        with sources.lock:
            sources.jobs[key] = err
        raise err from None


def tradeoff_view(sources: Sources, knobs: Knobs, mu_range=TRADEOFF_RANGE):
    """The friction trade-off table over ``mu_range`` for the knobs' part, model and margin, computed here (cached).

    The page does not call this: it has the table computed in the worker process
    (:func:`start_background`, :func:`background_result`); the benchmark times it.
    """
    pf = sources.part_file(knobs)
    return sources.cache.get(("tradeoff", knobs, tuple(mu_range)), lambda: _tradeoff_task(pf, knobs, tuple(mu_range)))


def com_map_view(sources: Sources, knobs: Knobs, grid: int = COM_MAP_GRID):
    """The CoM map of the knobs' part and model at their friction, computed here (cached; see :func:`tradeoff_view`)."""
    k = knobs.with_(com=None)
    pf = sources.part_file(k)
    return sources.cache.get(("com-map", k, grid), lambda: _com_map_task(pf, k, grid))
