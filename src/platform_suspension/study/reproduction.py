"""Reproduction of the study's Table 1: optimise every case from scratch and compare.

For each suspension (passive, skyhook, MR) and direction (x, y) the design variables are
optimised for Eq. 27 on the excitation record; the table then lists the RMS relative
displacement (about the static equilibrium), the weighted RMS acceleration, the improvement
over passive, ``100 (1 - a_w,case / a_w,passive)`` on the weighted RMS acceleration of the
same direction, and the optimum parameters; then the vibration total value
``a_V = sqrt(a_wx^2 + a_wy^2)`` (Eq. 30) and its ISO 2631-1 comfort class per suspension.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

from ..errors import InputError
from ..optimization import DifferentialEvolution, OptimizationResult, Termination, minimize
from .cases import case_problem
from .definition import CaseDefinition, StudyDefinition, load_study


@dataclass(frozen=True)
class CaseResult:
    """The optimum of one case of the study.

    Attributes
    ----------
    suspension : str
        ``"passive"``, ``"skyhook"`` or ``"mr"``.
    direction : str
        ``"x"`` or ``"y"``.
    model : str
        Model that realised it (``"passive"``, ``"skyhook"``, ``"mr-bouc-wen"``, ``"mr-lugre"``).
    parameters : Mapping[str, float]
        Optimum design (``k`` [N/m] and ``c`` / ``c_sky`` [N s/m] or ``command`` [V or A]).
    units : Mapping[str, str]
        Unit of each parameter.
    rms_relative_displacement_m : float
        f_disp at the optimum, about the static equilibrium (Eq. 29) [m].
    weighted_rms_acceleration_m_s2 : float
        f_acc at the optimum (Eq. 28) [m/s^2].
    improvement_percent : float
        ``100 (1 - a_w / a_w,passive)`` in the same direction [%]; 0 for passive.
    optimization : OptimizationResult
        The full optimiser result (objective, nominal values, history, evaluations, seed).
    parameter_set : str or None
        Damper parameter set of an MR case.
    force_scale : float or None
        Force-size factor of an MR case.
    """

    suspension: str
    direction: str
    model: str
    parameters: Mapping[str, float]
    units: Mapping[str, str]
    rms_relative_displacement_m: float
    weighted_rms_acceleration_m_s2: float
    improvement_percent: float
    optimization: OptimizationResult = field(repr=False)
    parameter_set: str | None = None
    force_scale: float | None = None

    def to_dict(self) -> dict:
        """The case as in the reproduction's JSON (the required keys first)."""
        opt = self.optimization
        out = {
            "suspension": self.suspension,
            "direction": self.direction,
            "parameters": {k: float(v) for k, v in self.parameters.items()},
            "rms_relative_displacement_m": float(self.rms_relative_displacement_m),
            "weighted_rms_acceleration_m_s2": float(self.weighted_rms_acceleration_m_s2),
            "improvement_percent": float(self.improvement_percent),
            "relative_displacement_reference": "static equilibrium",
            "model": self.model,
            "units": dict(self.units),
            "objective": float(opt.fun),
            "nominal": opt.to_dict()["nominal"],
            "intervals": opt.to_dict()["intervals"],
            "evaluations": int(opt.nfev),
            "generations": int(opt.nit),
            "converged": bool(opt.success),
            "at_bound": list(opt.at_bound),
            "optimiser_seed": int(opt.seed),
        }
        if self.parameter_set is not None:
            out["parameter_set"] = self.parameter_set
            out["force_scale"] = float(self.force_scale)
        return out


@dataclass(frozen=True)
class TotalValue:
    """Vibration total value of one suspension type (Eq. 30) and its comfort class.

    Attributes
    ----------
    suspension : str
        Suspension name.
    a_v_m_s2 : float
        ``sqrt(a_wx^2 + a_wy^2)`` with the comfort factors k = 1 [m/s^2].
    comfort : str
        ISO 2631-1 Annex C comfort reaction(s).
    """

    suspension: str
    a_v_m_s2: float
    comfort: str

    def to_dict(self) -> dict:
        return {"suspension": self.suspension, "a_v_m_s2": float(self.a_v_m_s2), "comfort": self.comfort}


@dataclass(frozen=True)
class StudyResult:
    """The reproduced study: every case's optimum, the total values, and what produced them.

    Attributes
    ----------
    variant : str
        Platform variant (``"two-unit"``).
    excitation : Mapping
        ``name``, ``seed`` (None for a measured record), ``fs`` [1/s], ``duration_s`` [s].
    weight : float
        w of Eq. 27.
    integration_time_s : float
        T [s].
    cases : tuple of CaseResult
        In table order.
    total_values : tuple of TotalValue
        One per suspension type.
    seed : int
        Optimiser seed.
    study : StudyDefinition
        The definition the cases came from.
    record : Record
        The excitation record (for figures).
    """

    variant: str
    excitation: Mapping
    weight: float
    integration_time_s: float
    cases: tuple[CaseResult, ...]
    total_values: tuple[TotalValue, ...]
    seed: int
    study: StudyDefinition = field(repr=False, compare=False)
    record: object = field(repr=False, compare=False)

    def case(self, suspension: str, direction: str) -> CaseResult:
        """The result of one case."""
        for c in self.cases:
            if c.suspension == suspension and c.direction == direction:
                return c
        raise InputError(f"no case {suspension!r} in direction {direction!r}; cases are "
                         + ", ".join(f"{c.suspension} {c.direction}" for c in self.cases))

    def to_dict(self) -> dict:
        """The reproduction's JSON document (its top-level keys are exactly these; cases carry extras)."""
        return {
            "variant": self.variant,
            "excitation": dict(self.excitation),
            "weight": float(self.weight),
            "integration_time_s": _plain_number(self.integration_time_s),
            "cases": [c.to_dict() for c in self.cases],
            "total_values": [t.to_dict() for t in self.total_values],
        }


def _plain_number(value: float):
    """An integral float as int (20.0 -> 20), so the JSON reads as the study states it."""
    return int(value) if float(value).is_integer() else float(value)


def excitation_summary(record) -> dict:
    """``name``, ``seed``, ``fs`` and ``duration_s`` of a record, for the JSON."""
    seed = record.metadata.get("seed") if hasattr(record, "metadata") else None
    return {
        "name": str(record.name),
        "seed": None if seed is None else int(seed),
        "fs": _plain_number(record.fs),
        "duration_s": _plain_number(record.duration_s),
    }


def default_record():
    """The embedded synthetic excavator-cabin record (default seed, 162 s, 400 samples/s)."""
    from ..excitation import excavator_cabin

    return excavator_cabin()


def optimise_case(study: StudyDefinition, case: CaseDefinition, record, *, seed: int = 0,
                  algorithm: DifferentialEvolution | None = None, termination: Termination | None = None,
                  progress: bool | None = None, parameter_set=None,
                  force_scale: float | None = None) -> OptimizationResult:
    """Optimise one case of the study from scratch (Eq. 27).

    Parameters
    ----------
    study : StudyDefinition
    case : CaseDefinition
    record : Record
        Excitation.
    seed : int, default 0
        Optimiser seed.
    algorithm, termination : optional
        Default: the study's ``[optimiser]`` settings.
    progress : bool, optional
        Progress bar on standard error (default: when it is a terminal).
    parameter_set, force_scale : optional
        Damper set and force-size factor of an MR case (default: the model's default set).

    Returns
    -------
    OptimizationResult
    """
    problem = case_problem(study, case, record, parameter_set=parameter_set, force_scale=force_scale)
    return minimize(problem, algorithm or study.algorithm, termination or study.termination,
                    seed=seed, progress=progress)


def reproduce_two_unit(record=None, *, seed: int = 0, study: StudyDefinition | None = None,
                       algorithm: DifferentialEvolution | None = None,
                       termination: Termination | None = None, progress: bool | None = None,
                       parameter_sets: Mapping[str, object] | None = None) -> StudyResult:
    """Optimise the six cases of the two-unit study and assemble Table 1 and the total values.

    Parameters
    ----------
    record : Record, optional
        Excitation with x and y axes; default the embedded synthetic cabin record.
    seed : int, default 0
        Optimiser seed (the same seed gives bit-identical results).
    study : StudyDefinition, optional
        Default: the packaged two-unit study (:func:`load_study`).
    algorithm, termination : optional
        Optimiser settings; default the study's.
    progress : bool, optional
        Progress bars on standard error (default: when it is a terminal).
    parameter_sets : mapping, optional
        ``{direction: parameter set}`` for the MR cases; default the models' default sets.

    Returns
    -------
    StudyResult

    References
    ----------
    .. [1] The study, Eq. 27-30 and Table 1.
    """
    from ..iso2631 import comfort_class, total_value

    study = load_study() if study is None else study
    record = default_record() if record is None else record
    missing = [d.record_axis for d in study.directions.values() if d.record_axis not in record.axes]
    if missing:
        raise InputError(f"excitation {record.name!r} has no {', '.join(missing)} axis; "
                         f"the two-unit platform needs x and y accelerations")
    parameter_sets = dict(parameter_sets or {})

    runs: dict[tuple[str, str], tuple[OptimizationResult, object]] = {}
    for case in study.cases:
        pset = parameter_sets.get(case.direction) if case.suspension == "mr" else None
        result = optimise_case(study, case, record, seed=seed, algorithm=algorithm, termination=termination,
                               progress=progress, parameter_set=pset)
        runs[(case.suspension, case.direction)] = (result, pset)

    cases = []
    for case in study.cases:
        result, pset = runs[(case.suspension, case.direction)]
        passive = runs.get(("passive", case.direction))
        if passive is None:
            raise InputError(f"{study.path}: the study has no passive case in {case.direction}; "
                             "the improvement is relative to passive")
        a_pass = passive[0].weighted_rms_acceleration
        improvement = 100.0 * (1.0 - result.weighted_rms_acceleration / a_pass)
        set_name = scale = None
        if case.model.startswith("mr-"):
            from .cases import suspension_template

            template = suspension_template(case, parameter_set=pset)
            set_name, scale = template.parameter_set.name, float(template.scale)
        cases.append(CaseResult(
            suspension=case.suspension, direction=case.direction, model=case.model,
            parameters=MappingProxyType(result.parameters),
            units=MappingProxyType(dict(zip(result.variables, result.units))),
            rms_relative_displacement_m=result.rms_relative_displacement,
            weighted_rms_acceleration_m_s2=result.weighted_rms_acceleration,
            improvement_percent=0.0 if case.suspension == "passive" else improvement,
            optimization=result, parameter_set=set_name, force_scale=scale,
        ))

    totals = []
    for name in study.suspension_names:
        a = {c.direction: c.weighted_rms_acceleration_m_s2 for c in cases if c.suspension == name}
        a_v = total_value(a.get("x", 0.0), a.get("y", 0.0), 0.0, factors=study.total_value_factors)
        totals.append(TotalValue(name, float(a_v), comfort_class(a_v)))

    return StudyResult(
        variant=study.variant, excitation=MappingProxyType(excitation_summary(record)), weight=study.weight,
        integration_time_s=study.integration_time_s, cases=tuple(cases), total_values=tuple(totals),
        seed=int(seed), study=study, record=record,
    )
