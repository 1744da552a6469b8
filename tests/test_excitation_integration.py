"""Integration of acceleration to velocity and displacement, 0-1 Hz removed (SPEC 4).

Truth: signals whose integrals are known in closed form (multi-sines), the documented
high-pass response, and the record's own consistency (numerical quadrature of the returned
acceleration gives the returned velocity).
"""

import numpy as np
import pytest
from scipy.integrate import cumulative_simpson

from platform_suspension.errors import InputError
from platform_suspension.excitation import from_arrays, integrate_acceleration
from platform_suspension.excitation.integration import highpass_response


def _multisine(fs, n, seed, f_lo=1.5, f_hi=20.0, k=8):
    """Acceleration of a non-periodic multi-sine and its exact velocity and displacement."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / fs
    freqs = np.geomspace(f_lo, f_hi, k) * (1 + 0.01 * rng.standard_normal(k))
    freqs[0], freqs[-1] = f_lo, f_hi
    amps = rng.uniform(0.5, 1.5, k)
    phases = rng.uniform(0, 2 * np.pi, k)
    arg = 2 * np.pi * freqs[:, None] * t + phases[:, None]
    w = 2 * np.pi * freqs[:, None]
    acc = np.sum(amps[:, None] * np.sin(arg), axis=0)
    vel = np.sum(-amps[:, None] / w * np.cos(arg), axis=0)
    disp = np.sum(-amps[:, None] / w**2 * np.sin(arg), axis=0)
    return t, acc, vel, disp


def _rel_rms(estimate, truth):
    return np.sqrt(np.mean((estimate - truth) ** 2)) / np.sqrt(np.mean(truth**2))


@pytest.mark.parametrize("fs, duration, extra", [
    (100.0, 20.0, 0), (100.0, 60.0, 1),
    (400.0, 20.0, 1), (400.0, 162.0, 0),
    (1000.0, 20.0, 0), (1000.0, 30.0, 1),
    (256.0, 15.0, 1),
])
def test_multisine_integrals_recovered_whole_record_and_interior(fs, duration, extra):
    n = int(duration * fs) + extra  # odd and even lengths
    t, acc, vel, disp = _multisine(fs, n, seed=int(fs + duration))
    # An offset and a linear drift of the sensor must not leak into the displacement.
    measured = acc + 0.3 - 0.02 * t
    a, v, d = integrate_acceleration(measured, fs)
    assert a.shape == v.shape == d.shape == (n,)
    interior = slice(int(4 * fs), n - int(4 * fs))
    assert _rel_rms(d, disp) < 1e-2
    assert _rel_rms(v, vel) < 1e-2
    assert _rel_rms(a, acc) < 1e-2
    assert _rel_rms(d[interior], disp[interior]) < 1e-3
    assert _rel_rms(v[interior], vel[interior]) < 1e-3


def test_no_drift_from_offset_and_linear_trend():
    fs = 400.0
    t = np.arange(int(60 * fs)) / fs
    a, v, d = integrate_acceleration(0.5 + 0.02 * t, fs)
    # Integrated naively this would be 0.25 t^2 + ...: 900 m after 60 s.
    assert np.max(np.abs(d)) < 1e-12
    assert np.max(np.abs(v)) < 1e-12
    assert np.max(np.abs(a)) < 1e-12


@pytest.mark.parametrize("f_low", [0.2, 0.5, 0.9, 1.0])
def test_content_at_and_below_cutoff_is_removed(f_low):
    fs = 400.0
    t = np.arange(int(40 * fs)) / fs
    acc = np.sin(2 * np.pi * f_low * t + 0.3)
    a, v, d = integrate_acceleration(acc, fs)
    undamped_disp = 1.0 / (2 * np.pi * f_low) ** 2
    assert np.max(np.abs(a)) < 3e-3
    assert np.max(np.abs(d)) < 3e-3 * undamped_disp


def test_transition_follows_the_raised_cosine_response():
    # H(1.125 Hz) = sin^2(pi/4) = 0.5 and H(1.0625 Hz) = sin^2(pi/8): a sine at each frequency
    # comes out scaled by that gain (away from the edges), its phase unchanged (zero phase).
    fs = 200.0
    t = np.arange(int(120 * fs)) / fs
    inner = slice(int(20 * fs), -int(20 * fs))
    for f, gain in ((1.125, 0.5), (1.0625, np.sin(np.pi / 8) ** 2), (1.25, 1.0), (3.0, 1.0)):
        acc = np.cos(2 * np.pi * f * t)
        a, _, d = integrate_acceleration(acc, fs)
        np.testing.assert_allclose(a[inner], gain * acc[inner], atol=2e-3)
        np.testing.assert_allclose(d[inner], -gain * acc[inner] / (2 * np.pi * f) ** 2,
                                   atol=2e-3 / (2 * np.pi * f) ** 2)
    np.testing.assert_allclose(highpass_response([0.0, 0.5, 1.0, 1.125, 1.25, 10.0]),
                               [0, 0, 0, 0.5, 1, 1], atol=1e-15)


def test_returned_triple_is_mutually_consistent():
    # Broadband random content below 20 Hz (well resolved at 1000 samples/s): Simpson's rule
    # applied to the returned acceleration gives the returned velocity, and to the velocity
    # the displacement, to the quadrature's own error (about 3e-5 and 1.4e-4 of the peak).
    fs = 1000.0
    n = int(30 * fs) + 1
    rng = np.random.default_rng(7)
    spectrum = np.fft.rfft(rng.standard_normal(n))
    f = np.fft.rfftfreq(n, 1 / fs)
    spectrum[f > 20] = 0
    acc = np.fft.irfft(spectrum, n) + 0.1 * np.arange(n) / fs
    a, v, d = integrate_acceleration(acc, fs)
    v_quad = v[0] + cumulative_simpson(a, dx=1 / fs, initial=0)
    d_quad = d[0] + cumulative_simpson(v, dx=1 / fs, initial=0)
    assert np.max(np.abs(v_quad - v)) < 5e-4 * np.max(np.abs(v))
    assert np.max(np.abs(d_quad - d)) < 5e-4 * np.max(np.abs(d))


def test_cut_record_matches_the_longer_record_away_from_its_edges():
    # Random broadband content plus a digging-like line: the continuation beyond a cut is
    # unknowable, but the cut's edges must not wrap around or drift into the interior.
    fs = 400.0
    n_long = int(120 * fs)
    rng = np.random.default_rng(11)
    spectrum = np.fft.rfft(rng.standard_normal(n_long))
    f = np.fft.rfftfreq(n_long, 1 / fs)
    spectrum[(f < 0.3) | (f > 40)] = 0
    t = np.arange(n_long) / fs
    acc = 0.3 * np.fft.irfft(spectrum, n_long) / np.std(np.fft.irfft(spectrum, n_long))
    acc += 0.5 * np.sin(2 * np.pi * 2.418 * t)
    _, _, d_long = integrate_acceleration(acc, fs)
    i0, n = int(30 * fs), int(40 * fs)
    _, _, d_cut = integrate_acceleration(acc[i0:i0 + n], fs)
    truth = d_long[i0:i0 + n]
    inner = slice(int(6 * fs), n - int(6 * fs))
    assert _rel_rms(d_cut[inner], truth[inner]) < 3e-3
    assert _rel_rms(d_cut, truth) < 0.1


def test_deterministic_and_independent_of_caller_array():
    fs = 400.0
    _, acc, _, _ = _multisine(fs, 8001, seed=3)
    keep = acc.copy()
    first = integrate_acceleration(acc, fs)
    second = integrate_acceleration(acc, fs)
    for x, y in zip(first, second):
        assert np.array_equal(x, y)
    assert np.array_equal(acc, keep)
    assert first.displacement is first[2]


def test_record_axis_holds_band_limited_and_raw_acceleration():
    fs = 400.0
    t, acc, vel, disp = _multisine(fs, int(30 * fs), seed=5)
    raw = acc + 0.2 + np.sin(2 * np.pi * 0.3 * t)
    record = from_arrays(fs, x=raw)
    motion = record.axis("x")
    assert np.array_equal(motion.raw_acceleration, raw)
    inner = slice(int(4 * fs), -int(4 * fs))
    assert _rel_rms(motion.acceleration[inner], acc[inner]) < 1e-3
    assert _rel_rms(motion.displacement[inner], disp[inner]) < 1e-3
    assert motion.highpass_hz == 1.0
    assert record.axis("x") is motion  # cached


@pytest.mark.parametrize("args, match", [
    ((np.array([1.0, np.nan, 2.0]), 100.0), "sample 1"),
    ((np.ones((3, 2)), 100.0), "one-dimensional"),
    ((np.ones(1), 100.0), "fewer than 2"),
    ((np.ones(10), 0.0), "sampling rate"),
    ((np.ones(10), 2.0), "Nyquist"),
])
def test_bad_input_is_a_one_line_input_error(args, match):
    with pytest.raises(InputError, match=match) as info:
        integrate_acceleration(*args)
    assert "\n" not in str(info.value) and ";" in str(info.value)


def test_short_records_are_handled():
    # Too short for a forecast model: the extension falls back to zeros, still finite.
    for n in (2, 3, 10, 50):
        a, v, d = integrate_acceleration(np.arange(n, dtype=float) ** 2, 100.0)
        assert np.all(np.isfinite(d)) and d.size == n


_MOTION_DIGEST = """
import hashlib
import numpy  # before the package, as a user's script would
from platform_suspension.excitation import excavator_cabin, from_arrays
cabin = excavator_cabin()
# Its first 30 s: on a multi-threaded BLAS their motion already differs in the last bits.
n = int(30 * cabin.fs)
record = from_arrays(cabin.fs, **{axis: cabin.accelerations[axis][:n] for axis in cabin.axes})
h = hashlib.sha256()
for name in record.axes:
    motion = record.axis(name)
    for values in (motion.acceleration, motion.velocity, motion.displacement):
        h.update(values.tobytes())
print(h.hexdigest())
"""


def test_the_integrated_record_does_not_depend_on_the_blas_threads_the_environment_asks_for():
    """The integration's dot products sum in another order on a multi-threaded BLAS; the package
    runs BLAS on one thread, so a record's motion (the embedded record's first 30 s) is the same
    bit for bit on any machine, whatever OPENBLAS_NUM_THREADS says and whether numpy was
    imported first."""
    import contextlib
    import io
    import os
    import subprocess
    import sys

    # Here (numpy was imported first, with whatever the environment says), then with 1 and 4 threads asked for.
    here = io.StringIO()
    with contextlib.redirect_stdout(here):
        exec(_MOTION_DIGEST, {})
    digests = {here.getvalue().strip()}
    for threads in ("1", "4"):
        env = {**os.environ, "OPENBLAS_NUM_THREADS": threads}
        out = subprocess.run([sys.executable, "-c", _MOTION_DIGEST], env=env, capture_output=True, text=True,
                             check=True)
        digests.add(out.stdout.strip())
    assert len(digests) == 1
