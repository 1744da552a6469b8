"""Simulation of the 3-DOF plate platform: one run and a batch of candidates (the drivers).

The plate's mechanics as a platform of the one integrator are in :mod:`.plate_kernels`, the
results in :mod:`.plate_results`.

The plate (:mod:`~platform_suspension.models.plate`) is a planar rigid body with the
generalised coordinates ``q = (x_c, y_c, theta)``: centre-of-mass displacement in the cabin's
x and y directions [m] and yaw [rad]. In these coordinates the mass matrix is exactly
``diag(m, m, J_c)``, so the equations of motion (Newton-Euler) are

    m x_c'' = sum_i F_i a_ix,   m y_c'' = sum_i F_i a_iy,   J_c theta'' = sum_i F_i l_i(theta),

where unit i (a spring or a damper acting along the fixed cabin axis ``a_i``) pulls with
``F_i = -f_i`` and ``l_i = d delta_i / d theta`` is its lever arm: for ``d_i`` the attachment
point relative to the centre of mass and ``R d_i = (c d_x - s d_y, s d_x + c d_y)`` its
rotated position, an x unit has ``delta = x_c + (R d)_x - d_x - u`` and ``l = -(R d)_y``, a y
unit ``delta = y_c + (R d)_y - d_y - v`` and ``l = (R d)_x``. The kinematics keep the full
rotation R(theta) (no small-angle approximation). A spring's force is ``f = k_i delta_i``; a
damper's is the force of its model (its :class:`~platform_suspension.models.DamperModel`, the
same laws as the 1-DOF units) with its own relative displacement ``delta_i``, relative
velocity ``delta_i'`` and absolute velocity ``a_i . (r_c' + theta' J R d_i)`` of its
attachment point, which its local skyhook law uses (Eq. 5-7 per damper).

The scheme is the one integrator's (:mod:`~platform_suspension.simulation.integrator`), the
same code that integrates the 1-DOF units: Hermite-interpolated base motion; S sub-steps per
sample interval; classical RK4 on the mechanical state and the Bouc-Wen internal displacements;
the stiff hysteretic variables by the models' ``z_mid`` and ``z_end`` laws; each damper's
switching law evaluated at the start of a sub-step from its own point's motion and held, and
where a damper's law differs at the end of the sub-step the sub-step is redone with each such
damper switching at its own crossing; optional command delay (a delayed law keeps the fraction
of the sub-step at which it switched) and first-order lag. The springs' resultant is computed
from the layout's spring moments (exact for any layout; the cost does not grow with the
springs). With the centre of mass at the centre of a symmetric layout the moments cancel
exactly, theta stays 0 and each direction reproduces the 1-DOF unit (to rounding for passive
units; for switching laws to far better than the integration error, the plate's sub-steps being
also split where the other direction switches).

*Initial state.* The static equilibrium at rest relative to the base, solved by Newton's
method on the full nonlinear statics (the Bouc-Wen accumulator preloads ``k1 x0`` are constant
forces that shift, and with an offset centre of mass may turn, the plate); displacements and
rotation are reported about it.

*Evaluation point.* The seat reference point ``s``: its displacement relative to the cabin
floor in cabin axes, ``r_c + (R - 1) d_s - w``, and its absolute acceleration as the mean over
the sample interval centred on each sample, ``(v_s(t_k + T/2) - v_s(t_k - T/2)) / T`` with
``v_s = r_c' + theta' J R d_s`` (as the 1-DOF units: what an anti-aliased accelerometer
samples), resolved in the plate's (the seated operator's) axes, which turn with the plate by
theta.

References
----------
.. [1] The study, Eq. 1-26 (unit models), SPEC 7 (the 3-DOF variant).
.. [2] Hairer E., Norsett S.P., Wanner G. (1993). Solving Ordinary Differential Equations I,
   2nd ed., Springer (Runge-Kutta methods).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..errors import InputError, SimulationError
from ..models.plate import PLATE_AXES, PlateSuspension, attachment_jacobian, attachment_shares
from ..models.suspensions import SPRINGS_PER_UNIT, CommandRangeWarning
from . import kernels
from .compiled_cache import call_kernel
from .engine import damper_model_of, default_substeps, diverged_message, kernel_model
from .plate_kernels import M_SIZE, integrate_plate, integrate_plate_batch, static_equilibrium
from .plate_layout import (
    D_K, D_LEVEL, D_SIZE, OUT_ALPHA, OUT_COM_X, OUT_COM_Y, OUT_FIXED, OUT_OMEGA, OUT_SEAT_ACC_X, OUT_SEAT_ACC_Y,
    OUT_SEAT_X, OUT_SEAT_Y, OUT_THETA, P_ABSOLUTE_VELOCITY, P_COMMAND, P_DEFLECTION, P_FORCE,
    P_RELATIVE_VELOCITY, P_ROWS, S_SIZE, S_THETA, S_X, S_Y,
)
from .plate_results import PlateMetrics, PlateResult, SeatMotion

__all__ = ["PlateMetrics", "PlateResult", "SeatMotion", "plate_substeps", "simulate_plate", "simulate_plate_batch"]

# --------------------------------------------------------------------------- drivers

@dataclass(frozen=True)
class _Layout:
    """The plate's geometry and one suspension template packed for the kernels."""

    models: tuple
    flags: np.ndarray
    params: tuple
    mass: float
    inertia: float
    sp_axis: np.ndarray
    sp_d: np.ndarray
    sp_share: np.ndarray
    spring_moments: np.ndarray
    dm_axis: np.ndarray
    dm_d: np.ndarray
    dm_share: np.ndarray
    seat_d: np.ndarray
    delay: tuple[float, float]
    lag: np.ndarray


def layout_of(suspension: PlateSuspension) -> _Layout:
    if not isinstance(suspension, PlateSuspension):
        raise InputError(
            f"suspension must be a PlateSuspension, got {type(suspension).__name__}; "
            "build one with PlateSuspension(x=..., y=...)"
        )
    g = suspension.geometry
    units = [getattr(suspension, axis) for axis in PLATE_AXES]
    described = [kernel_model(u) for u in units]
    # Per axis: the damper's laws, its flags, and its parameter vector (one length for all
    # models), indexed by the axis in the kernels. Both axes in one form: built-in codes when
    # both are the package's models, else function values.
    models = tuple(d[0] for d in described)
    if not all(isinstance(m, int) for m in models):
        models = tuple(damper_model_of(u).laws for u in units)
    flags = np.array([[d[1], d[2]] for d in described], dtype=np.bool_)
    params = tuple(tuple(float(v) for v in d[3]) for d in described)
    com = np.array(g.com)

    def pack(attachments):
        axis = np.array([0 if u.axis == "x" else 1 for u in attachments], dtype=np.int64)
        d = np.ascontiguousarray(np.array([u.point for u in attachments], dtype=float).reshape(-1, 2) - com)
        return axis, d

    sp_axis, sp_d = pack(g.springs)
    dm_axis, dm_d = pack(g.dampers)
    sp_share = attachment_shares(g.springs, SPRINGS_PER_UNIT)
    moments = np.zeros((2, M_SIZE))
    for a in range(2):
        sel = sp_axis == a
        w, dx, dy = sp_share[sel], sp_d[sel, 0], sp_d[sel, 1]
        moments[a] = [w.sum(), (w * dx).sum(), (w * dy).sum(), (w * dx * dx).sum(), (w * dy * dy).sum(),
                      (w * dx * dy).sum()]
    return _Layout(
        models, flags, params, g.mass, g.yaw_inertia, sp_axis, sp_d, sp_share, moments, dm_axis, dm_d,
        suspension.damper_shares(), np.array(g.seat_point) - com,
        tuple(float(getattr(u, "delay", 0.0)) for u in units),
        np.array([float(getattr(u, "lag", 0.0)) for u in units]),
    )


def equilibrium(layout: _Layout, design: np.ndarray) -> np.ndarray:
    """Static equilibrium ``(x_c - u, y_c - v, theta)`` of a packed design [m, m, rad]."""
    return call_kernel(static_equilibrium, layout.models, design, layout.mass, layout.inertia, layout.params,
                              layout.spring_moments, layout.dm_axis, layout.dm_d, layout.dm_share)


def design_row(suspension: PlateSuspension) -> np.ndarray:
    row = np.empty(D_SIZE)
    for a, axis in enumerate(PLATE_AXES):
        unit = getattr(suspension, axis)
        row[2 * a + D_K] = unit.k
        row[2 * a + D_LEVEL] = unit.level
    return row


def plate_substeps(suspension: PlateSuspension, fs: float) -> int:
    """Integration sub-steps per sample interval used when none are given.

    The larger of the two directions' :func:`~platform_suspension.simulation.default_substeps`,
    each with the mass its dampers actually move: the plate's dampers of one direction act on
    the translation and on the yaw, and the fastest mode they drive has the rate of a 1-DOF
    unit of mass ``n_unit / lambda_max``, with ``lambda_max`` the largest eigenvalue of
    ``M^-1 sum_i share_i g_i g_i^T`` over that direction's dampers. Independent of the design
    variables, like the 1-DOF rule.

    Parameters
    ----------
    suspension : PlateSuspension
    fs : float
        Sampling rate of the base motion [1/s].

    Returns
    -------
    int
    """
    g = suspension.geometry
    shares = suspension.damper_shares()
    rows = attachment_jacobian(g.dampers, g.com)
    m_inv_sqrt = 1.0 / np.sqrt([g.mass, g.mass, g.yaw_inertia])
    n = 1
    for axis in PLATE_AXES:
        unit = getattr(suspension, axis)
        sel = np.array([u.axis == axis for u in g.dampers])
        gs = rows[sel] * m_inv_sqrt
        lam = float(np.linalg.eigvalsh(gs.T @ (shares[sel][:, None] * gs))[-1])
        n = max(n, default_substeps(unit, getattr(unit, "n_dampers", 1) / lam, fs))
    return n


def _check_substeps(substeps, suspension, fs) -> int:
    if substeps is None:
        return plate_substeps(suspension, fs)
    if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)) or substeps < 1:
        raise InputError(f"substeps must be a whole number >= 1, got {substeps!r}")
    return int(substeps)


def base_motion(base, start, duration):
    """Window the x and y cabin motion; returns (base array (4, n), fs, t0)."""
    if hasattr(base, "axis") and hasattr(base, "accelerations"):
        motions = (base.axis("x"), base.axis("y"))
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
    fs = float(motions[0].fs)
    if float(motions[1].fs) != fs or motions[0].n_samples != motions[1].n_samples:
        raise InputError("the x and y motions must share one sampling rate and length; take both from one record")
    try:
        start = float(start)
        duration = None if duration is None else float(duration)
    except (TypeError, ValueError):
        raise InputError(f"start and duration must be numbers of seconds, got {start!r}, {duration!r}") from None
    windows = [m.window(start, duration) for m in motions]
    arr = np.ascontiguousarray(np.stack([windows[0].displacement, windows[0].velocity,
                                         windows[1].displacement, windows[1].velocity]), dtype=float)
    if arr.shape[1] < 2:
        raise InputError(f"the simulated window has {arr.shape[1]} sample(s); give a duration of at least 2 samples")
    return arr, fs, round(start * fs) / fs


def _delay_steps(layout: _Layout, fs: float, substeps: int) -> np.ndarray:
    # Applied in whole sub-steps, as for the 1-DOF units.
    return np.array([int(round(d * fs * substeps)) for d in layout.delay], dtype=np.int64)


def simulate_plate(suspension: PlateSuspension, base, duration=None, *, start=0.0, substeps=None) -> PlateResult:
    """Simulate the 3-DOF plate on the x and y motion of a cabin record.

    Integrates the planar rigid-body equations (module docstring) with the unit models of the
    study (Eq. 1-26) at every spring and damper, from the static equilibrium.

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
    layout = layout_of(suspension)
    arr, fs, t0 = base_motion(base, start, duration)
    substeps = _check_substeps(substeps, suspension, fs)
    n = arr.shape[1]
    nd = layout.dm_axis.size
    hist = np.empty((OUT_FIXED + P_ROWS * nd, n))
    acc = np.empty((2, n))
    sums = np.empty(S_SIZE)
    design = design_row(suspension)
    status, index = call_kernel(
        integrate_plate,
        layout.models, layout.flags, design, layout.mass, layout.inertia, layout.params, layout.spring_moments,
        layout.dm_axis, layout.dm_d, layout.dm_share, layout.seat_d, arr, fs, substeps,
        _delay_steps(layout, fs, substeps), layout.lag, True, hist, acc, sums,
    )
    if status != kernels.STATUS_OK:
        raise SimulationError(diverged_message(suspension.label(), t0 + index / fs, substeps))
    eq = equilibrium(layout, design)
    hist.setflags(write=False)
    per_damper = hist[OUT_FIXED:].reshape(nd, P_ROWS, n)
    base_disp = arr[[0, 2]]
    for a in (base_disp, eq):
        a.setflags(write=False)
    time = t0 + np.arange(n) / fs
    time.setflags(write=False)
    return PlateResult(
        time=time,
        seat_relative_displacement=hist[[OUT_SEAT_X, OUT_SEAT_Y]],
        seat_acceleration=hist[[OUT_SEAT_ACC_X, OUT_SEAT_ACC_Y]],
        rotation=hist[OUT_THETA], yaw_rate=hist[OUT_OMEGA], yaw_acceleration=hist[OUT_ALPHA],
        com_displacement=hist[[OUT_COM_X, OUT_COM_Y]],
        damper_force=per_damper[:, P_FORCE], damper_deflection=per_damper[:, P_DEFLECTION],
        damper_relative_velocity=per_damper[:, P_RELATIVE_VELOCITY],
        damper_absolute_velocity=per_damper[:, P_ABSOLUTE_VELOCITY],
        damper_command=per_damper[:, P_COMMAND],
        base_displacement=base_disp, fs=fs, suspension=suspension, static_equilibrium=eq, substeps=substeps,
    )


#: Rows of candidates a batch integrates at a time (their accelerations stay below ~16 MB).
_BLOCK_BYTES = 16e6


def _candidate_rows(suspension: PlateSuspension, designs: Mapping) -> np.ndarray:
    allowed = suspension.design_variables
    if not isinstance(designs, Mapping) or not designs:
        raise InputError(f"designs must map design variable names to arrays, e.g. {{'{allowed[0]}': [...]}}")
    n = None
    columns = {}
    for name, values in designs.items():
        if name not in allowed:
            raise InputError(f"PlateSuspension has no design variable {name!r}; its design variables are {', '.join(allowed)}")
        try:
            arr = np.asarray(values, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"design variable {name!r} must be an array of numbers") from None
        if arr.ndim != 1 or arr.size == 0 or (n is not None and arr.size != n):
            raise InputError(f"design variable {name!r} must be a 1-D array of one value per candidate, got shape {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise InputError(f"candidate {int(np.flatnonzero(~np.isfinite(arr))[0])}: {name} is not finite; give finite values")
        n = arr.size
        columns[name] = arr
    rows = np.tile(design_row(suspension), (n, 1))
    for name, arr in columns.items():
        base_name, axis = name.rsplit("_", 1)
        a = 0 if axis == "x" else 1
        rows[:, 2 * a + (D_K if base_name == "k" else D_LEVEL)] = arr
    for a, axis in enumerate(PLATE_AXES):
        unit = getattr(suspension, axis)
        k, level = rows[:, 2 * a + D_K], rows[:, 2 * a + D_LEVEL]
        level_name = f"{unit.design_variables[1]}_{axis}"
        if np.any(k <= 0):
            bad = int(np.flatnonzero(k <= 0)[0])
            raise InputError(f"candidate {bad}: k_{axis} = {k[bad]:g} N/m must be > 0; give positive stiffnesses")
        if np.any(level < 0):
            bad = int(np.flatnonzero(level < 0)[0])
            raise InputError(f"candidate {bad}: {level_name} = {level[bad]:g} must be >= 0; give zero or positive values")
        if hasattr(unit, "parameter_set"):
            lo, hi = unit.parameter_set.command_range
            if np.any(level > hi):
                warnings.warn(
                    f"{int(np.sum(level > hi))} of {n} candidates command the {axis} dampers above the range "
                    f"{lo:g}-{hi:g} {unit.command_unit} of parameter set {unit.parameter_set.name!r}; the model extrapolates",
                    CommandRangeWarning, stacklevel=3,
                )
    return rows


def simulate_plate_batch(suspension: PlateSuspension, designs, base, duration=None, *, start=0.0,
                         substeps=None, weighting="Wd") -> PlateMetrics:
    """Metrics at the seat of many candidate designs of one plate suspension, in parallel.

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
        Sub-steps per sample interval; default :func:`plate_substeps` (independent of the
        design variables).
    weighting : str, default "Wd"
        ISO 2631-1 weighting of the seat accelerations.

    Returns
    -------
    PlateMetrics
        Arrays of one value per candidate, bit-identical to
        ``simulate_plate(...).metrics(weighting)`` of the same design.

    Raises
    ------
    InputError
        Unknown design variable, unequal lengths, non-physical candidates.
    SimulationError
        A candidate diverged.
    """
    from ..iso2631 import weighted_rms

    layout = layout_of(suspension)
    rows = _candidate_rows(suspension, designs)
    arr, fs, t0 = base_motion(base, start, duration)
    substeps = _check_substeps(substeps, suspension, fs)
    delay_steps = _delay_steps(layout, fs, substeps)
    n_cand, n = rows.shape[0], arr.shape[1]
    block = int(max(1, min(n_cand, _BLOCK_BYTES // (16 * n))))
    acc = np.empty((block, 2, n))
    sums = np.empty((block, S_SIZE))
    status = np.empty(block, dtype=np.int64)
    index = np.empty(block, dtype=np.int64)
    a_w = np.empty((n_cand, 2))
    rms = np.empty((n_cand, S_SIZE))
    for i0 in range(0, n_cand, block):
        i1 = min(n_cand, i0 + block)
        m = i1 - i0
        call_kernel(
            integrate_plate_batch,
            *layout.models, layout.flags, rows[i0:i1], layout.mass, layout.inertia, *layout.params,
            layout.spring_moments,
            layout.dm_axis, layout.dm_d, layout.dm_share, layout.seat_d, arr, fs, substeps,
            delay_steps, layout.lag, acc[:m], sums[:m], status[:m], index[:m],
        )
        failed = np.flatnonzero(status[:m] != kernels.STATUS_OK)
        if failed.size:
            j = int(failed[0])
            values = ", ".join(f"{k}={v:g}" for k, v in zip(suspension.design_variables, rows[i0 + j]))
            raise SimulationError(f"candidate {i0 + j}: " + diverged_message(f"Plate({values})", t0 + index[j] / fs, substeps))
        a_w[i0:i1] = weighted_rms(acc[:m], fs, weighting, axis=-1)
        rms[i0:i1] = np.sqrt(sums[:m] / n)
    out = [np.ascontiguousarray(c) for c in (a_w[:, 0], a_w[:, 1], rms[:, S_X], rms[:, S_Y], rms[:, S_THETA])]
    for c in out:
        c.setflags(write=False)
    return PlateMetrics(*out, weighting)
