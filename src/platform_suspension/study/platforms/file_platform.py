"""A study of a platform file: its suspensions name elements, values and intervals.

A study file with ``platform = "seat.toml"`` (a path relative to the study file) or a packaged
platform's name (``platform = "seat"``) optimises element values of that platform::

    [suspensions.passive]
    suspension_spring.k = [4000.0, 20000.0]
    suspension_damper.c = [100.0, 2000.0]

    [suspensions.semi-active]
    suspension_damper.model = "skyhook"          # a fixed value: text or a number
    suspension_spring.k = [4000.0, 20000.0]
    suspension_damper.c_sky = [200.0, 6000.0]

Each suspension is one case in the direction of the platform's objective output (its record
axis): f_acc is the output's weighted RMS acceleration (Eq. 28, its axis's weighting) and
f_disp the RMS of its travel about the static equilibrium (Eq. 29). A case's ``parameters``
are keyed ``"element.value"``.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Mapping

import numpy as np

from ...errors import InputError
from ...optimization import DesignVariable, Problem, design_columns
from .base import (
    OBJECTIVES,
    STROKE_CONSTRAINT,
    CaseOutcome,
    Direction,
    History,
    OptimisationUnit,
    OptimumRun,
    SuspensionCase,
    check_window,
    stroke_constraint,
)

#: Keys of a file platform's ``[platform]`` table in a study: the objective output; the stroke
#: [m] (end stop to end stop) its travel must stay within (half of it either side of the static
#: equilibrium; the study's design limit: the file's end-stop elements are simulated as they
#: are, their contacts reported, whatever their gap); and masses of coordinates replacing the
#: file's (``masses = { occupant = 98.0 }``, e.g. the seat tests' persons of about 55, 75 and
#: 98 kg, platforms/data/seat_occupants.toml).
FILE_PLATFORM_OPTIONS = ("output", "stroke_m", "masses")


class StructureEvaluation:
    """(f_acc, f_disp) of one output of a platform for a batch of designs.

    Calling it with ``X`` (n, n_var) simulates the designs side by side
    (:func:`~platform_suspension.simulation.structure_run.simulate_structure_batch`).
    """

    def __init__(self, structure, names, output: str, record, integration_time_s: float, start_s: float,
                 stroke_m: float | None = None) -> None:
        self.stroke_m = stroke_m
        self.structure = structure
        self.names = tuple(names)
        self.output = output
        self.record = record
        self.integration_time_s = float(integration_time_s)
        self.start_s = float(start_s)

    def __call__(self, X) -> dict[str, np.ndarray]:
        from ...simulation.structure_run import simulate_structure_batch

        batch = simulate_structure_batch(self.structure, design_columns(X, self.names), self.record,
                                         self.integration_time_s, start_s=self.start_s)
        out = {"f_acc": batch.output(self.output), "f_disp": batch.rms(self.output), "peak": batch.peak(self.output)}
        if self.stroke_m is not None:
            out[STROKE_CONSTRAINT] = stroke_constraint(out["peak"], self.stroke_m)
        return out


class FilePlatform:
    """A platform file in a study: each suspension one case on its objective output.

    Attributes
    ----------
    structure : Structure
        The platform as its file gives it.
    output : str
        The output whose acceleration and travel are the objectives.
    stroke_m : float or None
        Stroke of the output's travel, end stop to end stop [m] (``[platform] stroke_m``).
    """

    objectives = OBJECTIVES
    #: Its suspensions are optimised over the whole file, not one unit per direction.
    unit_per_direction = False
    objective_keys = MappingProxyType({"f_acc": "weighted_rms_acceleration_m_s2", "f_disp": "rms_relative_displacement_m"})
    options = FILE_PLATFORM_OPTIONS

    def __init__(self, structure, output: str | None = None, stroke_m: float | None = None) -> None:
        self.structure = structure
        self.stroke_m = stroke_m
        names = [o.name for o in structure.outputs]
        if output is None:
            output = names[0]
        if output not in names:
            raise InputError(f"[platform].output {output!r} is no output of {structure.name}; choose one of "
                             f"{', '.join(names)}")
        self.output = output
        self.name = structure.name
        axis = self._output().axis
        self.directions = (axis,)
        self.weighting = self._output().weighting
        self.objective_note = (f"f_acc is the {self._output().weighting}-weighted RMS acceleration of output "
                               f"{output!r} and f_disp the RMS of its travel, about the static equilibrium")

    def _output(self):
        return next(o for o in self.structure.outputs if o.name == self.output)

    @classmethod
    def from_file(cls, name_or_path: str, options: Mapping, where: str = "study", base_dir=None) -> "FilePlatform":
        """The platform of a study's ``[study].platform`` and its ``[platform]`` options."""
        from ...platforms.files import load_platform

        extra = [k for k in options if k not in FILE_PLATFORM_OPTIONS]
        if extra:
            raise InputError(f"{where}: unknown key [platform].{extra[0]}; a platform file's study takes "
                             f"{', '.join(FILE_PLATFORM_OPTIONS)}")
        masses = options.get("masses", {})
        if not isinstance(masses, Mapping):
            raise InputError(f"{where}: [platform].masses must be a table of coordinate = kg, e.g. "
                             "masses = { occupant = 75.0 }")
        stroke = options.get("stroke_m")
        if stroke is not None and (isinstance(stroke, bool) or not isinstance(stroke, (int, float))
                                   or not np.isfinite(stroke) or stroke <= 0):
            raise InputError(f"{where}: [platform].stroke_m must be a positive length in m (end stop to end "
                             f"stop), got {stroke!r}; e.g. stroke_m = 0.1")
        try:
            structure = load_platform(name_or_path, base_dir)
            if masses:
                structure = structure.with_masses(masses)
            return cls(structure, options.get("output"), None if stroke is None else float(stroke))
        except InputError as exc:
            raise InputError(f"{where}: {exc}") from None

    def describe(self) -> dict:
        return {**self.structure.describe(), "objective_output": self.output}

    def default_directions(self) -> dict[str, Direction]:
        """The one direction of the objective output (a study file needs no [directions] table)."""
        o = self._output()
        return {o.axis: Direction(o.axis, None, 1, self.structure.title, o.axis, self.stroke_m)}

    def parse_cases(self, table: Mapping, directions: Mapping, where: str) -> tuple[SuspensionCase, ...]:
        """The cases of ``[suspensions.NAME]`` tables of ``element.value = [lower, upper]`` or fixed values."""
        from ...simulation.structure_run import BATCH_VALUES, batch_key

        if not table:
            raise InputError(f"{where}: no [suspensions.NAME] table; add e.g. [suspensions.passive] with "
                             f"ELEMENT.VALUE = [lower, upper]")
        direction = self.directions[0]
        cases = []
        for suspension, per in table.items():
            label = f"[suspensions.{suspension}]"
            if not isinstance(per, Mapping) or not per:
                raise InputError(f"{where}: {label} needs ELEMENT.VALUE = [lower, upper] entries")
            fixed: dict[str, object] = {}
            intervals: dict[str, list] = {}
            for element, values in per.items():
                if not isinstance(values, Mapping):
                    raise InputError(f"{where}: {label}.{element} is not ELEMENT.VALUE; write e.g. "
                                     f"{element}.k = [lower, upper]")
                try:
                    self.structure.element(element)
                except InputError as exc:
                    raise InputError(f"{where}: {label}: {exc}") from None
                for var, value in values.items():
                    key = f"{element}.{var}"
                    (intervals if isinstance(value, list) else fixed)[key] = value
            midpoints = {k: 0.5 * (b[0] + b[1]) if len(b) == 2 and all(isinstance(v, (int, float)) for v in b) else b
                         for k, b in intervals.items()}
            try:
                structure = self.structure.with_values({**_model_first(fixed), **midpoints})
            except InputError as exc:
                raise InputError(f"{where}: {label}: {exc}") from None
            variables = []
            for key, bounds in intervals.items():
                element, _, var = key.partition(".")
                e = structure.element(element)
                allowed = BATCH_VALUES.get(batch_key(e), ())
                if var not in allowed:
                    raise InputError(f"{where}: {label}.{key} cannot be optimised; a {batch_key(e)} element "
                                     f"varies in {', '.join(allowed) or 'nothing'}")
                if len(bounds) != 2:
                    raise InputError(f"{where}: {label}.{key} must be [lower, upper], got {bounds!r}; fix the file")
                try:
                    variables.append(DesignVariable(key, bounds[0], bounds[1], _unit(e, var)))
                except InputError as exc:
                    raise InputError(f"{where}: {label}.{key}: {exc}") from None
            if not variables:
                raise InputError(f"{where}: {label} has no interval; give at least one ELEMENT.VALUE = [lower, upper]")
            models = [e.model for e in structure.elements if e.kind == "damper"]
            model = next((m for m in models if m != "passive"), "passive")
            cases.append(SuspensionCase(str(suspension), direction, model, tuple(variables),
                                        fixed=tuple(fixed.items())))
        return tuple(cases)

    def validate(self, study, where: str = "study") -> None:
        """Every case's midpoint design is a valid platform."""
        for case in study.cases:
            try:
                self.structure_of(case, {v.name: v.midpoint for v in case.variables})
            except InputError as exc:
                raise InputError(f"{where}: [suspensions.{case.suspension}]: {exc}") from None

    def structure_of(self, case: SuspensionCase, design: Mapping[str, float]):
        """The platform with a case's fixed values and a design."""
        changes = _model_first(dict(case.fixed))
        changes.update(design)
        return self.structure.with_values(changes)

    def record_axes(self, study) -> tuple[str, ...]:
        return tuple(self.structure.base)

    def units(self, study) -> tuple[OptimisationUnit, ...]:
        return tuple(OptimisationUnit(c.suspension, (c,)) for c in study.cases)

    def k_factor(self, study, direction: str) -> float:
        return 1.0

    def template(self, study, unit: OptimisationUnit):
        case = unit.cases[0]
        return self.structure_of(case, {v.name: v.midpoint for v in case.variables})

    def problem(self, study, unit: OptimisationUnit, record) -> Problem:
        """(f_acc, f_disp) of the objective output for a batch of designs (Eq. 28-29)."""
        case = unit.cases[0]
        self._check_window(study, record)
        evaluation = StructureEvaluation(self.template(study, unit), [v.name for v in case.variables], self.output,
                                         record, study.integration_time_s, study.window_start_s, self.stroke_m)
        return Problem(case.variables, evaluation, objectives=self.objectives, name=case.label,
                       constraints=() if self.stroke_m is None else (STROKE_CONSTRAINT,))

    def natural_frequency(self, study, case, parameters) -> float | None:
        """The lowest non-zero undamped natural frequency of a case's design on its springs [Hz]."""
        f = self.structure_of(case, dict(parameters)).natural_frequencies()
        f = f[f > 1e-9]
        return float(f[0]) if f.size else None

    def passive_transmissibility(self, study, case, frequency):
        """|T| of the objective output at `frequency` [Hz] of a finished case's optimum
        (its ``parameters``, the ``fixed`` values and end-stop ``contacts`` in its ``extra``), from
        the design's transfer function (:meth:`~platform_suspension.simulation.structure.Structure.transmissibility`)
        where its run followed one: every element linear, or end stops that never made contact;
        else None."""
        extra = case.extra or {}
        structure = self.structure.with_values({**_model_first(dict(extra.get("fixed", {}))), **case.parameters})
        linear = structure.linear_part(name for name, e in extra.get("elements", {}).items() if e.get("contacts") == 0)
        return None if linear is None else np.abs(linear.transmissibility(frequency, self.output))

    def _check_window(self, study, record) -> None:
        for axis in self.structure.base:
            motion = record.axis(axis)
            check_window(motion.duration_s, motion.fs, study.window_start_s, study.integration_time_s,
                         f"{axis} axis")

    def run_optimum(self, study, unit: OptimisationUnit, record, result) -> OptimumRun:
        """The optimum's metrics (from the optimisation), its histories and its elements (one run)."""
        from ...simulation.structure_run import simulate_structure

        case = unit.cases[0]
        structure = self.structure_of(case, dict(result.parameters))
        run = simulate_structure(structure, record, study.integration_time_s, start_s=study.window_start_s)
        metrics = run.metrics()
        o = self._output()
        i = [x.name for x in structure.outputs].index(self.output)
        axis = structure.base.index(o.axis) if o.axis in structure.base else 0
        base_displacement = record.axis(structure.base[axis]).window(study.window_start_s,
                                                                     study.integration_time_s).displacement
        # The output point's absolute displacement: its row on the relative coordinates plus the
        # base's rigid motion.
        row = structure.coordinate_row(o.acceleration)
        rigid = row @ structure.rigid_motion
        displacement = row @ run.relative_coordinates + rigid[axis] * base_displacement[:run.relative_coordinates.shape[1]]
        out = metrics.outputs[self.output]
        extra = {"fixed": dict(case.fixed),
                 "elements": {name: e.to_dict() for name, e in metrics.elements.items()}}
        # The objective output's point: its other axes' outputs with this design, for the point's
        # total value (the objective's own value as the optimisation found it).
        point = metrics.points[o.point]
        if len(point) > 1:
            axes = {metrics.outputs[name].axis: metrics.outputs[name].weighted_rms_acceleration_m_s2 for name in point}
            axes[o.axis] = float(result.objectives["f_acc"])
            extra["point"] = {"name": o.point, "outputs": list(point), "weighted_rms_acceleration_m_s2": axes}
        outcome = CaseOutcome(
            case=case, parameters=MappingProxyType(dict(result.parameters)),
            units=MappingProxyType(dict(zip(result.variables, result.units))),
            rms_relative_displacement_m=float(result.objectives["f_disp"]),
            weighted_rms_acceleration_m_s2=float(result.objectives["f_acc"]),
            optimization=result,
            history=History(run.time, base_displacement[:run.time.size], displacement, run.output_acceleration[i]),
            extra=MappingProxyType(extra),
            peak_relative_displacement_m=float(out.peak_travel_m), stroke_m=self.stroke_m,
        )
        return OptimumRun(case.suspension, (outcome,))


def _model_first(values: Mapping) -> dict:
    """`values` with the models first, so that a model's own values replace the file's model's."""
    return dict(sorted(values.items(), key=lambda kv: not kv[0].endswith(".model")))


def _unit(element, var: str) -> str:
    from ...simulation.structure import VALUE_UNITS

    if var == "command":
        return element.suspension(warn=False).command_unit or ""
    return VALUE_UNITS.get(var, "")
