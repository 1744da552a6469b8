"""Frequency weightings of ISO 2631-1 / ISO 8041-1 and their exact application to sampled data.

Each weighting is the analog transfer function of ISO 2631-1:1997 Annex A (restated with
exact parameters in ISO 8041-1:2017, Table 3, Formulae (1)-(5)):

    H(s) = H_h(s) H_l(s) H_t(s) H_s(s),   s = j 2 pi f,   w_i = 2 pi f_i

    band-limiting high-pass  H_h = 1 / (1 + w1/(Q1 s) + (w1/s)^2)
    band-limiting low-pass   H_l = 1 / (1 + s/(Q2 w2) + (s/w2)^2)
    a-v transition           H_t = K (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2)
    upward step              H_s = (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2) (w5/w6)^2

with Q1 = Q2 = 1/sqrt(2); an infinite corner frequency turns its stage (or factor) into 1.

:func:`weight` applies the exact complex response in the frequency domain, so the weighted
signal carries the analog magnitude and phase at every frequency below fs/2: there is no
bilinear-transform warping near the band edge, whatever the sampling rate (see its
docstring for the method and its edge behaviour).

References
----------
.. [1] ISO 2631-1:1997, Mechanical vibration and shock - Evaluation of human exposure to
   whole-body vibration - Part 1: General requirements, clause 1 (frequency ranges), 6.4
   and Table 3 (frequency weighting, weighting factors), Annex A (weighting definitions).
.. [2] ISO 8041-1:2017, Human response to vibration - Measuring instrumentation - Part 1:
   General purpose vibration meters, Table 1 (reference values), Table 3 (weighting
   parameters), Formulae (1)-(5).
.. [3] ISO 2631-4:2001, Annex A (weighting Wb for rail vehicles).
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass

import numpy as np

from .._validate import sampling_rate as _positive_rate
from ..errors import InputError

__all__ = [
    "BandLimitWarning",
    "WEIGHTINGS",
    "WeightingParameters",
    "get_weighting",
    "minimum_sampling_rate",
    "padding_samples",
    "weight",
    "weighting_response",
    "weighting_sections",
]

_Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)
_INF = math.inf

# The padding after the record must hold the weighting's impulse response until it has
# decayed to this fraction of its envelope (-120 dB): the wrap-around error stays below that.
_PADDING_TOLERANCE = 1e-6


class BandLimitWarning(UserWarning):
    """The sampling rate cannot represent the whole ISO 2631-1 frequency range of a weighting."""


@dataclass(frozen=True)
class WeightingParameters:
    """Parameters of one frequency weighting (ISO 8041-1:2017, Table 3).

    Attributes
    ----------
    name : str
        Weighting name, e.g. ``"Wd"``.
    use : str
        What the weighting is for (direction, posture).
    f1, f2 : float
        Band-limiting high-pass and low-pass corner frequencies [Hz].
    f3, f4 : float
        A-v transition zero and pole frequencies [Hz]; ``inf`` when absent.
    q4 : float
        Quality factor of the a-v transition pole [-].
    f5, f6 : float
        Upward-step zero and pole frequencies [Hz]; ``inf`` when absent.
    q5, q6 : float
        Quality factors of the upward step [-].
    k : float
        Gain K [-].
    range_hz : tuple of float
        Frequency range of the weighting's use (ISO 2631-1 clause 1; ISO 2631-4 for Wb) [Hz].
    q1, q2 : float
        Band-limiting quality factors, 1/sqrt(2) for every weighting [-].
    """

    name: str
    use: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float
    q5: float
    f6: float
    q6: float
    k: float
    range_hz: tuple[float, float]
    q1: float = _Q_BUTTERWORTH
    q2: float = _Q_BUTTERWORTH

    @property
    def band_edge_hz(self) -> float:
        """Highest finite corner of the shaping stages (f3, f4, f5, f6) [Hz].

        A weighting without finite shaping corners above its band (Wf, whose whole shape lies
        below 1 Hz) uses its band-limiting low-pass corner f2 instead.
        """
        corners = [f for f in (self.f3, self.f4, self.f5, self.f6) if math.isfinite(f)]
        edge = max(corners, default=0.0)
        # A shape wholly below 1 Hz (Wf) is band-limited by f2, not by its shaping corners.
        return self.f2 if edge < 1.0 else edge

    @property
    def min_sampling_rate(self) -> float:
        """Lowest sampling rate :func:`weight` accepts: 2.5 x the band edge [1/s]."""
        return 2.5 * self.band_edge_hz

    @property
    def decay_time_s(self) -> float:
        """Time constant of the slowest pole of H(s) [s] (its impulse response envelope)."""
        taus = []
        for f, q in ((self.f1, self.q1), (self.f2, self.q2), (self.f4, self.q4), (self.f6, self.q6)):
            if not math.isfinite(f):
                continue
            w = 2.0 * math.pi * f
            if q > 0.5:  # complex pair: envelope exp(-w t / (2 Q))
                rate = w / (2.0 * q)
            else:  # two real poles: the slower one
                rate = w / (2.0 * q) * (1.0 - math.sqrt(1.0 - 4.0 * q * q))
            taus.append(1.0 / rate)
        return max(taus)


# ISO 8041-1:2017 Table 3 (the same parameters as ISO 2631-1:1997 Annex A for Wk, Wd, Wc,
# We, Wj, Wf; Wb as in ISO 8041-1, with the exact gain 1.024 of which ISO 2631-4:2001 Annex A
# prints the rounding), and the frequency range of each weighting's use [Hz]: 0.5-80 Hz for
# health, comfort and perception, 0.1-0.5 Hz for motion sickness (ISO 2631-1 clause 1).
_TABLE = (
    # name   f1     f2     f3    f4    Q4    f5      Q5    f6    Q6    K      range
    ("Wk",   0.4,   100.0, 12.5, 12.5, 0.63, 2.37,   0.91, 3.35, 0.91, 1.0,   (0.5, 80.0)),
    ("Wd",   0.4,   100.0, 2.0,  2.0,  0.63, _INF,   1.0,  _INF, 1.0,  1.0,   (0.5, 80.0)),
    ("Wc",   0.4,   100.0, 8.0,  8.0,  0.63, _INF,   1.0,  _INF, 1.0,  1.0,   (0.5, 80.0)),
    ("We",   0.4,   100.0, 1.0,  1.0,  0.63, _INF,   1.0,  _INF, 1.0,  1.0,   (0.5, 80.0)),
    ("Wj",   0.4,   100.0, _INF, _INF, 1.0,  3.75,   0.91, 5.32, 0.91, 1.0,   (0.5, 80.0)),
    ("Wf",   0.08,  0.63,  _INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1.0,   (0.1, 0.5)),
    ("Wb",   0.4,   100.0, 16.0, 16.0, 0.55, 2.5,    0.9,  4.0,  0.95, 1.024, (0.5, 80.0)),
)  # fmt: skip
_USES = {
    "Wk": "vertical z, seat surface / standing / recumbent",
    "Wd": "horizontal x and y, seated / standing / recumbent",
    "Wc": "horizontal x, seat-back",
    "We": "rotational (roll, pitch, yaw)",
    "Wj": "vertical x under the head, recumbent",
    "Wf": "vertical z, motion sickness",
    "Wb": "vertical z, rail vehicles (ISO 2631-4)",
}

#: The weightings by name (ISO 8041-1:2017 Table 3).
WEIGHTINGS: dict[str, WeightingParameters] = {
    row[0]: WeightingParameters(row[0], _USES[row[0]], *row[1:]) for row in _TABLE
}

_BY_LOWER_NAME = {name.lower(): p for name, p in WEIGHTINGS.items()}


def get_weighting(name: str) -> WeightingParameters:
    """Parameters of weighting `name` (case-insensitive: ``"wd"`` or ``"Wd"``).

    Raises
    ------
    InputError
        Unknown name; the message lists the valid names.
    """
    try:
        return _BY_LOWER_NAME[str(name).strip().lower()]
    except KeyError:
        raise InputError(
            f"unknown frequency weighting {name!r}; choose one of {', '.join(WEIGHTINGS)}"
        ) from None


def minimum_sampling_rate(name: str) -> float:
    """Lowest sampling rate [1/s] accepted by :func:`weight` for weighting `name`.

    It is 2.5 x the band edge, the highest finite corner frequency of the shaping stages
    (f3, f4, f5, f6), or f2 for Wf: 5 samples/s for Wd, 31.25 for Wk.
    """
    return get_weighting(name).min_sampling_rate


def _response(p: WeightingParameters, f: np.ndarray) -> np.ndarray:
    """H(j 2 pi f) for an array of frequencies [Hz]; exact 0 at f = 0 (high-pass)."""
    s = 2j * np.pi * f
    w1 = 2.0 * np.pi * p.f1
    w2 = 2.0 * np.pi * p.f2
    # High-pass written as s^2 / (s^2 + w1 s / Q1 + w1^2): defined at s = 0.
    h = s * s / (s * s + w1 * s / p.q1 + w1 * w1)
    h = h / (1.0 + s / (p.q2 * w2) + (s / w2) ** 2)
    numerator = 1.0 if math.isinf(p.f3) else 1.0 + s / (2.0 * np.pi * p.f3)
    if math.isinf(p.f4):
        denominator = 1.0
    else:
        w4 = 2.0 * np.pi * p.f4
        denominator = 1.0 + s / (p.q4 * w4) + (s / w4) ** 2
    h = h * (p.k * numerator / denominator)
    if math.isfinite(p.f5) and math.isfinite(p.f6):
        w5 = 2.0 * np.pi * p.f5
        w6 = 2.0 * np.pi * p.f6
        h = h * ((1.0 + s / (p.q5 * w5) + (s / w5) ** 2) / (1.0 + s / (p.q6 * w6) + (s / w6) ** 2) * (w5 / w6) ** 2)
    return h


def weighting_response(name: str, frequencies):
    """Complex frequency response H(j 2 pi f) of an ISO 2631-1 / ISO 8041-1 weighting.

    Parameters
    ----------
    name : str
        Weighting: ``"Wk"``, ``"Wd"``, ``"Wc"``, ``"We"``, ``"Wj"``, ``"Wf"`` or ``"Wb"``
        (case-insensitive).
    frequencies : float or array_like
        Frequencies [Hz]. f = 0 gives 0 (the band-limiting high-pass blocks DC); negative
        frequencies give the complex conjugate of the positive ones.

    Returns
    -------
    complex or numpy.ndarray of complex
        H, same shape as `frequencies`; its modulus is the weighting factor [-].

    Raises
    ------
    InputError
        Unknown weighting, or non-finite frequencies.

    References
    ----------
    .. [1] ISO 8041-1:2017, Formulae (1)-(5) and Table 3; ISO 2631-1:1997, Annex A.
    """
    p = get_weighting(name)
    f = np.asarray(frequencies, dtype=float)
    if not np.all(np.isfinite(f)):
        raise InputError("frequencies must be finite numbers [Hz]; remove NaN or inf values")
    h = _response(p, f)
    return complex(h) if h.ndim == 0 else h


@functools.lru_cache(maxsize=64)
def _grid_response(name: str, fs: float, nfft: int) -> np.ndarray:
    """H on the rfft grid of an `nfft`-point transform at `fs`; read-only, cached."""
    from scipy import fft as sp_fft  # imported when used: the package imports fast

    h = _response(WEIGHTINGS[name], sp_fft.rfftfreq(nfft, 1.0 / fs))
    if nfft % 2 == 0:
        # The Nyquist bin of a real signal is real; keep only its in-phase part explicitly.
        h[-1] = h[-1].real
    h.setflags(write=False)
    return h


def padding_samples(name: str, fs: float) -> int:
    """Zero samples :func:`weight` appends so the impulse response decays before wrapping.

    The padding lasts ``ln(1 / 1e-6) x tau`` seconds, tau being the time constant of the
    slowest pole (:attr:`WeightingParameters.decay_time_s`): 7.8 s for the weightings with
    the 0.4 Hz band-limiting high-pass (tau = 0.56 s), 39 s for Wf (0.08 Hz, tau = 2.8 s).
    """
    p = get_weighting(name)
    return int(math.ceil(math.log(1.0 / _PADDING_TOLERANCE) * p.decay_time_s * fs))


def _check_rate(p: WeightingParameters, fs: float) -> None:
    if fs < p.min_sampling_rate:
        raise InputError(
            f"sampling rate {fs:g} samples/s is too low for weighting {p.name}: it needs at least "
            f"{p.min_sampling_rate:g} samples/s (2.5 x its band edge {p.band_edge_hz:g} Hz); "
            f"resample the record to a higher rate"
        )
    upper = p.range_hz[1]
    if fs / 2.0 < upper:
        warnings.warn(
            f"weighting {p.name}: at {fs:g} samples/s the band ends at fs/2 = {fs / 2:g} Hz, below the "
            f"{upper:g} Hz upper limit of the ISO 2631-1 range; the weighted value omits content "
            f"above {fs / 2:g} Hz",
            BandLimitWarning,
            stacklevel=3,
        )


def weight(signal, fs: float, name: str, axis: int = -1) -> np.ndarray:
    """Frequency-weighted acceleration: the signal through an ISO 2631-1 weighting.

    Method: the record is zero-padded, transformed (real FFT), multiplied by the exact analog
    complex response H(j 2 pi f) of the weighting at the FFT bin frequencies, and transformed
    back; the padded part is dropped. The padding (:func:`padding_samples`: 7.8 s for the
    0.4-100 Hz weightings, 39 s for Wf) lets the weighting's impulse response decay to 1e-6
    of its envelope, so nothing wraps around. The result is then, to that precision, the
    sampled output of the causal analog weighting filter, started at rest at the first
    sample, when driven by the band-limited signal whose samples are `signal` (zero before
    and after the record): magnitude and phase are exact at every frequency below fs/2.

    Edge behaviour: the output begins like that of a meter switched on at the first sample.
    A constant offset or an abrupt start excites the 0.4 Hz band-limiting high-pass, whose
    transient decays with a time constant of 0.56 s (about 3 s to 1 %); remove a known bias
    first if the record is short. A record that stops (or starts) abruptly is not
    band-limited, and its band-limited interpolation rings over the samples next to the
    edge, in proportion to |H(fs/2)|: for Wk at 100 samples/s a sinusoid's weighted samples
    deviate by 8 % at the last sample, 0.8 % 20 samples before it, 0.16 % 1 s before it; at
    400 samples/s by 0.3 % at the last sample. An impulse leaks less than 1e-4 of its
    weighted energy to the samples before it (Wk, 400 samples/s).

    Sampling-rate check: the band edge of a weighting is the highest finite corner frequency
    of its shaping stages (f3, f4, f5, f6 of ISO 8041-1 Table 3) - for Wf, whose whole shape
    lies below 1 Hz, its band-limiting corner f2. A sampling rate below 2.5 x the band edge is
    refused (Wd needs at least 5 samples/s, Wk 31.25). When fs/2 is below the upper limit of
    the weighting's ISO 2631-1 frequency range (80 Hz; 0.5 Hz for Wf), a
    :class:`BandLimitWarning` says that content above fs/2 is missing from the weighted value
    (so below 160 samples/s for the 0.5-80 Hz weightings).

    Parameters
    ----------
    signal : array_like
        Acceleration [m/s^2] (or any quantity; the weighting is linear), one or more signals
        sampled along `axis`; e.g. shape (n_candidates, n_samples).
    fs : float
        Sampling rate [1/s].
    name : str
        Weighting name (case-insensitive), e.g. ``"Wd"``.
    axis : int, default -1
        Time axis of `signal`.

    Returns
    -------
    numpy.ndarray
        Weighted signal [same unit as `signal`], same shape, float64.

    Raises
    ------
    InputError
        Unknown weighting, sampling rate too low or not positive, empty or non-finite signal.

    Warns
    -----
    BandLimitWarning
        fs/2 below the upper end of the weighting's ISO 2631-1 frequency range.

    References
    ----------
    .. [1] ISO 2631-1:1997, 6.4 and Annex A; ISO 8041-1:2017, Formulae (1)-(5), Table 3.
    """
    from scipy import fft as sp_fft  # imported when used: the package imports fast

    p = get_weighting(name)
    fs = _positive_rate(fs)
    _check_rate(p, fs)
    x = np.asarray(signal, dtype=float)
    if x.ndim == 0:
        raise InputError("signal must be an array of samples, got a scalar; pass the whole record")
    if not -x.ndim <= axis < x.ndim:
        raise InputError(f"axis {axis} is out of range for a signal of shape {x.shape}; pass the time axis")
    axis %= x.ndim
    n = x.shape[axis]
    if n == 0:
        raise InputError("signal is empty; give at least one sample")
    if not np.all(np.isfinite(x)):
        raise InputError("signal contains NaN or inf; clean or remove those samples before weighting")
    nfft = sp_fft.next_fast_len(n + padding_samples(p.name, fs), real=True)
    h = _grid_response(p.name, fs, nfft)
    shape = [1] * x.ndim
    shape[axis] = h.size
    # Rows (a batch of candidates) are transformed in parallel; each row's result is the same.
    spectrum = sp_fft.rfft(x, n=nfft, axis=axis, workers=-1)
    spectrum *= h.reshape(shape)
    y = sp_fft.irfft(spectrum, n=nfft, axis=axis, overwrite_x=True, workers=-1)
    keep = [slice(None)] * x.ndim
    keep[axis] = slice(0, n)
    return y[tuple(keep)]



def weighting_sections(name: str, fs: float) -> tuple[np.ndarray, float]:
    """A weighting as a cascade of digital second-order sections, for recursive filtering.

    Each analog stage of Annex A (band-limiting high-pass and low-pass, a-v transition, upward
    step) becomes one section by the bilinear transform, its frequency axis pre-warped at the
    stage's pole frequency (f1, f2, f4, sqrt(f5 f6)), so the corners fall where the standard puts
    them. This is the recursive filter of a digital meter; :func:`weight` is exact instead. On
    the study's platform accelerations at 400 samples/s the weighted RMS of the two differ by
    about 1e-5 (Wd), more where a signal has much content near fs/2 (the bilinear transform
    compresses the band there).

    Parameters
    ----------
    name : str
        Weighting name, e.g. ``"Wd"``.
    fs : float
        Sampling rate [1/s].

    Returns
    -------
    sos : numpy.ndarray, shape (sections, 6)
        ``b0, b1, b2, 1, a1, a2`` per section (SciPy's ``sosfilt`` layout).
    gain : float
        The weighting's gain K.

    References
    ----------
    .. [1] ISO 8041-1:2017, Formulae (1)-(5), Table 3; ISO 2631-1:1997, Annex A.
    .. [2] Oppenheim A.V., Schafer R.W. (2010). Discrete-Time Signal Processing, 3rd ed.,
       Pearson, 7.2 (bilinear transformation, frequency pre-warping).
    """
    p = get_weighting(name)
    fs = _positive_rate(fs)
    _check_rate(p, fs)

    def w(f):
        return 2.0 * math.pi * f

    # Analog sections (b2, b1, b0) / (a2, a1, a0) in s, and the frequency they are pre-warped at.
    stages = [((1.0, 0.0, 0.0), (1.0, w(p.f1) / p.q1, w(p.f1) ** 2), w(p.f1)),
              ((0.0, 0.0, w(p.f2) ** 2), (1.0, w(p.f2) / p.q2, w(p.f2) ** 2), w(p.f2))]
    if math.isfinite(p.f4):
        w4 = w(p.f4)
        zero = (0.0, 0.0, w4 * w4) if math.isinf(p.f3) else (0.0, w4 * w4 / w(p.f3), w4 * w4)
        stages.append((zero, (1.0, w4 / p.q4, w4 * w4), w4))
    if math.isfinite(p.f5) and math.isfinite(p.f6):
        w5, w6 = w(p.f5), w(p.f6)
        stages.append(((1.0, w5 / p.q5, w5 * w5), (1.0, w6 / p.q6, w6 * w6), math.sqrt(w5 * w6)))
    sos = []
    for (b2, b1, b0), (a2, a1, a0), warp in stages:
        c = warp / math.tan(0.5 * warp / fs)  # s = c (z - 1) / (z + 1)
        num = np.array([b2 * c * c + b1 * c + b0, 2.0 * (b0 - b2 * c * c), b2 * c * c - b1 * c + b0])
        den = np.array([a2 * c * c + a1 * c + a0, 2.0 * (a0 - a2 * c * c), a2 * c * c - a1 * c + a0])
        sos.append(np.concatenate([num / den[0], den / den[0]]))
    return np.array(sos), float(p.k)
