"""Compiled fixed-step integration of a base-excited platform unit (all suspension models).

Equations (study, Eq. 1-26), absolute coordinates: ``x' = v``, ``m v' = -F - 4k (x - u)``,
with F the damper force of the model (its :class:`~platform_suspension.models.DamperModel`) and, for
the MR models, internal states (Bouc-Wen: y, z; LuGre: z).

Scheme
------
*Base motion.* Between samples k and k+1 the base displacement u is the cubic Hermite
interpolant of u_k, u'_k, u_{k+1}, u'_{k+1} (the record's displacement and velocity, which are
mutually consistent integrals), and the base velocity is that interpolant's derivative. So
u' is exactly the derivative of u: the relative displacement and velocity seen by the spring
and the damper are consistent (linear interpolation of both would not be), the interpolant
of u is fourth-order accurate (error ~ (omega T)^4 / 384 of the amplitude, 3e-5 at 20 Hz
and 400 samples/s), and within a sample interval the forcing is a smooth polynomial, so a
Runge-Kutta step that does not straddle a sample keeps its full order.

*Sub-steps.* Each sample interval T = 1/fs is divided into S equal sub-steps h = T / S.

*Mechanical state* (x, v) and the Bouc-Wen internal displacement y (whose own rate
k0 / (c0 + c1) is slow): classical fourth-order Runge-Kutta (RK4) over each sub-step.

*Stiff internal states.* The hysteretic variables relax at up to 1e4-1e5 1/s, far beyond an
explicit step, so each stage takes them from their value at the start of the step by an
update that is stable for any h:

- LuGre z: ``z' = s - lambda(s) z`` is linear in z, so its update is the exact exponential
  solution with s and the command held at the interval's mid-point value (exponential
  mid-point rule, second order).
- Bouc-Wen z: backward Euler (models.bouc_wen.bouc_wen_z_update, Newton inside an exact bracket) at
  the stage kinematics for the mid-point stages; at the end of the step the Richardson
  extrapolation ``2 BE(BE(z0, h/2), h/2) - BE(z0, h)`` limited to the envelope (second
  order; L-stable, as its amplification factor vanishes for stiff relaxation).

*Switching.* The skyhook condition ``x' (x' - u') > 0`` (Eq. 5-7; the on-off command of the
MR dampers) is evaluated at the start of each sub-step and held over the RK4 stages, so all
stages see one smooth right-hand side. If the condition at the end of the step differs, the
crossing is located by linear interpolation of the factor (x' or x' - u') that changed sign
and the sub-step is redone in two parts with the command switched at the crossing (event
location: the switch error is second order in h, not first). The second part is not split
again: on a sliding surface the command then alternates at the sub-step rate, whose average
tends to the Filippov solution as h -> 0. The force reported at a sample is exactly the one
the law gives for the state at that sample.

*Command dynamics* (MR models, optional): a pure delay of D whole sub-steps (the delay is
rounded to the sub-step), which keeps the switch fractions of the delayed law, then a
first-order lag whose exact solution at the stage times is used
(``I(t) = I_d + (I_0 - I_d) exp(-(t - t_0) / tau)``).

*Initial state.* Static equilibrium at rest relative to the base: r = r_eq (Bouc-Wen
accumulator preload, ``r_eq = k1 x0 / (4k + k1)``; 0 otherwise), x' = u'(0), y = r_eq, z = 0,
command 0.

*Outputs* at each sample t_k: the state and the force (command evaluated there), relative
displacement about r_eq, and the absolute acceleration as its mean over the sample interval
centred on t_k, ``(v(t_k + T/2) - v(t_k - T/2)) / T`` (half intervals at the first and last
sample; v at a half sample from the sub-step grid, or for odd S from the RK4 step's cubic
Hermite dense output). That is what an ideally anti-aliased accelerometer samples; it is
within (pi f T)^2 / 6 of the instantaneous value at frequency f (0.4 % at 20 Hz and 400
samples/s, with no phase shift), and, unlike the instantaneous value, well defined when the
force switches within the interval (on a sliding surface the instantaneous acceleration
alternates between the on and off values).

Measured orders (metrics on a 20 s record, tests/test_simulation_convergence.py): passive 4,
LuGre 2, Bouc-Wen about 1.5-2, skyhook 1 (sliding), all well below 1e-3 at the default
sub-steps.

References
----------
.. [1] The study, Eq. 1-26.
.. [2] Hairer E., Norsett S.P., Wanner G. (1993). Solving Ordinary Differential Equations I,
   2nd ed., Springer (Runge-Kutta methods, dense output, discontinuities).
.. [3] Hairer E., Wanner G. (1996). Solving Ordinary Differential Equations II, 2nd ed.,
   Springer (stiff problems, L-stability, extrapolation of the implicit Euler method).
.. [4] Hochbruck M., Ostermann A. (2010). Exponential integrators. Acta Numerica 19, 209-286.
.. [5] Filippov A.F. (1988). Differential Equations with Discontinuous Righthand Sides.
   Kluwer.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numba import types as nt

from ..models.damper_model import (
    FORCE_SIGNATURE,
    PARAMETERS,
    PREPARE_SIGNATURE,
    STATIC_OFFSET_SIGNATURE,
    Z_END_SIGNATURE,
    Z_MID_SIGNATURE,
)
from . import laws as _laws_module
from .compiled_cache import flush_if_dependencies_changed, quiet_first_class_functions
from .laws import law_force, law_prepare, law_static_offset, law_z_end, law_z_mid

quiet_first_class_functions()

# The damper model's compiled laws, as the kernels take them (DamperModel.laws): function
# values of fixed signatures, so one compiled (and cached) kernel serves every model.
LAWS = nt.Tuple((nt.FunctionType(PREPARE_SIGNATURE), nt.FunctionType(FORCE_SIGNATURE),
                 nt.FunctionType(Z_MID_SIGNATURE), nt.FunctionType(Z_END_SIGNATURE),
                 nt.FunctionType(STATIC_OFFSET_SIGNATURE)))
DESIGN = nt.UniTuple(nt.float64, 4)
_VEC = nt.float64[::1]
_MAT = nt.float64[:, ::1]
_IVEC = nt.int64[::1]

# Signatures of the entry points (explicit, so the laws are typed as function values), each in
# two forms: the laws as a built-in model's code (fast path) or as function values (any model).
CODE = nt.int64


def _both(make):
    return [make(CODE), make(LAWS)]


STATIC_OFFSET_KERNEL = _both(lambda L: nt.float64(L, DESIGN, PARAMETERS))
INTEGRATE_UNIT = _both(lambda L: nt.Tuple((nt.int64, nt.int64, nt.float64))(
    L, nt.boolean, nt.boolean, DESIGN, PARAMETERS, _VEC, _VEC, nt.float64, nt.int64, nt.int64, nt.float64,
    nt.boolean, _MAT, _VEC))
INTEGRATE_BATCH = _both(lambda L: nt.none(L, nt.boolean, nt.boolean, _MAT, PARAMETERS, _VEC, _VEC, nt.float64,
                                          nt.int64, nt.int64, nt.float64, _MAT, _VEC, _IVEC, _IVEC))
IMPOSED_STROKE = _both(lambda L: nt.Tuple((_VEC, _VEC))(L, PARAMETERS, nt.float64, _VEC, _VEC, nt.float64, nt.int64))

# Design vector q of one candidate.
Q_MASS, Q_STIFFNESS, Q_LEVEL, Q_DAMPERS = 0, 1, 2, 3
Q_SIZE = 4

# Rows of the stored history.
OUT_DISPLACEMENT, OUT_VELOCITY, OUT_RELATIVE_DISPLACEMENT, OUT_RELATIVE_VELOCITY = 0, 1, 2, 3
OUT_ACCELERATION, OUT_FORCE, OUT_COMMAND = 4, 5, 6
OUT_ROWS = 7

STATUS_OK, STATUS_DIVERGED = 0, 1

#: Relative displacement beyond which a run counts as diverged [m] (platform travel is mm-cm).
DIVERGENCE_LIMIT = 10.0

_NJIT = dict(cache=True, fastmath=False, nogil=True)


@njit(**_NJIT)
def hermite_tables(fs, substeps):
    """Coefficients of cubic Hermite interpolation at the sub-step nodes and mid-points.

    Row m (m = 0 .. 2 S) is the point ``tau = m / (2 S)`` of a sample interval; the base
    displacement there is ``cu[m] . (u_k, u'_k, u_{k+1}, u'_{k+1})`` and its velocity
    ``cv[m] . (...)``.
    """
    period = 1.0 / fs
    n = 2 * substeps + 1
    cu = np.empty((n, 4))
    cv = np.empty((n, 4))
    for m in range(n):
        t = m / (2.0 * substeps)
        t2 = t * t
        t3 = t2 * t
        cu[m, 0] = 2.0 * t3 - 3.0 * t2 + 1.0
        cu[m, 1] = (t3 - 2.0 * t2 + t) * period
        cu[m, 2] = -2.0 * t3 + 3.0 * t2
        cu[m, 3] = (t3 - t2) * period
        cv[m, 0] = (6.0 * t2 - 6.0 * t) / period
        cv[m, 1] = 3.0 * t2 - 4.0 * t + 1.0
        cv[m, 2] = (-6.0 * t2 + 6.0 * t) / period
        cv[m, 3] = 3.0 * t2 - 2.0 * t
    return cu, cv


@njit(STATIC_OFFSET_KERNEL, **_NJIT)
def static_offset(laws, q, p):
    """Static equilibrium relative displacement of a unit [m] (the model's static_offset law)."""
    return law_static_offset(laws, p, q[Q_STIFFNESS])


@njit(**_NJIT)
def hermite_at(tau, period, u0, v0, u1, v1):
    """Cubic Hermite interpolation of the base at fraction `tau` of a sample interval.

    Returns the displacement [m] and its derivative, the velocity [m/s].
    """
    t2 = tau * tau
    t3 = t2 * tau
    ub = ((2.0 * t3 - 3.0 * t2 + 1.0) * u0 + (t3 - 2.0 * t2 + tau) * period * v0
          + (-2.0 * t3 + 3.0 * t2) * u1 + (t3 - t2) * period * v1)
    vb = ((6.0 * t2 - 6.0 * tau) / period * u0 + (3.0 * t2 - 4.0 * tau + 1.0) * v0
          + (-6.0 * t2 + 6.0 * tau) / period * u1 + (3.0 * t2 - 2.0 * tau) * v1)
    return ub, vb


@njit(**_NJIT)
def prepare(laws, p, command):
    """Damper coefficients at a command (the model's prepare law); element 0 is the command."""
    return law_prepare(laws, p, command)


@njit(**_NJIT)
def select(laws, p, cc_off, cc_on, command):
    """Prepared coefficients at `command`: the on-off law's two levels are prepared once."""
    if command == cc_on[0]:
        return cc_on
    if command == cc_off[0]:
        return cc_off
    return law_prepare(laws, p, command)


@njit(**_NJIT)
def force(laws, q, p, cc, r, rd, v, y, z):
    """Force of the unit's dampers [N] and the rate of the explicit internal state y."""
    f1, yd = law_force(laws, p, cc, r, rd, v, q[Q_LEVEL], y, z)
    return q[Q_DAMPERS] * f1, yd


@njit(**_NJIT)
def _piece(laws, q, p, cc_off, cc_on, x, v, y, z, dt, ub1, vb1, ubm, vbm, ube, vbe, c1, cq, cm, ce):
    """One classical RK4 step of length dt (the internal variable as in the module docstring).

    Base displacement/velocity at the start (1), mid-point (m) and end (e); command at the
    start, quarter (q), mid-point and end. Returns the new (x, v, y, z).
    """
    stiffness = q[Q_STIFFNESS]
    inv_mass = 1.0 / q[Q_MASS]
    cc1 = select(laws, p, cc_off, cc_on, c1)
    ccm = select(laws, p, cc_off, cc_on, cm)
    cce = select(laws, p, cc_off, cc_on, ce)
    hh = 0.5 * dt
    r1 = x - ub1
    rd1 = v - vb1
    f1, yd1 = force(laws, q, p, cc1, r1, rd1, v, y, z)
    a1 = -(f1 + stiffness * r1) * inv_mass
    x2 = x + hh * v
    v2 = v + hh * a1
    y2 = y + hh * yd1
    r2 = x2 - ubm
    rd2 = v2 - vbm
    # One mid-point value of z serves stages 2 and 3 (its error is of the scheme's order).
    zm = law_z_mid(laws, p, select(laws, p, cc_off, cc_on, cq), ccm, r2, rd2, y2, z, hh, 0.5 * (rd1 + rd2))
    f2, yd2 = force(laws, q, p, ccm, r2, rd2, v2, y2, zm)
    a2 = -(f2 + stiffness * r2) * inv_mass
    x3 = x + hh * v2
    v3 = v + hh * a2
    y3 = y + hh * yd2
    r3 = x3 - ubm
    rd3 = v3 - vbm
    f3, yd3 = force(laws, q, p, ccm, r3, rd3, v3, y3, zm)
    a3 = -(f3 + stiffness * r3) * inv_mass
    x4 = x + dt * v3
    v4 = v + dt * a3
    y4 = y + dt * yd3
    r4 = x4 - ube
    rd4 = v4 - vbe
    z4 = law_z_end(laws, p, cce, ccm, r4, rd4, y4, z, zm, dt, 0.5 * (rd2 + rd3))
    f4, yd4 = force(laws, q, p, cce, r4, rd4, v4, y4, z4)
    a4 = -(f4 + stiffness * r4) * inv_mass
    sixth = dt / 6.0
    x_new = x + sixth * (v + 2.0 * v2 + 2.0 * v3 + v4)
    v_new = v + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    y_new = y + sixth * (yd1 + 2.0 * yd2 + 2.0 * yd3 + yd4)
    return x_new, v_new, y_new, z4


@njit(**_NJIT)
def crossing_fraction(v0, rd0, v1, rd1):
    """Fraction of a step at which the skyhook product x' (x' - u') changes sign.

    Each factor that changes sign is interpolated linearly; the earlier crossing counts.
    """
    theta = 1.0
    if (v0 > 0.0) != (v1 > 0.0) and v0 != v1:
        theta = min(theta, v0 / (v0 - v1))
    if (rd0 > 0.0) != (rd1 > 0.0) and rd0 != rd1:
        theta = min(theta, rd0 / (rd0 - rd1))
    return min(max(theta, 0.0), 1.0)


@njit(**_NJIT)
def lagged_command(target, state, elapsed, lag):
    """First-order lag output after `elapsed` seconds toward a held target (exact)."""
    if lag <= 0.0:
        return target
    return target + (state - target) * math.exp(-elapsed / lag)


@njit(**_NJIT)
def _two_pieces(laws, q, p, cc_off, cc_on, x, v, y, z, h, theta, tau0, dtau, period, u0, v0, u1, v1,
                lag_state, lag, target_a, target_b):
    """A sub-step split at fraction `theta` where the command target changes a -> b.

    Returns (x, v, y, z, lag_state) at the end of the sub-step.
    """
    ub1, vb1 = hermite_at(tau0, period, u0, v0, u1, v1)
    ubs, vbs = hermite_at(tau0 + theta * dtau, period, u0, v0, u1, v1)
    ube, vbe = hermite_at(tau0 + dtau, period, u0, v0, u1, v1)
    d1 = theta * h
    if d1 > 0.0:
        ubm, vbm = hermite_at(tau0 + 0.5 * theta * dtau, period, u0, v0, u1, v1)
        c1 = lag_state if lag > 0.0 else target_a
        cq = lagged_command(target_a, lag_state, 0.25 * d1, lag)
        cm = lagged_command(target_a, lag_state, 0.5 * d1, lag)
        ce = lagged_command(target_a, lag_state, d1, lag)
        x, v, y, z = _piece(laws, q, p, cc_off, cc_on, x, v, y, z, d1, ub1, vb1, ubm, vbm, ubs, vbs,
                            c1, cq, cm, ce)
        if lag > 0.0:
            lag_state = ce
    d2 = h - d1
    if d2 > 0.0:
        ubm, vbm = hermite_at(tau0 + 0.5 * (1.0 + theta) * dtau, period, u0, v0, u1, v1)
        c1 = lag_state if lag > 0.0 else target_b
        cq = lagged_command(target_b, lag_state, 0.25 * d2, lag)
        cm = lagged_command(target_b, lag_state, 0.5 * d2, lag)
        ce = lagged_command(target_b, lag_state, d2, lag)
        x, v, y, z = _piece(laws, q, p, cc_off, cc_on, x, v, y, z, d2, ubs, vbs, ubm, vbm, ube, vbe,
                            c1, cq, cm, ce)
        if lag > 0.0:
            lag_state = ce
    return x, v, y, z, lag_state


@njit(INTEGRATE_UNIT, **_NJIT)
def integrate_unit(laws, switching, command_is_level, q, p, u, ud, fs, substeps, delay_steps, lag, store, hist,
                   acc):
    """Simulate one unit on a sampled base motion (scheme in the module docstring).

    Parameters
    ----------
    laws : tuple
        The damper model's compiled laws (``DamperModel.laws``).
    switching : bool
        The model's command follows the on-off skyhook law.
    command_is_level : bool
        The design level is the damper's command (MR models); otherwise the law's command is
        its on (1) / off (0) state and the level enters the force law as it is.
    q : tuple of float
        ``(m, 4k, level, n_dampers)``: mass [kg], total stiffness [N/m], damping c / c_sky
        [N s/m] or command level [V or A], number of dampers.
    p : tuple of float
        Damper parameter vector (the model's layout).
    u, ud : numpy.ndarray
        Base displacement [m] and velocity [m/s] at the samples.
    fs : float
        Sampling rate [1/s].
    substeps : int
        Sub-steps per sample interval.
    delay_steps : int
        Command delay in sub-steps.
    lag : float
        Command lag time constant [s]; 0 for none.
    store : bool
        Fill `hist` with the full history.
    hist : numpy.ndarray
        (OUT_ROWS, n) output when `store`, else ignored.
    acc : numpy.ndarray
        (n,) output: absolute platform acceleration, mean over the sample interval centred on
        each sample (half interval at the ends) [m/s^2].

    Returns
    -------
    status : int
        STATUS_OK or STATUS_DIVERGED.
    index : int
        Sample at which the run diverged (n when it did not).
    sum_r2 : float
        Sum over the samples of the squared relative displacement about r_eq [m^2].
    """
    n = u.shape[0]
    period = 1.0 / fs
    h = period / substeps
    dtau = 1.0 / substeps
    cu, cv = hermite_tables(fs, substeps)
    r_eq = static_offset(laws, q, p)
    stiffness = q[Q_STIFFNESS]
    mass = q[Q_MASS]
    x = u[0] + r_eq
    v = ud[0]
    y = r_eq
    z = 0.0
    lag_state = 0.0
    decay_quarter = 0.0
    decay_mid = 0.0
    decay_end = 0.0
    if lag > 0.0:
        decay_quarter = math.exp(-0.25 * h / lag)
        decay_mid = math.exp(-0.5 * h / lag)
        decay_end = math.exp(-h / lag)
    level = q[Q_LEVEL] if command_is_level else 1.0
    cc_off = prepare(laws, p, 0.0)
    cc_on = prepare(laws, p, level)
    # Delay line of the on-off law: its value at the start of each sub-step and the fraction
    # of the sub-step at which it switched to the next one's value (1: no switch).
    ring_size = delay_steps + 2
    ring_on = np.zeros(ring_size)
    ring_theta = np.ones(ring_size)
    step = 0
    # Sub-step in which the half-sample point lies, and whether it is that sub-step's end
    # (even S) or its middle (odd S).
    half_j = (substeps - 1) // 2
    half_at_end = substeps % 2 == 0
    v_half_prev = v
    sum_r2 = 0.0
    for k in range(n):
        u0 = u[k]
        v0 = ud[k]
        if k + 1 < n:
            u1 = u[k + 1]
            v1 = ud[k + 1]
        else:
            u1 = u0
            v1 = v0
        v_sample = v
        for j in range(substeps):
            m0 = 2 * j
            ub1 = cu[m0, 0] * u0 + cu[m0, 1] * v0 + cu[m0, 2] * u1 + cu[m0, 3] * v1
            vb1 = cv[m0, 0] * u0 + cv[m0, 1] * v0 + cv[m0, 2] * u1 + cv[m0, 3] * v1
            # The law at the start of the sub-step, from the state there.
            on0 = 1.0 if (switching and v * (v - vb1) > 0.0) else 0.0
            if delay_steps == 0:
                on_a = on0
                theta_a = 1.0
                on_b = on0
            else:
                slot = step % ring_size
                ring_on[slot] = on0
                ring_theta[slot] = 1.0
                if step >= delay_steps:
                    old = (step - delay_steps) % ring_size
                    on_a = ring_on[old]
                    theta_a = ring_theta[old]
                    on_b = ring_on[(step - delay_steps + 1) % ring_size]
                else:
                    on_a = 0.0
                    theta_a = 1.0
                    on_b = 0.0
            target_a = on_a * level
            c1 = lag_state if lag > 0.0 else target_a
            if j == 0:
                rr = (x - ub1) - r_eq
                sum_r2 += rr * rr
                f_out, _ = force(laws, q, p, select(laws, p, cc_off, cc_on, c1), x - ub1, v - vb1, v, y, z)
                if not (abs(rr) < DIVERGENCE_LIMIT and abs(f_out) < 1e15):
                    return STATUS_DIVERGED, k, sum_r2
                if store:
                    hist[OUT_DISPLACEMENT, k] = x - r_eq
                    hist[OUT_VELOCITY, k] = v
                    hist[OUT_RELATIVE_DISPLACEMENT, k] = rr
                    hist[OUT_RELATIVE_VELOCITY, k] = v - vb1
                    hist[OUT_FORCE, k] = f_out
                    hist[OUT_COMMAND, k] = c1
            if k == n - 1:
                break
            mm = m0 + 1
            me = m0 + 2
            ubm = cu[mm, 0] * u0 + cu[mm, 1] * v0 + cu[mm, 2] * u1 + cu[mm, 3] * v1
            vbm = cv[mm, 0] * u0 + cv[mm, 1] * v0 + cv[mm, 2] * u1 + cv[mm, 3] * v1
            ube = cu[me, 0] * u0 + cu[me, 1] * v0 + cu[me, 2] * u1 + cu[me, 3] * v1
            vbe = cv[me, 0] * u0 + cv[me, 1] * v0 + cv[me, 2] * u1 + cv[me, 3] * v1
            xs = x
            vs = v
            ys = y
            zs = z
            lag_start = lag_state
            if theta_a < 1.0 and on_b != on_a:
                # The delayed law switches inside this sub-step, at a known fraction.
                target_last = on_b * level
                x, v, y, z, lag_state = _two_pieces(laws, q, p, cc_off, cc_on, xs, vs, ys, zs, h, theta_a, j * dtau, dtau,
                                                    period, u0, v0, u1, v1, lag_start, lag, target_a,
                                                    target_last)
            else:
                target_last = target_a
                if lag > 0.0:
                    cq = target_a + (lag_start - target_a) * decay_quarter
                    cm = target_a + (lag_start - target_a) * decay_mid
                    ce = target_a + (lag_start - target_a) * decay_end
                else:
                    cq = target_a
                    cm = target_a
                    ce = target_a
                x, v, y, z = _piece(laws, q, p, cc_off, cc_on, xs, vs, ys, zs, h, ub1, vb1, ubm, vbm, ube,
                                    vbe, c1, cq, cm, ce)
                if lag > 0.0:
                    lag_state = ce
            if switching:
                on_end = 1.0 if v * (v - vbe) > 0.0 else 0.0
                if on_end != on0:
                    theta = crossing_fraction(vs, vs - vb1, v, v - vbe)
                    if delay_steps == 0:
                        # Event location: redo the sub-step switching at the crossing. The
                        # second part is not split again (a sliding motion chatters at the
                        # sub-step rate, averaging to the Filippov solution).
                        target_last = on_end * level
                        x, v, y, z, lag_state = _two_pieces(laws, q, p, cc_off, cc_on, xs, vs, ys, zs, h, theta, j * dtau,
                                                            dtau, period, u0, v0, u1, v1, lag_start, lag,
                                                            target_a, target_last)
                    else:
                        ring_theta[step % ring_size] = theta
            if j == half_j:
                if half_at_end:
                    v_half = v
                else:
                    # Mid-point of this sub-step: cubic Hermite of v with the accelerations
                    # at both ends (third order, the RK4 dense output).
                    rs = xs - ub1
                    f_s, _ = force(laws, q, p, select(laws, p, cc_off, cc_on, c1), rs, vs - vb1, vs, ys, zs)
                    a_s = -(f_s + stiffness * rs) / mass
                    re = x - ube
                    c_e = lag_state if lag > 0.0 else target_last
                    f_e, _ = force(laws, q, p, select(laws, p, cc_off, cc_on, c_e), re, v - vbe, v, y, z)
                    a_e = -(f_e + stiffness * re) / mass
                    v_half = 0.5 * (vs + v) + 0.125 * h * (a_s - a_e)
                # Mean acceleration over [t_k - T/2, t_k + T/2] (first sample: [t_0, t_0 + T/2]).
                if k == 0:
                    acc[k] = (v_half - v_sample) / (0.5 * period)
                else:
                    acc[k] = (v_half - v_half_prev) / period
                v_half_prev = v_half
            step += 1
        if k == n - 1:
            acc[k] = (v_sample - v_half_prev) / (0.5 * period)
        if store:
            hist[OUT_ACCELERATION, k] = acc[k]
    return STATUS_OK, n, sum_r2


@njit(INTEGRATE_BATCH, parallel=True, **_NJIT)
def integrate_batch(laws, switching, command_is_level, designs, p, u, ud, fs, substeps, delay_steps, lag, acc, sum_r2, status, index):
    """Simulate many candidates (rows of `designs`) in parallel over the candidates.

    Each row is exactly :func:`integrate_unit` without the stored history, so a candidate's
    numbers are bit-identical to a single run of it.

    Parameters
    ----------
    designs : numpy.ndarray
        (n_candidates, Q_SIZE) design vectors.
    acc : numpy.ndarray
        (n_candidates, n) output accelerations [m/s^2].
    sum_r2, status, index : numpy.ndarray
        (n_candidates,) outputs, as returned by :func:`integrate_unit`.
    """
    dummy = np.empty((OUT_ROWS, 0))
    for i in prange(designs.shape[0]):
        q = (designs[i, Q_MASS], designs[i, Q_STIFFNESS], designs[i, Q_LEVEL], designs[i, Q_DAMPERS])
        st, k, s2 = integrate_unit(laws, switching, command_is_level, q, p, u, ud, fs, substeps, delay_steps, lag,
                                   False, dummy, acc[i])
        status[i] = st
        index[i] = k
        sum_r2[i] = s2


@njit(IMPOSED_STROKE, **_NJIT)
def imposed_stroke(laws, p, command, r, rd, fs, substeps):
    """Force of one MR damper driven by an imposed relative motion at a constant command.

    The internal states start at rest (y = r(0), z = 0) and are integrated with the scheme of
    :func:`integrate_unit` (RK4 for y, stage updates of z); the relative motion is
    interpolated like the base motion.

    Parameters
    ----------
    laws : tuple
        The damper model's compiled laws (``DamperModel.laws``).
    p : tuple of float
        Damper parameter vector.
    command : float
        Constant command [V or A].
    r, rd : numpy.ndarray
        Relative displacement [m] and velocity [m/s] at the samples.
    fs : float
        Sampling rate [1/s].
    substeps : int
        Sub-steps per sample interval.

    Returns
    -------
    force : numpy.ndarray
        Damper force at the samples [N].
    z : numpy.ndarray
        Hysteretic variable / bristle deflection at the samples [m].
    """
    n = r.shape[0]
    h = 1.0 / (fs * substeps)
    hh = 0.5 * h
    cu, cv = hermite_tables(fs, substeps)
    q = (1.0, 0.0, 0.0, 1.0)
    cc = prepare(laws, p, command)
    force_out = np.empty(n)
    zs = np.empty(n)
    y = r[0]
    z = 0.0
    for k in range(n):
        r0 = r[k]
        v0 = rd[k]
        if k + 1 < n:
            r1 = r[k + 1]
            v1 = rd[k + 1]
        else:
            r1 = r0
            v1 = v0
        for j in range(substeps):
            m0 = 2 * j
            ra = cu[m0, 0] * r0 + cu[m0, 1] * v0 + cu[m0, 2] * r1 + cu[m0, 3] * v1
            va = cv[m0, 0] * r0 + cv[m0, 1] * v0 + cv[m0, 2] * r1 + cv[m0, 3] * v1
            f1, yd1 = force(laws, q, p, cc, ra, va, va, y, z)
            if j == 0:
                force_out[k] = f1
                zs[k] = z
            if k == n - 1:
                break
            mm = m0 + 1
            me = m0 + 2
            rm = cu[mm, 0] * r0 + cu[mm, 1] * v0 + cu[mm, 2] * r1 + cu[mm, 3] * v1
            vm = cv[mm, 0] * r0 + cv[mm, 1] * v0 + cv[mm, 2] * r1 + cv[mm, 3] * v1
            re = cu[me, 0] * r0 + cu[me, 1] * v0 + cu[me, 2] * r1 + cu[me, 3] * v1
            ve = cv[me, 0] * r0 + cv[me, 1] * v0 + cv[me, 2] * r1 + cv[me, 3] * v1
            y2 = y + hh * yd1
            zm = law_z_mid(laws, p, cc, cc, rm, vm, y2, z, hh, 0.5 * (va + vm))
            _, yd2 = force(laws, q, p, cc, rm, vm, vm, y2, zm)
            y3 = y + hh * yd2
            _, yd3 = force(laws, q, p, cc, rm, vm, vm, y3, zm)
            y4 = y + h * yd3
            z = law_z_end(laws, p, cc, cc, re, ve, y4, z, zm, h, vm)
            _, yd4 = force(laws, q, p, cc, re, ve, ve, y4, z)
            y = y + (h / 6.0) * (yd1 + 2.0 * yd2 + 2.0 * yd3 + yd4)
    return force_out, zs


@njit(**_NJIT)
def sum_of_squares(values):
    """Sum of squares accumulated in sample order (the order the kernels use) [unit^2]."""
    total = 0.0
    for i in range(values.shape[0]):
        total += values[i] * values[i]
    return total


# The built-in path inlines the models' laws (simulation/laws.py, models/): recompile the kernels
# when those files change (numba tracks only this file).
flush_if_dependencies_changed(
    [obj for obj in list(globals().values())
     if hasattr(obj, "py_func") and getattr(obj.py_func, "__module__", None) == __name__],
    _laws_module.model_files(),
)
