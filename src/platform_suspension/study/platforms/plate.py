"""The 3-DOF plate variant (SPEC 7): one rigid plate in x, y and yaw, x and y optimised together.

The plate carries seat and operator on ball bearings (geometry and masses:
:mod:`platform_suspension.models.plate`), with the study's suspension types. Its x and y units
are coupled through the yaw whenever the operator's centre of mass is off the plate centre,
so each suspension is optimised once over ``(k_x, c_x, k_y, c_y)`` (``c``: damping c, skyhook
coefficient c_sky or MR command) with

* ``f_acc = a_V = sqrt(a_wx^2 + a_wy^2)``, the vibration total value at the seat reference
  point (Eq. 30 with k = 1), and
* ``f_disp = sqrt(d_x^2 + d_y^2)``, the RMS of the seat's resultant relative displacement.

References
----------
.. [1] The study, Eq. 27-30; SPEC 7 (the 3-DOF variant).
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from types import MappingProxyType

import numpy as np

from ...errors import InputError
from ...models import SPRINGS_PER_UNIT
from ...models.plate import DEFAULT_PLATE_GEOMETRY_FILE, PLATE_AXES, PlateGeometry, PlateSuspension, load_plate_geometry
from ...optimization import DesignVariable, OptimizationResult, Problem, design_columns
from .base import OBJECTIVES, CaseOutcome, History, OptimisationUnit, OptimumRun, case_variables, check_templates, \
    check_window, mr_identity, unit_template

#: How the joint objective's two metrics are defined (stated in every output).
OBJECTIVE_NOTE = ("x and y optimised together: f_acc = a_V = sqrt(a_wx^2 + a_wy^2) at the seat (Eq. 30), "
                  "f_disp = RMS of the seat's resultant relative displacement sqrt(d_x^2 + d_y^2)")


class PlateEvaluation:
    """Objective arrays of the plate for a batch of designs, by compiled simulation.

    ``f_acc`` is the total value a_V at the seat and ``f_disp`` the RMS resultant travel
    (:class:`~platform_suspension.simulation.plate.PlateMetrics`).

    Parameters
    ----------
    template : PlateSuspension
    names : sequence of str
        Design variables (``k_x``, ...) in the column order of ``X``.
    record : Record
        Excitation with x and y axes.
    integration_time_s, start_s : float
        T and the start of its window [s].
    weighting : str, default "Wd"
        Weighting of the seat accelerations.
    """

    def __init__(self, template: PlateSuspension, names, record, integration_time_s: float, start_s: float = 0.0,
                 weighting: str = "Wd") -> None:
        self.template = template
        self.names = tuple(names)
        self.record = record
        self.integration_time_s = float(integration_time_s)
        self.start_s = float(start_s)
        self.weighting = weighting

    def __call__(self, X) -> dict[str, np.ndarray]:
        from ...simulation.plate import simulate_plate_batch

        m = simulate_plate_batch(self.template, design_columns(X, self.names), self.record, self.integration_time_s,
                                 start=self.start_s, weighting=self.weighting)
        return {"f_acc": m.total_value, "f_disp": m.rms_travel}


def direction_view(result: OptimizationResult, axis: str) -> OptimizationResult:
    """The part of a joint optimum that concerns one direction (its variables without the axis suffix).

    The objective, history, evaluation count and objectives stay those of the joint search
    (a_V, resultant travel).
    """
    suffix = f"_{axis}"
    keep = [i for i, name in enumerate(result.variables) if name.endswith(suffix)]
    pick = np.array(keep)
    return dataclasses.replace(
        result, x=result.x[pick], variables=tuple(result.variables[i][: -len(suffix)] for i in keep),
        units=tuple(result.units[i] for i in keep), lower=result.lower[pick], upper=result.upper[pick],
        nominal_x=None if result.nominal_x is None else result.nominal_x[pick],
    )


class PlatePlatform:
    """The 3-DOF plate: each suspension optimised jointly over x and y.

    Parameters
    ----------
    geometry : PlateGeometry, optional
        Mass properties and unit layout; default the packaged ``plate_3dof_default``.
    """

    name = "plate-3dof"
    directions = tuple(PLATE_AXES)
    #: x and y are optimised together, not one unit per direction (:class:`TwoUnitPlatform`).
    unit_per_direction = False
    objectives = OBJECTIVES
    objective_keys = MappingProxyType({"f_acc": "total_value_m_s2", "f_disp": "rms_travel_m"})
    objective_note = OBJECTIVE_NOTE
    options = ("geometry",)

    def __init__(self, geometry: PlateGeometry | None = None) -> None:
        self.geometry = load_plate_geometry() if geometry is None else geometry

    @classmethod
    def from_options(cls, options, where: str = "study", base_dir=None) -> "PlatePlatform":
        """The plate from a study's ``[platform]`` table: ``geometry`` is a file name in
        ``models/data`` (without .toml) or a path relative to the study file."""
        extra = sorted(set(options) - set(cls.options))
        if extra:
            raise InputError(f"{where}: unknown key [platform].{extra[0]}; the plate takes {', '.join(cls.options)}")
        ref = str(options.get("geometry", "plate_3dof_default"))
        if Path(ref).suffix:
            path = Path(os.fspath(base_dir or ".")) / ref
        else:
            path = DEFAULT_PLATE_GEOMETRY_FILE.with_name(f"{ref}.toml")
        if not path.is_file():
            raise InputError(f"{where}: [platform].geometry {ref!r} not found; give a packaged geometry name "
                             "(plate_3dof_default) or a path relative to the study file")
        return cls(load_plate_geometry(path))

    def validate(self, study, where: str = "study") -> None:
        """Every suspension needs a case in x and in y; the masses are the geometry's."""
        for d in study.directions.values():
            if d.mass_kg is not None:
                raise InputError(f"{where}: [directions.{d.name}].mass_kg does not apply to the plate; "
                                 "its mass and yaw inertia are in its geometry file ([platform].geometry)")
        names = {c.suspension for c in study.cases}
        for name in names:
            have = {c.direction for c in study.cases if c.suspension == name}
            missing = [a for a in PLATE_AXES if a not in have]
            if missing:
                raise InputError(f"{where}: suspension {name!r} has no direction {missing[0]}; "
                                 "the plate optimises x and y together, give [suspensions."
                                 f"{name}.{missing[0]}]")
        check_templates(study, where)

    def record_axes(self, study) -> tuple[str, ...]:
        return tuple(PLATE_AXES)

    def units(self, study) -> tuple[OptimisationUnit, ...]:
        """One optimisation per suspension, over both directions."""
        out, seen = [], []
        for c in study.cases:
            if c.suspension not in seen:
                seen.append(c.suspension)
        for name in seen:
            cases = tuple(next(c for c in study.cases if c.suspension == name and c.direction == a) for a in PLATE_AXES)
            out.append(OptimisationUnit(name, cases))
        return tuple(out)

    def template(self, study, unit: OptimisationUnit) -> PlateSuspension:
        """The plate suspension of one suspension type at the midpoint of its intervals."""
        units = {c.direction: unit_template(c) for c in unit.cases}
        return PlateSuspension(units["x"], units["y"], self.geometry)

    def variables(self, unit: OptimisationUnit, template: PlateSuspension) -> tuple[DesignVariable, ...]:
        """The joint design variables ``<name>_x, <name>_y`` with each case's interval."""
        out = []
        for case in unit.cases:
            for v in case_variables(case, getattr(template, case.direction)):
                out.append(dataclasses.replace(v, name=f"{v.name}_{case.direction}"))
        return tuple(out)

    def problem(self, study, unit: OptimisationUnit, record) -> Problem:
        """The joint problem of one suspension: (a_V, RMS resultant travel) for a batch of designs.

        References
        ----------
        .. [1] The study, Eq. 27-30.
        """
        missing = [axis for axis in PLATE_AXES if axis not in record.axes]
        if missing:
            raise InputError(f"excitation {record.name!r} has no {', '.join(missing)} axis; "
                             "the plate needs x and y accelerations")
        check_window(record.duration_s, record.fs, study.window_start_s, study.integration_time_s, "record")
        template = self.template(study, unit)
        variables = self.variables(unit, template)
        evaluation = PlateEvaluation(template, [v.name for v in variables], record, study.integration_time_s,
                                     study.window_start_s, study.weighting)
        return Problem(variables, evaluation, objectives=self.objectives, name=f"plate {unit.suspension}")

    def run_optimum(self, study, unit: OptimisationUnit, record, result: OptimizationResult) -> OptimumRun:
        """Simulate the joint optimum over the window: per-direction metrics, seat histories, yaw.

        A case's k is that of one of four equivalent springs (the 1-DOF unit's, total 4k); a
        geometry with N != 4 springs in the case's direction shares 4k among them, so the case
        also carries ``springs`` (N) and ``k_per_spring_N_per_m`` (4k / N, each physical spring).
        """
        from ...simulation.plate import simulate_plate

        optimum = self.template(study, unit).replace(**result.parameters)
        run = simulate_plate(optimum, record, study.integration_time_s, start=study.window_start_s)
        m = run.metrics(study.weighting)
        a_w = {"x": m.weighted_rms_acceleration_x, "y": m.weighted_rms_acceleration_y}
        disp = {"x": m.rms_relative_displacement_x, "y": m.rms_relative_displacement_y}
        outcomes = []
        stiffnesses = optimum.spring_stiffnesses()
        for case in unit.cases:
            axis = case.direction
            view = direction_view(result, axis)
            set_name, scale = mr_identity(getattr(optimum, axis))
            seat = run.seat_motion(axis)
            extra = {"rotation_rms_rad": float(m.rotation_rms), "optimised_with": OBJECTIVE_NOTE}
            springs = self.geometry.count("springs", axis)
            if springs != SPRINGS_PER_UNIT:
                # k is one of four equivalent springs; the geometry's springs share their total 4k.
                per_spring = stiffnesses[np.array(self.geometry.spring_axes) == axis]
                extra.update(springs=springs, k_per_spring_N_per_m=float(per_spring[0]))
            outcomes.append(CaseOutcome(
                case=case, parameters=MappingProxyType(view.parameters),
                units=MappingProxyType(dict(zip(view.variables, view.units))),
                rms_relative_displacement_m=float(disp[axis]), weighted_rms_acceleration_m_s2=float(a_w[axis]),
                optimization=view, parameter_set=set_name, force_scale=scale,
                history=History(seat.time, seat.base_displacement, seat.displacement, seat.acceleration),
                extra=MappingProxyType(extra),
                peak_relative_displacement_m=float(np.max(np.abs(seat.relative_displacement))),
            ))
        summary = {
            "parameters": optimum.design(),
            "objective": float(result.fun),
            "total_value_m_s2": float(m.total_value),
            "rms_travel_m": float(m.rms_travel),
            "rotation_rms_rad": float(m.rotation_rms),
            "natural_frequencies_hz": [float(f) for f in optimum.modes().frequencies_hz],
        }
        return OptimumRun(unit.suspension, tuple(outcomes), MappingProxyType(summary), np.array(run.rotation))

    def describe(self) -> dict:
        """The geometry as JSON-ready data."""
        g = self.geometry
        return {
            "name": g.name, "status": g.status, "source": g.source, "mass_kg": g.mass,
            "yaw_inertia_kg_m2": g.yaw_inertia, "com_m": list(g.com), "seat_point_m": list(g.seat_point),
            "length_m": g.length, "width_m": g.width,
            "springs": [{"axis": u.axis, "point_m": list(u.point)} for u in g.springs],
            "dampers": [{"axis": u.axis, "point_m": list(u.point)} for u in g.dampers],
        }
