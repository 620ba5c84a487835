"""Brost's push-stability diagram (PSD) as a bitmap with its axes.

The PSD over orientation phi and push direction delta is
sign(psi(phi) - tau(delta)): +1 where the part turns anticlockwise, -1
clockwise, 0 where it translates (a tie). Computed with numpy in blocks of
rows, so memory is one byte per pixel (at most :data:`MAX_PSD_PIXELS`) plus
one block's temporaries.

References
----------
.. [1] R. C. Brost, "Automatic grasp planning in the presence of
   uncertainty", IJRR 7(1), 1988.
.. [2] The seed paper, sections 2.2 and 4.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import FeederplanError
from .funnels import TIE_TOL, effective_direction
from .vote import TWO_PI, VoteCurve

__all__ = ["PushStabilityDiagram", "push_stability_diagram", "CLOCKWISE",
           "ANTICLOCKWISE", "TRANSLATION", "MAX_PSD_PIXELS"]

CLOCKWISE = -1
ANTICLOCKWISE = 1
TRANSLATION = 0

#: Most pixels a PSD may have (one byte each: 64 MB), e.g. 0.05 deg pixels
#: (7200 x 3600) fit, 0.02 deg do not.
MAX_PSD_PIXELS = 64_000_000
#: Pixels computed at once: bounds the float temporaries (8 bytes a pixel) to 8 MB.
BLOCK_PIXELS = 1_000_000


@dataclass(frozen=True, eq=False)
class PushStabilityDiagram:
    """A PSD bitmap that carries its axes.

    Attributes
    ----------
    values : ndarray of int8, shape (n_phi, n_delta)
        +1 anticlockwise, -1 clockwise, 0 translation.
    phi : ndarray, shape (n_phi,)
        Pixel centres along orientation (radians, [0, 2*pi)).
    delta : ndarray, shape (n_delta,)
        Pixel centres along push direction (radians, (0, pi)).
    mu : float
        Friction coefficient; theta = atan(mu).
    psi : ndarray, shape (n_phi,)
        The vote transition curve sampled at ``phi``.
    """

    values: np.ndarray
    phi: np.ndarray
    delta: np.ndarray
    mu: float
    psi: np.ndarray

    @property
    def theta(self) -> float:
        """Friction cone half-angle (radians)."""
        return float(np.arctan(self.mu))

    @property
    def shape(self):
        return self.values.shape

    def at(self, phi, delta) -> np.ndarray:
        """The pixel value nearest to (phi, delta) (radians)."""
        i = np.clip(np.floor(np.mod(phi, TWO_PI) / (TWO_PI / len(self.phi))).astype(int),
                    0, len(self.phi) - 1)
        j = np.clip(np.floor(np.asarray(delta) / (np.pi / len(self.delta))).astype(int),
                    0, len(self.delta) - 1)
        return self.values[i, j]


def push_stability_diagram(vote: VoteCurve, mu: float, *, resolution: float = np.radians(0.5),
                           delta_resolution: float | None = None) -> PushStabilityDiagram:
    """Compute the PSD bitmap.

    Parameters
    ----------
    vote : VoteCurve
        The part's vote transition curve.
    mu : float
        Fence friction coefficient (>= 0).
    resolution : float
        Pixel size along phi (radians); default 0.5 deg.
    delta_resolution : float, optional
        Pixel size along delta (radians); default ``resolution``.

    Returns
    -------
    PushStabilityDiagram

    Raises
    ------
    FeederplanError
        When the pixels would be more than :data:`MAX_PSD_PIXELS`.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> d = push_stability_diagram(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])),
    ...                            0.0, resolution=np.radians(1))
    >>> d.shape
    (360, 180)
    >>> int(d.at(np.radians(10.5), np.radians(30))), int(d.at(np.radians(80.5), np.radians(30)))
    (-1, 1)
    """
    dres = resolution if delta_resolution is None else delta_resolution
    n_phi = max(1, int(round(TWO_PI / resolution)))
    n_delta = max(1, int(round(np.pi / dres)))
    if n_phi * n_delta > MAX_PSD_PIXELS:
        raise FeederplanError(
            f"resolution: expected at most {MAX_PSD_PIXELS} PSD pixels, got {n_phi} x {n_delta} "
            f"({np.degrees(resolution):g} x {np.degrees(dres):g} deg pixels; choose coarser ones)")
    phi = (np.arange(n_phi) + 0.5) * (TWO_PI / n_phi)
    delta = (np.arange(n_delta) + 0.5) * (np.pi / n_delta)
    theta = float(np.arctan(mu))
    psi = vote(phi)
    tau = effective_direction(delta, theta)
    values = np.empty((n_phi, n_delta), dtype=np.int8)
    rows = max(1, BLOCK_PIXELS // n_delta)
    for i in range(0, n_phi, rows):     # one block of rows at a time: bounded temporaries
        diff = psi[i:i + rows, None] - tau[None, :]
        block = values[i:i + rows]
        np.greater(diff, TIE_TOL, out=block, casting="unsafe")
        block -= diff < -TIE_TOL
    return PushStabilityDiagram(values=values, phi=phi, delta=delta, mu=float(mu), psi=psi)
