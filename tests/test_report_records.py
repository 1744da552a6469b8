"""Pictures of a record: PSD with the weighting, running RMS with MTVV."""

import numpy as np
import pytest

from platform_suspension import excitation
from platform_suspension.iso2631 import evaluate_record
from platform_suspension.report.figures import save_figure
from platform_suspension.report.records import (
    plot_record_psd,
    plot_record_running_rms,
    record_psd,
    record_running_rms,
)

PNG = b"\x89PNG\r\n\x1a\n"


def test_psd_peak_of_default_record_is_the_digging_line():
    rec = excitation.excavator_cabin()
    spectra = record_psd(rec)
    for axis in ("x", "y"):
        s = spectra[axis]
        assert s.weighting == "Wd"
        assert abs(s.peak_hz - 2.418) <= s.resolution_hz, (axis, s.peak_hz)
    assert spectra["z"].weighting == "Wk"
    # Parseval: the PSD integrates to the variance (Welch, Hann, linear detrend per segment).
    x = rec.accelerations["x"]
    assert np.sum(spectra["x"].psd) * spectra["x"].resolution_hz == pytest.approx(np.var(x), rel=0.05)


def test_running_rms_maximum_is_the_evaluation_mtvv(measured_arrays):
    _, acc = measured_arrays(fs=500.0, duration_s=60.0)
    rec = excitation.from_arrays(500.0, **acc)
    curves = record_running_rms(rec, 5.0, 40.0)
    result = evaluate_record(rec, start_s=5.0, duration_s=40.0)
    for axis, c in curves.items():
        assert c.mtvv == pytest.approx(result.axes[axis].mtvv, rel=1e-12)
        assert 5.0 <= c.mtvv_time <= 45.0 and c.time[0] == 5.0


def test_figures_are_written_as_png(tmp_path):
    rec = excitation.excavator_cabin(duration_s=40.0)
    psd = plot_record_psd(rec, 10.0, 20.0)
    rr = plot_record_running_rms(rec, 10.0, 20.0)
    assert "window 10-30 s" in psd.texts[0].get_text() and "window 10-30 s" in rr.texts[0].get_text()
    for fig, name in ((psd, "psd.png"), (rr, "rr.png")):
        path = save_figure(fig, tmp_path / name)
        assert path.read_bytes()[:8] == PNG


def _spectrum_record(fs, duration_s, seed, **lines):
    """x, y, z: white noise of 0.01 m/s^2 plus, per axis, a low-pass part or sines {axis: [(f, amplitude)]}."""
    from scipy.signal import butter, sosfilt

    rng = np.random.default_rng(seed)
    t = np.arange(int(duration_s * fs)) / fs
    out = {}
    for axis in "xyz":
        a = 0.01 * rng.normal(size=t.size)
        for f, amplitude in lines.get(axis, ()):
            if f == "falling":  # a spectrum falling from below the plotted range (second-order low-pass at 0.2 Hz)
                a += amplitude * sosfilt(butter(2, 0.2, fs=fs, output="sos"), rng.normal(size=t.size))
            else:
                a += amplitude * np.sin(2 * np.pi * f * t)
        out[axis] = a
    return excitation.from_arrays(fs, **out)


def test_psd_peak_is_a_local_maximum_inside_the_plotted_range_never_its_edge():
    rec = _spectrum_record(400.0, 120.0, 7, x=[("falling", 50.0)], y=[("falling", 50.0), (7.0, 0.05)])
    spectra = record_psd(rec)
    falling, with_line = spectra["x"], spectra["y"]
    band = (falling.frequency >= 0.3) & (falling.frequency <= 100.0)
    assert np.argmax(falling.psd[band]) == 0  # the largest value of the range is at its lower edge
    assert falling.peak_hz is None and "no peak inside 0.3-100 Hz" in falling.peak().reason
    # The 7 Hz line is far below the spectrum's value at the lower edge, but it is the one real peak.
    assert with_line.psd[band][0] > 100 * with_line.psd[np.argmin(abs(with_line.frequency - 7.0))]
    assert abs(with_line.peak_hz - 7.0) <= with_line.resolution_hz
    assert spectra["z"].peak_hz is None  # white noise: no peak


def test_psd_peak_ignores_a_larger_line_above_the_plotted_range():
    rec = _spectrum_record(1000.0, 60.0, 8, x=[(250.0, 3.0), (4.0, 0.3)], y=[(250.0, 3.0)])
    spectra = record_psd(rec)
    x = spectra["x"]
    assert x.frequency[np.argmax(x.psd)] == pytest.approx(250.0, abs=x.resolution_hz)
    assert abs(x.peak_hz - 4.0) <= x.resolution_hz
    assert spectra["y"].peak_hz is None
    fig = plot_record_psd(rec)
    marked = [line.get_xdata()[0] for line in fig.axes[0].lines if line.get_linestyle() == "--"]
    assert marked == [pytest.approx(x.peak_hz)]
    assert fig.axes[0].get_xlim()[0] <= marked[0] <= fig.axes[0].get_xlim()[1]
    texts = " ".join(t.get_text() for ax in fig.axes for t in ax.texts)
    assert "peak 4.00 Hz" in texts and "no peak inside 0.3-100 Hz" in texts


def test_a_long_trace_is_drawn_by_its_envelope():
    """Every span's minimum and maximum are kept, in time order, so the drawn line covers the same
    extremes; a short trace is drawn as it is."""
    from platform_suspension.report.figures import envelope

    rng = np.random.default_rng(3)
    y = rng.standard_t(3, size=64_801)
    t = np.arange(y.size) / 400.0
    te, ye = envelope(t, y, bins=2000)
    assert te.size == 4000 and np.all(np.diff(te) >= 0)
    assert set(ye) <= set(y) and ye.min() == y.min() and ye.max() == y.max()
    # Each span of 33 samples keeps its own extremes (the one at 1963 is the last, partial one).
    width = -(-y.size // 2000)
    for i in (0, 977, 1963):
        span = y[i * width:(i + 1) * width]
        assert sorted(ye[2 * i:2 * i + 2]) == [span.min(), span.max()]
    short = y[:8000]
    assert np.array_equal(envelope(t[:8000], short, bins=2000)[1], short)
