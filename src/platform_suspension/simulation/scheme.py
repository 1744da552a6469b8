"""The one compiled scheme: a platform as arrays, integrated relative to its base.

A platform is ``n`` generalised coordinates ``q`` with a mass matrix ``M``, a base that moves
in ``m`` record axes ``b`` and elements acting along relative coordinates ``d = g . q + g_b . b``
(:mod:`platform_suspension.platforms`). A rigid motion of the platform with its base,
``q = E b``, deflects no element (``g_b = -g E``), so in the coordinates relative to the base,
``r = q - E b``,

    d = g . r,     M r'' = -K r - C r' - sum_e f_e g_e - M E b'',

with ``K`` and ``C`` the springs' and viscous dampers' matrices (linear elements add up once
per design) and ``f_e`` the force of each other element (skyhook and MR dampers, end stops).
No element needs the base displacement; a skyhook element reads the absolute velocity of its
own row, ``s_e . r' + (s_e E) . b'``, so the base velocity is integrated only where one exists.
The arrays below carry ``A_K = M^-1 K``, ``A_C = M^-1 C`` and ``F = M^-1 [count_e g_e]``.

*Base motion.* The base acceleration is linear between samples (first-order hold); its
velocity, where needed, is the exact integral of that line from the first sample's value.

*Sub-steps.* Each sample interval T = 1/fs is divided into S equal sub-steps h = T / S.
The mechanical state and the Bouc-Wen internal displacements y: classical fourth-order
Runge-Kutta (RK4). The stiff internal states z (Bouc-Wen hysteresis, LuGre bristles) are
taken, at each stage, from their value at the start of the step by the model's update that
is stable for any h (its ``z_mid`` law for stages 2 and 3, its ``z_end`` law for stage 4 and
the new state; :mod:`platform_suspension.models`).

*Switching and contact.* Each skyhook-commanded element's on-off law (Eq. 5-7,
``v_abs d' > 0``) and each end stop's contact (``|d| > gap``) are evaluated at the start of a
sub-step and held over its stages, so all stages see one smooth right-hand side. Where one
differs at the end of the sub-step, the crossing is located by linear interpolation of the
factor that changed sign and the sub-step is redone in pieces, each element switching at its
own crossing (event location: second-order switch error, not first). The redo is not checked
again: on a sliding surface the law alternates at the sub-step rate, whose average tends to
the Filippov solution as h -> 0.

*Command dynamics* (per element, optional): a pure delay of D whole sub-steps, which keeps the
switch fractions of the delayed law, then a first-order lag solved exactly at the stage
times. An imposed command history (damper tests) is interpolated linearly, shifted by its
delay, and lagged the same way.

*Imposed motion* (damper tests): the coordinates and their rates follow given samples, each
linear between samples as a test records them (two channels, the velocity not the derivative of
the displacement's interpolant), instead of the equations of motion; the elements' internal
states are integrated as above; such a run has no output accelerations (they stay 0).

*Initial state.* The static equilibrium at rest relative to the base (Newton's method on the
rest forces: a Bouc-Wen accumulator preload shifts it); Bouc-Wen y at the rest deflection,
z = 0, commands 0; the lag of an imposed command history at the history's first (delayed)
value, the filter at rest on the command a test starts with.

*Outputs* at each sample t_k: the coordinates, each element's deflection about equilibrium,
force and command, each travel row's value, and for each output point the mean over the
sample interval centred on t_k of its absolute acceleration,
``o . (r'(t_k + T/2) - r'(t_k - T/2)) / T + (o E) . mean(b'')`` (half intervals at the ends):
what an ideally anti-aliased accelerometer samples, within (pi f T)^2 / 6 of the instantaneous
value at frequency f, and well defined when a force switches.

*Divergence.* A run stops at the first sample where a force is not finite or above 1e15 N, or
a deflection or travel exceeds 10 m.

References
----------
.. [1] The study, Eq. 1-26.
.. [2] Hairer E., Norsett S.P., Wanner G. (1993). Solving Ordinary Differential Equations I,
   2nd ed., Springer (Runge-Kutta methods, dense output, discontinuities).
.. [3] Hairer E., Wanner G. (1996). Solving Ordinary Differential Equations II, 2nd ed.,
   Springer (stiff problems, L-stability, extrapolation of the implicit Euler method).
.. [4] Filippov A.F. (1988). Differential Equations with Discontinuous Righthand Sides.
   Kluwer.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import types as nt

from .._compiled import jit
from ..models.damper_model import LAWS_TYPE
from ..models import end_stop, skyhook
from .element_laws import (
    COMMAND_CONSTANT, COMMAND_HISTORY, COMMAND_SWITCHED, EI_COMMAND, EI_DELAY, EI_KIND, EI_LAW, ER_COUNT, ER_LAG,
    ER_LEVEL, ER_ON, KIND_END_STOP, KIND_SKYHOOK, NO_PARAMETERS, Z_END, Z_GIVEN, Z_MID, coefficients, crossing_fraction,
    element_law, equilibrium, history_at, kinematics, parameters, prepared, prepared_coefficients)

STATUS_OK, STATUS_DIVERGED = 0, 1
#: Largest force a run accepts [N] and largest deflection or travel [m].
FORCE_LIMIT = 1e15
DIVERGENCE_LIMIT = 10.0

# Rows of the per-element scratch array of a run (columns: the elements).
# Kinematics at the start of the sub-step and the stages' relative velocities; the internal
# states (y: RK4, z: stiff) and their stage values; the commands at the start, quarter, mid-point
# and end of an RK4 piece and the lag state; the law's target before and after a located switch
# (at fraction _SPLIT of the sub-step), the held contact side of an end stop before and after a
# located contact; the states saved at the start of a sub-step; the deflection at equilibrium;
# the recorded force; the lag's decays over a quarter, half and whole piece of the length in
# _DECAY_DT (one exp per piece length, not per piece). Then the delay lines (the law's value at
# the start of each sub-step, then the fraction at which it switched to the next one's value).
_D, _DD, _VABS, _DD1, _DD2, _DD3, _DD4 = range(7)
_Y, _Z, _ZM, _Z4, _YTMP, _YD1, _YD2, _YD3, _YD4 = range(7, 16)
_C1, _CQ, _CM, _CE, _LAG = range(16, 21)
_TARGET, _TARGET_END, _TCUR, _SPLIT, _ON0, _SIDE, _SIDE_END, _MODE = range(21, 29)
_Y_START, _Z_START, _LAG_START, _D_EQ, _FORCE = range(29, 34)
_DECAY_DT, _DECAY_Q, _DECAY_M, _DECAY_E = range(34, 38)
_ROWS = 38

# numba passes every array argument of a call by value (its whole descriptor) and counts its
# references: the stage loop is therefore written out inside integrate, and the helpers it
# calls per stage take numbers and tuples only.



# --------------------------------------------------------------------------- a run

@jit()
def integrate(AK, AC, E, F, G, S, SE, O, OE, D, EI, ER, P, base_acc, base_vel0, imposed, history, history_shift,
              fs, substeps, store, acc_out, travel_stats, element_stats, hist, laws):
    """Integrate a platform over a record (the scheme of the module docstring).

    Parameters
    ----------
    AK, AC : (n, n) arrays
        ``M^-1 K`` and ``M^-1 C`` of the linear elements [1/s^2, 1/s].
    E : (n, m) array
        The coordinates' motion in a rigid motion with the base.
    F : (n, ne) array
        ``M^-1 g_e`` of each other element [1/kg or 1/(kg m^2)].
    G, S : (ne, n) arrays
        Each element's row (its deflection) and its absolute-velocity row; SE (ne, m): ``S E``.
    O, OE : (no, n), (no, m) arrays
        Each output point's acceleration row and ``O E``.
    D : (nt, n) array
        Rows whose values (travels, linear elements' deflections) are summed and tracked.
    EI, ER, P : arrays
        Each element's integer data (EI_*), real data (ER_*) and parameter vector.
    base_acc : (m, N) array
        Base acceleration at the samples [m/s^2]; ``base_vel0`` (m,) its velocity at the first.
    imposed : (2n, N) array or (0, 0)
        Imposed coordinates and their rates at the samples (damper tests), or none.
    history, history_shift : (N,) array, float
        An imposed command history and its delay [samples] (for COMMAND_HISTORY elements).
    fs : float
        Sampling rate [1/s]; `substeps` per sample interval.
    store : bool
        Fill `hist`: rows r (n) and r' (n) about the equilibrium, D r (nt), element deflection
        (ne), force (ne), command (ne) and stiff internal state z (ne: Bouc-Wen's hysteretic
        variable, LuGre's bristle deflection).
    acc_out : (no, N) array
        Output: interval-mean absolute accelerations of the output points [m/s^2].
    travel_stats : (nt, 2) array
        Output: sum of squares and peak magnitude of each D row about its equilibrium value.
    element_stats : (ne, 4) array
        Output: each element's sum of squares and peak of its deflection about equilibrium, its
        peak force magnitude, and its contacts (end stops).
    laws : None or tuple
        The laws of models written outside the package, by EI_LAW.

    Returns
    -------
    status, index : int
        STATUS_OK or STATUS_DIVERGED, and the sample it diverged at (N when it did not).
    """
    n = AK.shape[0]
    n2 = 2 * n
    m = E.shape[1]
    ne = G.shape[0]
    no = O.shape[0]
    nt = D.shape[0]
    N = base_acc.shape[1]
    period = 1.0 / fs
    h = period / substeps
    given = imposed.shape[1] > 0
    if store and (hist.shape[0] != n2 + D.shape[0] + 4 * G.shape[0] or hist.shape[1] != N):
        raise ValueError("hist must be (2n + nt + 4ne, N)")
    ring = 2
    switching = False
    for e in range(ne):
        ring = max(ring, EI[e, EI_DELAY] + 2)
        switching = switching or EI[e, EI_COMMAND] == COMMAND_SWITCHED or EI[e, EI_KIND] == KIND_END_STOP
    ring_on = _ROWS
    ring_theta = _ROWS + ring
    W = np.zeros((_ROWS + 2 * ring, ne))
    for e in range(ne):
        W[_SPLIT, e] = 1.0
        for r in range(ring):
            W[ring_theta + r, e] = 1.0
        # A law that never switches has one target for the whole run.
        command = EI[e, EI_COMMAND]
        W[_TARGET, e] = ER[e, ER_ON] if command == COMMAND_CONSTANT else 0.0
        W[_TARGET_END, e] = W[_TARGET, e]
        if command == COMMAND_HISTORY:
            W[_LAG, e] = history_at(history, -history_shift)
    K = np.zeros((4, n2))
    x = np.zeros(n2)
    x0 = np.zeros(n2)
    xs = np.zeros(n2)
    start = np.zeros(n2)
    eq = np.zeros(n2)
    ba = np.zeros(m)
    bv = np.zeros(m)
    vb = base_vel0.copy()
    vo = np.zeros(no)
    vo_sample = np.zeros(no)
    vo_prev = np.zeros(no)
    CCON, CCOFF = prepared_coefficients(EI, ER, P, laws)
    # Each element's coefficients at the mid-point and end commands of the last piece: the second
    # stage's serve the third and fourth, the end's the next piece's first when its command is the
    # same (a lagged command's state); NaN: none yet.
    CCMID = np.zeros((ne, 7))
    CCEND = np.zeros((ne, 7))
    for e in range(ne):
        CCEND[e, 0] = np.nan
    if given:
        for i in range(n2):
            x[i] = imposed[i, 0]
    else:
        rest = equilibrium(AK, F, G, EI, ER, P, CCOFF, laws)
        for i in range(n):
            x[i] = rest[i]
            eq[i] = rest[i]
    # Deflections at the equilibrium (the zeros of the reported ones); Bouc-Wen y at rest there.
    for e in range(ne):
        d, _, _ = kinematics(G, S, SE, x, vb, e)
        W[_D_EQ, e] = 0.0 if given else d
        W[_Y, e] = d
    travel_eq = np.zeros(nt)
    for t in range(nt):
        v = 0.0
        for j in range(n):
            v += D[t, j] * x[j]
        travel_eq[t] = 0.0 if given else v
        travel_stats[t, 0] = 0.0
        travel_stats[t, 1] = 0.0
    for e in range(ne):
        for c in range(4):
            element_stats[e, c] = 0.0
    # The half-sample instant: the end of sub-step half_j (S even), or its middle (S odd: that
    # sub-step is taken in two halves, so the instant is a node).
    half_j = (substeps - 1) // 2
    odd = substeps % 2 == 1 and not given  # (only the output accelerations need the instant)
    step = 0
    for k in range(N):
        last = k == N - 1
        k1 = k if last else k + 1
        for o in range(no):
            v = 0.0
            for j in range(n):
                v += O[o, j] * x[n + j]
            vo_sample[o] = v
        for j in range(substeps):
            tau_j = j * h
            if switching:
                # Each element's law at the start of the sub-step: the on-off law's target through
                # its delay line (where a delayed law switches inside the sub-step, the fraction and
                # the target after it), an end stop's contact side; the states for a redo.
                for a in range(m):
                    a0 = base_acc[a, k]
                    bv[a] = vb[a] + tau_j * (a0 + 0.5 * (base_acc[a, k1] - a0) / period * tau_j)
                for e in range(ne):
                    d, dd, vabs = kinematics(G, S, SE, x, bv, e)
                    W[_D, e] = d
                    W[_DD, e] = dd
                    W[_VABS, e] = vabs
                    W[_SPLIT, e] = 1.0
                    W[_Y_START, e] = W[_Y, e]
                    W[_Z_START, e] = W[_Z, e]
                    W[_LAG_START, e] = W[_LAG, e]
                    if EI[e, EI_KIND] == KIND_END_STOP:
                        side = end_stop.side(parameters(P, e), d)
                        W[_SIDE, e] = side
                        W[_SIDE_END, e] = side
                        W[_MODE, e] = side
                    if EI[e, EI_COMMAND] == COMMAND_SWITCHED:
                        on0 = 1.0 if vabs * dd > 0.0 else 0.0
                        W[_ON0, e] = on0
                        delay = EI[e, EI_DELAY]
                        theta_a = 1.0
                        on_a = on0
                        on_b = on0
                        if delay > 0:
                            slot = step % ring
                            W[ring_on + slot, e] = on0
                            W[ring_theta + slot, e] = 1.0
                            on_a = 0.0
                            on_b = 0.0
                            if step >= delay:
                                old = (step - delay) % ring
                                on_a = W[ring_on + old, e]
                                theta_a = W[ring_theta + old, e]
                                on_b = W[ring_on + (step - delay + 1) % ring, e]
                        W[_TARGET, e] = on_a * ER[e, ER_ON]
                        W[_TARGET_END, e] = W[_TARGET, e]
                        if theta_a < 1.0 and on_b != on_a:
                            # The delayed law switches inside this sub-step, at a known fraction.
                            W[_TARGET_END, e] = on_b * ER[e, ER_ON]
                            W[_SPLIT, e] = theta_a
            for i in range(n2):
                start[i] = x[i]
            for attempt in range(2):
                sample = j == 0 and attempt == 0
                split = False
                for e in range(ne):
                    split = split or W[_SPLIT, e] < 1.0
                frac = 0.0
                while frac < 1.0:
                    # The next piece: to the next crossing (or the half-sample node).
                    nxt = 0.5 if (odd and j == half_j and frac < 0.5) else 1.0
                    for e in range(ne):
                        if split and frac < W[_SPLIT, e] < nxt:
                            nxt = W[_SPLIT, e]
                    dt = (nxt - frac) * h
                    hh = 0.5 * dt
                    tau0 = tau_j + frac * h
                    position = k + tau0 / period
                    # Each element's commands at the piece's start, quarter, mid-point and end:
                    # toward its target (after its crossing when the piece lies beyond it) or its
                    # imposed history, through its lag (exact for a held target).
                    for e in range(ne):
                        after = split and W[_SPLIT, e] <= frac
                        if split:
                            W[_MODE, e] = W[_SIDE_END, e] if after else W[_SIDE, e]
                        target = W[_TARGET_END, e] if after else W[_TARGET, e]
                        tau = ER[e, ER_LAG]
                        if EI[e, EI_COMMAND] == COMMAND_HISTORY:
                            at = position - history_shift
                            if tau <= 0.0:
                                W[_C1, e] = history_at(history, at)
                                W[_CQ, e] = history_at(history, at + 0.25 * dt * fs)
                                W[_CM, e] = history_at(history, at + 0.5 * dt * fs)
                                W[_CE, e] = history_at(history, at + dt * fs)
                                continue
                            target = history_at(history, at + 0.5 * dt * fs)
                        if tau > 0.0:
                            if dt != W[_DECAY_DT, e]:
                                W[_DECAY_DT, e] = dt
                                W[_DECAY_Q, e] = math.exp(-0.25 * dt / tau)
                                W[_DECAY_M, e] = math.exp(-0.5 * dt / tau)
                                W[_DECAY_E, e] = math.exp(-dt / tau)
                            state = W[_LAG, e]
                            W[_C1, e] = state
                            W[_CQ, e] = target + (state - target) * W[_DECAY_Q, e]
                            W[_CM, e] = target + (state - target) * W[_DECAY_M, e]
                            W[_CE, e] = target + (state - target) * W[_DECAY_E, e]
                            W[_LAG, e] = W[_CE, e]
                        else:
                            W[_C1, e] = target
                            W[_CQ, e] = target
                            W[_CM, e] = target
                            W[_CE, e] = target
                    for i in range(n2):
                        x0[i] = x[i]
                    # The four Runge-Kutta stages (the first, at the sample, gives its outputs).
                    for st in range(4):
                        if st == 0:
                            tau_s, cm, cm2, yr, zr, zmode, rdr, ydr = tau0, _C1, _C1, _Y, _Z, Z_GIVEN, _DD1, _YD1
                        elif st == 1:
                            tau_s, cm, cm2, yr, zr, zmode, rdr, ydr = tau0 + hh, _CM, _CQ, _YTMP, _ZM, Z_MID, _DD2, _YD2
                        elif st == 2:
                            tau_s, cm, cm2, yr, zr, zmode, rdr, ydr = tau0 + hh, _CM, _CM, _YTMP, _ZM, Z_GIVEN, _DD3, _YD3
                        else:
                            tau_s, cm, cm2, yr, zr, zmode, rdr, ydr = tau0 + dt, _CE, _CM, _YTMP, _Z4, Z_END, _DD4, _YD4
                        if given:
                            s_k = tau_s * fs
                            for i in range(n2):
                                xs[i] = imposed[i, k] + s_k * (imposed[i, k1] - imposed[i, k])
                        elif st == 0:
                            for i in range(n2):
                                xs[i] = x0[i]
                        else:
                            c = dt if st == 3 else hh
                            for i in range(n2):
                                xs[i] = x0[i] + c * K[st - 1, i]
                        for a in range(0 if given else m):  # (an imposed motion's base is at rest)
                            a0 = base_acc[a, k]
                            slope = (base_acc[a, k1] - a0) / period
                            ba[a] = a0 + slope * tau_s
                            bv[a] = vb[a] + tau_s * (a0 + 0.5 * slope * tau_s)
                        for i in range(0 if given else n):  # (an imposed motion needs no rates)
                            K[st, i] = xs[n + i]
                            acc = 0.0
                            for jj in range(n):
                                acc -= AK[i, jj] * xs[jj] + AC[i, jj] * xs[n + jj]
                            for a in range(m):
                                acc -= E[i, a] * ba[a]
                            K[st, n + i] = acc
                        for e in range(ne):
                            d = 0.0
                            dd = 0.0
                            vabs = 0.0
                            for jj in range(n):
                                d += G[e, jj] * xs[jj]
                                dd += G[e, jj] * xs[n + jj]
                                vabs += S[e, jj] * xs[n + jj]
                            for a in range(m):
                                vabs += SE[e, a] * bv[a]
                            W[rdr, e] = dd
                            kind = EI[e, EI_KIND]
                            command = W[cm, e]
                            if kind == KIND_SKYHOOK:
                                f1, yd = skyhook.force(NO_PARAMETERS, (command, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), d, dd,
                                                       vabs, ER[e, ER_LEVEL], 0.0, 0.0)
                            elif kind == KIND_END_STOP:
                                f1 = end_stop.force(parameters(P, e), W[_MODE, e], d, dd)
                                yd = 0.0
                            else:
                                law = EI[e, EI_LAW]
                                p = parameters(P, e)
                                on = coefficients(CCON, e)
                                off = coefficients(CCOFF, e)
                                if st == 2:
                                    cc = coefficients(CCMID, e)
                                elif st == 0 and command == CCEND[e, 0]:
                                    cc = coefficients(CCEND, e)
                                else:
                                    cc = prepared(kind, p, command, on, off, laws, law)
                                if st == 1:
                                    for c in range(7):
                                        CCMID[e, c] = cc[c]
                                elif st == 3:
                                    for c in range(7):
                                        CCEND[e, c] = cc[c]
                                if st == 3:
                                    cc2 = coefficients(CCMID, e)
                                elif zmode != Z_GIVEN:
                                    cc2 = prepared(kind, p, W[cm2, e], on, off, laws, law)
                                else:
                                    cc2 = cc
                                if zmode == Z_MID:
                                    s_mid = 0.5 * (W[_DD1, e] + dd)
                                    zm = 0.0
                                    span = hh
                                else:
                                    s_mid = 0.5 * (W[_DD2, e] + W[_DD3, e])
                                    zm = W[_ZM, e]
                                    span = dt
                                f1, yd, z = element_law(kind, p, cc, cc2, zmode, 0.0, d, dd, vabs, ER[e, ER_LEVEL],
                                                        W[yr, e], W[zr, e], W[_Z, e], zm, span, s_mid, laws, law)
                                if zmode == Z_MID:
                                    W[_ZM, e] = z
                                elif zmode == Z_END:
                                    W[_Z4, e] = z
                            f = ER[e, ER_COUNT] * f1
                            W[ydr, e] = yd
                            if sample and st == 0 and frac == 0.0:
                                W[_D, e] = d
                                W[_FORCE, e] = f
                            for i in range(0 if given else n):
                                K[st, n + i] -= F[i, e] * f
                        if st < 3:
                            c = dt if st == 2 else hh
                            for e in range(ne):
                                W[_YTMP, e] = W[_Y, e] + c * W[ydr, e]
                        if sample and st == 0 and frac == 0.0:
                            # The sample's outputs, with the commands the law gives for the state here.
                            ok = True
                            for e in range(ne):
                                f = abs(W[_FORCE, e])
                                dev = W[_D, e] - W[_D_EQ, e]
                                element_stats[e, 0] += dev * dev
                                element_stats[e, 1] = max(element_stats[e, 1], abs(dev))
                                element_stats[e, 2] = max(element_stats[e, 2], f)
                                ok = ok and f < FORCE_LIMIT and abs(dev) < DIVERGENCE_LIMIT
                            for t in range(nt):
                                v = -travel_eq[t]
                                for i in range(n):
                                    v += D[t, i] * x[i]
                                travel_stats[t, 0] += v * v
                                travel_stats[t, 1] = max(travel_stats[t, 1], abs(v))
                                ok = ok and abs(v) < DIVERGENCE_LIMIT
                                if store:
                                    hist[n2 + t, k] = v
                            if store:
                                for i in range(n2):
                                    hist[i, k] = x[i] - eq[i]
                                row = n2 + nt
                                for e in range(ne):
                                    hist[row + e, k] = W[_D, e] - W[_D_EQ, e]
                                    hist[row + ne + e, k] = W[_FORCE, e]
                                    hist[row + 2 * ne + e, k] = W[_C1, e]
                                    hist[row + 3 * ne + e, k] = W[_Z, e]
                            if not ok:
                                return STATUS_DIVERGED, k
                            if last:
                                break
                    if last:
                        break
                    sixth = dt / 6.0
                    for i in range(n2):
                        x[i] = xs[i] if given else x0[i] + sixth * (K[0, i] + 2.0 * K[1, i] + 2.0 * K[2, i] + K[3, i])
                    for e in range(ne):
                        W[_Y, e] += sixth * (W[_YD1, e] + 2.0 * W[_YD2, e] + 2.0 * W[_YD3, e] + W[_YD4, e])
                        W[_Z, e] = W[_Z4, e]
                    if odd and j == half_j and nxt == 0.5:
                        for o in range(no):
                            v = 0.0
                            for jj in range(n):
                                v += O[o, jj] * x[n + jj]
                            vo[o] = v
                    frac = nxt
                if last or attempt == 1 or not switching:
                    break
                # Event location: an element whose law or contact differs at the end of the
                # sub-step changed inside it; the sub-step is redone once with each such element
                # switching at its own crossing (its fraction in _SPLIT), not checked again: a
                # sliding motion chatters at the sub-step rate, averaging to the Filippov
                # solution. A delayed law keeps its crossing's fraction for when it takes effect.
                for a in range(m):
                    a0 = base_acc[a, k]
                    bv[a] = vb[a] + (tau_j + h) * (a0 + 0.5 * (base_acc[a, k1] - a0) / period * (tau_j + h))
                redo = False
                for e in range(ne):
                    kind = EI[e, EI_KIND]
                    switched = EI[e, EI_COMMAND] == COMMAND_SWITCHED
                    if not (switched or kind == KIND_END_STOP):
                        continue
                    d, dd, vabs = kinematics(G, S, SE, x, bv, e)
                    if kind == KIND_END_STOP:
                        p = parameters(P, e)
                        s0 = W[_SIDE, e]
                        s1 = end_stop.side(p, d)
                        element_stats[e, 2] = max(element_stats[e, 2],
                                                  abs(ER[e, ER_COUNT] * end_stop.force(p, s1, d, dd)))
                        if s1 != s0:
                            if s0 == 0.0:
                                element_stats[e, 3] += 1.0
                            # The boundary crossed first: +gap when leaving or entering the upper side.
                            gap = p[end_stop.STOP_GAP]
                            edge = gap if (s0 > 0.0 or (s0 == 0.0 and s1 > 0.0)) else -gap
                            d0 = W[_D, e]
                            W[_SIDE_END, e] = s1
                            W[_SPLIT, e] = min(max((edge - d0) / (d - d0), 0.0), 1.0) if d != d0 else 1.0
                            redo = True
                    else:
                        on_end = 1.0 if vabs * dd > 0.0 else 0.0
                        if on_end != W[_ON0, e]:
                            theta = crossing_fraction(W[_VABS, e], W[_DD, e], vabs, dd)
                            if EI[e, EI_DELAY] > 0:
                                W[ring_theta + step % ring, e] = theta
                            else:
                                W[_TARGET_END, e] = on_end * ER[e, ER_ON]
                                W[_SPLIT, e] = theta
                                redo = True
                if not redo:
                    break
                for i in range(n2):
                    x[i] = start[i]
                for e in range(ne):
                    W[_Y, e] = W[_Y_START, e]
                    W[_Z, e] = W[_Z_START, e]
                    W[_LAG, e] = W[_LAG_START, e]
            if last:
                break
            if j == half_j and no > 0 and not given:
                if not odd:
                    for o in range(no):
                        v = 0.0
                        for jj in range(n):
                            v += O[o, jj] * x[n + jj]
                        vo[o] = v
                # Mean over [t_k - T/2, t_k + T/2] (first sample: [t_0, t_0 + T/2]).
                for o in range(no):
                    rel = (vo[o] - vo_sample[o]) / (0.5 * period) if k == 0 else (vo[o] - vo_prev[o]) / period
                    base = 0.0
                    for a in range(m):
                        if k == 0:
                            mean = 0.75 * base_acc[a, 0] + 0.25 * base_acc[a, 1]
                        else:
                            mean = 0.125 * (base_acc[a, k - 1] + 6.0 * base_acc[a, k] + base_acc[a, k1])
                        base += OE[o, a] * mean
                    acc_out[o, k] = rel + base
                    vo_prev[o] = vo[o]
            step += 1
        if not last:
            for a in range(m):
                vb[a] += 0.5 * period * (base_acc[a, k] + base_acc[a, k1])
    if N > 1:
        for o in range(no):
            base = 0.0
            for a in range(m):
                base += OE[o, a] * (0.25 * base_acc[a, N - 2] + 0.75 * base_acc[a, N - 1])
            acc_out[o, N - 1] = (vo_sample[o] - vo_prev[o]) / (0.5 * period) + base
    return STATUS_OK, N


#: The kernels' forms for the laws of models written outside the package, by kernel and
#: argument types (compiled on first use, then loaded from the cache).
_LAWS_FORMS: dict = {}


def run_kernel(kernel, args, laws):
    """``kernel(*args, laws)``: :func:`integrate` (or a function it calls) with its last argument,
    the laws of the elements' models written outside the package (a tuple of their
    ``DamperModel.laws``, indexed by EI_LAW) or None.

    With laws, the kernel's form for them runs: compiled the first time for these argument types
    (about half a minute), with the laws typed as function values, so one compiled form serves
    every such model.
    """
    from .compiled_cache import call_kernel

    return call_kernel(*kernel_form(kernel, args, laws), *args)


def kernel_form(kernel, args, laws):
    """``(form, laws)``: the compiled function that runs ``kernel(*args, laws)`` and the value of its
    last argument. A caller that calls the form itself (from several threads: it releases the
    GIL) holds :func:`.compiled_cache.quiet_compilation` around the calls."""
    if laws is None:
        return kernel, None
    from .compiled_cache import compiled_for

    signature = tuple(numba.typeof(a) for a in args) + (nt.UniTuple(LAWS_TYPE, len(laws)),)
    key = (kernel.__name__, signature)
    if key not in _LAWS_FORMS:
        _LAWS_FORMS[key] = compiled_for(kernel.py_func, signature)
    return _LAWS_FORMS[key], laws
