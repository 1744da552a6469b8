"""Damper sizing: how the MR suspension's benefit depends on the damper's force size.

For one unit of a two-unit study (default the paper's: x, the 220 kg lower part with one
Bouc-Wen MR damper; y, the 170 kg upper part with two LuGre dampers; a user's study file
gives its own mass, spring count, record, window and MR and passive cases), the MR
suspension is optimised (k and the on-off command, the study's search intervals and Eq. 27,
seeded differential evolution) for a sweep of force-size factors on the raw coefficients of
the MR case's parameter set (every force coefficient multiplied, the hysteresis shape kept;
SPEC 3; a calibrated set's own factor is the calibrated size), and its weighted RMS
acceleration a_w is compared with that of the optimised passive suspension: improvement
``100 (1 - a_w,MR / a_w,passive)`` [%]. Two more sweeps at the calibrated force size:

* *off-state*: only the zero-command coefficients scaled (Bouc-Wen c0a, c1a, alpha_a;
  LuGre sigma0b, sigma1b, sigma2b, F0, F_SB), the command-dependent increments kept, so the
  off-state force changes while the controllable part stays;
* *delay*: a pure delay of the command (0-30 ms), which measured MR dampers show.

The damper model is the reproduction's (Eq. 8-15, Eq. 16-26: no command dynamics) unless a
delay is swept. Everything the optimiser needs comes from the study's public interfaces;
the figure is :func:`platform_suspension.report.sizing.plot_sizing`.

References
----------
.. [1] The study, Eq. 1-30 and Table 1.
.. [2] Spencer B.F., Dyke S.J., Sain M.K., Carlson J.D. (1997). J. Eng. Mech. 123(3),
   230-238.
.. [3] Canudas de Wit C., Olsson H., Astrom K.J., Lischinsky P. (1995). IEEE Trans.
   Autom. Control 40(3), 419-425.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np

from ..errors import InputError
from ..models import command_range_notices_silenced
from .platforms import OptimisationUnit

#: Zero-command (off-state) coefficients per model.
OFF_STATE_PARAMETERS = {
    "bouc-wen": ("c0a", "c1a", "alpha_a"),
    "lugre": ("sigma0b", "sigma1b", "sigma2b", "F0", "F_SB"),
}
#: Default sweeps.
DEFAULT_OFF_STATE_FACTORS = (0.25, 0.5, 1.0, 2.0, 4.0)
DEFAULT_DELAYS_S = (0.0, 0.005, 0.01, 0.02, 0.03)
#: Default search budget per optimisation (seeded).
DEFAULT_POPULATION = 6
DEFAULT_GENERATIONS = 20
DEFAULT_TOL = 0.002


def default_force_scales(direction: str, calibrated: float) -> tuple[float, ...]:
    """Ten log-spaced force-size factors from 0.02 to 1 (1.7 decades) plus the calibrated one."""
    scales = set(float(f"{s:.4g}") for s in np.geomspace(0.02, 1.0, 10))
    scales.add(float(calibrated))
    return tuple(sorted(scales))


@dataclass(frozen=True)
class SizingPoint:
    """One optimised MR design of the sweep.

    Attributes
    ----------
    force_scale : float
        Force-size factor of the damper relative to its parent set [-].
    improvement_percent : float
        ``100 (1 - a_w,MR / a_w,passive)`` [%].
    command : float
        Optimum command [V or A].
    command_at_bound : bool
        Whether the optimum command lies on a bound of its interval.
    k : float
        Optimum spring stiffness [N/m].
    weighted_rms_acceleration_m_s2 : float
        a_w of the optimised MR suspension [m/s^2].
    rms_relative_displacement_m : float
        Its RMS relative displacement [m].
    off_state_factor : float
        Factor on the zero-command coefficients (1: the set's own).
    delay_s : float
        Command delay [s].
    """

    force_scale: float
    improvement_percent: float
    command: float
    command_at_bound: bool
    k: float
    weighted_rms_acceleration_m_s2: float
    rms_relative_displacement_m: float
    off_state_factor: float = 1.0
    delay_s: float = 0.0

    def to_dict(self) -> dict:
        return {"force_scale": self.force_scale, "improvement_percent": self.improvement_percent,
                "command": self.command, "command_at_bound": self.command_at_bound, "k": self.k,
                "weighted_rms_acceleration_m_s2": self.weighted_rms_acceleration_m_s2,
                "rms_relative_displacement_m": self.rms_relative_displacement_m,
                "off_state_factor": self.off_state_factor, "delay_s": self.delay_s}


@dataclass(frozen=True)
class SizingStudy:
    """Result of :func:`damper_sizing`.

    Attributes
    ----------
    direction : str
    model : str
        ``"mr-bouc-wen"`` or ``"mr-lugre"``.
    parameter_set : str
        Parent set whose force size is swept.
    calibrated_force_scale : float
        Force size of the calibrated set [-].
    passive : Mapping
        The optimised passive suspension (k, c, a_w, RMS displacement).
    points, off_state_points, delay_points : tuple of SizingPoint
    settings : Mapping
        Budget, seed, window, excitation.
    elapsed_s : float
    """

    direction: str
    model: str
    parameter_set: str
    calibrated_force_scale: float
    passive: Mapping
    points: tuple[SizingPoint, ...]
    off_state_points: tuple[SizingPoint, ...]
    delay_points: tuple[SizingPoint, ...]
    settings: Mapping = field(default_factory=dict)
    elapsed_s: float = 0.0

    @property
    def peak(self) -> SizingPoint:
        """The point of largest improvement of the force-size sweep."""
        return max(self.points, key=lambda p: p.improvement_percent)

    def point(self, force_scale: float) -> SizingPoint:
        """The force-size point nearest `force_scale` (log distance)."""
        return min(self.points, key=lambda p: abs(np.log(p.force_scale / force_scale)))

    def to_dict(self) -> dict:
        return {
            "direction": self.direction, "model": self.model, "parameter_set": self.parameter_set,
            "calibrated_force_scale": self.calibrated_force_scale, "passive": dict(self.passive),
            "points": [p.to_dict() for p in self.points],
            "off_state_points": [p.to_dict() for p in self.off_state_points],
            "delay_points": [p.to_dict() for p in self.delay_points],
            "peak": self.peak.to_dict(), "settings": dict(self.settings), "elapsed_s": self.elapsed_s,
            "improvement_definition": "100 (1 - a_w,MR / a_w,passive), both optimised for Eq. 27 on the same window",
        }


def _off_state_set(pset, factor: float):
    """A copy of `pset` with its zero-command coefficients multiplied by `factor`."""
    params = dict(pset.parameters)
    for key in OFF_STATE_PARAMETERS[pset.model]:
        params[key] = params[key] * factor
    return replace(pset, name=f"{pset.name} (off-state x{factor:g})", parameters=MappingProxyType(params))


def damper_sizing(direction: str = "x", *, force_scales: Sequence[float] | None = None,
                  off_state_factors: Sequence[float] | None = DEFAULT_OFF_STATE_FACTORS,
                  delays_s: Sequence[float] | None = DEFAULT_DELAYS_S, seed: int = 0,
                  population_size: int = DEFAULT_POPULATION, max_generations: int = DEFAULT_GENERATIONS,
                  tol: float = DEFAULT_TOL, record=None, study=None, progress=None) -> SizingStudy:
    """Improvement of the optimised MR suspension over passive against the damper's force size.

    Parameters
    ----------
    direction : {"x", "y"}
        Unit of the study's platform.
    force_scales : sequence of float, optional
        Force-size factors on the raw coefficients of the MR case's parameter set (the
        parent's, for a calibrated set); default :func:`default_force_scales`.
    off_state_factors : sequence of float or None
        Factors on the zero-command coefficients at the calibrated size (None: skip).
    delays_s : sequence of float or None
        Command delays at the calibrated size [s] (None: skip).
    seed : int, default 0
        Seed of every optimisation.
    population_size, max_generations, tol : optional
        Search budget of each optimisation (differential evolution, then polish).
    record : Record, optional
        Excitation; default the one the study names in ``[excitation]``.
    study : StudyDefinition, str or path, optional
        A two-unit study (a definition or a study file) whose direction is sized: its mass,
        spring count, record, window, high-pass, weighting, weight and intervals, its MR
        case in `direction` (model, parameter set, force size: the calibrated size) and its
        passive case there; default the packaged two-unit paper study.
    progress : callable, optional
        ``progress(done, total, description)``, called before each optimisation and at the
        end (the command line draws a progress bar with it).

    Returns
    -------
    SizingStudy

    Raises
    ------
    InputError
        Unknown direction, a study that is not two-unit or lacks an MR or passive case in
        `direction`, non-positive force scale or factor, negative delay.

    References
    ----------
    .. [1] The study, Eq. 8-27 and Table 1.
    """
    from ..models import SUSPENSION_TYPES
    from .platforms import MR_MODELS
    from ..optimization import DifferentialEvolution, Problem, Termination, WeightedSum, minimize
    from .platforms import TwoUnitEvaluation
    from .platforms.base import case_variables, check_window
    from .definition import StudyDefinition, load_study
    from .driver import load_excitation, optimise_case, passive_reference, with_highpass

    t0 = time.perf_counter()
    study = study if isinstance(study, StudyDefinition) else load_study(study)  # None: the packaged two-unit study
    if not study.platform.unit_per_direction:
        raise InputError(f"damper sizing sizes one unit of a two-unit study; {study.name!r} is a "
                         f"{study.platform_name} study: give a study with platform = \"two-unit\"")
    if direction not in study.directions:
        raise InputError(f"unknown direction {direction!r} for study {study.name!r}; choose "
                         + " or ".join(study.directions))
    mr_cases = [c for c in study.cases if c.direction == direction and c.model in MR_MODELS]
    if not mr_cases:
        raise InputError(f"study {study.name!r} has no MR suspension in direction {direction}; add a "
                         f"[suspensions.mr.{direction}] table with model = \"mr-bouc-wen\" or \"mr-lugre\"")
    reference = passive_reference(study, direction)
    if reference is None:
        raise InputError(f"study {study.name!r} has no passive suspension in direction {direction} to compare with; "
                         f"add a [suspensions.passive.{direction}] table with model = \"passive\"")
    record = load_excitation(study) if record is None else with_highpass(record, study.highpass_for(record))
    case = mr_cases[0]
    unit = study.directions[direction]
    k_factor = study.platform.k_factor(study, direction)
    with command_range_notices_silenced():
        own = study.platform.template(study, OptimisationUnit(case.suspension, (case,)))
    parent_set = own.parameter_set
    parent_name = parent_set.derived_from or parent_set.name
    calibrated = float(own.scale)
    base = record.axis(unit.record_axis)
    check_window(base.duration_s, base.fs, study.window_start_s, study.integration_time_s, f"{unit.record_axis} axis")
    scales = default_force_scales(direction, calibrated) if force_scales is None else tuple(force_scales)
    if not scales:
        raise InputError("give at least one force scale")
    for label, values in (("force scale", scales), ("off-state factor", off_state_factors or ())):
        for s in values:
            if not (np.isfinite(s) and s > 0):
                raise InputError(f"{label} must be > 0, got {s!r}; give positive factors")
    for d in delays_s or ():
        if not (np.isfinite(d) and d >= 0):
            raise InputError(f"command delay must be >= 0 s, got {d!r}; give delays of 0 or more")
    algorithm = DifferentialEvolution(population_size=population_size, polish=True)
    termination = Termination(max_generations=max_generations, tol=tol)
    passive_study = replace(study, algorithm=algorithm, termination=termination)
    cls = SUSPENSION_TYPES[case.model]
    jobs = ([("size", s, 1.0, 0.0) for s in scales]
            + [("off", calibrated, f, 0.0) for f in (off_state_factors or ())]
            + [("delay", calibrated, 1.0, d) for d in (delays_s or ())])
    total = len(jobs) + 1
    report = progress if callable(progress) else (lambda done, total, text: None)

    report(0, total, f"{direction}: passive")
    passive = optimise_case(passive_study, reference, direction, record, seed=seed)
    a_pass = passive.objectives["f_acc"]
    out = {"size": [], "off": [], "delay": []}
    for done, (kind, scale, off, delay) in enumerate(jobs, start=1):
        report(done, total, f"{direction}: {kind} scale {scale:.3g} off x{off:g} delay {1e3 * delay:g} ms")
        pset = parent_set if off == 1.0 else _off_state_set(parent_set, off)
        values = {v.name: v.midpoint for v in case.variables}
        values["k"] = values["k"] * k_factor
        with command_range_notices_silenced():
            template = cls(**values, parameter_set=pset, force_scale=scale, delay=delay)
        variables = case_variables(case, template)
        evaluation = TwoUnitEvaluation(template, [v.name for v in variables], unit.mass_kg, base,
                                       study.integration_time_s, start_s=study.window_start_s,
                                       weighting=study.weighting, k_factor=k_factor)
        problem = Problem(variables, evaluation, objectives=("f_acc", "f_disp"), name=f"mr {direction} scale {scale:g}")
        with command_range_notices_silenced():
            res = minimize(problem, algorithm, termination, scalarization=WeightedSum(study.weight), seed=seed)
        p = res.parameters
        out[kind].append(SizingPoint(
            force_scale=float(scale), improvement_percent=float(100.0 * (1.0 - res.objectives["f_acc"] / a_pass)),
            command=float(p["command"]), command_at_bound="command" in res.at_bound, k=float(p["k"]),
            weighted_rms_acceleration_m_s2=float(res.objectives["f_acc"]),
            rms_relative_displacement_m=float(res.objectives["f_disp"]), off_state_factor=float(off),
            delay_s=float(delay)))
    report(total, total, f"{direction}: done")

    settings = {
        "seed": int(seed), "population_size": int(population_size), "max_generations": int(max_generations),
        "tol": float(tol), "polish": True, "excitation": str(record.name),
        "integration_time_s": float(study.integration_time_s), "window_start_s": float(study.window_start_s),
        "weight": float(study.weight), "weighting": str(study.weighting), "highpass_hz": float(record.highpass_hz),
        "study": str(study.name), "study_path": str(study.path), "record_axis": str(unit.record_axis),
        "mass_kg": float(unit.mass_kg), "springs": int(unit.springs), "mr_suspension": str(case.suspension),
        "passive_suspension": str(reference), "case_parameter_set": str(parent_set.name),
        "intervals": {v.name: [v.lower, v.upper] for v in case.variables},
        "k_definition": "stiffness of one of the direction's springs [N/m]",
        "force_scale_definition": f"factor on the raw coefficients of {parent_name}",
        "off_state_parameters": list(OFF_STATE_PARAMETERS[parent_set.model]),
        "damper_model": "the reproduction's (no command dynamics); delay only in delay_points",
    }
    passive_summary = {"k": float(passive.parameters["k"]), "c": float(passive.parameters["c"]),
                       "weighted_rms_acceleration_m_s2": float(a_pass),
                       "rms_relative_displacement_m": float(passive.objectives["f_disp"])}
    return SizingStudy(direction=direction, model=case.model, parameter_set=parent_name,
                       calibrated_force_scale=float(calibrated), passive=MappingProxyType(passive_summary),
                       points=tuple(out["size"]), off_state_points=tuple(out["off"]),
                       delay_points=tuple(out["delay"]), settings=MappingProxyType(settings),
                       elapsed_s=time.perf_counter() - t0)
