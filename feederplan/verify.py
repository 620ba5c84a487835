"""Verification of a plan by re-simulation from many initial orientations.

This path does not use the search's orientation sets or event cells: it
draws N initial orientations, and for every friction value sampled across
the range applies the plan's concrete actions one by one, evaluating the
push function of the effective direction that push really has at that
friction. A plan is verified when every start ends in the plan's final
orientation (modulo the part's symmetry) at every friction value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .friction import Friction
from .funnels import effective_direction, push_function
from .vote import TWO_PI, VoteCurve, wrap

__all__ = ["Verification", "verify_plan", "N_STARTS", "N_MU", "FINAL_TOL"]

N_STARTS = 10_000
N_MU = 21
#: Final orientations within this (radians) of the plan's count as success.
FINAL_TOL = 1e-6


@dataclass(frozen=True)
class Verification:
    """The record of a plan's re-simulation.

    Attributes
    ----------
    n_starts : int
        Initial orientations simulated at each friction value.
    mu : tuple of float
        Friction values simulated.
    successes : int
        (start, mu) pairs that ended in the plan's final orientation.
    min_margin : float
        Smallest distance (radians) seen between an orientation and a funnel
        breakpoint before each push after the first.
    method : str
        How the pushes were simulated.
    """

    n_starts: int
    mu: tuple
    successes: int
    min_margin: float
    method: str = "push functions evaluated pointwise"

    @property
    def trials(self) -> int:
        return self.n_starts * len(self.mu)

    @property
    def success_fraction(self) -> float:
        return self.successes / self.trials if self.trials else 0.0

    @property
    def ok(self) -> bool:
        return self.successes == self.trials and self.trials > 0

    def to_dict(self) -> dict:
        return {"starts": self.n_starts, "mu": [float(m) for m in self.mu],
                "trials": self.trials, "success_fraction": self.success_fraction,
                "min_margin_deg": (float(np.degrees(self.min_margin))
                                   if np.isfinite(self.min_margin) else None),
                "method": self.method}


def simulate(vote: VoteCurve, model: str, steps, mu: float, start: np.ndarray):
    """Apply concrete plan steps at friction ``mu`` to orientations ``start``.

    Returns the orientations relative to the last fence and the smallest
    breakpoint distance seen before steps 2..n (NaN where the part rolled
    or jammed).
    """
    theta = float(np.arctan(mu))
    x = np.array(start, dtype=float)
    margin = np.inf
    for k, st in enumerate(steps):
        if model == "push":
            tau = float(effective_direction(st.delta, theta))
            phi = wrap(x + (st.alpha if k else 0.0))
        else:
            if st.beta >= 0.5 * np.pi - theta:      # the fence jams the part
                return np.full_like(x, np.nan), margin
            off = np.pi - st.beta if st.side == "left" else st.beta
            tau = 0.5 * np.pi - theta if st.side == "left" else 0.5 * np.pi + theta
            phi = wrap(x - off)
        p = push_function(vote, tau)
        if k:
            margin = min(margin, float(np.min(p.margin(phi))))
        y = p(phi)
        x = y if model == "push" else y + off
    if model == "conveyor":
        x = wrap(x - off)
    return x, margin


def verify_plan(vote: VoteCurve, period: float, model: str, steps, final: float,
                friction: Friction, *, n_starts: int = N_STARTS, n_mu: int = N_MU,
                seed: int = 0) -> Verification:
    """Re-simulate a plan and count the starts that end in ``final``.

    Parameters
    ----------
    vote : VoteCurve
    period : float
        Symmetry period 2*pi/k (radians).
    model : {"push", "conveyor"}
    steps : sequence
        Concrete steps: ``alpha``, ``delta`` (push) or ``side``, ``beta``
        (conveyor), radians.
    final : float
        The plan's final orientation (radians, relative to the last fence).
    friction : Friction
    n_starts, n_mu : int
        Initial orientations (stratified over the circle) and friction
        values (evenly across a range).
    seed : int
        Seed of the stratified sample.
    """
    rng = np.random.default_rng(seed)
    start = (np.arange(n_starts) + rng.uniform(size=n_starts)) * (TWO_PI / n_starts)
    mus = friction.samples(n_mu)
    ok = 0
    margin = np.inf
    for mu in mus:
        x, m = simulate(vote, model, steps, float(mu), start)
        margin = min(margin, m)
        d = np.abs(wrap(x - final + 0.5 * period, period) - 0.5 * period)
        ok += int(np.count_nonzero(d <= FINAL_TOL))
    return Verification(n_starts=n_starts, mu=tuple(float(m) for m in mus), successes=ok,
                        min_margin=margin)
