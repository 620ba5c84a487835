"""The report of a solid's feeder: its poses with their odds, margins and toppling limits, a plan for each.

:func:`solid_table` is what ``feederplan solve part.stl`` prints and
:func:`solid_dict` its ``--json`` object::

    {"solid", "units", "triangles", "volume", "com", "mass", "mu", "support_mu", "fence_height",
     "target_pose" (1-based, or null), "target_share",
     "poses": [{"pose", "probability", "normal", "alike_normals" (the faces merged into this pose),
                "solid_angle_sr", "tipping_margin_deg", "height",
                "fence_height", "max_fence_height" (no toppling below; null: none topples it), "topples",
                "plan": {...the planar JSON...} | null, "reason",
                "under_target_deg": the orientations of this pose's silhouette after the target's fences
                                    (null for the target itself and for poses that roll)}]}

sorted by odds, ``normal`` the resting face's outward normal in the solid's frame.
"""

from __future__ import annotations

import numpy as np

from ..planning.solids import SolidPlan
from .report import plan_table

__all__ = ["solid_dict", "solid_json", "solid_table"]


def _g(x, nd=4) -> str:
    v = float(x)
    return "0" if abs(v) < 1e-12 else f"{v:.{nd}g}"


def _vec(v, nd=4) -> str:
    return "(" + ", ".join(_g(x, nd) for x in v) + ")"


def _plan_words(pp) -> str:
    if pp.plan is None:
        return pp.reason.split(" (")[0] if pp.reason.startswith("rolls") else "no plan"
    p = pp.plan
    m = "-" if not np.isfinite(p.margin) else f"{np.degrees(p.margin):.2f}"
    return f"{p.length} {p.feeder.noun(p.length)}, margin {m}"


def solid_dict(sp: SolidPlan) -> dict:
    """The JSON-ready description of a solid's poses and plans (degrees)."""
    s = sp.solid
    poses = []
    for k, pp in enumerate(sp.poses, 1):
        t = pp.topple
        poses.append({
            "pose": k, "probability": pp.pose.probability, "normal": [float(x) for x in pp.pose.normal],
            "alike_normals": [[float(x) for x in n] for n in pp.pose.alike],
            "solid_angle_sr": pp.pose.solid_angle, "tipping_margin_deg": float(np.degrees(pp.pose.tipping_margin)),
            "height": pp.height, "fence_height": pp.fence_height,
            "max_fence_height": None if t is None or not np.isfinite(t.max_height) else t.max_height,
            "topples": bool(pp.topples), "plan": None if pp.plan is None else pp.plan.to_dict(),
            "reason": pp.reason or None,
            "under_target_deg": (None if not sp.under_target or sp.under_target[k - 1] is None
                                 else [float(np.degrees(x)) for x in sp.under_target[k - 1]])})
    return {"solid": s.name, "units": s.units, "triangles": s.n_triangles, "volume": s.volume,
            "com": [float(x) for x in s.com], "mass": s.mass, "mu": sp.friction.to_json(), "support_mu": sp.support_mu,
            "fence_height": sp.fence_height, "target_pose": None if sp.target is None else sp.target + 1,
            "target_share": sp.target_share, "poses": poses}


def solid_json(sp: SolidPlan) -> str:
    import json  # noqa: PLC0415

    return json.dumps(solid_dict(sp), indent=2)


def solid_table(sp: SolidPlan, *, pose_asked: bool = False) -> str:
    """The readable report: the poses, the target and the share that reaches it, and each pose's plan."""
    s = sp.solid
    u = s.units
    mass = f", mass {s.mass:.4g} kg" if s.mass is not None else ""
    lines = [f"solid {s.name}: {s.n_triangles} triangles, volume {_g(s.volume, 6)} {u}^3, centre of mass "
             f"{_vec(s.com, 6)}{' (given)' if s.com_given else ''}{mass}",
             f"{len(sp.poses)} stable pose{'s' * (len(sp.poses) != 1)} (quasi-static odds: the solid angle, seen "
             "from the centre of mass, of the directions that fall onto each face"
             + ("; faces alike under the solid's symmetry merged, their odds summed)"
                if any(pp.pose.alike for pp in sp.poses) else ")"),
             f"{'pose':>4} {'odds':>7} {'faces':>5}  {'normal (solid frame)':<24} {'tips at':>8} {'height':>8} "
             f"{'topples above':>13}  plan"]
    for k, pp in enumerate(sp.poses, 1):
        t = pp.topple
        top = "-" if t is None else ("never" if not np.isfinite(t.max_height) or t.max_height >= pp.height
                                     else _g(t.max_height))
        mark = " <- target" if sp.target == k - 1 else ""
        lines.append(f"{k:4d} {pp.pose.probability:7.2%} {1 + len(pp.pose.alike):5d}  {_vec(pp.pose.normal, 3):<24} "
                     f"{np.degrees(pp.pose.tipping_margin):7.2f}d {_g(pp.height):>8} {top:>13}  "
                     f"{_plan_words(pp)}{mark}")
    lines.append("odds: quasi-static (no bounce); tips at: the smallest tilt that takes the centre of mass over an "
                 f"edge; topples above: fence contact height ({u}) above which a push may tip the pose over "
                 f"(belt mu {sp.support_mu:g}; the fence friction's help not counted)")
    rolling = [pp for pp in sp.poses if pp.part is None and pp.reason.startswith("rolls")]
    if rolling:
        share = sum(pp.pose.probability for pp in rolling)
        facets = sum(1 + len(pp.pose.alike) for pp in rolling)
        lines.append(f"note: {share:.2%} of the parts land on {facets} facet{'s' * (facets != 1)} that tip at under "
                     "1 deg: facets of a curved surface, on which the part rolls; not planned")
    for k, pp in enumerate(sp.poses, 1):
        if pp.plan is None and not pp.reason.startswith("rolls"):
            lines.append(f"note: pose {k}: {pp.reason}")
    for k, pp in enumerate(sp.poses, 1):
        if pp.topples:
            lines.append(f"warning: pose {k}: a fence {_g(pp.fence_height)} {u} high may topple it (keep the fence "
                         f"contact below {_g(pp.topple.max_height)} {u}, or give fence_height:)")
    if sp.target is None:
        lines.append("target: none (no pose has a plan)")
        return "\n".join(lines)
    tp = sp.poses[sp.target]
    how = "picked by --pose" if pose_asked else "the likeliest pose with a plan; --pose N picks another"
    lines.append(f"target: pose {sp.target + 1} ({how}), normal {_vec(tp.pose.normal, 3)} down")
    lines.append(f"share: {sp.target_share:.2%} of incoming parts leave in pose {sp.target + 1} at orientation "
                 f"{np.degrees(tp.plan.final):.3f} deg (pose odds {tp.pose.probability:.2%} x plan success "
                 f"{tp.success:.2%})")
    others = [(k, pp) for k, pp in enumerate(sp.poses, 1) if k - 1 != sp.target]
    if others:
        rest = 1.0 - sp.target_share
        lines.append(f"others: {rest:.2%} arrive with another face down; the target's fences do not turn them "
                     "over (reject or recirculate them, or a feeder per pose: its plan below); under the "
                     "target's fences:")
        for k, pp in others:
            X = sp.under_target[k - 1] if sp.under_target else None
            if X is None:
                what = ("not on a flat face (it rolls)" if pp.reason.startswith("rolls")
                        else pp.reason if pp.part is None else "not computed")
            elif len(X) == 1:
                what = f"oriented too: one orientation, {np.degrees(X[0]):.3f} deg of its own silhouette"
            else:
                shown = ", ".join(f"{np.degrees(x):.2f}" for x in X[:6]) + (", ..." if len(X) > 6 else "")
                what = f"{len(X)} orientations ({shown} deg)"
            lines.append(f"  pose {k} ({pp.pose.probability:.2%}): {what}")
    for k, pp in enumerate(sp.poses, 1):
        if pp.plan is None:
            continue
        lines.append("")
        lines.append(f"pose {k}{' (target)' if sp.target == k - 1 else ''}: the silhouette up to "
                     f"{_g(pp.fence_height)} {u}, centre of mass at {_vec(pp.part.com)}")
        lines.append(plan_table(pp.plan))
    return "\n".join(lines)
