"""The picture of a part: outline, holes, convex hull, centre of mass, edge numbers (polygons).

Drawn to scale in the part's units; matplotlib is imported inside
:func:`plot_part`, so importing this module stays cheap.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .style import COM_COLOR, PART_EDGE, PART_FACE, _new_axes

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..geometry.part import Part

__all__ = ["plot_part", "symmetry_title"]

#: Relative tolerance (of the part's size) below which the hull centroid is
#: considered to coincide with the centre of mass.
CENTROID_TOL = 1e-6
#: Distance (points) of the "c" and "hull centroid" labels from their markers.
LABEL_OFFSET = 7.0


def _label_placement(u):
    """Offset (points) and alignment of a label beside a marker, towards the unit vector ``u``."""
    ha = "left" if u[0] > 0.3 else "right" if u[0] < -0.3 else "center"
    va = "bottom" if u[1] > 0.3 else "top" if u[1] < -0.3 else "center"
    return dict(xytext=(LABEL_OFFSET * u[0], LABEL_OFFSET * u[1]), ha=ha, va=va)


def symmetry_title(drawn: int, planned: int | None = None) -> str:
    """The title's words on a part's symmetry: the k-fold symmetry plans use (within the tolerance
    class, as ``solve`` prints it) and, where it is more, the drawing's own.

    Examples
    --------
    >>> symmetry_title(2, 6), symmetry_title(2), symmetry_title(1, 1)
    ('6-fold symmetric within the tolerance, 2-fold as drawn', '2-fold symmetric', '')
    """
    k = drawn if planned is None else int(planned)
    if k > drawn:
        return f"{k}-fold symmetric within the tolerance, {drawn}-fold as drawn"
    return f"{drawn}-fold symmetric" if drawn > 1 else ""


def plot_part(part: "Part", ax: "Axes | None" = None, *, symmetry: int | None = None) -> "Axes":
    """Draw a part: outline, holes, convex hull, centre of mass, edge numbers.

    Parameters
    ----------
    part : Part
    ax : matplotlib Axes, optional
        Where to draw; a new Figure is made when None.
    symmetry : int, optional
        The symmetry the plans use, the planned part's of the tolerance class
        (:func:`feederplan.geometry.tolerance.tolerant_part`); the title names
        it when it is more than the drawing's (``solve`` plans a hex nut drawn
        to 0.01 mm as 6-fold). Default ``part.symmetry``.

    Returns
    -------
    Axes
        The outline is the patch with gid ``"outline"``, holes ``"hole"``;
        the hull the line ``"hull"`` (closed, ``len(part.hull) + 1`` points),
        the centre of mass the line ``"com"`` with the label ``"com-label"``,
        the hull centroid ``"hull centroid"`` with ``"hull-centroid-label"``
        (drawn only when it differs from c); the two labels sit on opposite
        sides, each away from the other marker. Texts with gid ``"edge"``
        number the hull's edges by their side index, as in
        ``Part.hull_edges()`` and ``StableOrientation.side``, for polygon
        parts only: the sides of a sampled curve (and their indices, in the
        hundreds) refer to nothing a user sees, so curved parts get none.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> ax = plot_part(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> [t.get_text() for t in ax.texts if t.get_gid() == "edge"]
    ['0', '1', '2', '3']
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Polygon as PolygonPatch

    if ax is None:
        span = part.hull.max(axis=0) - part.hull.min(axis=0)
        aspect = float(np.clip(span[0] / span[1], 0.4, 2.5))
        height = min(4.2, 6.5 / aspect)
        ax = _new_axes((height * aspect + 2.8, height + 0.6))
    size = part.size
    ax.add_patch(PolygonPatch(part.outline, closed=True, facecolor=PART_FACE,
                              edgecolor=PART_EDGE, lw=1.5, zorder=1, gid="outline",
                              label="outline"))
    for h in part.holes:
        ax.add_patch(PolygonPatch(h, closed=True, facecolor="white",
                                  edgecolor=PART_EDGE, lw=1.2, zorder=2, gid="hole"))
    hull = np.vstack([part.hull, part.hull[:1]])
    ax.plot(hull[:, 0], hull[:, 1], ls="--", color="0.35", lw=1.1, zorder=3,
            gid="hull", label="convex hull")

    # edge numbers just outside the midpoints of the real flat hull edges
    a = part.hull
    b = np.roll(a, -1, axis=0)
    d = b - a
    normal = np.column_stack([d[:, 1], -d[:, 0]])          # outward (hull is ccw)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    mid = 0.5 * (a + b) + 0.045 * size * normal
    numbered = [] if part.curved else range(len(a))
    for i in numbered:
        ax.text(mid[i, 0], mid[i, 1], str(i), ha="center", va="center", fontsize=9,
                color=PART_EDGE, zorder=5, gid="edge",
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec=PART_EDGE, lw=0.6))

    c = part.com
    hc = part.hull_centroid
    apart = float(np.linalg.norm(hc - c))
    # "c" beside its dot on the side away from the hull centroid, "hull
    # centroid" beside its cross on the other side: neither label sits by the
    # wrong marker (up and to the right when there is no cross)
    u = (c - hc) / apart if apart > CENTROID_TOL * size else np.array([0.77, 0.64])
    ax.plot([c[0]], [c[1]], marker="o", ms=7, color=COM_COLOR, mec="white", mew=1.0,
            ls="none", zorder=6, gid="com", label="centre of mass c")
    ax.annotate("c", xy=(c[0], c[1]), textcoords="offset points", color=COM_COLOR, fontsize=11,
                fontweight="bold", zorder=6, gid="com-label", **_label_placement(u))
    if apart > CENTROID_TOL * size:
        ax.plot([hc[0]], [hc[1]], marker="x", ms=6, mew=1.4, color="0.45", ls="none",
                zorder=6, gid="hull centroid", label="hull centroid")
        ax.annotate("hull centroid", xy=(hc[0], hc[1]), textcoords="offset points", color="0.4",
                    fontsize=8, zorder=6, gid="hull-centroid-label", **_label_placement(-u))

    ax.set_aspect("equal")
    pad = 0.1 * size
    lo = part.hull.min(axis=0) - pad
    hi = part.hull.max(axis=0) + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_xlabel(f"x ({part.units})")
    ax.set_ylabel(f"y ({part.units})")
    title = part.name
    words = symmetry_title(part.symmetry, symmetry)
    if words:
        title += f"  ({words})"
    ax.set_title(title)
    handles = [ax.patches[0]] + [ln for ln in ax.lines if ln.get_label()[:1] != "_"]
    if not part.curved:
        handles.insert(2, Line2D([], [], ls="none", marker="$0$", color=PART_EDGE,
                                 label="hull edge (side index)"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8,
              borderaxespad=0)
    return ax
