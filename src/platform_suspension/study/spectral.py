"""The linear passive unit in the frequency domain: Eq. 28-29 as spectral integrals.

For the passive unit (Eq. 1-2), ``m x'' + c (x' - u') + 4k (x - u) = 0``, driven by the base
acceleration a = u'' with one-sided power spectrum G_a(f), the two metrics of Eq. 27 are

    f_acc^2  = integral |W_d(f)|^2 |T(f)|^2 G_a(f) df,   T   = (4k + j w c) / (4k - m w^2 + j w c)
    f_disp^2 = integral |H_r(f)|^2 G_a(f) df,            H_r = -m / (4k - m w^2 + j w c)

(w = 2 pi f; T maps base to platform absolute acceleration, H_r base acceleration to
relative displacement r = x - u). Evaluated on the discrete spectrum of a record window, the
integrals are the metrics of the window's periodic steady state: no simulation, so a batch
of designs costs microseconds. The optimisation tests use this as an exact objective; the
excitation calibration uses it to fit the spectrum fast.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ..errors import InputError
from ..iso2631.weightings import weighting_response


def passive_unit_response(frequency, k, c, mass):
    """Transmissibility and relative-displacement receptance of the passive unit (Eq. 1-2).

    Parameters
    ----------
    frequency : array_like
        Frequencies [Hz].
    k : float or array_like
        Stiffness of one of the four springs [N/m] (total 4k).
    c : float or array_like
        Damping coefficient [N s/m].
    mass : float
        Moving mass [kg].

    Returns
    -------
    transmissibility : numpy.ndarray of complex
        Platform absolute acceleration per unit base acceleration, T(f) [-].
    receptance : numpy.ndarray of complex
        Relative displacement per unit base acceleration, H_r(f) [m/(m/s^2)] = [s^2].

    Notes
    -----
    `k` and `c` broadcast against `frequency`; pass them as column vectors, shape (n, 1),
    to get an (n, n_freq) table for a batch of designs.

    References
    ----------
    .. [1] The study, Eq. 1-2.
    """
    jw = 2j * np.pi * np.asarray(frequency, dtype=float)
    stiffness = 4.0 * np.asarray(k, dtype=float)
    damping = np.asarray(c, dtype=float)
    denominator = stiffness + jw * damping + mass * jw ** 2
    return (stiffness + jw * damping) / denominator, -mass / denominator


def one_sided_power(signal, fs):
    """Frequencies and one-sided power per FFT bin of a real signal.

    Parameters
    ----------
    signal : array_like
        Samples (e.g. acceleration [m/s^2]), length N.
    fs : float
        Sampling rate [1/s].

    Returns
    -------
    frequency : numpy.ndarray
        Bin frequencies [Hz], N // 2 + 1 of them.
    power : numpy.ndarray
        Power per bin [unit^2]; ``power.sum()`` equals the mean square of the signal
        (Parseval), so ``power / (fs / N)`` is the one-sided PSD [unit^2/Hz].
    """
    x = np.asarray(signal, dtype=float)
    n = x.size
    spectrum = np.fft.rfft(x)
    power = np.abs(spectrum) ** 2 / n ** 2
    power[1:(n + 1) // 2] *= 2.0  # fold negative frequencies; DC and Nyquist appear once
    return np.fft.rfftfreq(n, 1.0 / fs), power


def passive_unit_spectral_metrics(k, c, mass, frequency, power, weighting="Wd"):
    """f_acc (Eq. 28) and f_disp (Eq. 29) of passive designs from a base-acceleration spectrum.

    Parameters
    ----------
    k, c : float or array_like
        Spring stiffness (one of four) [N/m] and damping [N s/m]; equal shapes, (n,) for a batch.
    mass : float
        Moving mass [kg].
    frequency : array_like
        Frequencies of the spectral lines [Hz].
    power : array_like
        One-sided power of the base acceleration at those lines [(m/s^2)^2] (per line, not per Hz).
    weighting : str, default "Wd"
        ISO 2631-1 weighting applied to the platform acceleration.

    Returns
    -------
    f_acc : numpy.ndarray
        RMS of the weighted absolute platform acceleration [m/s^2].
    f_disp : numpy.ndarray
        RMS of the relative displacement [m].

    References
    ----------
    .. [1] The study, Eq. 1-2, 28-29; ISO 2631-1:1997, Annex A (Wd).
    """
    f = np.asarray(frequency, dtype=float)
    g = np.asarray(power, dtype=float)
    return _spectral_metrics(k, c, mass, f, g, _weighted_power(weighting, f, g))


def _weighted_power(weighting: str, f, g) -> np.ndarray:
    """``|W(f)|^2 G``: the power the weighted acceleration's lines carry per unit |T|^2."""
    return np.abs(weighting_response(weighting, f)) ** 2 * g


def _spectral_metrics(k, c, mass, f, g, weighted_power):
    """:func:`passive_unit_spectral_metrics` with the weighted power ``|W|^2 G`` given."""
    k = np.atleast_1d(np.asarray(k, dtype=float))
    c = np.atleast_1d(np.asarray(c, dtype=float))
    if k.shape != c.shape:
        raise InputError(f"k and c must have the same shape, got {k.shape} and {c.shape}")
    w = 2.0 * np.pi * f
    inertia = mass * w * w
    f_acc = np.empty(k.shape)
    f_disp = np.empty(k.shape)
    # |T|^2 = (K^2 + (w c)^2) / D and |H_r|^2 = m^2 / D, D = (K - m w^2)^2 + (w c)^2, K = 4k: real
    # arithmetic on (designs x lines) tables, in chunks of a few tens of MB.
    chunk = max(1, 2 ** 21 // max(f.size, 1))
    for i in range(0, k.size, chunk):
        sl = slice(i, i + chunk)
        stiffness = 4.0 * k[sl, None]
        damping_squared = (w[None, :] * c[sl, None]) ** 2
        inverse_denominator = 1.0 / ((stiffness - inertia[None, :]) ** 2 + damping_squared)
        f_acc[sl] = np.sqrt(((stiffness * stiffness + damping_squared) * inverse_denominator) @ weighted_power)
        f_disp[sl] = mass * np.sqrt(inverse_denominator @ g)
    return f_acc, f_disp


class SpectralPassiveMetrics:
    """Evaluation function of the passive unit on one acceleration window, for a ``Problem``.

    Parameters
    ----------
    mass : float
        Moving mass [kg].
    acceleration : array_like
        Base acceleration over the integration window [m/s^2].
    fs : float
        Sampling rate [1/s].
    weighting : str, default "Wd"
        Weighting of the platform acceleration.

    Notes
    -----
    Calling it with a batch ``X`` of shape (n, 2), columns (k, c), or with ``{"k": ...,
    "c": ...}`` returns ``{"f_acc": ..., "f_disp": ...}``, the periodic steady-state metrics
    of the window (see the module docstring).
    """

    objectives = ("f_acc", "f_disp")

    def __init__(self, mass: float, acceleration, fs: float, weighting: str = "Wd") -> None:
        if not (np.isfinite(mass) and mass > 0):
            raise InputError(f"mass must be positive, got {mass!r} kg")
        self.mass = float(mass)
        self.weighting = weighting
        self.frequency, self.power = one_sided_power(acceleration, fs)
        self._weighted_power = _weighted_power(weighting, self.frequency, self.power)

    def __call__(self, designs) -> dict[str, np.ndarray]:
        if not isinstance(designs, Mapping):
            X = np.atleast_2d(np.asarray(designs, dtype=float))
            designs = {"k": np.ascontiguousarray(X[:, 0]), "c": np.ascontiguousarray(X[:, 1])}
        missing = {"k", "c"} - set(designs)
        if missing:
            raise InputError(f"the passive unit needs design variables k and c; missing {', '.join(sorted(missing))}")
        f_acc, f_disp = _spectral_metrics(designs["k"], designs["c"], self.mass, self.frequency, self.power,
                                          self._weighted_power)
        return {"f_acc": f_acc, "f_disp": f_disp}


def displacement_ratio_bound(k: float, c: float, mass: float, *, weighting: str = "Wd",
                             band_hz: tuple[float, float] = (1.0, 200.0)) -> tuple[float, float]:
    r"""Least possible f_disp / f_acc of a passive design, whatever the base spectrum.

    For the passive unit (Eq. 1-2) driven by base acceleration with one-sided spectrum G(f),
    :math:`f_{acc}^2 = \int |W T|^2 G\,df` and :math:`f_{disp}^2 = \int |H_r|^2 G\,df`, and
    :math:`|H_r|^2 / |W T|^2 = m^2 / (|W|^2 |4k + j\omega c|^2)`. Hence

    .. math:: \frac{f_{disp}}{f_{acc}} \ge \min_f \frac{m}{|W(f)|\,|4k + j 2\pi f c|}

    over the band the spectrum occupies (above the 1 Hz high-pass of the record pipeline,
    below fs/2).

    Parameters
    ----------
    k, c : float
        Spring stiffness (one of four) [N/m] and damping [N s/m].
    mass : float
        Moving mass [kg].
    weighting : str, default "Wd"
        Weighting of f_acc.
    band_hz : (float, float), default (1, 200)
        Band of the spectrum [Hz].

    Returns
    -------
    ratio : float
        The bound [m / (m/s^2)] = [s^2].
    frequency : float
        Frequency where it is reached [Hz] (a spectrum concentrated there attains it).

    References
    ----------
    .. [1] The study, Eq. 1-2, 28-29.
    """
    f = np.geomspace(band_hz[0], band_hz[1], 20001)
    t, h = passive_unit_response(f, k, c, mass)
    ratio = np.abs(h) / (np.abs(weighting_response(weighting, f)) * np.abs(t))
    i = int(np.argmin(ratio))
    return float(ratio[i]), float(f[i])
