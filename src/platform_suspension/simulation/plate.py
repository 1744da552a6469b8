"""The 3-DOF plate on the element scheme: its structure, one run and a batch of candidates.

The plate (:mod:`~platform_suspension.models.plate`) is a planar rigid body with the
generalised coordinates ``q = (x_c, y_c, theta)``: the centre of mass's displacement in the
cabin's x and y directions [m] and the yaw [rad], with the mass matrix ``diag(m, m, J_c)``.
:func:`plate_structure` writes any geometry and design as a
:class:`~platform_suspension.simulation.structure.Structure`, which the element scheme
integrates (:func:`~platform_suspension.simulation.structure_run.simulate_structure`; a batch
of all-linear designs by its exact discretisation).

*Kinematics, linearised in the yaw.* A unit (spring or damper) joins the attachment point
``p`` of the plate to the cabin floor and acts along the fixed cabin axis x or y; with
``d = p - e`` the point relative to the centre of mass e, the point moves by
``r_c + theta J d`` (``J d = (-d_y, d_x)``), so a unit along x deflects by
``x_c - d_y theta - u`` and one along y by ``y_c + d_x theta - v``
(:func:`~platform_suspension.models.plate.attachment_jacobian`), u and v the floor's
displacement. The exact rotation ``R(theta) - 1`` differs from ``theta J`` by terms of order
theta^2: at the study's yaw (RMS 5e-4 rad on the embedded record) of relative size 1e-7. The
independent SciPy reference (:mod:`.reference_plate`) keeps the exact rotation.

*Sharing.* The attachments of one direction together are the 1-DOF unit of the two-unit
platform (:func:`~platform_suspension.models.plate.attachment_shares`): each of the N springs
of a direction has stiffness ``4k / N`` and each of its N dampers carries ``n_unit / N`` of the
unit's damper (its damping c or c_sky, or, for an MR damper or a model written outside the
package, its force through ``force_scale``; an MR damper's internal states do not depend on
its force size, so this is the unit's damper force times the share). Attachments of one kind
on the same row (the same axis and lever arm) are one element with a count. Every damper's
on-off law measures the absolute velocity of its own attachment point along its axis (the
element's default velocity row: its row's coordinate part), so the dampers of one direction
switch each on its own point's motion (Eq. 5-7 per damper).

*Outputs.* The structure's: the seat reference point ``s``'s absolute acceleration in the
cabin's x and y (Wd), the mean over the sample interval centred on each sample, and its travel
relative to the cabin floor about the static equilibrium. :func:`simulate_plate` resolves the
acceleration in the plate's (the seated operator's) axes, turned by the yaw at each sample, as
the exact-rotation reference does; a batch, which has no histories, weights the cabin-axis
outputs. The two differ by the yaw times the acceleration across: a product of small motions,
yet of the order of theta_rms a / a_w in a_w (measured: 1.5e-3 at a yaw RMS of 2.4 mrad; within
3e-5 at the study's optima, whose yaw RMS is 0.1-0.5 mrad).

References
----------
.. [1] The study, Eq. 1-26 (unit models), SPEC 7 (the 3-DOF variant).
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .._validate import design_columns
from ..errors import InputError
from ..models import Passive, Skyhook
from ..models.plate import (
    PLATE_AXES, Attachment, PlateSuspension, attachment_jacobian, attachment_shares, plate_mass_matrix,
)
from ..models.suspensions import SPRINGS_PER_UNIT, CommandRangeWarning, command_range_notices_silenced
from .engine import damper_element
from .plate_results import PlateMetrics, PlateResult, SeatMotion
from .structure import Element, Output, Structure

__all__ = ["PLATE_COORDINATES", "PlateMetrics", "PlateResult", "SeatMotion", "plate_record", "plate_structure",
           "plate_substeps", "simulate_plate", "simulate_plate_batch"]

#: The plate's generalised coordinates: the centre of mass's x and y [m], the yaw [rad].
PLATE_COORDINATES = ("x_c", "y_c", "theta")
#: Names of the seat point's outputs, x then y.
SEAT_OUTPUTS = ("seat_x", "seat_y")
#: The run's extra output row: the yaw's angular acceleration theta'' [rad/s^2] (as the outputs,
#: the mean over the interval centred on each sample; its axis's weighting is never applied).
_YAW_OUTPUT = Output("yaw", {"theta": 1.0}, "z")
#: The side an attachment lies on, by the axis it acts along and the sign of its other
#: coordinate in the plate frame (x forward, y to the operator's left).
_SIDES = {"x": ("right", "centre", "left"), "y": ("rear", "centre", "front")}


# --------------------------------------------------------------------------- the structure

@dataclass(frozen=True)
class _Group:
    """Attachments of one kind on one row: one element of the structure.

    Attributes
    ----------
    name : str
        The element's name, e.g. ``springs_x_left`` (plural where its count is above 1).
    kind : {"spring", "damper"}
    axis : str
        The cabin axis its units act along.
    lever : float
        Its row's yaw coefficient, d delta / d theta [m].
    count : int
        Its attachments.
    share : float
        The share of its direction's 1-DOF element each attachment carries [-].
    """

    name: str
    kind: str
    axis: str
    lever: float
    count: int
    share: float

    def row(self) -> dict[str, float]:
        """The relative coordinate, e.g. ``x_c + lever theta - x``."""
        return {f"{self.axis}_c": 1.0, "theta": self.lever, self.axis: -1.0}


def _groups(kind: str, attachments, com, shares) -> tuple[tuple[_Group, ...], tuple[int, ...]]:
    """The elements of one kind's attachments, in the order they first appear, and each
    attachment's element index."""
    rows = attachment_jacobian(attachments, com)
    keys, counts, first = [], [], []
    member = []
    for i, (u, g) in enumerate(zip(attachments, rows)):
        key = (u.axis, float(g[2]))
        if key not in keys:
            keys.append(key)
            counts.append(0)
            first.append(i)
        j = keys.index(key)
        counts[j] += 1
        member.append(j)
    groups, taken = [], {}
    for (axis, lever), count, i in zip(keys, counts, first):
        across = attachments[i].point[1 if axis == "x" else 0]
        side = _SIDES[axis][int(np.sign(across)) + 1]
        seen = taken.get((axis, side), 0) + 1
        taken[(axis, side)] = seen
        word = kind if count == 1 else f"{kind}s"
        name = f"{word}_{axis}_{side}" + (f"_{seen}" if seen > 1 else "")
        groups.append(_Group(name, kind, axis, lever, count, float(shares[i])))
    return tuple(groups), tuple(member)


def _layout(suspension: PlateSuspension):
    """The spring and damper elements of a design's geometry, and each damper's element index."""
    if not isinstance(suspension, PlateSuspension):
        raise InputError(f"suspension must be a PlateSuspension, got {type(suspension).__name__}; "
                         "build one with PlateSuspension(x=..., y=...)")
    g = suspension.geometry
    springs, _ = _groups("spring", g.springs, g.com, attachment_shares(g.springs, SPRINGS_PER_UNIT))
    dampers, member = _groups("damper", g.dampers, g.com, suspension.damper_shares())
    return springs, dampers, member


def plate_structure(suspension: PlateSuspension) -> Structure:
    """The plate of a design as a platform of the element scheme (module docstring).

    Parameters
    ----------
    suspension : PlateSuspension
        The unit designs in x and y (:class:`Passive`, :class:`Skyhook`, :class:`MRBoucWen`,
        :class:`MRLuGre`, :class:`DamperSuspension`) and the geometry.

    Returns
    -------
    Structure
        Coordinates :data:`PLATE_COORDINATES`, the mass matrix ``diag(m, m, J_c)`` [kg, kg,
        kg m^2], base axes x and y; per direction its springs (``k`` = 4k / N [N/m] each) and
        dampers (the unit's damper times its share) as elements on rows linearised in the yaw,
        those on one row one element with a count (the default geometry: ``springs_x_left``,
        ``springs_x_right``, ``springs_y_front``, ``springs_y_rear``, ``damper_x_left``, ...);
        outputs ``seat_x`` and ``seat_y``, the seat point's absolute acceleration (Wd).

    Raises
    ------
    InputError
        `suspension` is not a PlateSuspension.
    """
    springs, dampers, _ = _layout(suspension)
    g = suspension.geometry
    elements = [Element(s.name, "spring", s.row(), {"k": s.share * getattr(suspension, s.axis).k}, s.count)
                for s in springs]
    with command_range_notices_silenced():  # the unit's own construction has warned of its command
        elements += [damper_element(getattr(suspension, d.axis), d.row(), d.name, d.count, d.share) for d in dampers]
        seat = attachment_jacobian([Attachment(axis, g.seat_point) for axis in PLATE_AXES], g.com)
        outputs = [Output(name, dict(zip(PLATE_COORDINATES, row)), axis, point="seat")
                   for name, axis, row in zip(SEAT_OUTPUTS, PLATE_AXES, seat)]
        return Structure("plate", PLATE_COORDINATES, plate_mass_matrix(g), tuple(PLATE_AXES), tuple(elements),
                         tuple(outputs), title=f"3-DOF plate (x, y, yaw), {g.name}, linearised in the yaw",
                         citation=f"Geometry {g.status} ({g.source or g.name}); model form SPEC 7")


def plate_substeps(suspension: PlateSuspension, fs: float) -> int:
    """Integration sub-steps per sample interval used when none are given: the element
    scheme's rule for the design's structure
    (:func:`~platform_suspension.simulation.structure_run.default_substeps`; its MR dampers'
    fastest rates and the design's fastest natural frequency and damping rate).

    Parameters
    ----------
    suspension : PlateSuspension
    fs : float
        Sampling rate of the base motion [1/s].

    Returns
    -------
    int
    """
    from .structure_run import default_substeps

    return default_substeps(plate_structure(suspension), float(fs))


# --------------------------------------------------------------------------- the base

@dataclass(frozen=True, eq=False)
class _GivenMotions:
    """A pair of axis motions given as the base, read as a record's x and y axes."""

    motions: Mapping
    fs: float
    name: str = "the given x and y motions"

    @property
    def axes(self) -> tuple[str, ...]:
        return tuple(self.motions)

    def axis(self, name: str, highpass_hz: float | None = None):
        return self.motions[name]


def plate_record(base, start=0.0, duration=None):
    """The base of a plate run, checked: a record with x and y axes and the window's start.

    Parameters
    ----------
    base : Record or (AxisMotion, AxisMotion)
        Cabin floor motion: a record with x and y axes, or its two axis motions.
    start, duration : float
        The window [s] (`duration` None: the rest of the record).

    Returns
    -------
    record : Record or a record of the two given motions
        What :func:`~.structure_run.simulate_structure` reads.
    windows : tuple of two AxisMotion
        The x and y motions over the window.
    t0 : float
        The window's first sample time [s].
    """
    if hasattr(base, "axis") and hasattr(base, "accelerations"):
        missing = [a for a in PLATE_AXES if a not in base.axes]
        if missing:
            raise InputError(f"base must be a record with x and y axes; {base.name!r} has no {missing[0]} axis; "
                             "pass e.g. excitation.excavator_cabin()")
        record = base
    else:
        try:
            motions = tuple(base)
        except TypeError:
            motions = ()
        if len(motions) != 2 or not all(hasattr(m, "window") and hasattr(m, "velocity") for m in motions):
            raise InputError(
                f"base must be a record with x and y axes or a pair (x motion, y motion), got {type(base).__name__}; "
                "pass e.g. excitation.excavator_cabin() or (record.axis('x'), record.axis('y'))"
            )
        if float(motions[1].fs) != float(motions[0].fs) or motions[0].n_samples != motions[1].n_samples:
            raise InputError("the x and y motions must share one sampling rate and length; take both from one record")
        record = _GivenMotions(dict(zip(PLATE_AXES, motions)), float(motions[0].fs))
    try:
        start = float(start)
        duration = None if duration is None else float(duration)
    except (TypeError, ValueError):
        raise InputError(f"start and duration must be numbers of seconds, got {start!r}, {duration!r}") from None
    windows = tuple(record.axis(a).window(start, duration) for a in PLATE_AXES)
    if windows[0].n_samples < 2:
        raise InputError(f"the simulated window has {windows[0].n_samples} sample(s); give a duration of at least "
                         "2 samples")
    fs = float(record.fs)
    return record, windows, round(start * fs) / fs


def _frozen(a) -> np.ndarray:
    a = np.ascontiguousarray(a, dtype=float)
    a.setflags(write=False)
    return a


def _static_equilibrium(structure: Structure, substeps: int, fs: float) -> np.ndarray:
    """The relative coordinates the scheme starts from: its own statics (element_laws.equilibrium,
    a Bouc-Wen accumulator's preload shifts them) [m, m, rad]."""
    from . import element_laws as el
    from .scheme import run_kernel
    from .structure_run import structure_arrays

    a = structure_arrays(structure, 1.0 / (fs * substeps))
    _, off = run_kernel(el.prepared_coefficients, (a.EI, a.ER, a.P), a.laws)
    return run_kernel(el.equilibrium, (a.AK, a.F, a.G, a.EI, a.ER, a.P, off), a.laws)


# --------------------------------------------------------------------------- one run

def simulate_plate(suspension: PlateSuspension, base, duration=None, *, start=0.0, substeps=None) -> PlateResult:
    """Simulate the 3-DOF plate on the x and y motion of a cabin record.

    Runs :func:`plate_structure` on the element scheme, driven by the floor's acceleration,
    from the static equilibrium at rest relative to the floor, and returns the plate's
    histories: the run's coordinates relative to the floor plus the floor's motion, the seat
    acceleration resolved in the plate's axes.

    Parameters
    ----------
    suspension : PlateSuspension
        The design: unit models in x and y and the plate geometry.
    base : Record or (AxisMotion, AxisMotion)
        Cabin floor motion: a record with x and y axes (e.g.
        ``excitation.excavator_cabin()``), or its two axis motions.
    duration : float, optional
        Simulated time [s]; default the rest of the record after `start`.
    start : float, default 0
        Start time within the record [s].
    substeps : int, optional
        Integration sub-steps per sample interval; default :func:`plate_substeps`.

    Returns
    -------
    PlateResult

    Raises
    ------
    InputError
        Bad suspension, base, window or substeps.
    SimulationError
        The integration diverged.

    References
    ----------
    .. [1] The study, Eq. 1-26, SPEC 7.
    """
    from .structure_run import simulate_structure

    structure = plate_structure(suspension)
    record, windows, t0 = plate_record(base, start, duration)
    with command_range_notices_silenced():  # the unit's own construction has warned of its command
        with_yaw = dataclasses.replace(structure, outputs=structure.outputs + (_YAW_OUTPUT,))
        run = simulate_structure(with_yaw, record, duration, start_s=start, substeps=substeps)
        eq = _static_equilibrium(structure, run.substeps, run.fs)
    fs = run.fs
    base_velocity = run.base_velocity  # as the scheme's damper laws read it
    base_displacement = np.array([w.displacement for w in windows])
    r, rd = run.relative_coordinates, run.relative_velocities
    # The seat acceleration resolved in the plate's axes, turned by the yaw at the sample.
    theta = r[2] + eq[2]
    cos, sin = np.cos(theta), np.sin(theta)
    a_x, a_y = run.output_acceleration[0], run.output_acceleration[1]
    seat_acceleration = np.array([cos * a_x + sin * a_y, -sin * a_x + cos * a_y])
    _, dampers, member = _layout(suspension)
    names = run.scheme_elements
    force, deflection, relative, absolute, command = [], [], [], [], []
    for i in member:
        group = dampers[i]
        e = structure.element(group.name)
        g = structure.coordinate_row(e.row)
        v = g @ rd
        relative.append(v)
        absolute.append(v + (g @ structure.rigid_motion) @ base_velocity)
        deflection.append(run.deflection(group.name))
        if e.linear:
            force.append(e.values["c"] * v)
            command.append(np.zeros_like(v))
        else:
            force.append(run.force(group.name) / group.count)
            command.append(run.element_command[names.index(group.name)])
    time = t0 + np.arange(r.shape[1]) / fs
    return PlateResult(
        time=_frozen(time), seat_relative_displacement=_frozen(run.output_travel[:2]),
        seat_acceleration=_frozen(seat_acceleration), rotation=_frozen(r[2]), yaw_rate=_frozen(rd[2]),
        yaw_acceleration=_frozen(run.output_acceleration[2]),
        com_displacement=_frozen(base_displacement - base_displacement[:, :1] + r[:2]),
        damper_force=_frozen(force), damper_deflection=_frozen(deflection),
        damper_relative_velocity=_frozen(relative), damper_absolute_velocity=_frozen(absolute),
        damper_command=_frozen(command), base_displacement=_frozen(base_displacement), fs=fs, suspension=suspension,
        static_equilibrium=_frozen(eq), substeps=run.substeps,
    )


# --------------------------------------------------------------------------- a batch

def _candidate_columns(suspension: PlateSuspension, designs: Mapping) -> dict[str, np.ndarray]:
    """The design variables' values per candidate, checked (names, shapes, physical values)."""
    columns, n = design_columns(designs, suspension.design_variables, "PlateSuspension")
    for name, arr in columns.items():
        variable, axis = name.rsplit("_", 1)
        unit = getattr(suspension, axis)
        if variable == "k":
            if np.any(arr <= 0):
                bad = int(np.flatnonzero(arr <= 0)[0])
                raise InputError(f"candidate {bad}: k_{axis} = {arr[bad]:g} N/m must be > 0; give positive stiffnesses")
            continue
        if np.any(arr < 0):
            bad = int(np.flatnonzero(arr < 0)[0])
            raise InputError(f"candidate {bad}: {name} = {arr[bad]:g} must be >= 0; give zero or positive values")
        if hasattr(unit, "parameter_set"):
            lo, hi = unit.parameter_set.command_range
            if np.any(arr > hi):
                warnings.warn(
                    f"{int(np.sum(arr > hi))} of {n} candidates command the {axis} dampers above the range "
                    f"{lo:g}-{hi:g} {unit.command_unit} of parameter set {unit.parameter_set.name!r}; the model extrapolates",
                    CommandRangeWarning, stacklevel=3,
                )
    return columns


def _element_columns(suspension: PlateSuspension, columns: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The structure's element values of the candidates (``"element.value"``), by the sharing rule."""
    springs, dampers, _ = _layout(suspension)
    out = {}
    for name, arr in columns.items():
        variable, axis = name.rsplit("_", 1)
        unit = getattr(suspension, axis)
        if variable == "k":
            out.update({f"{s.name}.k": s.share * arr for s in springs if s.axis == axis})
            continue
        # A damping coefficient is shared; an MR command or a model's level is each damper's own
        # (its share is in its force_scale).
        scaled = isinstance(unit, (Passive, Skyhook))
        out.update({f"{d.name}.{unit.level_variable}": d.share * arr if scaled else arr
                    for d in dampers if d.axis == axis})
    return out


def simulate_plate_batch(suspension: PlateSuspension, designs, base, duration=None, *, start=0.0,
                         substeps=None, weighting="Wd") -> PlateMetrics:
    """Metrics at the seat of many candidate designs of one plate suspension.

    Parameters
    ----------
    suspension : PlateSuspension
        Template: fixes the unit models, parameter sets, geometry (and the design variables
        not given in `designs`).
    designs : mapping of str to 1-D array
        ``{design_variable: values}`` per candidate, names from
        ``suspension.design_variables`` (e.g. ``{"k_x": ..., "c_x": ..., "k_y": ..., "c_y": ...}``).
    base : Record or (AxisMotion, AxisMotion)
        Cabin floor motion in x and y.
    duration : float, optional
        Simulated time [s]; default the rest of the record after `start`.
    start : float, default 0
        Start time within the record [s].
    substeps : int, optional
        Sub-steps per sample interval; default the element scheme's for the batch's fastest
        design (:func:`~platform_suspension.simulation.structure_run.simulate_structure_batch`).
    weighting : str, default "Wd"
        ISO 2631-1 weighting of the seat accelerations: the seat outputs' Wd (x and y, seated).

    Returns
    -------
    PlateMetrics
        Arrays of one value per candidate. All-linear designs (passive) by the exact
        discretisation with the weighting as recursive sections; the others by the compiled
        scheme in parallel, each the single run of :func:`simulate_plate` without its
        histories. The accelerations are weighted in the cabin's axes, the structure's
        outputs: :func:`simulate_plate` resolves them in the plate's, turned by the yaw (module
        docstring: within 3e-5 in a_w at the study's optima). ``rotation_rms`` is the yaw's RMS
        about the static equilibrium [rad] (the travel of the yaw output).

    Raises
    ------
    InputError
        Unknown design variable, unequal lengths, non-physical candidates, a weighting other
        than Wd.
    SimulationError
        A candidate diverged.
    """
    from .structure_run import simulate_structure_batch

    if weighting != "Wd":
        raise InputError(f"the plate's seat accelerations are weighted Wd (ISO 2631-1, seated, x and y), got "
                         f"weighting {weighting!r}; give weighting='Wd' or weight simulate_plate's histories")
    structure = plate_structure(suspension)
    columns = _element_columns(suspension, _candidate_columns(suspension, designs))
    record, _, _ = plate_record(base, start, duration)
    with_yaw = dataclasses.replace(structure, outputs=structure.outputs + (_YAW_OUTPUT,))
    with command_range_notices_silenced():  # _candidate_columns has warned once for the batch
        m = simulate_structure_batch(with_yaw, columns, record, duration, start_s=start, substeps=substeps)
    x, y = SEAT_OUTPUTS
    out = [np.ascontiguousarray(c) for c in (m.output(x), m.output(y), m.rms(x), m.rms(y), m.rms(_YAW_OUTPUT.name))]
    for c in out:
        c.setflags(write=False)
    return PlateMetrics(*out, weighting)
