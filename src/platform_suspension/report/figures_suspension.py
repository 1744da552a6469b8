"""Figures of the optimised suspensions: transmissibility and time histories with the floor.

Drawn from a finished :class:`~platform_suspension.study.StudyResult` only (its record and the
optimum designs' histories over the window); nothing is simulated here.

* :func:`plot_transmissibility`: |x/u| of every optimised design of one direction against
  frequency: analytic for a passive unit of the two-unit platform (Eq. 1-2,
  :func:`~platform_suspension.study.spectral.passive_unit_response`), estimated for the
  others from the stored optimum histories (Welch H1 estimate, cross-spectrum of floor and
  platform displacement over the floor's auto-spectrum).
* :func:`plot_optimum_histories`: platform and floor displacement, relative displacement,
  platform and floor acceleration, and their Wd-weighted accelerations (whose RMS the table
  reports), over a stated part of the evaluation window.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from .figures import COLOURS, colour_of

#: Line colours per suspension (as in :mod:`.figures`).
#: Coherence below which an estimated transmissibility is not drawn.
MIN_COHERENCE = 0.5


def estimated_transmissibility(base, platform, fs: float, segment_s: float = 4.0):
    """Welch H1 estimate of the transmissibility |x/u| from two histories.

    Parameters
    ----------
    base, platform : array_like
        Floor and platform motion over the window, both accelerations [m/s^2] (or both
        displacements [m]: the same ratio for a linear system; but a platform displacement made of
        the floor's integrated displacement plus the scheme's relative one carries the two
        integrations' difference, which swamps the true ratio above about 20 Hz at 400 samples/s).
    fs : float
        Sampling rate [1/s].
    segment_s : float, default 4
        Welch segment length [s] (shortened to the history; Hann window, half overlap).

    Returns
    -------
    frequency : numpy.ndarray
        [Hz].
    magnitude : numpy.ndarray
        ``|P_ux / P_uu|`` [-].
    coherence : numpy.ndarray
        Magnitude-squared coherence of u and x [-] (near 1 where the estimate is sound).
    """
    from ..iso2631 import transmissibility

    u = np.asarray(base, dtype=float)
    nperseg = int(min(u.size, max(16, round(segment_s * fs))))
    t = transmissibility(platform, u, fs, resolution_hz=fs / nperseg)
    return t.frequency_hz, t.magnitude, t.coherence


def case_transmissibility(result, case, frequency=None):
    """(frequency [Hz], |x/u| [-], how) of one optimised case of a finished study.

    A passive case of a platform that gives it analytically (``passive_transmissibility``: the
    two-unit platform, Eq. 1-2; a platform file's design whose run followed its transfer
    function) is that on `frequency` (default 0.2-50 Hz); any other case is the
    H1 estimate of its stored acceleration over the floor's acceleration it was driven with,
    blank below the removed band and where the coherence is below :data:`MIN_COHERENCE`.
    """
    study = result.study
    if case.model == "passive" and hasattr(study.platform, "passive_transmissibility"):
        f = np.geomspace(0.2, 50.0, 600) if frequency is None else np.asarray(frequency, dtype=float)
        magnitude = study.platform.passive_transmissibility(study, case, f)
        if magnitude is not None:
            return f, magnitude, "analytic"
    h = case.history
    fs = result.record.fs
    axis = study.directions[case.direction].record_axis
    floor = result.record.axis(axis).window(float(h.time[0]), h.time.size / fs).acceleration[:h.time.size]
    f, mag, coh = estimated_transmissibility(floor, h.acceleration, fs)
    # Shown only where the floor has content (above the removed band), the bin lies outside the
    # Hann window's main lobe (two bins) about the segments' removed mean, and the estimate is sound.
    mag = np.where((f > result.record.highpass_hz) & (f >= 2.0 * f[1]) & (coh >= MIN_COHERENCE), mag, np.nan)
    return f, mag, "Welch H1 estimate"


def _window_text(result) -> str:
    from ..excitation import removal_note

    start, length = result.window
    return f"window {start:g}-{start + length:g} s, {removal_note(result.record.highpass_hz)}"


def plot_transmissibility(result, direction: str) -> Figure:
    """|x/u| of every optimised design of one direction against frequency.

    Parameters
    ----------
    result : StudyResult
    direction : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(8.0, 5.0), layout="constrained")
    ax = fig.subplots()
    for order, case in enumerate(c for c in result.cases if c.direction == direction):
        if case.history is None:
            continue
        f, mag, how = case_transmissibility(result, case)
        keep = (f >= 0.2) & (f <= 50.0)
        ax.loglog(f[keep], mag[keep], lw=1.1, color=colour_of(case.suspension, order),
                  label=f"{case.suspension} ({how})")
    ax.axhline(1.0, color=COLOURS["base"], lw=0.8, ls=":", label="rigid mount (|x/u| = 1)")
    if result.record.highpass_hz > 0.2:
        ax.axvspan(0.2, result.record.highpass_hz, color="0.85", alpha=0.6, label="band removed before integration")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"transmissibility |x/u| in {direction} [-]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title(f"Optimised suspensions, direction {direction}: transmissibility; {_window_text(result)}",
                 fontsize=10)
    return fig


def plot_optimum_histories(result, direction: str, shown_s: float = 10.0, label: str | None = None) -> Figure:
    """Displacements, relative displacement, accelerations and Wd-weighted accelerations of one direction.

    Parameters
    ----------
    result : StudyResult
    direction : str
    shown_s : float, default 10
        Length shown [s], from the start of the evaluation window.
    label : str, optional
        Direction label for the axes (the plate: "x (plate, seat point)").

    Returns
    -------
    matplotlib.figure.Figure
        Four panels; the weighted panels' legends give the RMS over the whole window (the
        table's a_w for the platform, the rigid-mount reference for the floor).
    """
    from ..iso2631 import weight

    study, record = result.study, result.record
    cases = [c for c in result.cases if c.direction == direction and c.history is not None]
    fs = record.fs
    label = direction if label is None else label
    start, length = result.window
    end = start + min(shown_s, length)
    fig = Figure(figsize=(9.0, 10.0), layout="constrained")
    disp, rel, acc, wacc = fig.subplots(4, 1, sharex=True)
    axis_name = study.directions[direction].record_axis
    floor = record.axis(axis_name)
    weighting = study.weighting
    for i, case in enumerate(cases):
        h = case.history
        t = np.asarray(h.time)
        keep = (t >= start - 0.5 / fs) & (t <= end + 0.5 / fs)
        idx = np.clip(np.round(t * fs).astype(int), 0, floor.acceleration.size - 1)
        colour = colour_of(case.suspension, i)
        if i == 0:
            a_floor = np.asarray(floor.acceleration)[idx]
            w_floor = weight(a_floor, fs, weighting)
            disp.plot(t[keep], 1e3 * np.asarray(h.base_displacement)[keep], lw=0.9, ls=":", color=COLOURS["base"],
                      label="cabin floor")
            acc.plot(t[keep], a_floor[keep], lw=0.6, color=COLOURS["base"], label="cabin floor")
            wacc.plot(t[keep], w_floor[keep], lw=0.6, color=COLOURS["base"],
                      label=f"cabin floor, a_w {np.sqrt(np.mean(w_floor ** 2)):.3f} m/s$^2$")
        a = np.asarray(h.acceleration)
        w = weight(a, fs, weighting)
        disp.plot(t[keep], 1e3 * np.asarray(h.displacement)[keep], lw=0.9, color=colour, label=case.suspension)
        rel.plot(t[keep], 1e3 * (np.asarray(h.displacement) - np.asarray(h.base_displacement))[keep], lw=0.9,
                 color=colour, label=f"{case.suspension}, rms {1e3 * case.rms_relative_displacement_m:.2f} mm")
        acc.plot(t[keep], a[keep], lw=0.7, color=colour, label=case.suspension)
        wacc.plot(t[keep], w[keep], lw=0.7, color=colour,
                  label=f"{case.suspension}, a_w {case.weighted_rms_acceleration_m_s2:.3f} m/s$^2$")
    disp.set_ylabel(f"displacement {label} [mm]")
    rel.set_ylabel(f"relative displacement {label} [mm]")
    acc.set_ylabel(f"acceleration {label} [m/s$^2$]")
    wacc.set_ylabel(f"{weighting}-weighted acceleration [m/s$^2$]")
    wacc.set_xlabel("time [s]")
    for ax in (disp, rel, acc, wacc):
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=4)
    fig.suptitle(f"Optimised suspensions, direction {label}: {start:g}-{end:g} s shown of the {_window_text(result)} "
                 f"(displacement about the static equilibrium; a_w over the whole window)", fontsize=9)
    return fig
