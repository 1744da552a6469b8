"""Integration of acceleration to velocity and displacement with the 0-1 Hz band removed.

The study drives its platform models with the cabin-floor displacement and velocity obtained
by double integration of the measured acceleration "with the 0-1 Hz content removed" (SPEC 4).
Integrating a finite, non-periodic record that way has three classical pitfalls: an offset or
a drift in acceleration grows quadratically in displacement; a brick-wall cut in frequency
rings; and a circular FFT wraps one end of the record onto the other. The method below avoids
all three.

Method
------
1. **Trend removal.** The least-squares line :math:`a_0 + a_1 t` is subtracted from the
   acceleration. Its content lies entirely in the removed band, and taking it out first keeps
   offsets and drifts out of the edge extension.
2. **Edge extension by linear prediction.** Each end of the record is extended by
   :math:`T_p = 2.5 / \\Delta f` seconds (10 s by default) with a forecast: a Burg
   autoregressive model of order 2 s is fitted to the last (first) 30 s of the record,
   sub-sampled to about 100 samples/s, and run forward (backward) on every one of the
   interleaved sub-sequences, so the forecast keeps the full sampling rate and continues any
   sum of sinusoids (the digging line and its harmonics) even above the sub-sampled Nyquist
   frequency. Unpredictable (broadband) content is forecast by its conditional mean, which
   decays to zero. A raised-cosine taper over the outer half of each extension then brings the
   extended record to zero at both ends, so the FFT sees no jump and nothing wraps around.
3. **Zero-phase high-pass and integration in the frequency domain.** With
   :math:`X(f)` the FFT of the extended record,

   .. math::

      A(f) = H(f) X(f), \\qquad V(f) = \\frac{A(f)}{j 2 \\pi f}, \\qquad
      D(f) = \\frac{A(f)}{(j 2 \\pi f)^2},

   where :math:`H` is a real (zero-phase) high-pass with a raised-cosine transition from the
   stop band, which ends at the cut-off :math:`f_c` (1 Hz), to the pass band, which starts at
   :math:`f_c + \\Delta f` (1.25 Hz by default):

   .. math::

      H(f) = \\begin{cases} 0 & f \\le f_c \\\\
      \\sin^2\\!\\left(\\dfrac{\\pi}{2}\\,\\dfrac{f - f_c}{\\Delta f}\\right)
      & f_c < f < f_c + \\Delta f \\\\ 1 & f \\ge f_c + \\Delta f \\end{cases}

   The smooth transition keeps the impulse response short (for :math:`\\Delta f` = 0.25 Hz
   the displacement response to an impulse falls to 1 % of its peak 4 s away and to 0.04 %
   10 s away) where a brick wall would ring for the whole record.
4. The inverse FFTs are cut back to the record's samples. With a cut-off of 0 (no band
   removed, only the mean and linear trend of step 1) the mean the forecasts and tapers leave
   in the extended record is first taken out of the extensions alone (a smooth bump over each),
   so the zeroed DC bin leaves the record's samples as they are: the returned acceleration is
   the detrended record exactly.

The three returned signals are samples of one band-limited function and of its first and
second antiderivatives (exact spectral integration), so the velocity is the integral of the
returned acceleration and the displacement that of the velocity, to rounding.

Accuracy: a non-periodic multi-sine between 1.5 and 20 Hz, with an offset and a drift
added, is recovered to better than 1e-3 RMS over the whole record (records of 20 s or more,
100-1000 samples/s; 1e-4 for 162 s), and to 1e-4 more than 3 s from the ends. For broadband random content
the continuation beyond the record is unknowable, and the first and last seconds carry an
error no method removes: on the synthetic excavator record (:mod:`.synthetic`), relative to
the displacement RMS, about 9 % in the first second, 3 % in the next, 1 % from 2 to 4 s and
below 0.2 % farther in (velocity: about half of that). Start evaluation windows a few
seconds into the record where that matters.

References
----------
.. [1] D. M. Boore, "On pads and filters: processing strong-motion data", Bulletin of the
   Seismological Society of America 95(2), 745-750, 2005.
.. [2] A. Brandt and R. Brincker, "Integrating time signals in frequency domain - Comparison
   with time domain integration", Measurement 58, 511-519, 2014.
.. [3] J. P. Burg, "Maximum entropy spectral analysis", PhD thesis, Stanford University, 1975.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._validate import sampling_rate
from ..errors import InputError

DEFAULT_HIGHPASS_HZ = 1.0
"""Cut-off of the removed band [Hz]: content at and below it is removed (SPEC 4)."""

DEFAULT_TRANSITION_HZ = 0.25
"""Width of the raised-cosine transition above the cut-off [Hz]."""

EDGE_S = 4.0
"""Seconds at each end of a record where the integrated motion carries a visible edge error [s].

For broadband content the error relative to the displacement RMS is about 9 % in the first
second, 3 % in the next, 1 % from 2 to 4 s and below 0.2 % farther in (module docstring):
:func:`~platform_suspension.excitation.default_window` leaves this much out at each end.
"""

# Edge forecast (step 2 of the module docstring). The model sees ~100 samples/s: fine enough
# for the band that dominates displacement, coarse enough for a 2 s memory to be 200 taps.
_FORECAST_RATE_HZ = 100.0
_FORECAST_ORDER_S = 2.0
_FORECAST_FIT_S = 30.0
# A forecast that exceeds this multiple of the fitted segment's peak is rejected (a model
# that grows is wrong; a smaller order is tried, then no forecast at all).
_FORECAST_GUARD = 2.0


class IntegratedMotion(NamedTuple):
    """Band-limited acceleration and its integrals (unpacks as ``acc, vel, disp``)."""

    acceleration: np.ndarray
    """Band-limited acceleration [m/s^2]."""
    velocity: np.ndarray
    """Velocity [m/s], the integral of `acceleration`."""
    displacement: np.ndarray
    """Displacement [m], the integral of `velocity`."""


def highpass_response(frequency, highpass_hz=DEFAULT_HIGHPASS_HZ,
                      transition_hz=DEFAULT_TRANSITION_HZ):
    """Zero-phase raised-cosine high-pass gain H(f) used before integration.

    Parameters
    ----------
    frequency : array_like
        Frequencies [Hz] (non-negative).
    highpass_hz : float, default 1.0
        Cut-off [Hz]: the gain is 0 at and below it. 0 keeps everything except the mean.
    transition_hz : float, default 0.25
        Width of the transition [Hz]: the gain is 1 from ``highpass_hz + transition_hz`` up.

    Returns
    -------
    numpy.ndarray
        Gain [-], between 0 and 1, of the same shape as `frequency`.
    """
    f = np.asarray(frequency, dtype=float)
    if highpass_hz == 0:
        return (f > 0).astype(float)
    x = np.clip((f - highpass_hz) / transition_hz, 0.0, 1.0)
    return np.sin(0.5 * np.pi * x) ** 2


def integrate_acceleration(acceleration, fs, highpass_hz=DEFAULT_HIGHPASS_HZ, *,
                           transition_hz=DEFAULT_TRANSITION_HZ) -> IntegratedMotion:
    """Velocity and displacement from acceleration, with the 0-`highpass_hz` band removed.

    Trend removal, linear-prediction edge extension, zero-phase raised-cosine high-pass and
    spectral integration; see the module docstring for the method and its accuracy.

    Parameters
    ----------
    acceleration : array_like
        Acceleration samples [m/s^2], uniformly spaced, one-dimensional, at least 2.
    fs : float
        Sampling rate [1/s].
    highpass_hz : float, default 1.0
        Content at and below this frequency [Hz] is removed (the study removed 0-1 Hz).
        0 removes only the mean and linear trend.
    transition_hz : float, default 0.25
        Width [Hz] of the smooth transition above `highpass_hz`; content from
        ``highpass_hz + transition_hz`` up passes unchanged.

    Returns
    -------
    IntegratedMotion
        ``(acceleration, velocity, displacement)``: the band-limited acceleration [m/s^2] and
        its first [m/s] and second [m] integrals, each of the input's length, mutually
        consistent (each is the time integral of the previous one).

    Raises
    ------
    InputError
        If the samples are not finite or too few, or a frequency argument is out of range.

    References
    ----------
    .. [1] D. M. Boore, "On pads and filters: processing strong-motion data", Bull. Seismol.
       Soc. Am. 95(2), 745-750, 2005.
    .. [2] A. Brandt and R. Brincker, "Integrating time signals in frequency domain -
       Comparison with time domain integration", Measurement 58, 511-519, 2014.
    """
    import scipy.fft as sfft  # imported when used: the package imports fast

    a = np.asarray(acceleration, dtype=float)
    fs = sampling_rate(fs)
    _check_arguments(a, fs, float(highpass_hz), float(transition_hz))
    n = a.size
    t = np.arange(n, dtype=float)
    # Centred abscissa: the least-squares line is then exactly mean + slope * t.
    t -= t.mean()
    slope = np.dot(t, a) / np.dot(t, t)
    a = a - a.mean() - slope * t

    transition = transition_hz if highpass_hz > 0 else DEFAULT_TRANSITION_HZ
    n_pad = int(np.ceil(2.5 / transition * fs))
    right = _forecast(a, fs, n_pad)
    left = _forecast(a[::-1], fs, n_pad)[::-1]
    extended = np.concatenate([left, a, right])
    n_taper = n_pad // 2
    if n_taper > 0:
        ramp = np.sin(0.5 * np.pi * np.arange(n_taper) / n_taper) ** 2
        extended[:n_taper] *= ramp
        extended[-n_taper:] *= ramp[::-1]

    n_fft = sfft.next_fast_len(extended.size, real=True)
    f = sfft.rfftfreq(n_fft, 1.0 / fs)
    if highpass_hz == 0:
        _zero_mean_extensions(extended, n_pad)
    spectrum = sfft.rfft(extended, n_fft) * highpass_response(f, highpass_hz, transition_hz)
    jw = 2j * np.pi * f
    jw[0] = 1.0  # H(0) = 0, so the DC bin is zero whatever it is divided by
    vel_spectrum = spectrum / jw
    disp_spectrum = vel_spectrum / jw
    cut = slice(n_pad, n_pad + n)
    return IntegratedMotion(
        sfft.irfft(spectrum, n_fft)[cut].copy(),
        sfft.irfft(vel_spectrum, n_fft)[cut].copy(),
        sfft.irfft(disp_spectrum, n_fft)[cut].copy(),
    )


def _zero_mean_extensions(extended: np.ndarray, n_pad: int) -> None:
    """Make the extended record's mean 0 by changing its extensions only (in place).

    The forecasts and tapers leave the extended record a mean that the zeroed DC bin would
    otherwise take out of every sample, the record's own included (a constant offset of its
    acceleration). A smooth bump over each extension (0 at both of its ends) carries it instead.
    """
    if n_pad < 2:
        return
    bump = np.sin(np.pi * np.arange(n_pad) / n_pad) ** 2
    total = float(np.sum(extended))
    scale = total / (2.0 * float(np.sum(bump)))
    extended[:n_pad] -= scale * bump
    extended[-n_pad:] -= scale * bump


def _check_arguments(a: np.ndarray, fs: float, highpass_hz: float, transition_hz: float) -> None:
    if a.ndim != 1:
        raise InputError(f"acceleration must be one-dimensional, got shape {a.shape}; pass one axis at a time")
    if a.size < 2:
        raise InputError("acceleration has fewer than 2 samples; give a longer record")
    if not np.all(np.isfinite(a)):
        bad = int(np.flatnonzero(~np.isfinite(a))[0])
        raise InputError(f"acceleration has a NaN or inf at sample {bad}; clean or remove it")
    sampling_rate(fs)
    if not (np.isfinite(transition_hz) and transition_hz > 0):
        raise InputError(f"transition width must be positive, got {transition_hz!r} Hz; use e.g. 0.25 Hz")
    if not (np.isfinite(highpass_hz) and 0 <= highpass_hz):
        raise InputError(f"high-pass frequency must be >= 0 Hz, got {highpass_hz!r}; use e.g. 1 Hz")
    if highpass_hz > 0 and highpass_hz + transition_hz >= fs / 2:
        raise InputError(
            f"high-pass band {highpass_hz:g}-{highpass_hz + transition_hz:g} Hz reaches the Nyquist "
            f"frequency {fs / 2:g} Hz; lower highpass_hz or use a higher sampling rate"
        )


def _burg(x: np.ndarray, order: int) -> np.ndarray:
    """Burg estimate of the AR polynomial [1, a_1, ..., a_p] of `x` (x_n = -sum a_k x_{n-k})."""
    forward = x[1:].copy()
    backward = x[:-1].copy()
    poly = np.ones(1)
    for _ in range(order):
        energy = np.dot(forward, forward) + np.dot(backward, backward)
        if energy <= 0.0:
            break
        k = -2.0 * np.dot(forward, backward) / energy
        poly = np.append(poly, 0.0)
        poly = poly + k * poly[::-1]
        forward, backward = forward[1:] + k * backward[1:], backward[:-1] + k * forward[:-1]
    return poly


def _forecast(a: np.ndarray, fs: float, n_out: int) -> np.ndarray:
    """`n_out` samples continuing `a` beyond its last sample (zeros if nothing is predictable)."""
    from scipy.signal import lfilter, lfiltic  # scipy.signal takes ~1 s to import: only when used

    segment = a[-min(a.size, int(round(_FORECAST_FIT_S * fs))):]
    step = max(1, int(fs // _FORECAST_RATE_HZ))
    # The sub-sequence that ends on the last sample: it carries the newest information.
    sub = segment[::-1][::step][::-1]
    order = min(int(round(_FORECAST_ORDER_S * fs / step)), (sub.size - 1) // 3)
    limit = _FORECAST_GUARD * np.max(np.abs(segment))
    while order >= 1 and limit > 0:
        poly = _burg(sub, order)
        out = np.empty(n_out)
        # The model of the sub-samples forecasts each of the `step` interleaved sub-sequences
        # (phase r holds the output samples r, r + step, ...), from its own history.
        for r in range(min(step, n_out)):
            history = segment[segment.size - step + r::-step][: poly.size - 1]
            state = lfiltic([1.0], poly, y=history)
            out[r::step], _ = lfilter([1.0], poly, np.zeros(out[r::step].size), zi=state)
        if np.all(np.isfinite(out)) and np.max(np.abs(out), initial=0.0) <= limit:
            return out
        order //= 2
    return np.zeros(n_out)


def removal_note(highpass_hz: float) -> str:
    """What a record's processing removed, for reports: ``"0-1 Hz removed before integration"``,
    or ``"mean and linear trend removed (no band removal)"`` for a cut-off of 0."""
    if float(highpass_hz) == 0.0:
        return "mean and linear trend removed (no band removal)"
    return f"0-{float(highpass_hz):g} Hz removed before integration"
