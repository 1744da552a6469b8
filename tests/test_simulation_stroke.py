"""The damper driven by measured histories (simulation/stroke.py) against independent calculations."""

from bisect import bisect_right
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import odeint

from platform_suspension.errors import InputError
from platform_suspension.models import MRBoucWen, MRLuGre, load_parameter_set
from platform_suspension.simulation import stroke_response
from platform_suspension.simulation.stroke import damper_force_response, normalised_rms_error

SHARED_RECORD = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "sd1000_white_noise_test.csv"
needs_record = pytest.mark.skipif(not SHARED_RECORD.is_file(),
                                  reason=f"shared SD-1000 test record not found at {SHARED_RECORD}")


def spencer_reference(params, eta, t, x, v, cmd, t_end):
    """Spencer et al. (1997) Eq. 1-7 integrated by SciPy's odeint (ODEPACK LSODA, tight tolerance).

    States (y, z, u); x, v and the command are interpolated linearly between samples.
    Written from the paper's equations, independently of the product's kernels; the right-hand
    side works on Python floats (ODEPACK calls it about 50 times per sample).
    """
    P = {k: float(value) for k, value in params.items()}
    alpha_a, alpha_b, c0a, c0b, c1a, c1b, k0 = (P[k] for k in ("alpha_a", "alpha_b", "c0a", "c0b", "c1a", "c1b", "k0"))
    gamma, beta, A, n_exp = P["gamma"], P["beta"], P["A"], P["n"]
    ts, xs, vs, cs = (np.asarray(a, dtype=float).tolist() for a in (t, x, v, cmd))
    last = len(ts) - 1

    def inputs(s):
        if s <= ts[0]:
            return xs[0], vs[0], cs[0]
        if s >= ts[last]:
            return xs[last], vs[last], cs[last]
        i = bisect_right(ts, s) - 1
        w = (s - ts[i]) / (ts[i + 1] - ts[i])
        return xs[i] + w * (xs[i + 1] - xs[i]), vs[i] + w * (vs[i + 1] - vs[i]), cs[i] + w * (cs[i + 1] - cs[i])

    def rhs(s, q):
        y, z, u = float(q[0]), float(q[1]), float(q[2])
        x_s, v_s, c_s = inputs(s)
        alpha = alpha_a + alpha_b * u
        c0 = c0a + c0b * u
        c1 = c1a + c1b * u
        ydot = (alpha * z + c0 * v_s + k0 * (x_s - y)) / (c0 + c1)
        w = v_s - ydot
        zdot = -gamma * abs(w) * z * abs(z) ** (n_exp - 1) - beta * w * abs(z) ** n_exp + A * w
        udot = -eta * (u - c_s)
        return [ydot, zdot, udot]

    keep = t <= t_end
    states, info = odeint(rhs, [x[0], 0.0, cmd[0]], t[keep], tfirst=True, rtol=1e-8, atol=[1e-12, 1e-12, 1e-10],
                          hmax=0.5 * (t[1] - t[0]), mxstep=100000, full_output=True)
    assert info["message"] == "Integration successful.", info["message"]
    y, z, u = states.T
    x_k, v_k = x[keep], v[keep]
    alpha = alpha_a + alpha_b * u
    c0 = c0a + c0b * u
    c1 = c1a + c1b * u
    ydot = (alpha * z + c0 * v_k + k0 * (x_k - y)) / (c0 + c1)
    return c1 * ydot + P["k1"] * (x_k - P["x0"])


@needs_record
@pytest.mark.xdist_group("sd1000-record")
def test_published_set_predicts_shared_record_like_an_independent_integration(shared_sd1000_test):
    test = shared_sd1000_test
    r = damper_force_response("spencer_1997_sd1000", test.displacement, test.velocity, test.command, test.fs)
    full = r.normalised_rms_error(test.force)
    assert 0.22 < full < 0.26, full  # about 0.24, as published for this set and record
    assert r.eta == 190.0 and r.delay == 0.0
    # Independent calculation on the first 0.75 s (the command switches 27 times).
    pset = load_parameter_set("spencer_1997_sd1000")
    t = test.time - test.time[0]
    t_end = 0.75
    keep = t <= t_end
    ref = spencer_reference(dict(pset.parameters), 190.0, t, test.displacement, test.velocity, test.command, t_end)
    assert np.count_nonzero(np.diff(test.command[keep] > 1.1)) > 20
    e_ref = normalised_rms_error(ref, test.force[keep])
    e_kernel = normalised_rms_error(r.force[keep], test.force[keep])
    assert abs(e_kernel - e_ref) < 0.03 * e_ref, (e_kernel, e_ref)
    # The force histories themselves agree to about 1 % of the force's spread.
    assert np.sqrt(np.mean((r.force[keep] - ref) ** 2)) < 0.015 * np.std(test.force[keep])


@needs_record
@pytest.mark.xdist_group("sd1000-record")
def test_command_filter_matters_on_the_shared_record(shared_sd1000_test):
    test = shared_sd1000_test
    with_filter = damper_force_response("spencer_1997_sd1000", test.displacement, test.velocity, test.command,
                                        test.fs, substeps=2)
    without = damper_force_response("spencer_1997_sd1000", test.displacement, test.velocity, test.command,
                                    test.fs, substeps=2, eta=0.0)
    assert without.normalised_rms_error(test.force) > 1.5 * with_filter.normalised_rms_error(test.force)


def _sine(fs=2000.0, f=2.5, amp=0.015, cycles=3):
    t = np.arange(int(cycles * fs / f) + 1) / fs
    w = 2 * np.pi * f
    return t, amp * np.sin(w * t), amp * w * np.cos(w * t)


@pytest.mark.parametrize("model", ["bouc-wen", "lugre"])
def test_constant_command_matches_the_products_stroke_response(model):
    # Same damper, constant command, no command dynamics: the held-command path of the scheme
    # (stroke_response at 10 sub-steps) and its command-history path give the same force.
    t, x, v = _sine()
    if model == "bouc-wen":
        damper = MRBoucWen(3000.0, 1.5, parameter_set="spencer_1997_sd1000")
    else:
        damper = MRLuGre(3000.0, 2.0, parameter_set="lord_rd1097_lugre_assumed")
    ref = stroke_response(damper, x, v, 2000.0, substeps=10)
    ours = damper_force_response(damper, x, v, damper.command, 2000.0, eta=0.0, substeps=10)
    assert np.sqrt(np.mean((ours.force - ref.force) ** 2)) < 0.01 * np.std(ref.force)


def test_spencer_peak_forces_at_the_two_command_levels():
    # Spencer et al. (1997): 1.5 cm / 2.5 Hz stroke, about +478 / -622 N at 0 V and
    # +1547 / -1691 N at 2.25 V (REFERENCES.md).
    t, x, v = _sine(cycles=4)
    last = t >= 2 / 2.5 * 1.0
    for command, (hi, lo) in ((0.0, (478.0, -622.0)), (2.25, (1547.0, -1691.0))):
        r = damper_force_response("spencer_1997_sd1000", x, v, command, 2000.0)
        assert r.force[last].max() == pytest.approx(hi, rel=0.06)
        assert r.force[last].min() == pytest.approx(lo, rel=0.06)


def test_delay_shifts_the_command_and_force_scale_scales_the_force():
    fs = 2000.0
    t, x, v = _sine(fs=fs)
    cmd = np.where(t > 0.5, 2.25, 0.0)
    r0 = damper_force_response("spencer_1997_sd1000", x, v, cmd, fs, eta=0.0)
    r1 = damper_force_response("spencer_1997_sd1000", x, v, cmd, fs, eta=0.0, delay=0.02)
    # The delayed command reaches the switch 20 ms later.
    assert np.argmax(r1.filtered_command > 1.0) - np.argmax(r0.filtered_command > 1.0) == pytest.approx(0.02 * fs, abs=1)
    half = damper_force_response("spencer_1997_sd1000", x, v, cmd, fs, force_scale=0.5, eta=0.0)
    assert np.allclose(half.force, 0.5 * r0.force, rtol=1e-9, atol=1e-9 * np.abs(r0.force).max())
    # The filter lags the command by 1/eta.
    rf = damper_force_response("spencer_1997_sd1000", x, v, cmd, fs, eta=190.0, substeps=4)
    i = int(round((0.5 + 1 / 190.0) * fs))
    assert rf.filtered_command[i] == pytest.approx(2.25 * (1 - np.exp(-1)), rel=0.05)


def test_bad_inputs_are_one_line_input_errors():
    x = np.zeros(10)
    with pytest.raises(InputError, match="equal length"):
        damper_force_response("spencer_1997_sd1000", x, np.zeros(9), 0.0, 100.0)
    with pytest.raises(InputError, match="not finite at sample 3"):
        bad = x.copy()
        bad[3] = np.nan
        damper_force_response("spencer_1997_sd1000", bad, x, 0.0, 100.0)
    with pytest.raises(InputError, match="sampling rate"):
        damper_force_response("spencer_1997_sd1000", x, x, 0.0, 0.0)
    with pytest.raises(InputError, match="delay"):
        damper_force_response("spencer_1997_sd1000", x, x, 0.0, 100.0, delay=-1.0)
    with pytest.raises(InputError, match="unknown parameter set"):
        damper_force_response("no_such_set", x, x, 0.0, 100.0)


def test_a_model_carries_its_own_command_dynamics():
    fs = 2000.0
    t, x, v = _sine(fs=fs)
    cmd = np.where(t > 0.5, 2.25, 0.0)
    from_set = damper_force_response("spencer_1997_sd1000", x, v, cmd, fs)  # the set's eta = 190 1/s
    lagged = MRBoucWen(3000.0, 2.25, parameter_set="spencer_1997_sd1000", command_lag=1 / 190.0)
    plain = MRBoucWen(3000.0, 2.25, parameter_set="spencer_1997_sd1000")  # Eq. 8-15: no dynamics
    assert np.allclose(damper_force_response(lagged, x, v, cmd, fs).force, from_set.force)
    r_plain = damper_force_response(plain, x, v, cmd, fs)
    assert r_plain.eta == 0.0
    assert np.allclose(r_plain.force, damper_force_response("spencer_1997_sd1000", x, v, cmd, fs, eta=0.0).force)
