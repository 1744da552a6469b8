"""From a study case to a suspension model and an optimisation problem."""

from __future__ import annotations

from dataclasses import replace

from ..errors import InputError
from ..optimization import DesignVariable, Problem, suspension_problem
from .definition import CaseDefinition, StudyDefinition

_MR_MODELS = ("mr-bouc-wen", "mr-lugre")


def suspension_template(case: CaseDefinition, *, parameter_set=None, force_scale: float | None = None):
    """The suspension model of a case, at the midpoint of its search intervals.

    Parameters
    ----------
    case : CaseDefinition
        The case.
    parameter_set : str, path or DamperParameterSet, optional
        Damper parameter set of an MR case; default the model's default set
        (``DEFAULT_BOUC_WEN_SET`` / ``DEFAULT_LUGRE_SET``).
    force_scale : float, optional
        Force-size factor of an MR case; default the set's own.

    Returns
    -------
    Passive, Skyhook, MRBoucWen or MRLuGre
    """
    from ..models import SUSPENSION_TYPES

    cls = SUSPENSION_TYPES[case.model]
    values = {v.name: v.midpoint for v in case.variables}
    if case.model in _MR_MODELS:
        if parameter_set is not None:
            values["parameter_set"] = parameter_set
        if force_scale is not None:
            values["force_scale"] = force_scale
    elif parameter_set is not None or force_scale is not None:
        raise InputError(f"{case.label}: a {case.model} suspension has no damper parameter set; "
                         "give parameter_set / force_scale only for an MR case")
    return cls(**values)


def case_variables(case: CaseDefinition, template) -> tuple[DesignVariable, ...]:
    """The case's design variables, the MR command carrying its parameter set's unit."""
    unit = getattr(template, "command_unit", None)
    return tuple(replace(v, unit=unit) if v.name == "command" and unit else v for v in case.variables)


def case_problem(study: StudyDefinition, case: CaseDefinition, record, *, parameter_set=None,
                 force_scale: float | None = None) -> Problem:
    """The Eq. 27 problem of one study case on a record.

    Parameters
    ----------
    study : StudyDefinition
        Masses, T, w, window and weighting.
    case : CaseDefinition
        The suspension and direction.
    record : Record
        Excitation; the direction's record axis drives the unit.
    parameter_set, force_scale : optional
        Damper set and force-size factor of an MR case (see :func:`suspension_template`).

    Returns
    -------
    Problem

    References
    ----------
    .. [1] The study, Eq. 27-29.
    """
    direction = study.directions[case.direction]
    template = suspension_template(case, parameter_set=parameter_set, force_scale=force_scale)
    base = record.axis(direction.record_axis)
    return suspension_problem(
        template, case_variables(case, template), direction.mass_kg, base,
        integration_time_s=study.integration_time_s, start_s=study.window_start_s,
        weight=study.weight, weighting=study.weighting, name=case.label,
    )
