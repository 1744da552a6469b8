"""Figures of the reproduction: excitation, time histories, skyhook force surface, convergence.

Every function returns a :class:`matplotlib.figure.Figure` built without pyplot (no display
needed, no global state); :func:`save_figure` writes one atomically as PNG.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from .._io import atomic_path

#: Line colours per suspension, the same in every figure ("base": the cabin floor).
COLOURS = {"passive": "tab:blue", "skyhook": "tab:green", "mr": "tab:red", "base": "0.45"}
#: Colours of suspensions with other names (a study file's own), none of those above.
OTHER_COLOURS = ("tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")


def colour_of(suspension: str, order: int = 0) -> str:
    """The colour of a suspension's lines: its own for passive, skyhook and mr; for another name
    the `order`-th of :data:`OTHER_COLOURS` (its place among the figure's suspensions), so that all
    its lines in a figure match."""
    return COLOURS.get(suspension) or OTHER_COLOURS[order % len(OTHER_COLOURS)]


def save_figure(fig: Figure, path, dpi: int = 130) -> Path:
    """Write `fig` to `path` as PNG, atomically; return the path.

    A figure with a layout engine (constrained layout) already fits its contents in its size and
    is drawn once; any other is cropped to its contents (``bbox_inches="tight"``, a second draw).
    """
    target = Path(os.fspath(path))
    crop = None if fig.get_layout_engine() is not None else "tight"
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi, bbox_inches=crop)
    return target


def envelope(t, y, bins: int = 2000):
    """A long trace reduced to its minimum and maximum in each of `bins` spans of samples,
    in time order: drawn as a line it covers the same pixels as the whole trace at a figure's
    resolution (a few hundred to a few thousand pixels across), at a fraction of the drawing.

    Parameters
    ----------
    t, y : array_like
        Times [s] and values of the trace, of equal length.
    bins : int, default 2000
        Spans; a trace of at most ``4 bins`` samples is returned as it is.

    Returns
    -------
    t, y : numpy.ndarray
        At most ``2 bins`` samples of the trace.
    """
    t = np.asarray(t)
    y = np.asarray(y)
    if y.size <= 4 * bins:
        return t, y
    width = -(-y.size // bins)
    spans = np.pad(y, (0, bins * width - y.size), mode="edge").reshape(bins, width)  # (the last value repeated)
    start = width * np.arange(bins)
    low = np.minimum(start + np.argmin(spans, axis=1), y.size - 1)
    high = np.minimum(start + np.argmax(spans, axis=1), y.size - 1)
    index = np.column_stack([np.minimum(low, high), np.maximum(low, high)]).ravel()
    return t[index], y[index]


def plot_excitation(record, axes: Sequence[str] = ("x", "y"), window: tuple[float, float] | None = None) -> Figure:
    """Cabin-floor acceleration and its integrated displacement, per axis.

    Parameters
    ----------
    record : Record
        Excitation; the band-limited motion (0-1 Hz removed) of :meth:`Record.axis` is shown.
    axes : sequence of str
        Axes to show, one column each.
    window : (start, duration), optional
        Integration window to shade [s].

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(5.2 * len(axes), 8.0), layout="constrained")
    grid = fig.subplots(3, len(axes), squeeze=False)
    zoom = (0.0, 10.0) if window is None else (window[0], window[0] + min(10.0, window[1]))
    for j, name in enumerate(axes):
        motion = record.axis(name)
        t = motion.time
        top, middle, bottom = grid[0, j], grid[1, j], grid[2, j]
        top.plot(*envelope(t, motion.acceleration), lw=0.3, color=COLOURS["base"])
        middle.plot(*envelope(t, 1e3 * motion.displacement), lw=0.4, color="tab:purple")
        keep = (t >= zoom[0]) & (t <= zoom[1])
        bottom.plot(t[keep], 1e3 * motion.displacement[keep], lw=0.9, color="tab:purple", label="displacement")
        twin = bottom.twinx()
        twin.plot(t[keep], motion.acceleration[keep], lw=0.5, color=COLOURS["base"], alpha=0.8, label="acceleration")
        twin.set_ylabel(f"acceleration {name} [m/s$^2$]", color=COLOURS["base"])
        top.set_title(f"{name} ({'u' if name == 'x' else 'v' if name == 'y' else 'w'})")
        top.set_ylabel(f"acceleration {name} [m/s$^2$]")
        middle.set_ylabel(f"displacement {name} [mm]")
        bottom.set_ylabel(f"displacement {name} [mm]", color="tab:purple")
        for ax in (top, middle):
            ax.set_xlabel("time [s]")
        bottom.set_xlabel(f"time [s] (first {zoom[1] - zoom[0]:g} s of the window)")
        if window is not None:
            for ax in (top, middle):
                ax.axvspan(window[0], window[0] + window[1], color="tab:orange", alpha=0.12,
                           label="integration window T")
        for ax in (top, middle, bottom):
            ax.grid(True, alpha=0.3)
    if window is not None:
        grid[0, 0].legend(loc="upper right", fontsize=8)
    from ..excitation import removal_note

    fig.suptitle(f"Excitation: {record.name} ({removal_note(record.highpass_hz)})", fontsize=10)
    return fig


def plot_time_histories(runs: Mapping[str, object], direction: str, window: tuple[float, float] = (0.0, 10.0)) -> Figure:
    """Platform displacement and acceleration of the suspensions of one direction.

    Parameters
    ----------
    runs : mapping of str to SimulationResult
        ``{suspension name: result}`` of the optimum designs (same base motion).
    direction : str
        ``"x"`` or ``"y"`` (labels only).
    window : (start, end), default (0, 10)
        Time span shown [s] (the study shows 10 s).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(9.0, 6.0), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    base_drawn = False
    for order, (name, run) in enumerate(runs.items()):
        t = np.asarray(run.time)
        keep = (t >= window[0]) & (t <= window[1])
        if not base_drawn:
            top.plot(t[keep], 1e3 * np.asarray(run.base_displacement)[keep], lw=0.9, ls=":",
                     color=COLOURS["base"], label="cabin floor (base)")
            base_drawn = True
        colour = colour_of(name, order)
        top.plot(t[keep], 1e3 * np.asarray(run.displacement)[keep], lw=0.9, color=colour, label=name)
        bottom.plot(t[keep], np.asarray(run.acceleration)[keep], lw=0.7, color=colour, label=name)
    top.set_ylabel(f"platform displacement {direction} [mm]")
    bottom.set_ylabel(f"platform acceleration {direction} [m/s$^2$]")
    bottom.set_xlabel("time [s]")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=4)
    fig.suptitle(f"Optimised suspensions, direction {direction} (displacement about the static equilibrium)",
                 fontsize=10)
    return fig


def skyhook_force_surface(velocity, relative_velocity, c_sky: float) -> np.ndarray:
    """The skyhook model's force [N] over a grid of absolute and relative velocities [m/s].

    The force law and the on-off command law of the model's definition
    (:data:`platform_suspension.models.SKYHOOK`: ``c_sky x'`` while ``x' (x' - u') > 0``,
    else 0; Eq. 3-7), evaluated point by point.
    """
    from ..models import PARAMETER_VECTOR_SIZE, SKYHOOK

    p = (0.0,) * PARAMETER_VECTOR_SIZE
    on, off = SKYHOOK.prepare(p, 1.0), SKYHOOK.prepare(p, 0.0)
    v = np.asarray(velocity, dtype=float)
    r = np.asarray(relative_velocity, dtype=float)
    out = np.empty(np.broadcast(v, r).shape)
    for i, (vi, ri) in enumerate(zip(np.broadcast_to(v, out.shape).flat, np.broadcast_to(r, out.shape).flat)):
        out.flat[i] = SKYHOOK.force(p, on if vi * ri > 0.0 else off, 0.0, ri, vi, c_sky, 0.0, 0.0)[0]
    return out


def plot_skyhook_force_surface(c_sky: float, velocity_max: float = 0.05, relative_velocity_max: float = 0.05,
                               label: str = "") -> Figure:
    """Surface F(x', x' - u') of the conventional skyhook damper (Eq. 3-7).

    Parameters
    ----------
    c_sky : float
        Skyhook damping [N s/m].
    velocity_max, relative_velocity_max : float
        Half-ranges of the absolute and relative velocity axes [m/s].
    label : str
        Which design (for the title).

    Returns
    -------
    matplotlib.figure.Figure
    """
    v = np.linspace(-velocity_max, velocity_max, 81)
    r = np.linspace(-relative_velocity_max, relative_velocity_max, 81)
    V, R = np.meshgrid(v, r, indexing="ij")
    F = skyhook_force_surface(V, R, c_sky)
    fig = Figure(figsize=(7.0, 5.5), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    ax.plot_surface(V, R, F, cmap="viridis", linewidth=0, antialiased=True, rstride=1, cstride=1)
    ax.set_xlabel("absolute velocity x' [m/s]")
    ax.set_ylabel("relative velocity x' - u' [m/s]")
    ax.set_zlabel("skyhook force F [N]")
    ax.view_init(elev=28, azim=-130)
    ax.set_title(f"Skyhook force surface, c_sky = {c_sky:.0f} N s/m {label}".strip(), fontsize=10)
    return fig


def plot_history(history, ax=None, label: str | None = None, color=None):
    """Convergence of one optimisation: best objective f_op (Eq. 27) per generation.

    Parameters
    ----------
    history : array_like
        Best value after each generation (``OptimizationResult.history``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure is made if omitted.
    label : str, optional
        Legend label.
    color : optional
        Line colour.

    Returns
    -------
    matplotlib.axes.Axes
    """
    if ax is None:
        ax = Figure(figsize=(6, 4), layout="constrained").subplots()
    history = np.asarray(history)
    ax.plot(np.arange(history.size), history, marker=".", label=label, color=color)
    ax.set_xlabel("generation [-]")
    ax.set_ylabel("best objective f_op (Eq. 27) [-]")
    ax.grid(True, alpha=0.3)
    if label is not None:
        ax.legend()
    return ax


def plot_convergence(results: Mapping[str, object], title: str = "Optimisation convergence") -> Figure:
    """Best f_op per generation of several optimisations, one panel per direction.

    Parameters
    ----------
    results : mapping of (suspension, direction) to OptimizationResult
        The optimisations.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    directions = sorted({d for _, d in results})
    fig = Figure(figsize=(5.0 * len(directions), 4.0), layout="constrained")
    panels = fig.subplots(1, len(directions), squeeze=False)[0]
    names = list(dict.fromkeys(s for s, _ in results))  # one colour per suspension in both panels
    for ax, direction in zip(panels, directions):
        for (suspension, d), result in results.items():
            if d == direction:
                colour = colour_of(suspension, names.index(suspension))
                plot_history(result.history, ax, label=suspension, color=colour)
        ax.legend(fontsize=8)
        ax.set_title(f"direction {direction}", fontsize=10)
    fig.suptitle(title, fontsize=10)
    return fig


def study_figures(result, out_dir, *, window_s: float = 10.0) -> list[Path]:
    """All figures of a finished study, written into `out_dir` (which must exist).

    Drawn from what the result stores (the record, the optimum designs' histories over the
    window, the convergence histories): nothing is simulated here.

    Parameters
    ----------
    result : StudyResult
    out_dir : path
        Output folder.
    window_s : float, default 10
        Length of the history figures [s], from the start of the integration window (the
        study shows 10 s).

    Returns
    -------
    list of pathlib.Path
        Files written: excitation, time histories and transmissibility per direction
        (:mod:`.figures_suspension`), the skyhook force surface
        (when the study has a skyhook case), convergence; for the plate also its yaw and layout.
    """
    out = Path(os.fspath(out_dir))
    study, record = result.study, result.record
    plate = getattr(study.platform, "geometry", None) is not None  # a plate's figures
    start = study.window_start_s
    written = []
    axes = list(dict.fromkeys(d.record_axis for d in study.directions.values()))
    fig = plot_excitation(record, axes, window=(start, study.integration_time_s))
    written.append(save_figure(fig, out / "excitation.png"))

    from .figures_suspension import plot_optimum_histories, plot_transmissibility

    for name in study.directions:
        runs = {c.suspension: c.history for c in result.cases if c.direction == name and c.history is not None}
        if not runs:
            continue
        label = f"{name} (plate, seat point)" if plate else name
        fig = plot_optimum_histories(result, name, window_s, label=label)
        written.append(save_figure(fig, out / f"time_histories_{name}.png"))
        written.append(save_figure(plot_transmissibility(result, name), out / f"transmissibility_{name}.png"))
    if plate:
        written.append(save_figure(plot_rotation(result.cases, result.rotations, (start, start + window_s)),
                                   out / "rotation.png"))
        written.append(save_figure(plot_plate_layout(study.platform.geometry), out / "plate_layout.png"))

    sky = [c for c in result.cases if "c_sky" in c.parameters]
    if sky:
        c = sky[0]
        label = ("(optimum x unit, one plate damper carries half)" if plate
                 else f"(optimum, direction {c.direction})")
        fig = plot_skyhook_force_surface(c.parameters["c_sky"], label=label)
        written.append(save_figure(fig, out / "skyhook_force_surface.png"))

    if plate:
        runs = {(c.suspension, "x, y (joint)"): c.optimization for c in result.cases if c.direction == "x"}
        title = f"Optimisation convergence, 3-DOF plate (seed {result.seed})"
    else:
        runs = {(c.suspension, c.direction): c.optimization for c in result.cases}
        title = f"Optimisation convergence (seed {result.seed})"
    written.append(save_figure(plot_convergence(runs, title=title), out / "convergence.png"))
    return written


def plot_rotation(cases, rotations: Mapping, window) -> Figure:
    """Yaw of the optimised plates about the static equilibrium [mrad] over `window` (start, end) [s]."""
    fig = Figure(figsize=(9.0, 3.5), layout="constrained")
    ax = fig.subplots()
    times = {c.suspension: c.history.time for c in cases if c.history is not None}
    for order, (name, rotation) in enumerate(rotations.items()):
        t = np.asarray(times[name])
        keep = (t >= window[0]) & (t <= window[1])
        ax.plot(t[keep], 1e3 * np.asarray(rotation)[keep], lw=0.8, color=colour_of(name, order), label=name)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("plate yaw [mrad]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8, ncol=3)
    fig.suptitle("Yaw of the optimised plates (about the static equilibrium)", fontsize=10)
    return fig


def plot_plate_layout(geometry) -> Figure:
    """Plan view of a plate: outline, springs and dampers with their axes, centre of mass, seat point."""
    from matplotlib.patches import Rectangle

    fig = Figure(figsize=(5.5, 5.0), layout="constrained")
    ax = fig.subplots()
    if np.isfinite(geometry.length) and np.isfinite(geometry.width):
        ax.add_patch(Rectangle((-geometry.length / 2, -geometry.width / 2), geometry.length, geometry.width,
                               fill=False, lw=1.2))
    arrow = 0.08
    for units, colour, label in ((geometry.springs, "tab:blue", "spring"), (geometry.dampers, "tab:red", "damper")):
        for i, u in enumerate(units):
            dx, dy = (arrow, 0.0) if u.axis == "x" else (0.0, arrow)
            ax.annotate("", xy=(u.point[0] + dx, u.point[1] + dy), xytext=u.point,
                        arrowprops=dict(arrowstyle="-|>", color=colour, lw=1.2))
            ax.plot(*u.point, "o", color=colour, ms=4, label=label if i == 0 else None)
    ax.plot(*geometry.com, "kx", ms=9, label="centre of mass")
    ax.plot(*geometry.seat_point, "s", mfc="none", mec="tab:green", ms=9, label="seat reference point")
    ax.set_aspect("equal")
    ax.set_xlabel("x (forward) [m]")
    ax.set_ylabel("y (left) [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title(f"{geometry.name}: {geometry.mass:g} kg, J = {geometry.yaw_inertia:.2f} kg m$^2$", fontsize=9)
    return fig
