"""Saving a figure to a file: PNG, SVG or PDF, chosen by the suffix.

Pictures are :class:`matplotlib.figure.Figure` objects with an Agg canvas,
so saving needs no GUI backend; matplotlib is not imported here at all (the
figure saves itself).
"""

from __future__ import annotations

import io
from pathlib import Path

from ..errors import ConfigError
from ..readwrite.report import write_atomic

__all__ = ["save_figure", "figure_bytes", "SAVE_SUFFIXES", "SAVE_DPI"]

#: File suffixes :func:`save_figure` writes.
SAVE_SUFFIXES = (".png", ".svg", ".pdf")
#: Raster resolution of saved figures.
SAVE_DPI = 150


def figure_bytes(fig, fmt: str = "png", dpi: int | None = None) -> bytes:
    """A figure (or an Axes' figure) rendered to bytes: png, svg or pdf."""
    if not hasattr(fig, "savefig"):
        fig = fig.figure
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=SAVE_DPI if dpi is None else dpi, bbox_inches="tight")
    return buf.getvalue()


def save_figure(fig, path) -> Path:
    """Save a figure as PNG, SVG or PDF (chosen by the suffix), 150 dpi, tight.

    The file is written whole or not at all (a temporary file renamed into place).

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
    write_atomic(str(path), figure_bytes(fig, suffix.lower()[1:]))
    return path
