"""Independent SciPy implementation of the platform unit models, for tests and benchmarks.

This module integrates the same equations as the compiled engine (study, Eq. 1-26) with an
adaptive stiff solver from :func:`scipy.integrate.solve_ivp` (LSODA by default, or Radau),
with the damper laws written out again here from the equations rather than taken from
:mod:`~platform_suspension.simulation.forces`. It is slow (the on-off law and the |w|, sign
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
from ..models import MRBoucWen, MRLuGre, Passive, Skyhook
from .results import SimulationResult

#: Absolute tolerances per state [m, m/s, m (y), m (z), command unit].
_ATOL = {"x": 1e-9, "v": 1e-8, "y": 1e-9, "z_bw": 1e-10, "z_lg": 1e-12, "lag": 1e-9}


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


def _langevin(x: float) -> float:
    if abs(x) < 1e-2:
        return x / 3.0 - x ** 3 / 45.0 + 2.0 * x ** 5 / 945.0
    return 1.0 / math.tanh(x) - 1.0 / x


class _Model:
    """Right-hand side and force of one unit, written from the study's equations."""

    def __init__(self, suspension, mass: float) -> None:
        self.s = suspension
        self.m = float(mass)
        self.K = 4.0 * float(suspension.k)  # four springs of stiffness k (Eq. 1)
        self.lag = 0.0
        self.names = ["x", "v"]
        if isinstance(suspension, Passive):
            self.kind = "passive"
        elif isinstance(suspension, Skyhook):
            self.kind = "skyhook"
        elif isinstance(suspension, MRBoucWen):
            self.kind = "bouc-wen"
            self.p = suspension.damper_parameters()
            self.names += ["y", "z_bw"]
        elif isinstance(suspension, MRLuGre):
            self.kind = "lugre"
            self.p = suspension.damper_parameters()
            self.nd = suspension.n_dampers
            self.names += ["z_lg"]
        else:
            raise InputError(f"unsupported suspension {type(suspension).__name__}")
        if self.kind in ("bouc-wen", "lugre"):
            if suspension.delay > 0:
                raise InputError("the SciPy reference does not model a pure command delay; use delay=0")
            self.lag = suspension.lag
            self.level = float(suspension.command)
            if self.lag > 0:
                self.names += ["lag"]

    @property
    def r_eq(self) -> float:
        if self.kind == "bouc-wen":
            k1, x0 = self.p["k1"], self.p["x0"]
            return k1 * x0 / (self.K + k1)
        return 0.0

    def initial_state(self, u0: float, v0: float) -> np.ndarray:
        r_eq = self.r_eq
        state = [u0 + r_eq, v0]
        if self.kind == "bouc-wen":
            state += [r_eq, 0.0]
        elif self.kind == "lugre":
            state += [0.0]
        if self.lag > 0:
            state += [0.0]
        return np.array(state, dtype=float)

    def command(self, state, vb: float) -> tuple[float, float]:
        """(on-off law's target, applied command) at a state."""
        v = state[1]
        on = 1.0 if v * (v - vb) > 0.0 else 0.0  # Eq. 5-7
        if self.kind in ("passive",):
            return 0.0, 0.0
        if self.kind == "skyhook":
            return on, on
        target = on * self.level
        applied = state[-1] if self.lag > 0 else target
        return target, applied

    def damper(self, state, ub: float, vb: float):
        """Force and internal-state rates at a state: (F, [rates of internal states], applied command)."""
        x, v = state[0], state[1]
        r = x - ub
        rd = v - vb
        target, I = self.command(state, vb)
        if self.kind == "passive":
            return self.s.c * rd, [], 0.0  # Eq. 1
        if self.kind == "skyhook":
            return (self.s.c_sky * v if I > 0 else 0.0), [], I  # Eq. 3-7
        if self.kind == "bouc-wen":
            p = self.p
            y, z = state[2], state[3]
            alpha = p["alpha_a"] + p["alpha_b"] * I  # Eq. 13
            c0 = p["c0a"] + p["c0b"] * I  # Eq. 14
            c1 = p["c1a"] + p["c1b"] * I  # Eq. 15
            ydot = (alpha * z + c0 * rd + p["k0"] * (r - y)) / (c0 + c1)  # Eq. 9
            w = rd - ydot
            n = p["n"]
            zdot = (-p["gamma"] * abs(w) * z * abs(z) ** (n - 1) - p["beta"] * w * abs(z) ** n
                    + p["A"] * w)  # Eq. 10-12
            force = c1 * ydot + p["k1"] * (r - p["x0"])  # Eq. 8
            rates = [ydot, zdot]
        else:
            p = self.p
            z = state[2]
            s = rd
            sigma0 = p["sigma0a"] * I + p["sigma0b"]
            sigma1 = p["sigma1a"] * I + p["sigma1b"]
            sigma2 = p["sigma2a"] * I + p["sigma2b"]
            fc = p["F0"] + p["A_C"] * _langevin(I / p["B_C"])  # Eq. 22 (modified Langevin)
            fs_ = p["F_SA"] * I + p["F_SB"]
            vs = p["v_sA"] * I + p["v_sB"]
            g = fc + (fs_ - fc) * math.exp(-((s / vs) ** 2))  # Eq. 19
            zdot = s - sigma0 * abs(s) * z / g  # Eq. 18
            force = self.nd * (sigma0 * z + sigma1 * zdot + sigma2 * s)  # Eq. 16-17
            rates = [zdot]
        if self.lag > 0:
            rates.append((target - state[-1]) / self.lag)
        return force, rates, I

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
    atol = np.array([_ATOL[name] for name in model.names])
    try:
        sol = solve_ivp(fun, (0.0, t_end), model.initial_state(u[0], ud[0]), method=method, rtol=rtol,
                        atol=atol, max_step=period, dense_output=True)
    except _BudgetExceeded as exc:
        raise SimulationError(
            f"reference solver for {suspension.label()} stalled at t = {exc.args[0]:.4g} s "
            f"({budget} evaluations; the on-off law is probably sliding); use a shorter window or the compiled engine"
        ) from None
    if not sol.success:
        raise SimulationError(f"reference solver failed for {suspension.label()}: {sol.message}")
    times = np.arange(n) * period
    states = sol.sol(times)
    half = np.clip(np.arange(n - 1) * period + 0.5 * period, 0.0, t_end)
    v_half = sol.sol(half)[1]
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
