"""Figure of the damper sizing study (:mod:`platform_suspension.study.sizing`): from a finished result."""

from __future__ import annotations

import numpy as np


def plot_sizing(study):
    """Improvement over passive against the damper's force size (log x), with the other sweeps.

    Left: the force-size sweep, calibrated and full-size dampers marked, zero line (below
    it the MR suspension is worse than passive), optimum command on its bound shown hollow.
    Right: the off-state and delay sweeps at the calibrated size.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(12.0, 4.8), layout="constrained")
    ax, ax_off, ax_del = fig.subplots(1, 3, gridspec_kw={"width_ratios": [2.2, 1, 1]})
    s = np.array([p.force_scale for p in study.points])
    imp = np.array([p.improvement_percent for p in study.points])
    bound = np.array([p.command_at_bound for p in study.points])
    floor = -100.0  # below this the MR suspension is far worse than passive: drawn on the floor
    shown = np.maximum(imp, floor)
    clipped = imp < floor
    ax.plot(s, shown, "-", color="tab:red", lw=1.5)
    inside = ~bound & ~clipped
    ax.plot(s[inside], shown[inside], "o", color="tab:red", label="optimum command inside its interval")
    ax.plot(s[bound & ~clipped], shown[bound & ~clipped], "o", mfc="white", color="tab:red",
            label="optimum command on its bound")
    if np.any(clipped):
        ax.plot(s[clipped], shown[clipped], "v", color="tab:red", label=f"below {floor:g} % (off scale)")
    ax.set_ylim(min(float(shown.min()), 0.0) - 8.0, max(float(shown.max()), 0.0) + 8.0)
    ax.axhline(0.0, color="0.3", lw=1.0)
    ax.text(s.min(), 0.0, " passive", va="bottom", ha="left", fontsize=8, color="0.3")
    cal = study.calibrated_force_scale
    top, bottom = ax.get_ylim()[1], ax.get_ylim()[0]
    ax.axvline(cal, color="tab:blue", ls="--", lw=1.0)
    ax.text(cal, top, f"calibrated {cal:.3g} ", va="top", ha="right", rotation=90, fontsize=8, color="tab:blue")
    ax.axvline(1.0, color="0.4", ls=":", lw=1.0)
    ax.text(1.0, bottom, " full size", va="bottom", ha="right", rotation=90, fontsize=8, color="0.4")
    peak = study.peak
    ax.annotate(f"peak {peak.improvement_percent:.1f} % at {peak.force_scale:.3g}",
                (peak.force_scale, peak.improvement_percent), textcoords="offset points", xytext=(0, -16),
                ha="center", fontsize=8)
    ax.set_xscale("log")
    ax.set_xlabel(f"force-size factor of {study.parameter_set} [-]")
    ax.set_ylabel("improvement of a_w over optimised passive [%]")
    ax.set_title(f"MR damper size, direction {study.direction} ({study.model})")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="lower center", fontsize=8)
    for axis, pts, key, label, xfac in ((ax_off, study.off_state_points, "off_state_factor",
                                        "factor on the zero-command coefficients [-]", 1.0),
                                       (ax_del, study.delay_points, "delay_s", "command delay [ms]", 1e3)):
        if pts:
            x = np.array([getattr(p, key) for p in pts]) * xfac
            axis.plot(x, [p.improvement_percent for p in pts], "o-", color="tab:purple")
        axis.axhline(0.0, color="0.3", lw=1.0)
        axis.set_xlabel(label)
        axis.set_title(f"at the calibrated size {cal:.3g}")
        axis.grid(alpha=0.3)
    if study.off_state_points:
        factors = sorted({p.off_state_factor for p in study.off_state_points})
        ax_off.set_xscale("log")
        ax_off.set_xticks(factors, [f"{f:g}" for f in factors])
        ax_off.minorticks_off()
    return fig
