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
    ``accel_x``, ``x_acc``, ..., optionally with a unit tag: ``x [m/s^2]``, ``x (g)``. A file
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
g = 9.80665 m/s^2 [1]_.

Time stamps must increase uniformly; the tolerance is 1e-6 of the step plus, for text files,
half the resolution each time stamp is printed with. The sampling rate is derived from them,
and must agree with a stated rate when both are given.

References
----------
.. [1] BIPM, "The International System of Units (SI)", 9th edition, 2019 (standard
   acceleration of gravity g_n = 9.80665 m/s^2).
"""

from __future__ import annotations

import os
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from .record import AXES, Record

STANDARD_GRAVITY = 9.80665
"""Standard acceleration of gravity g_n [m/s^2] (exact, by definition)."""

FORMATS = {".csv": "csv", ".txt": "csv", ".dat": "csv", ".mat": "mat", ".npz": "npz", ".npy": "npy"}
"""File extension -> format name."""

_UNIFORM_RTOL = 1e-6  # of the time step

_ACCEL_UNITS = {
    "m/s^2": 1.0, "m/s2": 1.0, "ms^-2": 1.0, "ms-2": 1.0, "m*s^-2": 1.0, "m.s^-2": 1.0,
    "m/s/s": 1.0, "mps2": 1.0, "m/sec^2": 1.0,
    "g": STANDARD_GRAVITY, "gn": STANDARD_GRAVITY, "g0": STANDARD_GRAVITY,
    "mg": STANDARD_GRAVITY * 1e-3,
    "mm/s^2": 1e-3, "mm/s2": 1e-3,
    "cm/s^2": 1e-2, "cm/s2": 1e-2, "gal": 1e-2,
}
_TIME_UNITS = {"s": 1.0, "sec": 1.0, "second": 1.0, "seconds": 1.0, "ms": 1e-3}
_TIME_NAMES = {"t": 1.0, "time": 1.0, "times": 1.0, "time_s": 1.0, "t_s": 1.0, "time_ms": 1e-3, "t_ms": 1e-3}
_FS_NAMES = ("fs", "sampling_rate", "sample_rate", "sampling_frequency", "fs_hz")
_AXIS_PATTERNS = (
    re.compile(r"^(?:a|acc|accel|acceleration)?[_\-.]?([xyz])$"),
    re.compile(r"^([xyz])[_\-.]?(?:a|acc|accel|acceleration)$"),
)
_TAG = re.compile(r"^(.*?)\s*[\[(]\s*([^\])]*?)\s*[\])]\s*$")


def load(path, fs: float | None = None, *, units: str | None = None, columns=None,
         min_duration_s: float | None = None) -> Record:
    """Load a triaxial (or fewer axes) acceleration record from a file.

    Parameters
    ----------
    path : str or os.PathLike
        File to read: ``.csv``/``.txt``, ``.mat``, ``.npz`` or ``.npy`` (see the module
        docstring for each layout).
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
        Accelerations [m/s^2] at `fs`; ``metadata`` holds ``source`` (the path), ``format``,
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
        _accel_factor(units, where="the units argument")
    if fs is not None:
        fs = _positive_rate(fs, "the fs argument")

    if fmt == "csv":
        table = _read_csv(p, columns)
    else:
        table = {"mat": _read_mat, "npz": _read_npz, "npy": _read_npy}[fmt](p)
    record = _assemble(table, p, fmt, fs, units)
    if min_duration_s is not None and record.duration_s < min_duration_s:
        raise InputError(
            f"record {p.name!r} is {record.duration_s:g} s long but at least {min_duration_s:g} s is needed; "
            f"use a longer record or a shorter analysis duration"
        )
    return record


@dataclass
class _Table:
    """What a reader found, before checks common to every format."""

    axes: dict  # axis -> (values, unit label or None, column label)
    time: np.ndarray | None = None
    time_allowance: np.ndarray | float = 0.0  # per-sample rounding allowance of `time` [s]
    fs: float | None = None  # stated in the file
    units: str | None = None  # stated in the file for all axes
    locate: object = None  # callable(axis_label, sample index) -> "row r, column c" text
    time_label: str = "time"


def _assemble(table: _Table, path: Path, fmt: str, fs: float | None, units: str | None) -> Record:
    if not table.axes:
        raise InputError(
            f"{path.name!r} has no acceleration axis; name the columns/variables x, y, z "
            f"(or ax, acc_x, ...)"
        )
    if table.units is not None and units is not None and _same_unit(table.units, units) is False:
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
        if tag is not None and units is not None and _same_unit(tag, units) is False:
            raise InputError(
                f"{path.name!r}: column {label!r} is tagged [{tag}] but units={units!r} was given; drop one of them"
            )
        factor, canonical = _accel_factor(tag if tag is not None else default_units, label)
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
        derived, uncertainty = _rate_from_time(time, table.time_allowance, path.name,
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
    return Record(rate, accelerations, name=path.stem, metadata=metadata)


def _rate_from_time(time: np.ndarray, allowance, name: str, locate) -> tuple[float, float]:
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
    excess = deviation - (_UNIFORM_RTOL * step + allowance + allowance[0] + allowance[-1])
    if np.any(excess > 0):
        i = int(np.argmax(excess))
        raise InputError(
            f"{name!r}: time stamps are not uniform: the sample at {locate(i)} is "
            f"{deviation[i] / step:.3g} steps off the uniform grid of step {step:.9g} s; "
            f"resample the record to a uniform rate (or drop the time column and give fs)"
        )
    duration = time[-1] - time[0]
    rate = (n - 1) / duration
    uncertainty = rate * (_UNIFORM_RTOL + (allowance[0] + allowance[-1]) / duration)
    return _snap(rate, min(uncertainty, 1e-6 * rate)), uncertainty


def _snap(rate: float, uncertainty: float) -> float:
    """The shortest decimal within `uncertainty` of `rate` (399.9999999996 -> 400)."""
    for digits in range(0, 10):
        candidate = round(rate, digits)
        if abs(candidate - rate) <= uncertainty:
            return float(candidate)
    return rate


def _positive_rate(value, where: str) -> float:
    try:
        rate = float(value)
    except (TypeError, ValueError):
        raise InputError(f"sampling rate from {where} is not a number: {value!r}; give it in samples per second") from None
    if not (np.isfinite(rate) and rate > 0):
        raise InputError(f"sampling rate from {where} must be positive, got {value!r}; give it in samples per second")
    return rate


def _same_unit(a: str, b: str) -> bool:
    return _accel_factor(a, "the file")[1] == _accel_factor(b, "the units argument")[1]


def _normalise_unit(tag: str) -> str:
    return (tag.strip().lower().replace(" ", "").replace("\u00b2", "^2").replace("**", "^")
            .replace("\u00b7", "*"))


def _accel_factor(tag: str, where: str) -> tuple[float, str]:
    """(factor to m/s^2, canonical unit) of an acceleration unit tag."""
    key = _normalise_unit(str(tag))
    if key not in _ACCEL_UNITS:
        raise InputError(
            f"unknown acceleration unit {tag!r} in {where}; use m/s^2 or g (also mg, mm/s^2, cm/s^2)"
        )
    canonical = {1.0: "m/s^2", STANDARD_GRAVITY: "g", STANDARD_GRAVITY * 1e-3: "mg", 1e-3: "mm/s^2", 1e-2: "cm/s^2"}
    return _ACCEL_UNITS[key], canonical[_ACCEL_UNITS[key]]


def _classify(label: str):
    """("time", factor) or ("axis", axis, unit tag or None) for a column name; None if neither."""
    raw = label.strip().strip('"').strip("'")
    tag = None
    m = _TAG.match(raw)
    if m:
        raw, tag = m.group(1), m.group(2)
    name = raw.strip().lower().replace(" ", "_")
    if name in _TIME_NAMES:
        factor = _TIME_NAMES[name]
        if tag is not None:
            key = _normalise_unit(tag)
            if key not in _TIME_UNITS:
                raise InputError(f"unknown time unit {tag!r} in column {label!r}; use s or ms")
            factor = _TIME_UNITS[key]
        return ("time", factor)
    for pattern in _AXIS_PATTERNS:
        m = pattern.match(name)
        if m:
            if tag is not None:
                _accel_factor(tag, f"column {label!r}")
            return ("axis", m.group(1), tag)
    return None


def _unknown_column(label: str, where: str) -> InputError:
    return InputError(
        f"{where}: column {label!r} is neither a time column nor an axis; name columns "
        f"t/time/time_s and x, y, z (or ax, acc_x, ...), or remove it"
    )


# ---------------------------------------------------------------------------------- CSV

_COMMENT_KV = re.compile(r"^#\s*([A-Za-z_][\w ]*?)\s*[=:]\s*(.*?)\s*$")
_FAST_CHUNK_ROWS = 1 << 18  # rows per block when analysing printed time stamps


@dataclass
class _CsvLayout:
    """What the lines before the numbers say: stated rate and units, columns, delimiter."""

    fs: float | None
    units: str | None
    labels: list
    kinds: list
    delimiter: str | None
    data_line: int  # line number (1-based) from which data rows may start
    first_data: tuple | None = None  # (line number, text) of a header-less first data row


def _read_csv(path: Path, columns=None) -> _Table:
    """Read a text record: a fast vectorised read, the precise row checker when it fails.

    The fast path parses the numeric body with :func:`numpy.loadtxt`; if it fails for any
    reason (a non-numeric cell, a short row, bad bytes), the file is read again row by row to
    name the line and column of the first problem.
    """
    layout = _csv_layout(path, columns)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data": reported below
            data = np.loadtxt(path, delimiter=layout.delimiter, comments="#", skiprows=layout.data_line - 1,
                              ndmin=2, dtype=float, encoding="utf-8-sig")
    except (ValueError, UnicodeDecodeError, OSError):
        data = None
    if data is None or data.shape[0] == 0 or data.shape[1] != len(layout.labels):
        return _read_csv_rows(path, layout)

    time_col = next((j for j, k in enumerate(layout.kinds) if k[0] == "time"), None)
    line_cache: list = []

    def locate(label, i):
        if not line_cache:
            line_cache.append(_data_line_numbers(path, layout.data_line))
        return f"line {line_cache[0][i]}, column {label!r}"

    table = _Table(axes={}, fs=layout.fs, units=layout.units, locate=locate)
    for j, (label, kind) in enumerate(zip(layout.labels, layout.kinds)):
        column = np.ascontiguousarray(data[:, j])
        if kind[0] == "time":
            tokens = np.loadtxt(path, delimiter=layout.delimiter, comments="#", skiprows=layout.data_line - 1,
                                usecols=time_col, dtype="S40", encoding="utf-8-sig", ndmin=1)
            table.time = column * kind[1]
            table.time_label = label
            table.time_allowance = 0.5 * _printed_resolution(tokens, column) * kind[1]
        else:
            table.axes[kind[1]] = (column, kind[2], label)
    return table


def _csv_layout(path: Path, columns) -> _CsvLayout:
    """Comment lines, header (or the `columns` given for a header-less file) and delimiter."""
    fs_file = units_file = None
    first = None
    try:
        with open(path, encoding="utf-8-sig") as fh:
            for lineno, line in enumerate(fh, start=1):
                stripped = line.strip()
                if not stripped:
                    continue
                if stripped.startswith("#"):
                    m = _COMMENT_KV.match(stripped)
                    if m:
                        key = m.group(1).strip().lower().replace(" ", "_")
                        value = m.group(2)
                        if key in _FS_NAMES:
                            value = re.sub(r"(?i)\s*(hz|1/s|samples/s|sps)$", "", value)
                            fs_file = _positive_rate(value, f"line {lineno} of {path.name!r}")
                        elif key in ("units", "unit", "acceleration_units"):
                            _accel_factor(value, f"line {lineno} of {path.name!r}")
                            units_file = value
                    continue
                first = (lineno, stripped)
                break
    except UnicodeDecodeError:
        raise InputError(f"{path.name!r} is not a UTF-8 text file; export the record as CSV text") from None
    except OSError as exc:
        raise InputError(f"cannot read {str(path)!r} ({exc.strerror}); check the file's permissions") from None

    if first is None:
        if columns is not None:
            raise InputError(f"{path.name!r} holds no data rows; check the file is the complete export")
        raise InputError(f"{path.name!r} is empty (no header, no data); give a CSV with a header row like time_s,x,y,z")
    lineno, stripped = first
    delimiter = next((d for d in (",", ";", "\t") if d in stripped), None)
    fields = _split(stripped, delimiter)
    numeric = all(_is_number(f) for f in fields)
    if columns is None:
        if numeric:
            raise InputError(
                f"{path.name!r} has no header row (line {lineno} is numbers); name its columns with "
                f"columns='x,y,z' (command line: --columns x,y,z, and --fs when there is no time column), "
                f"or add a first line naming the columns, e.g. time_s,x,y,z"
            )
        labels, data_line = fields, lineno + 1
    else:
        labels = parse_columns(columns)
        if not numeric:
            raise InputError(
                f"{path.name!r} has a header row (line {lineno}: {stripped[:40]!r}) and columns were also "
                f"given; drop the columns (--columns) to use the header, or remove the header line"
            )
        data_line = lineno
    where = repr(path.name) if columns is None else f"{path.name!r} (columns {','.join(labels)!r})"
    kinds = []
    for label in labels:
        kind = _classify(label)
        if kind is None:
            raise _unknown_column(label, where)
        kinds.append(kind)
    _check_duplicates(labels, kinds, where)
    return _CsvLayout(fs_file, units_file, labels, kinds, delimiter, data_line,
                      first if columns is not None else None)


def parse_columns(columns) -> list[str]:
    """Column names of a header-less text file from ``"x,y,z"``, ``"t x y z"`` or a sequence.

    Parameters
    ----------
    columns : str or sequence of str
        Names in file order, separated by commas or spaces: ``t``/``time``/``time_s`` for a
        time column [s] (``time_ms`` [ms]) and ``x``, ``y``, ``z`` (or ``ax``, ``acc_x``, ...)
        for acceleration columns.

    Returns
    -------
    list of str
        The names.

    Raises
    ------
    InputError
        Empty, or not a string / sequence of strings.
    """
    if isinstance(columns, str):
        names = [c for c in re.split(r"[,;\s]+", columns.strip()) if c]
    else:
        try:
            names = [str(c).strip() for c in columns]
        except TypeError:
            raise InputError(f"columns must be names like 'x,y,z' or 't,x,y,z', got {columns!r}") from None
    if not names or any(not n for n in names):
        raise InputError(f"columns must name every column, e.g. 'x,y,z' or 't,x,y,z', got {columns!r}")
    return names


def _data_line_numbers(path: Path, data_line: int) -> list[int]:
    """Line number of every data row (non-blank, non-comment line from `data_line` on)."""
    numbers = []
    with open(path, encoding="utf-8-sig", errors="replace") as fh:
        for lineno, line in enumerate(fh, start=1):
            if lineno < data_line:
                continue
            stripped = line.strip()
            if stripped and not stripped.startswith("#"):
                numbers.append(lineno)
    return numbers


def _read_csv_rows(path: Path, layout: _CsvLayout) -> _Table:
    """The precise reader: every row and cell checked, the first problem named by line and column."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(f"{path.name!r} is not a UTF-8 text file; export the record as CSV text") from None
    except OSError as exc:
        raise InputError(f"cannot read {str(path)!r} ({exc.strerror}); check the file's permissions") from None

    fs_file, units_file = layout.fs, layout.units
    rows: list[tuple[int, list[str]]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        if lineno < layout.data_line:
            continue
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            m = _COMMENT_KV.match(stripped)
            if m:
                key = m.group(1).strip().lower().replace(" ", "_")
                value = m.group(2)
                if key in _FS_NAMES:
                    value = re.sub(r"(?i)\s*(hz|1/s|samples/s|sps)$", "", value)
                    fs_file = _positive_rate(value, f"line {lineno} of {path.name!r}")
                elif key in ("units", "unit", "acceleration_units"):
                    _accel_factor(value, f"line {lineno} of {path.name!r}")
                    units_file = value
            continue
        rows.append((lineno, _split(stripped, layout.delimiter)))
    if not rows:
        raise InputError(f"{path.name!r} has a header but no data rows; check the file is the complete export")

    labels = layout.labels
    n_col = len(labels)
    what = "the header has" if layout.first_data is None else "the columns name"
    data = np.empty((len(rows), n_col))
    for i, (lineno, fields) in enumerate(rows):
        if len(fields) != n_col:
            raise InputError(
                f"{path.name!r}: line {lineno} has {len(fields)} fields but {what} {n_col}; "
                f"fix the row or the {'header' if layout.first_data is None else 'columns'}"
            )
        for j, cell in enumerate(fields):
            try:
                data[i, j] = float(cell)
            except ValueError:
                kind = "an empty cell" if cell == "" else f"non-numeric value {cell!r}"
                raise InputError(
                    f"{path.name!r}: {kind} at line {lineno}, column {labels[j]!r}; "
                    f"every data cell must be a number"
                ) from None

    line_of = [lineno for lineno, _ in rows]
    table = _Table(axes={}, fs=fs_file, units=units_file,
                   locate=lambda label, i: f"line {line_of[i]}, column {label!r}")
    for j, (label, kind) in enumerate(zip(labels, layout.kinds)):
        if kind[0] == "time":
            table.time = data[:, j] * kind[1]
            table.time_label = label
            tokens = np.array([f[j].encode("ascii", "replace") for _, f in rows], dtype="S40")
            table.time_allowance = 0.5 * _printed_resolution(tokens, data[:, j]) * kind[1]
        else:
            table.axes[kind[1]] = (data[:, j], kind[2], label)
    return table


def _split(line: str, delimiter: str | None) -> list[str]:
    return [cell.strip() for cell in (line.split(delimiter) if delimiter else line.split())]


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _printed_resolution(tokens: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Spacing of the last printed digit of each number of a column printed in one format.

    The column's format is inferred from all its tokens: D, the most digits after the decimal
    point (fixed notation, e.g. ``%.6f``: 1e-6 everywhere), and S, the most significant
    digits (``%.9g``, which drops trailing zeros: 1e-6 at 100 s, 1e-10 at 0.05 s). A number
    v is then known to max(10^-D, 10^(floor(log10|v|) - S + 1)).

    `tokens` is a bytes array (numpy ``S`` dtype) of the printed numbers; it is analysed in
    blocks with integer array operations, so a million-row column takes a fraction of a second.
    """
    max_decimals, max_significant = -np.inf, 0.0
    for start in range(0, tokens.size, _FAST_CHUNK_ROWS):
        d, s = _token_digits(tokens[start:start + _FAST_CHUNK_ROWS])
        max_decimals, max_significant = max(max_decimals, d), max(max_significant, s)
    finest_fixed = 10.0 ** -max_decimals
    magnitude = np.floor(np.log10(np.abs(values), where=values != 0, out=np.full(values.shape, -np.inf)))
    relative = 10.0 ** (magnitude - max(max_significant, 1.0) + 1.0)
    return np.maximum(finest_fixed, relative)


def _token_digits(tokens: np.ndarray) -> tuple[float, float]:
    """Most decimals (digits after the point, less the exponent) and most significant digits.

    Same counts as ``len(fraction) - exponent`` and ``len((whole + fraction).lstrip("0"))`` of
    each token's mantissa after stripping its sign; computed with one pass per character
    position over all tokens (positions are few, tokens many).
    """
    best_d, best_s = -np.inf, 0.0
    length = np.strings.str_len(tokens)
    has_e = (np.strings.find(tokens, b"e") >= 0) | (np.strings.find(tokens, b"E") >= 0)
    if has_e.any():  # exponent notation: rare in time columns, done one by one
        for token in tokens[has_e]:
            mantissa, _, exponent = token.decode("ascii", "replace").lower().lstrip("+-").partition("e")
            try:
                shift = int(exponent) if exponent else 0
            except ValueError:
                shift = 0
            whole, _, fraction = mantissa.partition(".")
            best_d = max(best_d, len(fraction) - shift)
            best_s = max(best_s, len((whole + fraction).lstrip("0")))
        tokens, length = tokens[~has_e], length[~has_e]
    if tokens.size == 0:
        return best_d, best_s
    width = max(int(length.max()), 1)
    chars = np.ascontiguousarray(tokens.view(np.uint8).reshape(tokens.size, tokens.dtype.itemsize)[:, :width].T)
    # chars[j] holds the j-th character of every token (0 past its end)
    lead = ((chars[0] == ord("+")) | (chars[0] == ord("-"))).astype(np.int64)  # a leading sign is stripped
    dot = length.astype(np.int64)
    for j in range(width - 1, -1, -1):  # first "." of each token
        np.copyto(dot, j, where=chars[j] == ord("."))
    has_dot = dot < length
    decimals = np.where(has_dot, length - dot - 1, 0)
    # Significant digits: the digit count less the leading zeros. Digits that precede the first
    # non-zero digit (skipping the point) are leading zeros.
    first = length.astype(np.int64)
    for j in range(width - 1, -1, -1):
        c = chars[j]
        significant_char = (c != ord("0")) & (c != ord(".")) & (c != 0)
        if j == 0:
            significant_char &= lead == 0
        np.copyto(first, j, where=significant_char)
    zeros = (first - lead) - (has_dot & (dot < first))
    significant = (length - lead - has_dot) - zeros
    return max(best_d, float(decimals.max())), max(best_s, float(significant.max()))


def _check_duplicates(labels, kinds, where: str) -> None:
    seen: dict[str, str] = {}
    for label, kind in zip(labels, kinds):
        key = "time" if kind[0] == "time" else kind[1]
        if key in seen:
            raise InputError(f"{where}: columns {seen[key]!r} and {label!r} both give {key}; keep one of them")
        seen[key] = label


# ------------------------------------------------------------------------- MAT / NPZ / NPY

def _read_mat(path: Path) -> _Table:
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


def _read_npz(path: Path) -> _Table:
    try:
        with np.load(str(path), allow_pickle=False) as archive:
            variables = {k: archive[k] for k in archive.files}
    except Exception as exc:
        raise InputError(f"cannot read {path.name!r} as a NumPy .npz archive ({exc}); check the file") from None
    return _named_arrays(variables, path, "array")


def _read_npy(path: Path) -> _Table:
    try:
        array = np.load(str(path), allow_pickle=False)
    except Exception as exc:
        raise InputError(f"cannot read {path.name!r} as a NumPy .npy file ({exc}); check the file") from None
    return _matrix(array, path, "the array")


def _named_arrays(variables: dict, path: Path, word: str) -> _Table:
    if not variables:
        raise InputError(f"{path.name!r} is empty; save the axes x, y, z (and t or fs) in it")
    table = _Table(axes={}, locate=lambda label, i: f"sample {i} of {word} {label!r}")
    time_key = None
    signals = {}
    for key, value in variables.items():
        lower = key.lower()
        if lower in _FS_NAMES:
            table.fs = _positive_rate(_scalar(value), f"{word} {key!r} of {path.name!r}")
            continue
        if lower in ("units", "unit"):
            table.units = str(_scalar(value))
            _accel_factor(table.units, f"{word} {key!r} of {path.name!r}")
            continue
        kind = _classify(key)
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


def _matrix(array, path: Path, what: str) -> _Table:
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
    table = _Table(axes={}, locate=lambda label, i: f"row {i}, column {label!r} of {what}")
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
    lines = [f"# {_one_line(record.name)}"]
    meta = record.metadata
    if "model" in meta:
        lines.append(f"# model = {_one_line(str(meta['model']))}")
    if "seed" in meta:
        lines.append(f"# seed = {meta['seed']}")
    if meta.get("status"):
        lines.append(f"# status = {_one_line(str(meta['status']))}")
    if "source" in meta:
        lines.append(f"# source = {_one_line(str(meta['source']))}")
    lines.append("# units = m/s^2")
    lines.append(f"# fs = {record.fs:.17g}")
    lines.append(",".join(("time_s",) + record.axes))
    columns = np.column_stack([record.time] + [record.accelerations[a] for a in record.axes])
    fmt = ",".join(["%.9g"] * columns.shape[1])
    body = "\n".join(fmt % tuple(row) for row in columns.tolist())
    write_text_atomic(p, "\n".join(lines) + "\n" + body + "\n")
    return p


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


# ------------------------------------------------------------ helpers shared with other readers
# Public names of the pieces of the CSV reader that other readers of sampled text data (e.g.
# :mod:`platform_suspension.identification.test_data`) reuse.

#: A column label with a unit tag in brackets or parentheses: ``"force [kN]"``, ``"x (g)"``;
#: groups (label, tag).
UNIT_TAG = _TAG
#: A ``# key = value`` (or ``# key: value``) comment line; groups (key, value).
COMMENT_KEY_VALUE = _COMMENT_KV


def split_fields(line: str, delimiter: str | None) -> list[str]:
    """Fields of one text line, stripped (`delimiter` None: split on whitespace)."""
    return _split(line, delimiter)


def is_number(text: str) -> bool:
    """True when `text` parses as a float."""
    return _is_number(text)


def printed_resolution(tokens, values: np.ndarray) -> np.ndarray:
    """Spacing of the last printed digit of each number of a column (see the CSV reader).

    `tokens` are the printed numbers (strings or bytes, any sequence).
    """
    arr = np.asarray(tokens)
    if arr.dtype.kind == "U":
        arr = np.char.encode(arr, "ascii")
    return _printed_resolution(arr.astype("S"), values)


def rate_from_time(time: np.ndarray, allowance, name: str, locate) -> tuple[float, float]:
    """Sampling rate from uniform, increasing time stamps, and its uncertainty [1/s].

    Parameters
    ----------
    time : numpy.ndarray
        Time stamps [s].
    allowance : float or numpy.ndarray
        Rounding allowance of each stamp [s] (half its printed resolution).
    name : str
        File name for messages.
    locate : callable
        ``locate(i)`` -> text saying where sample i is in the file (``"line 12, column 't'"``).

    Raises
    ------
    InputError
        Non-finite, repeated, decreasing or non-uniform time stamps.
    """
    return _rate_from_time(time, allowance, name, locate)
