"""Critical friction and the extended push-stability diagram.

The PSD's topology changes where a friction-cone line delta = pi/2 +- theta
is tangent to the vote transition curve: at theta = |psi - pi/2| for every
local extremum of psi(phi). For a polygon these are the sawtooth's corners,
psi_a and psi_b of every hull edge. Between two critical values the set of
stable orientations of every push on the cone lines, and the set reachable
by pushes inside the cone, stay the same.

References
----------
.. [1] The seed paper, sections 3.2-3.3 (the extended PSD).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..tolerances import CRITICAL_TOL
from .funnels import push_function
from .vote import VoteCurve

__all__ = ["critical_thetas", "critical_mu", "FrictionInterval", "friction_intervals",
           "ExtendedPSD", "extended_psd", "CRITICAL_TOL"]



def critical_thetas(vote: VoteCurve, *, tol: float = CRITICAL_TOL) -> np.ndarray:
    """Critical friction-cone half-angles theta in (0, pi/2), ascending (radians).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> np.degrees(critical_thetas(vc)).round(2).tolist()
    [26.57, 63.43]
    """
    ext = vote.extrema()
    th = np.sort(np.abs(ext - 0.5 * np.pi))
    th = th[(th > tol) & (th < 0.5 * np.pi - tol)]
    if len(th) == 0:
        return th
    keep = np.concatenate([[True], np.diff(th) > tol])
    return th[keep]


def critical_mu(vote: VoteCurve) -> np.ndarray:
    """Critical friction coefficients mu = tan(theta), ascending.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> critical_mu(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))).round(12).tolist()
    [0.5, 2.0]
    """
    return np.tan(critical_thetas(vote))


@dataclass(frozen=True)
class FrictionInterval:
    """What the pushes can do for every mu strictly between two critical values.

    Attributes
    ----------
    mu_lo, mu_hi : float
        The interval (mu_hi may be ``inf``).
    mu : float
        The representative value the sets were computed at.
    right_line, left_line : tuple of float
        Stable orientations (radians) of a push on the cone line
        delta = pi/2 - theta (and outside it), resp. pi/2 + theta.
    normal : tuple of float
        Stable orientations of the normal push, delta = pi/2.
    inside : tuple of float
        Orientations stable for some push inside the cone.
    rolls : tuple of str
        Which cone lines have no stable orientation (``"right"``, ``"left"``).
    """

    mu_lo: float
    mu_hi: float
    mu: float
    right_line: tuple
    left_line: tuple
    normal: tuple
    inside: tuple
    rolls: tuple


def _stables(vote, tau):
    p = push_function(vote, tau)
    return tuple(sorted(float(s) for s in p.stable)), p.rolls


def friction_intervals(vote: VoteCurve) -> list[FrictionInterval]:
    """One :class:`FrictionInterval` per interval between critical friction values.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> iv = friction_intervals(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])))
    >>> [(round(i.mu_lo, 9), round(i.mu_hi, 9), len(i.right_line), i.rolls) for i in iv]
    [(0.0, 0.5, 4, ()), (0.5, 2.0, 2, ()), (2.0, inf, 0, ('right', 'left'))]
    """
    th = critical_thetas(vote)
    edges = np.concatenate([[0.0], th, [0.5 * np.pi]])
    crit_psi = np.concatenate([0.5 * np.pi - th, 0.5 * np.pi + th])
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        t = 0.5 * (lo + hi)
        right, r_rolls = _stables(vote, 0.5 * np.pi - t)
        left, l_rolls = _stables(vote, 0.5 * np.pi + t)
        normal, _ = _stables(vote, 0.5 * np.pi)
        # inside the cone: one push per topology cell of tau
        cuts = np.sort(np.concatenate([[0.5 * np.pi - t, 0.5 * np.pi + t],
                                       crit_psi[np.abs(crit_psi - 0.5 * np.pi) < t]]))
        inside = set()
        for a, b in zip(cuts[:-1], cuts[1:]):
            inside.update(_stables(vote, 0.5 * (a + b))[0])
        rolls = tuple(n for n, r in (("right", r_rolls), ("left", l_rolls)) if r)
        mu_hi = float(np.tan(hi)) if hi < 0.5 * np.pi else float("inf")
        out.append(FrictionInterval(mu_lo=float(np.tan(lo)), mu_hi=mu_hi, mu=float(np.tan(t)),
                                    right_line=right, left_line=left, normal=normal,
                                    inside=tuple(sorted(inside)), rolls=rolls))
    return out


@dataclass(frozen=True, eq=False)
class ExtendedPSD:
    """The extended PSD: the vote transition curve against the friction-cone planes.

    Attributes
    ----------
    mu : ndarray, shape (n_mu,)
        Friction axis.
    phi : ndarray, shape (n_phi,)
        Orientation axis (radians).
    psi : ndarray, shape (n_phi,)
        The vote transition curve (independent of mu).
    right, left : list of ndarray
        For each mu, the orientations where psi crosses the cone line
        pi/2 - theta (``right``) and pi/2 + theta (``left``).
    critical_mu : ndarray
        The critical friction values.
    """

    mu: np.ndarray
    phi: np.ndarray
    psi: np.ndarray
    right: list
    left: list
    critical_mu: np.ndarray


def _crossings(phi, psi, level):
    g = psi - level
    pos = g > 0                       # a sample exactly on the level counts once
    s = np.nonzero(pos[:-1] != pos[1:])[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(g[s] == g[s + 1], 0.0, g[s] / (g[s] - g[s + 1]))
    return phi[s] + t * (phi[s + 1] - phi[s])


def extended_psd(vote: VoteCurve, mu_max: float = 2.5, *, n_mu: int = 101,
                 resolution: float = np.radians(0.25)) -> ExtendedPSD:
    """Sample the extended PSD for mu in [0, mu_max].

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> e = extended_psd(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])), 1.0, n_mu=3)
    >>> e.mu.tolist(), e.critical_mu.round(9).tolist()
    ([0.0, 0.5, 1.0], [0.5])
    """
    mu = np.linspace(0.0, mu_max, n_mu)
    n = int(round(2 * np.pi / resolution))
    phi = np.linspace(0.0, 2 * np.pi, n + 1)
    psi = vote(phi)
    theta = np.arctan(mu)
    right = [_crossings(phi, psi, 0.5 * np.pi - t) for t in theta]
    left = [_crossings(phi, psi, 0.5 * np.pi + t) for t in theta]
    crit = critical_mu(vote)
    return ExtendedPSD(mu=mu, phi=phi, psi=psi, right=right, left=left,
                       critical_mu=crit[crit <= mu_max])
