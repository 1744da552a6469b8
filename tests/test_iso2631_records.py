"""Evaluation of measured records: offsets and gravity removed, window, against an independent
ISO 8041-1 filter; the iso2631 package layout."""

import ast
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.signal import bilinear_zpk, resample_poly, sosfilt, zpk2sos

import platform_suspension.iso2631 as iso
from platform_suspension.errors import InputError
from platform_suspension.excitation import from_arrays
from platform_suspension.iso2631 import evaluate_axis, evaluate_record, weight, weighted_rms
from platform_suspension.iso2631.evaluation import detrend, window_indices

FS = 500.0

# ISO 8041-1 Table 3 / ISO 2631-1 Annex A, typed in again here (not taken from the package).
_PARAMS = {
    "Wd": dict(f1=0.4, f2=100.0, f3=2.0, f4=2.0, q4=0.63, f5=None, q5=None, f6=None, q6=None),
    "Wk": dict(f1=0.4, f2=100.0, f3=12.5, f4=12.5, q4=0.63, f5=2.37, q5=0.91, f6=3.35, q6=0.91),
}


def _analog_zpk(name):
    """Zeros, poles and gain of the analog weighting H(s), stage by stage."""
    p = _PARAMS[name]
    q = 1 / math.sqrt(2)
    w1, w2, w3, w4 = (2 * math.pi * p[k] for k in ("f1", "f2", "f3", "f4"))
    zeros = [0.0, 0.0, -w3]
    poles = list(np.roots([1, w1 / q, w1**2])) + list(np.roots([1, w2 / q, w2**2]))
    poles += list(np.roots([1, w4 / p["q4"], w4**2]))
    gain = w2**2 * w4**2 / w3
    if p["f5"] is not None:
        w5, w6 = 2 * math.pi * p["f5"], 2 * math.pi * p["f6"]
        zeros += list(np.roots([1, w5 / p["q5"], w5**2]))
        poles += list(np.roots([1, w6 / p["q6"], w6**2]))
    return np.array(zeros, dtype=complex), np.array(poles, dtype=complex), gain


def _independent(signal, fs, name, up=8, prewarp_hz=2.4):
    """a_w, MTVV (linear 1 s) and VDV by a bilinear-transformed IIR filter at up x fs."""
    t = np.arange(signal.size)
    x = signal - np.polyval(np.polyfit(t, signal, 1), t)  # least-squares line removed
    fs_hi = fs * up
    hi = resample_poly(x, up, 1)
    z, p, k = _analog_zpk(name)
    # Prewarp so the digital response equals the analog one exactly at prewarp_hz.
    fs_warp = math.pi * prewarp_hz / math.tan(math.pi * prewarp_hz / fs_hi)
    sos = zpk2sos(*bilinear_zpk(z, p, k, fs_warp))
    a_w = sosfilt(sos, hi)
    n_win = int(round(fs_hi))
    c = np.concatenate([[0.0], np.cumsum(a_w**2)])
    running = np.sqrt(np.maximum(c[n_win:] - c[:-n_win], 0) / n_win)
    return math.sqrt(np.mean(a_w**2)), float(np.max(running)), (np.sum(a_w**4) / fs_hi) ** 0.25


def test_independent_filter_matches_its_own_analog_response():
    # The reference itself: its digital response equals |H| from the formulas within 0.5 %.
    from scipy.signal import sosfreqz

    for name in ("Wd", "Wk"):
        z, p, k = _analog_zpk(name)
        fs_hi = 8 * FS
        fs_warp = math.pi * 2.4 / math.tan(math.pi * 2.4 / fs_hi)
        sos = zpk2sos(*bilinear_zpk(z, p, k, fs_warp))
        f = np.array([0.5, 1.0, 2.4, 6.31, 15.85, 50.0])
        _, h = sosfreqz(sos, worN=f, fs=fs_hi)
        np.testing.assert_allclose(np.abs(h), np.abs(iso.weighting_response(name, f)), rtol=5e-3)


@pytest.mark.parametrize("quiet", [None, (60.0, 75.0)])
def test_record_evaluation_matches_independent_iso8041_filter(measured_arrays, quiet):
    _, acc = measured_arrays(fs=FS, duration_s=120.0, quiet_s=quiet)
    result = evaluate_record(from_arrays(FS, **acc))
    for axis, name in (("x", "Wd"), ("y", "Wd"), ("z", "Wk")):
        a_w, mtvv, vdv = _independent(acc[axis], FS, name)
        r = result.axes[axis]
        assert r.a_w == pytest.approx(a_w, rel=0.01), axis
        assert r.mtvv == pytest.approx(mtvv, rel=0.03), axis
        assert r.vdv == pytest.approx(vdv, rel=0.03), axis


def test_gravity_on_z_changes_nothing(measured_arrays):
    _, acc = measured_arrays(fs=FS, duration_s=60.0, gravity=0.0, quiet_s=None)
    without = evaluate_record(from_arrays(FS, **acc)).axes["z"]
    with_g = evaluate_record(from_arrays(FS, **{**acc, "z": acc["z"] + 9.81})).axes["z"]
    for field in ("a_w", "mtvv", "vdv", "crest_factor", "peak"):
        assert getattr(with_g, field) == pytest.approx(getattr(without, field), rel=1e-9), field
    assert with_g.mean_removed_m_s2 == pytest.approx(without.mean_removed_m_s2 + 9.81, abs=1e-9)
    # Left in, gravity would excite the weighting's edge transient and inflate the values.
    raw = evaluate_axis(acc["z"] + 9.81, FS, "Wk", detrend_method="none")
    assert raw.mtvv > 1.5 * without.mtvv


def test_offset_and_trend_are_removed_and_reported(measured_arrays):
    _, acc = measured_arrays(fs=FS, duration_s=60.0, quiet_s=None)
    result = evaluate_record(from_arrays(FS, **acc))
    data = result.to_dict()
    assert data["axes"]["z"]["mean_removed_m_s2"] == pytest.approx(np.mean(acc["z"]))
    assert data["axes"]["x"]["mean_removed_m_s2"] == pytest.approx(np.mean(acc["x"]))
    t = np.arange(acc["x"].size) / FS
    assert data["axes"]["x"]["trend_removed_m_s3"] == pytest.approx(np.polyfit(t, acc["x"], 1)[0], rel=1e-9)
    assert data["axes"]["x"]["trend_removed_m_s3"] == pytest.approx(0.002, rel=0.2)
    assert "mean and linear trend removed" in data["preprocessing"]
    clean = detrend(acc["x"], FS)
    assert abs(np.mean(clean.signal)) < 1e-12 and clean.mean == pytest.approx(np.mean(acc["x"]))


def test_low_amplitude_record_under_gravity(measured_arrays):
    # 1 mm/s^2 of vibration under 9.81 m/s^2 of gravity: still the vibration's values.
    _, acc = measured_arrays(fs=FS, duration_s=60.0, gravity=0.0, quiet_s=None, level=1e-3)
    small = evaluate_record(from_arrays(FS, **acc)).axes["z"]
    lifted = evaluate_record(from_arrays(FS, **{**acc, "z": acc["z"] + 9.81})).axes["z"]
    assert lifted.a_w == pytest.approx(small.a_w, rel=1e-6)


def test_weighted_rms_unchanged_for_zero_mean_signals(measured_arrays):
    _, acc = measured_arrays(fs=FS, duration_s=30.0, gravity=0.0, quiet_s=None)
    x = acc["x"] - np.mean(acc["x"])
    assert weighted_rms(x, FS, "Wd") == pytest.approx(math.sqrt(np.mean(weight(x, FS, "Wd") ** 2)), rel=1e-12)


def test_weighting_is_linear_filtering_without_wrap_around():
    # Linear filtering of the finite record (zero outside it): padding the record with zeros
    # on either side changes nothing inside it (to the 1e-6 decay of the impulse response that
    # the padding of `weight` is sized for), so nothing wraps around from one end to the other.
    rng = np.random.default_rng(0)
    x = rng.normal(size=int(20 * FS))
    x[-50:] += 30.0  # a shock at the very end, the worst case for wrap-around onto the start
    pad = np.zeros(int(30 * FS))
    for name in ("Wd", "Wk"):
        y = weight(x, FS, name)
        scale = np.max(np.abs(y))
        np.testing.assert_allclose(weight(np.concatenate([x, pad]), FS, name)[: x.size], y, atol=1e-5 * scale)
        np.testing.assert_allclose(weight(np.concatenate([pad, x]), FS, name)[pad.size:], y, atol=1e-5 * scale)
    # Linearity and time invariance away from the ends.
    a, b = np.zeros_like(x), np.zeros_like(x)
    a[1000], b[3000] = 1.0, 1.0
    np.testing.assert_allclose(weight(a + 2 * b, FS, "Wk"), weight(a, FS, "Wk") + 2 * weight(b, FS, "Wk"), atol=1e-12)
    np.testing.assert_allclose(weight(b, FS, "Wk")[3000:5000], weight(a, FS, "Wk")[1000:3000], atol=1e-9)


def test_window(measured_arrays):
    _, acc = measured_arrays(fs=FS, duration_s=60.0, quiet_s=None)
    rec = from_arrays(FS, **acc)
    result = evaluate_record(rec, start_s=10.0, duration_s=20.0)
    assert result.window_start_s == 10.0 and result.window_duration_s == 20.0 and result.duration_s == 60.0
    assert result.axes["x"].duration_s == 20.0
    cut = evaluate_axis(acc["x"][5000:15000], FS, "Wd")
    assert result.axes["x"].a_w == cut.a_w
    assert window_indices(100, 10.0, 2.0, 3.0) == (20, 50)
    with pytest.raises(InputError, match="record is 60 s long"):
        evaluate_record(rec, start_s=50.0, duration_s=20.0)
    with pytest.raises(InputError, match="window start"):
        evaluate_record(rec, start_s=-1.0)


def test_evaluate_record_accepts_any_object_with_fs_and_accelerations(measured_arrays):
    _, acc = measured_arrays(fs=FS, duration_s=20.0, quiet_s=None)

    class Plain:
        fs = FS
        accelerations = acc

    assert evaluate_record(Plain()).a_v == evaluate_record(from_arrays(FS, **acc)).a_v


# ----------------------------------------------------------------------------- package layout

_PACKAGE = Path(iso.__file__).parent


def test_modules_are_small_and_import_no_private_names():
    for path in _PACKAGE.glob("*.py"):
        source = path.read_text(encoding="utf-8")
        assert len(source.splitlines()) < 700, path.name
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.ImportFrom):
                assert "excitation" not in (node.module or ""), f"{path.name} imports excitation"
                if node.level >= 1:
                    private = [a.name for a in node.names if a.name.startswith("_")]
                    assert not private, f"{path.name} imports {private} from {node.module}"
            if isinstance(node, ast.Import):
                assert not any("excitation" in a.name for a in node.names), path.name


def test_equal_samples_are_no_vibration_and_one_different_sample_is():
    flat = np.full(4000, 9.80665)
    r = evaluate_axis(flat, FS, "Wk")
    assert r.constant and r.a_w == 0.0 and r.mtvv == 0.0 and r.vdv == 0.0 and r.crest_factor == 0.0
    assert r.mean_removed_m_s2 == 9.80665 and r.trend_removed_m_s3 == 0.0
    bumped = flat.copy()
    bumped[2000] += 1.0
    r = evaluate_axis(bumped, FS, "Wk")
    assert not r.constant and r.a_w > 0.0 and r.crest_factor > 1.0
