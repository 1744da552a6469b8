"""Figures of one platform-file run (:class:`~platform_suspension.simulation.structure_results.StructureRun`)."""

from __future__ import annotations

import numpy as np

#: Coherence below which an estimated transmissibility is not drawn (as the study's figures).
MIN_COHERENCE = 0.5


def plot_output_transmissibility(run, output: str, resolution_hz: float | None = None):
    """The transmissibility of an output over its floor against frequency (H1 estimate,
    ISO 10326-1), with the resonance marked, and both accelerations over time.

    Parameters
    ----------
    run : StructureRun
    output : str
        An output whose axis is one of the base's.
    resolution_hz : float, optional
        Frequency resolution [Hz]; default at least eight averages over the run, at most 0.1 Hz.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..iso2631 import seat_value, transmissibility

    structure = run.structure
    o = next(x for x in structure.outputs if x.name == output)
    floor = run.base_acceleration[structure.base.index(o.axis)]
    seat = run.acceleration(output)
    if resolution_hz is None:
        resolution_hz = max(0.1, 8.0 * run.fs / floor.size)
    h = transmissibility(seat, floor, run.fs, resolution_hz=resolution_hz)
    top = min(20.0, 0.45 * run.fs)
    r, method = run.resonance(output)
    band = (h.frequency_hz >= 0.3) & (h.frequency_hz <= 2 * top)
    sound = band & (h.coherence >= MIN_COHERENCE)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.0))
    left.loglog(h.frequency_hz[band], np.where(sound[band], h.magnitude[band], np.nan), color="#4c72b0",
                label="H1 estimate of the run")
    if method == "transfer function":
        f = np.geomspace(0.3, 2 * top, 800)
        left.loglog(f, np.abs(run.linear_structure().transmissibility(f, output)), color="0.2", lw=0.8, ls="--",
                    label="transfer function")
    left.axhline(1.0, color="0.6", lw=0.8)
    left.plot([r.frequency_hz], [r.transmissibility], "o", color="#c44e52",
              label=f"resonance {r.frequency_hz:.2f} Hz, x{r.transmissibility:.2f} ({method})")
    left.set_xlabel("frequency [Hz]")
    left.set_ylabel(f"|{output} / floor {o.axis}| [-]")
    left.set_title(f"Transmissibility (H1, coherence >= {MIN_COHERENCE:g}); "
                   f"SEAT {seat_value(seat, floor, run.fs, o.weighting):.3f}", fontsize=10)
    left.legend(fontsize=8)
    right.plot(run.time, floor, lw=0.6, color="0.5", label=f"floor {o.axis}")
    right.plot(run.time, seat, lw=0.8, color="#4c72b0", label=output)
    right.set_xlabel("time [s]")
    right.set_ylabel("acceleration [m/s$^2$]")
    right.legend(fontsize=8)
    fig.suptitle(f"{structure.title or structure.name}: output {output}", fontsize=10)
    fig.tight_layout()
    return fig
