"""Damper physics: energy, hysteresis loops, command dependence, published characterisation."""

import numpy as np
import pytest

from platform_suspension.excitation import from_arrays
from platform_suspension.simulation import simulate, stroke_response
from platform_suspension.models import lugre as forces
from platform_suspension.models import MRBoucWen, MRLuGre, Skyhook, load_parameter_set

SPENCER = load_parameter_set("spencer_1997_sd1000")
LUGRE = load_parameter_set("lord_rd1097_lugre_assumed")


def sine_stroke(amplitude, f_hz, fs, cycles):
    t = np.arange(int(round(cycles * fs / f_hz))) / fs
    w = 2 * np.pi * f_hz
    return amplitude * np.sin(w * t), amplitude * w * np.cos(w * t), t


def last_cycle(response, fs, f_hz):
    n = int(round(fs / f_hz))
    return slice(response.force.size - n - 1, response.force.size)


def loop_energy(response, cycle):
    """Work done on the damper over one closed cycle, integral of F dr [J]."""
    return float(np.trapezoid(response.force[cycle] * response.velocity[cycle], response.time[cycle]))


# --------------------------------------------------------------------------- Spencer et al. 1997

@pytest.mark.parametrize("volts, peak_pos, peak_neg", [(0.0, 478.0, -622.0), (2.25, 1547.0, -1691.0)])
def test_bouc_wen_reproduces_spencer_sd1000_characterisation(volts, peak_pos, peak_neg):
    # Spencer et al. (1997): 1.5 cm, 2.5 Hz sinusoidal stroke; peak forces about +478 / -622 N
    # at 0 V and +1547 / -1691 N at 2.25 V (the asymmetry is the preload k1 x0 = 71.5 N).
    fs = 2000.0
    r, rd, _ = sine_stroke(0.015, 2.5, fs, 4)
    res = stroke_response(MRBoucWen(4000.0, volts, parameter_set=SPENCER), r, rd, fs)
    cycle = last_cycle(res, fs, 2.5)
    assert res.force[cycle].max() == pytest.approx(peak_pos, rel=0.02)
    assert res.force[cycle].min() == pytest.approx(peak_neg, rel=0.02)
    # The asymmetry is the accumulator force k1 (0 - x0) = -71.5 N.
    mid = 0.5 * (res.force[cycle].max() + res.force[cycle].min())
    assert mid == pytest.approx(-SPENCER.parameters["k1"] * SPENCER.parameters["x0"], rel=0.05)


def test_bouc_wen_hysteretic_variable_stays_within_its_envelope():
    fs = 2000.0
    r, rd, _ = sine_stroke(0.015, 2.5, fs, 3)
    res = stroke_response(MRBoucWen(4000.0, 2.25, parameter_set=SPENCER), r, rd, fs)
    p = SPENCER.parameters
    z_max = (p["A"] / (p["gamma"] + p["beta"])) ** (1 / p["n"])
    assert np.abs(res.internal).max() <= z_max * (1 + 1e-12)
    assert np.abs(res.internal).max() > 0.99 * z_max  # a 1.5 cm stroke saturates it


# --------------------------------------------------------------------------- energy

@pytest.mark.parametrize("model, commands", [
    ("bouc-wen", (0.0, 0.5, 1.0, 2.25)),
    ("lugre", (0.0, 1.0, 2.0, 3.02, 4.0)),
])
@pytest.mark.parametrize("amplitude", [2e-4, 5e-3, 2e-2])
def test_closed_cycles_dissipate_and_more_with_command(model, commands, amplitude):
    fs, f_hz = 2000.0, 2.0
    r, rd, _ = sine_stroke(amplitude, f_hz, fs, 3)
    energies, peaks = [], []
    for command in commands:
        damper = (MRBoucWen(4000.0, command, parameter_set=SPENCER) if model == "bouc-wen"
                  else MRLuGre(3000.0, command, parameter_set=LUGRE))
        res = stroke_response(damper, r, rd, fs)
        cycle = last_cycle(res, fs, f_hz)
        energies.append(loop_energy(res, cycle))
        peaks.append(np.abs(res.force[cycle]).max())
    assert all(e > 0 for e in energies), energies
    assert all(b > a for a, b in zip(energies[:-1], energies[1:])), energies
    assert all(b > a for a, b in zip(peaks[:-1], peaks[1:])), peaks


def test_idealised_skyhook_never_supplies_power():
    rng = np.random.default_rng(11)
    a = rng.standard_normal(4000)
    base = from_arrays(400.0, x=a).axis("x")
    res = simulate(Skyhook(4119.7, 2500.0), 220.0, base, 8.0, start=1.0)
    power = res.damper_force * res.relative_velocity
    assert np.all(power >= 0.0)
    on = res.velocity * res.relative_velocity > 0
    assert 0.2 < on.mean() < 0.95  # both states occur
    np.testing.assert_array_equal(res.damper_force[~on], 0.0)
    # (the velocity history rebuilt from the base acceleration as the scheme integrates it: to rounding)
    np.testing.assert_allclose(res.damper_force[on], 2500.0 * res.velocity[on], rtol=1e-12)
    np.testing.assert_array_equal(res.command, on.astype(float))


@pytest.mark.parametrize("damper, mass", [
    (MRBoucWen(3005.4, 1.08, parameter_set=SPENCER, force_scale=0.06), 220.0),
    (MRLuGre(3010.7, 3.02, parameter_set=LUGRE), 170.0),
])
def test_mr_dampers_absorb_energy_from_the_platform(damper, mass):
    rng = np.random.default_rng(5)
    base = from_arrays(400.0, x=rng.standard_normal(6000)).axis("x")
    res = simulate(damper, mass, base, 12.0, start=1.0)
    work = np.trapezoid(res.damper_force * res.relative_velocity, res.time)
    assert work > 0
    # The on-off law: the command is the level where x' (x' - u') > 0 (at the sample), else 0.
    on = res.velocity * res.relative_velocity > 0
    np.testing.assert_array_equal(res.command, np.where(on, damper.command, 0.0))


# --------------------------------------------------------------------------- LuGre

def test_lugre_steady_sliding_follows_the_stribeck_curve():
    # At constant relative velocity s the LuGre force settles at g(s) + sigma2 s with
    # g(s) = F_C + (F_S - F_C) exp(-(s/v_S)^2) (Eq. 17-19): an exact property of the model.
    p = LUGRE.parameters
    fs = 1000.0
    t = np.arange(int(4 * fs)) / fs
    for command in (0.0, 1.5, 4.0):
        fc = p["F0"] + p["A_C"] * forces.langevin(command / p["B_C"])
        fst = p["F_SA"] * command + p["F_SB"]
        vs = p["v_sA"] * command + p["v_sB"]
        sigma2 = p["sigma2a"] * command + p["sigma2b"]
        for s in (0.003, 0.01, 0.05, 0.2):
            res = stroke_response(MRLuGre(3000.0, command, parameter_set=LUGRE), s * t, np.full(t.size, s), fs)
            expected = fc + (fst - fc) * np.exp(-(s / vs) ** 2) + sigma2 * s
            assert res.force[-1] == pytest.approx(expected, rel=1e-6), (command, s)


def test_lugre_coulomb_force_saturates_with_command():
    # F_C(I) = F0 + A_C [coth(I/B_C) - B_C/I]: rises from F0, concave, bounded by F0 + A_C.
    p = LUGRE.parameters
    pv = forces.lugre_vector(p)
    currents = np.linspace(0.0, 4.0, 9)
    fc = np.array([forces.lugre_coulomb_force(pv, i) for i in currents])
    assert fc[0] == p["F0"]
    steps = np.diff(fc)
    assert np.all(steps > 0) and np.all(np.diff(steps) < 0)
    assert fc[-1] < p["F0"] + p["A_C"]
    # Small-argument series and closed form agree where they meet.
    assert forces.langevin(0.0099999) == pytest.approx(1 / np.tanh(0.0099999) - 1 / 0.0099999, rel=1e-9)
    assert forces.langevin(2.0) == pytest.approx(1 / np.tanh(2.0) - 0.5, rel=1e-15)


def test_lugre_force_at_zero_velocity_is_the_stuck_bristle_force():
    # At a stroke reversal the velocity is zero but the bristles are still deflected: the
    # force there lies between the Coulomb and the breakaway force, with the sign of the
    # motion that preceded it (the hysteresis loop is open at zero velocity).
    fs, f_hz = 1000.0, 1.0
    r, rd, _ = sine_stroke(0.01, f_hz, fs, 5)
    p = LUGRE.parameters
    pv = forces.lugre_vector(p)
    for command in (0.0, 1.0, 3.02, 4.0):
        res = stroke_response(MRLuGre(3000.0, command, parameter_set=LUGRE), r, rd, fs)
        reversals = np.flatnonzero(np.diff(np.sign(rd)) != 0)
        reversals = reversals[reversals > 3 * fs]
        fc = forces.lugre_coulomb_force(pv, command)
        fst = p["F_SA"] * command + p["F_SB"]
        for k in reversals:
            assert fc < abs(res.force[k]) < fst
            assert np.sign(res.force[k]) == np.sign(rd[k - 5])


def test_force_scale_scales_force_and_keeps_the_hysteresis_shape():
    # Every force coefficient times f: the internal variables are unchanged, the force is f times.
    fs = 2000.0
    r, rd, _ = sine_stroke(0.01, 2.5, fs, 2)
    for full, scaled in [
        (MRBoucWen(4000.0, 1.0, parameter_set=SPENCER), MRBoucWen(4000.0, 1.0, parameter_set=SPENCER, force_scale=0.05)),
        (MRLuGre(3000.0, 2.0, parameter_set=LUGRE), MRLuGre(3000.0, 2.0, parameter_set=LUGRE, force_scale=0.3)),
    ]:
        a = stroke_response(full, r, rd, fs)
        b = stroke_response(scaled, r, rd, fs)
        np.testing.assert_allclose(b.internal, a.internal, rtol=1e-9, atol=1e-15)
        np.testing.assert_allclose(b.force, scaled.force_scale * a.force, rtol=1e-9, atol=1e-9)
