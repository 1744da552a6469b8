"""`platform-suspension study`: write a commented study file, run a study file."""

from __future__ import annotations

from pathlib import Path

import click

from .options import highpass_option, interval_option, parse_intervals, record_options, window_options
from .outputs import check_options, run_and_report


@click.group(name="study")
def study() -> None:
    """Studies as files: `init` writes a commented template of your machine, `run` runs one.

    A study file names the platform, the masses, the record, and for each suspension and
    direction the model and the search interval of each design variable; `run` optimises
    every case (Eq. 27), prints the tables and writes the same outputs as `reproduce`.
    """


@study.command(name="init")
@click.argument("file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--force", is_flag=True, help="Overwrite FILE if it exists.")
def init(file: Path, force: bool) -> None:
    """Write a commented study template to FILE (a .toml file)."""
    from ..study import write_template

    path = write_template(file, force=force)
    click.echo(f"wrote {path}; edit it, then run `platform-suspension study run {path}`")


@study.command(name="run")
@click.argument("file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--out", "out_dir", type=click.Path(path_type=Path), default=None,
              help="Folder for the JSON, the CSV of Table 1 and the figures (created if missing).")
@click.option("--json", "json_file", type=click.Path(path_type=Path), default=None,
              help="Also write the study's JSON document to FILE.")
@click.option("--seed", type=int, default=0, show_default=True,
              help="Optimiser seed; the same seed gives bit-identical results.")
@record_options
@window_options(record_default=True)
@highpass_option
@interval_option
@click.option("--no-figures", is_flag=True, help="Skip the figures (with --out).")
@click.option("--quiet", "-q", is_flag=True, help="No progress bars.")
def run(file: Path, out_dir, json_file, seed, fs, units, columns, start, duration, highpass, intervals, no_figures,
        quiet) -> None:
    """Run the study FILE: optimise its cases and print its tables.

    --start / --duration default to the file's window_start_s / integration_time_s, --highpass
    to its [excitation].highpass_hz; --fs / --units / --columns read its record file.
    """
    from ..study import load_study

    check_options(seed, json_file, out_dir)
    definition = load_study(file)
    run_and_report([definition], out_dir=out_dir, json_file=json_file, seed=seed, figures=not no_figures,
                   quiet=quiet, start=start, duration=duration, highpass=highpass,
                   intervals=parse_intervals(intervals),
                   record_options={"fs": fs, "units": units, "columns": columns})
