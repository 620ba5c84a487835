"""The named numeric tolerances of feederplan: each with one value, in one place.

Every comparison that needs a tolerance uses one of these names (radians
for angles, the part's units for lengths unless said otherwise). A module
that needs one imports it from here, so that two modules never disagree on
the same tolerance. This module imports nothing else of the package.

Examples
--------
>>> from feederplan import tolerances
>>> tolerances.MAX_MIN_MARGIN_DEG
45.0
"""

from __future__ import annotations

import math

# --- inputs ------------------------------------------------------------------------------------
#: The largest minimum margin (degrees, exclusive) any input may ask for: part files, ``solve
#: --min-margin``, ``sweep --min-margin``. A margin is a distance from a funnel boundary, and no
#: funnel of a step that turns the part is wider than 90 deg.
MAX_MIN_MARGIN_DEG = 45.0

# --- orientations ------------------------------------------------------------------------------
#: Orientations closer than this are one orientation (planner and proof alike).
ORIENT_TOL = 1e-7
#: A tau this close to an extremum of psi is taken on both sides of it (a tie at a critical value).
CRITICAL_TAU_TOL = 1e-7
#: Final orientations within this of the plan's count as success in the re-simulation.
FINAL_TOL = 1e-6

# --- the arc planners --------------------------------------------------------------------------
#: The smallest margin a step after the first may have: shifts closer to a boundary are not used.
MARGIN_EPS = 1e-9
#: Slack of span comparisons in the chain of widest arcs (rounding of sums of angles).
SPAN_TOL = 1e-11
#: Bisection steps of every margin search (free plans and fence designs).
MARGIN_BISECTIONS = 50
#: A free plan's margin search, and the choice of fence angles along a design, stop when their
#: bracket is this narrow.
BISECTION_TOL = 1e-12
#: A fence design's margin search stops when its bracket is this narrow (each of its steps is a
#: pass over the few states that lead to a goal, so the bracket can be closed this far).
MARGIN_TOL = 1e-7
#: Fence offsets closer than this are one offset.
OFFSET_TOL = 1e-9

#: The proof for a tolerance class grows each blocked interval by the margin the planner keeps, less
#: this fraction of it: a start exactly at the margin is the planner's own boundary case.
CLASS_MARGIN_SLACK = 1e-6

#: Grid step of the extra push directions tried on curved parts.
CURVED_TAU_STEP = math.radians(2.0)

# --- outlines and parts -------------------------------------------------------------------
#: Relative tolerance (of the part's size) for matching rotated hull vertices.
SYMMETRY_TOL = 1e-7
#: Hull vertices whose turn is below this (radians) are dropped as collinear.
COLLINEAR_TOL = 1e-10
#: The centre of mass must lie at least this far (relative to size) inside the hull.
INSIDE_TOL = 1e-9
#: Relative tolerance for segments meeting end to start, scaled by
#: ``max(1, extent)`` of the outline (its largest bounding-box side).
CLOSE_TOL = 1e-9
#: Relative tolerance below which two consecutive sampled points are one
#: point, scaled like :data:`CLOSE_TOL`.
DUPLICATE_TOL = 1e-12
#: Relative tolerance of "the same z" and of "a similarity transform".
FLAT_TOL = 1e-9
#: How far |end - start| of an arc may exceed 2*pi (rounding of degrees).
SWEEP_TOL = 1e-12

# --- the mechanics ------------------------------------------------------------------------
#: Critical values closer than this (radians of theta) are merged.
CRITICAL_TOL = 1e-9
#: A push outcome this close (radians) to a stable squeeze orientation is on it.
SAME_TOL = 1e-9
#: |psi - tau| below this (radians) counts as a tie.
TIE_TOL = 1e-9
#: Crossings of psi and tau, and stationary points of the diameter, on exact curves are located to this
#: (radians).
REFINE_TOL = 1e-12
#: Flush-edge orientations closer than this (radians) are one knot (parallel edges).
KNOT_TOL = 1e-12
#: Support points this close to the extreme one are ties (relative to the part's size).
SUPPORT_TOL = 1e-12

# --- reading drawings ---------------------------------------------------------------------
#: A unit normal this close to +-z is the xy plane.
PLANE_TOL = 1e-9
#: Ends closer than CHAIN_TOL * max(1, extent) meet (extent: the drawing's
#: largest bounding-box side), unless the part file gives ``tolerance:``.
CHAIN_TOL = 1e-6

# --- pictures -----------------------------------------------------------------------------
#: Tolerance (degrees) of the plan trace's staircase: shorter pieces are
#: dropped, smaller level changes are not risers.
STAIR_TOL = 1e-9
#: A change of psi larger than this between neighbouring samples is a jump
#: (a flat edge): the line is broken there (radians).
JUMP_TOL = math.radians(3.0)
