"""The LuGre MR damper (RD-1097-01 class; the study's Eq. 16-26), defined once.

``F_LG = sigma0 z + sigma1 z' + sigma2 s`` (Eq. 17), ``z' = s - sigma0 |s| z / g(s)`` (Eq. 18),
``g(s) = F_C + (F_S - F_C) exp(-(s / v_S)^2)`` (Eq. 19), ``F_C(I) = F0 + A_C L(I / B_C)`` with L
the Langevin function (Eq. 22), and ``sigma_i``, ``F_S``, ``v_S`` linear in the command I
(Eq. 20-26). State: the bristle deflection z (stiff).

``z' = s - lambda z`` with ``lambda = sigma0 |s| / g(s)`` is linear in z at a held relative
velocity s, so its update over a step is the exact solution
``z = z0 + (s - lambda z0) dt phi(lambda dt)``, ``phi(x) = (1 - exp(-x)) / x``; with s and the
command at the step's mid-point it is second-order accurate (exponential mid-point rule).

Parameter vector (:func:`lugre_vector`): ``[sigma0a, sigma0b, sigma1a, sigma1b, sigma2a,
sigma2b, F0, A_C, B_C, F_SA, F_SB, v_sA, v_sB, 0]``.

References
----------
.. [1] The study, Eq. 16-26.
.. [2] Canudas de Wit C., Olsson H., Astrom K.J., Lischinsky P. (1995). A new model for
   control of systems with friction. IEEE Trans. Autom. Control 40(3), 419-425.
.. [3] Hochbruck M., Ostermann A. (2010). Exponential integrators. Acta Numerica 19, 209-286.
"""

from __future__ import annotations

import math

from numba import njit

from . import damper_model as dm
from .damper_model import PARAMETER_VECTOR_SIZE, DamperModel

# Parameter vector layout.
LG_SIGMA0A, LG_SIGMA0B, LG_SIGMA1A, LG_SIGMA1B, LG_SIGMA2A, LG_SIGMA2B = 0, 1, 2, 3, 4, 5
LG_F0, LG_AC, LG_BC, LG_FSA, LG_FSB, LG_VSA, LG_VSB = 6, 7, 8, 9, 10, 11, 12
LG_KEYS = ("sigma0a", "sigma0b", "sigma1a", "sigma1b", "sigma2a", "sigma2b",
           "F0", "A_C", "B_C", "F_SA", "F_SB", "v_sA", "v_sB")
LG_UNITS = ("N/(m A)", "N/m", "N s/(m A)", "N s/m", "N s/(m A)", "N s/m", "N", "N", "A", "N/A", "N", "m/(s A)",
            "m/s")

_NJIT = dict(cache=True, fastmath=False, nogil=True)


def lugre_vector(parameters) -> tuple:
    """Pack a LuGre parameter mapping (SI, force-size factor applied) for the compiled code.

    Returns
    -------
    tuple of float
        :data:`PARAMETER_VECTOR_SIZE` values: the parameters in ``LG_KEYS`` order, then zeros.
    """
    values = [float(parameters[key]) for key in LG_KEYS]
    return tuple(values + [0.0] * (PARAMETER_VECTOR_SIZE - len(values)))


@njit(**_NJIT)
def langevin(x):
    """Langevin function ``L(x) = coth(x) - 1/x`` (0 at 0, slope 1/3, -> 1 as x -> inf)."""
    ax = abs(x)
    if ax < 1e-2:
        # Series (error < 1e-17): the closed form loses digits to cancellation near 0.
        x2 = x * x
        return x * (1.0 / 3.0 - x2 * (1.0 / 45.0 - x2 * (2.0 / 945.0)))
    return 1.0 / math.tanh(x) - 1.0 / x


@njit(**_NJIT)
def lugre_coulomb_force(p, command):
    """Coulomb force of the LuGre MR damper, ``F_C(I) = F0 + A_C L(I / B_C)`` [N] (Eq. 22)."""
    return p[LG_F0] + p[LG_AC] * langevin(command / p[LG_BC])


@njit(**_NJIT)
def lugre_prepare(p, command):
    """Coefficients of the LuGre damper at one command, prepared for repeated use.

    Returns
    -------
    tuple of 7 float
        ``(command, sigma0, sigma1, sigma2, F_C, F_S - F_C, 1 / v_S)`` (Eq. 19-26).
    """
    sigma0 = p[LG_SIGMA0A] * command + p[LG_SIGMA0B]
    sigma1 = p[LG_SIGMA1A] * command + p[LG_SIGMA1B]
    sigma2 = p[LG_SIGMA2A] * command + p[LG_SIGMA2B]
    fc = lugre_coulomb_force(p, command)
    fs = p[LG_FSA] * command + p[LG_FSB]
    vs = p[LG_VSA] * command + p[LG_VSB]
    return (command, sigma0, sigma1, sigma2, fc, fs - fc, 1.0 / vs)


@njit(**_NJIT)
def lugre_rate_coefficient(cc, s):
    """lambda = sigma0 |s| / g(s), g(s) = F_C + (F_S - F_C) exp(-(s / v_S)^2)."""
    q = s * cc[6]
    return cc[1] * abs(s) / (cc[4] + cc[5] * math.exp(-q * q))


@njit(**_NJIT)
def lugre_z_update_prepared(cc, s, z0, dt):
    """:func:`lugre_z_update` with coefficients from :func:`lugre_prepare`."""
    if dt <= 0.0:
        return z0
    lam = lugre_rate_coefficient(cc, s)
    x = lam * dt
    phi = 1.0 if x < 1e-12 else -math.expm1(-x) / x
    return z0 + (s - lam * z0) * dt * phi


@njit(**_NJIT)
def lugre_z_update(p, command, s, z0, dt):
    """Bristle deflection z after ``dt`` at a held relative velocity s (exact; Eq. 18).

    ``z' = s - lambda z``, ``lambda = sigma0 |s| / g(s)``, so
    ``z = z0 + (s - lambda z0) dt phi(lambda dt)`` with ``phi(x) = (1 - e^-x) / x``.

    Parameters
    ----------
    p : tuple or numpy.ndarray
        LuGre parameter vector.
    command : float
        Damper command [A].
    s : float
        Relative velocity [m/s] held over the step (for second order, the step's mid-point
        value).
    z0 : float
        Bristle deflection at the start of the step [m].
    dt : float
        Step [s], >= 0.

    Returns
    -------
    float
        z at the end of the step [m].
    """
    return lugre_z_update_prepared(lugre_prepare(p, command), s, z0, dt)


@njit(**_NJIT)
def lugre_force_prepared(cc, s, z):
    """:func:`lugre_force` with coefficients from :func:`lugre_prepare`."""
    zdot = s - lugre_rate_coefficient(cc, s) * z
    return cc[1] * z + cc[2] * zdot + cc[3] * s, zdot


@njit(**_NJIT)
def lugre_force(p, command, s, z):
    """Force of one LuGre MR damper and its bristle rate (Eq. 17-18).

    ``F_LG = sigma0 z + sigma1 z' + sigma2 s``, ``z' = s - sigma0 |s| z / g(s)``.

    Parameters
    ----------
    p : tuple or numpy.ndarray
        LuGre parameter vector.
    command : float
        Damper command [A].
    s : float
        Relative velocity [m/s].
    z : float
        Bristle deflection [m].

    Returns
    -------
    force [N], zdot [m/s]
    """
    return lugre_force_prepared(lugre_prepare(p, command), s, z)


# --------------------------------------------------------------------------- the definition's laws

@njit(dm.PREPARE_SIGNATURE, **_NJIT)
def prepare(p, command):
    """Coefficients at a command (:func:`lugre_prepare`)."""
    return lugre_prepare(p, command)


@njit(dm.FORCE_SIGNATURE, **_NJIT)
def force(p, cc, r, rdot, v_abs, level, y, z):
    """Force of one damper [N] (Eq. 17); no explicit internal state."""
    f, _ = lugre_force_prepared(cc, rdot, z)
    return f, 0.0


@njit(dm.Z_MID_SIGNATURE, **_NJIT)
def z_mid(p, cc_quarter, cc_mid, r, rdot, y, z0, dt, s_mid):
    """z over the first half step: exact at the half step's mean velocity and command."""
    return lugre_z_update_prepared(cc_quarter, s_mid, z0, dt)


@njit(dm.Z_END_SIGNATURE, **_NJIT)
def z_end(p, cc_end, cc_mid, r, rdot, y, z0, zm, dt, s_mid):
    """z over the whole step: exact at the step's mid-point velocity and command."""
    return lugre_z_update_prepared(cc_mid, s_mid, z0, dt)


@njit(**_NJIT)
def z_rate(p, cc, r, rdot, y, z):
    """Bristle rate z' of Eq. 18 (ODE form, for the SciPy reference) [m/s]."""
    return rdot - lugre_rate_coefficient(cc, rdot) * z


def fastest_rate(parameters, command, mass, n_dampers=1) -> float:
    """Bristle stick frequency and damping rate of a unit of `mass` [1/s], the larger."""
    sigma0 = parameters["sigma0a"] * command + parameters["sigma0b"]
    damping = ((parameters["sigma1a"] + parameters["sigma2a"]) * command + parameters["sigma1b"]
               + parameters["sigma2b"])
    return max(math.sqrt(n_dampers * sigma0 / mass), n_dampers * damping / mass)


LUGRE = DamperModel(
    name="lugre",
    force=force,
    level="command",
    level_unit="A (the parameter set's unit)",
    parameters=LG_KEYS + ("unused",),
    parameter_units=LG_UNITS + ("-",),
    command_law="on-off skyhook",
    internal_states=("z",),
    prepare=prepare,
    z_mid=z_mid,
    z_end=z_end,
    z_rate=z_rate,
    fastest_rate=fastest_rate,
    description="LuGre friction MR damper (RD-1097-01 class), discrete skyhook command",
    kernel_code=dm.LUGRE_CODE,
    references=("The study, Eq. 16-26", "Canudas de Wit, Olsson, Astrom, Lischinsky (1995)"),
)
