"""Loading measured acceleration records: CSV, MATLAB .mat, NumPy .npz and .npy.

Every loader returns a :class:`~platform_suspension.excitation.record.Record` in SI units
(acceleration [m/s^2], sampling rate [1/s]) and checks what it reads: a bad file is an
:class:`~platform_suspension.errors.InputError` whose one-line message names the problem and
the fix.

File formats
------------
CSV and other text (``.csv``, also ``.txt``, ``.dat``)
    Lines starting with ``#`` are comments; ``# fs = 400`` (also ``sampling_rate``,
    ``sample_rate``; an ``Hz`` suffix is allowed) states the sampling rate and
    ``# units = g`` the acceleration unit (state them before the first data row). The first
    other line is a header naming the columns, separated by commas (or semicolons, tabs,
    spaces). A time column is called ``t``, ``time``, ``time_s`` or ``time_ms`` (a ``[s]`` /
    ``[ms]`` tag is allowed); axis columns are ``x``, ``y``, ``z``, also ``ax``, ``acc_x``,
    ``accel_x``, ``x_acc``, ..., optionally with a unit tag, ``x [m/s^2]``, ``x (g)``, or a
    unit suffix after an underscore (``_`` for ``/``), ``ax_m_s2``, ``acc_x_g``. A file
    of numbers only (no header) is read when its columns are named with the `columns`
    argument, e.g. ``"x,y,z"``. Without a time column the sampling rate must be stated
    (comment line or the `fs` argument). The numeric body is read at the speed of
    :func:`numpy.loadtxt`; only a file that fails that fast read is checked row by row, to
    name the line and column of its first problem.
MATLAB ``.mat`` (version 5 to 7.2, read with :func:`scipy.io.loadmat`)
    Variables named like the CSV columns (``x``, ``y``, ``z``, ``t`` ...) plus optional
    scalar ``fs`` and string ``units``; or a single N x 3 (x, y, z) or N x 4 (t, x, y, z)
    matrix.
NumPy ``.npz``
    Arrays named like the CSV columns, optional ``fs`` and ``units``; or a single N x 3 or
    N x 4 array.
NumPy ``.npy``
    One N x 3 (x, y, z; `fs` required) or N x 4 (t, x, y, z) array.

Units: acceleration in m/s^2 unless tagged or stated otherwise; ``g`` (and ``mg``,
``mm/s^2``, ``cm/s^2``) are converted with the standard acceleration of gravity
g = 9.80665 m/s^2 [1]_. Where a unit is stated for z, a z mean that is neither gravity nor
about 0 in that unit (e.g. m/s^2 numbers read as g: 9.81 g) is a
:class:`~platform_suspension.excitation.columns.UnitsWarning` naming the likely unit
(:func:`~platform_suspension.excitation.columns.gravity_unit_notice`).

Time stamps must increase uniformly; the tolerance is 1e-6 of the step plus, for text files,
half the resolution each time stamp is printed with. The sampling rate is derived from them,
and must agree with a stated rate when both are given.

References
----------
.. [1] BIPM, "The International System of Units (SI)", 9th edition, 2019 (standard
   acceleration of gravity g_n = 9.80665 m/s^2).
"""

from __future__ import annotations

import glob
import os
import warnings
from pathlib import Path

import numpy as np

from ..errors import InputError
from .columns import (
    FS_NAMES,
    STANDARD_GRAVITY,
    UNIFORM_RTOL,
    UNIT_TAG,
    Table,
    UnitsWarning,
    accel_factor,
    classify_column,
    gravity_unit_notice,
    one_line,
    positive_rate,
    same_unit,
    snap_rate,
)
from .iso7096 import is_iso7096_class_name, iso7096_named_record
from .record import AXES, USER_RECORD_HIGHPASS_HZ, Record
from .text_files import COMMENT_KEY_VALUE, is_number, parse_columns, printed_resolution, read_csv, split_fields

#: File formats by suffix.
FORMATS = {".csv": "csv", ".txt": "csv", ".dat": "csv", ".mat": "mat", ".npz": "npz", ".npy": "npy"}

# Shared with other readers of sampled text data (e.g. the damper test reader).
__all__ = ["COMMENT_KEY_VALUE", "FORMATS", "STANDARD_GRAVITY", "UNIT_TAG", "export_csv", "is_number", "load",
           "parse_columns", "printed_resolution", "rate_from_time", "record_files", "split_fields"]


def record_files(source) -> list[Path]:
    """The record files of a folder (its files of a format :func:`load` reads, :data:`FORMATS`) or
    of a glob pattern, sorted.

    Raises
    ------
    InputError
        Nothing matched.
    """
    text = os.fspath(source)
    path = Path(text)
    if path.is_dir():
        files = sorted(p for p in path.iterdir() if p.is_file() and p.suffix.lower() in FORMATS)
        if not files:
            raise InputError(f"folder {text!r} holds no record files ({', '.join(FORMATS)}); "
                             "give a folder of records or a glob pattern")
        return files
    files = sorted(Path(p) for p in glob.glob(text) if Path(p).is_file())
    if not files:
        raise InputError(f"no record files match {text!r}; give a folder of records or a glob pattern like 'runs/*.csv'")
    return files

def load(path, fs: float | None = None, *, units: str | None = None, columns=None,
         min_duration_s: float | None = None) -> Record:
    """Load a triaxial (or fewer axes) acceleration record from a file.

    Parameters
    ----------
    path : str or os.PathLike
        File to read: ``.csv``/``.txt``, ``.mat``, ``.npz`` or ``.npy`` (see the module
        docstring for each layout). The bare name of an ISO 7096 input spectral class,
        ``"EM1"`` ... ``"EM9"`` (when no such file exists), is its synthetic vertical
        record of :func:`~platform_suspension.excitation.iso7096.iso7096_named_record`
        (60 s, 200 samples/s, seed 1); `fs`, `units` and `columns` do not apply to it.
    fs : float, optional
        Sampling rate [1/s]. Required when the file has neither a time column nor a stated
        rate; checked against them otherwise.
    units : {"m/s^2", "g", "mg", "mm/s^2", "cm/s^2"}, optional
        Unit of every acceleration column whose name carries no unit tag (default m/s^2).
        Values are converted to m/s^2.
    columns : str or sequence of str, optional
        Names of the columns of a header-less text file, in file order, e.g. ``"x,y,z"``
        (then `fs` is needed) or ``"t,x,y,z"`` (:func:`parse_columns`). A header-less file
        without `columns` is an error that says so.
    min_duration_s : float, optional
        Shortest acceptable record [s]; a shorter one is an error.

    Returns
    -------
    Record
        Accelerations [m/s^2] at `fs`, integrated with only their mean and linear trend removed
        (``highpass_hz`` 0, :data:`~platform_suspension.excitation.record.USER_RECORD_HIGHPASS_HZ`);
        ``metadata`` holds ``source`` (the path), ``format``,
        ``fs_from`` (where the rate came from), ``start_time_s`` and the unit of each axis as
        read.

    Raises
    ------
    InputError
        Missing, unreadable or empty file; unknown extension; non-numeric, NaN or inf values
        (with their row and column); non-uniform or decreasing time stamps; no axis column or
        an unknown one; a missing or contradicting sampling rate; a record shorter than
        `min_duration_s`.
    """
    p = Path(os.fspath(path))
    if len(p.parts) == 1 and not p.exists() and is_iso7096_class_name(p.name):
        record = _named_record(p.name, fs, units, columns)
        if min_duration_s is not None and record.duration_s < min_duration_s:
            raise InputError(f"record {p.name!r} is {record.duration_s:g} s long but at least {min_duration_s:g} s is "
                             "needed; write a longer one with `platform-suspension excitation synthetic`")
        return record
    fmt = FORMATS.get(p.suffix.lower())
    if fmt is None:
        raise InputError(
            f"unknown file type {p.suffix or '(none)'!r} of {str(p)!r}; "
            f"use one of {', '.join(sorted(set(FORMATS)))}"
        )
    if not p.exists():
        raise InputError(f"file {str(p)!r} does not exist; check the path")
    if not p.is_file():
        raise InputError(f"{str(p)!r} is not a file; give the path of a record file")
    if columns is not None and fmt != "csv":
        raise InputError(
            f"columns apply to header-less text files (.csv, .txt, .dat); {p.suffix} files name their "
            f"own columns: drop columns (--columns)"
        )
    if units is not None:
        accel_factor(units, where="the units argument")
    if fs is not None:
        fs = positive_rate(fs, "the fs argument")

    if fmt == "csv":
        table = read_csv(p, columns)
    else:
        table = {"mat": _read_mat, "npz": _read_npz, "npy": _read_npy}[fmt](p)
    record = _assemble(table, p, fmt, fs, units)
    if min_duration_s is not None and record.duration_s < min_duration_s:
        raise InputError(
            f"record {p.name!r} is {record.duration_s:g} s long but at least {min_duration_s:g} s is needed; "
            f"use a longer record or a shorter analysis duration"
        )
    return record


def _named_record(name: str, fs, units, columns) -> Record:
    given = [word for word, value in (("fs", fs), ("units", units), ("columns", columns)) if value is not None]
    if given:
        raise InputError(f"{', '.join(given)} apply to a record file; {name!r} is the synthetic ISO 7096 record of "
                         f"that class (200 samples/s, m/s^2), so drop {'it' if len(given) == 1 else 'them'}")
    return iso7096_named_record(name)


def _assemble(table: Table, path: Path, fmt: str, fs: float | None, units: str | None) -> Record:
    if not table.axes:
        raise InputError(
            f"{path.name!r} has no acceleration axis; name the columns/variables x, y, z "
            f"(or ax, acc_x, ...)"
        )
    if table.units is not None and units is not None and same_unit(table.units, units) is False:
        raise InputError(
            f"{path.name!r} states units {table.units!r} but units={units!r} was given; drop one of them"
        )
    default_units = units if units is not None else (table.units or "m/s^2")
    locate = table.locate or (lambda label, i: f"sample {i} of {label}")

    accelerations, units_read = {}, {}
    n = None
    for axis in AXES:
        if axis not in table.axes:
            continue
        values, tag, label = table.axes[axis]
        values = np.asarray(values, dtype=float)
        if n is not None and values.size != n:
            raise InputError(f"{path.name!r}: axis {axis} has {values.size} samples but another has {n}; give axes of equal length")
        n = values.size
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            kind = "NaN" if np.isnan(values[bad[0]]) else "inf"
            raise InputError(
                f"{path.name!r}: {kind} at {locate(label, int(bad[0]))} ({bad.size} non-finite values in all); "
                f"clean the record or cut out the gap"
            )
        if tag is not None and units is not None and same_unit(tag, units) is False:
            raise InputError(
                f"{path.name!r}: column {label!r} is tagged [{tag}] but units={units!r} was given; drop one of them"
            )
        factor, canonical = accel_factor(tag if tag is not None else default_units, label)
        if axis == "z" and values.size and (tag is not None or units is not None or table.units is not None):
            # A stated unit is checked against gravity, which z measures unless it was removed.
            notice = gravity_unit_notice(repr(path.name), float(np.mean(values)), canonical)
            if notice is not None:
                warnings.warn(notice, UnitsWarning, stacklevel=3)
        accelerations[axis] = values * factor
        units_read[axis] = canonical
    if n == 0:
        raise InputError(f"{path.name!r} holds no samples; check the file is the complete export")
    if n < 2:
        raise InputError(f"{path.name!r} holds a single sample; a record needs at least 2")

    fs_from = None
    rate = None
    if table.fs is not None:
        rate, fs_from = table.fs, "file"
    if fs is not None:
        if rate is not None and not np.isclose(rate, fs, rtol=1e-9, atol=0):
            raise InputError(f"{path.name!r} states fs = {rate:g} but fs = {fs:g} was given; drop one of them")
        rate, fs_from = fs, "argument"
    start = 0.0
    if table.time is not None:
        time = np.asarray(table.time, dtype=float)
        if time.size != n:
            raise InputError(f"{path.name!r}: time has {time.size} samples but the axes have {n}; give columns of equal length")
        derived, uncertainty = rate_from_time(time, table.time_allowance, path.name,
                                              lambda i: locate(table.time_label, i))
        if rate is not None and abs(derived - rate) > max(1e-6 * rate, uncertainty):
            raise InputError(
                f"{path.name!r}: time stamps give fs = {derived:.9g} but fs = {rate:g} was stated ({fs_from}); "
                f"correct one of them or drop the stated rate"
            )
        if rate is None:
            rate, fs_from = derived, "time"
        start = float(time[0])
    if rate is None:
        raise InputError(
            f"{path.name!r} has no time column and no sampling rate; pass fs (command line: --fs), "
            f"or add a time column or a '# fs = 400' comment line"
        )
    metadata = {
        "source": str(path.resolve()),
        "format": fmt,
        "fs_from": fs_from,
        "start_time_s": start,
        "units_read": units_read,
    }
    # A user's record keeps its low frequencies: only its mean and linear trend are removed
    # before integration (the platforms are driven by its acceleration, which needs no band
    # removal); the paper's 1 Hz applies to the embedded record.
    return Record(rate, accelerations, name=path.stem, metadata=metadata, highpass_hz=USER_RECORD_HIGHPASS_HZ)


def rate_from_time(time: np.ndarray, allowance, name: str, locate) -> tuple[float, float]:
    # `locate(i)` says where sample i of the time stamps is in the file.
    """Sampling rate from uniform, increasing time stamps, and its uncertainty [1/s]."""
    bad = np.flatnonzero(~np.isfinite(time))
    if bad.size:
        raise InputError(f"{name!r}: time stamp is NaN or inf at {locate(int(bad[0]))}; clean the time column")
    steps = np.diff(time)
    back = np.flatnonzero(steps <= 0)
    if back.size:
        i = int(back[0]) + 1
        word = "repeats" if steps[i - 1] == 0 else "decreases"
        raise InputError(
            f"{name!r}: time {word} at {locate(i)} ({time[i - 1]:.9g} s then {time[i]:.9g} s); "
            f"time stamps must increase: sort the record or remove the duplicated samples"
        )
    n = time.size
    step = (time[-1] - time[0]) / (n - 1)
    allowance = np.broadcast_to(np.asarray(allowance, dtype=float), time.shape)
    deviation = np.abs(time - (time[0] + step * np.arange(n)))
    excess = deviation - (UNIFORM_RTOL * step + allowance + allowance[0] + allowance[-1])
    if np.any(excess > 0):
        i = int(np.argmax(excess))
        raise InputError(
            f"{name!r}: time stamps are not uniform: the sample at {locate(i)} is "
            f"{deviation[i] / step:.3g} steps off the uniform grid of step {step:.9g} s; "
            f"resample the record to a uniform rate (or drop the time column and give fs)"
        )
    duration = time[-1] - time[0]
    rate = (n - 1) / duration
    uncertainty = rate * (UNIFORM_RTOL + (allowance[0] + allowance[-1]) / duration)
    return snap_rate(rate, min(uncertainty, 1e-6 * rate)), uncertainty


def _read_mat(path: Path) -> Table:
    from scipy.io import loadmat

    try:
        content = loadmat(str(path), squeeze_me=True)
    except NotImplementedError:
        raise InputError(
            f"{path.name!r} is a MATLAB v7.3 (HDF5) file, which is not supported; "
            f"save it with save(..., '-v7') or export the record to CSV"
        ) from None
    except Exception as exc:  # scipy raises several types for corrupt files
        raise InputError(f"cannot read {path.name!r} as a MATLAB file ({exc}); check the file or export it to CSV") from None
    variables = {k: v for k, v in content.items() if not k.startswith("__")}
    return _named_arrays(variables, path, "variable")


def _read_npz(path: Path) -> Table:
    try:
        with np.load(str(path), allow_pickle=False) as archive:
            variables = {k: archive[k] for k in archive.files}
    except Exception as exc:
        raise InputError(f"cannot read {path.name!r} as a NumPy .npz archive ({exc}); check the file") from None
    return _named_arrays(variables, path, "array")


def _read_npy(path: Path) -> Table:
    try:
        array = np.load(str(path), allow_pickle=False)
    except Exception as exc:
        raise InputError(f"cannot read {path.name!r} as a NumPy .npy file ({exc}); check the file") from None
    return _matrix(array, path, "the array")


def _named_arrays(variables: dict, path: Path, word: str) -> Table:
    if not variables:
        raise InputError(f"{path.name!r} is empty; save the axes x, y, z (and t or fs) in it")
    table = Table(axes={}, locate=lambda label, i: f"sample {i} of {word} {label!r}")
    time_key = None
    signals = {}
    for key, value in variables.items():
        lower = key.lower()
        if lower in FS_NAMES:
            table.fs = positive_rate(_scalar(value), f"{word} {key!r} of {path.name!r}")
            continue
        if lower in ("units", "unit"):
            table.units = str(_scalar(value))
            accel_factor(table.units, f"{word} {key!r} of {path.name!r}")
            continue
        kind = classify_column(key)
        if kind is None:
            signals[key] = value
            continue
        arr = _numeric_vector(value, path, f"{word} {key!r}")
        if kind[0] == "time":
            if time_key is not None:
                raise InputError(f"{path.name!r}: {word}s {time_key!r} and {key!r} both give time; keep one of them")
            time_key = key
            table.time = arr * kind[1]
            table.time_label = key
        else:
            if kind[1] in table.axes:
                raise InputError(f"{path.name!r}: {word}s {table.axes[kind[1]][2]!r} and {key!r} both give {kind[1]}; keep one of them")
            table.axes[kind[1]] = (arr, kind[2], key)
    if table.time is not None:
        table.time_allowance = 4 * np.finfo(float).eps * np.abs(table.time)

    if not table.axes:
        matrices = {k: v for k, v in signals.items() if isinstance(v, np.ndarray) and v.ndim == 2 and v.dtype.kind in "iuf"}
        if len(matrices) == 1:
            key, matrix = next(iter(matrices.items()))
            inner = _matrix(matrix, path, f"{word} {key!r}")
            inner.fs = table.fs if table.fs is not None else inner.fs
            inner.units = table.units
            return inner
        if len(matrices) > 1:
            raise InputError(
                f"{path.name!r} holds several matrices ({', '.join(sorted(matrices))}); "
                f"keep one N x 3 or N x 4 matrix, or name the axes x, y, z"
            )
        return table  # no axes: reported by _assemble
    n = next(iter(table.axes.values()))[0].size
    for key, value in signals.items():
        if isinstance(value, np.ndarray) and value.ndim == 1 and value.size == n and value.dtype.kind in "iuf":
            raise InputError(
                f"{path.name!r}: unknown axis name {key!r}; name the axes x, y, z (or ax, acc_x, ...) "
                f"and the time t, or remove the {word}"
            )
    return table


def _matrix(array, path: Path, what: str) -> Table:
    a = np.asarray(array)
    if a.dtype.kind not in "iuf":
        raise InputError(f"{path.name!r}: {what} is not numeric (dtype {a.dtype}); save the accelerations as numbers")
    if a.ndim == 2 and a.shape[0] in (3, 4) and a.shape[1] > 4:
        a = a.T  # saved as rows of axes: the usual MATLAB orientation mix-up
    if a.ndim != 2 or a.shape[1] not in (3, 4):
        raise InputError(
            f"{path.name!r}: {what} has shape {a.shape}; give an N x 3 (x, y, z) or N x 4 (t, x, y, z) matrix"
        )
    a = a.astype(float)
    table = Table(axes={}, locate=lambda label, i: f"row {i}, column {label!r} of {what}")
    offset = a.shape[1] - 3
    if offset:
        table.time = a[:, 0]
        table.time_allowance = 4 * np.finfo(float).eps * np.abs(table.time)
    for j, axis in enumerate(AXES):
        table.axes[axis] = (a[:, offset + j], None, axis)
    return table


def _numeric_vector(value, path: Path, what: str) -> np.ndarray:
    arr = np.asarray(value)
    if arr.dtype.kind not in "iuf":
        raise InputError(f"{path.name!r}: {what} is not numeric (dtype {arr.dtype}); save it as numbers")
    arr = arr.astype(float)
    if arr.ndim == 2 and 1 in arr.shape:
        arr = arr.ravel()
    if arr.ndim != 1:
        raise InputError(f"{path.name!r}: {what} has shape {arr.shape}; save it as a vector")
    return arr


def _scalar(value):
    arr = np.asarray(value)
    if arr.size != 1:
        raise InputError(f"expected a single value, got shape {arr.shape}; save the sampling rate / units as a scalar")
    return arr.reshape(()).item()


# ------------------------------------------------------------------------------- writing

def export_csv(record: Record, path) -> Path:
    """Write a record as CSV in the format :func:`load` reads.

    Layout: ``# `` comment lines (name, model and seed of a synthetic record, units, fs),
    then the header ``time_s,x,y,z`` (the record's axes) and one row per sample, every value
    with 9 significant digits (``%.9g``: relative rounding below 5e-9). The file is written
    atomically (temporary file, then rename).

    Parameters
    ----------
    record : Record
        The record to write; accelerations as recorded (raw) [m/s^2].
    path : str or os.PathLike
        Output file (``.csv``).

    Returns
    -------
    pathlib.Path
        The path written.
    """
    from .._io import write_text_atomic

    if not isinstance(record, Record):
        raise InputError(f"expected a Record, got {type(record).__name__}; build one with from_arrays or load")
    p = Path(os.fspath(path))
    if p.suffix.lower() != ".csv":
        raise InputError(f"export file {str(p)!r} must end in .csv; choose a .csv name")
    lines = [f"# {one_line(record.name)}"]
    meta = record.metadata
    if "model" in meta:
        lines.append(f"# model = {one_line(str(meta['model']))}")
    if "seed" in meta:
        lines.append(f"# seed = {meta['seed']}")
    if meta.get("status"):
        lines.append(f"# status = {one_line(str(meta['status']))}")
    if "source" in meta:
        lines.append(f"# source = {one_line(str(meta['source']))}")
    lines.append("# units = m/s^2")
    lines.append(f"# fs = {record.fs:.17g}")
    lines.append(",".join(("time_s",) + record.axes))
    columns = np.column_stack([record.time] + [record.accelerations[a] for a in record.axes])
    fmt = ",".join(["%.9g"] * columns.shape[1])
    body = "\n".join(fmt % tuple(row) for row in columns.tolist())
    write_text_atomic(p, "\n".join(lines) + "\n" + body + "\n")
    return p
