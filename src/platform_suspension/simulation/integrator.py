"""The one compiled integrator of every platform: a fixed-step scheme for base-excited bodies.

A platform is a rigid body (or a set of them) with ``N`` generalised coordinates, moved by
springs and by dampers of one or more model *groups* (the unit: one group; the plate: the x
and the y dampers), driven through ``C`` base motion channels (the unit: one axis; the plate:
x and y). Everything else is this scheme, written once:

*Base motion.* Between samples k and k+1 each channel's displacement is the cubic Hermite
interpolant of its sampled displacement and velocity (mutually consistent integrals), and its
velocity that interpolant's derivative: relative displacement and velocity are consistent, the
interpolant is fourth-order accurate (error ~ (omega T)^4 / 384 of the amplitude, 3e-5 at 20 Hz
and 400 samples/s), and within a sample interval the forcing is a smooth polynomial, so a
Runge-Kutta step that does not straddle a sample keeps its full order.

*Sub-steps.* Each sample interval T = 1/fs is divided into S equal sub-steps h = T / S.

*Mechanical state* (coordinates and velocities) and the Bouc-Wen internal displacements y
(whose own rate k0 / (c0 + c1) is slow): classical fourth-order Runge-Kutta (RK4).

*Stiff internal states.* The hysteretic variables relax at up to 1e4-1e5 1/s, far beyond an
explicit step, so each stage takes them from their value at the start of the step by the
model's update that is stable for any h (its ``z_mid`` law for stages 2 and 3, its ``z_end``
law for stage 4 and the new state): LuGre by the exponential mid-point rule, Bouc-Wen by
backward Euler with a Richardson extrapolation limited to the envelope (L-stable, second
order); see :mod:`platform_suspension.models`.

*Switching.* Each damper's on-off law (Eq. 5-7: ``v_abs (v_abs - base velocity) > 0`` at its
own attachment point) is evaluated at the start of each sub-step and held over the RK4 stages,
so all stages see one smooth right-hand side. Where a damper's law differs at the end of the
sub-step, the crossing is located by linear interpolation of the factor that changed sign and
the sub-step is redone in pieces, each such damper switching at its own crossing (event
location: the switch error is second order in h, not first). The redo is not checked again:
on a sliding surface the law then alternates at the sub-step rate, whose average tends to the
Filippov solution as h -> 0.

*Command dynamics* (per group, optional): a pure delay of D whole sub-steps (rounded to the
sub-step), which keeps the switch fractions of the delayed law, then a first-order lag whose
exact solution at the stage times is used (``I(t) = I_d + (I_0 - I_d) exp(-(t - t_0) / tau)``).

*Initial state.* The platform's static equilibrium at rest relative to the base (its
``platform_equilibrium``); velocities those of the base; Bouc-Wen y at the rest deflection,
z = 0, commands 0.

*Outputs* at each sample t_k: the platform's own (``platform_sample``), with the forces the law
gives for the state there, and the mean over the sample interval centred on t_k of the
derivative of each *measured velocity* (``platform_measured``; the unit: the platform's, the
plate: the seat point's and the yaw rate), ``(v(t_k + T/2) - v(t_k - T/2)) / T`` (half
intervals at the first and last sample; v at a half sample from the sub-step grid, or for odd S
from the RK4 step's cubic Hermite dense output). That is what an ideally anti-aliased
accelerometer samples; it is within (pi f T)^2 / 6 of the instantaneous value at frequency f
(0.4 % at 20 Hz and 400 samples/s, no phase shift), and well defined when a force switches
within the interval.

*Divergence.* A run stops with STATUS_DIVERGED at the first sample where a force is not finite
and below 1e15 N or the platform's own check fails (``platform_sample``).

How a platform plugs in: :mod:`.hooks` (a NamedTuple class of its data, its dampers' geometry,
numba overloads of the hooks there); :mod:`.unit_kernels` and :mod:`.plate_kernels` are the two
of the package.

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

import numpy as np
from numba import njit
from numba.core.errors import TypingError
from numba.extending import overload

from .kernels import (
    DIVERGENCE_LIMIT, STATUS_DIVERGED, STATUS_OK, borrowed, crossing_fraction, hermite_coefficients, hermite_tables,
    lagged_command, prepare,
)
from .hooks import (
    platform_base_sample, platform_class, platform_damper_kinematics, platform_damper_load, platform_dampers,
    platform_derivative, platform_equilibrium, platform_geometry, platform_group, platform_initial_state,
    platform_level, platform_measured, platform_reference, platform_sample, platform_share, platform_store_mean,
)
from .laws import Z_END, Z_GIVEN, Z_MID, law_stage
from .tuples import (
    add, axpy, difference_quotient, from_array, hermite_midpoint, interpolate, rk4_combination, second_half, zeros_half,
    zeros_like,
)

# Not cached on their own: the scheme is compiled into each platform's kernels (cached there,
# with the hooks of that platform), so that an edit of a platform's hooks can never meet a
# cached scheme compiled with the old ones. Division by zero gives inf or nan (then caught as a
# divergence), not a check at every division.
_NJIT = dict(cache=False, fastmath=False, nogil=True, error_model="numpy")
_OVERLOAD = dict(jit_options=_NJIT)

#: Largest damper force a run accepts [N] (beyond it the run counts as diverged).
FORCE_LIMIT = 1e15

#: Rows of a platform's per-damper geometry array (their meaning is the platform's).
GEOMETRY_ROWS = 4

__all__ = ["DIVERGENCE_LIMIT", "FORCE_LIMIT", "GEOMETRY_ROWS", "STATUS_DIVERGED", "STATUS_OK", "equilibrium",
           "integrate", "rest_equilibrium", "scratch_array"]

# Rows of the per-damper scratch array of one run (columns: the dampers).
W_R, W_RD0, W_RD1, W_RD2, W_RD3, W_RD4, W_VABS0 = 0, 1, 2, 3, 4, 5, 6
W_YD1, W_YD2, W_YD3, W_YD4, W_YTMP, W_ZM, W_Z4, W_FORCE = 7, 8, 9, 10, 11, 12, 13, 14
W_C1, W_CQ, W_CM, W_CE, W_TARGET, W_TARGET_END, W_ON0, W_LAG = 15, 16, 17, 18, 19, 20, 21, 22
W_SPLIT, W_TCUR, W_LAG_START, W_Y, W_Z, W_Y_START, W_Z_START, W_DEFLECTION_EQ, W_ZERO = (
    23, 24, 25, 26, 27, 28, 29, 30, 31)
# Constant rows: the damper's geometry (GEOMETRY_ROWS rows from W_GEOMETRY), whether its law
# switches, its on level, delay [sub-steps] and lag [s]; then its delay line: the law's
# value at the start of each sub-step (ring_size rows from W_ROWS), then the fraction of the
# sub-step at which it switched to the next one's value (ring_size rows; 1: no switch).
W_GEOMETRY = 32
W_SWITCHING, W_LEVEL_ON, W_DELAY, W_LAG_TAU = 36, 37, 38, 39
W_ROWS = 40

def prepared_groups(laws, params, levels):
    """Per group: the prepared coefficients at command 0 and at the on level (two tuples)."""


@overload(prepared_groups, **_OVERLOAD)
def _prepared_groups(laws, params, levels):
    count = getattr(laws, "count", None)
    if count == 1:
        def one(laws, params, levels):
            return ((prepare(laws[0], params[0], 0.0),), (prepare(laws[0], params[0], levels[0]),))
        return one
    if count == 2:
        def two(laws, params, levels):
            return ((prepare(laws[0], params[0], 0.0), prepare(laws[1], params[1], 0.0)),
                    (prepare(laws[0], params[0], levels[0]), prepare(laws[1], params[1], levels[1])))
        return two
    raise TypingError(f"a platform has 1 or 2 damper model groups (a tuple of laws per group), got {laws}")


@njit(inline="always", **_NJIT)
def damper_geometry(w, i):
    """Damper i's geometry (rows W_GEOMETRY.. of the scratch array), as a tuple."""
    return (w[W_GEOMETRY, i], w[W_GEOMETRY + 1, i], w[W_GEOMETRY + 2, i], w[W_GEOMETRY + 3, i])


# --------------------------------------------------------------------------- one stage

@njit(inline="always", **_NJIT)  # inlined into each Runge-Kutta stage
def _stage(P, laws, params, cc_off, cc_on, s, b, w, cmd_row, rd_row, y_row, z_row, yd_row, z_update, hh, dt, record):
    """One Runge-Kutta stage: every damper's kinematics, stiff state, force; the derivative.

    Writes each damper's relative velocity (rd_row) and y' (yd_row), with its command from
    cmd_row and y from y_row; z from z_row, or (z_update) its mid-point value into W_ZM from
    W_Z (commands W_CQ and cmd_row = W_CM; mean relative velocity of W_RD1 and this stage's)
    or its end value into W_Z4 (commands cmd_row = W_CE and W_CM; mean of W_RD2 and W_RD3).
    With `record` also its deflection (W_R) and force times its share (W_FORCE). Returns the
    state derivative.
    """
    geo = platform_geometry(P, s)
    load = zeros_half(s)
    for i in range(platform_dampers(P, w)):
        g = damper_geometry(w, i)
        r, rd, vabs, lever = platform_damper_kinematics(P, g, s, b, geo)
        w[rd_row, i] = rd
        a = platform_group(P, g)
        # The group's data, picked once per damper (each pick by a run-time index copies the
        # whole tuple).
        laws_a = laws[a]
        params_a = params[a]
        off_a = cc_off[a]
        on_a = cc_on[a]
        y = w[y_row, i]
        # The command, or the held on (1) / off (0) state of the damper's law; a stiff-state update
        # takes a second command (W_CQ, W_CM) and the step's mean relative velocity.
        if z_update == Z_MID:
            f1, yd, z = law_stage(laws_a, params_a, off_a, on_a, w[cmd_row, i], w[W_CQ, i], Z_MID, r, rd, vabs,
                                  platform_level(P, a), y, 0.0, w[W_Z, i], 0.0, hh, 0.5 * (w[W_RD1, i] + rd))
            w[W_ZM, i] = z
        elif z_update == Z_END:
            f1, yd, z = law_stage(laws_a, params_a, off_a, on_a, w[cmd_row, i], w[W_CM, i], Z_END, r, rd, vabs,
                                  platform_level(P, a), y, 0.0, w[W_Z, i], w[W_ZM, i], dt,
                                  0.5 * (w[W_RD2, i] + w[W_RD3, i]))
            w[W_Z4, i] = z
        else:
            f1, yd, z = law_stage(laws_a, params_a, off_a, on_a, w[cmd_row, i], 0.0, Z_GIVEN, r, rd, vabs,
                                  platform_level(P, a), y, w[z_row, i], 0.0, 0.0, 0.0, 0.0)
        f = platform_share(P, g) * f1
        w[yd_row, i] = yd
        if record:
            w[W_R, i] = r
            w[W_FORCE, i] = f
        load = add(load, platform_damper_load(P, g, f, lever))
    return platform_derivative(P, s, b, geo, load)


@njit(inline="always", **_NJIT)
def _piece(P, laws, params, cc_off, cc_on, s, w, dt, b1, bm, be):
    """One classical RK4 step of length dt from state `s`; returns the new state.

    ``b1, bm, be``: the base at the start, mid-point and end; the commands of each damper at
    the start, quarter, mid-point and end are rows W_C1, W_CQ, W_CM, W_CE. Rows W_Y, W_Z of
    `w` (the internal states) are advanced in place: y by RK4, z by one mid-point value (the
    model's z_mid) for stages 2 and 3 and the end value (z_end) for stage 4 and the new state.
    """
    nd = platform_dampers(P, w)
    hh = 0.5 * dt
    k1 = _stage(P, laws, params, cc_off, cc_on, s, b1, w, W_C1, W_RD1, W_Y, W_Z, W_YD1, Z_GIVEN, hh, dt, False)
    for i in range(nd):
        w[W_YTMP, i] = w[W_Y, i] + hh * w[W_YD1, i]
    k2 = _stage(P, laws, params, cc_off, cc_on, axpy(s, hh, k1), bm, w, W_CM, W_RD2, W_YTMP, W_ZM, W_YD2, Z_MID,
                hh, dt, False)
    for i in range(nd):
        w[W_YTMP, i] = w[W_Y, i] + hh * w[W_YD2, i]
    k3 = _stage(P, laws, params, cc_off, cc_on, axpy(s, hh, k2), bm, w, W_CM, W_RD3, W_YTMP, W_ZM, W_YD3,
                Z_GIVEN, hh, dt, False)
    for i in range(nd):
        w[W_YTMP, i] = w[W_Y, i] + dt * w[W_YD3, i]
    k4 = _stage(P, laws, params, cc_off, cc_on, axpy(s, dt, k3), be, w, W_CE, W_RD4, W_YTMP, W_Z4, W_YD4, Z_END,
                hh, dt, False)
    sixth = dt / 6.0
    for i in range(nd):
        w[W_Y, i] = w[W_Y, i] + sixth * (w[W_YD1, i] + 2.0 * w[W_YD2, i] + 2.0 * w[W_YD3, i] + w[W_YD4, i])
        w[W_Z, i] = w[W_Z4, i]
    return rk4_combination(s, sixth, k1, k2, k3, k4)


@njit(**_NJIT)
def _stage_call(P, laws, params, cc_off, cc_on, s, b, w, cmd_row, rd_row, y_row, z_row, yd_row):
    """:func:`_stage` without a stiff-state update, as a call (for the samples, the dense output
    and the statics: one compiled copy for all of them)."""
    return _stage(P, laws, params, cc_off, cc_on, s, b, w, cmd_row, rd_row, y_row, z_row, yd_row, Z_GIVEN, 0.0, 0.0,
                  True)


# --------------------------------------------------------------------------- a sub-step

@njit(inline="always", **_NJIT)
def table_row(table, m):
    """Row m of the Hermite table (:func:`~.kernels.hermite_tables`) as a tuple."""
    return (table[m, 0], table[m, 1], table[m, 2], table[m, 3], table[m, 4], table[m, 5], table[m, 6],
            table[m, 7])


@njit(inline="always", **_NJIT)
def _commands(P, w, target_row, duration):
    """Commands at the start, quarter, mid-point and end of a piece of `duration` toward the
    targets in row `target_row` from the lag states (exact first-order lag; the target itself
    without lag); the lag states move to the end of the piece."""
    for i in range(platform_dampers(P, w)):
        tau = w[W_LAG_TAU, i]
        target = w[target_row, i]
        if tau > 0.0:
            state = w[W_LAG, i]
            w[W_C1, i] = state
            w[W_CQ, i] = lagged_command(target, state, 0.25 * duration, tau)
            w[W_CM, i] = lagged_command(target, state, 0.5 * duration, tau)
            w[W_CE, i] = lagged_command(target, state, duration, tau)
            w[W_LAG, i] = w[W_CE, i]
        else:
            w[W_C1, i] = target
            w[W_CQ, i] = target
            w[W_CM, i] = target
            w[W_CE, i] = target


@njit(**_NJIT)
def _piece_call(P, laws, params, cc_off, cc_on, s, w, dt, b1, bm, be):
    """:func:`_piece` as a call (one compiled copy of the Runge-Kutta step)."""
    return _piece(P, laws, params, cc_off, cc_on, s, w, dt, b1, bm, be)


def rk4_step(P, laws, params, cc_off, cc_on, s, w, dt, b1, bm, be):
    """:func:`_piece`, inlined where the platform's class says ``INLINE_STEP = True``, else
    called: inlined, a small platform's step saves the call (a third of the unit's sub-step);
    a large one's (the plate's) would cost a much longer compile for a few per cent."""


@overload(rk4_step, inline="always", **_OVERLOAD)
def _rk4_step(P, laws, params, cc_off, cc_on, s, w, dt, b1, bm, be):
    if getattr(platform_class(P), "INLINE_STEP", False):
        def inlined(P, laws, params, cc_off, cc_on, s, w, dt, b1, bm, be):
            return _piece(P, laws, params, cc_off, cc_on, s, w, dt, b1, bm, be)
        return inlined

    def called(P, laws, params, cc_off, cc_on, s, w, dt, b1, bm, be):
        return _piece_call(P, laws, params, cc_off, cc_on, s, w, dt, b1, bm, be)
    return called


@njit(inline="always", **_NJIT)
def _advance(P, laws, params, cc_off, cc_on, s, w, h, j, dtau, period, table, bk0, bk1):
    """Sub-step j from state `s`, in RK4 pieces split where dampers switch; the new state.

    Row W_SPLIT holds, per damper, the fraction of the sub-step at which its command target
    changes from W_TARGET to W_TARGET_END (1: no change); each damper switches at its own
    crossing, the pieces run between consecutive crossings, with the base interpolated at
    their ends (``bk0``, ``bk1``: the channels at the samples before and after; at the
    sub-step's nodes from the Hermite table). One call site of the RK4 step (an inlined
    step is compiled once).
    """
    nd = platform_dampers(P, w)
    split = False
    for i in range(nd):
        split = split or w[W_SPLIT, i] < 1.0
    tau0 = j * dtau
    frac = 0.0
    while frac < 1.0:
        nxt = 1.0
        if split:
            for i in range(nd):
                if frac < w[W_SPLIT, i] < nxt:
                    nxt = w[W_SPLIT, i]
            for i in range(nd):
                w[W_TCUR, i] = w[W_TARGET_END, i] if w[W_SPLIT, i] <= frac else w[W_TARGET, i]
            d = nxt * h - frac * h
            target_row = W_TCUR
            b1 = interpolate(hermite_coefficients(tau0 + frac * dtau, period), bk0, bk1)
            bm = interpolate(hermite_coefficients(tau0 + 0.5 * (frac + nxt) * dtau, period), bk0, bk1)
            be = interpolate(hermite_coefficients(tau0 + nxt * dtau, period), bk0, bk1)
        else:
            d = h
            target_row = W_TARGET
            b1 = interpolate(table_row(table, 2 * j), bk0, bk1)
            bm = interpolate(table_row(table, 2 * j + 1), bk0, bk1)
            be = interpolate(table_row(table, 2 * j + 2), bk0, bk1)
        if d > 0.0:
            _commands(P, w, target_row, d)
            s = rk4_step(P, laws, params, cc_off, cc_on, s, w, d, b1, bm, be)
        frac = nxt
    return s


# --------------------------------------------------------------------------- statics

@njit(**_NJIT)
def _rest_accelerations(P, laws, params, cc_off, q, w, rest_base):
    """Accelerations of the platform held at rest at relative coordinates ``q`` (base at 0).

    At rest the Bouc-Wen dampers sit at y = deflection, z = 0 (force k1 (delta - x0)); the
    LuGre, passive and skyhook dampers exert nothing: the stage forces at zero velocities,
    command 0.
    """
    for i in range(platform_dampers(P, w)):
        w[W_ZERO, i] = 0.0
    s = q + zeros_like(q)
    _start_kinematics(P, s, rest_base, w)  # the deflections (W_R), y at rest
    d = _stage_call(P, laws, params, cc_off, cc_off, s, rest_base, w, W_ZERO, W_RD1, W_R, W_ZERO, W_YD1)
    return second_half(d)


#: Finite-difference step of the equilibrium's Jacobian [m, m, rad]: statics linear in the
#: translations and nearly so in the rotations gain about five digits per Newton iteration.
_EQ_STEP = 1e-5


@njit(**_NJIT)
def rest_equilibrium(P, laws, params, cc_off, w, rest_base, q0):
    """Static equilibrium of a platform by Newton's method on its rest accelerations.

    The residual is the stage's own acceleration at rest (one definition of the forces), with
    a finite-difference Jacobian from ``q0`` (zeros: the answer, exactly, when no damper is
    preloaded). Returns the relative coordinates (a tuple like ``q0``).
    """
    dof = len(q0)
    q = np.empty(dof)
    for c in range(dof):
        q[c] = q0[c]
    res = np.empty(dof)
    jac = np.empty((dof, dof))
    acc = _rest_accelerations(P, laws, params, cc_off, q0, w, rest_base)
    for c in range(dof):
        res[c] = acc[c]
    for _ in range(30):
        zero = True
        for c in range(dof):
            zero = zero and res[c] == 0.0
        if zero:
            break
        for c in range(dof):
            trial = q.copy()
            trial[c] += _EQ_STEP
            shifted = _rest_accelerations(P, laws, params, cc_off, from_array(trial, q0), w, rest_base)
            for r in range(dof):
                jac[r, c] = (shifted[r] - res[r]) / _EQ_STEP
        dq = np.linalg.solve(jac, -res)
        q += dq
        acc = _rest_accelerations(P, laws, params, cc_off, from_array(q, q0), w, rest_base)
        for c in range(dof):
            res[c] = acc[c]
        small = True
        for c in range(dof):
            small = small and abs(dq[c]) <= 1e-14 * abs(q[c]) + 1e-300
        if small:
            break
    return from_array(q, q0)


@njit(**_NJIT)
def scratch_array(G, ring_size):
    """One scratch array for every per-damper value of a run (the compiled helpers then pass
    one array), with the dampers' geometry `G` in its rows and room for delay lines of
    `ring_size` sub-steps."""
    w = np.zeros((W_ROWS + 2 * ring_size, G.shape[1]))
    for i in range(G.shape[1]):
        for r in range(GEOMETRY_ROWS):
            w[W_GEOMETRY + r, i] = G[r, i]
    return w


@njit(**_NJIT)
def equilibrium(P, G, laws, params, rest_base):
    """A platform's static equilibrium (its ``platform_equilibrium``) as a run starts from it.

    ``rest_base``: a base point at rest (zeros). Returns the relative coordinates.
    """
    cc_off, _ = prepared_groups(laws, params, np.zeros(len(laws)))
    return platform_equilibrium(P, laws, params, cc_off, scratch_array(G, 0), rest_base)


@njit(inline="always", **_NJIT)
def _switch_laws(P, w, ring_size, step):
    """Each damper's law at the start of a sub-step (rows W_RD0, W_VABS0), through its delay
    line: the target command, and where a delayed law switches inside the sub-step the
    fraction and the target after it; the command at the start (W_C1)."""
    ring_on = W_ROWS
    ring_theta = W_ROWS + ring_size
    for i in range(platform_dampers(P, w)):
        on0 = 1.0 if (w[W_SWITCHING, i] > 0.0 and w[W_VABS0, i] * w[W_RD0, i] > 0.0) else 0.0
        w[W_ON0, i] = on0
        d = int(w[W_DELAY, i])
        theta_a = 1.0
        if d > 0:
            slot = step % ring_size
            w[ring_on + slot, i] = on0
            w[ring_theta + slot, i] = 1.0
            if step >= d:
                old = (step - d) % ring_size
                on_a = w[ring_on + old, i]
                theta_a = w[ring_theta + old, i]
                on_b = w[ring_on + (step - d + 1) % ring_size, i]
            else:
                on_a = 0.0
                on_b = 0.0
        else:
            on_a = on0
            on_b = on0
        w[W_TARGET, i] = on_a * w[W_LEVEL_ON, i]
        if theta_a < 1.0 and on_b != on_a:
            # The delayed law switches inside this sub-step, at a known fraction.
            w[W_TARGET_END, i] = on_b * w[W_LEVEL_ON, i]
            w[W_SPLIT, i] = theta_a
        else:
            w[W_TARGET_END, i] = w[W_TARGET, i]
            w[W_SPLIT, i] = 1.0
        w[W_C1, i] = w[W_LAG, i] if w[W_LAG_TAU, i] > 0.0 else w[W_TARGET, i]


@njit(**_NJIT)
def _locate_switches(P, w, ring_size, step, s, be):
    """Event location at the end of a sub-step: True when some damper without delay switched
    inside it (its crossing in W_SPLIT, its new target in W_TARGET_END); a delayed law keeps
    the crossing's fraction for when it takes effect."""
    geo = platform_geometry(P, s)
    redo = False
    for i in range(platform_dampers(P, w)):
        if not w[W_SWITCHING, i] > 0.0:
            continue
        _, rd, vabs, _ = platform_damper_kinematics(P, damper_geometry(w, i), s, be, geo)
        on_end = 1.0 if vabs * rd > 0.0 else 0.0
        if on_end != w[W_ON0, i]:
            # The factor that changed sign, interpolated linearly.
            theta = crossing_fraction(w[W_VABS0, i], w[W_RD0, i], vabs, rd)
            if w[W_DELAY, i] > 0.0:
                w[W_ROWS + ring_size + step % ring_size, i] = theta
                continue
            w[W_TARGET_END, i] = on_end * w[W_LEVEL_ON, i]
            w[W_SPLIT, i] = theta
            redo = True
    return redo


@njit(inline="always", **_NJIT)
def _start_kinematics(P, s, b, w):
    """Every damper's kinematics at the start of a sub-step (rows W_R, W_RD0, W_VABS0)."""
    geo = platform_geometry(P, s)
    for i in range(platform_dampers(P, w)):
        r, rd, vabs, _ = platform_damper_kinematics(P, damper_geometry(w, i), s, b, geo)
        w[W_R, i] = r
        w[W_RD0, i] = rd
        w[W_VABS0, i] = vabs


@njit(inline="always", **_NJIT)
def _save_internal(P, w, to_start):
    """Copy the internal and lag states to (True) or back from (False) their sub-step start."""
    for i in range(platform_dampers(P, w)):
        if to_start:
            w[W_Y_START, i] = w[W_Y, i]
            w[W_Z_START, i] = w[W_Z, i]
            w[W_LAG_START, i] = w[W_LAG, i]
        else:
            w[W_Y, i] = w[W_Y_START, i]
            w[W_Z, i] = w[W_Z_START, i]
            w[W_LAG, i] = w[W_LAG_START, i]


@njit(**_NJIT)
def integrate(P, G, laws, params, flags, base, fs, substeps, delay_steps, lag, store, hist, acc, sums):
    """Simulate a platform on a sampled base motion (scheme in the module docstring).

    Parameters
    ----------
    P : NamedTuple
        The platform's data, with the candidate's design (its class selects the hooks).
    G : numpy.ndarray, shape (GEOMETRY_ROWS, n_dampers)
        The dampers' geometry (the platform's layout of it).
    laws : tuple
        Per damper group, the model's laws: its code (built-in models) or the tuple of its
        compiled laws (``DamperModel.laws``); :mod:`.laws`.
    params : tuple of tuple of float
        Per group, the damper parameter vector (its model's layout).
    flags : numpy.ndarray of bool, shape (groups, 2)
        Per group: the command follows the on-off skyhook law; the design level is the
        command (MR models; otherwise the law's command is its on (1) / off (0) state and the
        level enters the force law as it is).
    base : numpy.ndarray, shape (2 C, n)
        The base channels' displacements [m] and velocities [m/s] at the samples (the
        platform's layout, read by its ``platform_base_sample``).
    fs : float
        Sampling rate [1/s].
    substeps : int
        Sub-steps per sample interval.
    delay_steps : numpy.ndarray of int64, shape (groups,)
        Command delay in sub-steps.
    lag : numpy.ndarray, shape (groups,)
        Command lag time constant [s]; 0 for none.
    store : bool
        Fill `hist` with the full history (the platform's rows).
    hist : numpy.ndarray
        The platform's history rows x n when `store`, else ignored.
    acc : numpy.ndarray, shape (measured, n)
        Output: interval-mean derivatives of the measured velocities [m/s^2] (as the
        platform stores them).
    sums : numpy.ndarray
        Output: the platform's sums of squares over the samples.

    Returns
    -------
    status : int
        STATUS_OK or STATUS_DIVERGED.
    index : int
        Sample at which the run diverged (n when it did not).
    """
    ring_size = delay_line_length(delay_steps)
    # The run's own arrays live here, for the whole run; the loop works on borrowed views.
    # bool(store): a caller's literal True or False is a type of its own in numba's typing, and
    # would compile the whole scheme once more for it; bool() makes it a run-time value.
    return _integrate(P, laws, params, flags, base, fs, substeps, delay_steps, lag, bool(store), hist, acc, sums,
                      scratch_array(G, ring_size), ring_size, hermite_tables(fs, substeps))


@njit(**_NJIT)
def delay_line_length(delay_steps):
    """Sub-steps a run's delay lines hold: the longest delay plus two.

    A call, so that its caller sees a run-time integer: a length computed in place starts as
    the literal 2 in numba's typing, which compiled the whole scheme a second time for it.
    """
    length = 2
    for a in range(delay_steps.shape[0]):
        length = max(length, delay_steps[a] + 2)
    return length


@njit(**_NJIT)
def _integrate(P, laws, params, flags, base, fs, substeps, delay_steps, lag, store, hist, acc, sums, w_owner,
               ring_size, table_owner):
    """:func:`integrate` with its scratch array (delay lines of `ring_size` sub-steps) and
    Hermite table, on borrowed views of the arrays the sub-step loop uses: the caller holds
    them for the whole call."""
    w = borrowed(w_owner)
    table = borrowed(table_owner)
    base = borrowed(base)
    hist = borrowed(hist)
    acc = borrowed(acc)
    sums = borrowed(sums)
    n = base.shape[1]
    nd = w.shape[1]
    period = 1.0 / fs
    h = period / substeps
    dtau = 1.0 / substeps
    groups = flags.shape[0]
    level = np.empty(groups)
    switching = False
    for a in range(groups):
        level[a] = platform_level(P, a) if flags[a, 1] else 1.0
        switching = switching or flags[a, 0]
    cc_off, cc_on = prepared_groups(laws, params, level)
    for i in range(nd):
        a = platform_group(P, damper_geometry(w, i))
        w[W_SWITCHING, i] = 1.0 if flags[a, 0] else 0.0
        w[W_LEVEL_ON, i] = level[a]
        w[W_DELAY, i] = delay_steps[a]
        w[W_LAG_TAU, i] = lag[a]
        for r in range(ring_size):
            w[W_ROWS + ring_size + r, i] = 1.0
    bk0 = platform_base_sample(P, base, 0)
    rest_base = zeros_like(bk0)
    eq = platform_equilibrium(P, laws, params, cc_off, w, rest_base)
    ref = platform_reference(P, eq, base)
    # The dampers' deflections at the equilibrium (the zeros of the reported deflections), and
    # the Bouc-Wen internal displacement at rest: y = deflection.
    _start_kinematics(P, eq + zeros_like(eq), rest_base, w)
    for i in range(nd):
        w[W_DEFLECTION_EQ, i] = w[W_R, i]
        w[W_Y, i] = w[W_R, i]
    s = platform_initial_state(P, eq, bk0)
    if not switching:
        # Laws that never switch: every target is 0 (the passive level enters the force law
        # as it is), once for the run.
        _switch_laws(P, w, ring_size, 0)
    # The half-sample point lies at the end (even S) or the middle (odd S) of sub-step half_j.
    half_j = (substeps - 1) // 2
    half_at_end = substeps % 2 == 0
    v_sample = platform_measured(P, s)
    v_half_prev = v_sample
    sums[:] = 0.0
    step = np.int64(0)  # not the literal 0: the helpers it enters would compile twice
    for k in range(n):
        bk0 = platform_base_sample(P, base, k)
        bk1 = platform_base_sample(P, base, k + 1 if k + 1 < n else k)
        v_sample = platform_measured(P, s)
        s_sample = s
        for j in range(substeps):
            b1 = interpolate(table_row(table, 2 * j), bk0, bk1)
            if switching or j == 0:
                _start_kinematics(P, s, b1, w)
            if switching:
                _switch_laws(P, w, ring_size, step)
            if j == 0:
                # The sample: outputs with the commands the law gives for the state here.
                _stage_call(P, laws, params, cc_off, cc_on, s, b1, w, W_C1, W_RD0, W_Y, W_Z, W_YD1)
                force_ok = True
                for i in range(nd):
                    force_ok = force_ok and abs(w[W_FORCE, i]) < FORCE_LIMIT
                if not (platform_sample(P, k, s, b1, eq, ref, w, sums, hist, store) and force_ok):
                    return STATUS_DIVERGED, k
            if k == n - 1:
                break
            start = s
            if switching:
                _save_internal(P, w, True)
            be = interpolate(table_row(table, 2 * j + 2), bk0, bk1)
            for attempt in range(2):
                s = _advance(P, laws, params, cc_off, cc_on, start, w, h, j, dtau, period, table, bk0, bk1)
                # Event location: a damper whose law differs at the end of the sub-step switched
                # inside it; the sub-step is redone once with each such damper switching at its own
                # crossing, not checked again (a sliding motion chatters at the sub-step rate,
                # averaging to the Filippov solution).
                if attempt == 1 or not switching or not _locate_switches(P, w, ring_size, step, s, be):
                    break
                _save_internal(P, w, False)
            if j == half_j:
                if half_at_end:
                    v_half = platform_measured(P, s)
                else:
                    # Mid-point of this sub-step: cubic Hermite of the state with the derivatives
                    # at both ends (third order, the RK4 dense output).
                    for i in range(nd):
                        lagged = w[W_LAG_TAU, i] > 0.0
                        w[W_CM, i] = w[W_LAG_START, i] if lagged else w[W_TARGET, i]
                        w[W_CE, i] = w[W_LAG, i] if lagged else w[W_TARGET_END, i]
                    d_start = _stage_call(P, laws, params, cc_off, cc_on, start, b1, w, W_CM, W_RD1, W_Y_START,
                                          W_Z_START, W_YD1)
                    d_end = _stage_call(P, laws, params, cc_off, cc_on, s, be, w, W_CE, W_RD4, W_Y, W_Z, W_YD4)
                    v_half = platform_measured(P, hermite_midpoint(start, s, h, d_start, d_end))
                # Mean over [t_k - T/2, t_k + T/2] (first sample: [t_0, t_0 + T/2]).
                if k == 0:
                    mean = difference_quotient(v_half, v_sample, 0.5 * period)
                else:
                    mean = difference_quotient(v_half, v_half_prev, period)
                v_half_prev = v_half
                platform_store_mean(P, k, mean, s_sample, acc, hist, store)
            step += 1
        if k == n - 1:
            platform_store_mean(P, k, difference_quotient(v_sample, v_half_prev, 0.5 * period), s_sample, acc, hist,
                                store)
    return STATUS_OK, n
