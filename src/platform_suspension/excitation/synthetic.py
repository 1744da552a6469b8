r"""Synthetic cabin-floor vibration of a bucket-wheel excavator (the embedded default record).

The study's excitation is a field measurement under the operator's seat of the bucket-wheel
excavator SchRs 1320 (triaxial, 400 samples/s, 162 s), dominated by the digging-force
frequency of about 2.418 Hz; the record is not public (SPEC 4). :func:`excavator_cabin`
generates a stand-in from a seed with the stochastic model below; its parameters are data
(``data/excavator_cabin.json``, :class:`ExcavatorCabinParameters`), so a calibration can
rewrite them without touching code.

Model
-----
Per axis :math:`i \in \{x, y, z\}` the acceleration [m/s^2] is a digging component plus
broadband machine vibration,

.. math::

    a_i(t) = s_i\,\alpha(t) \sum_{h=1}^{H_i} \rho_{i,h} \cos\!\big(h\,\phi(t) + \psi_{i,h}\big)
             + b_i(t).

*Digging component.* The bucket-wheel cutting force is periodic at :math:`f_d` (2.418 Hz)
with harmonics :math:`h f_d`; amplitude ratios :math:`\rho_{i,1} = 1` and
:math:`\rho_{i,h}` (``harmonic_ratios``, h = 2, 3, ...); fixed random phases
:math:`\psi_{i,h}`. The wheel speed and the cut vary slowly, which the model expresses by a
common phase and amplitude modulation:

.. math::

    \phi(t) = 2\pi f_d t + 2\pi\,\sigma_f \int_0^t u_f(\tau)\,d\tau, \qquad
    \alpha(t) = \exp\!\big(\sigma_a u_a(t) - \sigma_a^2\big),

with :math:`u_f, u_a` independent, zero-mean, unit-variance Gaussian processes whose power
spectral density is Gaussian-shaped with standard deviation :math:`B`
(``modulation_bandwidth_hz``), :math:`\sigma_f` the RMS frequency deviation
(``line_width_hz``: the half-width of the spectral line at :math:`f_d`, :math:`h\sigma_f` at
the h-th harmonic) and :math:`\sigma_a` the RMS of the log-amplitude
(``amplitude_variation``; :math:`E[\alpha^2] = 1`). The scale :math:`s_i` makes the RMS of
the digging component over the record exactly ``digging_rms`` of the axis.

*Broadband component.* :math:`b_i` is stationary Gaussian-like noise with the one-sided power
spectral density :math:`S_i(f)` [(m/s^2)^2/Hz] given as a log-log piecewise-linear function
through knot frequencies :math:`f_k` (``knots_hz``, shared by the axes) with levels
:math:`S_{i,k}` (``broadband_psd``): between knots

.. math::

    \log S_i(f) = \log S_{i,k} + \frac{\log f - \log f_k}{\log f_{k+1} - \log f_k}
                  \big(\log S_{i,k+1} - \log S_{i,k}\big),

zero outside the first and last knot (and on a segment with a zero level). It is synthesised
as a random-phase multisine on the record's FFT grid :math:`f_n = n\,f_s/N`,
:math:`b_i(t) = \sum_n \sqrt{2 S_i(f_n) \Delta f}\,\cos(2\pi f_n t + \beta_{i,n})` with
independent uniform phases: its samples are Gaussian in distribution (central limit theorem)
and its periodogram equals :math:`S_i` exactly, so levels do not scatter from seed to seed
(which keeps a calibration against the study's results stable). The knots are dense between
0.5 and 5 Hz because the platform's natural frequencies (about 1.4 Hz) make its optimum
sensitive to the content just above the 1 Hz high-pass.

The axes share the modulation (one machine) and have independent phases. Random numbers come
from ``numpy.random.Generator(PCG64)`` streams spawned from ``SeedSequence(seed)``: one for
the modulation, one per axis, so a record is bit-identical on rerun and an axis does not
change when another one is added or removed. The synthesis is periodic over the record
length, so a different `duration_s` gives a different realisation.

References
----------
.. [1] M. Shinozuka and C.-M. Jan, "Digital simulation of random processes and its
   applications", Journal of Sound and Vibration 25(1), 111-128, 1972 (spectral
   representation: random-phase sums of cosines).
"""

from __future__ import annotations

import functools
import json
import math
import os
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ..errors import InputError
from .record import AXES, Record

DEFAULT_SEED = 1320
"""Seed of the embedded default record (the excavator's type number, SchRs 1320)."""

MODEL_NAME = "excavator_cabin"

_DATA_FILE = "excavator_cabin.json"
_STATUSES = ("uncalibrated", "calibrated")


@dataclass(frozen=True)
class CabinAxisParameters:
    """Parameters of one axis of the synthetic cabin record.

    Attributes
    ----------
    digging_rms : float
        RMS of the digging component (fundamental and harmonics) [m/s^2].
    harmonic_ratios : tuple of float
        Amplitudes of the harmonics 2 f_d, 3 f_d, ... relative to the fundamental [-].
    broadband_psd : tuple of float
        Broadband one-sided PSD at the knot frequencies [(m/s^2)^2/Hz].
    """

    digging_rms: float
    harmonic_ratios: tuple[float, ...]
    broadband_psd: tuple[float, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "digging_rms", _number(self.digging_rms, "digging_rms", minimum=0.0))
        object.__setattr__(self, "harmonic_ratios", tuple(
            _number(v, "harmonic_ratios", minimum=0.0) for v in _sequence(self.harmonic_ratios, "harmonic_ratios")))
        object.__setattr__(self, "broadband_psd", tuple(
            _number(v, "broadband_psd", minimum=0.0) for v in _sequence(self.broadband_psd, "broadband_psd")))


@dataclass(frozen=True)
class ExcavatorCabinParameters:
    """Parameters of the synthetic bucket-wheel excavator cabin record (module docstring).

    Attributes
    ----------
    digging_frequency_hz : float
        Digging-force frequency f_d [Hz] (the study: 2.418 Hz).
    line_width_hz : float
        RMS frequency deviation sigma_f of the digging line [Hz].
    modulation_bandwidth_hz : float
        Bandwidth B (standard deviation of the Gaussian-shaped PSD) of the slow amplitude and
        frequency modulation [Hz].
    amplitude_variation : float
        RMS sigma_a of the log-amplitude modulation [-].
    knots_hz : tuple of float
        Knot frequencies of the broadband PSD [Hz], increasing.
    axes : Mapping[str, CabinAxisParameters]
        Per-axis parameters, keys among ``"x"``, ``"y"``, ``"z"``.
    description : str
        What the set is and where it comes from.
    status : {"uncalibrated", "calibrated"}
        Whether the levels were fitted to the study's results.
    calibration : Mapping or None
        Free-form record of how the set was calibrated (targets, results, date).
    """

    digging_frequency_hz: float
    line_width_hz: float
    modulation_bandwidth_hz: float
    amplitude_variation: float
    knots_hz: tuple[float, ...]
    axes: Mapping[str, CabinAxisParameters]
    description: str = ""
    status: str = "uncalibrated"
    calibration: Mapping | None = field(default=None)

    def __post_init__(self) -> None:
        object.__setattr__(self, "digging_frequency_hz",
                           _number(self.digging_frequency_hz, "digging_frequency_hz", minimum=0.0, strict=True))
        object.__setattr__(self, "line_width_hz", _number(self.line_width_hz, "line_width_hz", minimum=0.0))
        object.__setattr__(self, "modulation_bandwidth_hz",
                           _number(self.modulation_bandwidth_hz, "modulation_bandwidth_hz", minimum=0.0, strict=True))
        object.__setattr__(self, "amplitude_variation",
                           _number(self.amplitude_variation, "amplitude_variation", minimum=0.0))
        knots = tuple(_number(v, "knots_hz", minimum=0.0, strict=True) for v in _sequence(self.knots_hz, "knots_hz"))
        if len(knots) < 2 or any(b <= a for a, b in zip(knots, knots[1:])):
            raise InputError(f"knots_hz must be at least two increasing frequencies, got {list(knots)}; fix the parameter file")
        object.__setattr__(self, "knots_hz", knots)
        if self.status not in _STATUSES:
            raise InputError(f"status must be one of {', '.join(_STATUSES)}, got {self.status!r}; fix the parameter file")
        if not isinstance(self.axes, Mapping) or not self.axes:
            raise InputError("axes must map at least one of x, y, z to its parameters; fix the parameter file")
        clean = {}
        for name in AXES:
            if name not in self.axes:
                continue
            value = self.axes[name]
            if isinstance(value, Mapping):
                value = _axis_from_dict(value, name)
            if not isinstance(value, CabinAxisParameters):
                raise InputError(f"axis {name}: expected CabinAxisParameters or a dict, got {type(value).__name__}")
            if len(value.broadband_psd) != len(knots):
                raise InputError(
                    f"axis {name}: broadband_psd has {len(value.broadband_psd)} levels but knots_hz has "
                    f"{len(knots)}; give one level per knot"
                )
            clean[name] = value
        unknown = sorted(set(self.axes) - set(AXES))
        if unknown:
            raise InputError(f"unknown axis {unknown[0]!r} in the parameters; axes are named x, y, z")
        object.__setattr__(self, "axes", MappingProxyType(clean))
        if self.calibration is not None:
            object.__setattr__(self, "calibration", MappingProxyType(dict(self.calibration)))

    def with_axis(self, axis: str, **changes) -> "ExcavatorCabinParameters":
        """A copy with some parameters of one axis changed (e.g. ``broadband_psd=...``)."""
        if axis not in self.axes:
            raise InputError(f"the parameters have no axis {axis!r}; they have {', '.join(self.axes)}")
        axes = dict(self.axes)
        axes[axis] = replace(axes[axis], **changes)
        return replace(self, axes=axes)

    def broadband_psd(self, axis: str, frequency) -> np.ndarray:
        """The broadband PSD S_i(f) of one axis [(m/s^2)^2/Hz] at `frequency` [Hz]."""
        if axis not in self.axes:
            raise InputError(f"the parameters have no axis {axis!r}; they have {', '.join(self.axes)}")
        return _loglog_interp(np.asarray(frequency, dtype=float), self.knots_hz, self.axes[axis].broadband_psd)

    def to_dict(self) -> dict:
        """The parameters as the JSON-ready dict of the data file (inverse of :meth:`from_dict`)."""
        return {
            "model": MODEL_NAME,
            "description": self.description,
            "status": self.status,
            "units": dict(_UNITS),
            "digging": {
                "frequency_hz": self.digging_frequency_hz,
                "line_width_hz": self.line_width_hz,
                "modulation_bandwidth_hz": self.modulation_bandwidth_hz,
                "amplitude_variation": self.amplitude_variation,
            },
            "knots_hz": list(self.knots_hz),
            "axes": {
                name: {
                    "digging_rms": a.digging_rms,
                    "harmonic_ratios": list(a.harmonic_ratios),
                    "broadband_psd": list(a.broadband_psd),
                }
                for name, a in self.axes.items()
            },
            "calibration": None if self.calibration is None else _plain(self.calibration),
        }

    @classmethod
    def from_dict(cls, data: Mapping) -> "ExcavatorCabinParameters":
        """Parameters from a dict in the data-file format (see ``data/excavator_cabin.json``)."""
        if not isinstance(data, Mapping):
            raise InputError(f"cabin parameters must be a JSON object, got {type(data).__name__}; fix the parameter file")
        model = data.get("model", MODEL_NAME)
        if model != MODEL_NAME:
            raise InputError(f"parameter file is for model {model!r}, not {MODEL_NAME!r}; use an excavator_cabin file")
        digging = _required(data, "digging", "")
        axes = _required(data, "axes", "")
        if not isinstance(axes, Mapping):
            raise InputError("'axes' must be an object mapping x, y, z to their parameters; fix the parameter file")
        return cls(
            digging_frequency_hz=_required(digging, "frequency_hz", "digging."),
            line_width_hz=_required(digging, "line_width_hz", "digging."),
            modulation_bandwidth_hz=_required(digging, "modulation_bandwidth_hz", "digging."),
            amplitude_variation=_required(digging, "amplitude_variation", "digging."),
            knots_hz=_required(data, "knots_hz", ""),
            axes={name: _axis_from_dict(value, name) for name, value in axes.items()},
            description=str(data.get("description", "")),
            status=str(data.get("status", "uncalibrated")),
            calibration=data.get("calibration"),
        )


_UNITS = {
    "frequency_hz": "Hz",
    "line_width_hz": "Hz",
    "modulation_bandwidth_hz": "Hz",
    "amplitude_variation": "1 (RMS of the natural log of the amplitude)",
    "knots_hz": "Hz",
    "digging_rms": "m/s^2",
    "harmonic_ratios": "1 (amplitude of 2 f_d, 3 f_d, ... relative to the fundamental)",
    "broadband_psd": "(m/s^2)^2/Hz (one-sided PSD at the knots)",
}


def load_cabin_parameters(path=None) -> ExcavatorCabinParameters:
    """Read synthetic-cabin parameters from a JSON file (default: the embedded set).

    Parameters
    ----------
    path : str or os.PathLike, optional
        A parameter file in the format of ``data/excavator_cabin.json``; None reads the
        embedded file.

    Returns
    -------
    ExcavatorCabinParameters
    """
    if path is None:
        text = resources.files(__package__).joinpath("data", _DATA_FILE).read_text(encoding="utf-8")
        where = _DATA_FILE
    else:
        p = Path(os.fspath(path))
        if not p.is_file():
            raise InputError(f"parameter file {str(p)!r} does not exist; check the path")
        text = p.read_text(encoding="utf-8")
        where = p.name
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{where!r} is not valid JSON ({exc.msg} at line {exc.lineno}); fix the file") from None
    return ExcavatorCabinParameters.from_dict(data)


def default_parameters_path() -> Path:
    """Path of the embedded parameter file (what a calibration rewrites)."""
    return Path(str(resources.files(__package__).joinpath("data", _DATA_FILE)))


def excavator_cabin(seed: int = DEFAULT_SEED, *, duration_s: float = 162.0, fs: float = 400.0,
                    parameters: ExcavatorCabinParameters | None = None) -> Record:
    """Synthetic cabin-floor acceleration of the bucket-wheel excavator SchRs 1320.

    The embedded default excitation (SPEC 4): a narrow-band digging component at f_d with
    harmonics over broadband machine vibration, per axis; the stochastic model and its
    equations are in the module docstring.

    Parameters
    ----------
    seed : int, default 1320
        Seed of the random streams (non-negative). The same seed, duration, rate and
        parameters give a bit-identical record.
    duration_s : float, default 162.0
        Record length [s] (the study's record: 162 s).
    fs : float, default 400.0
        Sampling rate [1/s] (the study's record: 400 samples/s).
    parameters : ExcavatorCabinParameters, optional
        Model parameters; default :func:`load_cabin_parameters` (the embedded file).

    Returns
    -------
    Record
        Raw accelerations [m/s^2] of the axes in `parameters`; ``metadata`` holds ``model``,
        ``seed``, ``status`` and ``parameters`` (the dict of :meth:`~ExcavatorCabinParameters.to_dict`).

    References
    ----------
    .. [1] M. Shinozuka and C.-M. Jan, "Digital simulation of random processes and its
       applications", J. Sound Vib. 25(1), 111-128, 1972.
    """
    import scipy.fft as sfft  # imported when used: the package imports fast

    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}")
    fs = _number(fs, "fs", minimum=0.0, strict=True)
    duration_s = _number(duration_s, "duration_s", minimum=0.0, strict=True)
    n = int(round(duration_s * fs))
    if n < 16:
        raise InputError(f"duration {duration_s:g} s at {fs:g} samples/s gives {n} samples; ask for at least 16")
    p = load_cabin_parameters() if parameters is None else parameters
    if not isinstance(p, ExcavatorCabinParameters):
        raise InputError(f"parameters must be ExcavatorCabinParameters, got {type(p).__name__}; use load_cabin_parameters()")

    f = sfft.rfftfreq(n, 1.0 / fs)
    ratios = tuple((axis, (1.0,) + p.axes[axis].harmonic_ratios) for axis in AXES if axis in p.axes)
    parts = _random_parts(int(seed), n, fs, p.digging_frequency_hz, p.line_width_hz, p.modulation_bandwidth_hz,
                          p.amplitude_variation, ratios)
    accelerations = {}
    for axis, (digging, digging_rms, phase_factors) in parts.items():
        a = p.axes[axis]
        if digging_rms > 0:
            digging = digging * (a.digging_rms / digging_rms)
        broadband = sfft.irfft(_phased_spectrum(p.broadband_psd(axis, f), n, fs, phase_factors), n)
        accelerations[axis] = digging + broadband

    metadata = {
        "model": MODEL_NAME,
        "seed": int(seed),
        "status": p.status,
        "duration_s": n / fs,
        "parameters": p.to_dict(),
    }
    return Record(fs, accelerations, name=f"{MODEL_NAME} (synthetic SchRs 1320, seed {int(seed)})",
                  metadata=metadata)


@functools.lru_cache(maxsize=2)
def _random_parts(seed: int, n: int, fs: float, digging_frequency_hz: float, line_width_hz: float,
                  modulation_bandwidth_hz: float, amplitude_variation: float, ratios) -> dict:
    """What the seed draws, per axis of `ratios` ((axis, (1, rho_2, ...)), ...): the digging
    component before its scale s_i, its RMS, and the broadband's phase factors e^{j beta_k}.

    They do not depend on the levels (``digging_rms``, the broadband PSD), so a calibration that
    varies only those draws them once; the arrays are read-only.
    """
    import scipy.fft as sfft

    streams = np.random.SeedSequence(seed).spawn(1 + len(AXES))
    modulation_rng = np.random.Generator(np.random.PCG64(streams[0]))
    t = np.arange(n) / fs
    f = sfft.rfftfreq(n, 1.0 / fs)

    # Slow modulation shared by the axes: frequency wander u_f (integrated to a phase) and
    # log-amplitude u_a, both unit-variance with a Gaussian-shaped PSD of width B.
    mod_psd = np.exp(-0.5 * (f / modulation_bandwidth_hz) ** 2)
    u_f_spec = _phased_spectrum(mod_psd, n, fs, _phase_factors(modulation_rng, f.size))
    u_a_spec = _phased_spectrum(mod_psd, n, fs, _phase_factors(modulation_rng, f.size))
    u_f_rms = _rms_of_spectrum(u_f_spec, n)
    u_a_rms = _rms_of_spectrum(u_a_spec, n)
    jw = 2j * np.pi * f
    jw[0] = 1.0  # the DC bin is zero
    phase_wander = np.zeros(n)
    if u_f_rms > 0:
        phase_wander = 2 * np.pi * line_width_hz * sfft.irfft(u_f_spec / jw, n) / u_f_rms
    u_a = sfft.irfft(u_a_spec, n) / u_a_rms if u_a_rms > 0 else np.zeros(n)
    envelope = np.exp(amplitude_variation * u_a - amplitude_variation ** 2)
    phase = 2 * np.pi * digging_frequency_hz * t + phase_wander

    parts = {}
    for axis, axis_ratios in ratios:
        rng = np.random.Generator(np.random.PCG64(streams[1 + AXES.index(axis)]))
        offsets = rng.uniform(0.0, 2 * np.pi, len(axis_ratios))
        digging = np.zeros(n)
        for h, (ratio, offset) in enumerate(zip(axis_ratios, offsets), start=1):
            if ratio > 0 and h * digging_frequency_hz < 0.5 * fs:
                digging += ratio * np.cos(h * phase + offset)
        digging *= envelope
        digging_rms = math.sqrt(float(np.mean(digging ** 2)))
        factors = _phase_factors(rng, f.size)
        digging.setflags(write=False)
        factors.setflags(write=False)
        parts[axis] = (digging, digging_rms, factors)
    return parts


def _phase_factors(rng: np.random.Generator, size: int) -> np.ndarray:
    """e^{j beta_k} of `size` phases beta_k drawn uniform on [0, 2 pi) (one per bin, whatever the
    PSD there, so that the random stream does not depend on the PSD's zeros)."""
    return np.exp(1j * rng.uniform(0.0, 2 * np.pi, size))


def _phased_spectrum(psd: np.ndarray, n: int, fs: float, phase_factors: np.ndarray) -> np.ndarray:
    """rfft coefficients of sum_k sqrt(2 S(f_k) df) cos(2 pi f_k t + beta_k).

    DC and (for even n) the Nyquist bin are left at zero.
    """
    df = fs / n
    amplitude = np.sqrt(2.0 * np.asarray(psd) * df)
    amplitude[0] = 0.0
    if n % 2 == 0:
        amplitude[-1] = 0.0
    # irfft(X)[m] = (1/n) (X_0 + 2 sum_k Re(X_k e^{j 2 pi k m / n})): X_k = (n/2) c_k e^{j beta_k}.
    return 0.5 * n * amplitude * phase_factors


def _rms_of_spectrum(spectrum: np.ndarray, n: int) -> float:
    """RMS of irfft(spectrum, n) by Parseval (DC and Nyquist bins zero)."""
    return math.sqrt(float(2.0 * np.sum(np.abs(spectrum) ** 2)) / n ** 2)


def _loglog_interp(f: np.ndarray, knots, levels) -> np.ndarray:
    knots = np.asarray(knots, dtype=float)
    levels = np.asarray(levels, dtype=float)
    out = np.zeros_like(f)
    inside = (f >= knots[0]) & (f <= knots[-1])
    fi = f[inside]
    k = np.clip(np.searchsorted(knots, fi, side="right") - 1, 0, knots.size - 2)
    lo, hi = levels[k], levels[k + 1]
    positive = (lo > 0) & (hi > 0)
    x = np.log(fi[positive] / knots[k][positive]) / np.log(knots[k + 1][positive] / knots[k][positive])
    value = np.zeros(fi.size)
    value[positive] = np.exp(np.log(lo[positive]) + x * (np.log(hi[positive]) - np.log(lo[positive])))
    out[inside] = value
    return out


def _number(value, name: str, minimum: float | None = None, strict: bool = False) -> float:
    if isinstance(value, bool):
        raise InputError(f"{name} must be a number, got {value!r}; fix the parameter")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}; fix the parameter") from None
    if not math.isfinite(number):
        raise InputError(f"{name} must be finite, got {value!r}; fix the parameter")
    if minimum is not None and (number < minimum or (strict and number == minimum)):
        relation = ">" if strict else ">="
        raise InputError(f"{name} must be {relation} {minimum:g}, got {value!r}; fix the parameter")
    return number


def _sequence(value, name: str):
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
        raise InputError(f"{name} must be a list of numbers, got {value!r}; fix the parameter")
    return list(value)


def _required(data: Mapping, key: str, prefix: str):
    if not isinstance(data, Mapping) or key not in data:
        raise InputError(f"cabin parameters lack '{prefix}{key}'; add it (see data/excavator_cabin.json)")
    return data[key]


def _axis_from_dict(value, name: str) -> CabinAxisParameters:
    if isinstance(value, CabinAxisParameters):
        return value
    if not isinstance(value, Mapping):
        raise InputError(f"axes.{name} must be an object with digging_rms, harmonic_ratios, broadband_psd")
    return CabinAxisParameters(
        digging_rms=_required(value, "digging_rms", f"axes.{name}."),
        harmonic_ratios=tuple(value.get("harmonic_ratios", ())),
        broadband_psd=tuple(_required(value, "broadband_psd", f"axes.{name}.")),
    )


def _plain(value):
    """Mappings and sequences as plain dicts and lists (for JSON)."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value
