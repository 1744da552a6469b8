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

#: Line colours per suspension, the same in every figure.
COLOURS = {"passive": "tab:blue", "skyhook": "tab:green", "mr": "tab:red", "base": "0.45"}


def save_figure(fig: Figure, path, dpi: int = 130) -> Path:
    """Write `fig` to `path` as PNG, atomically; return the path."""
    target = Path(os.fspath(path))
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi, bbox_inches="tight")
    return target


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
        top.plot(t, motion.acceleration, lw=0.3, color=COLOURS["base"])
        middle.plot(t, 1e3 * motion.displacement, lw=0.4, color="tab:purple")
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
    fig.suptitle(f"Excitation: {record.name} (0-{record.highpass_hz:g} Hz removed before integration)", fontsize=10)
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
    for name, run in runs.items():
        t = np.asarray(run.time)
        keep = (t >= window[0]) & (t <= window[1])
        if not base_drawn:
            top.plot(t[keep], 1e3 * np.asarray(run.base_displacement)[keep], lw=0.9, ls=":",
                     color=COLOURS["base"], label="cabin floor (base)")
            base_drawn = True
        colour = COLOURS.get(name)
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


def skyhook_force(velocity, relative_velocity, c_sky: float):
    """Conventional skyhook force ``F = c_sky x'`` when ``x' (x' - u') > 0``, else 0 (Eq. 3-7) [N].

    Parameters
    ----------
    velocity : array_like
        Absolute platform velocity x' [m/s].
    relative_velocity : array_like
        Relative velocity x' - u' [m/s].
    c_sky : float
        Skyhook damping [N s/m].

    References
    ----------
    .. [1] The study, Eq. 3-7.
    """
    v = np.asarray(velocity, dtype=float)
    r = np.asarray(relative_velocity, dtype=float)
    return np.where(v * r > 0.0, c_sky * v, 0.0)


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
    F = skyhook_force(V, R, c_sky)
    fig = Figure(figsize=(7.0, 5.5), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    ax.plot_surface(V, R, F, cmap="viridis", linewidth=0, antialiased=True, rstride=1, cstride=1)
    ax.set_xlabel("absolute velocity x' [m/s]")
    ax.set_ylabel("relative velocity x' - u' [m/s]")
    ax.set_zlabel("skyhook force F [N]")
    ax.view_init(elev=28, azim=-130)
    ax.set_title(f"Skyhook force surface, c_sky = {c_sky:.0f} N s/m {label}".strip(), fontsize=10)
    return fig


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
    for ax, direction in zip(panels, directions):
        for (suspension, d), result in results.items():
            if d == direction:
                result.plot(ax=ax, label=suspension)
                ax.lines[-1].set_color(COLOURS.get(suspension))
        ax.legend(fontsize=8)
        ax.set_title(f"direction {direction}", fontsize=10)
    fig.suptitle(title, fontsize=10)
    return fig


def study_figures(result, out_dir, *, window_s: float = 10.0) -> list[Path]:
    """All figures of a reproduced study, written into `out_dir` (which must exist).

    Parameters
    ----------
    result : StudyResult
        The reproduction (its record and optimum designs are simulated again for the
        time histories).
    out_dir : path
        Output folder.
    window_s : float, default 10
        Length of the history figures [s], from the start of the integration window (the
        study shows 10 s).

    Returns
    -------
    list of pathlib.Path
        Files written.
    """
    from ..simulation import simulate
    from ..study.cases import suspension_template

    out = Path(os.fspath(out_dir))
    study, record = result.study, result.record
    written = []
    axes = [d.record_axis for d in study.directions.values()]
    fig = plot_excitation(record, axes, window=(study.window_start_s, study.integration_time_s))
    written.append(save_figure(fig, out / "excitation.png"))

    for name, direction in study.directions.items():
        runs = {}
        for case in result.cases:
            if case.direction != name:
                continue
            definition = study.case(case.suspension, name)
            template = suspension_template(definition, parameter_set=case.parameter_set)
            runs[case.suspension] = simulate(template.replace(**dict(case.parameters)), direction.mass_kg,
                                             record.axis(direction.record_axis), study.integration_time_s,
                                             start=study.window_start_s)
        start = study.window_start_s
        fig = plot_time_histories(runs, name, window=(start, start + window_s))
        written.append(save_figure(fig, out / f"time_histories_{name}.png"))

    sky = [c for c in result.cases if c.suspension == "skyhook"]
    if sky:
        c = sky[0]
        fig = plot_skyhook_force_surface(c.parameters["c_sky"], label=f"(optimum, direction {c.direction})")
        written.append(save_figure(fig, out / "skyhook_force_surface.png"))

    fig = plot_convergence({(c.suspension, c.direction): c.optimization for c in result.cases},
                           title=f"Optimisation convergence (seed {result.seed})")
    written.append(save_figure(fig, out / "convergence.png"))
    return written
