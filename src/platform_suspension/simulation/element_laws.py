"""One element of the compiled scheme (:mod:`.scheme`): its law in a stage, its command, the statics.

The functions here take numbers, tuples and the run's small arrays; the scheme calls them per
element and per Runge-Kutta stage. Springs and viscous dampers never come here: they are the
stiffness and damping matrices of the scheme. Those called per stage or sub-step are inlined
into the scheme (numba's ``inline="always"``): a run of a skyhook unit takes a third less time,
an MR unit's a fifth, for about a tenth more compile time; the numbers are bit-identical.
"""

from __future__ import annotations

import math

import numpy as np

from .._compiled import jit
from ..models import bouc_wen, end_stop, lugre
from ..models.damper_model import BOUC_WEN_CODE, GENERIC, LUGRE_CODE, SKYHOOK_CODE

#: Element kinds the scheme integrates (springs and viscous dampers enter K and C instead).
KIND_GENERIC, KIND_SKYHOOK, KIND_BOUC_WEN, KIND_LUGRE, KIND_END_STOP = (
    GENERIC, SKYHOOK_CODE, BOUC_WEN_CODE, LUGRE_CODE, end_stop.END_STOP_CODE)

#: How an element's command is set: none; the on-off skyhook law at a level; a constant
#: level; an imposed history.
COMMAND_NONE, COMMAND_SWITCHED, COMMAND_CONSTANT, COMMAND_HISTORY = 0, 1, 2, 3

#: Columns of the elements' integer data.
EI_KIND, EI_COMMAND, EI_DELAY, EI_LAW = 0, 1, 2, 3
EI_SIZE = 4
#: Columns of the elements' real data: force multiplier (identical elements in parallel), the
#: level its force law reads (c_sky, or an MR damper's command), the command while its law is on
#: (an MR damper's level; 1 for a skyhook's on state), the command lag [s].
ER_COUNT, ER_LEVEL, ER_ON, ER_LAG = 0, 1, 2, 3
ER_SIZE = 4

# What a stage does with the stiff state z: take it as given, or update it to the step's
# mid-point (z_mid) or end (z_end).
Z_GIVEN, Z_MID, Z_END = 0, 1, 2

NO_PARAMETERS = (0.0,) * 14


# --------------------------------------------------------------------------- one element's law

@jit(inline="always")
def parameters(P, e):
    """Element e's parameter vector (row e of `P`) as the models' laws take it."""
    return (P[e, 0], P[e, 1], P[e, 2], P[e, 3], P[e, 4], P[e, 5], P[e, 6], P[e, 7], P[e, 8], P[e, 9], P[e, 10],
            P[e, 11], P[e, 12], P[e, 13])


@jit(inline="always")
def coefficients(C, e):
    """Row e of prepared coefficients as a tuple."""
    return (C[e, 0], C[e, 1], C[e, 2], C[e, 3], C[e, 4], C[e, 5], C[e, 6])


@jit(inline="always")
def prepare(kind, p, command, laws, law):
    """The model's coefficients at a command, prepared once for many uses (element 0: the command)."""
    if kind == KIND_BOUC_WEN:
        return bouc_wen.prepare(p, command)
    if kind == KIND_LUGRE:
        return lugre.prepare(p, command)
    if laws is not None:
        if kind == KIND_GENERIC:
            return laws[law][0](p, command)
    return (command, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@jit(inline="always")
def prepared(kind, p, command, on, off, laws, law):
    """The coefficients at `command`: the on-off law's two levels (`on`, `off`) are prepared
    once per run, a lagged command between them anew."""
    if command == on[0]:
        return on
    if command == off[0]:
        return off
    return prepare(kind, p, command, laws, law)


@jit(inline="always")
def element_law(kind, p, cc, cc2, zmode, held_side, d, dd, vabs, level, y, z, z0, zm, dt, s_mid, laws, law):
    """One element in one stage: ``(force of one element, y', z)``.

    `cc` are the coefficients at the stage's command. With `zmode` Z_MID the stiff state is the
    model's ``z_mid(p, cc2, cc, ..., z0, dt, s_mid)`` (`cc2`: the quarter-step command's), with
    Z_END its ``z_end(p, cc, cc2, ..., z0, zm, dt, s_mid)`` (`cc2`: the mid-point's), else `z`.
    An end stop's force is that of its held contact side.
    """
    if kind == KIND_SKYHOOK:
        return cc[0] * level * vabs, 0.0, z
    if kind == KIND_END_STOP:
        return end_stop.force(p, held_side, d, dd), 0.0, z
    if kind == KIND_BOUC_WEN:
        if zmode == Z_MID:
            z = bouc_wen.z_mid(p, cc2, cc, d, dd, y, z0, dt, s_mid)
        elif zmode == Z_END:
            z = bouc_wen.z_end(p, cc, cc2, d, dd, y, z0, zm, dt, s_mid)
        f, yd = bouc_wen.force(p, cc, d, dd, vabs, level, y, z)
        return f, yd, z
    if kind == KIND_LUGRE:
        if zmode == Z_MID:
            z = lugre.z_mid(p, cc2, cc, d, dd, y, z0, dt, s_mid)
        elif zmode == Z_END:
            z = lugre.z_end(p, cc, cc2, d, dd, y, z0, zm, dt, s_mid)
        f, yd = lugre.force(p, cc, d, dd, vabs, level, y, z)
        return f, yd, z
    if laws is not None:
        if zmode == Z_MID:
            z = laws[law][2](p, cc2, cc, d, dd, y, z0, dt, s_mid)
        elif zmode == Z_END:
            z = laws[law][3](p, cc, cc2, d, dd, y, z0, zm, dt, s_mid)
        f, yd = laws[law][1](p, cc, d, dd, vabs, level, y, z)
        return f, yd, z
    return 0.0, 0.0, z


@jit(inline="always")
def crossing_fraction(v0, rd0, v1, rd1):
    """Fraction of a step at which the skyhook product v_abs d' changes sign: each factor that
    changes sign is interpolated linearly, the earlier crossing counts."""
    theta = 1.0
    if (v0 > 0.0) != (v1 > 0.0) and v0 != v1:
        theta = min(theta, v0 / (v0 - v1))
    if (rd0 > 0.0) != (rd1 > 0.0) and rd0 != rd1:
        theta = min(theta, rd0 / (rd0 - rd1))
    return min(max(theta, 0.0), 1.0)


@jit()
def history_at(history, position):
    """Linear interpolation of command samples at a fractional sample index (held at the ends)."""
    last = history.shape[0] - 1
    if position <= 0.0:
        return history[0]
    if position >= last:
        return history[last]
    i = int(math.floor(position))
    f = position - i
    return history[i] + f * (history[i + 1] - history[i])


# --------------------------------------------------------------------------- statics

@jit()
def rest_acceleration(r, AK, F, G, EI, ER, P, CCOFF, res, laws):
    """Accelerations of the platform held at rest at relative coordinates `r`: the springs and
    each element's force at rest (a Bouc-Wen damper at y = d, z = 0: its accumulator force
    k1 (d - x0); an end stop its contact force; the other dampers nothing)."""
    n = AK.shape[0]
    for i in range(n):
        acc = 0.0
        for j in range(n):
            acc -= AK[i, j] * r[j]
        res[i] = acc
    for e in range(G.shape[0]):
        d = 0.0
        for j in range(n):
            d += G[e, j] * r[j]
        kind = EI[e, EI_KIND]
        p = parameters(P, e)
        cc = coefficients(CCOFF, e)
        held = end_stop.side(p, d) if kind == KIND_END_STOP else 0.0
        f1, _, _ = element_law(kind, p, cc, cc, Z_GIVEN, held, d, 0.0, 0.0, ER[e, ER_LEVEL], d, 0.0, 0.0, 0.0, 0.0,
                               0.0, laws, EI[e, EI_LAW])
        f = ER[e, ER_COUNT] * f1
        for i in range(n):
            res[i] -= F[i, e] * f


#: Finite-difference step of the equilibrium's Jacobian [m or rad]: statics linear in the
#: coordinates (springs, preloads) converge in one or two Newton iterations.
EQUILIBRIUM_STEP = 1e-5


@jit()
def solve_small(a, b):
    """``a x = b`` for a small dense system: Gaussian elimination with partial pivoting (as LAPACK's
    dgesv for these sizes). numba's ``np.linalg.solve`` would cost about 10 s of compile time."""
    n = b.shape[0]
    lu = a.copy()
    x = b.copy()
    for k in range(n):
        p = k
        for i in range(k + 1, n):
            if abs(lu[i, k]) > abs(lu[p, k]):
                p = i
        if lu[p, k] == 0.0:
            raise ValueError("singular Jacobian of the static equilibrium")
        if p != k:
            for j in range(n):
                lu[k, j], lu[p, j] = lu[p, j], lu[k, j]
            x[k], x[p] = x[p], x[k]
        inverse = 1.0 / lu[k, k]
        for i in range(k + 1, n):
            factor = lu[i, k] * inverse
            for j in range(k + 1, n):
                lu[i, j] -= factor * lu[k, j]
            x[i] -= factor * x[k]
    for k in range(n - 1, -1, -1):
        x[k] /= lu[k, k]
        for i in range(k):
            x[i] -= x[k] * lu[i, k]
    return x


@jit()
def equilibrium(AK, F, G, EI, ER, P, CCOFF, laws):
    """Static equilibrium of a platform at rest on its base (relative coordinates), by Newton's
    method on the rest accelerations with a finite-difference Jacobian from 0 (the answer,
    exactly, when no element is preloaded)."""
    n = AK.shape[0]
    r = np.zeros(n)
    res = np.empty(n)
    shifted = np.empty(n)
    jac = np.empty((n, n))
    rest_acceleration(r, AK, F, G, EI, ER, P, CCOFF, res, laws)
    for _ in range(30):
        zero = True
        for i in range(n):
            zero = zero and res[i] == 0.0
        if zero:
            break
        for c in range(n):
            trial = r.copy()
            trial[c] += EQUILIBRIUM_STEP
            rest_acceleration(trial, AK, F, G, EI, ER, P, CCOFF, shifted, laws)
            for i in range(n):
                jac[i, c] = (shifted[i] - res[i]) / EQUILIBRIUM_STEP
        dr = solve_small(jac, -res)
        r += dr
        rest_acceleration(r, AK, F, G, EI, ER, P, CCOFF, res, laws)
        small = True
        for i in range(n):
            small = small and abs(dr[i]) <= 1e-14 * abs(r[i]) + 1e-300
        if small:
            break
    return r


@jit()
def prepared_coefficients(EI, ER, P, laws):
    """Each element's prepared coefficients while its law is on and off (two arrays, 7 columns)."""
    ne = EI.shape[0]
    on = np.zeros((ne, 7))
    off = np.zeros((ne, 7))
    for e in range(ne):
        p = parameters(P, e)
        a = prepare(EI[e, EI_KIND], p, ER[e, ER_ON], laws, EI[e, EI_LAW])
        b = prepare(EI[e, EI_KIND], p, 0.0, laws, EI[e, EI_LAW])
        for c in range(7):
            on[e, c] = a[c]
            off[e, c] = b[c]
    return on, off




@jit(inline="always")
def kinematics(G, S, SE, x, bv, e):
    """Element e's deflection, its rate and its absolute velocity at state `x`, base velocity `bv`."""
    n = G.shape[1]
    d = 0.0
    dd = 0.0
    vabs = 0.0
    for j in range(n):
        d += G[e, j] * x[j]
        dd += G[e, j] * x[n + j]
        vabs += S[e, j] * x[n + j]
    for a in range(SE.shape[1]):
        vabs += SE[e, a] * bv[a]
    return d, dd, vabs
