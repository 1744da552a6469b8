"""`platform-suspension excitation`: inspect and export excitation records."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import click
import numpy as np

from ..errors import InputError
from .options import check_window_options, load_record_from_options, record_options, window_options

_DEFAULT_SEED = 1320  # = excitation.DEFAULT_SEED (checked by the tests); literal so --help imports no model
# = excitation.iso7096.NAMED_RECORD_* (checked by the tests): the record a class name stands for.
_SYNTHETIC_DURATION_S, _SYNTHETIC_FS, _SYNTHETIC_SEED = 60.0, 200.0, 1


@click.group(name="excitation")
def excitation() -> None:
    """Inspect and export excitation records (measured files, the embedded default, ISO 7096 inputs)."""


@excitation.command(name="export")
@click.argument("file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--seed", type=int, default=_DEFAULT_SEED, show_default=True,
              help="Seed of the synthetic record.")
@click.option("--duration", type=float, default=162.0, show_default=True, metavar="S",
              help="Record length [s].")
@click.option("--fs", type=float, default=400.0, show_default=True, metavar="FS",
              help="Sampling rate [samples/s].")
def export(file: Path, seed: int, duration: float, fs: float) -> None:
    """Write the embedded synthetic excavator-cabin record to FILE.csv.

    The CSV (header time_s,x,y,z; accelerations in m/s^2) is what `excitation info`,
    `evaluate` and the loader read back.
    """
    from ..excitation import excavator_cabin, export_csv

    if seed < 0:
        raise InputError(f"--seed must be a non-negative integer, got {seed}")
    _check_positive(duration, "--duration", "seconds")
    _check_positive(fs, "--fs", "samples per second")
    from .._io import check_output_path

    if file.suffix.lower() != ".csv":
        raise InputError(f"FILE must end in .csv, got {str(file)!r}; choose a .csv name")
    check_output_path(file)
    record = excavator_cabin(seed, duration_s=duration, fs=fs)
    export_csv(record, file)
    click.echo(
        f"wrote {file}: {record.name}, {record.n_samples} samples at {record.fs:g} samples/s "
        f"({record.duration_s:g} s), axes {', '.join(record.axes)}, m/s^2, "
        f"parameters {record.metadata['status']}"
    )


@excitation.command(name="synthetic")
@click.option("--class", "class_name", required=True, metavar="EM1..EM9",
              help="ISO 7096 input spectral class of the earth-moving machine, EM1 ... EM9.")
@click.option("--duration", type=float, default=_SYNTHETIC_DURATION_S, show_default=True, metavar="S",
              help="Record length [s], including the two 0.5 s tapers.")
@click.option("--fs", type=float, default=_SYNTHETIC_FS, show_default=True, metavar="FS",
              help="Sampling rate [samples/s], at least 100.")
@click.option("--seed", type=int, default=_SYNTHETIC_SEED, show_default=True, help="Seed of the noise.")
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path), metavar="FILE",
              help="CSV file to write (time_s,z; m/s^2).")
def synthetic(class_name: str, duration: float, fs: float, seed: int, out: Path) -> None:
    """Write a seeded synthetic vertical ISO 7096 seat-test input record to FILE.csv.

    Gaussian white noise shaped to the class's acceleration PSD G0 |H_HP H_LP|^2 and
    band-limited over its band, scaled to the RMS of that PSD, with 0.5 s cosine tapers
    (EN ISO 7096:2000). The CSV (header time_s,z; m/s^2) is what `evaluate` and the loader
    read; the defaults give the record that the bare name (e.g. EM6) stands for where a
    record file is accepted.
    """
    from .._io import check_output_path
    from ..excitation import export_csv, iso7096_class, iso7096_record

    spectral_class = iso7096_class(class_name)  # an unknown class: one line listing the valid ones
    if seed < 0:
        raise InputError(f"--seed must be a non-negative integer, got {seed}")
    _check_positive(duration, "--duration", "seconds")
    _check_positive(fs, "--fs", "samples per second")
    if out.suffix.lower() != ".csv":
        raise InputError(f"--out must end in .csv, got {str(out)!r}; choose a .csv name")
    check_output_path(out)
    record = iso7096_record(spectral_class.name, duration, fs, seed)
    rms = math.sqrt(float(np.mean(record.accelerations["z"] ** 2)))
    lower, upper = spectral_class.band_hz
    export_csv(record, out)
    click.echo(
        f"wrote {out}: {record.name}, {record.n_samples} samples at {record.fs:g} samples/s "
        f"({record.duration_s:g} s), axis z, m/s^2; band {lower:g}-{upper:g} Hz, RMS {rms:.3f} m/s^2 with the "
        f"tapers ({record.metadata['rms_m_s2']:.3f} without; stated for the class {spectral_class.stated_rms_m_s2:g})"
    )


@excitation.command(name="info")
@click.argument("record", required=False, type=click.Path(dir_okay=False, path_type=Path))
@record_options
@window_options
def info(record: Path | None, fs: float | None, units: str | None, columns: str | None,
         start: float, duration: float | None) -> None:
    """Sampling rate, duration and per-axis levels of RECORD (default: the embedded record).

    Per axis, over the window (default the whole record): mean and RMS of the acceleration
    as recorded, and RMS and peak of the displacement obtained by double integration of the
    whole record with the 0-1 Hz band removed (the platform's excitation). Also the default
    simulation window of the record.
    """
    from rich import box
    from rich.markup import escape
    from rich.table import Table
    from rich.text import Text

    from ..excitation import default_window
    from ..excitation.integration import DEFAULT_HIGHPASS_HZ
    from ..report.tables import stdout_console

    check_window_options(start, duration)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rec, label = load_record_from_options(record, fs, units, columns)
        w_start = start
        # The displacement shown: with the paper's band removed where the record removes none (a
        # record file's displacement is otherwise its lowest frequencies' drift, tram rides and all).
        shown_hz = rec.highpass_hz if rec.highpass_hz > 0 else DEFAULT_HIGHPASS_HZ
        w_duration = rec.axis(rec.axes[0], shown_hz).window(start, duration).duration_s  # checks the window
        motions = {axis: rec.axis(axis, shown_hz).window(w_start, w_duration) for axis in rec.axes}
    notes = [str(w.message) for w in caught if issubclass(w.category, (UserWarning, RuntimeWarning))]

    console = stdout_console(highlight=False, soft_wrap=True)
    console.print(
        f"[bold]{escape(label)}[/bold]: {rec.fs:g} samples/s, {rec.duration_s:g} s "
        f"({rec.n_samples} samples), axes {', '.join(rec.axes)}"
    )
    d_start, d_duration = default_window(rec)
    console.print(f"window shown: {w_start:g}-{w_start + w_duration:g} s ({w_duration:g} s); default simulation "
                  f"window of this record: {d_start:g}-{d_start + d_duration:g} s ({d_duration:g} s)", markup=False)
    if "model" in rec.metadata:
        console.print(f"synthetic model {escape(str(rec.metadata['model']))}, seed {rec.metadata.get('seed')}, "
                      f"parameters {escape(str(rec.metadata.get('status', '')))}")
    table = Table(box=box.SIMPLE_HEAD, pad_edge=False,
                  title=f"Per axis (displacement shown with 0-{shown_hz:g} Hz removed)")
    table.add_column("axis", no_wrap=True)
    # Plain Text: units in square brackets would otherwise be read as console markup.
    table.add_column(Text("raw RMS\n[m/s^2]"), justify="right", no_wrap=True)
    table.add_column(Text("raw peak\n[m/s^2]"), justify="right", no_wrap=True)
    table.add_column(Text("displacement\nRMS [mm]"), justify="right", no_wrap=True)
    table.add_column(Text("displacement\npeak [mm]"), justify="right", no_wrap=True)
    table.add_column(Text("raw mean\n[m/s^2]"), justify="right", no_wrap=True)
    for axis in rec.axes:
        motion = motions[axis]
        raw = motion.raw_acceleration
        disp = motion.displacement
        table.add_row(
            axis,
            f"{math.sqrt(float(np.mean(raw ** 2))):.4f}",
            f"{float(np.max(np.abs(raw))):.4f}",
            f"{1e3 * math.sqrt(float(np.mean(disp ** 2))):.3f}",
            f"{1e3 * float(np.max(np.abs(disp))):.3f}",
            f"{float(np.mean(raw)):.4f}",
        )
    console.print(table, soft_wrap=False)
    for note in dict.fromkeys(" ".join(n.split()) for n in notes):
        console.print(f"note: {escape(note)}")


def _check_positive(value: float, option: str, unit: str) -> None:
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"{option} must be a positive number of {unit}, got {value:g}")
