"""Pictures of parts, curves, push-stability diagrams, plans and conveyor layouts.

Every ``plot_*`` function draws on a matplotlib Axes given as ``ax`` (or
creates a new Figure when ``ax`` is None), returns the Axes (the Figure for
multi-panel pictures) and never calls ``plt.show()``. matplotlib is imported
lazily, inside the functions, so ``import feederplan.drawing`` stays cheap
and works without it; new figures are :class:`matplotlib.figure.Figure`
objects with an Agg canvas, so no GUI backend is needed. The library works
in radians; every axis of a picture is in degrees, and a conveyor layout is
drawn to scale in the part's units.

Modules
-------
style
    Colours, sampling steps, new Agg figures, degree ticks, shared helpers.
save
    :func:`save_figure`: PNG, SVG or PDF by the file's suffix.
part
    :func:`plot_part`: outline, holes, hull, centre of mass, edge numbers.
curves
    :func:`plot_vote_curve`, :func:`plot_radius`, :func:`plot_diameter`:
    curves over the orientation phi.
psd
    :func:`plot_psd`, :func:`plot_epsd`, :func:`plot_epsd_slices`:
    push-stability diagrams, plain and extended over friction.
plan
    :func:`plot_plan`: a plan's trace, one panel per step.
layout
    :func:`plot_layout`: a conveyor plan's belt and fences to scale.
sweep
    :func:`plot_lengths`, :func:`plot_epsd_interval`, :func:`plot_sweep`:
    a friction sweep's plan lengths and recommended intervals.
htmlreport
    The self-contained HTML pages of a friction sweep (``feederplan sweep -o``).

Examples
--------
>>> from feederplan import drawing, make_part
>>> ax = drawing.plot_part(make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rectangle"))
>>> ax.get_title()
'rectangle  (2-fold symmetric)'
"""

from .curves import plot_diameter, plot_radius, plot_vote_curve
from .layout import plot_layout
from .part import plot_part
from .plan import plot_plan
from .psd import plot_epsd, plot_epsd_slices, plot_psd
from .save import SAVE_DPI, SAVE_SUFFIXES, figure_bytes, save_figure
from .sweep import plot_epsd_interval, plot_lengths, plot_sweep

__all__ = [
    "plot_part",
    "plot_vote_curve",
    "plot_psd",
    "plot_epsd",
    "plot_epsd_slices",
    "plot_radius",
    "plot_diameter",
    "plot_plan",
    "plot_layout",
    "plot_lengths",
    "plot_epsd_interval",
    "plot_sweep",
    "save_figure",
    "figure_bytes",
    "SAVE_SUFFIXES",
    "SAVE_DPI",
]
