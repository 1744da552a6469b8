"""What every platform shares: a study's cases as the platforms read them, and what they return.

A platform object (:class:`~platform_suspension.study.platforms.two_unit.TwoUnitPlatform`,
:class:`~platform_suspension.study.platforms.plate.PlatePlatform`) turns the cases of a study into
optimisation problems and turns an optimum into the numbers and time histories a report
needs. It reads the study through a few attributes only (``directions``, ``cases``,
``integration_time_s``, ``window_start_s``, ``weighting``), so it does not depend on the
study layer above it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ...errors import InputError, in_context
from ...optimization import DesignVariable, OptimizationResult

#: Models a case may name (keys of ``platform_suspension.models.SUSPENSION_TYPES``) and their
#: design variables, in order.
MODEL_VARIABLES = {
    "passive": ("k", "c"),
    "skyhook": ("k", "c_sky"),
    "mr-bouc-wen": ("k", "command"),
    "mr-lugre": ("k", "command"),
}
#: Models with a damper parameter set.
MR_MODELS = ("mr-bouc-wen", "mr-lugre")
#: Units of the design variables (the MR command takes its parameter set's unit).
VARIABLE_UNITS = {"k": "N/m", "c": "N s/m", "c_sky": "N s/m", "command": ""}
#: The objectives every platform evaluates, in this order: f_acc (Eq. 28) and f_disp (Eq. 29).
OBJECTIVES = ("f_acc", "f_disp")
#: Name of the stroke constraint of a direction with a stroke (:func:`stroke_constraint`).
STROKE_CONSTRAINT = "stroke"


def stroke_constraint(peak_relative_displacement, stroke_m: float) -> np.ndarray:
    """The stroke constraint ``g = peak / (stroke / 2) - 1`` (feasible: g <= 0) [-].

    Parameters
    ----------
    peak_relative_displacement : array_like
        Peak magnitude of the relative displacement over the window about the static
        equilibrium [m].
    stroke_m : float
        Stroke from end stop to end stop [m], the equilibrium in its middle.
    """
    return np.asarray(peak_relative_displacement, dtype=float) / (0.5 * float(stroke_m)) - 1.0


@dataclass(frozen=True)
class Direction:
    """One direction of the platform.

    Attributes
    ----------
    name : str
        ``"x"`` or ``"y"``.
    mass_kg : float or None
        Moving mass [kg] (None where the platform's own data give it: the plate).
    springs : int
        Number of springs of stiffness k acting in this direction (the study: 4, total 4k).
    part : str
        Which part moves (``"lower part"``), for display.
    record_axis : str
        Axis of the excitation record that drives it.
    stroke_m : float or None
        Stroke from end stop to end stop [m]: an optimum keeps its peak relative displacement
        within half of it; None where none was given.
    """

    name: str
    mass_kg: float | None
    springs: int = 4
    part: str = ""
    record_axis: str = ""
    stroke_m: float | None = None

    def __post_init__(self) -> None:
        if not self.record_axis:
            object.__setattr__(self, "record_axis", self.name)


@dataclass(frozen=True)
class SuspensionCase:
    """One suspension in one direction: the model, its damper set and its search intervals.

    Attributes
    ----------
    suspension : str
        The study's name of the suspension (``"passive"``, ``"skyhook"``, ``"mr"``, or a user's).
    direction : str
        ``"x"`` or ``"y"``.
    model : str
        ``"passive"``, ``"skyhook"``, ``"mr-bouc-wen"`` or ``"mr-lugre"``.
    variables : tuple of DesignVariable
        Design variables with their search intervals.
    parameter_set : str or None
        Damper parameter set of an MR model (a packaged name or a path); None: the model's default.
    force_scale : float or None
        Force-size factor of an MR model; None: the set's own.
    fixed : tuple of (str, object)
        Values a platform file's case fixes, ``("element.value", value)`` (a damper's model).
    """

    suspension: str
    direction: str
    model: str
    variables: tuple[DesignVariable, ...]
    parameter_set: str | None = None
    force_scale: float | None = None
    fixed: tuple = ()

    @property
    def label(self) -> str:
        return f"{self.suspension} {self.direction}"


@dataclass(frozen=True)
class OptimisationUnit:
    """What one optimisation covers: one suspension in one or more directions.

    Attributes
    ----------
    suspension : str
    cases : tuple of SuspensionCase
        One per direction the optimisation sets (two-unit: one; plate: x and y together).
    """

    suspension: str
    cases: tuple[SuspensionCase, ...]

    @property
    def label(self) -> str:
        return f"{self.suspension} {', '.join(c.direction for c in self.cases)}"


@dataclass(frozen=True)
class History:
    """Time histories of one optimum design over the integration window, for figures.

    Attributes
    ----------
    time : numpy.ndarray
        Sample times in the record [s].
    base_displacement : numpy.ndarray
        Cabin floor displacement [m].
    displacement : numpy.ndarray
        Absolute platform (seat) displacement about its static position [m].
    acceleration : numpy.ndarray
        Absolute platform (seat) acceleration [m/s^2].
    """

    time: np.ndarray
    base_displacement: np.ndarray
    displacement: np.ndarray
    acceleration: np.ndarray

    def __post_init__(self) -> None:
        for name in ("time", "base_displacement", "displacement", "acceleration"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)


@dataclass(frozen=True)
class CaseOutcome:
    """One direction of an optimum, as a platform reports it.

    Attributes
    ----------
    case : SuspensionCase
    parameters : Mapping[str, float]
        Optimum design of this direction.
    units : Mapping[str, str]
        Unit of each parameter.
    rms_relative_displacement_m : float
        f_disp of this direction at the optimum, about the static equilibrium (Eq. 29) [m].
    weighted_rms_acceleration_m_s2 : float
        Weighted RMS acceleration of this direction at the optimum (Eq. 28) [m/s^2].
    optimization : OptimizationResult
        The optimisation (for a joint one, its view on this direction's variables).
    parameter_set : str or None
        Damper parameter set used by an MR case.
    force_scale : float or None
        Force-size factor used by an MR case.
    history : History
        The optimum over the window.
    extra : Mapping
        Platform-specific JSON-ready values.
    peak_relative_displacement_m : float or None
        Peak magnitude of the relative displacement (travel) at the optimum over the window,
        about the static equilibrium [m].
    stroke_m : float or None
        The direction's stroke, end stop to end stop [m]; None where none was given.
    """

    case: SuspensionCase
    parameters: Mapping[str, float]
    units: Mapping[str, str]
    rms_relative_displacement_m: float
    weighted_rms_acceleration_m_s2: float
    optimization: OptimizationResult = field(repr=False)
    parameter_set: str | None = None
    force_scale: float | None = None
    history: History | None = field(default=None, repr=False)
    extra: Mapping = field(default_factory=lambda: MappingProxyType({}))
    peak_relative_displacement_m: float | None = None
    stroke_m: float | None = None


@dataclass(frozen=True)
class OptimumRun:
    """An optimum of one :class:`OptimisationUnit`: its directions and the platform's own quantities.

    Attributes
    ----------
    suspension : str
    cases : tuple of CaseOutcome
        One per direction of the unit.
    summary : Mapping
        Platform-specific, JSON-ready quantities of the optimum (the plate: a_V, travel, yaw,
        natural frequencies); empty for the two-unit platform.
    rotation : numpy.ndarray or None
        Yaw history of a plate over the window [rad].
    """

    suspension: str
    cases: tuple[CaseOutcome, ...]
    summary: Mapping = field(default_factory=lambda: MappingProxyType({}))
    rotation: np.ndarray | None = field(default=None, repr=False)


def check_window(base_duration_s: float, fs: float, start_s: float, integration_time_s: float, what: str) -> None:
    """Raise :class:`InputError` unless the record holds the window ``[start, start + T]``."""
    T = float(integration_time_s)
    if not (np.isfinite(T) and T > 0):
        raise InputError(f"integration time must be positive, got {integration_time_s!r} s; use e.g. 20 s")
    if base_duration_s - start_s + 0.5 / fs < T:
        raise InputError(
            f"the excitation's {what} lasts {base_duration_s:g} s, too short for T = {T:g} s from {start_s:g} s; "
            f"give a record of at least {start_s + T:g} s or a shorter integration time"
        )


def unit_template(case: SuspensionCase, k_factor: float = 1.0):
    """The suspension model of a case at the midpoint of its intervals.

    Parameters
    ----------
    case : SuspensionCase
    k_factor : float, default 1
        ``springs / 4``: the model's k carries four springs (Eq. 1), a direction with other
        springs gets ``k_model = k springs / 4``.

    Returns
    -------
    Passive, Skyhook, MRBoucWen or MRLuGre
    """
    from ...models import SUSPENSION_TYPES

    cls = SUSPENSION_TYPES[case.model]
    values = {v.name: v.midpoint for v in case.variables}
    if k_factor != 1.0 and "k" in values:
        values["k"] = values["k"] * k_factor
    if case.model in MR_MODELS:
        if case.parameter_set is not None:
            values["parameter_set"] = case.parameter_set
        if case.force_scale is not None:
            values["force_scale"] = case.force_scale
    return cls(**values)


def check_templates(study, where: str = "study") -> None:
    """Build every case's model once, so a damper set that does not fit its model fails at load time.

    The model's notice of a command above its set's range (the interval's midpoint) is not
    repeated here: a finished study warns of the interval itself.
    """
    from ...models import command_range_notices_silenced

    for case in study.cases:
        try:
            with command_range_notices_silenced():
                unit_template(case)
        except InputError as exc:
            raise in_context(f"{where}: [suspensions.{case.suspension}.{case.direction}]", exc, subject=where) from None


def case_variables(case: SuspensionCase, template) -> tuple[DesignVariable, ...]:
    """The case's design variables with their units (the MR command: its parameter set's)."""
    unit = getattr(template, "command_unit", None)
    out = []
    for v in case.variables:
        u = (unit or "") if v.name == "command" else VARIABLE_UNITS.get(v.name, v.unit)
        out.append(DesignVariable(v.name, v.lower, v.upper, u))
    return tuple(out)


def mr_identity(template) -> tuple[str | None, float | None]:
    """(parameter set name, force scale) of an MR template, (None, None) otherwise."""
    if hasattr(template, "parameter_set"):
        return template.parameter_set.name, float(template.scale)
    return None, None
