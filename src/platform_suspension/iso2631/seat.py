r"""Seat test quantities of ISO 10326-1: SEAT value, seat/floor transmissibility, resonance.

A seat is tested on a vibrator: the floor (the seat's mounting) is driven, and the
acceleration is measured there and on the seat pan (the cushion surface under the occupant,
through a seat pad). From the two records:

- the SEAT value (seat effective amplitude transmissibility),
  :math:`SEAT = a_w(\text{seat}) / a_w(\text{floor})`, the ratio of the frequency-weighted
  RMS accelerations (Wk for the vertical axis), :func:`seat_value`;
- the transmissibility seat/floor against frequency, :func:`transmissibility`, by the H1
  estimator :math:`H_1(f) = G_{fs}(f) / G_{ff}(f)`, the cross-spectrum of floor and seat
  over the floor's auto-spectrum (Welch averages, :func:`scipy.signal.csd` and
  :func:`scipy.signal.welch`): unbiased by noise on the seat's signal, and exact for a
  linear seat whatever the input's spectrum; with the coherence
  :math:`\gamma^2 = |G_{fs}|^2 / (G_{ff} G_{ss})` to show where it can be trusted;
- the resonance frequency and the transmissibility there, :func:`resonance` (the damping
  test of ISO 10326-1 / ISO 7096 reports :math:`a_{seat}(f_r) / a_{floor}(f_r)`).

References
----------
.. [1] ISO 10326-1:1992, Mechanical vibration - Laboratory method for evaluating vehicle seat
   vibration - Part 1: Basic requirements (SEAT value, transmissibility, damping test).
.. [2] EN ISO 7096:2000, Earth-moving machinery - Laboratory evaluation of operator seat
   vibration (SEAT value with Wk, damping test around the resonance).
.. [3] J. S. Bendat and A. G. Piersol, Random Data: Analysis and Measurement Procedures,
   4th ed., Wiley, 2010, sections 6.1 and 9.2 (the H1 estimator, coherence).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import finite_samples, sampling_rate
from ..errors import InputError
from .quantities import weighted_rms

__all__ = ["Resonance", "Transmissibility", "resonance", "seat_value", "transmissibility"]

#: Frequency resolution of the transmissibility estimate unless told otherwise [Hz].
DEFAULT_RESOLUTION_HZ = 0.1


def _pair(seat, floor) -> tuple[np.ndarray, np.ndarray]:
    seat = finite_samples(seat, "seat acceleration")
    floor = finite_samples(floor, "floor acceleration")
    if seat.ndim != 1 or floor.ndim != 1:
        raise InputError("seat and floor accelerations must be one-dimensional records of one axis")
    if seat.size != floor.size:
        raise InputError(f"seat and floor accelerations must be sampled together: {seat.size} and {floor.size} "
                         "samples; give the same window of both")
    return seat, floor


def seat_value(seat, floor, fs: float, weighting: str = "Wk") -> float:
    """SEAT value: weighted RMS acceleration on the seat over that on the floor.

    Parameters
    ----------
    seat, floor : array_like
        Acceleration on the seat pan and at the seat's mounting on the floor [m/s^2], sampled
        together (same length).
    fs : float
        Sampling rate [1/s].
    weighting : str, default "Wk"
        Frequency weighting of ISO 2631-1 (Wk for the vertical axis, as ISO 7096; Wd for
        horizontal seat tests).

    Returns
    -------
    float
        SEAT = a_w(seat) / a_w(floor) [-]; below 1 the seat isolates.

    Raises
    ------
    InputError
        Records of different lengths, non-finite samples, or a floor that does not move
        (a_w(floor) = 0).

    References
    ----------
    .. [1] ISO 10326-1:1992 (SEAT value).
    .. [2] EN ISO 7096:2000 (SEAT value with Wk).
    """
    seat, floor = _pair(seat, floor)
    a_floor = weighted_rms(floor, fs, weighting)
    if not a_floor > 0.0:
        raise InputError("the floor's weighted RMS acceleration is 0, so the SEAT value is undefined; "
                         "give a floor record that moves")
    return float(weighted_rms(seat, fs, weighting) / a_floor)


@dataclass(frozen=True)
class Transmissibility:
    """Transmissibility seat/floor against frequency (H1 estimate).

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Frequencies [Hz] (0 to fs/2).
    response : numpy.ndarray
        Complex H1(f) = G_fs(f) / G_ff(f) [-].
    coherence : numpy.ndarray
        Ordinary coherence of floor and seat [-], 0 to 1.
    floor_psd : numpy.ndarray or None
        The floor's auto-spectrum G_ff [(m/s^2)^2/Hz] the estimate divides by.
    """

    frequency_hz: np.ndarray
    response: np.ndarray
    coherence: np.ndarray
    floor_psd: np.ndarray | None = None

    @property
    def magnitude(self) -> np.ndarray:
        """|H1(f)| [-]: a_seat(f) / a_floor(f)."""
        return np.abs(self.response)


def transmissibility(seat, floor, fs: float, resolution_hz: float = DEFAULT_RESOLUTION_HZ) -> Transmissibility:
    """Transmissibility seat/floor against frequency by the H1 estimator.

    H1(f) = G_fs(f) / G_ff(f): the cross-spectrum of floor and seat over the floor's
    auto-spectrum, both Welch averages (Hann window, half overlap, mean removed per segment)
    of segments 1 / `resolution_hz` long.

    Parameters
    ----------
    seat, floor : array_like
        Acceleration on the seat and on the floor [m/s^2], sampled together.
    fs : float
        Sampling rate [1/s].
    resolution_hz : float, default 0.1
        Frequency resolution [Hz]; the record must hold at least one segment of
        1 / `resolution_hz` seconds (more segments: a steadier estimate).

    Returns
    -------
    Transmissibility
        Frequencies, complex H1 and coherence; at frequencies where the floor has no
        content (G_ff = 0) the response and the coherence are NaN.

    Raises
    ------
    InputError
        Records of different lengths, non-finite samples, a non-positive resolution, or a
        record shorter than one segment.

    References
    ----------
    .. [1] ISO 10326-1:1992 (transmissibility).
    .. [2] Bendat and Piersol, Random Data, 4th ed., 2010, 9.2 (H1), 6.1 (coherence).
    """
    seat, floor = _pair(seat, floor)
    fs = sampling_rate(fs)
    if not (math.isfinite(resolution_hz) and resolution_hz > 0):
        raise InputError(f"frequency resolution must be a positive number of Hz, got {resolution_hz!r}; use e.g. 0.1")
    nperseg = int(round(fs / resolution_hz))
    if nperseg > seat.size:
        raise InputError(f"a resolution of {resolution_hz:g} Hz needs records of at least {nperseg / fs:g} s, got "
                         f"{seat.size / fs:g} s; give a longer record or a coarser resolution")
    from scipy import signal as scipy_signal  # about a second to import: only when used

    kw = {"fs": fs, "window": "hann", "nperseg": nperseg, "detrend": "constant"}
    f, g_ff = scipy_signal.welch(floor, **kw)
    _, g_ss = scipy_signal.welch(seat, **kw)
    _, g_fs = scipy_signal.csd(floor, seat, **kw)  # conj(F) S: the floor -> seat cross-spectrum
    with np.errstate(divide="ignore", invalid="ignore"):
        response = np.where(g_ff > 0, g_fs / g_ff, np.nan + 0j)
        coherence = np.where((g_ff > 0) & (g_ss > 0), np.abs(g_fs) ** 2 / (g_ff * g_ss), np.nan)
    return Transmissibility(f, response, coherence, g_ff)


@dataclass(frozen=True)
class Resonance:
    """Resonance of a seat: where its transmissibility peaks.

    Attributes
    ----------
    frequency_hz : float
        Resonance frequency f_r [Hz].
    transmissibility : float
        |H(f_r)| = a_seat(f_r) / a_floor(f_r) [-].
    edge : {"", "lower", "upper"}
        The peak lies on the lower or upper edge of the frequencies searched (or of those
        resolved): the resonance may lie beyond it.
    """

    frequency_hz: float
    transmissibility: float
    edge: str = ""


def resonance(result: Transmissibility, band_hz: tuple[float, float] = (0.5, 20.0), *,
              resolved_only: bool = False) -> Resonance:
    """Resonance frequency of a transmissibility and its value there.

    The peak of |H| over `band_hz`, refined by the parabola through the peak bin and its two
    neighbours (an estimate between the bins of the spectrum).

    Parameters
    ----------
    result : Transmissibility
        From :func:`transmissibility`.
    band_hz : tuple of float, default (0.5, 20)
        Frequencies searched [Hz] (ISO 7096 tests seats over 1-20 Hz; the resonance of a
        suspension seat lies near 1-3 Hz).
    resolved_only : bool, default False
        Search only the bins whose floor auto-spectrum is at least half of each neighbour's. The
        Hann window passes about a quarter of a neighbouring bin's power into a bin's estimate, so
        where the floor rises steeply (the edge of a record's high-pass, the flank of a strong
        line) a bin below half its neighbour's holds less of its own content than it reads from
        the neighbour: H1 there is mostly the response at another frequency, and its peak a
        resonance the platform does not have. The peak found is then often on the lowest
        resolved bin (``edge="lower"``): the resonance lies there or below.

    Returns
    -------
    Resonance
        f_r [Hz] and |H(f_r)| [-].

    Raises
    ------
    InputError
        A band with fewer than three frequencies of the estimate in it.

    References
    ----------
    .. [1] ISO 10326-1:1992 (damping test: transmissibility at the resonance frequency).
    """
    lower, upper = (float(v) for v in band_hz)
    f = result.frequency_hz
    magnitude = result.magnitude
    usable = (f >= lower) & (f <= upper) & np.isfinite(magnitude)
    if resolved_only and result.floor_psd is not None:
        g = np.asarray(result.floor_psd, dtype=float)
        neighbour = np.maximum(np.concatenate(([0.0], g[:-1])), np.concatenate((g[1:], [0.0])))
        usable &= g >= 0.5 * neighbour
    inside = np.flatnonzero(usable)
    if inside.size < 3:
        raise InputError(f"the band {lower:g}-{upper:g} Hz holds {inside.size} frequencies of the transmissibility; "
                         "widen the band or refine the resolution")
    i = int(inside[np.argmax(magnitude[inside])])
    if i - 1 not in inside or i + 1 not in inside:  # a peak on the band's edge: no refinement
        return Resonance(float(f[i]), float(magnitude[i]), "lower" if i - 1 not in inside else "upper")
    y0, y1, y2 = magnitude[i - 1], magnitude[i], magnitude[i + 1]
    curvature = y0 - 2.0 * y1 + y2
    shift = 0.5 * (y0 - y2) / curvature if curvature < 0 else 0.0
    step = f[i + 1] - f[i]
    return Resonance(float(f[i] + shift * step), float(y1 - 0.25 * (y0 - y2) * shift))
