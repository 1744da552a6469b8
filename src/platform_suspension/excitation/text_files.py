"""Text records (CSV and other delimited text): a fast vectorised read, a precise checker.

The numeric body is read at the speed of :func:`numpy.loadtxt`; only a file that fails that
read is checked row by row, to name the line and column of its first problem
(:func:`read_csv_rows`). File format: :mod:`.loaders`.
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from .columns import FS_NAMES, Table, accel_factor, check_duplicates, classify_column, positive_rate, unknown_column

COMMENT_KEY_VALUE = re.compile(r"^#\s*([A-Za-z_][\w ]*?)\s*[=:]\s*(.*?)\s*$")
_FAST_CHUNK_ROWS = 1 << 18  # rows per block when analysing printed time stamps


@dataclass
class CsvLayout:
    """What the lines before the numbers say: stated rate and units, columns, delimiter."""

    fs: float | None
    units: str | None
    labels: list
    kinds: list
    delimiter: str | None
    data_line: int  # line number (1-based) from which data rows may start
    first_data: tuple | None = None  # (line number, text) of a header-less first data row


def read_csv(path: Path, columns=None) -> Table:
    """Read a text record: a fast vectorised read, the precise row checker when it fails.

    The fast path parses the numeric body with :func:`numpy.loadtxt`; if it fails for any
    reason (a non-numeric cell, a short row, bad bytes), the file is read again row by row to
    name the line and column of the first problem.
    """
    layout = csv_layout(path, columns)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data": reported below
            data = np.loadtxt(path, delimiter=layout.delimiter, comments="#", skiprows=layout.data_line - 1,
                              ndmin=2, dtype=float, encoding="utf-8-sig")
    except (ValueError, UnicodeDecodeError, OSError):
        data = None
    if data is None or data.shape[0] == 0 or data.shape[1] != len(layout.labels):
        return read_csv_rows(path, layout)

    time_col = next((j for j, k in enumerate(layout.kinds) if k[0] == "time"), None)
    line_cache: list = []

    def locate(label, i):
        if not line_cache:
            line_cache.append(_data_line_numbers(path, layout.data_line))
        return f"line {line_cache[0][i]}, column {label!r}"

    table = Table(axes={}, fs=layout.fs, units=layout.units, locate=locate)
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


def comment_setting(line: str, where: str, fs: float | None, units: str | None) -> tuple[float | None, str | None]:
    """The sampling rate and acceleration unit a ``# key = value`` comment line states.

    ``# fs = 400`` (also ``sampling_rate``, ``sample_rate``; an ``Hz`` suffix is allowed) and
    ``# units = g``; any other comment leaves `fs` and `units` as given. Checked: a bad rate or
    unit is an :class:`InputError` naming `where`.
    """
    m = COMMENT_KEY_VALUE.match(line)
    if m:
        key = m.group(1).strip().lower().replace(" ", "_")
        value = m.group(2)
        if key in FS_NAMES:
            fs = positive_rate(re.sub(r"(?i)\s*(hz|1/s|samples/s|sps)$", "", value), where)
        elif key in ("units", "unit", "acceleration_units"):
            accel_factor(value, where)
            units = value
    return fs, units


def csv_layout(path: Path, columns) -> CsvLayout:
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
                    fs_file, units_file = comment_setting(stripped, f"line {lineno} of {path.name!r}", fs_file,
                                                          units_file)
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
    fields = split_fields(stripped, delimiter)
    numeric = all(is_number(f) for f in fields)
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
        kind = classify_column(label)
        if kind is None:
            raise unknown_column(label, where)
        kinds.append(kind)
    check_duplicates(labels, kinds, where)
    return CsvLayout(fs_file, units_file, labels, kinds, delimiter, data_line,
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


def read_csv_rows(path: Path, layout: CsvLayout) -> Table:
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
            fs_file, units_file = comment_setting(stripped, f"line {lineno} of {path.name!r}", fs_file, units_file)
            continue
        rows.append((lineno, split_fields(stripped, layout.delimiter)))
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
    table = Table(axes={}, fs=fs_file, units=units_file,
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


def split_fields(line: str, delimiter: str | None) -> list[str]:
    return [cell.strip() for cell in (line.split(delimiter) if delimiter else line.split())]


def is_number(text: str) -> bool:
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


def printed_resolution(tokens, values: np.ndarray) -> np.ndarray:
    """Spacing of the last printed digit of each number of a column (see the CSV reader).

    `tokens` are the printed numbers (strings or bytes, any sequence).
    """
    arr = np.asarray(tokens)
    if arr.dtype.kind == "U":
        arr = np.char.encode(arr, "ascii")
    return _printed_resolution(arr.astype("S"), values)
