"""Loading records: CSV, MATLAB .mat, NumPy .npz/.npy; units, time stamps, bad input."""

import numpy as np
import pytest
import scipy.io

from platform_suspension.errors import InputError
from platform_suspension.excitation import STANDARD_GRAVITY, Record, load

FS = 400.0
N = 1200


def _signals(n=N, fs=FS):
    t = np.arange(n) / fs
    return t, {
        "x": 0.5 * np.sin(2 * np.pi * 2.418 * t),
        "y": 0.3 * np.cos(2 * np.pi * 4.0 * t) + 0.01,
        "z": 0.2 * np.sin(2 * np.pi * 7.5 * t + 1.0),
    }


def _write_csv(path, header, columns, comments=(), fmt="%.12g", delimiter=","):
    lines = [f"# {c}" for c in comments] + [delimiter.join(header)]
    for row in np.column_stack(columns):
        lines.append(delimiter.join(fmt % v for v in row))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _assert_record(record, signals, fs=FS, factor=1.0, axes="xyz", rtol=1e-11):
    assert isinstance(record, Record)
    assert record.fs == fs
    assert record.axes == tuple(axes)
    for a in axes:
        np.testing.assert_allclose(record.accelerations[a], signals[a] * factor, rtol=rtol, atol=1e-12)


def _input_error(path, **kwargs):
    with pytest.raises(InputError) as info:
        load(path, **kwargs)
    message = str(info.value)
    assert "\n" not in message and ";" in message, message
    return message


# ----------------------------------------------------------------------------- CSV layouts

@pytest.mark.parametrize("header", [
    ["t", "x", "y", "z"],
    ["time", "ax", "ay", "az"],
    ["time_s", "acc_x", "acc_y", "acc_z"],
    ["Time [s]", "x [m/s^2]", "Y (m/s2)", "accel_z"],
    ["time_ms", "x_acc", "y_acc", "z_acc"],
])
def test_csv_with_time_column_and_axis_name_variants(tmp_path, header):
    t, s = _signals()
    scale = 1e3 if header[0] == "time_ms" else 1.0
    path = _write_csv(tmp_path / "rec.csv", header, [t * scale, s["x"], s["y"], s["z"]])
    record = load(path)
    _assert_record(record, s)
    assert record.metadata["format"] == "csv"
    assert record.metadata["source"] == str(path.resolve())
    assert record.metadata["fs_from"] == "time"


def test_csv_g_tagged_columns_are_converted_with_standard_gravity(tmp_path):
    t, s = _signals()
    path = _write_csv(tmp_path / "g.csv", ["time_s", "x [g]", "y [m/s^2]", "z (g)"],
                      [t, s["x"] / STANDARD_GRAVITY, s["y"], s["z"] / STANDARD_GRAVITY])
    record = load(path)
    _assert_record(record, s)
    assert record.metadata["units_read"] == {"x": "g", "y": "m/s^2", "z": "g"}
    assert STANDARD_GRAVITY == 9.80665


def test_unit_suffixes_in_column_names_are_converted(tmp_path):
    # Loggers often name the unit in the column: ax_m_s2, acc_y_g, z_acc_mm_s2 ("_" for "/").
    t, s = _signals()
    path = _write_csv(tmp_path / "suffix.csv", ["time_s", "ax_m_s2", "acc_y_g", "z_acc_mm_s2"],
                      [t, s["x"], s["y"] / STANDARD_GRAVITY, s["z"] * 1e3])
    record = load(path)
    _assert_record(record, s)
    assert record.metadata["units_read"] == {"x": "m/s^2", "y": "g", "z": "mm/s^2"}
    np.savez(tmp_path / "suffix.npz", time=t, acc_x_g=s["x"] / STANDARD_GRAVITY)
    _assert_record(load(tmp_path / "suffix.npz"), s, axes="x")
    # A suffix that is no acceleration unit names the unit to fix; a suffix and units= disagreeing
    # are refused as for a tag.
    bad = _write_csv(tmp_path / "bad.csv", ["time_s", "ax_furlong"], [t, s["x"]])
    assert "unknown acceleration unit 'furlong'" in _input_error(bad)
    assert "units" in _input_error(path, units="m/s^2")


def test_units_argument_and_comment_apply_to_untagged_columns(tmp_path):
    t, s = _signals()
    cols = [t, s["x"] / STANDARD_GRAVITY, s["y"] / STANDARD_GRAVITY]
    path = _write_csv(tmp_path / "a.csv", ["t", "x", "y"], cols)
    _assert_record(load(path, units="g"), s, axes="xy")
    path2 = _write_csv(tmp_path / "b.csv", ["t", "x", "y"], cols, comments=["units = g"])
    _assert_record(load(path2), s, axes="xy")
    assert "units" in _input_error(path2, units="m/s^2")


def test_csv_without_time_column_takes_fs_from_comment_or_argument(tmp_path):
    _, s = _signals()
    path = _write_csv(tmp_path / "c.csv", ["x", "y", "z"], [s["x"], s["y"], s["z"]], comments=["fs = 400 Hz"])
    record = load(path)
    _assert_record(record, s)
    assert record.metadata["fs_from"] == "file"
    bare = _write_csv(tmp_path / "d.csv", ["x", "y", "z"], [s["x"], s["y"], s["z"]])
    _assert_record(load(bare, fs=FS), s)
    message = _input_error(bare)
    assert "no time column and no sampling rate" in message and "fs" in message


@pytest.mark.parametrize("delimiter", [";", "\t", " "])
def test_csv_other_delimiters(tmp_path, delimiter):
    t, s = _signals()
    path = _write_csv(tmp_path / "e.csv", ["t", "x", "y", "z"], [t, s["x"], s["y"], s["z"]], delimiter=delimiter)
    _assert_record(load(path), s)


def test_csv_with_byte_order_mark_and_blank_lines(tmp_path):
    t, s = _signals(n=10)
    body = "\n".join(f"{float(a)!r},{float(b)!r}" for a, b in zip(t, s["x"]))
    path = tmp_path / "bom.csv"
    path.write_bytes(("\ufefftime,x\n\n" + body + "\n\n").encode("utf-8"))
    _assert_record(load(path), s, axes="x")


def test_time_stamps_printed_with_limited_precision_are_uniform(tmp_path):
    # 300 samples/s printed with 6 decimals: each stamp rounded by up to 5e-7 s (1.5e-4 of a
    # step), far above 1e-6 of a step; the printed resolution is allowed for, and the derived
    # rate is the exact one.
    fs = 300.0
    t, s = _signals(n=3000, fs=fs)
    path = _write_csv(tmp_path / "p.csv", ["t", "x"], [t, s["x"]], fmt="%.6f")
    record = load(path)
    assert record.fs == 300.0
    assert load(path, fs=300.0).fs == 300.0


def test_time_column_not_starting_at_zero(tmp_path):
    t, s = _signals()
    path = _write_csv(tmp_path / "o.csv", ["t", "x"], [t + 12.5, s["x"]])
    record = load(path)
    assert record.fs == FS and record.metadata["start_time_s"] == 12.5


# ------------------------------------------------------------------------ MAT / NPZ / NPY

def test_mat_named_variables_with_time_or_fs(tmp_path):
    t, s = _signals()
    scipy.io.savemat(tmp_path / "a.mat", {"x": s["x"], "y": s["y"], "z": s["z"], "t": t})
    record = load(tmp_path / "a.mat")
    _assert_record(record, s)
    assert record.metadata["format"] == "mat"
    scipy.io.savemat(tmp_path / "b.mat", {"ax": s["x"][:, None], "ay": s["y"], "fs": FS, "units": "g",
                                         "description": "field test"})
    _assert_record(load(tmp_path / "b.mat"), s, axes="xy", factor=STANDARD_GRAVITY)


@pytest.mark.parametrize("orientation", ["rows", "columns"])
def test_mat_single_matrix(tmp_path, orientation):
    t, s = _signals()
    m4 = np.column_stack([t, s["x"], s["y"], s["z"]])
    scipy.io.savemat(tmp_path / "m4.mat", {"data": m4 if orientation == "rows" else m4.T})
    _assert_record(load(tmp_path / "m4.mat"), s)
    scipy.io.savemat(tmp_path / "m3.mat", {"acc": m4[:, 1:], "fs": FS})
    _assert_record(load(tmp_path / "m3.mat"), s)


def test_npz_named_arrays_and_matrix(tmp_path):
    t, s = _signals()
    np.savez(tmp_path / "a.npz", x=s["x"], y=s["y"], z=s["z"], fs=FS)
    record = load(tmp_path / "a.npz")
    _assert_record(record, s)
    assert record.metadata["format"] == "npz"
    np.savez(tmp_path / "b.npz", time=t, acc_x=s["x"])
    _assert_record(load(tmp_path / "b.npz"), s, axes="x")
    np.savez(tmp_path / "c.npz", np.column_stack([t, s["x"], s["y"], s["z"]]))
    _assert_record(load(tmp_path / "c.npz"), s)


def test_npy_matrices(tmp_path):
    t, s = _signals()
    np.save(tmp_path / "a.npy", np.column_stack([t, s["x"], s["y"], s["z"]]))
    _assert_record(load(tmp_path / "a.npy"), s)
    np.save(tmp_path / "b.npy", np.column_stack([s["x"], s["y"], s["z"]]) / STANDARD_GRAVITY)
    record = load(tmp_path / "b.npy", fs=FS, units="g")
    _assert_record(record, s)
    assert record.metadata["fs_from"] == "argument"
    assert "no time column" in _input_error(tmp_path / "b.npy")


# ------------------------------------------------------------------------------ bad input

def test_missing_file_directory_and_unknown_extension(tmp_path):
    assert "does not exist" in _input_error(tmp_path / "nope.csv")
    (tmp_path / "folder.csv").mkdir()
    assert "not a file" in _input_error(tmp_path / "folder.csv")
    (tmp_path / "rec.xlsx").write_bytes(b"PK")
    message = _input_error(tmp_path / "rec.xlsx")
    assert "unknown file type '.xlsx'" in message and ".csv" in message


def test_empty_unreadable_and_headerless_files(tmp_path):
    (tmp_path / "empty.csv").write_text("", encoding="utf-8")
    assert "empty" in _input_error(tmp_path / "empty.csv")
    (tmp_path / "comments.csv").write_text("# fs = 400\n\n", encoding="utf-8")
    assert "empty" in _input_error(tmp_path / "comments.csv")
    (tmp_path / "header.csv").write_text("t,x\n", encoding="utf-8")
    assert "no data rows" in _input_error(tmp_path / "header.csv")
    (tmp_path / "numbers.csv").write_text("0,1\n0.0025,2\n", encoding="utf-8")
    assert "no header row" in _input_error(tmp_path / "numbers.csv")
    (tmp_path / "binary.csv").write_bytes(b"\xff\xfe\x00\x81garbage")
    assert "UTF-8" in _input_error(tmp_path / "binary.csv")
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    assert "cannot read" in _input_error(tmp_path / "bad.npz")
    (tmp_path / "bad.mat").write_bytes(b"not a mat file at all")
    assert "cannot read" in _input_error(tmp_path / "bad.mat")
    (tmp_path / "bad.npy").write_bytes(b"\x93NUMPY garbage")
    assert "cannot read" in _input_error(tmp_path / "bad.npy")


def test_non_numeric_and_empty_cells_name_line_and_column(tmp_path):
    path = tmp_path / "n.csv"
    path.write_text("# comment\nt,x,y\n0,1,2\n0.0025,1.5,abc\n", encoding="utf-8")
    message = _input_error(path)
    assert "'abc'" in message and "line 4" in message and "'y'" in message
    path.write_text("t,x,y\n0,1,2\n0.0025,,2\n", encoding="utf-8")
    message = _input_error(path)
    assert "empty cell" in message and "line 3" in message and "'x'" in message
    path.write_text("t,x,y\n0,1,2\n0.0025,1\n", encoding="utf-8")
    assert "line 3 has 2 fields but the header has 3" in _input_error(path)


@pytest.mark.parametrize("bad, word", [("nan", "NaN"), ("inf", "inf"), ("-Inf", "inf")])
def test_nan_and_inf_are_located(tmp_path, bad, word):
    path = tmp_path / "nan.csv"
    path.write_text(f"t,x,z\n0,1,2\n0.0025,1,2\n0.005,1,{bad}\n", encoding="utf-8")
    message = _input_error(path)
    assert word in message and "line 4" in message and "'z'" in message
    np.savez(tmp_path / "nan.npz", x=np.array([0.0, 1.0, np.nan, 2.0]), fs=100.0)
    message = _input_error(tmp_path / "nan.npz")
    assert "NaN" in message and "sample 2" in message


def test_non_uniform_decreasing_and_repeated_time_stamps(tmp_path):
    t, s = _signals(n=50)
    jitter = t.copy()
    jitter[20] += 0.1 / FS  # a tenth of a step off the grid
    path = _write_csv(tmp_path / "j.csv", ["t", "x"], [jitter, s["x"]])
    message = _input_error(path)
    assert "not uniform" in message and "line 22" in message and "resample" in message
    dropped = np.delete(t, 30)
    path = _write_csv(tmp_path / "d.csv", ["t", "x"], [dropped, s["x"][:-1]])
    assert "not uniform" in _input_error(path)
    back = t.copy()
    back[10], back[11] = back[11], back[10]
    path = _write_csv(tmp_path / "b.csv", ["t", "x"], [back, s["x"]])
    message = _input_error(path)
    assert "decreases" in message and "line 13" in message  # data row 11 (header: line 1)
    same = t.copy()
    same[5] = same[4]
    np.savez(tmp_path / "r.npz", t=same, x=s["x"])
    assert "repeats" in _input_error(tmp_path / "r.npz")


def test_tiny_float_jitter_in_binary_time_is_accepted(tmp_path):
    t, s = _signals()
    np.savez(tmp_path / "f.npz", t=t * (1 + 1e-12), x=s["x"])
    assert load(tmp_path / "f.npz").fs == FS


def test_no_axis_and_unknown_axis_names(tmp_path):
    path = tmp_path / "a.csv"
    path.write_text("t\n0\n0.0025\n", encoding="utf-8")
    assert "no acceleration axis" in _input_error(path)
    path.write_text("t,x,w\n0,1,2\n0.0025,1,2\n", encoding="utf-8")
    message = _input_error(path)
    assert "'w'" in message and "x, y, z" in message
    path.write_text("t,x,acc_x\n0,1,2\n0.0025,1,2\n", encoding="utf-8")
    assert "both give x" in _input_error(path)
    path.write_text("t,x [furlongs]\n0,1\n0.0025,1\n", encoding="utf-8")
    assert "unknown acceleration unit 'furlongs'" in _input_error(path)
    np.savez(tmp_path / "w.npz", x=np.zeros(10), roll=np.zeros(10), fs=100.0)
    assert "unknown axis name 'roll'" in _input_error(tmp_path / "w.npz")
    np.savez(tmp_path / "none.npz", fs=100.0)
    assert "no acceleration axis" in _input_error(tmp_path / "none.npz")
    np.save(tmp_path / "wide.npy", np.zeros((100, 5)))
    assert "N x 3" in _input_error(tmp_path / "wide.npy")


def test_stated_rate_contradicting_time_or_argument(tmp_path):
    t, s = _signals()
    path = _write_csv(tmp_path / "r.csv", ["t", "x"], [t, s["x"]])
    assert "time stamps give fs = 400" in _input_error(path, fs=500.0)
    assert load(path, fs=400.0).fs == FS
    path = _write_csv(tmp_path / "c.csv", ["x"], [s["x"]], comments=["fs = 400"])
    assert "states fs = 400 but fs = 200" in _input_error(path, fs=200.0)
    path.write_text("# fs = fast\nx\n1\n2\n", encoding="utf-8")
    assert "not a number" in _input_error(path)
    assert "must be positive" in _input_error(tmp_path / "r.csv", fs=-1.0)


def test_record_shorter_than_required(tmp_path):
    t, s = _signals()  # 3 s
    path = _write_csv(tmp_path / "s.csv", ["t", "x"], [t, s["x"]])
    message = _input_error(path, min_duration_s=20.0)
    assert "3 s long but at least 20 s" in message
    assert load(path, min_duration_s=3.0).duration_s == 3.0
    record = load(path)
    with pytest.raises(InputError, match="3 s long but"):
        record.window(1.0, 5.0)
