"""A plan checked in MuJoCo from many random initial orientations.

:func:`simulate_plan` runs :func:`feederplan.sim.runs.run_plan` from
``starts`` random initial orientations (in worker processes if asked) and
gathers the runs into a :class:`SimulationReport`: how many ended in the
plan's final orientation, how many steps disagreed with the rules, and the
simulator's settings, ready for JSON.

Examples
--------
>>> import feederplan as fp
>>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> plan = fp.solve(rect, fp.Friction(0.3), n_starts=1000)
>>> simulate_plan(rect, plan, starts=4).success_fraction          # doctest: +SKIP
1.0

References
----------
.. [1] E. Todorov, T. Erez, Y. Tassa, "MuJoCo: a physics engine for model-based control", IROS 2012.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..errors import FeederplanError
from ..geometry.part import Part
from ..mechanics.vote import TWO_PI
from .rig import (
    FENCE_SPEED,
    MATCH_TOL,
    NOSLIP_ITERATIONS,
    PART_MASS,
    PART_SIZE,
    SOLREF,
    TABLE_MU,
    TIMESTEP,
    require_mujoco,
)
from .runs import _deg, _mod_distance, run_plan

__all__ = ["Outcomes", "SimulationReport", "simulate_plan"]


class Outcomes:
    """What a report of runs says about them: how many ended where the plan says (``runs[i].matched``)."""

    runs: tuple

    @property
    def successes(self) -> int:
        return sum(1 for r in self.runs if r.matched)

    @property
    def success_fraction(self) -> float:
        return self.successes / len(self.runs) if self.runs else 0.0

    @property
    def first_failure(self):
        """The first run that did not end in the plan's final orientation (None if all did).

        Examples
        --------
        >>> from types import SimpleNamespace as Run
        >>> rep = SimulationReport("p", "push", 3, (0.3,), 0, tuple(Run(matched=m) for m in (True, False, False)))
        >>> rep.first_failure is rep.runs[1]
        True
        >>> rep = SimulationReport("p", "push", 1, (0.3,), 0, (Run(matched=True),))
        >>> rep.first_failure is None
        True
        """
        return next((r for r in self.runs if not r.matched), None)


@dataclass(frozen=True, eq=False)
class SimulationReport(Outcomes):
    """A plan simulated from many random initial orientations.

    Attributes
    ----------
    part_name, model : str
    starts : int
        Number of initial orientations.
    mu : tuple of float
        Friction values, cycled through across the starts.
    seed : int
    runs : tuple of PlanRun
        One per start (:meth:`to_dict` gives them as dicts).
    tol : float
        Match tolerance (radians).
    cpu_time, wall_time : float
        Seconds: CPU summed over the worker processes, and elapsed.
    """

    part_name: str
    model: str
    starts: int
    mu: tuple
    seed: int
    runs: tuple
    tol: float = MATCH_TOL
    cpu_time: float = 0.0
    wall_time: float = 0.0


    @property
    def disagreements(self) -> int:
        """Steps whose measured orientation is not the rules' prediction."""
        n = 0
        for r in self.runs:
            for s in r.steps:
                if not (math.isfinite(s.measured) and math.isfinite(s.predicted)) or \
                        _mod_distance(s.measured, s.predicted, r.period) > r.tol:
                    n += 1
        return n

    def to_dict(self) -> dict:
        """A JSON-ready description (degrees)."""
        return {"part": self.part_name, "model": self.model, "starts": self.starts,
                "mu": [float(m) for m in self.mu], "seed": self.seed,
                "successes": self.successes, "success_fraction": self.success_fraction,
                "step_disagreements": self.disagreements,
                "match_tol_deg": _deg(self.tol), "cpu_seconds": round(self.cpu_time, 3),
                "wall_seconds": round(self.wall_time, 3),
                "simulator": _simulator_settings(),
                "runs": [r.to_dict() for r in self.runs]}


def _simulator_settings() -> dict:
    return {"engine": "mujoco", "timestep_s": TIMESTEP, "fence_speed_m_s": FENCE_SPEED,
            "part_size_m": PART_SIZE, "part_mass_kg": PART_MASS, "table_mu": TABLE_MU,
            "solref": list(SOLREF), "noslip_iterations": NOSLIP_ITERATIONS, "cone": "elliptic"}


def _run_start(args):
    part, plan, mu, phi0, tol, push_options = args
    return run_plan(part, plan, mu, phi0, tol=tol, **push_options)


def simulate_plan(part: Part, plan, *, starts: int = 20, mu=None, seed: int = 0, jobs: int = 1,
                  tol: float = MATCH_TOL, **push_options) -> SimulationReport:
    """Run ``plan`` in MuJoCo from ``starts`` random initial orientations.

    Parameters
    ----------
    part : Part
    plan : Plan
    starts : int
        Number of initial orientations, drawn uniformly on the circle with
        ``np.random.default_rng(seed)``.
    mu : float or sequence of float, optional
        Fence friction values, cycled through across the starts. Default:
        ``plan.friction.samples(3)`` for a range, else its single value.
    seed : int
    jobs : int
        Worker processes (1: run here).
    tol : float
        Match tolerance (radians, modulo the symmetry period).
    **push_options
        Passed to :func:`~feederplan.sim.push.push_once`.

    Returns
    -------
    SimulationReport

    Raises
    ------
    SimulationUnavailable
        MuJoCo is not installed.
    FeederplanError
        ``starts`` or ``jobs`` below 1, or a negative friction value.
    """
    require_mujoco()
    if int(starts) != starts or starts < 1:
        raise FeederplanError(f"starts: expected a whole number >= 1, got {starts!r}")
    if int(jobs) != jobs or jobs < 1:
        raise FeederplanError(f"jobs: expected a whole number >= 1, got {jobs!r}")
    if mu is None:
        mus = tuple(float(m) for m in plan.friction.samples(3))
    else:
        mus = tuple(float(m) for m in np.atleast_1d(np.asarray(mu, dtype=float)))
    if not mus or any(not (math.isfinite(m) and m >= 0) for m in mus):
        raise FeederplanError(f"mu: expected friction values >= 0, got {mu!r}")
    rng = np.random.default_rng(seed)
    phi0 = rng.uniform(0.0, TWO_PI, int(starts))
    tasks = [(part, plan, mus[i % len(mus)], float(p), tol, push_options) for i, p in enumerate(phi0)]
    wall0, cpu0 = time.perf_counter(), time.process_time()
    if jobs == 1:
        runs = [_run_start(t) for t in tasks]
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        # fork where there is one: no ``if __name__ == "__main__"`` guard needed
        methods = multiprocessing.get_all_start_methods()
        ctx = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
        with ProcessPoolExecutor(max_workers=int(jobs), mp_context=ctx) as pool:
            runs = list(pool.map(_run_start, tasks))
    cpu = time.process_time() - cpu0 if jobs == 1 else sum(r.cpu_time for r in runs)
    return SimulationReport(part_name=part.name, model=plan.model, starts=int(starts), mu=mus,
                            seed=int(seed), runs=tuple(runs), tol=tol, cpu_time=cpu,
                            wall_time=time.perf_counter() - wall0)
