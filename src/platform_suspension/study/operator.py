"""The operator's day: the seat pan's vibration with and without the platform and the seat.

:func:`operator_exposure` optimises one suspension of a platform study (the horizontal
platform, x and y) and one of a seat study (a platform file whose base moves in z) on a
three-axis record, then simulates four configurations of the operator's seat pan over one
window of that record:

``rigid``
    the cabin floor itself (x, y, z);
``platform``
    x and y through the platform's optimum, z the floor's (the platform is rigid vertically);
``seat``
    z through the seat's optimum, x and y the floor's (the seat is rigid horizontally);
``platform+seat``
    x and y through the platform, z through the seat.

Each is simulated on the record as a user's record is: its mean and linear trend removed, no
band removal (the honest exposure, also for designs a study optimised on a band-limited
record), and evaluated as ``evaluate`` evaluates a record (ISO 2631-1: a_w per axis, k = 1;
the vibration total value and its comfort class; the health values with k = 1.4, 1.4, 1 and
the Annex B caution zone) with a working day's exposure (Directive 2002/44/EC: A(8), the
hours to the action and limit values, the daily VDV).

References
----------
.. [1] ISO 2631-1:1997, 6.3, 7.2, 8.2 and Annexes B-C.
.. [2] Directive 2002/44/EC, Article 3 and Annex B.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ..errors import InputError

#: The configurations, in report order.
CONFIGURATIONS = ("rigid", "platform", "seat", "platform+seat")
#: What each configuration passes through its suspensions.
CONFIGURATION_NOTES = MappingProxyType({
    "rigid": "the cabin floor (x, y, z)",
    "platform": "x, y through the platform; z the floor's (the platform rigid vertically)",
    "seat": "z through the seat; x, y the floor's (the seat rigid horizontally)",
    "platform+seat": "x, y through the platform, z through the seat",
})


@dataclass(frozen=True)
class ConfigurationExposure:
    """One configuration at the seat pan over the window.

    Attributes
    ----------
    name : str
    evaluation : RecordEvaluation
        ISO 2631-1 evaluation of the seat pan's acceleration (a_w, MTVV, VDV per axis, a_v, comfort).
    health_total_value_m_s2 : float
        sqrt((1.4 a_wx)^2 + (1.4 a_wy)^2 + a_wz^2) [m/s^2].
    health : HealthGuidance
        The dominant axis's health value (k applied) against the Annex B caution zone for the exposure.
    exposure : WorkingDayExposure
        A(8), its axis, hours to the action and limit values, the daily VDV.
    acceleration : Mapping[str, numpy.ndarray]
        The seat pan's acceleration per axis over the window [m/s^2].
    """

    name: str
    evaluation: object
    health_total_value_m_s2: float
    health: object
    exposure: object
    acceleration: Mapping = field(repr=False)

    @property
    def a_w(self) -> dict[str, float]:
        return {axis: float(r.a_w) for axis, r in self.evaluation.axes.items()}

    def to_dict(self) -> dict:
        e = self.exposure
        return {
            "note": CONFIGURATION_NOTES[self.name],
            "a_w_m_s2": self.a_w,
            "vdv_m_s1_75": {axis: float(r.vdv) for axis, r in self.evaluation.axes.items()},
            "vibration_total_value_m_s2": float(self.evaluation.a_v),
            "comfort": self.evaluation.comfort,
            "health_total_value_m_s2": self.health_total_value_m_s2,
            "health_value_m_s2": self.health.value,
            "health_zone": self.health.zone,
            "a8_m_s2": e.a8_m_s2,
            "dominant_axis": e.dominant_axis,
            "hours_to_action_value": _finite(e.hours_to_action_value),
            "hours_to_limit_value": _finite(e.hours_to_limit_value),
            "vdv_day_m_s1_75": e.vdv_day_m_s1_75,
        }


@dataclass(frozen=True)
class OperatorResult:
    """The four configurations and the optima they use.

    Attributes
    ----------
    configurations : Mapping[str, ConfigurationExposure]
    exposure_h : float
        The daily exposure H [h].
    start_s, duration_s : float
        The window [s].
    fs : float
        Sampling rate [1/s].
    platform, seat : CaseResult
        The optimum of each study's suspension (on the study's own processing of the record).
    record_name : str
    """

    configurations: Mapping[str, ConfigurationExposure]
    exposure_h: float
    start_s: float
    duration_s: float
    fs: float
    platform: tuple
    seat: object
    record_name: str

    def to_dict(self) -> dict:
        return {
            "record": self.record_name,
            "window": {"start_s": self.start_s, "duration_s": self.duration_s},
            "exposure_hours": self.exposure_h,
            "processing": "mean and linear trend removed over the record, no band removal",
            "platform": {c.direction: {"suspension": c.suspension, "model": c.model, "parameters": dict(c.parameters)}
                         for c in self.platform},
            "seat": {"suspension": self.seat.suspension, "model": self.seat.model,
                     "parameters": dict(self.seat.parameters)},
            "configurations": {name: c.to_dict() for name, c in self.configurations.items()},
        }


def _finite(value: float) -> float | None:
    return None if value is None or not np.isfinite(value) else float(value)


def _only(study, suspension: str, what: str):
    """The study with one suspension's cases."""
    cases = tuple(c for c in study.cases if c.suspension == suspension)
    if not cases:
        raise InputError(f"{what} {study.name!r} has no suspension {suspension!r}; it has "
                         f"{', '.join(study.suspension_names)}")
    return dataclasses.replace(study, cases=cases)


def _platform_axes(study, cases, record, start_s: float, duration_s: float) -> dict[str, np.ndarray]:
    """The platform's absolute acceleration in each of its directions, on the record's mean-
    and trend-free acceleration (no band removal)."""
    from .platforms import OptimisationUnit
    from ..simulation import simulate

    out = {}
    for case in cases:
        definition = study.case(case.suspension, case.direction)
        direction = study.directions[case.direction]
        unit = OptimisationUnit(case.suspension, (definition,))
        template = study.platform.template(study, unit)
        design = dict(case.parameters)
        if "k" in design:
            design["k"] = design["k"] * study.platform.k_factor(study, case.direction)
        run = simulate(template.replace(**design), direction.mass_kg, record.axis(direction.record_axis, 0.0),
                       duration_s, start=start_s)
        out[direction.record_axis] = np.asarray(run.acceleration)
    return out


def _seat_axis(study, case, record, start_s: float, duration_s: float) -> np.ndarray:
    """The seat pan's absolute vertical acceleration (the seat study's objective output)."""
    from ..simulation.structure_run import simulate_structure

    definition = study.case(case.suspension, case.direction)
    structure = study.platform.structure_of(definition, dict(case.parameters))
    run = simulate_structure(structure, record, duration_s, start_s=start_s, highpass_hz=0.0)
    return np.asarray(run.acceleration(study.platform.output))


def configuration_exposure(name: str, accelerations: Mapping[str, np.ndarray], fs: float,
                           exposure_h: float) -> ConfigurationExposure:
    """ISO 2631-1 values and a working day's exposure of a seat pan's three-axis acceleration."""
    from ..excitation import from_arrays
    from ..iso2631 import evaluate_record, health_guidance_zone, total_value, working_day_exposure

    evaluation = evaluate_record(from_arrays(fs, **accelerations, name=name))
    a_w = {axis: float(r.a_w) for axis, r in evaluation.axes.items()}
    exposure = working_day_exposure(a_w, exposure_h, vdv={axis: float(r.vdv) for axis, r in evaluation.axes.items()},
                                    measured_s=evaluation.window_duration_s or evaluation.duration_s)
    factors = {"x": 1.4, "y": 1.4, "z": 1.0}
    dominant = max(a_w, key=lambda axis: factors[axis] * a_w[axis])
    health = health_guidance_zone(factors[dominant] * a_w[dominant], exposure_h)
    health_total = float(total_value(a_w.get("x", 0.0), a_w.get("y", 0.0), a_w.get("z", 0.0), factors="health"))
    return ConfigurationExposure(name, evaluation, health_total, health, exposure,
                                 MappingProxyType({k: np.asarray(v) for k, v in accelerations.items()}))


def operator_exposure(record, platform_study, platform_suspension: str, seat_study, seat_suspension: str, *,
                      exposure_h: float = 8.0, start_s: float | None = None, duration_s: float | None = None,
                      seed: int = 0, progress=None) -> OperatorResult:
    """The operator's seat pan in the four configurations over one window of a three-axis record.

    Parameters
    ----------
    record : Record
        Three-axis cabin floor record (x, y, z) [m/s^2].
    platform_study : StudyDefinition
        A study of the two-unit platform; its suspension `platform_suspension` is optimised on
        the record (x and y) as the study defines it (its own high-pass).
    seat_study : StudyDefinition
        A study of a seat's platform file (base z); its suspension `seat_suspension` likewise.
    exposure_h : float, default 8
        Daily exposure H [h], more than 0 and at most 24.
    start_s, duration_s : float, optional
        The window [s]; default the platform study's.
    seed : int
        Seed of both optimisations.

    Returns
    -------
    OperatorResult
    """
    from ..iso2631 import working_day_exposure
    from .platforms import FilePlatform, TwoUnitPlatform
    from .driver import run_study, with_highpass

    working_day_exposure({"x": 0.0}, exposure_h)  # a bad exposure fails before any work
    if not isinstance(platform_study.platform, TwoUnitPlatform):
        raise InputError(f"--platform-study {platform_study.name!r} is a {platform_study.platform_name} study; the "
                         "operator's day takes a two-unit platform study (x and y units)")
    if not isinstance(seat_study.platform, FilePlatform) or seat_study.platform.structure.base != ("z",):
        raise InputError(f"--seat-study {seat_study.name!r} is not a seat study; give a study of a platform file "
                         "whose base moves in z (e.g. the packaged study seat)")
    missing = [a for a in ("x", "y", "z") if a not in record.axes]
    if missing:
        raise InputError(f"record {record.name!r} has no {', '.join(missing)} axis; the operator's day needs x, y "
                         "and z")
    pstudy = _only(platform_study, platform_suspension, "platform study")
    sstudy = _only(seat_study, seat_suspension, "seat study")
    start = pstudy.window_start_s if start_s is None else float(start_s)
    duration = pstudy.integration_time_s if duration_s is None else float(duration_s)
    platform_result = run_study(pstudy, record, seed=seed, progress=progress, compare=False)
    seat_result = run_study(sstudy, record, seed=seed, progress=progress, compare=False)
    honest = with_highpass(record, 0.0)
    floor = {a: honest.axis(a, 0.0).window(start, duration).raw_acceleration for a in ("x", "y", "z")}
    platform = _platform_axes(pstudy, platform_result.cases, honest, start, duration)
    seat = {"z": _seat_axis(sstudy, seat_result.cases[0], honest, start, duration)}
    axes = {
        "rigid": floor,
        "platform": {**floor, **platform},
        "seat": {**floor, **seat},
        "platform+seat": {**floor, **platform, **seat},
    }
    n = len(floor["x"])
    for name, values in axes.items():
        bad = [a for a, v in values.items() if len(v) != n]
        if bad:
            raise InputError(f"configuration {name}: axis {bad[0]} has {len(values[bad[0]])} samples, the window {n}; "
                             "give a window inside the record")
    configurations = {name: configuration_exposure(name, axes[name], record.fs, exposure_h) for name in CONFIGURATIONS}
    return OperatorResult(MappingProxyType(configurations), float(exposure_h), start, duration, record.fs,
                          tuple(platform_result.cases), seat_result.cases[0], str(record.name))
