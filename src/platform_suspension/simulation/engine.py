"""Simulation of platform units: one design with full histories, or a batch of candidates.

A unit (SPEC 2: the mass m on four springs of stiffness k and its damper(s), Eq. 1-26) is a
platform of one coordinate (:func:`unit_structure`), so :func:`simulate` and
:func:`simulate_batch` run it on the one element scheme (:mod:`.scheme`, driven by the base
acceleration), and a batch of passive designs by its exact discretisation (:mod:`.linear`).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from typing import Mapping

import numpy as np

from .._validate import design_columns, substep_count
from ..errors import InputError, SimulationError
from ..models import SPRINGS_PER_UNIT, SUSPENSION_TYPES, DamperModel
from ..models.suspensions import CommandRangeWarning, command_range_notices_silenced
from . import structure_run
from .results import BatchMetrics, SimulationResult, StrokeResponse
from .structure import Element, Output, Structure
from .structure_run import (INTEGRATION_RATE, MAX_STEP_RATE_PRODUCT, DesignDiverged, batch_on_base, diverged_message,
                             imposed_motion_run, run_on_base)

__all__ = ["INTEGRATION_RATE", "MAX_STEP_RATE_PRODUCT", "damper_element", "damper_model_of", "default_substeps",
           "damper_test_structure", "simulate", "simulate_batch", "stroke_response", "unit_structure"]

#: The record axes a unit's output may be judged in, by the weighting asked for.
_WEIGHTING_AXES = {"Wd": "x", "Wk": "z"}


def damper_model_of(suspension) -> DamperModel:
    """The :class:`DamperModel` of a suspension design, checked.

    Raises
    ------
    InputError
        `suspension` is not a suspension design.
    """
    model = getattr(suspension, "damper_model", None)
    if not isinstance(model, DamperModel) or not hasattr(suspension, "parameter_vector"):
        raise InputError(
            f"suspension must be a Passive, Skyhook, MRBoucWen, MRLuGre or DamperSuspension model, got "
            f"{type(suspension).__name__}; build one from platform_suspension.models"
        )
    return model


def _mass(mass) -> float:
    try:
        value = float(mass)
    except (TypeError, ValueError):
        raise InputError(f"mass must be a number in kg, got {mass!r}") from None
    if not math.isfinite(value) or value <= 0.0:
        raise InputError(f"mass must be > 0 kg, got {mass!r}; give the platform mass (e.g. 220 kg in x, 170 kg in y)")
    return value


def damper_element(suspension, row: Mapping[str, float], name: str = "damper", count: int | None = None,
                   share: float = 1.0) -> Element:
    """The damper(s) of a suspension design as one element along `row` (the inverse of
    :meth:`Element.suspension`): its model, level, parameters and command dynamics.

    Parameters
    ----------
    suspension : Passive, Skyhook, MRBoucWen, MRLuGre or DamperSuspension
    row : Mapping[str, float]
        The relative coordinate the damper acts along.
    name : str
        The element's name.
    count : int, optional
        Identical dampers of the element; default the design's ``n_dampers``.
    share : float, default 1
        The share of the design's damper each of them carries [-] (its c or c_sky, an MR damper's
        force-size factor, a force factor on a model written outside the package).
    """
    damper_model_of(suspension)
    model = next((key for key, cls in SUSPENSION_TYPES.items() if type(suspension) is cls), None)
    values = {f.name: getattr(suspension, f.name) for f in dataclasses.fields(suspension)
              if f.name not in ("k", "n_dampers", "model") and getattr(suspension, f.name) is not None}
    if values.get("delay") == 0.0:
        del values["delay"]
    if share != 1.0:
        if model is None:
            values["force_scale"] = share
        elif model in ("passive", "skyhook"):
            values[suspension.level_variable] = share * suspension.level
        else:
            values["force_scale"] = share * suspension.scale
    return Element(name, "damper", row, {"model": suspension.model if model is None else model, **values},
                   count=int(suspension.n_dampers if count is None else count))


def unit_structure(suspension, mass, axis: str = "x", weighting: str | None = None) -> Structure:
    """A unit as a platform: the coordinate ``platform`` on its four springs and its damper(s)
    between it and the base axis `axis`; one output, the platform's absolute acceleration.

    Parameters
    ----------
    suspension : Passive, Skyhook, MRBoucWen, MRLuGre or DamperSuspension
    mass : float
        Platform mass [kg].
    axis : str
        The record axis the base moves in.
    weighting : str, optional
        The output's ISO 2631-1 weighting; default its axis's.

    References
    ----------
    .. [1] The study, Eq. 1-2 (the unit), SPEC 2.
    """
    row = {"platform": 1.0, axis: -1.0}
    springs = Element("springs", "spring", row, {"k": float(suspension.k)}, count=SPRINGS_PER_UNIT)
    output = Output("platform", {"platform": 1.0}, axis, weighting=weighting or "")
    with command_range_notices_silenced():  # the design warned of its command when it was made
        return Structure(suspension.label(), ("platform",), [[_mass(mass)]], (axis,),
                         (springs, damper_element(suspension, row)), (output,))


def default_substeps(suspension, mass: float, fs: float, level=None) -> int:
    """Integration sub-steps per sample interval used when none are given.

    Those of the unit as a platform (:func:`.structure_run.default_substeps`): at least
    :data:`INTEGRATION_RATE` / fs, enough that the sub-step times the unit's fastest rate (its
    natural frequency, its damping rate c / m, the damper model's own rate at the top of its
    command range) is at most :data:`MAX_STEP_RATE_PRODUCT`; even.

    Parameters
    ----------
    suspension : Passive, Skyhook, MRBoucWen, MRLuGre or DamperSuspension
        The model (its design variables enter through its rates).
    mass : float
        Platform mass [kg].
    fs : float
        Sampling rate of the base motion [1/s].
    level : float or array_like, optional
        Damper level(s) instead of the design's (a batch's candidates: the largest).
    """
    damper_model_of(suspension)
    with command_range_notices_silenced():  # a level's range is the caller's to warn of
        if level is not None:
            top = float(np.max(np.asarray(level, dtype=float)))
            suspension = suspension.replace(**{suspension.level_variable: top})
        return _structure_substeps(unit_structure(suspension, mass), fs)


def _structure_substeps(structure: Structure, fs: float) -> int:
    """:func:`.structure_run.default_substeps` of a unit's structure, its design's command range
    not warned of again (the design warned when it was made, the caller of a level's)."""
    with command_range_notices_silenced():
        return structure_run.default_substeps(structure, float(fs))


def _substeps(substeps, suspension, mass, fs, level=None) -> int:
    return default_substeps(suspension, mass, fs, level) if substeps is None else substep_count(substeps)


def _base_window(base, start, duration):
    for attr in ("fs", "displacement", "velocity", "window"):
        if not hasattr(base, attr):
            raise InputError(
                f"base must be the motion of one axis (an AxisMotion), got {type(base).__name__}; "
                f"pass e.g. record.axis('x')"
            )
    if duration is not None:
        try:
            duration = float(duration)
        except (TypeError, ValueError):
            raise InputError(f"duration must be a number of seconds, got {duration!r}") from None
    try:
        start = float(start)
    except (TypeError, ValueError):
        raise InputError(f"start must be a number of seconds, got {start!r}") from None
    window = base.window(start, duration)
    if window.acceleration.size < 2:
        raise InputError(f"the simulated window has {window.acceleration.size} sample(s); give a duration of at "
                         "least 2 samples")
    return window, float(base.fs), round(start * base.fs) / base.fs


def _axis(base) -> str:
    return base.name if base.name in ("x", "y", "z") else "x"


def simulate(suspension, mass, base, duration=None, *, start=0.0, substeps=None) -> SimulationResult:
    """Simulate one platform unit on one axis of a base motion record.

    Integrates the unit's equation of motion (Eq. 1-2, 3-7, 8-15 or 16-26 depending on the
    model) from its static equilibrium, relative to the base and driven by its acceleration,
    with the element scheme (:mod:`~platform_suspension.simulation.scheme`).

    Parameters
    ----------
    suspension : Passive, Skyhook, MRBoucWen, MRLuGre or DamperSuspension
        The suspension design.
    mass : float
        Platform mass [kg] (the study: 220 kg in x, 170 kg in y).
    base : AxisMotion
        Base motion, e.g. ``record.axis("x")``.
    duration : float, optional
        Simulated time [s]; default the rest of the record after `start`. Longer than the
        record is an error.
    start : float, default 0
        Start time within the record [s].
    substeps : int, optional
        Integration sub-steps per sample interval; default :func:`default_substeps`.

    Returns
    -------
    SimulationResult
        Histories at the record's sampling rate; relative displacement about the static
        equilibrium.

    Raises
    ------
    InputError
        Bad mass, base, window or substeps.
    SimulationError
        The integration diverged (the message names the design and what to change).

    References
    ----------
    .. [1] The study, Eq. 1-26.
    """
    model = damper_model_of(suspension)
    mass = _mass(mass)
    window, fs, t0 = _base_window(base, start, duration)
    structure = unit_structure(suspension, mass, _axis(base))
    substeps = _structure_substeps(structure, fs) if substeps is None else substep_count(substeps)
    run = run_on_base(structure, window.acceleration, window.velocity[:1], fs, start_s=t0, substeps=substeps)
    r = run.relative_coordinates[0]
    rd = run.relative_velocities[0]
    command = run.element_command[0] if run.scheme_elements else np.zeros_like(r)
    base_u = np.array(window.displacement, dtype=float)
    p = np.array(suspension.parameter_vector(), dtype=float)
    histories = dict(displacement=base_u + r, velocity=run.base_velocity[0] + rd, relative_displacement=r,
                     relative_velocity=rd, acceleration=run.output_acceleration[0], damper_force=run.force("damper"),
                     command=command, base_displacement=base_u, time=run.time)
    for h in histories.values():
        h.setflags(write=False)
    return SimulationResult(fs=fs, suspension=suspension, mass=mass, substeps=substeps,
                            static_offset=float(model.static_offset(tuple(p), float(suspension.total_stiffness))),
                            **histories)


def simulate_batch(suspension, designs, mass, base, duration=None, *, start=0.0, substeps=None,
                   weighting="Wd") -> BatchMetrics:
    """The study's metrics of many candidate designs of one suspension, in parallel.

    Parameters
    ----------
    suspension : Passive, Skyhook, MRBoucWen, MRLuGre or DamperSuspension
        Template: fixes the model, parameter set, force-size factor, command lag and delay
        (and the values of design variables not given in `designs`).
    designs : mapping of str to 1-D array
        ``{design_variable: values}`` overriding the template's fields per candidate, all of
        one length n; names from ``suspension.design_variables`` (e.g. ``{"k": ..., "c": ...}``).
    mass : float
        Platform mass [kg].
    base : AxisMotion
        Base motion, e.g. ``record.axis("x")``.
    duration : float, optional
        Simulated time [s]; default the rest of the record after `start`.
    start : float, default 0
        Start time within the record [s].
    substeps : int, optional
        Integration sub-steps per sample interval; default :func:`default_substeps` with the
        largest damping rate of the candidates (the model's default whenever that needs no more).
    weighting : str, default "Wd"
        ISO 2631-1 weighting of the acceleration for f_acc.

    Returns
    -------
    BatchMetrics
        f_acc (Eq. 28), f_disp (Eq. 29) and the peak relative displacement of each candidate,
        reproducible run to run. An MR or skyhook candidate's equal those of
        ``simulate(...).metrics(weighting)`` of the same design to the scheme's rounding; a
        passive candidate runs by its exact discretisation with the weighting as a recursive
        filter (:mod:`.linear`), within the RK4 run's own error and the recursive weighting's
        (about 1e-5) of it.

    Raises
    ------
    InputError
        Unknown design variable, arrays of unequal length, a non-physical candidate
        (stiffness <= 0, negative damping or command), or a bad mass, base or window.
    SimulationError
        A candidate diverged (the message names it).

    Warns
    -----
    CommandRangeWarning
        Candidates command the damper above its parameter set's identified range.

    Notes
    -----
    The unit as a platform (:func:`unit_structure`) in a batch of the element scheme
    (:func:`.structure_run.batch_on_base`): the candidates run in parallel on numba's number of threads
    in blocks, their weighted RMS taken block by block; the RMS relative displacement is
    accumulated inside the kernel.

    References
    ----------
    .. [1] The study, Eq. 27-29.
    """
    damper_model_of(suspension)
    mass = _mass(mass)
    arrays, n_cand = design_columns(designs, suspension.design_variables, type(suspension).__name__)
    window, fs, t0 = _base_window(base, start, duration)
    level_name = suspension.level_variable
    k = arrays.get("k", np.full(n_cand, float(suspension.k)))
    level = arrays.get(level_name, np.full(n_cand, float(getattr(suspension, level_name))))
    substeps = _substeps(substeps, suspension, mass, fs, level)
    if np.any(k <= 0):
        bad = int(np.flatnonzero(k <= 0)[0])
        raise InputError(f"candidate {bad}: stiffness k = {k[bad]:g} N/m must be > 0; give positive stiffnesses")
    if np.any(level < 0):
        bad = int(np.flatnonzero(level < 0)[0])
        raise InputError(f"candidate {bad}: {level_name} = {level[bad]:g} must be >= 0; give zero or positive values")
    if hasattr(suspension, "parameter_set"):
        pset = suspension.parameter_set
        lo, hi = pset.command_range
        above = level > hi
        if np.any(above):
            top = float(level.max())
            warnings.warn(
                f"{int(above.sum())} of {n_cand} candidates command the damper above the range {lo:g}-{hi:g} "
                f"{pset.command_unit} of parameter set {pset.name!r}, by up to {top - hi:g} {pset.command_unit} "
                f"({100 * (top - hi) / hi:.1f} %); the model extrapolates",
                CommandRangeWarning,
                stacklevel=2,
            )
    if weighting not in _WEIGHTING_AXES.values() and weighting not in _WEIGHTING_AXES:
        raise InputError(f"weighting {weighting!r} does not apply to a unit's acceleration; give "
                         f"{' or '.join(_WEIGHTING_AXES)}")
    structure = unit_structure(suspension, mass, _axis(base), weighting)
    columns = {"springs.k": k, f"damper.{level_name}": level}
    try:
        with command_range_notices_silenced():  # warned above, once for the batch
            m = batch_on_base(structure, columns, window.acceleration, window.velocity[:1], fs, start_s=t0,
                              substeps=substeps)
    except DesignDiverged as exc:
        i = exc.design
        label = _candidate_label(suspension, level_name, k[i], level[i])
        raise SimulationError(f"candidate {i}: " + diverged_message(label, exc.time_s, exc.substeps)) from None
    a_w, r_rms, r_peak = m.weighted_rms_acceleration[0].copy(), m.rms("springs").copy(), m.peak("springs").copy()
    for arr in (a_w, r_rms, r_peak):
        arr.setflags(write=False)
    return BatchMetrics(weighted_rms_acceleration=a_w, rms_relative_displacement=r_rms, n_candidates=n_cand,
                        peak_relative_displacement=r_peak)


def _candidate_label(suspension, level_name: str, k: float, level: float) -> str:
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return suspension.replace(**{"k": float(k), level_name: float(level)}).label()
    except InputError:
        return f"{type(suspension).__name__}(k={k:g}, {level_name}={level:g})"


def damper_test_structure(damper, command: float):
    """One damper between a rod and a fixed base as a platform (its stroke the coordinate), at
    `command` (:func:`damper_element` of the design at that level; a test runs it without lag
    or delay)."""
    row = {"stroke": 1.0, "x": -1.0}
    with command_range_notices_silenced():  # the test's command is the caller's to warn of
        element = damper_element(damper.replace(**{damper.level_variable: command}), row, count=1)
    return Structure("damper test", ("stroke",), [[1.0]], ("x",), (element,), (Output("rod", {"stroke": 1.0}, "x"),))


def stroke_response(damper, displacement, velocity, fs, *, command=None, substeps=None) -> StrokeResponse:
    """Force of one MR damper driven through an imposed relative motion at a constant command.

    The damper characterisation test: the damper's internal states start at rest and follow
    the imposed stroke (e.g. a sinusoid), integrated by the element scheme's imposed-motion
    path (:func:`~platform_suspension.simulation.structure_run.imposed_motion_run`: the same
    Runge-Kutta stages and stiff-state laws as :func:`simulate`, the stroke linear between
    samples); the command is held from the start (no lag, no delay).

    Parameters
    ----------
    damper : MRBoucWen or MRLuGre
        The damper (parameter set, force-size factor); its `command` is the default command.
    displacement, velocity : array_like
        Imposed relative displacement [m] and its derivative [m/s] at the samples.
    fs : float
        Sampling rate [1/s].
    command : float, optional
        Constant command [V or A]; default ``damper.command``.
    substeps : int, optional
        Sub-steps per sample interval; default enough for an integration rate of 20 kHz.

    Returns
    -------
    StrokeResponse
        Force of ONE damper [N] and its internal variable.

    References
    ----------
    .. [1] Spencer et al. (1997), Figs. 5-7 (characterisation at 2.5 Hz, 1.5 cm).
    """
    model = damper_model_of(damper)
    if model.level != "command":
        raise InputError(f"stroke_response needs an MR damper model (MRBoucWen or MRLuGre), got {type(damper).__name__}")
    r = np.array(displacement, dtype=float, order="C", copy=True)
    rd = np.array(velocity, dtype=float, order="C", copy=True)
    if r.ndim != 1 or r.shape != rd.shape or r.size < 2:
        raise InputError("displacement and velocity must be 1-D arrays of equal length (at least 2 samples)")
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(rd))):
        raise InputError("displacement and velocity must be finite")
    fs = float(fs)
    if not math.isfinite(fs) or fs <= 0:
        raise InputError(f"sampling rate must be > 0, got {fs!r}")
    cmd = float(damper.command if command is None else command)
    if not math.isfinite(cmd) or cmd < 0:
        raise InputError(f"command must be >= 0, got {cmd!r}")
    if substeps is None:
        substeps = max(1, math.ceil(20000.0 / fs - 1e-9))
    substeps = _substeps(substeps, damper, 1.0, fs)
    force, z, _ = imposed_motion_run(damper_test_structure(damper, cmd), r[np.newaxis], rd[np.newaxis], fs, substeps)
    force, z = force[0], z[0]
    return StrokeResponse(time=np.arange(r.size) / fs, displacement=r, velocity=rd, force=force, internal=z,
                          command=cmd)
