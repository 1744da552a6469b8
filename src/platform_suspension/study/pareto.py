"""The trade-off of one optimisation of a study: its Pareto front in (f_disp, f_acc).

:func:`pareto_case` builds the problem the study optimises with Eq. 27 (its platform's
``problem``, the compiled batch), names its objectives as the platform's reports do and runs
NSGA-II on it (:func:`~platform_suspension.optimization.pareto`). A two-unit study has a front
per suspension and direction (``rms_relative_displacement_m``, Eq. 29, and
``weighted_rms_acceleration_m_s2``, Eq. 28), in process or on a Dask cluster; a plate study one
per suspension over x and y together (``rms_travel_m``, the seat's resultant travel, and
``total_value_m_s2``, a_V of Eq. 30), in process.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..models import command_range_notices_silenced
from ..optimization import NSGA2, DesignVariable, ParetoFront, Problem, Termination, pareto
from .platforms import OptimisationUnit
from .scheduler import LocalScheduler, ScheduledEvaluation, UnitTask
from .warnings import warn_command_ranges

#: Objectives of a two-unit front, in this order: (f_disp, f_acc) as the JSON names them.
FRONT_OBJECTIVES = ("rms_relative_displacement_m", "weighted_rms_acceleration_m_s2")


def front_objectives(study) -> tuple[str, str]:
    """The names of a front's objectives (f_disp, f_acc) as the study's platform reports them."""
    keys = study.platform.objective_keys
    return (keys["f_disp"], keys["f_acc"])


def _joint(study) -> bool:
    """Whether the study's platform optimises a suspension over all directions at once (the plate)."""
    return not study.platform.unit_per_direction


@dataclass(frozen=True)
class CaseFront:
    """The front of one suspension in one direction, and where it was computed.

    Attributes
    ----------
    front : ParetoFront
        Objectives (f_disp [m], f_acc [m/s^2]) named as the platform reports them (:func:`front_objectives`).
    suspension : str
    direction : str or None
        The direction of a two-unit front; None for a plate's (x and y together).
    window_start_s, window_duration_s : float
        The window of Eq. 28-29 [s].
    optimum : Mapping or None
        Eq. 27's optimum of the same case (``parameters`` and both objectives), if computed.
    paper : Mapping or None
        The paper's design point of the case (``parameters`` and both objectives), if the study has it.
    highpass_hz : float or None
        Cut-off of the band removed from the record before integration [Hz].
    stroke_m : float or None
        The case's stroke, end stop to end stop [m]: every design of the front keeps its peak
        travel within half of it (constrained NSGA-II); None where none was given.
    """

    front: ParetoFront
    suspension: str
    direction: str | None
    window_start_s: float
    window_duration_s: float
    optimum: Mapping | None = None
    paper: Mapping | None = field(default=None)
    highpass_hz: float | None = None
    stroke_m: float | None = None

    @property
    def points(self):
        return self.front.points

    def hypervolume(self, reference=None) -> float:
        return self.front.hypervolume(reference)

    def to_dict(self, reference=None) -> dict:
        """JSON-ready: suspension, direction, window, high-pass, intervals, points, hypervolume, reference point."""
        out = {"suspension": self.suspension, "direction": self.direction,
               "window_start_s": self.window_start_s, "window_duration_s": self.window_duration_s,
               "highpass_hz": self.highpass_hz, "stroke_m": self.stroke_m}
        out.update(self.front.to_dict(reference))
        if self.optimum is not None:
            out["eq27_optimum"] = dict(self.optimum)
        if self.paper is not None:
            out["paper"] = dict(self.paper)
        return out

    def to_pandas(self):
        """One row per design: the parameters and the two objectives (the JSON keys)."""
        return self.front.to_pandas()

    def plot(self, ax, **kwargs):
        """Draw the front on the axes `ax` (see :meth:`ParetoFront.plot`)."""
        return self.front.plot(ax, **kwargs)


def with_intervals(study, suspension: str, direction: str | None, intervals: Mapping[str, tuple[float, float]] | None):
    """The study with the case's search intervals replaced by `intervals` (``{name: (lo, hi)}``).

    A plate study (`direction` None) names its joint variables with their axis, ``k_x``, ``c_y``.
    """
    cases = front_cases(study, suspension, direction)
    if not intervals:
        return study
    names = {(v.name if direction is not None else f"{v.name}_{c.direction}"): (c, v.name)
             for c in cases for v in c.variables}
    unknown = [n for n in intervals if n not in names]
    if unknown:
        label = suspension if direction is None else f"{suspension} {direction}"
        raise InputError(f"--interval {unknown[0]} is not a design variable of {label}; it has {', '.join(names)}")
    for case in cases:
        given = {var: intervals[n] for n, (c, var) in names.items() if c is case and n in intervals}
        variables = tuple(DesignVariable(v.name, *given[v.name], v.unit) if v.name in given else v
                          for v in case.variables)
        study = study.with_case(replace(case, variables=variables))
    return study


def check_scheduler(study, in_process: bool) -> None:
    """A plate front runs in this process (the cluster's tasks are the two-unit's): a one-line
    error when another scheduler is asked for."""
    if _joint(study) and not in_process:
        raise InputError(f"a {study.platform_name} front runs in this process; drop --scheduler or give local")


def front_cases(study, suspension: str, direction: str | None) -> tuple:
    """The cases of one front: the suspension in `direction` (two-unit) or in every direction
    (plate, `direction` None); a one-line InputError when the study has no such front."""
    if _joint(study):
        if direction is not None:
            raise InputError(f"a {study.platform_name} study optimises each suspension over x and y together; "
                             "its front has no direction: drop --direction")
        for unit in study.platform.units(study):
            if unit.suspension == suspension:
                return unit.cases
        raise InputError(f"the study has no suspension {suspension!r}; it has "
                         + ", ".join(u.suspension for u in study.platform.units(study)))
    if direction is None:
        raise InputError("a two-unit study has a front per direction; give --direction x or y")
    return (study.case(suspension, direction),)


def case_problem(study, suspension: str, direction: str | None, record, scheduler=None) -> tuple[Problem, object]:
    """The front's problem, objectives (f_disp, f_acc) named by :func:`front_objectives`.

    Returns
    -------
    Problem
    object or None
        The scheduled evaluation to close after use (None in process).
    """
    cases = front_cases(study, suspension, direction)
    platform = study.platform
    base_problem = platform.problem(study, OptimisationUnit(suspension, cases), record)
    scheduled = None
    in_process = scheduler is None or isinstance(scheduler, LocalScheduler)
    check_scheduler(study, in_process)
    disp, acc = front_objectives(study)
    if in_process:
        def evaluate(X):
            F, G = base_problem.evaluate_with_constraints(X)
            out = {disp: F[:, 1], acc: F[:, 0]}
            out.update({name: G[:, i] for i, name in enumerate(base_problem.constraints)})
            return out
    elif base_problem.constraints:
        raise InputError("a front with a stroke runs in this process (the cluster's tasks return no peak travel); "
                         "drop --scheduler or give local")
    else:
        case, = cases
        d = study.directions[direction]
        task = UnitTask(case, platform.k_factor(study, direction), d.mass_kg, study.integration_time_s,
                        study.window_start_s, study.weighting)
        scheduled = ScheduledEvaluation(scheduler, [record.axis(d.record_axis)], [task])

        def evaluate(X):
            F = scheduled.per_base(X)[0]
            return np.column_stack([F[:, 1], F[:, 0]])
    problem = Problem(base_problem.variables, evaluate, objectives=(disp, acc), name=base_problem.name,
                      constraints=base_problem.constraints)
    return problem, scheduled


def paper_point(study, suspension: str, direction: str | None) -> dict | None:
    """The paper's design point of a case from the study's ``[paper]`` tables, or None (a plate's
    front: the paper gives no design point of the plate)."""
    if direction is None:
        return None
    case = study.case(suspension, direction)
    params = {v.name: study.paper_value(suspension, direction, v.name) for v in case.variables}
    objectives = {k: study.paper_value(suspension, direction, k) for k in FRONT_OBJECTIVES}
    if any(v is None for v in params.values()) or any(v is None for v in objectives.values()):
        return None
    return {"parameters": {k: float(v) for k, v in params.items()}, **{k: float(v) for k, v in objectives.items()}}


def pareto_case(study, suspension: str, direction: str | None, record, *, intervals=None, population_size: int = 40,
                generations: int = 40, seed: int = 0, scheduler=None, progress=None,
                with_optimum: bool = False, with_paper: bool = False) -> CaseFront:
    """The Pareto front of one case (NSGA-II), seeded and deterministic.

    Parameters
    ----------
    study : StudyDefinition
        The study (its platform, window, masses, models, intervals).
    suspension : str
    direction : str or None
        The direction of a two-unit study's case; None for a plate study (x and y together).
    record : Record
        The excitation.
    intervals : mapping, optional
        ``{variable: (lower, upper)}`` replacing the study's search intervals.
    population_size, generations : int, default 40, 40
        NSGA-II's population and generations.
    seed : int, default 0
    scheduler : LocalScheduler or DaskScheduler, optional
        Where the batches run (default in process).
    progress : callable, optional
        ``progress(label, total)`` -> context manager yielding ``advance(generation, size)``.
    with_optimum : bool, default False
        Also run Eq. 27 on the case (:func:`optimise_case`) and keep its optimum.
    with_paper : bool, default False
        Keep the paper's design point of the case (packaged study only).

    Returns
    -------
    CaseFront
    """
    study = with_intervals(study, suspension, direction, intervals)
    warn_command_ranges(front_cases(study, suspension, direction))
    with command_range_notices_silenced():  # warned of above, once
        problem, scheduled = case_problem(study, suspension, direction, record, scheduler)
        try:
            algorithm = NSGA2(population_size=population_size)
            termination = Termination(max_generations=generations)
            if progress is None:
                front = pareto(problem, algorithm, termination, seed=seed)
            else:
                with progress(f"front {suspension}" + ("" if direction is None else f" {direction}"),
                              generations) as advance:
                    front = pareto(problem, algorithm, termination, seed=seed, callback=advance)
        finally:
            if scheduled is not None:
                scheduled.close()
    optimum = None
    if with_optimum:
        from .driver import optimise

        unit = OptimisationUnit(suspension, front_cases(study, suspension, direction))
        res = optimise(study, unit, record, seed=seed)
        disp, acc = front_objectives(study)
        optimum = MappingProxyType({"parameters": dict(res.parameters), disp: float(res.objectives["f_disp"]),
                                    acc: float(res.objectives["f_acc"])})
    paper = paper_point(study, suspension, direction) if with_paper else None
    return CaseFront(front, suspension, direction, float(study.window_start_s), float(study.integration_time_s),
                     optimum=optimum, paper=None if paper is None else MappingProxyType(paper),
                     highpass_hz=float(record.highpass_hz), stroke_m=case_stroke(study, suspension, direction))


def case_stroke(study, suspension: str, direction: str | None) -> float | None:
    """The stroke of a front's case [m] (its direction's), None where none was given."""
    cases = front_cases(study, suspension, direction)
    strokes = {study.directions[c.direction].stroke_m for c in cases}
    return strokes.pop() if len(strokes) == 1 else None
