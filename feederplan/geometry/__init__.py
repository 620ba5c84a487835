"""Geometry: outline segments, their sampling, and parts with their hull and centre of mass.

The bottom layer of feederplan: it imports nothing from the package but
:mod:`feederplan.errors`. The frames and conventions of the whole package are
stated once, in :mod:`feederplan.geometry.part`.

Modules
-------
segments
    Outline segments: :class:`Line`, :class:`Arc`, :class:`EllipticalArc`,
    :class:`QuadraticBezier`, :class:`CubicBezier`.
sampling
    Closure checks and dense sampling of segments into a polygon
    (:func:`check_closed`, :func:`sample_segments`, :class:`SampledOutline`).
support
    Support points: the exact contact of a straight fence with a segment.
transform
    Affine images and reversal of segments (used by the CAD readers).
part
    Parts: outline, holes, convex hull, centre of mass and symmetry
    (:func:`make_part`, :class:`Part`).
radius
    The radius function: height of the centre of mass above the fence.
resolution
    Lengths rounded to what the part's size resolves, for human-readable text.

Reading outlines from files (YAML segments, SVG path data, DXF and SVG
drawings) is :mod:`feederplan.readwrite`'s job.

Examples
--------
A half disc, its arc sampled at 0.25 degrees per side:

>>> import math
>>> from feederplan.geometry import Arc, Line, make_part, sample_segments
>>> half = sample_segments([Arc((0, 0), 1.0, 0.0, math.pi), Line((-1, 0), (1, 0))])
>>> part = make_part(half.points, outline_curved=half.curved)
>>> round(part.area, 5), round(float(part.com[1]), 5)   # pi / 2 and 4 / (3 pi)
(1.57079, 0.42441)
"""

from .._lazy import lazy_exports

# names load their module on first use: importing one module of the package loads no other
__getattr__, __dir__, __all__ = lazy_exports(__name__, {
    "Part": "part", "make_part": "part", "radius_function": "radius", "SampledOutline": "sampling",
    "check_closed": "sampling", "sample_segments": "sampling", "Arc": "segments", "CubicBezier": "segments",
    "EllipticalArc": "segments", "Line": "segments", "QuadraticBezier": "segments", "Segment": "segments",
    "support_point": "support", "reverse_segment": "transform", "transform_segments": "transform",
})

