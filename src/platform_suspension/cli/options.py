"""Reusable command-line options for commands that read a vibration record.

``@record_options`` adds ``--fs``, ``--units`` and ``--columns``; ``@window_options`` adds
``--start`` and ``--duration``. :func:`load_record_from_options` turns the first three and a
RECORD argument into a :class:`~platform_suspension.excitation.Record` (or the embedded
default record when RECORD is not given), with the same one-line messages in every command.
"""

from __future__ import annotations

import math
from pathlib import Path

import click

from ..errors import InputError

__all__ = ["load_record_from_options", "record_options", "window_options", "check_window_options"]


def record_options(command):
    """Decorator adding ``--fs``, ``--units`` and ``--columns`` (keyword arguments fs, units, columns)."""
    command = click.option(
        "--columns", default=None, metavar="NAMES",
        help="Column names of a record file without a header row, in file order, e.g. x,y,z or t,x,y,z.",
    )(command)
    command = click.option(
        "--units", default=None, metavar="UNIT",
        help="Acceleration unit of columns without a unit tag: m/s^2 (default), g, mg, mm/s^2 or cm/s^2.",
    )(command)
    command = click.option(
        "--fs", type=float, default=None, metavar="FS",
        help="Sampling rate [samples/s] of a record file that has no time column.",
    )(command)
    return command


def window_options(command):
    """Decorator adding ``--start`` and ``--duration`` [s] (keyword arguments start, duration)."""
    command = click.option(
        "--duration", type=float, default=None, metavar="S",
        help="Length of the window to use [s] (default: to the end of the record).",
    )(command)
    command = click.option(
        "--start", type=float, default=0.0, show_default=True, metavar="S",
        help="Start of the window to use [s from the record's first sample].",
    )(command)
    return command


def check_window_options(start: float, duration: float | None) -> None:
    """One-line errors for a negative --start or a non-positive --duration."""
    if not (math.isfinite(start) and start >= 0):
        raise InputError(f"--start must be a number of seconds >= 0, got {start:g}")
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise InputError(f"--duration must be a positive number of seconds, got {duration:g}")


def load_record_from_options(path: Path | None, fs: float | None = None, units: str | None = None,
                             columns: str | None = None):
    """The record named on the command line, and the label to show for it.

    Parameters
    ----------
    path : pathlib.Path or None
        RECORD argument; None for the embedded excavator-cabin record.
    fs : float, optional
        ``--fs`` [samples/s].
    units : str, optional
        ``--units``.
    columns : str, optional
        ``--columns``.

    Returns
    -------
    tuple
        ``(record, label)``.

    Raises
    ------
    InputError
        A bad option value, an option given without RECORD, a missing file, or whatever
        :func:`platform_suspension.excitation.load` refuses.
    """
    from .. import excitation

    if fs is not None and not (math.isfinite(fs) and fs > 0):
        raise InputError(f"--fs must be a positive sampling rate in samples per second, got {fs:g}")
    if path is None:
        given = [name for name, value in (("--fs", fs), ("--units", units), ("--columns", columns)) if value is not None]
        if given:
            raise InputError(
                f"{' and '.join(given)} {'applies' if len(given) == 1 else 'apply'} to a record file"
                f"{' without a time column' if given == ['--fs'] else ''}; give RECORD, or drop "
                f"{'it' if len(given) == 1 else 'them'} to use the embedded record"
            )
        rec = excitation.excavator_cabin()
        return rec, getattr(rec, "name", "embedded excavator-cabin record")
    if not path.exists():
        raise InputError(f"record file {str(path)!r} does not exist; check the path")
    if not path.is_file():
        raise InputError(f"record {str(path)!r} is not a file; give the path of a record file")
    return excitation.load(path, fs=fs, units=units, columns=columns), str(path)
