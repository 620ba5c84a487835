"""Shared look of every picture: colours, sampling steps, new figures, degree axes.

Everything the picture modules (:mod:`~feederplan.drawing.part`,
:mod:`~feederplan.drawing.curves`, :mod:`~feederplan.drawing.psd`,
:mod:`~feederplan.drawing.plan`, :mod:`~feederplan.drawing.layout`) have in
common: the colour key, the sampling steps and tolerances of curves, fresh
Agg-backed figures (no pyplot, no GUI backend; matplotlib is imported inside
the functions, so importing this module stays cheap), degree ticks and a few
helpers that prepare data for lines (breaks at jumps, the periodic seam at
360 deg, angles formatted in degrees).

The library works in radians; every axis of a picture is in degrees:
orientation phi and push direction delta on [0, 360] x [0, 180] (phi
horizontal, delta vertical, like the seed paper's figures 4, 7 and 8).

Colour key of the push-stability diagram (the seed paper's convention):
anticlockwise reorientation dark, clockwise light grey, translation amber;
convergent boundaries (stable orientations) solid red, divergent ones
(funnel breakpoints) dotted blue, the friction-cone lines
delta = 90 +- theta dashed green.

References
----------
.. [1] The seed paper: "Qualitative Transitions in Object Reorienting Behaviour, Part 1: The
   Effects of Varying Friction", figures 4, 7 and 8.

Examples
--------
>>> _break_at_jumps([0, 1, 2], [0, 0, 10], jump=5)[1].tolist()
[0.0, 0.0, nan, 10.0]
>>> _with_seam([0.0, 90.0]).tolist()
[0.0, 90.0, 360.0]
>>> _fmt_deg(np.pi / 2), _fmt_deg(-np.pi / 4, signed=True)
('90.0°', '-45.0°')
"""

from __future__ import annotations

import numpy as np

from ..tolerances import JUMP_TOL

__all__ = [
    "CURVE_STEP", "JUMP_TOL",
    "ANTICLOCKWISE_COLOR", "CLOCKWISE_COLOR", "TRANSLATION_COLOR", "CONE_COLOR", "CONVERGENT_COLOR",
    "DIVERGENT_COLOR", "PART_FACE", "PART_EDGE", "COM_COLOR", "CRITICAL_COLOR", "PLAN_COLOR", "TAU_HI_COLOR",
    "FENCE_COLOR", "BELT_FACE",
]

#: Curve sampling step along phi (radians).
CURVE_STEP = np.radians(0.1)

ANTICLOCKWISE_COLOR = "#3b4252"
CLOCKWISE_COLOR = "#d8d8d8"
TRANSLATION_COLOR = "#e6a700"
CONE_COLOR = "#1b9e4b"
CONVERGENT_COLOR = "#e3261b"
DIVERGENT_COLOR = "#2b8cff"
PART_FACE = "#cfe0f1"
PART_EDGE = "#1f4e79"
COM_COLOR = "#d62728"
CRITICAL_COLOR = "#d95f02"
PLAN_COLOR = "#7b3294"       # orientations possible before / after a plan step
TAU_HI_COLOR = "0.62"        # the push function at the other end of a friction range
FENCE_COLOR = "#2f2f2f"
BELT_FACE = "#eceff3"


def _new_axes(figsize=(6.4, 4.8), projection=None):
    """A fresh Axes on a new Agg-backed Figure (no GUI backend, no pyplot)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if projection == "3d":
        import mpl_toolkits.mplot3d  # noqa: F401  (registers the projection)

        # constrained layout would give the 3-D box the whole figure and cut
        # off the labels drawn beside it
        fig = Figure(figsize=figsize)
        fig.subplots_adjust(left=0.12, right=0.97, bottom=0.02, top=0.95)
    else:
        fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig.add_subplot(projection=projection)


def _new_figure(figsize):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _degree_ticks(ax, *, x=True, y=False):
    """Tick phi every 45 deg on [0, 360] and delta every 30 deg on [0, 180]."""
    if x:
        ax.set_xlim(0.0, 360.0)
        ax.set_xticks(np.arange(0, 361, 45))
    if y:
        ax.set_ylim(0.0, 180.0)
        ax.set_yticks(np.arange(0, 181, 30))


def _break_at_jumps(x, y, jump):
    """Insert a NaN point between neighbouring samples whose y differs by more
    than ``jump``, so a line drawn through them breaks there."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    cut = np.nonzero(np.abs(np.diff(y)) > jump)[0] + 1
    xm = 0.5 * (x[cut - 1] + x[cut])
    return np.insert(x, cut, xm), np.insert(y, cut, np.nan)


def _with_seam(phi_deg, tol=1e-9):
    """Repeat points at phi = 0 at phi = 360 (the diagram is periodic)."""
    phi_deg = np.asarray(phi_deg, dtype=float)
    return np.concatenate([phi_deg, phi_deg[phi_deg <= tol] + 360.0])


def _fmt_deg(x, signed=False):
    return f"{np.degrees(x):+.1f}°" if signed else f"{np.degrees(x):.1f}°"
