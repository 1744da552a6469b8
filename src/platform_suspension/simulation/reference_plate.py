"""Reference simulation of the 3-DOF plate with SciPy's adaptive ODE solvers (tests, benchmarks).

An independent implementation of the plate of :mod:`~platform_suspension.simulation.plate`
with the exact rotation: the state ``(x_c, y_c, theta, x_c', y_c', theta', y_i, z_i)`` is
integrated by :func:`scipy.integrate.solve_ivp` (LSODA by default) with the right-hand side
written out in NumPy: kinematics with rotation matrices ``R(theta)`` (the element scheme's
plate is linearised in the yaw), every spring and damper one by one, the hysteretic variables
z as ordinary states of the stiff solver (the compiled scheme updates them implicitly per
stage), and every damper's skyhook law evaluated continuously inside the right-hand side, so
that the solver's error control locates each switch (the compiled scheme holds a law over a
sub-step and locates its switches by interpolation). Only the damper force laws are shared
with the compiled code (the damper models of :mod:`platform_suspension.models`: one definition
of each physical model), and the sharing rule of the plate's springs and dampers
(:func:`~platform_suspension.models.plate.attachment_shares`).

The base motion is the cubic Hermite interpolant of the record's displacements and velocities
(the compiled scheme is driven by the first-order hold of its accelerations); the run starts at
the static equilibrium, solved here on this module's own statics; the outputs are defined as
the compiled run's (displacements about the equilibrium, seat acceleration as its mean over
the sample interval centred on each sample, resolved in the plate's axes).

A continuously evaluated on-off law has sliding motions (it switches infinitely often about
``x' - u' = 0``), on which an adaptive solver stalls; an evaluation budget turns a stall into
a :class:`~platform_suspension.errors.SimulationError`. It is slow (seconds per simulated
second): use it to check the compiled scheme, not to optimise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import InputError, SimulationError
from ..models.plate import PLATE_AXES, PlateSuspension, attachment_shares
from ..models.suspensions import SPRINGS_PER_UNIT
from .plate import plate_record
from .plate_results import PlateResult

_J = np.array([[0.0, -1.0], [1.0, 0.0]])  # J d: d turned by +90 degrees


def _rotation(theta: float) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


class _BudgetExceeded(Exception):
    pass


@dataclass(frozen=True)
class _Layout:
    """The plate and one design as the right-hand side reads them.

    Springs and dampers: axis (0 x, 1 y), attachment point relative to the centre of mass
    (n, 2) [m], share of the direction's 1-DOF element; per direction (x, y): the unit's spring
    stiffness k [N/m], damping level (c, c_sky [N s/m] or command [V or A]), damper parameter
    vector, command lag [s] and delay [s].
    """

    mass: float
    inertia: float
    seat_d: np.ndarray
    sp_axis: np.ndarray
    sp_d: np.ndarray
    sp_share: np.ndarray
    dm_axis: np.ndarray
    dm_d: np.ndarray
    dm_share: np.ndarray
    k: np.ndarray
    level: np.ndarray
    params: tuple
    lag: np.ndarray
    delay: tuple


def _layout(suspension: PlateSuspension) -> _Layout:
    if not isinstance(suspension, PlateSuspension):
        raise InputError(f"suspension must be a PlateSuspension, got {type(suspension).__name__}; "
                         "build one with PlateSuspension(x=..., y=...)")
    g = suspension.geometry
    com = np.array(g.com)
    units = [getattr(suspension, axis) for axis in PLATE_AXES]

    def pack(attachments):
        axis = np.array([0 if u.axis == "x" else 1 for u in attachments], dtype=np.int64)
        return axis, np.array([u.point for u in attachments], dtype=float).reshape(-1, 2) - com

    sp_axis, sp_d = pack(g.springs)
    dm_axis, dm_d = pack(g.dampers)
    return _Layout(
        g.mass, g.yaw_inertia, np.array(g.seat_point) - com, sp_axis, sp_d,
        attachment_shares(g.springs, SPRINGS_PER_UNIT), dm_axis, dm_d, suspension.damper_shares(),
        np.array([u.k for u in units]), np.array([u.level for u in units]),
        tuple(tuple(float(v) for v in u.parameter_vector()) for u in units),
        np.array([u.lag for u in units]), tuple(float(u.delay) for u in units))


class _PlateODE:
    """Right-hand side of the plate's equations of motion."""

    def __init__(self, suspension: PlateSuspension, base: np.ndarray, fs: float):
        layout = _layout(suspension)
        if any(d > 0 for d in layout.delay):
            raise InputError("the reference simulation has no pure command delay; set delay to 0 (a command_lag is "
                             "modelled)")
        self.layout = layout
        # Each direction's damper model: the definition the compiled scheme reads.
        self.dampers = [getattr(suspension, axis).damper_model for axis in PLATE_AXES]
        self.levels = np.array([layout.level[a] if self.dampers[a].level == "command" else 1.0 for a in range(2)])
        self.switching = np.array([d.switching for d in self.dampers])
        axes = np.eye(2)
        self.sp_axes = axes[layout.sp_axis]
        self.dm_axes = axes[layout.dm_axis]
        self.sp_k = layout.sp_share * layout.k[layout.sp_axis]
        self.fs = fs
        self.disp = np.ascontiguousarray(base[[0, 2]].T)  # (n, 2): u, v
        self.vel = np.ascontiguousarray(base[[1, 3]].T)   # (n, 2): u', v'
        self.nd = layout.dm_axis.size
        self.sp_rows = np.arange(layout.sp_axis.size)
        self.dm_rows = np.arange(self.nd)
        # Command lag: one first-order state per damper, I' = (target - I) / tau (0: none).
        self.tau = layout.lag[layout.dm_axis]
        self.lagged = np.flatnonzero(self.tau > 0.0)

    def base(self, t):
        """Cabin floor displacement (u, v) and velocity at `t`: the cubic Hermite interpolant of
        the samples' displacements and velocities, and its derivative."""
        s = t * self.fs
        k = min(max(int(s), 0), self.disp.shape[0] - 2)
        x = s - k
        h = 1.0 / self.fs
        p0, p1, m0, m1 = self.disp[k], self.disp[k + 1], self.vel[k], self.vel[k + 1]
        x2, x3 = x * x, x * x * x
        w = (2 * x3 - 3 * x2 + 1) * p0 + (x3 - 2 * x2 + x) * h * m0 + (3 * x2 - 2 * x3) * p1 + (x3 - x2) * h * m1
        wd = (6 * x2 - 6 * x) / h * (p0 - p1) + (3 * x2 - 4 * x + 1) * m0 + (3 * x2 - 2 * x) * m1
        return w, wd

    @staticmethod
    def kinematics(d, axis, rows, state, w, wd):
        """Deflection, relative velocity, absolute velocity along the axis, lever arm of units at `d`."""
        rc, th, vc, om = state[0:2], state[2], state[3:5], state[5]
        Rd = d @ _rotation(th).T
        JRd = Rd @ _J.T
        v_point = (vc + om * JRd)[rows, axis]
        return (rc + Rd - d - w)[rows, axis], v_point - wd[axis], v_point, JRd[rows, axis]

    def commands(self, rd, v_point, lag_states=None):
        """Each damper's target and applied command: its level (skyhook: 1) where its own law
        ``v_abs (v_abs - w') > 0`` holds; the applied one is the lag state where there is a lag."""
        L = self.layout
        on = (v_point * rd > 0.0) & self.switching[L.dm_axis]
        target = on * self.levels[L.dm_axis]
        applied = target.copy()
        if lag_states is not None and self.lagged.size:
            applied[self.lagged] = lag_states
        return target, applied

    def evaluate(self, t, state, base=None):
        """Accelerations, theta'', y', z', damper forces and commands at `t` (or on `base`)."""
        L = self.layout
        nd = self.nd
        yint, z = state[6:6 + nd], state[6 + nd:6 + 2 * nd]
        w, wd = self.base(t) if base is None else base
        # Springs: f = k delta along the fixed axis, applied at the attachment point.
        delta, _, _, lever = self.kinematics(L.sp_d, L.sp_axis, self.sp_rows, state, w, wd)
        f_s = self.sp_k * delta
        force = -(f_s @ self.sp_axes)
        moment = -(f_s @ lever)
        delta, rd, v_point, lever = self.kinematics(L.dm_d, L.dm_axis, self.dm_rows, state, w, wd)
        target, cmd = self.commands(rd, v_point, state[6 + 2 * nd:])
        self.lag_rate = (target[self.lagged] - state[6 + 2 * nd:]) / self.tau[self.lagged]
        ydot = np.zeros(nd)
        zdot = np.zeros(nd)
        f_d = np.zeros(nd)
        for i in range(nd):
            ax = L.dm_axis[i]
            model, p = self.dampers[ax], L.params[ax]
            cc = model.prepare(p, float(cmd[i]))
            f1, ydot[i] = model.force(p, cc, delta[i], rd[i], v_point[i], L.level[ax], yint[i], z[i])
            if model.z_rate is not None:
                zdot[i] = model.z_rate(p, cc, delta[i], rd[i], yint[i], z[i])
            f_d[i] = L.dm_share[i] * f1
        force -= f_d @ self.dm_axes
        moment -= f_d @ lever
        return force / L.mass, moment / L.inertia, ydot, zdot, f_d, cmd

    def rest_state(self, q):
        """The plate held at rest at ``q = (x_c - u, y_c - v, theta)`` over a floor at rest:
        the Bouc-Wen internal displacements at the deflections (y = delta), z = 0, no command."""
        state = np.zeros(6 + 2 * self.nd + self.lagged.size)
        state[0:3] = q
        zero = np.zeros(2)
        state[6:6 + self.nd] = self.kinematics(self.layout.dm_d, self.layout.dm_axis, self.dm_rows, state, zero,
                                               zero)[0]
        return state

    def equilibrium(self):
        """Static equilibrium ``(x_c - u, y_c - v, theta)`` [m, m, rad], solved here on this
        module's own statics (scipy.optimize.root), independently of the compiled scheme's."""
        from scipy.optimize import root

        zero = (np.zeros(2), np.zeros(2))

        def residual(q):
            acc, alpha, *_ = self.evaluate(0.0, self.rest_state(q), base=zero)
            return np.array([acc[0], acc[1], alpha])

        sol = root(residual, np.zeros(3), method="hybr", options={"xtol": 1e-14})
        # Judged by the residual (hybr may stop at rounding without declaring success): the
        # accelerations left must be rounding-small against those of a 1 mm / 1 mrad offset.
        scale = np.abs(residual(np.array([1e-3, 1e-3, 1e-3]))).max()
        if not np.all(np.abs(residual(sol.x)) <= 1e-10 * scale):
            raise SimulationError(f"reference static equilibrium not found: {sol.message}")
        return sol.x

    def __call__(self, t, state):
        acc, alpha, ydot, zdot, _, _ = self.evaluate(t, state)
        return np.concatenate([state[3:6], acc, [alpha], ydot, zdot, self.lag_rate])


#: Absolute tolerances per state: positions [m] and yaw [rad], velocities [m/s, rad/s], the
#: Bouc-Wen internal displacement y [m] and the hysteretic variables z [m].
_ATOL = {"position": 1e-9, "velocity": 1e-8, "y": 1e-9, "z": 1e-12, "lag": 1e-9}


def simulate_plate_reference(suspension: PlateSuspension, base, duration=None, *, start=0.0, method="LSODA",
                             rtol=1e-6, max_evaluations_per_sample=2000) -> PlateResult:
    """Simulate the plate with :func:`scipy.integrate.solve_ivp` (reference for tests).

    Parameters
    ----------
    suspension : PlateSuspension
        The design (no pure command delay; a command lag is an ODE state per damper).
    base : Record or (AxisMotion, AxisMotion)
        Cabin floor motion in x and y.
    duration : float, optional
        Simulated time [s]; default the rest of the record.
    start : float, default 0
        Start time within the record [s].
    method : str, default "LSODA"
        solve_ivp method (LSODA switches to a stiff method where the MR dampers need it).
    rtol : float, default 1e-6
        Relative tolerance (absolute tolerances per state, :data:`_ATOL`).
    max_evaluations_per_sample : int, default 2000
        Budget of right-hand-side evaluations; beyond it the run stops (a sliding on-off law).

    Returns
    -------
    PlateResult
        The histories of :func:`~platform_suspension.simulation.plate.simulate_plate`, the
        seat acceleration resolved in the plate's axes turned by the yaw (``substeps`` is 0:
        adaptive).

    Raises
    ------
    SimulationError
        The solver failed or exceeded its evaluation budget.
    """
    _, windows, t0 = plate_record(base, start, duration)
    arr = np.stack([m for w in windows for m in (w.displacement, w.velocity)])
    fs = float(windows[0].fs)
    ode = _PlateODE(suspension, arr, fs)
    L, nd = ode.layout, ode.nd
    eq = ode.equilibrium()
    n = arr.shape[1]
    period = 1.0 / fs
    n_lag = ode.lagged.size
    state0 = np.zeros(6 + 2 * nd + n_lag)
    state0[0:2] = arr[[0, 2], 0] + eq[:2]
    state0[2] = eq[2]
    state0[3:5] = arr[[1, 3], 0]
    defl_eq = ode.rest_state(eq)[6:6 + nd]
    state0[6:6 + nd] = defl_eq  # Bouc-Wen internal displacement at rest: y = delta

    budget = int(max_evaluations_per_sample) * n
    calls = [0]

    def fun(t, state):
        calls[0] += 1
        if calls[0] > budget:
            raise _BudgetExceeded(t)
        return ode(t, state)

    t_end = (n - 1) * period
    try:
        atol = np.repeat([_ATOL["position"], _ATOL["velocity"], _ATOL["y"], _ATOL["z"], _ATOL["lag"]],
                         [3, 3, nd, nd, n_lag])
        sol = solve_ivp(fun, (0.0, t_end), state0, method=method, rtol=rtol, atol=atol, max_step=period,
                        dense_output=True)
    except _BudgetExceeded as exc:
        raise SimulationError(
            f"reference solver for {suspension.label()} stalled at t = {exc.args[0]:.4g} s ({budget} evaluations; "
            "an on-off law is probably sliding); use a shorter window or simulate_plate"
        ) from None
    if not sol.success:
        raise SimulationError(f"reference solver failed for {suspension.label()}: {sol.message}")
    times = np.arange(n) * period
    states = sol.sol(times)
    # Seat velocity (cabin axes) at the half samples, for the mean acceleration over each interval.
    half = np.clip(np.arange(n - 1) * period + 0.5 * period, 0.0, t_end)

    def seat_velocity(s):
        return s[3:5] + s[5] * (_J @ (_rotation(s[2]) @ L.seat_d))

    v_seat = np.array([seat_velocity(states[:, k]) for k in range(n)]).T
    v_half = np.array([seat_velocity(s) for s in sol.sol(half).T]).T
    om_half = sol.sol(half)[5]
    mean_acc = np.empty((2, n))
    mean_acc[:, 0] = (v_half[:, 0] - v_seat[:, 0]) / (0.5 * period)
    mean_acc[:, 1:-1] = np.diff(v_half, axis=1) / period
    mean_acc[:, -1] = (v_seat[:, -1] - v_half[:, -1]) / (0.5 * period)
    yaw_acc = np.empty(n)
    yaw_acc[0] = (om_half[0] - states[5, 0]) / (0.5 * period)
    yaw_acc[1:-1] = np.diff(om_half) / period
    yaw_acc[-1] = (states[5, -1] - om_half[-1]) / (0.5 * period)

    seat_eq = eq[:2] + _rotation(eq[2]) @ L.seat_d - L.seat_d
    seat_rel = np.empty((2, n))
    seat_acc = np.empty((2, n))
    f_d = np.empty((nd, n))
    cmd = np.empty((nd, n))
    defl = np.empty((nd, n))
    rel_v = np.empty((nd, n))
    abs_v = np.empty((nd, n))
    for k in range(n):
        s = states[:, k]
        *_, f_d[:, k], cmd[:, k] = ode.evaluate(times[k], s)
        R = _rotation(s[2])
        w, wd = ode.base(times[k])
        seat_rel[:, k] = s[0:2] + R @ L.seat_d - L.seat_d - w - seat_eq
        seat_acc[:, k] = R.T @ mean_acc[:, k]  # in the plate's axes
        delta, rel_v[:, k], abs_v[:, k], _ = ode.kinematics(L.dm_d, L.dm_axis, ode.dm_rows, s, w, wd)
        defl[:, k] = delta - defl_eq
    return PlateResult(
        time=t0 + times, seat_relative_displacement=seat_rel, seat_acceleration=seat_acc,
        rotation=states[2] - eq[2], yaw_rate=states[5].copy(), yaw_acceleration=yaw_acc,
        com_displacement=states[0:2] - states[0:2, :1], damper_force=f_d, damper_deflection=defl,
        damper_relative_velocity=rel_v, damper_absolute_velocity=abs_v, damper_command=cmd,
        base_displacement=arr[[0, 2]], fs=fs, suspension=suspension, static_equilibrium=eq, substeps=0,
    )
