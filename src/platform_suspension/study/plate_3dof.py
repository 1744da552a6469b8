"""The 3-DOF plate variant of the study (SPEC 7): joint optimisation, Table 1 and the comparison.

The variant is a rigid plate carrying seat and operator, moving in x, y and yaw on ball
bearings (:mod:`~platform_suspension.models.plate`), with the study's three suspension
types. Its x and y units are coupled through the yaw whenever the operator's centre of mass
is off the plate centre, so each suspension type is optimised once over the design vector
``(k_x, c_x, k_y, c_y)`` (``c``: damping c, skyhook coefficient c_sky or MR command) with
Eq. 27 on

* ``f_acc = a_V = sqrt(a_wx^2 + a_wy^2)``, the vibration total value at the seat reference
  point (Eq. 30 with k = 1), and
* ``f_disp = sqrt(d_x^2 + d_y^2)``, the RMS of the seat's resultant relative displacement,

normalised at the midpoint of the four intervals. Everything else (w, T, window, weighting,
suspension models, intervals, optimiser) comes from the two-unit study definition the plate
study is based on, so the two designs are compared on equal terms. The result prints as the
two-unit Table 1 (per suspension and direction: RMS relative displacement, weighted RMS
acceleration, improvement over passive, optimum parameters; then a_V and comfort), with the
plate's rotation and a side-by-side comparison of the two designs.

References
----------
.. [1] The study, Eq. 27-30, Table 1; SPEC 7 (the 3-DOF variant).
"""

from __future__ import annotations

import dataclasses
import io
import csv
import os
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..optimization import DesignVariable, DifferentialEvolution, OptimizationResult, Problem, Termination, minimize
from ..models.plate import (
    DEFAULT_PLATE_GEOMETRY_FILE,
    UNIT_AXES,
    PlateGeometry,
    PlateSuspension,
    load_plate_geometry,
)
from .cases import case_variables, suspension_template
from .definition import DATA_DIR, Direction, StudyDefinition, load_study
from .reproduction import CaseResult, StudyResult, TotalValue, default_record, excitation_summary

#: The packaged definition of the plate variant.
PLATE_STUDY_FILE = DATA_DIR / "plate_3dof.toml"

#: Name of the variant.
VARIANT = "plate-3dof"

#: How the joint objective's two metrics are defined (stated in every output).
OBJECTIVE_NOTE = ("x and y optimised together: f_acc = a_V = sqrt(a_wx^2 + a_wy^2) at the seat (Eq. 30), "
                  "f_disp = RMS of the seat's resultant relative displacement sqrt(d_x^2 + d_y^2)")


@dataclass(frozen=True)
class PlateStudy:
    """The plate variant's definition: the base study's settings and the plate geometry.

    Attributes
    ----------
    definition : StudyDefinition
        Evaluation settings, suspensions, intervals and optimiser (those of the base study),
        with the plate's variant name, title and directions (the plate's mass in x and y).
    base : StudyDefinition
        The two-unit study the plate is compared with.
    geometry : PlateGeometry
        Mass properties and unit layout.
    path : str
        File the definition was read from.
    """

    definition: StudyDefinition
    base: StudyDefinition
    geometry: PlateGeometry
    path: str = ""

    @property
    def suspension_names(self) -> tuple[str, ...]:
        return self.definition.suspension_names


def load_plate_study(path=None) -> PlateStudy:
    """Read the plate variant's definition (default: the packaged ``study/data/plate_3dof.toml``).

    Parameters
    ----------
    path : str or os.PathLike, optional
        A TOML file in that format: ``variant``, ``title``, ``citation``, ``based_on`` (a
        packaged study name or a path) and ``geometry`` (a file name in
        ``suspensions/data`` or a path).

    Returns
    -------
    PlateStudy
    """
    p = PLATE_STUDY_FILE if path is None else Path(os.fspath(path))
    if not p.is_file():
        raise InputError(f"plate study definition {str(p)!r} does not exist; check the path")
    try:
        doc = tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"plate study definition {p.name} is not valid TOML ({exc}); fix the file") from None
    for key in ("based_on", "geometry"):
        if key not in doc:
            raise InputError(f"plate study definition {p.name}: missing {key!r}; add it (see {PLATE_STUDY_FILE.name})")
    based_on = str(doc["based_on"])
    base = load_study(p.parent / based_on) if Path(based_on).suffix else load_study(variant=based_on)
    geometry_ref = str(doc["geometry"])
    geometry_path = (p.parent / geometry_ref if Path(geometry_ref).suffix
                     else DEFAULT_PLATE_GEOMETRY_FILE.with_name(f"{geometry_ref}.toml"))
    geometry = load_plate_geometry(geometry_path)
    return plate_study(base, geometry, variant=str(doc.get("variant", VARIANT)), title=str(doc.get("title", "")),
                       citation=str(doc.get("citation", "")), path=str(p))


def plate_study(base: StudyDefinition, geometry: PlateGeometry, *, variant: str = VARIANT, title: str = "",
                citation: str = "", path: str = "") -> PlateStudy:
    """The plate variant of a study definition: its settings, with the plate moving in x and y.

    Parameters
    ----------
    base : StudyDefinition
        The study whose settings, suspensions and intervals the plate takes.
    geometry : PlateGeometry
        The plate.
    variant, title, citation, path : str
        Provenance of the plate definition.
    """
    directions = {axis: Direction(axis, "plate", geometry.mass, axis) for axis in UNIT_AXES}
    missing = [axis for axis in UNIT_AXES if axis not in base.directions]
    if missing:
        raise InputError(f"study {base.variant!r} has no direction {missing[0]}; the plate needs cases in x and y")
    definition = dataclasses.replace(
        base, variant=variant, title=title or f"3-DOF plate ({geometry.name})", citation=citation or base.citation,
        directions=MappingProxyType(directions),
        paper=MappingProxyType({"citation": citation or base.citation}), path=path,
    )
    return PlateStudy(definition, base, geometry, path)


def _as_plate_study(study) -> PlateStudy:
    if study is None:
        return load_plate_study()
    if isinstance(study, PlateStudy):
        return study
    if isinstance(study, StudyDefinition):
        return plate_study(study, load_plate_geometry())
    raise InputError(f"study must be a PlateStudy or a StudyDefinition, got {type(study).__name__}; "
                     "load one with load_plate_study()")


def plate_template(study: PlateStudy, suspension: str, *, parameter_sets: Mapping | None = None) -> PlateSuspension:
    """The plate suspension of one suspension type at the midpoint of its intervals.

    Parameters
    ----------
    study : PlateStudy
    suspension : str
        ``"passive"``, ``"skyhook"`` or ``"mr"``.
    parameter_sets : mapping, optional
        ``{direction: damper parameter set}`` of the MR dampers; default the models' sets.
    """
    sets = dict(parameter_sets or {})
    units = {}
    for axis in UNIT_AXES:
        case = study.definition.case(suspension, axis)
        units[axis] = suspension_template(case, parameter_set=sets.get(axis) if case.model.startswith("mr-") else None)
    return PlateSuspension(units["x"], units["y"], study.geometry)


def plate_variables(study: PlateStudy, suspension: str, template: PlateSuspension) -> tuple[DesignVariable, ...]:
    """The joint design variables ``<name>_x, <name>_y`` with the base study's intervals."""
    out = []
    for axis in UNIT_AXES:
        case = study.definition.case(suspension, axis)
        for v in case_variables(case, getattr(template, axis)):
            out.append(dataclasses.replace(v, name=f"{v.name}_{axis}"))
    return tuple(out)


@dataclass(frozen=True)
class PlateMetricsFunction:
    """The two metrics of the plate's joint Eq. 27 for a batch of designs, by simulation.

    ``f_acc`` is the total value a_V at the seat and ``f_disp`` the RMS resultant travel
    (:class:`~platform_suspension.simulation.plate.PlateMetrics`).

    Attributes
    ----------
    template : PlateSuspension
    record : Record
        Excitation with x and y axes.
    integration_time_s, start_s : float
        T and the start of its window [s].
    weighting : str
        Weighting of the seat accelerations.
    """

    template: PlateSuspension
    record: object
    integration_time_s: float
    start_s: float = 0.0
    weighting: str = "Wd"

    def __call__(self, designs):
        from ..simulation.plate import simulate_plate_batch

        m = simulate_plate_batch(self.template, designs, self.record, self.integration_time_s, start=self.start_s,
                                 weighting=self.weighting)
        return m.total_value, m.rms_travel


def plate_problem(study: PlateStudy, suspension: str, record, *, parameter_sets: Mapping | None = None) -> Problem:
    """The joint Eq. 27 problem of one suspension type of the plate on a record.

    Parameters
    ----------
    study : PlateStudy
    suspension : str
        ``"passive"``, ``"skyhook"`` or ``"mr"``.
    record : Record
        Excitation with x and y axes.
    parameter_sets : mapping, optional
        ``{direction: damper parameter set}`` for the MR dampers.

    Returns
    -------
    Problem
        Variables ``k_x, <level>_x, k_y, <level>_y``; metrics (a_V, RMS resultant travel).

    References
    ----------
    .. [1] The study, Eq. 27-30.
    """
    d = study.definition
    template = plate_template(study, suspension, parameter_sets=parameter_sets)
    metrics = PlateMetricsFunction(template, record, d.integration_time_s, d.window_start_s, d.weighting)
    return Problem(plate_variables(study, suspension, template), metrics, weight=d.weight, name=f"plate {suspension}")


@dataclass(frozen=True)
class PlateCaseResult(CaseResult):
    """One direction of a plate suspension's joint optimum (a :class:`CaseResult` with the yaw).

    Attributes
    ----------
    rotation_rms_rad : float
        RMS yaw of the plate about its static equilibrium at the optimum [rad] (one value per
        suspension, repeated in its x and y cases).
    """

    rotation_rms_rad: float = 0.0

    def to_dict(self) -> dict:
        out = super().to_dict()
        # The objective and its normalisers are the joint search's: a_V and resultant travel.
        nominal = self.optimization.to_dict()["nominal"]
        out["nominal"] = {"parameters": nominal["parameters"],
                          "total_value_m_s2": nominal["weighted_rms_acceleration_m_s2"],
                          "rms_travel_m": nominal["rms_relative_displacement_m"]}
        out["rotation_rms_rad"] = float(self.rotation_rms_rad)
        out["optimised_with"] = OBJECTIVE_NOTE
        return out


def direction_view(result: OptimizationResult, axis: str) -> OptimizationResult:
    """The part of a joint optimum that concerns one direction (its variables renamed without the axis).

    The objective, history and evaluation count stay those of the joint search; the metrics
    are the joint ones (a_V, resultant travel).
    """
    suffix = f"_{axis}"
    keep = [i for i, name in enumerate(result.variables) if name.endswith(suffix)]
    pick = np.array(keep)
    return dataclasses.replace(
        result, x=result.x[pick], variables=tuple(result.variables[i][: -len(suffix)] for i in keep),
        units=tuple(result.units[i] for i in keep), lower=result.lower[pick], upper=result.upper[pick],
        nominal_x=result.nominal_x[pick],
    )


@dataclass(frozen=True)
class ComparisonRow:
    """One suspension type on the two designs.

    Attributes
    ----------
    suspension : str
    a_v_two_unit_m_s2, a_v_plate_m_s2 : float
        Vibration total value at the seat (Eq. 30) [m/s^2].
    travel_two_unit_m, travel_plate_m : float
        RMS of the seat's resultant relative displacement ``sqrt(d_x^2 + d_y^2)`` [m].
    a_w_two_unit, a_w_plate, d_two_unit, d_plate : Mapping[str, float]
        Weighted RMS acceleration [m/s^2] and RMS relative displacement [m] per direction.
    rotation_rms_rad : float
        RMS yaw of the plate [rad] (the two-unit platform does not rotate).
    comfort_two_unit, comfort_plate : str
        ISO 2631-1 Annex C comfort classes.
    """

    suspension: str
    a_v_two_unit_m_s2: float
    a_v_plate_m_s2: float
    travel_two_unit_m: float
    travel_plate_m: float
    a_w_two_unit: Mapping[str, float]
    a_w_plate: Mapping[str, float]
    d_two_unit: Mapping[str, float]
    d_plate: Mapping[str, float]
    rotation_rms_rad: float
    comfort_two_unit: str
    comfort_plate: str

    @property
    def a_v_change_percent(self) -> float:
        """``100 (a_V,plate / a_V,two-unit - 1)`` [%]: negative where the plate isolates better."""
        return 100.0 * (self.a_v_plate_m_s2 / self.a_v_two_unit_m_s2 - 1.0)

    @property
    def travel_change_percent(self) -> float:
        """``100 (travel_plate / travel_two-unit - 1)`` [%]."""
        return 100.0 * (self.travel_plate_m / self.travel_two_unit_m - 1.0)

    @property
    def better(self) -> str:
        """The design with the lower a_V (``"two-unit"``, ``"plate-3dof"``, or ``"equal"`` within 0.5 %)."""
        if abs(self.a_v_change_percent) < 0.5:
            return "equal"
        return VARIANT if self.a_v_change_percent < 0 else "two-unit"

    def to_dict(self) -> dict:
        return {
            "suspension": self.suspension,
            "a_v_m_s2": {"two-unit": float(self.a_v_two_unit_m_s2), VARIANT: float(self.a_v_plate_m_s2)},
            "a_v_change_percent": float(self.a_v_change_percent),
            "comfort": {"two-unit": self.comfort_two_unit, VARIANT: self.comfort_plate},
            "rms_travel_m": {"two-unit": float(self.travel_two_unit_m), VARIANT: float(self.travel_plate_m)},
            "rms_travel_change_percent": float(self.travel_change_percent),
            "weighted_rms_acceleration_m_s2": {"two-unit": dict(self.a_w_two_unit), VARIANT: dict(self.a_w_plate)},
            "rms_relative_displacement_m": {"two-unit": dict(self.d_two_unit), VARIANT: dict(self.d_plate)},
            "rotation_rms_rad": float(self.rotation_rms_rad),
            "better": self.better,
        }


#: What the comparison holds equal and what differs.
COMPARISON_NOTE = (
    "Same excitation, window, weight, intervals, damper sets and optimiser seed. The two-unit platform "
    "optimises x and y separately (each unit its own Eq. 27, 220 kg in x, 170 kg in y); the plate optimises "
    "them together (a_V and resultant travel, 170 kg in both and the yaw inertia). Change = 100 (plate / "
    "two-unit - 1): negative is better for the plate."
)


@dataclass(frozen=True)
class PlatformComparison:
    """The two platform designs side by side, per suspension type.

    Attributes
    ----------
    rows : tuple of ComparisonRow
    note : str
        What is held equal and what differs.
    """

    rows: tuple[ComparisonRow, ...]
    note: str = COMPARISON_NOTE

    def row(self, suspension: str) -> ComparisonRow:
        for r in self.rows:
            if r.suspension == suspension:
                return r
        raise InputError(f"no suspension {suspension!r} in the comparison; it has "
                         + ", ".join(r.suspension for r in self.rows))

    def to_dict(self) -> dict:
        return {"rows": [r.to_dict() for r in self.rows], "note": self.note}

    def to_csv(self) -> str:
        """One line per suspension type: a_V, travel and rotation of both designs."""
        buffer = io.StringIO()
        columns = ("suspension", "a_v_two_unit_m_s2", "a_v_plate_m_s2", "a_v_change_percent",
                   "rms_travel_two_unit_m", "rms_travel_plate_m", "rms_travel_change_percent",
                   "rotation_rms_rad", "better")
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(columns)
        for r in self.rows:
            writer.writerow([r.suspension, repr(r.a_v_two_unit_m_s2), repr(r.a_v_plate_m_s2),
                             repr(r.a_v_change_percent), repr(r.travel_two_unit_m), repr(r.travel_plate_m),
                             repr(r.travel_change_percent), repr(r.rotation_rms_rad), r.better])
        return buffer.getvalue()

    def table(self):
        """The comparison as a rich Table."""
        from rich.markup import escape
        from rich.table import Table

        t = Table(title="Two-unit platform vs 3-DOF plate (optimised, same excitation and intervals)",
                  caption=self.note, caption_justify="left")
        t.add_column("suspension")
        for header in ("a_V two-unit [m/s^2]", "a_V plate [m/s^2]", "change [%]", "travel two-unit [mm]",
                       "travel plate [mm]", "change [%]", "plate yaw [mrad]", "better"):
            t.add_column(escape(header), justify="right")
        for r in self.rows:
            t.add_row(r.suspension, f"{r.a_v_two_unit_m_s2:.4f}", f"{r.a_v_plate_m_s2:.4f}",
                      f"{r.a_v_change_percent:+.1f}", f"{1e3 * r.travel_two_unit_m:.3f}",
                      f"{1e3 * r.travel_plate_m:.3f}", f"{r.travel_change_percent:+.1f}",
                      f"{1e3 * r.rotation_rms_rad:.3f}", r.better)
        return t


def compare_platforms(two_unit: StudyResult, plate: StudyResult) -> PlatformComparison:
    """Compare two reproduced designs per suspension type: a_V, travel, rotation, which is better.

    Parameters
    ----------
    two_unit : StudyResult
        The two-unit reproduction.
    plate : StudyResult
        The plate reproduction (its cases carry ``rotation_rms_rad``).

    Returns
    -------
    PlatformComparison
    """
    totals_a = {t.suspension: t for t in two_unit.total_values}
    totals_b = {t.suspension: t for t in plate.total_values}
    rows = []
    for name, tb in totals_b.items():
        ta = totals_a.get(name)
        if ta is None:
            continue
        a_w_a = {c.direction: c.weighted_rms_acceleration_m_s2 for c in two_unit.cases if c.suspension == name}
        a_w_b = {c.direction: c.weighted_rms_acceleration_m_s2 for c in plate.cases if c.suspension == name}
        d_a = {c.direction: c.rms_relative_displacement_m for c in two_unit.cases if c.suspension == name}
        d_b = {c.direction: c.rms_relative_displacement_m for c in plate.cases if c.suspension == name}
        rotation = max(getattr(c, "rotation_rms_rad", 0.0) for c in plate.cases if c.suspension == name)
        rows.append(ComparisonRow(
            name, ta.a_v_m_s2, tb.a_v_m_s2, float(np.hypot(*d_a.values())), float(np.hypot(*d_b.values())),
            MappingProxyType(a_w_a), MappingProxyType(a_w_b), MappingProxyType(d_a), MappingProxyType(d_b),
            float(rotation), ta.comfort, tb.comfort,
        ))
    if not rows:
        raise InputError("the two reproductions share no suspension type; nothing to compare")
    return PlatformComparison(tuple(rows))


@dataclass(frozen=True)
class PlateStudyResult(StudyResult):
    """The reproduced plate variant: Table 1 and total values as the two-unit study, plus the plate.

    Attributes
    ----------
    geometry : PlateGeometry
        The plate simulated.
    optima : Mapping[str, PlateSuspension]
        Optimum design per suspension type.
    runs : Mapping[str, PlateResult]
        Simulation of each optimum over the window (for figures and extra metrics).
    comparison : PlatformComparison or None
        The two designs side by side (None when no two-unit result was compared).
    two_unit : StudyResult or None
        The two-unit reproduction compared with.
    """

    geometry: PlateGeometry = field(repr=False)
    optima: Mapping = field(repr=False)
    runs: Mapping = field(repr=False, compare=False)
    comparison: PlatformComparison | None = None
    two_unit: StudyResult | None = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict:
        """The reproduction's JSON: the two-unit layout plus ``plate`` and ``comparison``."""
        out = super().to_dict()
        g = self.geometry
        suspensions = {}
        for name, optimum in self.optima.items():
            m = self.runs[name].metrics(self.study.weighting)
            opt = next(c.optimization for c in self.cases if c.suspension == name)
            suspensions[name] = {
                "parameters": optimum.design(),
                "objective": float(opt.fun),
                "total_value_m_s2": float(m.total_value),
                "rms_travel_m": float(m.rms_travel),
                "rotation_rms_rad": float(m.rotation_rms),
                "natural_frequencies_hz": [float(f) for f in optimum.modes().frequencies_hz],
            }
        out["plate"] = {
            "geometry": {
                "name": g.name, "status": g.status, "source": g.source, "mass_kg": g.mass,
                "yaw_inertia_kg_m2": g.yaw_inertia, "com_m": list(g.com), "seat_point_m": list(g.seat_point),
                "length_m": g.length, "width_m": g.width,
                "springs": [{"axis": u.axis, "point_m": list(u.point)} for u in g.springs],
                "dampers": [{"axis": u.axis, "point_m": list(u.point)} for u in g.dampers],
            },
            "objective": OBJECTIVE_NOTE,
            "suspensions": suspensions,
        }
        out["comparison"] = None if self.comparison is None else self.comparison.to_dict()
        return out

    def extra_tables(self) -> tuple:
        """Rich tables printed after Table 1: the plate's own quantities and the comparison."""
        from rich.markup import escape
        from rich.table import Table

        g = self.geometry
        t = Table(title=f"3-DOF plate: {g.mass:g} kg, J = {g.yaw_inertia:.2f} kg m^2, centre of mass "
                        f"({1e3 * g.com[0]:.0f}, {1e3 * g.com[1]:.0f}) mm from the plate centre",
                  caption=f"Optimised jointly: {OBJECTIVE_NOTE}.", caption_justify="left")
        t.add_column("suspension")
        for header in ("a_V [m/s^2]", "rms travel [mm]", "yaw rms [mrad]", "natural frequencies [Hz]"):
            t.add_column(escape(header), justify="right")
        for name, optimum in self.optima.items():
            m = self.runs[name].metrics(self.study.weighting)
            freqs = ", ".join(f"{f:.2f}" for f in optimum.modes().frequencies_hz)
            t.add_row(name, f"{m.total_value:.4f}", f"{1e3 * m.rms_travel:.3f}", f"{1e3 * m.rotation_rms:.3f}", freqs)
        tables = [t]
        if self.comparison is not None:
            tables.append(self.comparison.table())
        return tuple(tables)

    def comparison_csv(self) -> str | None:
        """The comparison as CSV text (None without a comparison)."""
        return None if self.comparison is None else self.comparison.to_csv()

    def study_figures(self, out_dir, *, window_s: float = 10.0) -> list[Path]:
        """Figures of the plate reproduction, written into `out_dir` (which must exist).

        Excitation, seat displacement and acceleration in x and y (passive vs skyhook vs MR),
        the plate's yaw, the unit layout, the skyhook force surface and the convergence.
        """
        from ..report.figures import (
            plot_convergence,
            plot_excitation,
            plot_skyhook_force_surface,
            plot_time_histories,
            save_figure,
        )

        out = Path(os.fspath(out_dir))
        d = self.study
        start = d.window_start_s
        written = [save_figure(plot_excitation(self.record, UNIT_AXES, window=(start, d.integration_time_s)),
                               out / "excitation.png")]
        for axis in UNIT_AXES:
            runs = {name: run.seat_motion(axis) for name, run in self.runs.items()}
            fig = plot_time_histories(runs, f"{axis} (plate, seat point)", window=(start, start + window_s))
            written.append(save_figure(fig, out / f"time_histories_{axis}.png"))
        written.append(save_figure(_plot_rotation(self.runs, (start, start + window_s)), out / "rotation.png"))
        written.append(save_figure(_plot_layout(self.geometry), out / "plate_layout.png"))
        if "skyhook" in self.optima:
            sky = self.optima["skyhook"]
            fig = plot_skyhook_force_surface(sky.x.c_sky, label="(optimum x unit, one plate damper carries half)")
            written.append(save_figure(fig, out / "skyhook_force_surface.png"))
        fig = plot_convergence({(c.suspension, "x, y (joint)"): c.optimization for c in self.cases if c.direction == "x"},
                               title=f"Optimisation convergence, 3-DOF plate (seed {self.seed})")
        written.append(save_figure(fig, out / "convergence.png"))
        return written


def _plot_rotation(runs: Mapping, window):
    from matplotlib.figure import Figure

    from ..report.figures import COLOURS

    fig = Figure(figsize=(9.0, 3.5), layout="constrained")
    ax = fig.subplots()
    for name, run in runs.items():
        keep = (run.time >= window[0]) & (run.time <= window[1])
        ax.plot(run.time[keep], 1e3 * run.rotation[keep], lw=0.8, color=COLOURS.get(name), label=name)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("plate yaw [mrad]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8, ncol=3)
    fig.suptitle("Yaw of the optimised plates (about the static equilibrium)", fontsize=10)
    return fig


def _plot_layout(geometry: PlateGeometry):
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    fig = Figure(figsize=(5.5, 5.0), layout="constrained")
    ax = fig.subplots()
    if np.isfinite(geometry.length) and np.isfinite(geometry.width):
        ax.add_patch(Rectangle((-geometry.length / 2, -geometry.width / 2), geometry.length, geometry.width,
                               fill=False, lw=1.2))
    arrow = 0.08
    for units, colour, label in ((geometry.springs, "tab:blue", "spring"), (geometry.dampers, "tab:red", "damper")):
        for i, u in enumerate(units):
            dx, dy = (arrow, 0.0) if u.axis == "x" else (0.0, arrow)
            ax.annotate("", xy=(u.point[0] + dx, u.point[1] + dy), xytext=u.point,
                        arrowprops=dict(arrowstyle="-|>", color=colour, lw=1.2))
            ax.plot(*u.point, "o", color=colour, ms=4, label=label if i == 0 else None)
    ax.plot(*geometry.com, "kx", ms=9, label="centre of mass")
    ax.plot(*geometry.seat_point, "s", mfc="none", mec="tab:green", ms=9, label="seat reference point")
    ax.set_aspect("equal")
    ax.set_xlabel("x (forward) [m]")
    ax.set_ylabel("y (left) [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title(f"{geometry.name}: {geometry.mass:g} kg, J = {geometry.yaw_inertia:.2f} kg m$^2$", fontsize=9)
    return fig


def reproduce_plate_3dof(record=None, *, seed: int = 0, progress: bool | None = None, study=None,
                         two_unit: StudyResult | None = None, compare: bool = True,
                         algorithm: DifferentialEvolution | None = None, termination: Termination | None = None,
                         parameter_sets: Mapping[str, object] | None = None) -> PlateStudyResult:
    """Optimise the plate's suspension types from scratch and compare them with the two-unit platform.

    Parameters
    ----------
    record : Record, optional
        Excitation with x and y axes; default the embedded synthetic cabin record.
    seed : int, default 0
        Optimiser seed (the same seed gives bit-identical results).
    progress : bool, optional
        Progress bars on standard error (default: when it is a terminal).
    study : PlateStudy or StudyDefinition, optional
        Default: :func:`load_plate_study`. A StudyDefinition is taken as the base study of
        the default plate geometry.
    two_unit : StudyResult, optional
        A two-unit reproduction to compare with (same record and seed); when omitted and
        `compare` is true, the base study is reproduced for the comparison.
    compare : bool, default True
        Compare with the two-unit platform.
    algorithm, termination : optional
        Optimiser settings; default the study's.
    parameter_sets : mapping, optional
        ``{direction: parameter set}`` for the MR dampers; default the models' default sets.

    Returns
    -------
    PlateStudyResult

    References
    ----------
    .. [1] The study, Eq. 27-30 and Table 1; SPEC 7.
    """
    from ..iso2631 import comfort_class, total_value
    from ..simulation.plate import simulate_plate
    from .reproduction import reproduce_two_unit

    plate = _as_plate_study(study)
    d = plate.definition
    record = default_record() if record is None else record
    missing = [axis for axis in UNIT_AXES if axis not in record.axes]
    if missing:
        raise InputError(f"excitation {record.name!r} has no {', '.join(missing)} axis; "
                         "the plate needs x and y accelerations")
    sets = dict(parameter_sets or {})

    optima, runs, searches = {}, {}, {}
    for name in plate.suspension_names:
        problem = plate_problem(plate, name, record, parameter_sets=sets)
        searches[name] = minimize(problem, algorithm or d.algorithm, termination or d.termination, seed=seed,
                                  progress=progress)
        optima[name] = problem.metrics.template.replace(**searches[name].parameters)
        runs[name] = simulate_plate(optima[name], record, d.integration_time_s, start=d.window_start_s)
    if "passive" not in optima:
        raise InputError(f"{d.path or 'plate study'}: no passive suspension; the improvement is relative to passive")

    metrics = {name: run.metrics(d.weighting) for name, run in runs.items()}
    a_w = {name: {"x": m.weighted_rms_acceleration_x, "y": m.weighted_rms_acceleration_y} for name, m in metrics.items()}
    cases, totals = [], []
    for name, m in metrics.items():
        disp = {"x": m.rms_relative_displacement_x, "y": m.rms_relative_displacement_y}
        for axis in UNIT_AXES:
            unit = getattr(optima[name], axis)
            view = direction_view(searches[name], axis)
            mr = hasattr(unit, "parameter_set")
            cases.append(PlateCaseResult(
                suspension=name, direction=axis, model=d.case(name, axis).model,
                parameters=MappingProxyType(view.parameters),
                units=MappingProxyType(dict(zip(view.variables, view.units))),
                rms_relative_displacement_m=float(disp[axis]), weighted_rms_acceleration_m_s2=float(a_w[name][axis]),
                improvement_percent=0.0 if name == "passive" else
                100.0 * (1.0 - a_w[name][axis] / a_w["passive"][axis]),
                optimization=view, parameter_set=unit.parameter_set.name if mr else None,
                force_scale=float(unit.scale) if mr else None, rotation_rms_rad=float(m.rotation_rms),
            ))
        a_v = total_value(a_w[name]["x"], a_w[name]["y"], 0.0, factors=d.total_value_factors)
        totals.append(TotalValue(name, float(a_v), comfort_class(a_v)))

    result = PlateStudyResult(
        variant=d.variant, excitation=MappingProxyType(excitation_summary(record)), weight=d.weight,
        integration_time_s=d.integration_time_s, cases=tuple(cases), total_values=tuple(totals), seed=int(seed),
        study=d, record=record, geometry=plate.geometry, optima=MappingProxyType(optima),
        runs=MappingProxyType(runs),
    )
    if compare or two_unit is not None:
        if two_unit is None:
            two_unit = reproduce_two_unit(record, seed=seed, study=plate.base, algorithm=algorithm,
                                          termination=termination, progress=progress, parameter_sets=sets)
        result = dataclasses.replace(result, comparison=compare_platforms(two_unit, result), two_unit=two_unit)
    return result
