"""The trade-off of one case of a two-unit study: its Pareto front in (f_disp, f_acc).

:func:`pareto_case` builds the case's problem (:meth:`TwoUnitPlatform.problem`, the compiled
batch), names its objectives as the reports do (``rms_relative_displacement_m``, Eq. 29, and
``weighted_rms_acceleration_m_s2``, Eq. 28) and runs NSGA-II on it
(:func:`~platform_suspension.optimization.pareto`), in process or on a Dask cluster.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..optimization import NSGA2, DesignVariable, ParetoFront, Problem, Termination, pareto
from ..platforms import OptimisationUnit, TwoUnitPlatform
from .scheduler import LocalScheduler, ScheduledEvaluation, UnitTask

#: Objectives of a front, in this order: (f_disp, f_acc) as the JSON names them.
FRONT_OBJECTIVES = ("rms_relative_displacement_m", "weighted_rms_acceleration_m_s2")


@dataclass(frozen=True)
class CaseFront:
    """The front of one suspension in one direction, and where it was computed.

    Attributes
    ----------
    front : ParetoFront
        Objectives ``rms_relative_displacement_m`` [m] and ``weighted_rms_acceleration_m_s2`` [m/s^2].
    suspension, direction : str
    window_start_s, window_duration_s : float
        The window of Eq. 28-29 [s].
    optimum : Mapping or None
        Eq. 27's optimum of the same case (``parameters`` and both objectives), if computed.
    paper : Mapping or None
        The paper's design point of the case (``parameters`` and both objectives), if the study has it.
    """

    front: ParetoFront
    suspension: str
    direction: str
    window_start_s: float
    window_duration_s: float
    optimum: Mapping | None = None
    paper: Mapping | None = field(default=None)

    @property
    def points(self):
        return self.front.points

    def hypervolume(self, reference=None) -> float:
        return self.front.hypervolume(reference)

    def to_dict(self, reference=None) -> dict:
        """JSON-ready: suspension, direction, intervals, window, points, hypervolume, reference point."""
        out = {"suspension": self.suspension, "direction": self.direction,
               "window_start_s": self.window_start_s, "window_duration_s": self.window_duration_s}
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


def with_intervals(study, suspension: str, direction: str, intervals: Mapping[str, tuple[float, float]] | None):
    """The study with the case's search intervals replaced by `intervals` (``{name: (lo, hi)}``)."""
    case = study.case(suspension, direction)
    if not intervals:
        return study
    names = [v.name for v in case.variables]
    unknown = [n for n in intervals if n not in names]
    if unknown:
        raise InputError(f"--interval {unknown[0]} is not a design variable of {suspension} {direction}; "
                         f"it has {', '.join(names)}")
    variables = tuple(DesignVariable(v.name, *intervals[v.name], v.unit) if v.name in intervals else v
                      for v in case.variables)
    return study.with_case(replace(case, variables=variables))


def case_problem(study, suspension: str, direction: str, record, scheduler=None) -> tuple[Problem, object]:
    """The case's problem with objectives (f_disp, f_acc) as :data:`FRONT_OBJECTIVES`.

    Returns
    -------
    Problem
    object or None
        The scheduled evaluation to close after use (None in process).
    """
    if study.platform_name != "two-unit":
        raise InputError(f"a front is computed per direction of a two-unit study; {study.name!r} is a "
                         f"{study.platform_name} study")
    platform = TwoUnitPlatform()
    case = study.case(suspension, direction)
    base_problem = platform.problem(study, OptimisationUnit(suspension, (case,)), record)
    scheduled = None
    if scheduler is None or isinstance(scheduler, LocalScheduler):
        def evaluate(X):
            F = base_problem.evaluate(X)
            return np.column_stack([F[:, 1], F[:, 0]])
    else:
        d = study.directions[direction]
        task = UnitTask(case, platform.k_factor(study, direction), d.mass_kg, study.integration_time_s,
                        study.window_start_s, study.weighting)
        scheduled = ScheduledEvaluation(scheduler, [record.axis(d.record_axis)], [task])

        def evaluate(X):
            F = scheduled.per_base(X)[0]
            return np.column_stack([F[:, 1], F[:, 0]])
    problem = Problem(base_problem.variables, evaluate, objectives=FRONT_OBJECTIVES, name=base_problem.name)
    return problem, scheduled


def paper_point(study, suspension: str, direction: str) -> dict | None:
    """The paper's design point of a case from the study's ``[paper]`` tables, or None."""
    case = study.case(suspension, direction)
    params = {v.name: study.paper_value(suspension, direction, v.name) for v in case.variables}
    objectives = {k: study.paper_value(suspension, direction, k) for k in FRONT_OBJECTIVES}
    if any(v is None for v in params.values()) or any(v is None for v in objectives.values()):
        return None
    return {"parameters": {k: float(v) for k, v in params.items()}, **{k: float(v) for k, v in objectives.items()}}


def pareto_case(study, suspension: str, direction: str, record, *, intervals=None, population_size: int = 40,
                generations: int = 40, seed: int = 0, scheduler=None, progress=None,
                with_optimum: bool = False, with_paper: bool = False) -> CaseFront:
    """The Pareto front of one case (NSGA-II), seeded and deterministic.

    Parameters
    ----------
    study : StudyDefinition
        A two-unit study (its window, masses, models, intervals).
    suspension, direction : str
        The case.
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
    problem, scheduled = case_problem(study, suspension, direction, record, scheduler)
    try:
        algorithm = NSGA2(population_size=population_size)
        termination = Termination(max_generations=generations)
        if progress is None:
            front = pareto(problem, algorithm, termination, seed=seed)
        else:
            with progress(f"front {suspension} {direction}", generations) as advance:
                front = pareto(problem, algorithm, termination, seed=seed, callback=advance)
    finally:
        if scheduled is not None:
            scheduled.close()
    optimum = None
    if with_optimum:
        from .driver import optimise_case

        res = optimise_case(study, suspension, direction, record, seed=seed)
        optimum = MappingProxyType({"parameters": dict(res.parameters),
                                    "rms_relative_displacement_m": float(res.objectives["f_disp"]),
                                    "weighted_rms_acceleration_m_s2": float(res.objectives["f_acc"])})
    paper = paper_point(study, suspension, direction) if with_paper else None
    return CaseFront(front, suspension, direction, float(study.window_start_s), float(study.integration_time_s),
                     optimum=optimum, paper=None if paper is None else MappingProxyType(paper))
