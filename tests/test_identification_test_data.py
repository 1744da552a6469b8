"""Reading damper characterisation tests (identification/test_data.py)."""

from pathlib import Path

import numpy as np
import pytest

from platform_suspension.errors import InputError
from platform_suspension.identification import load_damper_test

SHARED_RECORD = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "sd1000_white_noise_test.csv"


def _write(tmp_path, text, name="test.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def _rows(n=50, fs=1000.0, f=5.0):
    t = np.arange(n) / fs
    x = 0.01 * np.sin(2 * np.pi * f * t)
    v = 0.01 * 2 * np.pi * f * np.cos(2 * np.pi * f * t)
    c = np.where(t > 0.02, 2.0, 0.0)
    force = 1000 * v + 5 * c
    return t, x, v, c, force


@pytest.mark.skipif(not SHARED_RECORD.is_file(), reason=f"shared SD-1000 test record not found at {SHARED_RECORD}")
@pytest.mark.xdist_group("sd1000-record")
def test_reads_the_shared_sd1000_record(shared_sd1000_test):
    test = shared_sd1000_test
    assert test.fs == 3004.8
    assert test.n_samples == 74068
    assert test.duration_s == pytest.approx(24.65, abs=0.01)
    assert test.velocity_source == "file"
    assert test.command_unit == "V"
    assert -2000 < test.force.min() < test.force.max() < 2000
    train = test.segment(0.0, 0.6)
    assert train.n_samples == round(0.6 * test.n_samples)


def test_units_in_suffix_tag_and_comment_are_converted(tmp_path):
    t, x, v, c, force = _rows()
    lines = ["# force_unit = kN", "time [ms], displacement_mm, velocity (cm/s), current [mA], force"]
    lines += [f"{1e3 * a:.6f}, {1e3 * b:.9g}, {1e2 * d:.9g}, {1e3 * e:g}, {f / 1e3:.12g}" for a, b, d, e, f in
              zip(t, x, v, c, force)]
    test = load_damper_test(_write(tmp_path, "\n".join(lines)))
    assert test.fs == 1000.0
    assert np.allclose(test.displacement, x, atol=1e-12)
    assert np.allclose(test.velocity, v, atol=1e-9)
    assert np.allclose(test.force, force, rtol=1e-9)
    assert np.allclose(test.command, c)
    assert test.command_unit == "A"


def test_velocity_is_derived_when_absent(tmp_path):
    t, x, v, c, force = _rows(n=400, fs=2000.0)
    lines = ["t,x,command_V,force_N"] + [f"{a:.7f},{b:.12g},{e:g},{f:.9g}" for a, b, _, e, f in zip(t, x, v, c, force)]
    test = load_damper_test(_write(tmp_path, "\n".join(lines)))
    assert test.velocity_source.startswith("derived")
    # Centred differences: relative error (w / fs)^2 / 6 = 0.00041 at 5 Hz and 2 kHz.
    assert np.max(np.abs(test.velocity - v)) < 1e-3 * np.max(np.abs(v))


@pytest.mark.parametrize("text, match", [
    ("time_s,displacement_m,force_N\n0,0,0\n0.1,0,0\n0.2,0,0\n", "no command column"),
    ("time_s,displacement_m,command_V,force_lb\n0,0,0,0\n", "unknown force unit 'lb' in column 'force_lb'"),
    ("time_s,displacement_m,command_V,temperature\n0,0,0,0\n", "column 'temperature' is not a damper-test column"),
    ("time_s,displacement_m,command_V,force_N\n0,0,0,0\n0.1,0,x,0\n0.2,0,0,0\n",
     "non-numeric value 'x' at line 3, column 'command_V'"),
    ("time_s,displacement_m,command_V,force_N\n0,0,0,0\n0.1,0,,0\n0.2,0,0,0\n", "empty cell at line 3"),
    ("time_s,displacement_m,command_V,force_N\n0,0,0,0\n0.1,0,0\n0.2,0,0,0\n", "line 3 has 3 fields"),
    ("time_s,displacement_m,command_V,force_N\n0,0,0,0\n0.1,0,0,0\n0.1,0,0,0\n0.3,0,0,0\n", "time repeats at line 4"),
    ("time_s,displacement_m,command_V,force_N\n0.0001,0,0,0\n0.0011,0,0,0\n0.0027,0,0,0\n0.0031,0,0,0\n"
     "0.0041,0,0,0\n", "not uniform: the sample at line 4"),
    ("# fs = 20\ntime_s,displacement_m,command_V,force_N\n0,0,0,0\n0.1,0,0,0\n0.2,0,0,0\n", "disagrees"),
    ("# displacement_unit = mm\ntime_s,displacement_m,command_V,force_N\n0,0,0,0\n0.1,0,0,0\n0.2,0,0,0\n",
     "make them agree"),
    ("0,0,0,0\n0.1,0,0,0\n", "no header row"),
    ("", "is empty"),
])
def test_bad_files_give_one_line_errors(tmp_path, text, match):
    with pytest.raises(InputError, match=match) as info:
        load_damper_test(_write(tmp_path, text))
    assert "\n" not in str(info.value)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="not found"):
        load_damper_test(tmp_path / "nope.csv")
