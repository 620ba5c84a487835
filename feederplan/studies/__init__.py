"""Studies: friction as a design parameter.

A sweep solves parts over a grid of fence friction values and recommends the
widest friction interval one plan covers. Modules:

- :mod:`~feederplan.studies.friction_sweep` -- :func:`sweep`, the driver: the parts, the grid, the
  tasks, the :class:`SweepResult`.
- :mod:`~feederplan.studies.grid` -- :func:`parse_mu_grid` (``LO:HI:STEP``) and where a grid mu lies
  among the critical friction values.
- :mod:`~feederplan.studies.solving` -- one friction value: the shortest plan per model, the stable
  counts of a grid row, the per-process vote cache.
- :mod:`~feederplan.studies.recommendation` -- :func:`recommend`, the search for the widest interval one
  shortest plan covers, re-verified at every grid mu in it.
- :mod:`~feederplan.studies.results` -- the result dataclasses (:class:`ModelPoint`, :class:`SweepRow`,
  :class:`Recommendation`, :class:`PartSweep`, :class:`SweepResult`).

Where the tasks run (this process, worker processes, a dask cluster) is
:mod:`feederplan.backends`, shared with the belt rig.

This package reads and writes no files: part files are loaded by
:func:`feederplan.readwrite.config.load_part_file`, the table, CSV and JSON
are written by :mod:`feederplan.readwrite.sweep_report`, the pictures and
HTML pages by :mod:`feederplan.drawing.htmlreport`, and ``feederplan sweep``
is :mod:`feederplan.cli.sweep`. Importing it is cheap: tqdm, multiprocessing
and dask are imported only when a sweep runs.

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> from feederplan.studies import sweep
>>> res = sweep([make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")], "0:1:0.5", models="push",
...             n_starts=1000)
>>> [r.length("push") for r in res.rows], res.recommendation("rect", "push").interval
([2, 2, 1], (0.0, 1.0))
"""

from .._lazy import lazy_exports

_EXPORTS = {
    "sweep": "friction_sweep",
    "CRITICAL_MATCH_TOL": "grid",
    "DEFAULT_MU_GRID": "grid",
    "DEFAULT_MU_STEP": "grid",
    "MAX_GRID": "grid",
    "parse_mu_grid": "grid",
    "MIN_MARGIN": "recommendation",
    "recommend": "recommendation",
    "ROW_KEYS": "results",
    "ModelPoint": "results",
    "PartSweep": "results",
    "Recommendation": "results",
    "SweepResult": "results",
    "SweepRow": "results",
    "DEFAULT_STARTS": "solving",
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
