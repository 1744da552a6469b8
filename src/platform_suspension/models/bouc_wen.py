"""The modified Bouc-Wen MR damper (Spencer et al. 1997; the study's Eq. 8-15), defined once.

``F_MR = c1 y' + k1 (r - x0)`` (Eq. 8), ``y' = [alpha z + c0 r' + k0 (r - y)] / (c0 + c1)``
(Eq. 9), ``z' = -gamma |w| z |z|^(n-1) - beta w |z|^n + A w`` with ``w = r' - y'`` (Eq. 10-12),
``alpha = alpha_a + alpha_b I``, ``c0 = c0a + c0b I``, ``c1 = c1a + c1b I`` (Eq. 13-15), I the
command [V or A]. States: y (explicit, RK4) and z (stiff).

The hysteretic variable z is stiff: it relaxes onto its envelope at about
``n (gamma + beta) z_max |w| ~ 1e4-1e5 1/s`` and, through y', at ``A alpha / (c0 + c1)``
(1.7e3 1/s for the SD-1000 at 2.25 V), far above what an explicit step can follow. Its update
over a step with the kinematics held is backward Euler (:func:`bouc_wen_z_update`), solved by
Newton's method inside an explicit bracket of the root: L-stable, z lands on its envelope
however large the step and never overshoots it. The scheme combines three updates into a
second-order extrapolation (:func:`z_end`).

Parameter vector (:func:`bouc_wen_vector`): ``[c0a, c0b, c1a, c1b, k0, k1, x0, alpha_a,
alpha_b, gamma, beta, A, n, z_max]`` (z_max derived), force-size factor applied before packing
(:meth:`DamperParameterSet.scaled_parameters`).

References
----------
.. [1] The study, Eq. 8-15.
.. [2] Spencer B.F., Dyke S.J., Sain M.K., Carlson J.D. (1997). Phenomenological model for
   magnetorheological dampers. J. Eng. Mech. 123(3), 230-238.
.. [3] Hairer E., Wanner G. (1996). Solving Ordinary Differential Equations II: Stiff and
   Differential-Algebraic Problems, 2nd ed., Springer (backward Euler, L-stability,
   extrapolation of the implicit Euler method).
"""

from __future__ import annotations

import math

from numba import njit

from . import damper_model as dm
from .damper_model import PARAMETER_VECTOR_SIZE, DamperModel

# Parameter vector layout.
BW_C0A, BW_C0B, BW_C1A, BW_C1B, BW_K0, BW_K1, BW_X0 = 0, 1, 2, 3, 4, 5, 6
BW_ALPHA_A, BW_ALPHA_B, BW_GAMMA, BW_BETA, BW_A, BW_N = 7, 8, 9, 10, 11, 12
BW_ZMAX = 13  # derived: envelope of z, (A / (gamma + beta))^(1/n) [m]
BW_KEYS = ("c0a", "c0b", "c1a", "c1b", "k0", "k1", "x0", "alpha_a", "alpha_b", "gamma", "beta", "A", "n")
BW_UNITS = ("N s/m", "N s/(m cmd)", "N s/m", "N s/(m cmd)", "N/m", "N/m", "m", "N/m", "N/(m cmd)", "1/m^2",
            "1/m^2", "-", "-")

_NJIT = dict(cache=True, fastmath=False, nogil=True)


def bouc_wen_vector(parameters) -> tuple:
    """Pack a Bouc-Wen parameter mapping (SI, force-size factor applied) for the compiled code.

    Returns
    -------
    tuple of float
        :data:`PARAMETER_VECTOR_SIZE` values: the parameters in ``BW_KEYS`` order followed by the
        derived envelope of the hysteretic variable, ``z_max = (A / (gamma + beta))^(1/n)`` [m].
    """
    values = [float(parameters[key]) for key in BW_KEYS]
    a_coef, gamma, beta, n = (float(parameters[key]) for key in ("A", "gamma", "beta", "n"))
    values.append((a_coef / (gamma + beta)) ** (1.0 / n))
    return tuple(values)


@njit(**_NJIT)
def bouc_wen_coefficients(p, command):
    """Command-dependent coefficients (alpha, c0, c1) of the modified Bouc-Wen model (Eq. 13-15).

    Parameters
    ----------
    p : tuple or numpy.ndarray
        Bouc-Wen parameter vector.
    command : float
        Damper command [V or A, the set's unit].

    Returns
    -------
    alpha [N/m], c0 [N s/m], c1 [N s/m]
    """
    alpha = p[BW_ALPHA_A] + p[BW_ALPHA_B] * command
    c0 = p[BW_C0A] + p[BW_C0B] * command
    c1 = p[BW_C1A] + p[BW_C1B] * command
    return alpha, c0, c1


@njit(**_NJIT)
def bouc_wen_prepare(p, command):
    """Coefficients of the Bouc-Wen damper at one command, prepared for repeated use.

    The inner loops evaluate the damper many times at the same command (the on-off law has
    two values); preparing them once saves the divisions.

    Returns
    -------
    tuple of 7 float
        ``(command, alpha, c0, c1, 1 / (c0 + c1), b = alpha / (c0 + c1), 1 / b or 0)``.
    """
    alpha, c0, c1 = bouc_wen_coefficients(p, command)
    inv_csum = 1.0 / (c0 + c1)
    b = alpha * inv_csum
    inv_b = 1.0 / b if b > 0.0 else 0.0
    return (command, alpha, c0, c1, inv_csum, b, inv_b)


@njit(**_NJIT)
def bouc_wen_z_rate(z, w0, b, gamma, beta, a_coef, n):
    """z' of the Bouc-Wen model and its derivative in z, with w = w0 - b z (Eq. 11-12)."""
    w = w0 - b * z
    az = abs(z)
    # |z|^(n-1) of n = 1 or 2 (the published sets: n = 2) as a product, of any other n by pow. A
    # test n == 2.0 would not do: the compiler folds its branch into pow(|z|, n - 1), which equals
    # |z| there, and calls pow (about a third of a Bouc-Wen run's time) at every evaluation.
    if 1.0 <= n <= 2.0 and n == math.floor(n):
        p1 = 1.0
        for _ in range(int(n) - 1):
            p1 *= az
    else:
        p1 = az ** (n - 1.0)
    pn = az * p1
    sw = 1.0 if w > 0.0 else (-1.0 if w < 0.0 else 0.0)
    sz = 1.0 if z > 0.0 else (-1.0 if z < 0.0 else 0.0)
    aw = abs(w)
    f = -gamma * aw * sz * pn - beta * w * pn + a_coef * w
    df = (gamma * b * sw * sz * pn - gamma * aw * n * p1 + beta * b * pn
          - beta * w * n * p1 * sz - a_coef * b)
    return f, df


@njit(**_NJIT)
def bouc_wen_z_update_prepared(p, cc, r, rdot, y, z0, dt):
    """:func:`bouc_wen_z_update` with coefficients from :func:`bouc_wen_prepare`."""
    return bouc_wen_z_solve(p, cc, r, rdot, y, z0, dt, math.nan)


@njit(**_NJIT)
def bouc_wen_z_solve(p, cc, r, rdot, y, z0, dt, guess):
    """Backward Euler update of z (:func:`bouc_wen_z_update`) from an initial guess.

    `guess` (NaN: the explicit Euler step) is clipped into the root's bracket; a guess close
    to the root saves Newton iterations, the result does not depend on it beyond the
    solver's tolerance.
    """
    if dt <= 0.0:
        return z0
    c1 = cc[3]
    inv_csum = cc[4]
    b = cc[5]
    inv_b = cc[6]
    w0 = (c1 * rdot - p[BW_K0] * (r - y)) * inv_csum
    zmax = p[BW_ZMAX]
    w_start = w0 - b * z0
    if w_start > 0.0:
        lo = z0
        hi = zmax
        if b > 0.0 and w0 * inv_b < hi:
            hi = w0 * inv_b
        if hi < lo:  # z0 on or (by rounding) beyond the envelope
            hi = lo
    elif w_start < 0.0:
        hi = z0
        lo = -zmax
        if b > 0.0 and w0 * inv_b > lo:
            lo = w0 * inv_b
        if lo > hi:
            lo = hi
    else:
        return z0
    gamma = p[BW_GAMMA]
    beta = p[BW_BETA]
    a_coef = p[BW_A]
    n = p[BW_N]
    if guess == guess:
        z = guess
    else:
        # The explicit Euler step (in the stiff case it overshoots onto the envelope or the
        # w = 0 point, next to the root).
        f, df = bouc_wen_z_rate(z0, w0, b, gamma, beta, a_coef, n)
        z = z0 + dt * f
    if z < lo:
        z = lo
    elif z > hi:
        z = hi
    # R' >= 1 on the bracket, so |R| bounds the error in z.
    tol = 1e-12 * zmax
    for _ in range(60):
        f, df = bouc_wen_z_rate(z, w0, b, gamma, beta, a_coef, n)
        res = z - z0 - dt * f
        if abs(res) <= tol:
            break
        if res < 0.0:
            lo = z
        else:
            hi = z
        z_new = z - res / (1.0 - dt * df)
        if not (lo <= z_new <= hi):
            z_new = 0.5 * (lo + hi)
        if z_new == z:
            break
        z = z_new
    return z


@njit(**_NJIT)
def bouc_wen_z_update(p, command, r, rdot, y, z0, dt):
    """Hysteretic variable z after ``dt`` by backward Euler, kinematics held (Eq. 10-12).

    Solves ``R(z) = z - z0 - dt f(z) = 0`` with
    ``f = -gamma |w| z |z|^(n-1) - beta w |z|^n + A w`` and
    ``w = r' - y'(z) = (c1 r' - k0 (r - y) - alpha z) / (c0 + c1)``.

    The root is bracketed without search: if w(z0) > 0 it lies between z0 and the smaller of
    the point where w vanishes (``w0 / b``, ``b = alpha / (c0 + c1)``) and the envelope
    ``z_max = (A / (gamma + beta))^(1/n)`` (R <= 0 at z0, R >= 0 at either end; symmetrically
    for w(z0) < 0). On that bracket the sign of w is fixed and, for gamma >= |beta|,
    ``R' >= 1``, so Newton's method kept inside the bracket (bisection when a step leaves it)
    converges in a few iterations, and |z| never exceeds z_max.

    Parameters
    ----------
    p : tuple or numpy.ndarray
        Bouc-Wen parameter vector.
    command : float
        Damper command [V or A].
    r, rdot : float
        Relative displacement [m] and velocity [m/s] at the end of the step.
    y : float
        Internal displacement y [m] at the end of the step.
    z0 : float
        Hysteretic variable at the start of the step [m].
    dt : float
        Step [s], >= 0 (0 returns z0).

    Returns
    -------
    float
        z at the end of the step [m].
    """
    return bouc_wen_z_update_prepared(p, bouc_wen_prepare(p, command), r, rdot, y, z0, dt)


@njit(**_NJIT)
def bouc_wen_force_prepared(p, cc, r, rdot, y, z):
    """:func:`bouc_wen_force` with coefficients from :func:`bouc_wen_prepare`."""
    ydot = (cc[1] * z + cc[2] * rdot + p[BW_K0] * (r - y)) * cc[4]
    return cc[3] * ydot + p[BW_K1] * (r - p[BW_X0]), ydot


@njit(**_NJIT)
def bouc_wen_force(p, command, r, rdot, y, z):
    """Force of the modified Bouc-Wen damper and the rate of its internal displacement.

    ``y' = [alpha z + c0 r' + k0 (r - y)] / (c0 + c1)`` (Eq. 9),
    ``F_MR = c1 y' + k1 (r - x0)`` (Eq. 8).

    Parameters
    ----------
    p : tuple or numpy.ndarray
        Bouc-Wen parameter vector.
    command : float
        Damper command [V or A].
    r, rdot : float
        Relative displacement [m] and velocity [m/s].
    y, z : float
        Internal displacement [m] and hysteretic variable [m].

    Returns
    -------
    force [N], ydot [m/s]
    """
    return bouc_wen_force_prepared(p, bouc_wen_prepare(p, command), r, rdot, y, z)


# --------------------------------------------------------------------------- the definition's laws

@njit(dm.PREPARE_SIGNATURE, **_NJIT)
def prepare(p, command):
    """Coefficients at a command (:func:`bouc_wen_prepare`)."""
    return bouc_wen_prepare(p, command)


@njit(dm.FORCE_SIGNATURE, **_NJIT)
def force(p, cc, r, rdot, v_abs, level, y, z):
    """Force [N] and y' [m/s] (Eq. 8-9); the command is in `cc`."""
    return bouc_wen_force_prepared(p, cc, r, rdot, y, z)


@njit(dm.Z_MID_SIGNATURE, **_NJIT)
def z_mid(p, cc_quarter, cc_mid, r, rdot, y, z0, dt, s_mid):
    """z at the step's mid-point: backward Euler at the mid-point stage's kinematics."""
    return bouc_wen_z_update_prepared(p, cc_mid, r, rdot, y, z0, dt)


@njit(dm.Z_END_SIGNATURE, **_NJIT)
def z_end(p, cc_end, cc_mid, r, rdot, y, z0, zm, dt, s_mid):
    """z at the end of the step: backward Euler extrapolated (Richardson).

    ``2 BE(BE(z0, dt/2), dt/2) - BE(z0, dt)`` (the first half step is the mid-point value
    `zm`), limited to the envelope: second order and L-stable (its amplification tends to 0
    as the relaxation rate grows).
    """
    half = 0.5 * dt
    z_two = bouc_wen_z_solve(p, cc_end, r, rdot, y, zm, half, 2.0 * zm - z0)
    z_one = bouc_wen_z_solve(p, cc_end, r, rdot, y, z0, dt, z_two)
    z = 2.0 * z_two - z_one
    zmax = p[BW_ZMAX]
    if z > zmax:
        z = zmax
    elif z < -zmax:
        z = -zmax
    return z


@njit(dm.STATIC_OFFSET_SIGNATURE, **_NJIT)
def static_offset(p, total_stiffness):
    """Static relative displacement of a unit: the accumulator preload ``k1 x0 / (4k + k1)`` [m]."""
    return p[BW_K1] * p[BW_X0] / (total_stiffness + p[BW_K1])


@njit(**_NJIT)
def z_rate(p, cc, r, rdot, y, z):
    """z' of Eq. 10-12 at ``w = r' - y'`` (ODE form, for the SciPy reference) [m/s]."""
    ydot = (cc[1] * z + cc[2] * rdot + p[BW_K0] * (r - y)) * cc[4]
    return bouc_wen_z_rate(z, rdot - ydot, 0.0, p[BW_GAMMA], p[BW_BETA], p[BW_A], p[BW_N])[0]


def fastest_rate(parameters, command, mass, n_dampers=1) -> float:
    """Damping rate ``c1(I) / m`` of a unit of `mass` [1/s] (the default step keeps it small).

    The rate of one damper: the step study that set the default sub-steps used it so.
    """
    return (parameters["c1a"] + parameters["c1b"] * command) / mass


BOUC_WEN = DamperModel(
    name="bouc-wen",
    force=force,
    level="command",
    level_unit="V or A (the parameter set's unit)",
    parameters=BW_KEYS + ("z_max",),
    parameter_units=BW_UNITS + ("m",),
    command_law="on-off skyhook",
    internal_states=("y", "z"),
    prepare=prepare,
    z_mid=z_mid,
    z_end=z_end,
    static_offset=static_offset,
    z_rate=z_rate,
    z_tolerance=1e-10,  # z lives on a +-1e-2 m envelope; tighter only costs the adaptive solver steps
    fastest_rate=fastest_rate,
    description="modified Bouc-Wen MR damper (Spencer et al. 1997), discrete skyhook command",
    kernel_code=dm.BOUC_WEN_CODE,
    references=("The study, Eq. 8-15", "Spencer, Dyke, Sain, Carlson (1997), J. Eng. Mech. 123(3)"),
)
