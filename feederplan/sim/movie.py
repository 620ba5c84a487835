"""A simulated push or plan run as a movie seen from above (GIF or MP4).

:func:`write_movie` draws each push of a run (:func:`feederplan.sim.runs.run_plan`,
:func:`feederplan.sim.push.push_once`) in its own fence frame. Drawing only:
matplotlib is imported inside the function.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import FeederplanError
from ..geometry.part import Part
from ..planning.model import feeder_model
from .push import PushResult
from .runs import StepRun

__all__ = ["write_movie"]


#: Most frames drawn for one push in a movie.
MOVIE_FRAMES_PER_STEP = 40


def _step_title(plan_model: str, k: int, n: int, s: StepRun) -> str:
    what = f"push at delta = {np.degrees(s.delta):.1f} deg"
    head = f"{feeder_model(plan_model).nouns[0]} {k + 1}/{n}: {what}"
    meas = "jammed" if s.jammed else ("did not settle" if s.rolled else
                                      f"-> {np.degrees(s.measured):.1f} deg")
    pred = "" if not math.isfinite(s.predicted) else f" (rules: {np.degrees(s.predicted):.1f})"
    return f"{head}\nfrom {np.degrees(s.phi_in):.1f} deg {meas}{pred}"


def _movie_writer(path, fps: int):
    """(path, writer) of a movie file: Pillow for ``.gif``, ffmpeg for ``.mp4``.

    Raises
    ------
    FeederplanError
        Another suffix, or ``.mp4`` without ffmpeg on the PATH.
    """
    from pathlib import Path

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise FeederplanError(f"movie: expected a .gif or .mp4 file name, got {str(path)!r}")
    from matplotlib import animation

    if suffix == ".gif":
        return path, animation.PillowWriter(fps=fps)
    if not animation.writers.is_available("ffmpeg"):
        raise FeederplanError(f"movie: writing {str(path)!r} needs ffmpeg on the PATH; "
                              "install it or write a .gif")
    return path, animation.FFMpegWriter(fps=fps)


def write_movie(part: Part, run, path, *, fps: int = 20, dpi: int = 80,
                frames_per_step: int = MOVIE_FRAMES_PER_STEP):
    """Animate a simulated run seen from above (GIF or MP4).

    Each push is drawn in the frame of its own fence at the push's start:
    the part's true outline (with its holes) moves and turns, the fence
    (grey) advances in direction delta, and the title names the step, its
    push direction and the measured and predicted orientations.

    Parameters
    ----------
    part : Part
    run : PlanRun or PushResult
        A run from :func:`~feederplan.sim.runs.run_plan` /
        :func:`~feederplan.sim.report.simulate_plan` (``report.runs[i]``) or a
        single push from :func:`~feederplan.sim.push.push_once`.
    path : str or path-like
        ``.gif`` (Pillow) or ``.mp4`` (needs ffmpeg on the PATH).
    fps, dpi : int
    frames_per_step : int
        Poses are subsampled to at most this many frames per push.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    FeederplanError
        An unknown suffix, ``.mp4`` without ffmpeg, or a run without poses.
    """
    path, writer = _movie_writer(path, fps)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon as PolygonPatch

    if isinstance(run, PushResult):
        fake = StepRun(index=0, phi_in=run.phi0, delta=run.delta, measured=run.phi,
                       predicted=math.nan, possible=(), sense=run.sense, rolled=run.rolled, push=run)
        steps, model = [fake], "push"
    else:
        steps, model = [s for s in run.steps if s.push is not None], run.model
    if not steps or any(len(s.push.poses) == 0 for s in steps):
        raise FeederplanError("movie: expected a run with recorded poses, got none")

    size = part.size
    rings = [np.asarray(part.outline, float) - part.com] + [np.asarray(h, float) - part.com
                                                           for h in part.holes]
    fig = Figure(figsize=(6.0, 5.0))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    ax.set_xlabel(f"x ({part.units}, fence frame at the push's start)")
    ax.set_ylabel(f"y ({part.units})")
    fence = PolygonPatch(np.zeros((4, 2)), closed=True, facecolor="0.6", edgecolor="0.3")
    shell = PolygonPatch(np.zeros((3, 2)), closed=True, facecolor="tab:blue", alpha=0.6,
                         edgecolor="navy")
    holes = [PolygonPatch(np.zeros((3, 2)), closed=True, facecolor="white", edgecolor="navy")
             for _ in part.holes]
    for patch in (fence, shell, *holes):
        ax.add_patch(patch)
    (com_dot,) = ax.plot([], [], "k+", ms=8)
    title = ax.set_title("\n", fontsize=10)
    fig.subplots_adjust(left=0.12, right=0.97, bottom=0.11, top=0.86)
    with writer.saving(fig, str(path), dpi):
        for k, s in enumerate(steps):
            P, F = s.push.poses, s.push.fence
            idx = np.unique(np.linspace(0, len(P) - 1, min(frames_per_step, len(P))).astype(int))
            # axes: everything the part and the fence's working face visit
            xs = np.concatenate([P[:, 1] - size, P[:, 1] + size])
            ys = np.concatenate([P[:, 2] - size, P[:, 2] + size, F[:, 1] - 0.3 * size])
            ax.set_xlim(xs.min(), xs.max())
            ax.set_ylim(ys.min(), ys.max())
            title.set_text(_step_title(model, k, len(steps), s))
            half = 10.0 * (xs.max() - xs.min())
            for i in idx:
                t, x, y, a = P[i]
                c, sn = math.cos(a), math.sin(a)
                rot = np.array([[c, -sn], [sn, c]])
                placed = [r @ rot.T + (x, y) for r in rings]
                shell.set_xy(placed[0])
                for patch, h in zip(holes, placed[1:]):
                    patch.set_xy(h)
                fx, fy = F[i]
                fence.set_xy([(fx - half, fy), (fx + half, fy), (fx + half, fy - 0.3 * size),
                              (fx - half, fy - 0.3 * size)])
                com_dot.set_data([x], [y])
                writer.grab_frame()
    return path


#: Most frames drawn for a whole belt run.
BELT_MOVIE_FRAMES = 240


def write_belt_movie(part: Part, plan, run, path, *, fps: int = 20, dpi: int = 80,
                     frames: int = BELT_MOVIE_FRAMES):
    """Animate one start of the belt rig (:func:`feederplan.sim.belt.run_belt`) seen from above.

    Drawn in the layout's frame (the belt moving right under still fences,
    as ``--layout`` draws it): the belt's edges, every fence (with its tail,
    if any) as the rig has it, and the part's true outline moving along its
    recorded path; the title names the fence the part touches and its
    orientation relative to that fence.

    Parameters
    ----------
    part : Part
    plan : Plan
        The conveyor design the run is of.
    run : BeltRun
        With its poses (``keep_poses=True``).
    path : str or path-like
        ``.gif`` (Pillow) or ``.mp4`` (ffmpeg).
    fps, dpi, frames : int

    Returns
    -------
    pathlib.Path

    Raises
    ------
    FeederplanError
        An unknown suffix, ``.mp4`` without ffmpeg, or a run without poses.
    """
    from ..planning.layout import START_ORIENTATION, layout_geometry
    from .belt import FENCE_THICKNESS, PART_SIZE, _segments

    path, writer = _movie_writer(path, fps)
    if run.poses is None or not len(run.poses):
        raise FeederplanError("movie: expected a run with recorded poses, got none")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon as PolygonPatch
    fences = layout_geometry(plan, START_ORIENTATION)[0]
    th = FENCE_THICKNESS * part.size / PART_SIZE
    P = run.poses
    half = 0.5 * float(plan.belt_width)
    x_lo, x_hi = float(P[:, 1].min()) - part.size, float(P[:, 1].max()) + part.size
    rings = [np.asarray(part.outline, float) - part.com] + [np.asarray(h, float) - part.com for h in part.holes]
    fig = Figure(figsize=(8.0, 8.0 * min(1.0, (2 * half + 2 * th) / (x_hi - x_lo)) + 1.2))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(-half - 2 * th, half + 2 * th)
    ax.set_xlabel(f"x ({part.units}, belt motion to the right)")
    ax.set_ylabel(f"y ({part.units})")
    for sgn in (1.0, -1.0):
        ax.fill_between([x_lo, x_hi], sgn * half, sgn * (half + 2 * th), color="0.75")
    for i, f in enumerate(fences):
        for a, b, n in _segments(f):
            box = [a, b, b - th * n, a - th * n]
            ax.add_patch(PolygonPatch(box, closed=True, facecolor="0.55", edgecolor="0.25"))
        ax.annotate(str(i + 1), f["start"] + 0.5 * f["length"] * f["d"] - 1.5 * th * f["n"], ha="center",
                    va="center", fontsize=8)
    shell = PolygonPatch(np.zeros((3, 2)), closed=True, facecolor="tab:blue", alpha=0.6, edgecolor="navy")
    holes = [PolygonPatch(np.zeros((3, 2)), closed=True, facecolor="white", edgecolor="navy") for _ in part.holes]
    for patch in (shell, *holes):
        ax.add_patch(patch)
    (trail,) = ax.plot([], [], "k-", lw=0.6, alpha=0.5)
    title = ax.set_title("\n", fontsize=10)
    offsets = [float(st.offset) for st in plan.steps]
    spans = [(f.first_contact, f.last_contact) if f.touched else (math.inf, -math.inf) for f in run.fences]
    idx = np.unique(np.linspace(0, len(P) - 1, min(frames, len(P))).astype(int))
    verdict = "ok" if run.matched else "FAIL"
    with writer.saving(fig, str(path), dpi):
        for i in idx:
            t, x, y, a = P[i]
            c, sn = math.cos(a), math.sin(a)
            rot = np.array([[c, -sn], [sn, c]])
            placed = [r @ rot.T + (x, y) for r in rings]
            shell.set_xy(placed[0])
            for patch, h in zip(holes, placed[1:]):
                patch.set_xy(h)
            trail.set_data(P[:i + 1, 1], P[:i + 1, 2])
            k = next((j for j, (t0, t1) in enumerate(spans) if t0 <= t <= t1), None)
            where = (f"at fence {k + 1}: {np.degrees((a - offsets[k]) % (2 * math.pi)):.1f} deg to it"
                     if k is not None else f"world {np.degrees(a % (2 * math.pi)):.1f} deg")
            title.set_text(f"{part.name} on the belt, start {np.degrees(run.start_orientation):.1f} deg "
                           f"({verdict})\nt = {t:.1f} s, {where}")
            writer.grab_frame()
    return path
