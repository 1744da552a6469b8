"""Compiled kernels of the 3-DOF plate (equations, scheme and references: :mod:`.plate`).

Kinematics of the attachment points, the springs' resultant, the accelerations, the RK4 pieces
split where dampers switch, the static equilibrium, one run and a parallel batch; each entry
point compiled for the damper laws as built-in codes and as function values (:mod:`.laws`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numba import types as nt

from ..models.damper_model import PARAMETERS
from . import kernels
from . import laws as laws_module
from .compiled_cache import flush_if_dependencies_changed
from .kernels import CODE, LAWS, crossing_fraction, hermite_at, lagged_command, prepare, select
from .laws import law_force, law_z_end, law_z_mid
from .plate_layout import (
    D_K, D_LEVEL, OUT_ALPHA, OUT_COM_X, OUT_COM_Y, OUT_FIXED, OUT_OMEGA, OUT_SEAT_ACC_X, OUT_SEAT_ACC_Y,
    OUT_SEAT_X, OUT_SEAT_Y, OUT_THETA, P_ABSOLUTE_VELOCITY, P_COMMAND, P_DEFLECTION, P_FORCE,
    P_RELATIVE_VELOCITY, P_ROWS, S_THETA, S_X, S_Y,
)

_NJIT = dict(cache=True, fastmath=False, nogil=True)

# Signatures of the entry points (explicit, so the damper laws are typed as function values).
_VEC, _MAT, _IVEC = nt.float64[::1], nt.float64[:, ::1], nt.int64[::1]
_PAIR_PARAMS = nt.UniTuple(PARAMETERS, 2)
_FLAGS = nt.boolean[:, ::1]
_FORMS = (CODE, LAWS)  # the laws as built-in codes, or as function values (kernels.py)
STATIC_EQUILIBRIUM = [_VEC(nt.UniTuple(L, 2), _VEC, nt.float64, nt.float64, _PAIR_PARAMS, _MAT, _IVEC, _MAT, _VEC)
                      for L in _FORMS]
INTEGRATE_PLATE = [nt.Tuple((nt.int64, nt.int64))(
    nt.UniTuple(L, 2), _FLAGS, _VEC, nt.float64, nt.float64, _PAIR_PARAMS, _MAT, _IVEC, _MAT, _VEC, _VEC, _MAT,
    nt.float64, nt.int64, _IVEC, _VEC, nt.boolean, _MAT, _MAT, _VEC) for L in _FORMS]
INTEGRATE_PLATE_BATCH = [nt.none(
    L, L, _FLAGS, _MAT, nt.float64, nt.float64, PARAMETERS, PARAMETERS, _MAT, _IVEC, _MAT, _VEC, _VEC, _MAT,
    nt.float64, nt.int64, _IVEC, _VEC, nt.float64[:, :, ::1], _MAT, _IVEC, _IVEC) for L in _FORMS]


# --------------------------------------------------------------------------- kernels

@njit(**_NJIT)
def _attachment_kinematics(axis, dx, dy, cth, sth, xc, yc, vx, vy, om, ubx, uby, vbx, vby):
    """Deflection, its rate, absolute velocity along the axis and lever arm of one unit."""
    rx = cth * dx - sth * dy
    ry = sth * dx + cth * dy
    if axis == 0:
        vabs = vx - om * ry
        return xc + rx - dx - ubx, vabs - vbx, vabs, -ry
    vabs = vy + om * rx
    return yc + ry - dy - uby, vabs - vby, vabs, rx


# Spring moments of one axis: sums over its springs of share, share d_x, share d_y,
# share d_x^2, share d_y^2, share d_x d_y (d relative to the centre of mass).
M_S0, M_SX, M_SY, M_SXX, M_SYY, M_SXY = 0, 1, 2, 3, 4, 5
M_SIZE = 6


@njit(**_NJIT)
def _spring_forces(sm, kx, ky, xr, yr, cth, sth):
    """Resultant force and moment of all springs, from the layout's spring moments.

    A spring along x at d deflects by ``xr + (c - 1) d_x - s d_y`` (xr = x_c - u) and pulls
    with lever ``-(s d_x + c d_y)``; along y, ``yr + s d_x + (c - 1) d_y`` with lever
    ``c d_x - s d_y``. Summed over the springs these are polynomials in d whose coefficients
    are the moments ``sm`` (exact, any layout), so the cost does not grow with the springs.

    Returns
    -------
    fx, fy [N], mz [N m]
    """
    cm1 = cth - 1.0
    x = sm[0]
    y = sm[1]
    fx = -kx * (x[M_S0] * xr + cm1 * x[M_SX] - sth * x[M_SY])
    fy = -ky * (y[M_S0] * yr + sth * y[M_SX] + cm1 * y[M_SY])
    mz = (kx * (xr * (sth * x[M_SX] + cth * x[M_SY]) + cm1 * (sth * x[M_SXX] + cth * x[M_SXY])
                - sth * (sth * x[M_SXY] + cth * x[M_SYY]))
          - ky * (yr * (cth * y[M_SX] - sth * y[M_SY]) + sth * (cth * y[M_SXX] - sth * y[M_SXY])
                  + cm1 * (cth * y[M_SXY] - sth * y[M_SYY])))
    return fx, fy, mz


# Rows of the per-damper scratch array of one run.
W_R, W_RD1, W_RD2, W_RD3, W_RD4, W_VABS, W_LEVER = 0, 1, 2, 3, 4, 5, 6
W_YD1, W_YD2, W_YD3, W_YD4, W_YTMP, W_ZM, W_Z4, W_FORCE = 7, 8, 9, 10, 11, 12, 13, 14
W_C1, W_CQ, W_CM, W_CE, W_TARGET, W_TARGET_END, W_ON0, W_LAG = 15, 16, 17, 18, 19, 20, 21, 22
W_RD0, W_VABS0, W_SPLIT, W_TCUR = 23, 24, 25, 26
W_ROWS = 27


@njit(**_NJIT)
def _kinematics(dm_axis, dm_d, cth, sth, xc, yc, vx, vy, om, ubx, uby, vbx, vby, r, rd, vabs, lever):
    """Deflection, relative velocity, absolute velocity and lever arm of every damper."""
    for i in range(dm_axis.shape[0]):
        r[i], rd[i], vabs[i], lever[i] = _attachment_kinematics(dm_axis[i], dm_d[i, 0], dm_d[i, 1], cth, sth, xc, yc,
                                                          vx, vy, om, ubx, uby, vbx, vby)


@njit(inline="always", **_NJIT)  # inlined into each Runge-Kutta stage: 25 % faster
def _accelerations(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_share,
                   xr, yr, cth, sth, r, rd, vabs, lever, yint, z, cmd, ydot, force):
    """Accelerations ``(x_c'', y_c'', theta'')`` at one stage from the dampers' kinematics.

    The springs' resultant comes from the layout's moments; each damper's force from its
    model at its own deflection, relative and absolute velocity, internal state (y, z given)
    and command, times its share. Fills the dampers' y' and forces.
    """
    fx, fy, mz = _spring_forces(spring_moments, design[D_K], design[2 + D_K], xr, yr, cth, sth)
    for i in range(dm_axis.shape[0]):
        a = dm_axis[i]
        laws_a = models[a]
        # cmd is the damper's command, or the held on (1) / off (0) state of its law.
        cc = select(laws_a, params[a], cc_off[a], cc_on[a], cmd[i])
        f1, yd = law_force(laws_a, params[a], cc, r[i], rd[i], vabs[i], design[2 * a + D_LEVEL], yint[i], z[i])
        f = dm_share[i] * f1
        ydot[i] = yd
        force[i] = f
        if a == 0:
            fx -= f
        else:
            fy -= f
        mz -= f * lever[i]
    return fx / mass, fy / mass, mz / inertia


@njit(**_NJIT)
def _piece(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_d, dm_share,
           st, yint, z, dt, b1, bm, be, w):
    """One classical RK4 step of length dt of the plate, in place on (st, yint, z).

    ``st = (x_c, y_c, theta, x_c', y_c', theta')``; ``b1, bm, be`` the base ``(u, v, u', v')``
    at the start, mid-point and end; the commands of each damper at the start, quarter,
    mid-point and end are rows W_C1, W_CQ, W_CM, W_CE of the scratch array `w`. The
    hysteretic variables follow the 1-DOF scheme (kernels._z_mid, kernels._z_end): one
    mid-point value for stages 2 and 3, the end value for stage 4 and the new state.
    """
    nd = dm_axis.shape[0]
    x, y, th, vx, vy, om = st[0], st[1], st[2], st[3], st[4], st[5]
    hh = 0.5 * dt
    r, va, lv = w[W_R], w[W_VABS], w[W_LEVER]
    rd1, rd2, rd3, rd4 = w[W_RD1], w[W_RD2], w[W_RD3], w[W_RD4]
    yd1, yd2, yd3, yd4, yt = w[W_YD1], w[W_YD2], w[W_YD3], w[W_YD4], w[W_YTMP]
    zm, z4, f = w[W_ZM], w[W_Z4], w[W_FORCE]
    c1, cq, cm, ce = w[W_C1], w[W_CQ], w[W_CM], w[W_CE]

    c = math.cos(th)
    s = math.sin(th)
    _kinematics(dm_axis, dm_d, c, s, x, y, vx, vy, om, b1[0], b1[1], b1[2], b1[3], r, rd1, va, lv)
    ax1, ay1, al1 = _accelerations(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis,
                                   dm_share, x - b1[0], y - b1[1], c, s, r, rd1, va, lv, yint, z, c1, yd1, f)

    x2, y2, th2 = x + hh * vx, y + hh * vy, th + hh * om
    vx2, vy2, om2 = vx + hh * ax1, vy + hh * ay1, om + hh * al1
    c = math.cos(th2)
    s = math.sin(th2)
    _kinematics(dm_axis, dm_d, c, s, x2, y2, vx2, vy2, om2, bm[0], bm[1], bm[2], bm[3], r, rd2, va, lv)
    for i in range(nd):
        a = dm_axis[i]
        laws_a = models[a]
        yt[i] = yint[i] + hh * yd1[i]
        zm[i] = law_z_mid(laws_a, params[a], select(laws_a, params[a], cc_off[a], cc_on[a], cq[i]),
                                  select(laws_a, params[a], cc_off[a], cc_on[a], cm[i]), r[i], rd2[i], yt[i], z[i],
                                  hh, 0.5 * (rd1[i] + rd2[i]))
    ax2, ay2, al2 = _accelerations(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis,
                                   dm_share, x2 - bm[0], y2 - bm[1], c, s, r, rd2, va, lv, yt, zm, cm, yd2, f)

    x3, y3, th3 = x + hh * vx2, y + hh * vy2, th + hh * om2
    vx3, vy3, om3 = vx + hh * ax2, vy + hh * ay2, om + hh * al2
    c = math.cos(th3)
    s = math.sin(th3)
    _kinematics(dm_axis, dm_d, c, s, x3, y3, vx3, vy3, om3, bm[0], bm[1], bm[2], bm[3], r, rd3, va, lv)
    for i in range(nd):
        yt[i] = yint[i] + hh * yd2[i]
    ax3, ay3, al3 = _accelerations(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis,
                                   dm_share, x3 - bm[0], y3 - bm[1], c, s, r, rd3, va, lv, yt, zm, cm, yd3, f)

    x4, y4, th4 = x + dt * vx3, y + dt * vy3, th + dt * om3
    vx4, vy4, om4 = vx + dt * ax3, vy + dt * ay3, om + dt * al3
    c = math.cos(th4)
    s = math.sin(th4)
    _kinematics(dm_axis, dm_d, c, s, x4, y4, vx4, vy4, om4, be[0], be[1], be[2], be[3], r, rd4, va, lv)
    for i in range(nd):
        a = dm_axis[i]
        laws_a = models[a]
        yt[i] = yint[i] + dt * yd3[i]
        z4[i] = law_z_end(laws_a, params[a], select(laws_a, params[a], cc_off[a], cc_on[a], ce[i]),
                                  select(laws_a, params[a], cc_off[a], cc_on[a], cm[i]), r[i], rd4[i], yt[i], z[i],
                                  zm[i], dt, 0.5 * (rd2[i] + rd3[i]))
    ax4, ay4, al4 = _accelerations(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis,
                                   dm_share, x4 - be[0], y4 - be[1], c, s, r, rd4, va, lv, yt, z4, ce, yd4, f)

    sixth = dt / 6.0
    st[0] = x + sixth * (vx + 2.0 * vx2 + 2.0 * vx3 + vx4)
    st[1] = y + sixth * (vy + 2.0 * vy2 + 2.0 * vy3 + vy4)
    st[2] = th + sixth * (om + 2.0 * om2 + 2.0 * om3 + om4)
    st[3] = vx + sixth * (ax1 + 2.0 * ax2 + 2.0 * ax3 + ax4)
    st[4] = vy + sixth * (ay1 + 2.0 * ay2 + 2.0 * ay3 + ay4)
    st[5] = om + sixth * (al1 + 2.0 * al2 + 2.0 * al3 + al4)
    for i in range(nd):
        yint[i] = yint[i] + sixth * (yd1[i] + 2.0 * yd2[i] + 2.0 * yd3[i] + yd4[i])
        z[i] = z4[i]


@njit(**_NJIT)
def _base_at(tau, period, u0, ud0, u1, ud1, w0, wd0, w1, wd1, out):
    """Base ``(u, v, u', v')`` at fraction `tau` of a sample interval (cubic Hermite)."""
    out[0], out[2] = hermite_at(tau, period, u0, ud0, u1, ud1)
    out[1], out[3] = hermite_at(tau, period, w0, wd0, w1, wd1)


@njit(**_NJIT)
def _commands(dm_axis, lag, w, target_row, duration):
    """Commands at the start, quarter, mid-point and end of a piece of `duration` toward the
    targets in row `target_row` from the lag states (exact first-order lag; the target itself
    without lag)."""
    for i in range(dm_axis.shape[0]):
        tau = lag[dm_axis[i]]
        target = w[target_row, i]
        state = w[W_LAG, i]
        w[W_C1, i] = state if tau > 0.0 else target
        w[W_CQ, i] = lagged_command(target, state, 0.25 * duration, tau)
        w[W_CM, i] = lagged_command(target, state, 0.5 * duration, tau)
        w[W_CE, i] = lagged_command(target, state, duration, tau)


@njit(**_NJIT)
def _advance(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_d, dm_share, lag,
             st, yint, z, w, h, tau0, dtau, period, u0, ud0, u1, ud1, w0, wd0, w1, wd1, b1, bm, be):
    """A sub-step from ``tau0``, in RK4 pieces split where dampers switch.

    Row W_SPLIT holds, per damper, the fraction of the sub-step at which its command target
    changes from W_TARGET to W_TARGET_END (1: no change); each damper switches at its own
    crossing, the pieces run between consecutive crossings.
    """
    nd = dm_axis.shape[0]
    frac = 0.0
    while frac < 1.0:
        nxt = 1.0
        for i in range(nd):
            if frac < w[W_SPLIT, i] < nxt:
                nxt = w[W_SPLIT, i]
        for i in range(nd):
            w[W_TCUR, i] = w[W_TARGET_END, i] if w[W_SPLIT, i] <= frac else w[W_TARGET, i]
        d = (nxt - frac) * h
        if d > 0.0:
            _base_at(tau0 + frac * dtau, period, u0, ud0, u1, ud1, w0, wd0, w1, wd1, b1)
            _base_at(tau0 + 0.5 * (frac + nxt) * dtau, period, u0, ud0, u1, ud1, w0, wd0, w1, wd1, bm)
            _base_at(tau0 + nxt * dtau, period, u0, ud0, u1, ud1, w0, wd0, w1, wd1, be)
            _commands(dm_axis, lag, w, W_TCUR, d)
            _piece(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_d, dm_share,
                   st, yint, z, d, b1, bm, be, w)
            for i in range(nd):
                if lag[dm_axis[i]] > 0.0:
                    w[W_LAG, i] = w[W_CE, i]
        frac = nxt


@njit(**_NJIT)
def _rest_acceleration(q, models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_d,
                       dm_share, out, w):
    """Accelerations of the plate held at rest at ``q = (x_c - u, y_c - v, theta)`` (base at 0).

    At rest the Bouc-Wen dampers sit at y = delta, z = 0 (force k1 (delta - x0)); the LuGre,
    passive and skyhook dampers exert nothing: the stage forces at zero velocities, command 0.
    """
    cth = math.cos(q[2])
    sth = math.sin(q[2])
    r, rd, va, lv = w[W_R], w[W_RD1], w[W_VABS], w[W_LEVER]
    _kinematics(dm_axis, dm_d, cth, sth, q[0], q[1], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, r, rd, va, lv)
    zero = w[W_ZM]
    zero[:] = 0.0
    out[0], out[1], out[2] = _accelerations(models, design, mass, inertia, params, cc_off, cc_on, spring_moments,
                                            dm_axis, dm_share, q[0], q[1], cth, sth, r, rd, va, lv, r, zero, zero,
                                            w[W_YD1], w[W_FORCE])


#: Finite-difference step of the equilibrium's Jacobian [m, m, rad]: the statics are linear in
#: the translations and nearly so in theta, so Newton gains about five digits per iteration.
_EQ_STEP = 1e-5


@njit(**_NJIT)
def _equilibrium_solve(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_d,
                       dm_share, w):
    q = np.zeros(3)
    res = np.empty(3)
    trial = np.empty(3)
    shifted = np.empty(3)
    jac = np.empty((3, 3))
    _rest_acceleration(q, models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_d,
                       dm_share, res, w)
    for _ in range(30):
        if res[0] == 0.0 and res[1] == 0.0 and res[2] == 0.0:
            break
        for j in range(3):
            trial[:] = q
            trial[j] += _EQ_STEP
            _rest_acceleration(trial, models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis,
                               dm_d, dm_share, shifted, w)
            for r in range(3):
                jac[r, j] = (shifted[r] - res[r]) / _EQ_STEP
        dq = np.linalg.solve(jac, -res)
        q += dq
        _rest_acceleration(q, models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_d,
                           dm_share, res, w)
        if abs(dq[0]) + abs(dq[1]) <= 1e-14 * (abs(q[0]) + abs(q[1])) and abs(dq[2]) <= 1e-14 * abs(q[2]) + 1e-300:
            break
    return q


@njit(STATIC_EQUILIBRIUM, **_NJIT)
def static_equilibrium(models, design, mass, inertia, params, spring_moments, dm_axis, dm_d, dm_share):
    """Static equilibrium ``(x_c - u, y_c - v, theta)`` of the plate at rest relative to its base.

    Springs and the Bouc-Wen accumulators ``k1 (delta - x0)`` are the only static forces. The
    residual is the stage's own acceleration at rest (one definition of the forces), solved
    by Newton's method with a finite-difference Jacobian from q = 0 (the answer, exactly,
    when no damper is preloaded).

    Returns
    -------
    numpy.ndarray, shape (3,)
        [m, m, rad].
    """
    cc_off = (prepare(models[0], params[0], 0.0), prepare(models[1], params[1], 0.0))
    w = np.zeros((W_ROWS, dm_axis.shape[0]))
    return _equilibrium_solve(models, design, mass, inertia, params, cc_off, cc_off, spring_moments, dm_axis, dm_d,
                              dm_share, w)


@njit(**_NJIT)
def _seat_velocity(st, seat_d):
    """Seat point's absolute velocity in cabin axes, ``r_c' + theta' J R d_s`` [m/s]."""
    c = math.cos(st[2])
    s = math.sin(st[2])
    rx = c * seat_d[0] - s * seat_d[1]
    ry = s * seat_d[0] + c * seat_d[1]
    return st[3] - st[5] * ry, st[4] + st[5] * rx


@njit(**_NJIT)
def _resolve(gx, gy, alpha, theta, k, acc, hist, store):
    """Store a mean seat acceleration (cabin axes) resolved in the plate's axes at angle theta."""
    c = math.cos(theta)
    s = math.sin(theta)
    acc[0, k] = c * gx + s * gy
    acc[1, k] = -s * gx + c * gy
    if store:
        hist[OUT_SEAT_ACC_X, k] = acc[0, k]
        hist[OUT_SEAT_ACC_Y, k] = acc[1, k]
        hist[OUT_ALPHA, k] = alpha


@njit(**_NJIT)
def _state_acceleration(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_d,
                        dm_share, st, yint, z, b, w, command_row):
    """Accelerations ``(x_c'', y_c'', theta'')`` at a state with the commands of row `command_row`."""
    c = math.cos(st[2])
    s = math.sin(st[2])
    _kinematics(dm_axis, dm_d, c, s, st[0], st[1], st[3], st[4], st[5], b[0], b[1], b[2], b[3], w[W_R], w[W_RD1],
                w[W_VABS], w[W_LEVER])
    out = np.empty(3)
    out[0], out[1], out[2] = _accelerations(models, design, mass, inertia, params, cc_off, cc_on, spring_moments,
                                            dm_axis, dm_share, st[0] - b[0], st[1] - b[1], c, s, w[W_R], w[W_RD1],
                                            w[W_VABS], w[W_LEVER], yint, z, w[command_row], w[W_YD1], w[W_FORCE])
    return out


@njit(INTEGRATE_PLATE, **_NJIT)
def integrate_plate(models, flags, design, mass, inertia, params, spring_moments, dm_axis, dm_d, dm_share, seat_d,
                    base, fs, substeps, delay_steps, lag, store, hist, acc, sums):
    """Simulate the plate on a sampled base motion (scheme in the module docstring).

    Parameters
    ----------
    models : tuple of two tuples
        The compiled laws (``DamperModel.laws``) of the x and y dampers.
    flags : numpy.ndarray of bool, shape (2, 2)
        Per axis: the command follows the on-off skyhook law; the design level is the
        command (MR models; otherwise the law's command is its on/off state).
    design : numpy.ndarray, shape (4,)
        ``[k_x, level_x, k_y, level_y]``: the 1-DOF units' spring stiffness [N/m] and
        damping c / c_sky [N s/m] or command level [V or A].
    mass, inertia : float
        Mass [kg] and yaw inertia about the centre of mass [kg m^2].
    params : tuple of two tuples of float
        Damper parameter vectors of the x and y dampers (their models' layout).
    spring_moments : numpy.ndarray, shape (2, 6)
        Per axis, sums over its springs of s, s d_x, s d_y, s d_x^2, s d_y^2, s d_x d_y, with s
        the spring's share of the unit's stiffness k (4 / N) and d its attachment point
        relative to the centre of mass [m].
    dm_axis, dm_d, dm_share : numpy.ndarray
        Dampers: axis (0 x, 1 y), attachment point relative to the centre of mass (n, 2) [m],
        share of the unit's damper (n_unit / N).
    seat_d : numpy.ndarray, shape (2,)
        Seat reference point relative to the centre of mass [m].
    base : numpy.ndarray, shape (4, n)
        Cabin floor displacement u, velocity u', displacement v, velocity v' [m, m/s].
    fs : float
        Sampling rate [1/s].
    substeps : int
        Sub-steps per sample interval.
    delay_steps : numpy.ndarray of int64, shape (2,)
        Command delay of the x and y dampers in sub-steps.
    lag : numpy.ndarray, shape (2,)
        Command lag time constant of the x and y dampers [s]; 0 for none.
    store : bool
        Fill `hist` with the full history.
    hist : numpy.ndarray
        (OUT_FIXED + P_ROWS n_dampers, n) output when `store`.
    acc : numpy.ndarray, shape (2, n)
        Output: seat acceleration in the plate's x and y axes, mean over the sample interval
        centred on each sample (half intervals at the ends) [m/s^2].
    sums : numpy.ndarray, shape (3,)
        Output: sums over the samples of the squared seat relative displacement in x and y
        [m^2] and of the squared rotation [rad^2], all about the static equilibrium.

    Returns
    -------
    status : int
        STATUS_OK or STATUS_DIVERGED.
    index : int
        Sample at which the run diverged (n when it did not).
    """
    n = base.shape[1]
    nd = dm_axis.shape[0]
    period = 1.0 / fs
    h = period / substeps
    dtau = 1.0 / substeps
    level = np.zeros(2)
    for a in range(2):
        level[a] = design[2 * a + D_LEVEL] if flags[a, 1] else 1.0
    cc_off = (prepare(models[0], params[0], 0.0), prepare(models[1], params[1], 0.0))
    cc_on = (prepare(models[0], params[0], level[0]), prepare(models[1], params[1], level[1]))
    w = np.zeros((W_ROWS, nd))
    eq = _equilibrium_solve(models, design, mass, inertia, params, cc_off, cc_off, spring_moments, dm_axis, dm_d,
                            dm_share, w)
    # Seat point and damper deflections at the equilibrium: the zeros of the reported motion.
    ce = math.cos(eq[2])
    se = math.sin(eq[2])
    seat_eq_x = eq[0] + ce * seat_d[0] - se * seat_d[1] - seat_d[0]
    seat_eq_y = eq[1] + se * seat_d[0] + ce * seat_d[1] - seat_d[1]
    st = np.empty(6)
    st[0] = base[0, 0] + eq[0]
    st[1] = base[2, 0] + eq[1]
    st[2] = eq[2]
    st[3] = base[1, 0]
    st[4] = base[3, 0]
    st[5] = 0.0
    start = np.empty(6)
    yint = np.empty(nd)
    defl_eq = np.empty(nd)
    _kinematics(dm_axis, dm_d, ce, se, eq[0], eq[1], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, defl_eq, w[W_RD1],
                w[W_VABS], w[W_LEVER])
    yint[:] = defl_eq  # Bouc-Wen internal displacement at rest: y = delta
    z = np.zeros(nd)
    y_start = np.empty(nd)
    z_start = np.empty(nd)
    lag_start = np.empty(nd)
    b1 = np.empty(4)
    bm = np.empty(4)
    be = np.empty(4)
    switching = flags[0, 0] or flags[1, 0]
    # Delay line of each damper's on-off law, as the unit's (kernels.integrate_unit): its value at
    # the start of each sub-step and the fraction of the sub-step at which it switched (1: none).
    ring_size = max(delay_steps[0], delay_steps[1]) + 2
    ring_on = np.zeros((nd, ring_size))
    ring_theta = np.ones((nd, ring_size))
    # The half-sample point lies at the end (even S) or the middle (odd S) of sub-step half_j.
    half_j = (substeps - 1) // 2
    half_at_end = substeps % 2 == 0
    vs_half_prev = (0.0, 0.0)
    om_half_prev = 0.0
    th_sample = eq[2]
    sums[:] = 0.0
    step = 0
    for k in range(n):
        u0, ud0, w0, wd0 = base[0, k], base[1, k], base[2, k], base[3, k]
        if k + 1 < n:
            u1, ud1, w1, wd1 = base[0, k + 1], base[1, k + 1], base[2, k + 1], base[3, k + 1]
        else:
            u1, ud1, w1, wd1 = u0, ud0, w0, wd0
        vs_sample = _seat_velocity(st, seat_d)
        om_sample = st[5]
        th_sample = st[2]
        for j in range(substeps):
            tau0 = j * dtau
            _base_at(tau0, period, u0, ud0, u1, ud1, w0, wd0, w1, wd1, b1)
            cth = math.cos(st[2])
            sth = math.sin(st[2])
            rd0, va0 = w[W_RD0], w[W_VABS0]
            _kinematics(dm_axis, dm_d, cth, sth, st[0], st[1], st[3], st[4], st[5], b1[0], b1[1], b1[2], b1[3],
                        w[W_R], rd0, va0, w[W_LEVER])
            # Each damper's law at the start of the sub-step, from its own point's motion.
            for i in range(nd):
                a = dm_axis[i]
                on0 = 1.0 if (flags[a, 0] and va0[i] * rd0[i] > 0.0) else 0.0
                w[W_ON0, i] = on0
                d = delay_steps[a]
                on_b = on0
                theta_a = 1.0
                if d > 0:
                    slot = step % ring_size
                    ring_on[i, slot] = on0
                    ring_theta[i, slot] = 1.0
                    if step >= d:
                        old = (step - d) % ring_size
                        on_a = ring_on[i, old]
                        theta_a = ring_theta[i, old]
                        on_b = ring_on[i, (step - d + 1) % ring_size]
                    else:
                        on_a = 0.0
                        on_b = 0.0
                else:
                    on_a = on0
                w[W_TARGET, i] = on_a * level[a]
                if theta_a < 1.0 and on_b != on_a:
                    # The delayed law switches inside this sub-step, at a known fraction.
                    w[W_TARGET_END, i] = on_b * level[a]
                    w[W_SPLIT, i] = theta_a
                else:
                    w[W_TARGET_END, i] = w[W_TARGET, i]
                    w[W_SPLIT, i] = 1.0
                w[W_C1, i] = w[W_LAG, i] if lag[a] > 0.0 else w[W_TARGET, i]
            if j == 0:
                # The sample: outputs with the commands the law gives for the state here.
                rel_x = st[0] + cth * seat_d[0] - sth * seat_d[1] - seat_d[0] - b1[0] - seat_eq_x
                rel_y = st[1] + sth * seat_d[0] + cth * seat_d[1] - seat_d[1] - b1[1] - seat_eq_y
                dth = st[2] - eq[2]
                sums[S_X] += rel_x * rel_x
                sums[S_Y] += rel_y * rel_y
                sums[S_THETA] += dth * dth
                _accelerations(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis,
                               dm_share, st[0] - b1[0], st[1] - b1[1], cth, sth, w[W_R], rd0, va0, w[W_LEVER],
                               yint, z, w[W_C1], w[W_YD1], w[W_FORCE])
                force_ok = True
                for i in range(nd):
                    force_ok = force_ok and abs(w[W_FORCE, i]) < 1e15
                if not (abs(rel_x) < kernels.DIVERGENCE_LIMIT and abs(rel_y) < kernels.DIVERGENCE_LIMIT
                        and abs(dth) < 1.0 and force_ok):
                    return kernels.STATUS_DIVERGED, k
                if store:
                    hist[OUT_SEAT_X, k] = rel_x
                    hist[OUT_SEAT_Y, k] = rel_y
                    hist[OUT_THETA, k] = dth
                    hist[OUT_OMEGA, k] = st[5]
                    hist[OUT_COM_X, k] = st[0] - base[0, 0] - eq[0]
                    hist[OUT_COM_Y, k] = st[1] - base[2, 0] - eq[1]
                    for i in range(nd):
                        row = OUT_FIXED + P_ROWS * i
                        hist[row + P_FORCE, k] = w[W_FORCE, i]
                        hist[row + P_DEFLECTION, k] = w[W_R, i] - defl_eq[i]
                        hist[row + P_RELATIVE_VELOCITY, k] = rd0[i]
                        hist[row + P_ABSOLUTE_VELOCITY, k] = va0[i]
                        hist[row + P_COMMAND, k] = w[W_C1, i]
            if k == n - 1:
                break
            start[:] = st
            y_start[:] = yint
            z_start[:] = z
            lag_start[:] = w[W_LAG]
            _advance(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_d, dm_share,
                     lag, st, yint, z, w, h, tau0, dtau, period, u0, ud0, u1, ud1, w0, wd0, w1, wd1, b1, bm, be)
            if switching:
                # Event location: a damper whose law differs at the end of the sub-step switched
                # inside it, at the crossing found by linear interpolation of the factor that
                # changed sign; the sub-step is redone with each such damper switching at its own
                # crossing. The redo is not checked again (on a sliding surface the law then
                # alternates at the sub-step rate, averaging to the Filippov solution).
                _base_at(tau0 + dtau, period, u0, ud0, u1, ud1, w0, wd0, w1, wd1, be)
                cth = math.cos(st[2])
                sth = math.sin(st[2])
                _kinematics(dm_axis, dm_d, cth, sth, st[0], st[1], st[3], st[4], st[5], be[0], be[1], be[2], be[3],
                            w[W_R], w[W_RD4], w[W_VABS], w[W_LEVER])
                redo = False
                for i in range(nd):
                    a = dm_axis[i]
                    if not flags[a, 0]:
                        continue
                    on_end = 1.0 if w[W_VABS, i] * w[W_RD4, i] > 0.0 else 0.0
                    if on_end != w[W_ON0, i]:
                        theta = crossing_fraction(va0[i], rd0[i], w[W_VABS, i], w[W_RD4, i])
                        if delay_steps[a] > 0:
                            # A delayed law keeps the switch's fraction for when it takes effect.
                            ring_theta[i, step % ring_size] = theta
                            continue
                        w[W_TARGET_END, i] = on_end * level[a]
                        w[W_SPLIT, i] = theta
                        redo = True
                if redo:
                    st[:] = start
                    yint[:] = y_start
                    z[:] = z_start
                    w[W_LAG] = lag_start
                    _advance(models, design, mass, inertia, params, cc_off, cc_on, spring_moments, dm_axis, dm_d,
                             dm_share, lag, st, yint, z, w, h, tau0, dtau, period, u0, ud0, u1, ud1, w0, wd0, w1,
                             wd1, b1, bm, be)
            if j == half_j:
                if half_at_end:
                    vs_half = _seat_velocity(st, seat_d)
                    om_half = st[5]
                else:
                    # Mid-point of this sub-step: cubic Hermite of the velocities with the
                    # accelerations at both ends (third order, the RK4 dense output).
                    _base_at(tau0, period, u0, ud0, u1, ud1, w0, wd0, w1, wd1, b1)
                    for i in range(nd):
                        w[W_CM, i] = lag_start[i] if lag[dm_axis[i]] > 0.0 else w[W_TARGET, i]
                    a_s = _state_acceleration(models, design, mass, inertia, params, cc_off, cc_on, spring_moments,
                                              dm_axis, dm_d, dm_share, start, y_start, z_start, b1, w, W_CM)
                    _base_at(tau0 + dtau, period, u0, ud0, u1, ud1, w0, wd0, w1, wd1, be)
                    for i in range(nd):
                        w[W_CE, i] = w[W_LAG, i] if lag[dm_axis[i]] > 0.0 else w[W_TARGET_END, i]
                    a_e = _state_acceleration(models, design, mass, inertia, params, cc_off, cc_on, spring_moments,
                                              dm_axis, dm_d, dm_share, st, yint, z, be, w, W_CE)
                    mid = np.empty(6)
                    for c in range(3):
                        mid[c] = 0.5 * (start[c] + st[c]) + 0.125 * h * (start[3 + c] - st[3 + c])
                        mid[3 + c] = 0.5 * (start[3 + c] + st[3 + c]) + 0.125 * h * (a_s[c] - a_e[c])
                    vs_half = _seat_velocity(mid, seat_d)
                    om_half = mid[5]
                # Mean acceleration over [t_k - T/2, t_k + T/2] (first sample: [t_0, t_0 + T/2]),
                # resolved in the plate's axes at the sample.
                if k == 0:
                    gx = (vs_half[0] - vs_sample[0]) / (0.5 * period)
                    gy = (vs_half[1] - vs_sample[1]) / (0.5 * period)
                    alpha = (om_half - om_sample) / (0.5 * period)
                else:
                    gx = (vs_half[0] - vs_half_prev[0]) / period
                    gy = (vs_half[1] - vs_half_prev[1]) / period
                    alpha = (om_half - om_half_prev) / period
                _resolve(gx, gy, alpha, th_sample, k, acc, hist, store)
                vs_half_prev = vs_half
                om_half_prev = om_half
            step += 1
        if k == n - 1:
            gx = (vs_sample[0] - vs_half_prev[0]) / (0.5 * period)
            gy = (vs_sample[1] - vs_half_prev[1]) / (0.5 * period)
            alpha = (om_sample - om_half_prev) / (0.5 * period)
            _resolve(gx, gy, alpha, th_sample, k, acc, hist, store)
    return kernels.STATUS_OK, n


@njit(INTEGRATE_PLATE_BATCH, parallel=True, **_NJIT)
def integrate_plate_batch(laws_x, laws_y, flags, designs, mass, inertia, params_x, params_y, spring_moments, dm_axis,
                          dm_d, dm_share, seat_d, base, fs, substeps, delay_steps, lag, acc, sums, status, index):
    """Simulate many candidates (rows of `designs`) in parallel over the candidates.

    Each row is exactly :func:`integrate_plate` without the stored history, so a candidate's
    numbers are bit-identical to a single run of it.

    Parameters
    ----------
    designs : numpy.ndarray, shape (n_candidates, 4)
        Design rows ``[k_x, level_x, k_y, level_y]``.
    laws_x, laws_y : tuple
        Compiled laws of the x and y dampers.
    flags : numpy.ndarray of bool, shape (2, 2)
        As :func:`integrate_plate`.
    params_x, params_y : tuple of float
        Damper parameter vectors of the x and y dampers (numba's parallel loops take no
        nested tuples).
    acc : numpy.ndarray, shape (n_candidates, 2, n)
        Output seat accelerations [m/s^2].
    sums : numpy.ndarray, shape (n_candidates, 3)
        Output sums of squares, as :func:`integrate_plate`.
    status, index : numpy.ndarray, shape (n_candidates,)
        Outputs, as returned by :func:`integrate_plate`.
    """
    dummy = np.empty((OUT_FIXED, 0))
    for i in prange(designs.shape[0]):
        # The pair is built inside the loop: a parallel loop cannot capture a nested tuple.
        st, k = integrate_plate((laws_x, laws_y), flags, designs[i], mass, inertia, (params_x, params_y),
                                spring_moments, dm_axis,
                                dm_d, dm_share, seat_d, base, fs, substeps, delay_steps, lag, False, dummy,
                                acc[i], sums[i])
        status[i] = st
        index[i] = k


# The plate kernels inline the unit scheme's helpers (kernels.py): recompile them when it
# changes (numba tracks only this file).
flush_if_dependencies_changed(
    [obj for obj in list(globals().values())
     if hasattr(obj, "py_func") and getattr(obj.py_func, "__module__", None) == __name__],
    [kernels.__file__] + laws_module.model_files(),
)
