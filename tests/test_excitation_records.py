"""Users' records: header-less files, the fast reader on long files, default window, high-pass."""

import numpy as np
import pytest

from platform_suspension import excitation
from platform_suspension.errors import InputError
from platform_suspension.excitation import (
    EDGE_S,
    STUDY_WINDOW_S,
    default_window,
    from_arrays,
    highpassed_acceleration,
    load,
    parse_columns,
)
from platform_suspension.excitation import text_files


def _one_line(exc_info):
    message = str(exc_info.value)
    assert "\n" not in message and ";" in message, message
    return message


def test_headerless_space_separated_tram_record(measured_arrays, write_headerless):
    # Trams: 500 samples/s, "x y z" separated by spaces, m/s^2, gravity in z, no time column.
    _, acc = measured_arrays(fs=500.0, duration_s=30.0)
    path = write_headerless([acc["x"], acc["y"], acc["z"]])
    rec = load(path, fs=500.0, columns="x,y,z")
    assert rec.fs == 500.0 and rec.axes == ("x", "y", "z") and rec.n_samples == 15000
    np.testing.assert_allclose(rec.accelerations["z"], acc["z"], atol=5e-7)
    assert rec.metadata["fs_from"] == "argument"


def test_headerless_with_time_column_comma_separated_and_in_g(measured_arrays, write_headerless):
    t, acc = measured_arrays(fs=400.0, duration_s=10.0)
    path = write_headerless([t, acc["x"] / 9.80665, acc["z"] / 9.80665], name="r.csv", sep=",", fmt="%.9g")
    rec = load(path, columns=["t", "x", "z"], units="g")
    assert rec.fs == 400.0 and rec.axes == ("x", "z")
    np.testing.assert_allclose(rec.accelerations["x"], acc["x"], rtol=1e-7, atol=1e-8)


def test_headerless_without_columns_says_what_to_pass(write_headerless):
    path = write_headerless([np.zeros(10), np.ones(10), np.ones(10)])
    with pytest.raises(InputError) as info:
        load(path)
    message = _one_line(info)
    assert "no header row" in message and "--columns x,y,z" in message and "--fs" in message


def test_headerless_errors_keep_line_and_column(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text("0.1 0.2 9.8\n0.1 abc 9.8\n0.1 0.2\n", encoding="utf-8")
    with pytest.raises(InputError) as info:
        load(path, fs=100.0, columns="x,y,z")
    message = _one_line(info)
    assert "'abc'" in message and "line 2" in message and "'y'" in message
    path.write_text("0.1 0.2 9.8\n0.1 0.2\n", encoding="utf-8")
    with pytest.raises(InputError, match="line 2 has 2 fields but the columns name 3"):
        load(path, fs=100.0, columns="x,y,z")
    path.write_text("0.1 0.2 9.8\n0.1 nan 9.8\n", encoding="utf-8")
    with pytest.raises(InputError, match="NaN at line 2, column 'y'"):
        load(path, fs=100.0, columns="x,y,z")
    with pytest.raises(InputError, match="neither a time column nor an axis"):
        load(path, fs=100.0, columns="x,q,z")
    path.write_text("0.1 0.2 9.8\n0.1 0.3 9.8\n", encoding="utf-8")
    with pytest.raises(InputError, match="no time column and no sampling rate"):
        load(path, columns="x,y,z")
    (tmp_path / "head.csv").write_text("x,y\n1,2\n3,4\n", encoding="utf-8")
    with pytest.raises(InputError, match="has a header row"):
        load(tmp_path / "head.csv", fs=10.0, columns="x,y")
    np.save(tmp_path / "a.npy", np.zeros((10, 3)))
    with pytest.raises(InputError, match="columns apply to header-less text files"):
        load(tmp_path / "a.npy", fs=10.0, columns="x,y,z")


def test_parse_columns():
    assert parse_columns("t, x ,y,z") == ["t", "x", "y", "z"]
    assert parse_columns("x y z") == ["x", "y", "z"]
    assert parse_columns(("x", "z")) == ["x", "z"]
    with pytest.raises(InputError):
        parse_columns("")


def test_fast_reader_agrees_with_the_row_checker_on_a_long_file(tmp_path, measured_arrays):
    # 150 s at 400 samples/s (60 000 rows) with a time column printed by %.9g.
    t, acc = measured_arrays(fs=400.0, duration_s=150.0)
    rec = from_arrays(400.0, **acc, name="long")
    path = excitation.export_csv(rec, tmp_path / "long.csv")
    fast = text_files.read_csv(path)
    precise = text_files.read_csv_rows(path, text_files.csv_layout(path, None))
    np.testing.assert_array_equal(fast.time, precise.time)
    np.testing.assert_array_equal(fast.time_allowance, precise.time_allowance)
    for axis in "xyz":
        np.testing.assert_array_equal(fast.axes[axis][0], precise.axes[axis][0])
    loaded = load(path)
    assert loaded.fs == 400.0 and loaded.n_samples == 60000
    np.testing.assert_allclose(loaded.accelerations["z"], acc["z"], rtol=1e-8)


def test_printed_resolution_of_mixed_tokens():
    tokens = np.array([b"0", b"-0.00250", b"+12.5e-3", b"100.002500", b"007.10"], dtype="S40")
    # The most decimals is 6 ("100.002500"), the most significant digits 9.
    res = text_files._printed_resolution(tokens, np.array([0.0, -0.0025, 0.0125, 100.0025, 7.1]))
    np.testing.assert_allclose(res, [1e-6, 1e-6, 1e-6, 1e-6, 1e-6])


def test_default_window():
    assert default_window(excitation.excavator_cabin()) == STUDY_WINDOW_S == (10.0, 20.0)
    rec = from_arrays(500.0, x=np.zeros(500 * 60))
    start, duration = rec.default_window()
    assert start == EDGE_S and duration == 60.0 - 2 * EDGE_S
    short = from_arrays(100.0, x=np.zeros(100 * 10))
    assert default_window(short) == (0.0, 10.0)
    # The edge error really is confined to the first and last EDGE_S seconds: far from the ends
    # a windowed integration and the whole record's agree.
    whole = excitation.excavator_cabin(duration_s=60.0)
    d = whole.axis("x").displacement
    part = whole.window(10.0, 40.0).axis("x").displacement
    inner = slice(int(EDGE_S * 400), int((40 - EDGE_S) * 400))
    err = np.sqrt(np.mean((part[inner] - d[4000:20000][inner]) ** 2)) / np.sqrt(np.mean(d**2))
    assert err < 0.01


def test_axis_highpass_choice_and_highpassed_acceleration(measured_arrays):
    _, acc = measured_arrays(fs=400.0, duration_s=60.0)
    rec = from_arrays(400.0, **acc)
    one, half = rec.axis("x"), rec.axis("x", highpass_hz=0.5)
    assert one.highpass_hz == 1.0 and half.highpass_hz == 0.5
    assert rec.axis("x", highpass_hz=1.0) is one
    assert np.sum(half.acceleration**2) > np.sum(one.acceleration**2)  # less removed
    a = highpassed_acceleration(rec, "x", start_s=10.0, duration_s=20.0)
    np.testing.assert_array_equal(a, one.acceleration[4000:12000])
    # Consistent with the integrated motion: the velocity is its time integral.
    from scipy.integrate import cumulative_trapezoid

    v = one.velocity[0] + cumulative_trapezoid(one.acceleration, dx=1 / 400.0, initial=0.0)
    assert np.sqrt(np.mean((v - one.velocity) ** 2)) < 0.01 * np.std(one.velocity)
    # The share of the floor's weighted vibration the high-pass removed (the caller's sum).
    from platform_suspension.iso2631 import weighted_rms

    raw = rec.accelerations["x"][4000:12000]
    share = 1 - (weighted_rms(a, 400.0, "Wd") / weighted_rms(raw - raw.mean(), 400.0, "Wd")) ** 2
    assert 0.0 <= share < 0.5
    with pytest.raises(InputError, match="high-pass"):
        rec.axis("x", highpass_hz=-1.0)


def _reference_digits(tokens):
    decimals, significant = [], []
    for token in tokens:
        mantissa, _, exponent = token.lower().lstrip("+-").partition("e")
        shift = int(exponent) if exponent else 0
        whole, _, fraction = mantissa.partition(".")
        decimals.append(len(fraction) - shift)
        significant.append(len((whole + fraction).lstrip("0")))
    return max(decimals), max(significant)


@pytest.mark.parametrize("fmt", ["%.6f", "%.9g", "%.3f", "%g", "%.12g", "%d"])
def test_token_digits_match_the_scalar_definition(fmt):
    rng = np.random.default_rng(7)
    values = np.concatenate([rng.uniform(-50, 3600, 500), [0.0, 0.5, -0.0025, 100.0, 1e-5]])
    tokens = [fmt % v for v in values]
    got = text_files._token_digits(np.array([t.encode() for t in tokens], dtype="S40"))
    assert got == _reference_digits(tokens)


def test_record_files_lists_what_the_loader_reads(tmp_path):
    from platform_suspension.excitation import export_csv, from_arrays, load, record_files

    record = from_arrays(100.0, x=np.sin(np.arange(300) / 10.0), name="run")
    export_csv(record, tmp_path / "b.csv")
    (tmp_path / "a.dat").write_text((tmp_path / "b.csv").read_text())
    (tmp_path / "notes.png").write_bytes(b"\x89PNG")
    files = record_files(tmp_path)
    assert [p.name for p in files] == ["a.dat", "b.csv"]
    assert all(load(p).n_samples == 300 for p in files)
    with pytest.raises(InputError, match="no record files match"):
        record_files(tmp_path / "*.mat")
