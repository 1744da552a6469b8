r"""ISO 7096 input spectral classes EM1-EM9 and seeded synthetic vertical records of them.

ISO 7096 tests the seats of earth-moving machines vertically with the floor vibration of a
machine class (EM1-EM9), each given as a one-sided acceleration PSD

.. math::

    G(f) = G_0\,\lvert H_{HP}(f)\,H_{LP}(f)\rvert^2 \quad [(m/s^2)^2/Hz],

with Butterworth high- and low-pass filters :math:`H_{HP}, H_{LP}` (an n-pole filter is the
cascade of the second-order sections of the stated quality factors; a 1-pole filter is first
order). The classes are data (``data/iso7096_spectra.toml``, EN ISO 7096:2000 as the HVLab
toolbox implements it); :func:`iso7096_target_psd` evaluates G(f).

Test signal (:func:`iso7096_record`): Gaussian white noise from a seeded generator, filtered
by :math:`\sqrt{G_0}\,H_{HP} H_{LP}` and by an 8-pole band-pass over the class's band (a
4-pole Butterworth high-pass at the lower band edge and a 4-pole low-pass at the upper edge),
scaled to the class's RMS, with 0.5 s cosine tapers at both ends; at least 100 samples/s.
The filters are the analog responses applied to the noise's discrete Fourier transform, so
they are exact at every sampling rate (no bilinear warping) and have no start-up transient
(the filtered noise is periodic over the record, and the tapers bring its ends to zero).

The RMS a record is scaled to is the RMS of the class's PSD over its band,
:attr:`Iso7096Class.record_rms_m_s2`: the tolerance of the standard applies to the PSD
(+-0.1 of its maximum), and eight classes' stated RMS values agree with their PSDs to within
1.8 %. EM7's does not: its stated 2.36 m/s^2 exceeds the 2.25 m/s^2 its PSD integrates to over
the band (ISO 5007's tractor class AG1, with the same filters and G0, states 2.26). A record
scaled to 2.36 would lie 9.5 % above the PSD at its peak, at the edge of the tolerance before
any random scatter; so EM7's records follow the PSD (2.25 m/s^2, 4.5 % below the stated RMS).
:attr:`Iso7096Class.stated_rms_m_s2` keeps the stated value.

References
----------
.. [1] EN ISO 7096:2000, Earth-moving machinery - Laboratory evaluation of operator seat
   vibration (input spectral classes EM1-EM9, test signal).
.. [2] ISO 10326-1:1992, Mechanical vibration - Laboratory method for evaluating vehicle seat
   vibration - Part 1: Basic requirements.
.. [3] S. Butterworth, "On the theory of filter amplifiers", Wireless Engineer 7, 536-541, 1930.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from types import MappingProxyType
from typing import Mapping

import numpy as np

from .._validate import sampling_rate
from ..errors import InputError
from .record import USER_RECORD_HIGHPASS_HZ, Record

__all__ = ["NAMED_RECORD_DURATION_S", "NAMED_RECORD_FS", "NAMED_RECORD_SEED", "Iso7096Class", "butterworth_response",
           "is_iso7096_class_name", "iso7096_class", "iso7096_classes", "iso7096_named_record", "iso7096_record",
           "iso7096_target_psd"]

_DATA_FILE = "iso7096_spectra.toml"
MODEL_PREFIX = "iso7096_"

#: A record named by its class alone ("EM6" where a record file is accepted) is generated
#: with these: 60 s at 200 samples/s from seed 1, the record that
#: ``platform-suspension excitation synthetic --class EM6`` writes by default.
NAMED_RECORD_DURATION_S = 60.0
NAMED_RECORD_FS = 200.0
NAMED_RECORD_SEED = 1


@dataclass(frozen=True)
class Iso7096Class:
    """One ISO 7096 input spectral class: its PSD G(f) = G0 |H_HP(f) H_LP(f)|^2 and band.

    Attributes
    ----------
    name : str
        "EM1" ... "EM9".
    highpass_poles, lowpass_poles : int
        Poles of the Butterworth high- and low-pass filters (1, 2, 4 or 8).
    highpass_hz, lowpass_hz : float
        Their corner frequencies [Hz].
    g0 : float
        Level G0 of the PSD [(m/s^2)^2/Hz].
    stated_rms_m_s2 : float
        RMS the standard states over the band [m/s^2].
    band_hz : tuple of float
        (lower, upper) edge of the band [Hz].
    note : str
        Remark on the class's data (empty for most).
    """

    name: str
    highpass_poles: int
    highpass_hz: float
    lowpass_poles: int
    lowpass_hz: float
    g0: float
    stated_rms_m_s2: float
    band_hz: tuple[float, float]
    note: str = ""

    def psd(self, frequency) -> np.ndarray:
        """The target PSD G(f) [(m/s^2)^2/Hz] at `frequency` [Hz] (also outside the band)."""
        f = np.asarray(frequency, dtype=float)
        return self.g0 * np.abs(self._shape_response(f)) ** 2

    @property
    def record_rms_m_s2(self) -> float:
        """RMS of the PSD over the band, sqrt(integral of G(f) df) [m/s^2]: what records are scaled to."""
        return _band_rms(self)

    @property
    def psd_maximum(self) -> float:
        """Maximum of G(f) over the band [(m/s^2)^2/Hz], the reference of the PSD tolerance."""
        lower, upper = self.band_hz
        return float(np.max(self.psd(np.linspace(lower, upper, 20001))))

    def _shape_response(self, f: np.ndarray) -> np.ndarray:
        return (butterworth_response(f, self.highpass_hz, self.highpass_poles, highpass=True)
                * butterworth_response(f, self.lowpass_hz, self.lowpass_poles, highpass=False))

    def _band_pass_response(self, f: np.ndarray) -> np.ndarray:
        half = _test_signal()["band_pass_poles"] // 2
        lower, upper = self.band_hz
        return (butterworth_response(f, lower, half, highpass=True)
                * butterworth_response(f, upper, half, highpass=False))


@lru_cache(maxsize=None)
def _band_rms(spectral_class: Iso7096Class) -> float:
    from scipy.integrate import quad  # half a second to import: only when used

    lower, upper = spectral_class.band_hz
    corners = [c for c in (spectral_class.highpass_hz, spectral_class.lowpass_hz) if lower < c < upper]
    mean_square, _ = quad(lambda f: float(spectral_class.psd(f)), lower, upper, points=corners or None,
                          limit=200, epsabs=0.0, epsrel=1e-10)
    return math.sqrt(mean_square)


def butterworth_response(frequency, corner_hz: float, poles: int, *, highpass: bool) -> np.ndarray:
    """Complex frequency response of an analog Butterworth high- or low-pass filter.

    An n-pole filter (n even) is the cascade of second-order sections with the quality factors
    of the data file (``[butterworth_q]``); a 1-pole filter is first order.

    Parameters
    ----------
    frequency : array_like
        Frequencies [Hz].
    corner_hz : float
        Corner (-3 dB) frequency [Hz].
    poles : int
        Number of poles: 1 or a key of ``[butterworth_q]`` (2, 4, 8).
    highpass : bool
        High-pass (True) or low-pass (False).

    Returns
    -------
    numpy.ndarray
        H(j 2 pi f) [-], complex.

    References
    ----------
    .. [1] S. Butterworth, Wireless Engineer 7, 536-541, 1930.
    """
    s = 1j * np.asarray(frequency, dtype=float) / corner_hz  # s / w_c
    if poles == 1:
        return s / (1.0 + s) if highpass else 1.0 / (1.0 + s)
    response = np.ones_like(s)
    for q in _butterworth_q()[poles]:
        denominator = s * s + s / q + 1.0
        response = response * (s * s / denominator if highpass else 1.0 / denominator)
    return response


def iso7096_classes() -> Mapping[str, Iso7096Class]:
    """The ISO 7096 input spectral classes EM1-EM9 by name, as in ``data/iso7096_spectra.toml``."""
    return _data()[0]


def iso7096_class(name: str) -> Iso7096Class:
    """The ISO 7096 input spectral class called `name` ("EM1" ... "EM9", any case).

    Raises
    ------
    InputError
        An unknown name; the message lists the valid ones.
    """
    classes = iso7096_classes()
    key = str(name).strip().upper()
    if key not in classes:
        raise InputError(f"unknown ISO 7096 input spectral class {name!r}; use one of {', '.join(classes)}")
    return classes[key]


def is_iso7096_class_name(name) -> bool:
    """Whether `name` (a string or path) is the name of an ISO 7096 class, "EM1" ... "EM9" (any case)."""
    try:
        text = str(name).strip().upper()
    except Exception:  # noqa: BLE001 - anything without a string form is no class name
        return False
    return text in iso7096_classes()


def iso7096_named_record(name: str) -> Record:
    """The record a class name stands for where a record file is accepted ("EM6" ...).

    :func:`iso7096_record` of the class with :data:`NAMED_RECORD_DURATION_S` (60 s),
    :data:`NAMED_RECORD_FS` (200 samples/s) and :data:`NAMED_RECORD_SEED` (1).

    References
    ----------
    .. [1] EN ISO 7096:2000 (input spectral classes EM1-EM9, test signal).
    """
    return iso7096_record(name, NAMED_RECORD_DURATION_S, NAMED_RECORD_FS, NAMED_RECORD_SEED)


def iso7096_target_psd(name: str, frequency) -> np.ndarray:
    """Target acceleration PSD G(f) = G0 |H_HP(f) H_LP(f)|^2 of an ISO 7096 class.

    Parameters
    ----------
    name : str
        Class, "EM1" ... "EM9".
    frequency : array_like
        Frequencies [Hz].

    Returns
    -------
    numpy.ndarray
        One-sided PSD [(m/s^2)^2/Hz]; the standard defines it over the class's band
        (:attr:`Iso7096Class.band_hz`), and its tolerance is +-0.1 of its maximum there.

    References
    ----------
    .. [1] EN ISO 7096:2000 (input spectral classes EM1-EM9).
    """
    return iso7096_class(name).psd(frequency)


def iso7096_record(name: str, duration_s: float, fs: float, seed: int = 0) -> Record:
    """Seeded synthetic vertical floor acceleration of an ISO 7096 input spectral class.

    Gaussian white noise filtered by sqrt(G0) H_HP H_LP and by the 8-pole band-pass over the
    class's band, scaled to :attr:`Iso7096Class.record_rms_m_s2` (the RMS of the PSD over the
    band; for EM7 2.25 m/s^2, not the stated 2.36: see the module docstring), then cosine
    tapers of 0.5 s at both ends.

    Parameters
    ----------
    name : str
        Class, "EM1" ... "EM9".
    duration_s : float
        Record length [s], more than the two tapers (1 s).
    fs : float
        Sampling rate [1/s], at least 100 samples/s.
    seed : int, default 0
        Seed of the noise (non-negative); the same seed, class, duration and rate give a
        bit-identical record.

    Returns
    -------
    Record
        Axis z [m/s^2] at `fs`; ``metadata`` holds ``model`` (``iso7096_em6`` ...),
        ``seed``, ``spectral_class``, ``rms_m_s2`` (before the tapers) and ``band_hz``.

    Raises
    ------
    InputError
        An unknown class, a rate below 100 samples/s, a record no longer than its tapers, a
        negative or non-integer seed.

    References
    ----------
    .. [1] EN ISO 7096:2000 (test signal: filtered white noise, tapers, sampling rate).
    """
    import scipy.fft as sfft  # imported when used: the package imports fast

    spectral_class = iso7096_class(name)
    rules = _test_signal()
    fs = sampling_rate(fs)
    if fs < rules["minimum_fs"]:
        raise InputError(f"sampling rate {fs:g} samples/s is below the {rules['minimum_fs']:g} samples/s ISO 7096 "
                         f"asks of a test signal; use fs >= {rules['minimum_fs']:g}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}; pass e.g. seed=0")
    taper_samples = int(round(rules["taper_s"] * fs))
    n = _sample_count(duration_s, fs, taper_samples, rules["taper_s"])

    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(int(seed))))
    f = sfft.rfftfreq(n, 1.0 / fs)
    response = math.sqrt(spectral_class.g0) * spectral_class._shape_response(f) * spectral_class._band_pass_response(f)
    filtered = sfft.irfft(sfft.rfft(rng.standard_normal(n)) * response, n)
    rms = spectral_class.record_rms_m_s2
    acceleration = filtered * (rms / math.sqrt(float(np.mean(filtered ** 2))))
    acceleration = _cosine_tapered(acceleration, taper_samples)
    metadata = {
        "model": MODEL_PREFIX + spectral_class.name.lower(),
        "seed": int(seed),
        "spectral_class": spectral_class.name,
        "rms_m_s2": rms,
        "band_hz": spectral_class.band_hz,
        "duration_s": n / fs,
    }
    return Record(fs, {"z": acceleration}, name=f"ISO 7096 {spectral_class.name} (synthetic, seed {int(seed)})",
                  metadata=metadata, highpass_hz=USER_RECORD_HIGHPASS_HZ)


def _sample_count(duration_s, fs: float, taper_samples: int, taper_s: float) -> int:
    try:
        duration = float(duration_s)
    except (TypeError, ValueError):
        raise InputError(f"duration must be a number of seconds, got {duration_s!r}; pass e.g. 60") from None
    n = int(round(duration * fs)) if math.isfinite(duration) else 0
    if n <= 2 * taper_samples:
        raise InputError(f"duration {duration_s!r} s is no longer than the two {taper_s:g} s tapers of an ISO 7096 "
                         f"test signal; give more than {2 * taper_s:g} s")
    return n


def _cosine_tapered(signal: np.ndarray, taper_samples: int) -> np.ndarray:
    """`signal` with raised-cosine ramps over its first and last `taper_samples` samples (0 at the ends)."""
    ramp = 0.5 * (1.0 - np.cos(np.pi * np.arange(taper_samples) / taper_samples))
    out = signal.copy()
    out[:taper_samples] *= ramp
    out[signal.size - taper_samples:] *= ramp[::-1]
    return out


def _butterworth_q() -> Mapping[int, tuple[float, ...]]:
    return _data()[1]


def _test_signal() -> Mapping:
    return _data()[2]


@lru_cache(maxsize=1)
def _data():
    text = resources.files(__package__).joinpath("data", _DATA_FILE).read_text(encoding="utf-8")
    data = tomllib.loads(text)
    q = MappingProxyType({int(poles): tuple(float(v) for v in values)
                          for poles, values in data["butterworth_q"].items()})
    classes = MappingProxyType({
        name: Iso7096Class(
            name=name,
            highpass_poles=int(c["highpass_poles"]),
            highpass_hz=float(c["highpass_hz"]),
            lowpass_poles=int(c["lowpass_poles"]),
            lowpass_hz=float(c["lowpass_hz"]),
            g0=float(c["g0"]),
            stated_rms_m_s2=float(c["rms_m_s2"]),
            band_hz=(float(c["band_hz"][0]), float(c["band_hz"][1])),
            note=str(c.get("note", "")),
        )
        for name, c in data["classes"].items()
    })
    return classes, q, MappingProxyType(dict(data["test_signal"]))
