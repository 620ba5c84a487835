"""From a solid to a feeder: a planar plan for each stable pose, the pose to target, and what reaches it.

:func:`plan_solid` takes a :class:`~feederplan.geometry.solid.Solid`, finds its
stable poses and their quasi-static odds (:mod:`feederplan.mechanics.poses`),
and for each pose builds the planar part the fences see (the silhouette of
the solid on the belt up to the fence height, with the centre of mass
projected: :func:`pose_part`), plans it with :func:`~feederplan.planning.solver.solve`
(proved for its tolerance class, as any planar part), and bounds the fence
height that keeps the pose from toppling (:mod:`feederplan.mechanics.toppling`).

A pose whose tipping margin is below ``min_tipping_margin`` is not planned: it
is a facet of a finely tessellated curved surface (a cylinder's side), on
which the part rolls rather than rests.

The design targets one pose (the likeliest one that has a plan, unless
asked otherwise): of the incoming parts, the pose's odds times the plan's
verified success fraction leave in the target orientation; parts in other
poses leave in those poses (another face down), in the orientations the
target's fences leave their silhouettes in (``under_target``), and need
rejecting or recirculating.

Examples
--------
>>> from feederplan.geometry.solid import box_mesh, make_solid
>>> from feederplan.mechanics.friction import Friction
>>> sp = plan_solid(make_solid(*box_mesh(30, 20, 10), name="block"), Friction(0.3), n_starts=1000)
>>> [(round(p.pose.probability, 3), len(p.pose.alike), p.plan.length) for p in sp.poses]   # faces alike merged
[(0.645, 1, 2), (0.243, 1, 2), (0.112, 1, 2)]
>>> round(sp.target_share, 3)
0.645
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..errors import ConfigError, GeometryError, NoPlanError
from ..geometry.part import Part, make_part
from ..geometry.solid import Solid, silhouette
from ..geometry.tolerance import DEFAULT_RELATIVE_TOLERANCE, Tolerance
from ..mechanics.friction import Friction
from ..mechanics.poses import Pose, stable_poses
from ..mechanics.toppling import DEFAULT_SUPPORT_MU, ToppleLimit, topple_height
from .feeder import FeederSpec
from .plan import Plan

__all__ = ["PosePlan", "SolidPlan", "plan_solid", "pose_part", "MIN_TIPPING_MARGIN"]

#: Poses that tip over at a smaller tilt (radians) are facets of a tessellated curve: the part rolls there.
MIN_TIPPING_MARGIN = np.radians(1.0)


@dataclass(frozen=True, eq=False)
class PosePlan:
    """One stable pose with the planar part the fences see, its plan and its toppling limit.

    Attributes
    ----------
    pose : Pose
    part : Part or None
        The silhouette as a planar part (None for a pose on which the part rolls).
    plan : Plan or None
        Its shortest proved plan; None with ``reason`` saying why.
    reason : str
        Why there is no plan ("" when there is one).
    topple : ToppleLimit or None
    height : float
        The pose's height above the belt (the part's units).
    fence_height : float
        The fence height the silhouette was taken at (the pose's height when none was given).
    """

    pose: Pose
    part: Optional[Part]
    plan: Optional[Plan]
    reason: str
    topple: Optional[ToppleLimit]
    height: float
    fence_height: float

    @property
    def topples(self) -> bool:
        """True when a fence contact at ``fence_height`` may topple the pose."""
        return self.topple is not None and self.fence_height >= self.topple.max_height

    @property
    def success(self) -> float:
        """The plan's verified success fraction (0 without a plan)."""
        return 0.0 if self.plan is None else float(self.plan.verification.success_fraction)


@dataclass(frozen=True, eq=False)
class SolidPlan:
    """The poses of a solid, each with its plan, and the pose the design targets.

    Attributes
    ----------
    solid : Solid
    poses : tuple of PosePlan
        Likeliest first.
    target : int or None
        Index into ``poses`` of the pose the design targets (None when no pose has a plan).
    friction : Friction
    support_mu : float
    fence_height : float or None
        As given (None: each pose's whole height).
    under_target : tuple
        For each pose, what the target's fences do to it: the orientations (radians, of that pose's
        own silhouette) its parts may end in, exactly (a proof's composition of the target's steps on
        that silhouette, the drawing taken as exact); None for the target itself, a pose without a
        planar part, or when there is no target.
    """

    solid: Solid
    poses: tuple
    target: Optional[int]
    friction: Friction
    support_mu: float
    fence_height: Optional[float]
    under_target: tuple = ()

    @property
    def target_share(self) -> float:
        """The share of incoming parts that leave in the target pose and orientation."""
        if self.target is None:
            return 0.0
        p = self.poses[self.target]
        return p.pose.probability * p.success


def pose_part(solid: Solid, pose: Pose, *, fence_height: Optional[float] = None, name: str = "") -> Part:
    """The planar part the fences see of ``solid`` in ``pose``: its silhouette up to ``fence_height``, CoM projected.

    A slice below the fence height may be in several pieces (a part resting on the two ends of an
    arch): a straight fence touches only their convex hull, which is then the outline.

    Raises
    ------
    GeometryError
        The silhouette is not a valid part (a solid of several bodies).
    """
    shadow = silhouette(solid, pose.rotation, height=fence_height, pieces=fence_height is not None)
    if shadow.geom_type == "MultiPolygon":
        shadow = shadow.convex_hull
    shadow = shadow.simplify(1e-9 * solid.size)      # collinear points of the triangles' edges
    outline = np.asarray(shadow.exterior.coords)[:-1]
    holes = [np.asarray(r.coords)[:-1] for r in shadow.interiors]
    return make_part(outline, holes=holes, com=pose.com_belt[:2], name=name or solid.name, units=solid.units,
                     where=f"{solid.source or solid.name}: pose on facet {pose.facet}", source=solid.source)


def plan_solid(solid: Solid, friction: Friction, spec: Optional[FeederSpec] = None, *,
               tolerance: Optional[Tolerance] = None, fence_height: Optional[float] = None,
               support_mu: float = DEFAULT_SUPPORT_MU, n_starts: int = 10_000, target: Optional[int] = None,
               min_tipping_margin: float = MIN_TIPPING_MARGIN, merge: bool = True,
               where: str = "feeder") -> SolidPlan:
    """Plan a feeder for every stable pose of ``solid``.

    Parameters
    ----------
    solid : Solid
    friction : Friction
        Fence friction (one value or a range), as for a planar part.
    spec : FeederSpec, optional
        The feeder (default free pushes).
    tolerance : Tolerance, optional
        The tolerance class every pose's plan is proved for (the part's units);
        default :data:`~feederplan.geometry.tolerance.DEFAULT_RELATIVE_TOLERANCE` of the solid's size.
    fence_height : float, optional
        The fences' height above the belt; default each pose's whole height.
    support_mu : float
        Belt friction, for toppling.
    target : int, optional
        Index (into the poses, likeliest first) of the pose to design for; default the likeliest with a plan.
    min_tipping_margin : float
        Poses that tip at a smaller tilt (radians) are not planned (the part rolls there).
    merge : bool
        Merge poses alike under the solid's symmetry, their odds summed
        (:func:`~feederplan.mechanics.poses.merge_alike`), and every pose on which the part rolls
        into one (the likeliest stands for them, the others' normals in its ``alike``).

    Raises
    ------
    ConfigError
        ``target`` names no pose, or a pose without a plan.
    """
    from .solver import solve  # noqa: PLC0415

    if tolerance is None:
        t = DEFAULT_RELATIVE_TOLERANCE * solid.size
        tolerance = Tolerance(t, t)
    out = []
    poses = stable_poses(solid)
    if merge:       # poses alike merged; the facets of curved surfaces, on which the part rolls, in one line
        from dataclasses import replace  # noqa: PLC0415

        from ..mechanics.poses import merge_alike  # noqa: PLC0415
        rolling = [p for p in poses if p.tipping_margin < min_tipping_margin]
        poses = list(merge_alike(solid, [p for p in poses if p.tipping_margin >= min_tipping_margin]))
        if rolling:
            poses.append(replace(rolling[0], probability=sum(p.probability for p in rolling),
                                 basin=tuple(f for p in rolling for f in p.basin),
                                 alike=tuple(p.normal for p in rolling[1:])))
            poses.sort(key=lambda p: -round(p.probability, 12))
    for k, pose in enumerate(poses):
        R = pose.rotation
        z = solid.vertices @ R[2]
        height = float(z.max() - z.min())
        h = height if fence_height is None else min(float(fence_height), height)
        if pose.tipping_margin < min_tipping_margin:
            out.append(PosePlan(pose, None, None, f"rolls: it tips at {np.degrees(pose.tipping_margin):.2g} deg "
                                f"(a facet of a curved surface; below {np.degrees(min_tipping_margin):g} deg)",
                                None, height, h))
            continue
        try:
            part = pose_part(solid, pose, fence_height=fence_height, name=f"{solid.name} pose {k + 1}")
        except GeometryError as err:
            out.append(PosePlan(pose, None, None, f"no planar part: {err}", None, height, h))
            continue
        topple = topple_height(pose.support, part.hull, pose.com_belt[:2], mu_fence=float(friction.mu_lo),
                               mu_support=support_mu)
        try:
            plan = solve(part, friction, spec, n_starts=n_starts, tolerance=tolerance, where=where)
            reason = ""
        except NoPlanError as err:
            plan, reason = None, str(err)
        out.append(PosePlan(pose, part, plan, reason, topple, height, h))
    if target is None:
        target = next((i for i, p in enumerate(out) if p.plan is not None), None)
    else:
        if not 0 <= target < len(out):
            raise ConfigError(f"--pose: expected a pose from 1 to {len(out)}, got {target + 1}")
        if out[target].plan is None:
            raise ConfigError(f"--pose: pose {target + 1} has no plan ({out[target].reason}); pick another")
    return SolidPlan(solid=solid, poses=tuple(out), target=target, friction=friction, support_mu=float(support_mu),
                     fence_height=None if fence_height is None else float(fence_height),
                     under_target=tuple(_under(pp, out[target].plan, friction) if target is not None and i != target
                                        else None for i, pp in enumerate(out)))


def _under(pp: PosePlan, plan: Plan, friction: Friction):
    """The orientations a pose's parts end in under another pose's plan (None if it has no planar part)."""
    from ..mechanics.vote import vote_curve  # noqa: PLC0415
    from .verify import prove_plan  # noqa: PLC0415

    if pp.part is None or not plan.steps:
        return None
    proof = prove_plan(vote_curve(pp.part), pp.part.period, plan.model, plan.steps, plan.final, friction, part=pp.part)
    return tuple(float(x) for x in proof.sets[-1]) if len(proof.sets) == len(plan.steps) else None
