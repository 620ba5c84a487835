"""Where independent tasks run: in this process, on local cores, or on a dask cluster; the progress bar.

The sweeps and CoM maps of :mod:`feederplan.studies` and the belt rig's starts
(:mod:`feederplan.sim.belt`) run their tasks here; it imports no other module
of the package but :mod:`feederplan.errors`, so every layer may use it.

A backend submits ``(fn, args)`` tasks and hands their results back as they
complete: ``Serial`` runs them in this process, ``Local`` in a
:class:`concurrent.futures.ProcessPoolExecutor` (forked workers, or a fork
server when this process runs threads), ``Dask`` on an existing
``dask.distributed`` scheduler (the optional extra ``feederplan[dask]``;
:func:`check_dask` says early when it is missing). ``run_all`` puts the
results back in task order, so they do not depend on how they were
computed. ``Progress`` is the tqdm bar on stderr. tqdm, multiprocessing and
dask are imported inside the functions that use them.

Examples
--------
>>> class Bar:
...     def update(self):
...         pass
>>> run_all(Serial(), [(pow, (2, 3)), (pow, (3, 2))], Bar(), order=lambda t: -t)
[8, 9]
"""

from __future__ import annotations

import sys

from .errors import ConfigError

__all__ = ["PROGRESS_DELAY", "Progress", "Serial", "Local", "Dask", "NoBar", "check_dask", "backend_for", "run_all",
           "run_tasks"]

#: Show the progress bar only for runs longer than this (seconds).
PROGRESS_DELAY = 1.0


def Progress(total, enabled=None, stream=None, delay=PROGRESS_DELAY, label="sweep"):
    """A tqdm bar on `stream` (stderr), shown once the run has taken more than `delay` seconds.

    ``enabled=None`` shows it only on a terminal (tqdm's ``disable=None``); a
    run shorter than `delay` draws nothing, not even the final newline. tqdm
    is imported here, so that it costs nothing to commands without a sweep.
    """
    from tqdm import tqdm

    return tqdm(total=max(1, total), file=sys.stderr if stream is None else stream,
                disable=None if enabled is None else not enabled, delay=delay, desc=label,
                ascii=".#", mininterval=0.1, dynamic_ncols=False,
                bar_format="{desc} [{bar:30}] {n_fmt}/{total_fmt} {elapsed} (eta {remaining})")


class Serial:
    key = staticmethod(id)

    def submit(self, fn, *args):
        return (fn, args)

    def as_completed(self, handles):
        yield from handles

    def result(self, h):
        fn, args = h
        return fn(*args)

    def close(self):
        pass


class Local:
    """Worker processes: forked when this process runs no other thread (fast, no
    re-import of ``__main__``), else started from a fork server."""

    def __init__(self, jobs):
        import multiprocessing
        import threading
        from concurrent.futures import ProcessPoolExecutor

        methods = multiprocessing.get_all_start_methods()
        if "fork" in methods and threading.active_count() == 1:
            ctx = multiprocessing.get_context("fork")
        elif "forkserver" in methods:
            ctx = multiprocessing.get_context("forkserver")
            ctx.set_forkserver_preload(["feederplan.studies.friction_sweep", "feederplan.planning.plan"])
        else:
            ctx = multiprocessing.get_context("spawn")
        self.pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx)

    key = staticmethod(id)

    def submit(self, fn, *args):
        return self.pool.submit(fn, *args)

    def as_completed(self, handles):
        from concurrent.futures import as_completed
        return as_completed(handles)

    def result(self, h):
        return h.result()

    def close(self):
        self.pool.shutdown(wait=True, cancel_futures=True)


class Dask:
    def __init__(self, address):
        try:
            from distributed import Client
        except ImportError:
            raise ConfigError("--dask: running on a dask cluster needs dask.distributed: "
                              "pip install 'feederplan[dask]'") from None
        try:
            self.client = Client(address, timeout="10s", set_as_default=False)
        except (OSError, TimeoutError, ValueError, TypeError) as err:
            raise ConfigError(f"--dask {address}: cannot connect to the dask scheduler "
                              f"({type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''})") from None

    def submit(self, fn, *args):
        return self.client.submit(fn, *args, pure=False)

    def as_completed(self, handles):
        from distributed import as_completed
        return as_completed(handles, loop=self.client.loop)

    @staticmethod
    def key(h):
        return h.key

    def result(self, h):
        return h.result()

    def close(self):
        self.client.close()


def check_dask() -> None:
    """Raise a ConfigError naming the extra to install when dask.distributed is missing."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise ConfigError("--dask: running on a dask cluster needs dask.distributed: "
                          "pip install 'feederplan[dask]'") from None


def run_all(backend, tasks, progress, order=None):
    """Run (fn, args) tasks, submitted sorted by ``order(task index)``; results in task order."""
    seq = sorted(range(len(tasks)), key=order) if order is not None else range(len(tasks))
    handles, index = [], {}
    for t in seq:
        fn, args = tasks[t]
        h = backend.submit(fn, *args)
        handles.append(h)
        index[backend.key(h)] = t
    out = [None] * len(tasks)
    for h in backend.as_completed(handles):
        out[index[backend.key(h)]] = backend.result(h)
        progress.update()
    return out


def backend_for(jobs: int, dask=None):
    """(backend, workers): a dask cluster at ``dask``, ``jobs`` worker processes, or this process."""
    if dask is not None:
        b = Dask(dask)
        return b, max(1, sum(b.client.nthreads().values()))
    if jobs > 1:
        return Local(jobs), jobs
    return Serial(), 1


class NoBar:
    """A progress bar that shows nothing."""

    def update(self):
        pass

    def close(self):
        pass


def run_tasks(fn, args_list, *, jobs: int = 1, dask=None) -> list:
    """``[fn(*args) for args in args_list]``, run here, in ``jobs`` processes or on a dask cluster.

    Examples
    --------
    >>> run_tasks(pow, [(2, 3), (3, 2)])
    [8, 9]
    """
    backend, _ = backend_for(jobs, dask)
    try:
        return run_all(backend, [(fn, tuple(a)) for a in args_list], NoBar())
    finally:
        backend.close()
