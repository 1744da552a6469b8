"""ISO 10326-1 seat test quantities against a base-excited one-degree-of-freedom oscillator."""

import math

import numpy as np
import pytest
from scipy import signal as ss

from platform_suspension.errors import InputError
from platform_suspension.iso2631 import resonance, seat_value, transmissibility

FS = 400.0  # the response holds the input linear between samples: a fine step keeps that exact to 20 Hz
FN, ZETA = 2.0, 0.2  # a suspension seat's natural frequency [Hz] and damping ratio


def _oscillator(fn=FN, zeta=ZETA):
    """Floor acceleration -> mass acceleration of m x'' + c (x' - u') + k (x - u) = 0 (per unit mass)."""
    wn = 2 * math.pi * fn
    return ss.TransferFunction([2 * zeta * wn, wn ** 2], [1.0, 2 * zeta * wn, wn ** 2])


def _respond(u, fn=FN, zeta=ZETA):
    """The oscillator's response to the samples `u`, the input linear between them (its exact
    first-order-hold discretisation, as ``scipy.signal.lsim`` integrates it), from rest."""
    tf = _oscillator(fn, zeta)
    A, B, C, D = ss.tf2ss(tf.num, tf.den)
    Ad, Bd, Cd, Dd, _ = ss.cont2discrete((A, B, C, D), 1.0 / FS, method="foh")
    num, den = ss.ss2tf(Ad, Bd, Cd, Dd)
    return ss.lfilter(np.ravel(num), den, u)


def _analytic(f, fn=FN, zeta=ZETA):
    r = np.asarray(f) / fn
    return np.sqrt((1 + (2 * zeta * r) ** 2) / ((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2))


@pytest.fixture(scope="module")
def seat_run():
    rng = np.random.default_rng(5)
    floor = rng.standard_normal(int(600 * FS))
    seat = _respond(floor)
    return seat, floor


def test_h1_transmissibility_matches_the_oscillator(seat_run):
    seat, floor = seat_run
    result = transmissibility(seat, floor, FS, resolution_hz=0.1)
    band = (result.frequency_hz >= 0.5) & (result.frequency_hz <= 20.0)
    f = result.frequency_hz[band]
    np.testing.assert_allclose(result.magnitude[band], _analytic(f), rtol=0.03)
    assert np.all(result.coherence[band] > 0.97)
    # The phase lags as the oscillator's: -atan2 of the analytic response, near -90 deg above resonance.
    expected = _oscillator().freqresp(2 * np.pi * f)[1]
    np.testing.assert_allclose(np.angle(result.response[band] / expected), 0.0, atol=0.05)


def test_resonance_is_the_peak_of_the_analytic_transmissibility(seat_run):
    seat, floor = seat_run
    found = resonance(transmissibility(seat, floor, FS, resolution_hz=0.05))
    # Peak of sqrt((1 + (2 z r)^2) / ((1 - r^2)^2 + (2 z r)^2)): r^2 = (sqrt(1 + 8 z^2) - 1) / (4 z^2).
    r_peak = math.sqrt((math.sqrt(1 + 8 * ZETA ** 2) - 1) / (4 * ZETA ** 2))
    assert found.frequency_hz == pytest.approx(FN * r_peak, rel=0.01)
    assert found.transmissibility == pytest.approx(float(_analytic(FN * r_peak)), rel=0.02)


def test_seat_value_of_a_unity_system_is_one_and_of_a_sine_its_gain():
    rng = np.random.default_rng(1)
    floor = rng.standard_normal(int(60 * FS))
    assert seat_value(floor, floor, FS) == 1.0
    assert seat_value(0.5 * floor, floor, FS) == pytest.approx(0.5, rel=1e-12)
    # A steady sine at 4 Hz through the oscillator: SEAT = |T(4 Hz)| (both weighted alike).
    t = np.arange(int(120 * FS)) / FS
    u = np.sin(2 * np.pi * 4.0 * t)
    x = _respond(u)
    steady = slice(int(20 * FS), None)  # after the start-up transient
    assert seat_value(x[steady], u[steady], FS) == pytest.approx(float(_analytic(4.0)), rel=0.01)
    # Wd weights a horizontal seat test the same way: the ratio of a sine does not depend on it.
    assert seat_value(x[steady], u[steady], FS, "Wd") == pytest.approx(float(_analytic(4.0)), rel=0.01)


@pytest.mark.parametrize("call, text", [
    (lambda: seat_value(np.ones(10), np.ones(11), FS), "sampled together"),
    (lambda: seat_value(np.ones(400), np.zeros(400), FS), "SEAT value is undefined"),
    (lambda: transmissibility(np.ones(100), np.ones(100), FS, resolution_hz=0.1), "at least 10 s"),
    (lambda: transmissibility(np.ones(100), np.ones(100), FS, resolution_hz=0.0), "positive number of Hz"),
])
def test_bad_inputs_are_one_line_errors(call, text):
    with pytest.raises(InputError, match=text) as info:
        call()
    assert "\n" not in str(info.value)


def test_a_resonance_below_a_high_pass_edge_is_not_read_from_the_neighbouring_bins():
    """A 1.3 Hz oscillator on a floor high-passed at 1 Hz, 20 s at 0.4 Hz resolution: the H1 bins
    on the filter's edge read the response of the bins above, so their peak says 0.8 Hz, in the
    band the floor does not excite; over the bins the floor resolves the peak is at or above the
    edge and flagged as the lower edge (the resonance lies there or below)."""
    t = np.arange(int(40 * FS)) / FS
    sos = ss.butter(8, 1.0, "highpass", fs=FS, output="sos")
    f = np.linspace(0.5, 20.0, 20000)
    true_peak = f[np.argmax(_analytic(f, 1.3, 0.3))]
    for seed in range(4):
        floor = ss.sosfiltfilt(sos, np.random.default_rng(seed).standard_normal(t.size))
        seat = _respond(floor, 1.3, 0.3)
        h = transmissibility(seat[4000:12000], floor[4000:12000], FS, resolution_hz=0.4)
        assert resonance(h).frequency_hz < 1.0
        r = resonance(h, resolved_only=True)
        assert r.frequency_hz >= 1.0 and r.edge == "lower"
        assert true_peak <= r.frequency_hz + 0.4
