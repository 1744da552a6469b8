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

__all__ = ["check_highpass", "check_window_options", "highpass_option", "interval_option", "load_record_from_options",
           "parse_intervals", "record_options", "resolve_window", "window_options"]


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


def window_options(command=None, *, record_default: bool = False):
    """Decorator adding ``--start`` and ``--duration`` [s] (keyword arguments start, duration).

    With ``record_default=True`` (``@window_options(record_default=True)``) both default to
    None: the command then takes the record's default window
    (:func:`platform_suspension.excitation.default_window`, the study's 10 s / 20 s on the
    embedded record) or its study's.
    """
    if command is None:
        return lambda f: window_options(f, record_default=record_default)
    if record_default:
        duration_help = ("Length of the window [s]; default the study's T on the embedded record, all of a "
                         "record file but 4 s at each end (the integration's edges).")
        start_help = ("Start of the window [s from the record's first sample]; default the study's (10 s) on "
                      "the embedded record, 4 s into a record file.")
    else:
        duration_help = "Length of the window to use [s] (default: to the end of the record)."
        start_help = "Start of the window to use [s from the record's first sample]."
    command = click.option("--duration", type=float, default=None, metavar="S", help=duration_help)(command)
    command = click.option("--start", type=float, default=None if record_default else 0.0,
                           show_default=not record_default, metavar="S", help=start_help)(command)
    return command


def highpass_option(command):
    """Decorator adding ``--highpass HZ`` (keyword argument highpass; None: the study's or the record's)."""
    return click.option(
        "--highpass", type=float, default=None, metavar="HZ",
        help="Cut-off [Hz] of the band removed from the record before integration to displacement "
             "(default: a study file's [excitation].highpass_hz, else 1 on the embedded record, the paper's, "
             "and 0 on a record file: only its mean and linear trend removed).",
    )(command)


def check_highpass(highpass: float | None) -> None:
    """One-line error for a negative, non-finite or too high --highpass."""
    if highpass is None:
        return
    if not (math.isfinite(highpass) and 0 <= highpass < 20.0):
        raise InputError(f"--highpass must be a cut-off in Hz, >= 0 and below 20, got {highpass:g}; "
                         "use e.g. --highpass 1 (the study's)")


def resolve_window(record, start: float | None, duration: float | None,
                   default: tuple[float, float] | None = None) -> tuple[float, float]:
    """The window (start, duration) [s] from --start / --duration and a default window.

    `default` is ``(start, duration)``; None: :func:`platform_suspension.excitation.default_window`.
    With --start alone the window runs to the default window's end (at least one sample).
    """
    from ..excitation import default_window

    check_window_options(0.0 if start is None else start, duration)
    d_start, d_duration = default_window(record) if default is None else default
    s = d_start if start is None else float(start)
    if duration is not None:
        return s, float(duration)
    end = d_start + d_duration
    if end - s < 2.0 / record.fs:
        end = record.n_samples / record.fs
    if end - s < 2.0 / record.fs:
        raise InputError(f"--start {s:g} s is at or past the end of the record ({record.n_samples / record.fs:g} s); "
                         "give an earlier start")
    return s, end - s


def interval_option(command):
    """Decorator adding ``--interval SUSPENSION.VARIABLE=LO:HI`` (repeatable; keyword argument intervals)."""
    return click.option(
        "--interval", "intervals", multiple=True, metavar="SUSPENSION.VARIABLE=LO:HI",
        help="Search interval of a design variable in every direction, e.g. --interval passive.k=2000:8000 "
             "(repeat for more).",
    )(command)


def parse_intervals(items) -> dict:
    """``{(suspension, variable): (lo, hi)}`` from --interval values; one-line errors."""
    out = {}
    for item in items:
        key, sep, text = item.partition("=")
        suspension, dot, variable = key.strip().partition(".")
        lo_text, colon, hi_text = text.partition(":")
        if not (sep and dot and colon and suspension and variable):
            raise InputError(f"--interval {item!r} is not SUSPENSION.VARIABLE=LO:HI; write e.g. "
                             "--interval passive.k=2000:8000")
        try:
            lo, hi = float(lo_text), float(hi_text)
        except ValueError:
            raise InputError(f"--interval {item!r}: {lo_text!r}:{hi_text!r} are not two numbers; write e.g. "
                             "--interval passive.k=2000:8000") from None
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo >= hi:
            raise InputError(f"--interval {item!r}: give finite bounds with LO < HI, e.g. "
                             f"--interval {suspension}.{variable}=2000:8000")
        if (suspension, variable) in out:
            raise InputError(f"--interval {suspension}.{variable} is given twice; give each interval once")
        out[(suspension, variable)] = (lo, hi)
    return out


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
        RECORD argument; None for the embedded excavator-cabin record; an ISO 7096 class
        name ("EM6", no such file) for its synthetic vertical record (60 s, 200 samples/s,
        seed 1).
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
    check_record_path(path)
    if not path.exists():  # an ISO 7096 class's name
        rec = excitation.load(path, fs=fs, units=units, columns=columns)
        return rec, rec.name
    return excitation.load(path, fs=fs, units=units, columns=columns), str(path)


def check_record_path(path: Path | None) -> None:
    """A RECORD argument that is neither a file nor an ISO 7096 class's name: its one-line error,
    which a command gives before it loads the models (seconds)."""
    from ..excitation import is_iso7096_class_name

    if path is None:
        return
    if not path.exists():
        if is_iso7096_class_name(str(path)) and len(path.parts) == 1:
            return
        raise InputError(f"record file {str(path)!r} does not exist; check the path")
    if not path.is_file():
        raise InputError(f"record {str(path)!r} is not a file; give the path of a record file")
