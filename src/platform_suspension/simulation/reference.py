"""Independent SciPy implementation of the platform unit models, for tests and benchmarks.

This module integrates the same equations as the compiled engine (study, Eq. 1-26) with an
adaptive stiff solver from :func:`scipy.integrate.solve_ivp` (LSODA by default, or Radau),
with the damper laws written out again here from the equations rather than taken from
the damper models of :mod:`platform_suspension.models`. It is slow (the on-off law and the |w|, sign
terms force small steps; about a second per simulated second) and is not meant for
production use: it is the check that the compiled scheme solves the study's equations.

Differences from the compiled engine, by design:

* the skyhook condition ``x' (x' - u') > 0`` is evaluated continuously, inside the
  right-hand side (the solver's error control locates each switch);
* the time step is adaptive (``rtol``, ``atol`` per state), bounded by one sample
  (``max_step = 1 / fs``) so that no sample interval of the base motion is stepped over.

Shared on purpose: the base motion is interpolated the same way (cubic Hermite of the
record's displacement and velocity, velocity = derivative of the displacement), the initial
state is the static equilibrium, and the outputs are defined identically (relative
displacement about r_eq, acceleration as the mean over the sample interval centred on each
sample).

References
----------
.. [1] The study, Eq. 1-26.
.. [2] Petzold L. (1983). Automatic selection of methods for solving stiff and nonstiff
   systems of ordinary differential equations. SIAM J. Sci. Stat. Comput. 4(1), 136-148
   (LSODA).
.. [3] Hairer E., Wanner G. (1996). Solving Ordinary Differential Equations II, Springer
   (Radau IIA).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import InputError, SimulationError
from .engine import damper_model_of
from .results import SimulationResult

#: Absolute tolerances per state [m, m/s, m (y), m (z), command unit].
_ATOL = {"x": 1e-9, "v": 1e-8, "y": 1e-9, "lag": 1e-9}  # and z: the model's z_tolerance


class _BudgetExceeded(Exception):
    pass


class _HermiteBase:
    """Cubic Hermite interpolation of the base displacement, and its derivative."""

    def __init__(self, u: np.ndarray, ud: np.ndarray, fs: float) -> None:
        self.u = u
        self.ud = ud
        self.fs = fs
        self.period = 1.0 / fs
        self.last = u.size - 1

    def __call__(self, t: float) -> tuple[float, float]:
        k = min(max(int(math.floor(t * self.fs)), 0), self.last - 1)
        tau = t * self.fs - k
        u0, v0, u1, v1 = self.u[k], self.ud[k], self.u[k + 1], self.ud[k + 1]
        T = self.period
        t2 = tau * tau
        t3 = t2 * tau
        ub = (2 * t3 - 3 * t2 + 1) * u0 + (t3 - 2 * t2 + tau) * T * v0 + (-2 * t3 + 3 * t2) * u1 + (t3 - t2) * T * v1
        vb = ((6 * t2 - 6 * tau) * u0 + (-6 * t2 + 6 * tau) * u1) / T + (3 * t2 - 4 * tau + 1) * v0 + (3 * t2 - 2 * tau) * v1
        return ub, vb


class _Model:
    """Right-hand side and force of one unit from its damper model's definition.

    The damper's force law, y' and z' come from the suspension's
    :class:`~platform_suspension.models.DamperModel` (the same definition the compiled
    kernels read); the stiff z is integrated here as an ordinary state by SciPy's stiff-aware
    solver, the on-off law is evaluated at every right-hand-side call (Eq. 5-7), and the command
    lag is an ordinary state: an independent integration of the same model.
    """

    def __init__(self, suspension, mass: float) -> None:
        model = damper_model_of(suspension)
        self.s = suspension
        self.model = model
        self.m = float(mass)
        self.K = float(suspension.total_stiffness)  # the springs together (Eq. 1)
        self.p = tuple(suspension.parameter_vector())
        self.level = suspension.level
        self.n_dampers = float(suspension.n_dampers)
        self.command_is_level = model.level == "command"
        self.names = ["x", "v"]
        if "y" in model.internal_states:
            self.names += ["y"]
        if "z" in model.internal_states:
            self.names += ["z"]
        if suspension.delay > 0:
            raise InputError("the SciPy reference does not model a pure command delay; use delay=0")
        self.lag = suspension.lag
        if self.lag > 0:
            self.names += ["lag"]

    @property
    def r_eq(self) -> float:
        return float(self.model.static_offset(self.p, self.K))

    def initial_state(self, u0: float, v0: float) -> np.ndarray:
        r_eq = self.r_eq
        state = [u0 + r_eq, v0]
        if "y" in self.model.internal_states:
            state += [r_eq]
        if "z" in self.model.internal_states:
            state += [0.0]
        if self.lag > 0:
            state += [0.0]
        return np.array(state, dtype=float)

    def command(self, state, vb: float) -> tuple[float, float]:
        """(on-off law's target, applied command) at a state."""
        if not self.model.switching:
            return 0.0, 0.0
        v = state[1]
        on = 1.0 if v * (v - vb) > 0.0 else 0.0  # Eq. 5-7
        target = on * (self.level if self.command_is_level else 1.0)
        applied = state[-1] if self.lag > 0 else target
        return target, applied

    def damper(self, state, ub: float, vb: float):
        """Force and internal-state rates at a state: (F, [rates of internal states], applied command)."""
        x, v = state[0], state[1]
        r = x - ub
        rd = v - vb
        target, command = self.command(state, vb)
        i = 2
        y = z = 0.0
        if "y" in self.model.internal_states:
            y = state[i]
            i += 1
        if "z" in self.model.internal_states:
            z = state[i]
        cc = self.model.prepare(self.p, float(command))
        force, ydot = self.model.force(self.p, cc, r, rd, v, self.level, y, z)
        rates = []
        if "y" in self.model.internal_states:
            rates.append(ydot)
        if "z" in self.model.internal_states:
            rates.append(self.model.z_rate(self.p, cc, r, rd, y, z))
        if self.lag > 0:
            rates.append((target - state[-1]) / self.lag)
        return self.n_dampers * force, rates, command

    def rhs(self, state, ub: float, vb: float) -> list:
        force, rates, _ = self.damper(state, ub, vb)
        acc = -(force + self.K * (state[0] - ub)) / self.m  # Eq. 1, 3, 8, 16
        return [state[1], acc] + rates


def simulate_reference(suspension, mass, base, duration=None, *, start=0.0, method="LSODA",
                       rtol=1e-6, max_evaluations_per_sample=2000) -> SimulationResult:
    """Simulate one unit with SciPy's adaptive solvers (reference for tests and benchmarks).

    Parameters
    ----------
    suspension : Passive, Skyhook, MRBoucWen or MRLuGre
        The design (an MR model with ``delay = 0``).
    mass : float
        Platform mass [kg].
    base : AxisMotion
        Base motion.
    duration : float, optional
        Simulated time [s]; default the rest of the record after `start`.
    start : float, default 0
        Start within the record [s].
    method : {"LSODA", "Radau"}
        :func:`scipy.integrate.solve_ivp` method.
    rtol : float, default 1e-6
        Relative tolerance (absolute tolerances are set per state).
    max_evaluations_per_sample : int, default 2000
        Budget of right-hand-side evaluations; beyond it the run stops with a
        SimulationError (an adaptive solver can stall on a sliding motion of the on-off law,
        where the switching condition chatters).

    Returns
    -------
    SimulationResult
        Same definitions as :func:`~platform_suspension.simulation.simulate`; ``substeps`` is 0
        (adaptive).

    Raises
    ------
    SimulationError
        The solver failed or exceeded its evaluation budget.
    """
    if method not in ("LSODA", "Radau"):
        raise InputError(f"method must be LSODA or Radau, got {method!r}")
    mass = float(mass)
    if not (math.isfinite(mass) and mass > 0):
        raise InputError(f"mass must be > 0 kg, got {mass!r}")
    window = base.window(float(start), duration)
    fs = float(base.fs)
    u = np.ascontiguousarray(window.displacement, dtype=float)
    ud = np.ascontiguousarray(window.velocity, dtype=float)
    n = u.size
    period = 1.0 / fs
    t0 = round(float(start) * fs) / fs
    model = _Model(suspension, mass)
    interp = _HermiteBase(u, ud, fs)

    budget = int(max_evaluations_per_sample) * n
    calls = [0]

    def fun(t, state):
        calls[0] += 1
        if calls[0] > budget:
            raise _BudgetExceeded(t)
        ub, vb = interp(t)
        return model.rhs(state, ub, vb)

    t_end = (n - 1) * period
    atol = np.array([model.model.z_tolerance if name == "z" else _ATOL[name] for name in model.names])
    times = np.arange(n) * period
    half = np.clip(np.arange(n - 1) * period + 0.5 * period, 0.0, t_end)
    # The samples and the half samples, interleaved: evaluated from each step's own interpolant
    # as the solver goes (a stored dense output of a stiff run holds millions of steps).
    t_eval = np.empty(2 * n - 1)
    t_eval[0::2] = times
    t_eval[1::2] = half
    try:
        sol = solve_ivp(fun, (0.0, t_end), model.initial_state(u[0], ud[0]), method=method, rtol=rtol,
                        atol=atol, max_step=period, t_eval=t_eval)
    except _BudgetExceeded as exc:
        raise SimulationError(
            f"reference solver for {suspension.label()} stalled at t = {exc.args[0]:.4g} s "
            f"({budget} evaluations; the on-off law is probably sliding); use a shorter window or the compiled engine"
        ) from None
    if not sol.success:
        raise SimulationError(f"reference solver failed for {suspension.label()}: {sol.message}")
    states = sol.y[:, 0::2]
    v_half = sol.y[1, 1::2]
    acc = np.empty(n)
    acc[0] = (v_half[0] - states[1, 0]) / (0.5 * period)
    acc[1:-1] = np.diff(v_half) / period
    acc[-1] = (states[1, -1] - v_half[-1]) / (0.5 * period)
    force = np.empty(n)
    command = np.empty(n)
    base_v = np.empty(n)
    for k in range(n):
        ub, vb = u[k], ud[k]
        base_v[k] = vb
        f, _, cmd = model.damper(states[:, k], ub, vb)
        force[k] = f
        command[k] = cmd
    r_eq = model.r_eq
    return SimulationResult(
        time=t0 + times,
        displacement=states[0] - r_eq,
        velocity=states[1].copy(),
        relative_displacement=(states[0] - u) - r_eq,
        relative_velocity=states[1] - base_v,
        acceleration=acc,
        damper_force=force,
        command=command,
        base_displacement=u.copy(),
        fs=fs,
        suspension=suspension,
        mass=mass,
        static_offset=r_eq,
        substeps=0,
    )
