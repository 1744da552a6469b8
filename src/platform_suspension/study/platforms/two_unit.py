"""The study's two-unit horizontal platform: two independent 1-DOF units (SPEC 2).

The lower part moves in x (back-to-front) and carries the upper part, which moves in y
(side-to-side); each unit is a base-excited oscillator on ``springs`` springs of stiffness k
driven by the cabin motion in its own direction (Eq. 1-26). Each suspension is optimised per
direction, on f_acc (Eq. 28, the weighted RMS acceleration of the unit) and f_disp (Eq. 29,
its RMS relative displacement).
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Sequence

import numpy as np

from ...errors import InputError
from ...models import SPRINGS_PER_UNIT
from ...optimization import Problem, design_columns
from .base import (
    OBJECTIVES,
    STROKE_CONSTRAINT,
    CaseOutcome,
    History,
    OptimisationUnit,
    OptimumRun,
    case_variables,
    check_templates,
    check_window,
    mr_identity,
    stroke_constraint,
    unit_template,
)


class TwoUnitEvaluation:
    """Objective arrays of one unit for a batch of designs, by compiled simulation.

    Calling it with ``X`` of shape (n, n_var) simulates every design in one parallel batch
    (:func:`platform_suspension.simulation.simulate_batch`) over the window and returns
    ``{"f_acc": ..., "f_disp": ..., "peak": ...}`` [m/s^2], [m], [m] (peak: the peak relative
    displacement), with ``"stroke"`` (:func:`~.base.stroke_constraint`) when a stroke is given.

    Parameters
    ----------
    template : Passive, Skyhook, MRBoucWen or MRLuGre
        Fixes the model, damper parameter set, force-size factor and command dynamics.
    names : sequence of str
        The design variables, in the column order of ``X``.
    mass : float
        Moving mass [kg].
    base : AxisMotion
        Base motion (one axis of a record).
    integration_time_s, start_s : float
        T of Eq. 28-29 and the start of its window [s].
    weighting : str, default "Wd"
        Weighting of the acceleration.
    k_factor : float, default 1
        ``springs / 4`` (the model's k carries four springs).
    stroke_m : float, optional
        Stroke end stop to end stop [m].
    """

    def __init__(self, template, names: Sequence[str], mass: float, base, integration_time_s: float, *,
                 start_s: float = 0.0, weighting: str = "Wd", k_factor: float = 1.0,
                 stroke_m: float | None = None) -> None:
        self.template = template
        self.names = tuple(names)
        self.mass = float(mass)
        self.base = base
        self.integration_time_s = float(integration_time_s)
        self.start_s = float(start_s)
        self.weighting = weighting
        self.k_factor = float(k_factor)
        self.stroke_m = stroke_m

    def __call__(self, X) -> dict[str, np.ndarray]:
        from ...simulation import simulate_batch

        designs = design_columns(X, self.names)
        if self.k_factor != 1.0 and "k" in designs:
            designs["k"] = designs["k"] * self.k_factor
        m = simulate_batch(self.template, designs, self.mass, self.base, self.integration_time_s,
                           start=self.start_s, weighting=self.weighting)
        out = {"f_acc": m.weighted_rms_acceleration, "f_disp": m.rms_relative_displacement,
               "peak": m.peak_relative_displacement}
        if self.stroke_m is not None:
            out[STROKE_CONSTRAINT] = stroke_constraint(m.peak_relative_displacement, self.stroke_m)
        return out


class TwoUnitPlatform:
    """The two-unit platform: each suspension optimised per direction.

    Attributes
    ----------
    name : str
        ``"two-unit"``.
    directions : tuple of str
        Directions it has: ``("x", "y")``.
    objectives : tuple of str
        ``("f_acc", "f_disp")``: per unit, Eq. 28 and Eq. 29.
    objective_keys : Mapping[str, str]
        How the objectives are named in a report.
    """

    name = "two-unit"
    directions = ("x", "y")
    objectives = OBJECTIVES
    objective_keys = MappingProxyType({"f_acc": "weighted_rms_acceleration_m_s2",
                                       "f_disp": "rms_relative_displacement_m"})
    #: How each direction's objectives are defined (stated in reports).
    objective_note = None
    options: tuple[str, ...] = ()
    #: Each direction is a unit of one coordinate, optimised alone (what damper sizing, fleets,
    #: a direction's stroke and the paper's unit findings need).
    unit_per_direction = True

    @classmethod
    def from_options(cls, options, where: str = "study") -> "TwoUnitPlatform":
        """The platform from a study's ``[platform]`` table (it takes no options)."""
        if options:
            raise InputError(f"{where}: unknown key [platform].{sorted(options)[0]}; the two-unit platform takes none")
        return cls()

    def validate(self, study, where: str = "study") -> None:
        """Check a study's directions for this platform (every direction needs a mass)."""
        for d in study.directions.values():
            if d.mass_kg is None:
                raise InputError(f"{where}: missing [directions.{d.name}].mass_kg; give the moving mass in kg")
        check_templates(study, where)

    def record_axes(self, study) -> tuple[str, ...]:
        return tuple(study.directions[c.direction].record_axis for c in study.cases)

    def units(self, study) -> tuple[OptimisationUnit, ...]:
        """One optimisation per case, in the study's order."""
        return tuple(OptimisationUnit(c.suspension, (c,)) for c in study.cases)

    def k_factor(self, study, direction: str) -> float:
        springs = study.directions[direction].springs
        return 1.0 if springs == SPRINGS_PER_UNIT else springs / SPRINGS_PER_UNIT

    def template(self, study, unit: OptimisationUnit):
        """The unit's suspension model at the midpoint of its intervals."""
        case = unit.cases[0]
        return unit_template(case, self.k_factor(study, case.direction))

    def problem(self, study, unit: OptimisationUnit, record) -> Problem:
        """The problem of one case on a record: (f_acc, f_disp) of the unit for a batch of designs.

        References
        ----------
        .. [1] The study, Eq. 1-26 (the unit), 28-29 (the objectives).
        """
        case = unit.cases[0]
        direction = study.directions[case.direction]
        template = self.template(study, unit)
        base = record.axis(direction.record_axis)
        check_window(base.duration_s, base.fs, study.window_start_s, study.integration_time_s,
                     f"{direction.record_axis} axis")
        variables = case_variables(case, template)
        evaluation = TwoUnitEvaluation(template, [v.name for v in variables], direction.mass_kg, base,
                                       study.integration_time_s, start_s=study.window_start_s,
                                       weighting=study.weighting, k_factor=self.k_factor(study, case.direction),
                                       stroke_m=direction.stroke_m)
        return Problem(variables, evaluation, objectives=self.objectives, name=case.label,
                       constraints=() if direction.stroke_m is None else (STROKE_CONSTRAINT,))

    def passive_transmissibility(self, study, case, frequency) -> np.ndarray:
        """A passive case's transmissibility |x/u| at `frequency` [Hz], analytic (Eq. 1-2)."""
        from ..spectral import passive_unit_response

        k = case.parameters["k"] * self.k_factor(study, case.direction)
        t, _ = passive_unit_response(frequency, k, case.parameters["c"], study.directions[case.direction].mass_kg)
        return np.abs(t)

    def natural_frequency(self, study, case, parameters) -> float | None:
        """Undamped natural frequency of a case's design, sqrt(springs k / m) / (2 pi) [Hz]."""
        direction = study.directions[case.direction]
        if "k" not in parameters or not direction.mass_kg:
            return None
        return float(np.sqrt(direction.springs * parameters["k"] / direction.mass_kg) / (2.0 * np.pi))

    def run_optimum(self, study, unit: OptimisationUnit, record, result) -> OptimumRun:
        """The optimum's metrics (from the optimisation) and its time histories (one simulation)."""
        from ...simulation import simulate

        case = unit.cases[0]
        direction = study.directions[case.direction]
        template = self.template(study, unit)
        design = dict(result.parameters)
        if "k" in design:
            design["k"] = design["k"] * self.k_factor(study, case.direction)
        run = simulate(template.replace(**design), direction.mass_kg, record.axis(direction.record_axis),
                       study.integration_time_s, start=study.window_start_s)
        set_name, scale = mr_identity(template)
        outcome = CaseOutcome(
            case=case, parameters=MappingProxyType(result.parameters),
            units=MappingProxyType(dict(zip(result.variables, result.units))),
            rms_relative_displacement_m=float(result.objectives["f_disp"]),
            weighted_rms_acceleration_m_s2=float(result.objectives["f_acc"]),
            optimization=result, parameter_set=set_name, force_scale=scale,
            history=History(run.time, run.base_displacement, run.displacement, run.acceleration),
            peak_relative_displacement_m=float(np.max(np.abs(run.relative_displacement))),
            stroke_m=direction.stroke_m,
        )
        return OptimumRun(case.suspension, (outcome,))
