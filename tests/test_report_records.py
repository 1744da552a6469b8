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
