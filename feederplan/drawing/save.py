"""Saving a figure to a file: PNG, SVG or PDF, chosen by the suffix.

Pictures are :class:`matplotlib.figure.Figure` objects with an Agg canvas,
so saving needs no GUI backend; matplotlib is not imported here at all (the
figure saves itself).
"""

from __future__ import annotations

from pathlib import Path

from ..errors import ConfigError

__all__ = ["save_figure", "SAVE_SUFFIXES", "SAVE_DPI"]

#: File suffixes :func:`save_figure` writes.
SAVE_SUFFIXES = (".png", ".svg", ".pdf")
#: Raster resolution of saved figures.
SAVE_DPI = 150


def save_figure(fig, path) -> Path:
    """Save a figure as PNG, SVG or PDF (chosen by the suffix), 150 dpi, tight.

    Parameters
    ----------
    fig : matplotlib Figure (or an Axes, whose figure is saved)
    path : str or Path

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ConfigError
        When the suffix is not ``.png``, ``.svg`` or ``.pdf``.

    Examples
    --------
    >>> save_figure(None, "out.jpg")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: out.jpg: expected an output file ending in .png, .svg or .pdf, got '.jpg'
    """
    path = Path(path)
    suffix = path.suffix
    if suffix.lower() not in SAVE_SUFFIXES:
        raise ConfigError(
            f"{path}: expected an output file ending in .png, .svg or .pdf, got '{suffix}'")
    if not hasattr(fig, "savefig"):
        fig = fig.figure
    fig.savefig(path, dpi=SAVE_DPI, bbox_inches="tight", format=suffix.lower()[1:])
    return path
