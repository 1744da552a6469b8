"""The one study driver: any study file, any platform -> a finished :class:`StudyResult`.

For each optimisation the study's platform defines (two-unit: one per suspension and
direction; plate: one per suspension over x and y) the design variables are optimised from
scratch for Eq. 27 (:class:`~platform_suspension.optimization.WeightedSum`, w of the study,
normalised at the interval midpoints) by the study's seeded optimiser; the optimum is then
simulated once over the window, so the result carries everything a report prints or draws.
The table lists per case the RMS relative displacement (about the static equilibrium), the
weighted RMS acceleration, the improvement over passive ``100 (1 - a_w / a_w,passive)`` in
the same direction, and the optimum parameters; then the vibration total value
``a_V = sqrt(a_wx^2 + a_wy^2)`` (Eq. 30) and its ISO 2631-1 comfort class per suspension.
"""

from __future__ import annotations

import contextlib
from types import MappingProxyType

from ..errors import InputError
from ..models import command_range_notices_silenced
from ..optimization import WeightedSum, minimize
from .comparison import compare_platforms
from .definition import StudyDefinition, load_study
from .paper import paper_view
from ..simulation.floor import floor_reference
from .results import CaseResult, StudyResult, TotalValue, excitation_summary
from .warnings import stroke_notes, study_warnings


def default_record():
    """The embedded synthetic excavator-cabin record (default seed, 162 s, 400 samples/s)."""
    from ..excitation import excavator_cabin

    return excavator_cabin()


def load_excitation(study: StudyDefinition):
    """The record a study names in ``[excitation]`` (the embedded default or a file)."""
    if study.excitation.is_default:
        return with_highpass(default_record(), study.highpass_hz)
    from ..excitation import load

    source = study.excitation
    return with_highpass(load(source.record, fs=source.fs, units=source.units, columns=source.columns),
                         study.highpass_hz)


def with_highpass(record, highpass_hz: float):
    """`record` integrated with the 0-`highpass_hz` band removed (the same object when it already is)."""
    if float(highpass_hz) == record.highpass_hz:
        return record
    from ..excitation import Record

    return Record(record.fs, record.accelerations, name=record.name, metadata=record.metadata,
                  highpass_hz=float(highpass_hz))


def optimise(study: StudyDefinition, unit, record, *, seed: int = 0, progress=None):
    """Optimise one optimisation unit of a study (Eq. 27) from scratch; return the OptimizationResult."""
    bar = progress(unit.label, study.termination.max_generations) if progress else contextlib.nullcontext(None)
    # The study warns once of an interval beyond a damper set's range, not for every candidate.
    with bar as callback, command_range_notices_silenced():
        problem = study.platform.problem(study, unit, record)
        return minimize(problem, study.algorithm, study.termination, scalarization=WeightedSum(study.weight),
                        seed=seed, callback=callback)


def optimise_case(study: StudyDefinition, suspension: str, direction: str, record, *, seed: int = 0, progress=None):
    """Optimise one case of a study (one suspension in one direction, optimised alone: a case of the
    two-unit platform) from scratch (Eq. 27).

    Returns
    -------
    OptimizationResult
        Objectives ``f_acc`` (Eq. 28) and ``f_disp`` (Eq. 29) at the optimum in ``objectives``.
    """
    case = study.case(suspension, direction)
    unit = next((u for u in study.platform.units(study) if u.cases == (case,)), None)
    if unit is None:
        raise InputError(f"optimise_case optimises one case that its platform optimises alone; {study.name!r} "
                         f"optimises {case.label} with other cases ({study.platform_name}); run it with run_study")
    return optimise(study, unit, record, seed=seed, progress=progress)


def run_study(study, record=None, *, seed: int = 0, progress=None, compare=None) -> StudyResult:
    """Run a study: optimise every case, simulate every optimum once, assemble the tables.

    Parameters
    ----------
    study : StudyDefinition, str or path
        A definition, a study file, or a packaged study's name (``"two-unit"``, ``"plate-3dof"``).
    record : Record, optional
        Excitation; default the one the study names in ``[excitation]``.
    seed : int, default 0
        Optimiser seed (the same seed gives bit-identical results).
    progress : callable, optional
        ``progress(label, total)`` returning a context manager that yields
        ``advance(generation, best)`` (e.g. :class:`platform_suspension.report.ProgressBars`).
    compare : StudyResult or bool, optional
        A finished study to compare with; False for none; default: the study's
        ``compare_with`` file, run on the same record and seed.

    Returns
    -------
    StudyResult
        With the paper's values only for a packaged paper study on its default record.

    References
    ----------
    .. [1] The study, Eq. 27-30 and Tables 1-2.
    """
    from ..iso2631 import comfort_class, total_value

    if not isinstance(study, StudyDefinition):
        study = load_study(study)
    on_default = record is None and study.excitation.is_default
    record = load_excitation(study) if record is None else with_highpass(record, study.highpass_for(record))
    # The cut-off this run applies, whichever record: floors, warnings and a comparison use it.
    study = study.with_overrides(highpass_hz=record.highpass_hz)
    platform = study.platform
    missing = [a for a in dict.fromkeys(platform.record_axes(study)) if a not in record.axes]
    if missing:
        raise InputError(f"excitation {record.name!r} has no {', '.join(missing)} axis; the study "
                         f"{study.name!r} needs {', '.join(dict.fromkeys(platform.record_axes(study)))}")

    runs = []
    for unit in platform.units(study):
        optimum = optimise(study, unit, record, seed=seed, progress=progress)
        with command_range_notices_silenced():
            runs.append(platform.run_optimum(study, unit, record, optimum))

    outcomes = {(o.case.suspension, o.case.direction): o for run in runs for o in run.cases}
    floors = {d: floor_reference(record, study.directions[d].record_axis, study.window_start_s,
                                 study.integration_time_s, study.highpass_hz, study.weighting)
              for d in dict.fromkeys(c.direction for c in study.cases)}
    cases = []
    for c in study.cases:
        o = outcomes[(c.suspension, c.direction)]
        reference = passive_reference(study, c.direction)
        if c.suspension == reference:
            improvement = 0.0
        elif reference is None:
            improvement = None
        else:
            a_pass = outcomes[(reference, c.direction)].weighted_rms_acceleration_m_s2
            improvement = 100.0 * (1.0 - o.weighted_rms_acceleration_m_s2 / a_pass)
        cases.append(CaseResult(
            suspension=c.suspension, direction=c.direction, model=c.model, parameters=o.parameters,
            units=o.units, rms_relative_displacement_m=o.rms_relative_displacement_m,
            weighted_rms_acceleration_m_s2=o.weighted_rms_acceleration_m_s2, improvement_percent=improvement,
            optimization=o.optimization, parameter_set=o.parameter_set, force_scale=o.force_scale,
            history=o.history, extra=o.extra, objective_keys=platform.objective_keys,
            floor=floors[c.direction], peak_relative_displacement_m=o.peak_relative_displacement_m,
            stroke_m=o.stroke_m, natural_frequency_hz=natural_frequency(platform, study, c, o.parameters),
        ))

    totals = []
    for name in study.suspension_names:
        a = {}
        for c in cases:
            if c.suspension == name:
                # A platform file's objective output may be one axis of a point of several.
                point = (c.extra or {}).get("point")
                a.update(point["weighted_rms_acceleration_m_s2"] if point else {c.direction: c.weighted_rms_acceleration_m_s2})
        if not set(platform.directions) <= set(a):
            continue  # a_V needs every direction of the seat
        a_v = total_value(a.get("x", 0.0), a.get("y", 0.0), a.get("z", 0.0), factors=study.total_value_factors)
        totals.append(TotalValue(name, float(a_v), comfort_class(a_v)))

    describe = getattr(platform, "describe", None)
    result = StudyResult(
        variant=study.name, platform=study.platform_name,
        excitation=MappingProxyType(excitation_summary(record, study.window_start_s, study.integration_time_s)),
        weight=study.weight, integration_time_s=study.integration_time_s, cases=tuple(cases),
        total_values=tuple(totals), seed=int(seed), study=study, record=record,
        summaries=MappingProxyType({r.suspension: r.summary for r in runs if r.summary}),
        rotations=MappingProxyType({r.suspension: r.rotation for r in runs if r.rotation is not None}),
        platform_description=None if describe is None else describe(),
        notes=(() if platform.objective_note is None else (platform.objective_note,)) + tuple(stroke_notes(study)),
        warnings=tuple(study_warnings(study, cases, floors)),
    )
    other = None
    if isinstance(compare, StudyResult):
        other = compare
    elif compare is None and study.compare_with is not None:
        target = load_study(study.compare_with).with_overrides(
            window_start_s=study.window_start_s, integration_time_s=study.integration_time_s,
            highpass_hz=study.highpass_hz)  # the same window and high-pass, so the two compare
        other = run_study(target, None if on_default else record, seed=seed, progress=progress, compare=False)
    if other is not None:
        import dataclasses

        result = dataclasses.replace(result, comparison=compare_platforms(other, result))
    if on_default and study.packaged and study.paper and not study.overrides:
        import dataclasses

        result = dataclasses.replace(result, paper=paper_view(study, result))
    return result


def reproduce(variant: str = "two-unit", record=None, *, seed: int = 0, progress=None, compare=None) -> StudyResult:
    """Run one of the paper's studies (``"two-unit"`` or ``"plate-3dof"``) from scratch.

    Parameters are those of :func:`run_study`; `variant` names the packaged study file.
    """
    return run_study(load_study(variant), record, seed=seed, progress=progress, compare=compare)


def natural_frequency(platform, study, case, parameters) -> float | None:
    """The undamped natural frequency of a case's optimum [Hz], where the platform gives one."""
    of = getattr(platform, "natural_frequency", None)
    return None if of is None else of(study, case, parameters)


def passive_reference(study: StudyDefinition, direction: str) -> str | None:
    """The suspension improvements are measured against in `direction`: the one named
    "passive", else the first case with the passive model; None if there is none."""
    names = [c.suspension for c in study.cases if c.direction == direction]
    if "passive" in names:
        return "passive"
    for c in study.cases:
        if c.direction == direction and c.model == "passive":
            return c.suspension
    return None
