"""The frequency-domain passive unit against closed forms, and the simulation against it."""

import numpy as np
import pytest
from scipy.integrate import quad

from platform_suspension.iso2631 import weighting_response
from platform_suspension.study.spectral import (
    SpectralPassiveMetrics, one_sided_power, passive_unit_response, passive_unit_spectral_metrics)

M, K_SPRING, C = 220.0, 4000.0, 1000.0


def test_one_sided_power_obeys_parseval():
    x = np.random.default_rng(3).normal(size=1001)
    f, p = one_sided_power(x, 100.0)
    assert f.size == p.size == 501
    assert p.sum() == pytest.approx(np.mean(x ** 2), rel=1e-12)
    f, p = one_sided_power(x[:1000], 100.0)
    assert p.sum() == pytest.approx(np.mean(x[:1000] ** 2), rel=1e-12)


def test_white_noise_metrics_match_the_closed_forms():
    # One-sided white PSD G0 on 0..inf: var(r) = G0 m^2 / (4 K c), var(x'') = G0 (K m + c^2) / (4 c m)
    # (integrals of |b0 + b1 s|^2 / |a0 + a1 s + a2 s^2|^2 over the frequency axis; K = 4k).
    g0, df = 0.01, 0.005
    f = np.arange(1, 400_000) * df
    power = np.full(f.size, g0 * df)
    K = 4 * K_SPRING
    # Unweighted: a weighting whose response is 1 (the gain table is passed through `power`).
    t, h = passive_unit_response(f, K_SPRING, C, M)
    var_r = np.sum(np.abs(h) ** 2 * power)
    var_a = np.sum(np.abs(t) ** 2 * power)
    assert var_r == pytest.approx(g0 * M ** 2 / (4 * K * C), rel=2e-3)
    assert var_a == pytest.approx(g0 * (K * M + C ** 2) / (4 * C * M), rel=2e-3)


def test_weighted_metrics_are_the_weighted_spectral_integrals():
    f = np.linspace(1.0, 100.0, 20000)
    power = np.full(f.size, 1e-4) * (f[1] - f[0])
    a, d = passive_unit_spectral_metrics([K_SPRING], [C], M, f, power)
    t, h = passive_unit_response(f, K_SPRING, C, M)
    w = np.abs(weighting_response("Wd", f))
    assert a[0] == pytest.approx(np.sqrt(np.sum((w * np.abs(t)) ** 2 * power)), rel=1e-12)
    assert d[0] == pytest.approx(np.sqrt(np.sum(np.abs(h) ** 2 * power)), rel=1e-12)


def _flat_noise(fs, seconds, f1, f2, g0, seed):
    """Random-phase multisine with one-sided PSD exactly g0 on [f1, f2] (periodic over the record)."""
    n = int(fs * seconds)
    f = np.fft.rfftfreq(n, 1 / fs)
    amp = np.where((f >= f1) & (f <= f2), np.sqrt(2 * g0 * fs / n), 0.0)
    phase = np.random.default_rng(seed).uniform(0, 2 * np.pi, f.size)
    return np.fft.irfft(0.5 * n * amp * np.exp(1j * phase), n)


def test_simulated_passive_unit_matches_the_analytic_spectral_integrals():
    """Time-domain engine vs quadrature of |Wd T|^2 G and |H_r|^2 G over the band (white noise)."""
    from platform_suspension.excitation import from_arrays
    from platform_suspension.simulation import simulate_batch
    from platform_suspension.models import Passive

    fs, seconds, f1, f2, g0 = 400.0, 120.0, 1.5, 60.0, 2e-3
    acc = _flat_noise(fs, seconds, f1, f2, g0, seed=11)
    record = from_arrays(fs, x=acc, name="white noise")
    designs = {"k": np.array([3500.0, 5000.0]), "c": np.array([600.0, 1500.0])}
    m = simulate_batch(Passive(4000.0, 1000.0), designs, M, record.axis("x"), seconds)
    # The periodic steady state of the realised record (discrete spectral lines): the run starts
    # at rest, so only a short transient separates the two.
    lines = SpectralPassiveMetrics(M, record.axis("x").acceleration, fs)(designs)
    a_lines, d_lines = lines["f_acc"], lines["f_disp"]
    np.testing.assert_allclose(m.weighted_rms_acceleration, a_lines, rtol=3e-3)
    np.testing.assert_allclose(m.rms_relative_displacement, d_lines, rtol=3e-3)
    for i in range(2):
        k, c = designs["k"][i], designs["c"][i]

        def acc_density(f):
            t, _ = passive_unit_response(f, k, c, M)
            return g0 * abs(weighting_response("Wd", f) * t) ** 2

        def disp_density(f):
            _, h = passive_unit_response(f, k, c, M)
            return g0 * abs(h) ** 2

        a_exact = np.sqrt(quad(acc_density, f1, f2, limit=400, points=[1.2, 1.5, 2.0])[0])
        d_exact = np.sqrt(quad(disp_density, f1, f2, limit=400, points=[1.2, 1.5, 2.0])[0])
        # Continuous integral vs the record's discrete lines (spacing 1/120 Hz across the resonance).
        assert m.weighted_rms_acceleration[i] == pytest.approx(a_exact, rel=0.02)
        assert m.rms_relative_displacement[i] == pytest.approx(d_exact, rel=0.02)


def test_metrics_function_reads_a_batch_of_designs():
    acc = _flat_noise(400.0, 20.0, 1.0, 30.0, 1e-3, seed=2)
    met = SpectralPassiveMetrics(M, acc, 400.0)
    m = met({"k": np.array([3000.0, 6000.0]), "c": np.array([500.0, 500.0])})
    a, d = m["f_acc"], m["f_disp"]
    assert a.shape == d.shape == (2,)
    assert d[1] < d[0]  # a stiffer spring travels less
    # The same batch as an array (columns k, c), as a Problem hands it over.
    again = met(np.array([[3000.0, 500.0], [6000.0, 500.0]]))
    np.testing.assert_array_equal(again["f_disp"], d)
