"""A damper test's force predicted over a window, and its clipped spans (identification/prediction.py,
identification/saturation.py)."""

from pathlib import Path

import numpy as np
import pytest

from platform_suspension.errors import InputError
from platform_suspension.identification import (
    DamperTest,
    flat_runs_at_extremes,
    predict_test_force,
    saturated_spans,
)
from platform_suspension.models import load_parameter_set
from platform_suspension.simulation.stroke import damper_force_response

SHARED_RECORD = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "sd1000_white_noise_test.csv"
SET = "spencer_1997_sd1000"


def sine_test(frequency=1.0, fs=1000.0, duration=6.0, amplitude=0.005, command=1.0, noise=0.01, seed=1):
    """A clean sinusoidal stroke test: the set's own force plus a little noise."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(duration * fs) + 1) / fs
    w = 2 * np.pi * frequency
    x, v = amplitude * np.sin(w * t), amplitude * w * np.cos(w * t)
    c = np.full(t.size, command)
    f = damper_force_response(SET, x, v, c, fs).force
    f = f + noise * np.std(f) * rng.standard_normal(t.size)
    return DamperTest("sine", fs, t, x, v, c, f, "V", "file", {})


def clipped_test(clip_from_s=4.2):
    """A random-stroke test whose force is held flat above its range, and its displacement at its
    maximum, from `clip_from_s` to the end (a load cell amplifier that saturated and stayed)."""
    from test_identification_fit import synthetic_test

    test, _ = synthetic_test(duration=5.0, fs=1000.0)
    i0 = int(round(clip_from_s * test.fs))
    force, x = test.force.copy(), test.displacement.copy()
    force[i0:] = 1.2 * force.max()
    x[i0:] = x.max()
    clipped = DamperTest("clipped", test.fs, test.time, x, test.velocity, test.command, force, "V", "file", {})
    return clipped, i0


@pytest.fixture(autouse=True)
def _tests_on_path(monkeypatch):
    monkeypatch.syspath_prepend(str(Path(__file__).parent))


def test_a_flat_run_at_the_maximum_is_found_with_its_samples():
    fs = 100.0
    x = np.sin(2 * np.pi * 1.0 * np.arange(400) / fs)
    x[150:230] = 1.5  # 80 samples held above every other value
    runs = flat_runs_at_extremes(x, fs)
    assert runs == [(150, 230, "maximum", 1.5)]


@pytest.mark.parametrize("frequency", [0.3, 1.0, 5.0])
def test_a_clean_sinusoidal_test_has_no_saturation(frequency):
    test = sine_test(frequency=frequency, duration=max(6.0, 3.0 / frequency))
    assert saturated_spans(test) == ()
    pred = predict_test_force(load_parameter_set(SET), test)
    assert pred.spans == () and pred.error_unsaturated is None


@pytest.mark.skipif(not SHARED_RECORD.is_file(), reason=f"shared SD-1000 test record not found at {SHARED_RECORD}")
@pytest.mark.xdist_group("sd1000-record")
def test_the_shared_white_noise_test_is_not_clipped(shared_sd1000_test):
    # Its force peaks at 1863 N and -1910 N, each reached once: no flat run at an extreme.
    test = shared_sd1000_test
    assert saturated_spans(test) == ()


def test_a_clipped_tail_is_named_and_excluded_from_the_errors():
    test, i0 = clipped_test()
    spans = saturated_spans(test)
    assert {s.channel for s in spans} == {"force", "displacement"}
    for s in spans:
        assert (s.start, s.stop, s.side) == (i0, test.n_samples, "maximum")
        assert s.start_s == pytest.approx(4.2) and s.end_s == pytest.approx(5.0)
    pred = predict_test_force(load_parameter_set(SET), test)
    # Independently: the set's force over the whole record, the errors on samples before i0.
    full = damper_force_response(SET, test.displacement, test.velocity, test.command, test.fs).force
    err_all = np.sqrt(np.mean((full - test.force) ** 2)) / np.std(test.force)
    err_kept = np.sqrt(np.mean((full[:i0] - test.force[:i0]) ** 2)) / np.std(test.force[:i0])
    assert pred.error.normalised_rms_error == pytest.approx(err_all, rel=1e-9)
    assert pred.error_unsaturated.normalised_rms_error == pytest.approx(err_kept, rel=1e-9)
    assert pred.error_unsaturated.samples == i0
    assert pred.error_unsaturated.normalised_rms_error < 0.5 * pred.error.normalised_rms_error


def test_a_window_holds_its_samples_and_continues_the_record():
    from test_identification_fit import synthetic_test

    test, _ = synthetic_test(duration=3.0, fs=1000.0)
    pred = predict_test_force(load_parameter_set(SET), test, start_s=1.0, duration_s=1.5)
    assert (pred.start, pred.stop) == (1000, 2500)
    assert pred.window.n_samples == 1500 and np.array_equal(pred.window.time, test.time[1000:2500])
    full = damper_force_response(SET, test.displacement, test.velocity, test.command, test.fs).force
    np.testing.assert_allclose(pred.force, full[1000:2500], rtol=1e-12, atol=1e-9)
    measured = test.force[1000:2500]
    expected = np.sqrt(np.mean((full[1000:2500] - measured) ** 2)) / np.std(measured)
    assert pred.error.normalised_rms_error == pytest.approx(expected, rel=1e-9)
    assert pred.error.samples == 1500 and pred.error.duration_s == pytest.approx(1.5)


def test_a_window_only_reports_the_spans_inside_it():
    test, i0 = clipped_test(clip_from_s=4.2)
    before = predict_test_force(load_parameter_set(SET), test, start_s=0.5, duration_s=3.0)
    assert before.spans == () and before.error_unsaturated is None
    across = predict_test_force(load_parameter_set(SET), test, start_s=4.0)
    assert {(s.start, s.stop) for s in across.spans} == {(i0, test.n_samples)}
    assert across.error_unsaturated.samples == i0 - 4000


def test_a_window_outside_the_record_is_an_input_error():
    test = sine_test(duration=2.0)
    with pytest.raises(InputError):
        predict_test_force(load_parameter_set(SET), test, start_s=5.0)
