"""``feederplan show | psd | vote | radius | diameter | epsd``: pictures of one part.

The six picture commands share one module: each reads the part, calls one
function of :mod:`feederplan.mechanics` and one of :mod:`feederplan.drawing`,
and writes the figure with -o, saying so on stderr
(:func:`feederplan.cli.common.report_written`); ``show`` prints its
description on stdout.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError
from .common import (
    PICTURE_SUFFIXES,
    add_part_command,
    add_tolerance_options,
    check_output,
    load_part,
    report_written,
    save_picture,
    tolerance_for,
)

__all__ = ["register"]


class _ResolvedPart:
    """A read-only view of a part for text: centre of mass and hull centroid without float noise.

    Everything else is the part's own; the two computed points are rounded
    by :func:`feederplan.geometry.resolution.resolve_lengths` to what the
    part's size resolves, so a part centred at the origin reads ``(0, 0)``,
    not ``(4.132e-16, -1.881e-16)``. JSON output does not use it.
    """

    def __init__(self, part):
        from ..geometry.resolution import resolve_lengths

        self._part = part
        self.com = resolve_lengths(part.com, part.size)
        self.hull_centroid = resolve_lengths(part.hull_centroid, part.size)

    def __getattr__(self, name):
        return getattr(self._part, name)


def _cmd_show(args):
    from ..mechanics.vote import vote_curve
    from ..readwrite.report import part_summary

    check_output(args.output, PICTURE_SUFFIXES, "-o")
    pf, _ = load_part(args)
    from ..geometry.tolerance import tolerant_part

    tp = tolerant_part(pf.part, tolerance_for(args, pf))
    vote = vote_curve(tp.part)
    if args.output:
        from .. import drawing
        ax = drawing.plot_part(pf.part, symmetry=tp.part.symmetry)
        save_picture(ax.figure, args.output)
        report_written(f"picture of {pf.part.name}", args.output)
    print(part_summary(_ResolvedPart(pf.part), vote, tp))
    if pf.note:
        print(f"read from {pf.note}")
    return 0


def _cmd_psd(args):
    from ..mechanics.psd import push_stability_diagram
    from ..mechanics.vote import vote_curve

    check_output(args.output, PICTURE_SUFFIXES, "-o")
    if not 0.01 <= args.resolution <= 10:
        raise ConfigError(f"--resolution: expected degrees from 0.01 to 10, got {args.resolution:g}")
    pf, friction = load_part(args)
    if friction.is_range:
        raise ConfigError(f"--mu: a PSD is drawn for one friction value, got the range {friction}")
    from .. import drawing
    from ..drawing.psd import psd_pixel_limit

    # pixels finer than the picture's own are never seen: compute at most those
    asked = np.radians(args.resolution)
    finest = psd_pixel_limit()
    res_phi, res_delta = max(asked, finest[0]), max(asked, finest[1])
    vote = vote_curve(pf.part)
    psd = push_stability_diagram(vote, friction.mu_lo, resolution=res_phi, delta_resolution=res_delta)
    ax = drawing.plot_psd(psd, vote)
    save_picture(ax.figure, args.output)
    if res_phi > asked or res_delta > asked:
        pixels = (f"{np.degrees(res_phi):.3g} x {np.degrees(res_delta):.3g} deg, the finest the picture "
                  f"shows; {args.resolution:g} deg asked")
    else:
        pixels = f"{args.resolution:g} deg"
    report_written(f"PSD of {pf.part.name} at mu = {friction.mu_lo:g}: {psd.shape[0]} x {psd.shape[1]} pixels "
                   f"({pixels})", args.output)
    return 0


def _cmd_vote(args):
    from ..mechanics.vote import vote_curve

    check_output(args.output, PICTURE_SUFFIXES, "-o")
    pf, friction = load_part(args)
    from .. import drawing
    ax = drawing.plot_vote_curve(vote_curve(pf.part), friction.mu_hi)
    save_picture(ax.figure, args.output)
    report_written(f"vote transition curve of {pf.part.name}", args.output)
    return 0


def _part_picture(args, plot_name: str, what: str):
    """Draw one picture of the part (``drawing.<plot_name>(part)``) to -o."""
    check_output(args.output, PICTURE_SUFFIXES, "-o")
    pf, _ = load_part(args)
    from .. import drawing
    ax = getattr(drawing, plot_name)(pf.part)
    save_picture(ax.figure, args.output)
    report_written(f"{what} of {pf.part.name}", args.output)
    return 0


def _cmd_radius(args):
    return _part_picture(args, "plot_radius", "radius function")


def _cmd_diameter(args):
    return _part_picture(args, "plot_diameter", "diameter function")


def _cmd_epsd(args):
    from ..mechanics.critical import extended_psd
    from ..mechanics.vote import vote_curve

    check_output(args.output, PICTURE_SUFFIXES, "-o")
    if not (np.isfinite(args.mu_max) and args.mu_max > 0):
        raise ConfigError(f"--mu-max: expected a number > 0, got {args.mu_max:g}")
    pf, _ = load_part(args)
    vote = vote_curve(pf.part)
    e = extended_psd(vote, args.mu_max)
    from .. import drawing
    if args.slices:
        mus = np.linspace(0, args.mu_max, 6)
        fig = drawing.plot_epsd_slices(e, vote, mus)
    else:
        fig = drawing.plot_epsd(e).figure
    save_picture(fig, args.output)
    crit = ", ".join(f"{m:.6g}" for m in e.critical_mu) or "none"
    report_written(f"extended PSD of {pf.part.name} for mu in [0, {args.mu_max:g}] (critical mu: {crit})",
                   args.output)
    return 0


def register(sub) -> None:
    """Add the picture commands to the subparsers ``sub``."""
    s = add_part_command(sub, "show", "describe a part; draw it with -o", _cmd_show)
    s.add_argument("-o", "--output", help="picture file (.png, .svg, .pdf)")
    add_tolerance_options(s)
    s = add_part_command(sub, "psd", "draw the push-stability diagram", _cmd_psd)
    s.add_argument("--mu", help="friction coefficient (overrides the file)")
    s.add_argument("--resolution", type=float, default=0.5,
                   help="pixel size in degrees (default 0.5; pixels finer than the picture's, "
                   "about 0.27 deg, are drawn at the picture's)")
    s.add_argument("-o", "--output", required=True, help="picture file (.png, .svg, .pdf)")
    s = add_part_command(sub, "vote", "draw the vote transition curve with the friction-cone lines", _cmd_vote)
    s.add_argument("--mu", help="friction coefficient (overrides the file)")
    s.add_argument("-o", "--output", required=True, help="picture file")
    s = add_part_command(sub, "radius", "draw the radius function", _cmd_radius)
    s.add_argument("-o", "--output", required=True, help="picture file")
    s = add_part_command(sub, "diameter", "draw the diameter function and the squeeze function (parallel jaws)",
                         _cmd_diameter)
    s.add_argument("-o", "--output", required=True, help="picture file")
    s = add_part_command(sub, "epsd", "draw the extended PSD over friction", _cmd_epsd)
    s.add_argument("--mu-max", type=float, default=2.5, help="top of the friction axis (default 2.5)")
    s.add_argument("--slices", action="store_true", help="a stack of PSD slices instead of the 3-D view")
    s.add_argument("-o", "--output", required=True, help="picture file")
