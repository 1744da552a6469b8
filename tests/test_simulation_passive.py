"""Linear passive unit under sinusoidal base motion against its analytic transmissibility."""

import numpy as np
import pytest

from platform_suspension.excitation import AxisMotion
from platform_suspension.simulation import simulate
from platform_suspension.models import Passive

FS = 400.0
MASS = 220.0
DESIGN = Passive(4119.7, 1108.8)  # the study's passive optimum in x (f_n = 1.38 Hz)


def sinusoid(f_hz, amplitude, duration_s):
    """Exact base motion u = U sin(w t) with its derivatives (no integration pipeline)."""
    t = np.arange(int(round(duration_s * FS))) / FS
    w = 2 * np.pi * f_hz
    u = amplitude * np.sin(w * t)
    v = amplitude * w * np.cos(w * t)
    a = -amplitude * w * w * np.sin(w * t)
    return AxisMotion("x", FS, a, v, u, a, 0.0)


def phasor(t, signal, f_hz):
    """Least-squares complex amplitude Z of signal ~ Im(Z exp(i w t)) (= |Z| sin(w t + arg Z))."""
    w = 2 * np.pi * f_hz
    basis = np.column_stack([np.sin(w * t), np.cos(w * t)])
    (s, c), *_ = np.linalg.lstsq(basis, signal, rcond=None)
    return complex(s, c)


def analytic(f_hz, suspension, mass):
    """Complex relative-displacement and absolute-acceleration amplitudes per unit base amplitude.

    m x'' + c (x' - u') + 4k (x - u) = 0, u = exp(i w t):
    X/U = (4k + i w c) / (4k - m w^2 + i w c), R = X - U, A = -w^2 X.
    """
    w = 2 * np.pi * f_hz
    K = 4 * suspension.k
    c = suspension.c
    T = (K + 1j * w * c) / (K - mass * w * w + 1j * w * c)
    return T - 1.0, -w * w * T


@pytest.mark.parametrize("f_hz", [0.5, 1.0, 1.38, 2.0, 3.5, 7.0, 12.0, 20.0])
def test_steady_state_matches_transmissibility(f_hz):
    amplitude = 0.01 / max(1.0, f_hz) ** 2  # keep accelerations of the order of 1 m/s^2
    # Transients decay at zeta w_n = c / (2 m) = 2.5 1/s: after 12 s they are below 1e-13.
    result = simulate(DESIGN, MASS, sinusoid(f_hz, amplitude, 16.0))
    keep = result.time >= 12.0
    t = result.time[keep]
    r_sim = phasor(t, result.relative_displacement[keep], f_hz) / amplitude
    a_sim = phasor(t, result.acceleration[keep], f_hz) / amplitude
    r_exact, a_exact = analytic(f_hz, DESIGN, MASS)
    # The scheme drives the unit by the base acceleration, linear between samples (first-order
    # hold): its component at f is the sampled sinusoid's times sinc^2(f T), no phase shift (its
    # images near fs -+ f barely move the platform). The reported acceleration is the mean over
    # the sample interval centred on each sample: a further factor sin(w T/2) / (w T/2).
    half = np.pi * f_hz / FS
    hold = (np.sin(half) / half) ** 2
    r_exact = r_exact * hold
    a_exact = a_exact * hold * np.sin(half) / half
    # Amplitude and phase to 1e-4 (the requirement is 0.5 %).
    assert abs(r_sim / r_exact - 1) < 1e-4
    assert abs(a_sim / a_exact - 1) < 1e-4
    assert abs(np.angle(r_sim / r_exact)) < 1e-4
    assert abs(np.angle(a_sim / a_exact)) < 1e-4


def test_resonance_and_isolation_regions():
    # Physical sanity around the analytic curve: amplification at f_n, isolation well above.
    f_n = DESIGN.natural_frequency(MASS)
    assert f_n == pytest.approx(1.377, abs=1e-3)
    low = simulate(DESIGN, MASS, sinusoid(f_n, 0.005, 16.0))
    high = simulate(DESIGN, MASS, sinusoid(8.0, 0.005, 16.0))
    keep = low.time >= 12.0
    gain_low = abs(phasor(low.time[keep], low.displacement[keep], f_n)) / 0.005
    gain_high = abs(phasor(high.time[keep], high.displacement[keep], 8.0)) / 0.005
    assert gain_low > 1.5
    assert gain_high < 0.5


def test_starts_at_rest_relative_to_the_base():
    result = simulate(DESIGN, MASS, sinusoid(2.0, 0.01, 1.0))
    assert result.relative_displacement[0] == 0.0
    assert result.relative_velocity[0] == 0.0
    assert result.static_offset == 0.0
    assert result.time[1] - result.time[0] == pytest.approx(1 / FS)
    np.testing.assert_array_equal(result.command, 0.0)
