"""`platform-suspension fleet`: many records through one design, or one design for many records."""

from __future__ import annotations

from pathlib import Path

import click

from ..errors import InputError
from .options import record_options
from .tradeoff_options import interval_option, parse_intervals, parse_params, scheduler_option


def check_outputs(json_path, out_dir) -> None:
    from .._io import check_output_dir, check_output_path

    if json_path is not None:
        check_output_path(json_path, ".json")
    if out_dir is not None:
        check_output_dir(out_dir)


def window_args(start, duration) -> None:
    import math

    if start is not None and not (math.isfinite(start) and start >= 0):
        raise InputError(f"--start must be a number of seconds >= 0, got {start:g}")
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise InputError(f"--duration must be a positive number of seconds, got {duration:g}")


def print_skipped(console, skipped) -> None:
    from rich.markup import escape

    for name, error in skipped:
        console.print(f"skipped {escape(name)}: {escape(error)}")


def print_warnings(console, warnings) -> None:
    from rich.markup import escape

    for text in warnings:
        console.print(f"warning: {escape(text)}")


@click.group(name="fleet")
def fleet() -> None:
    """Many records: evaluate one design on each, or find one design for all."""


def common(command):
    command = click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), default=None,
                           metavar="DIR", help="Write the JSON, a CSV of the rows and a figure into DIR.")(command)
    command = click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
                           metavar="FILE", help="Write the results as JSON.")(command)
    command = scheduler_option(command)
    command = click.option("--strict", is_flag=True, help="Stop at the first bad record (exit 2) instead of skipping it.")(command)
    command = click.option("--duration", type=float, default=None, metavar="S",
                           help="Window length [s]; default per record (all of it less 4 s at each end).")(command)
    command = click.option("--start", type=float, default=None, metavar="S", help="Window start [s]; default per record.")(command)
    command = click.option("--highpass", "highpass_hz", type=float, default=None, metavar="HZ",
                           help="Cut-off of the integration's high-pass [Hz]; default the record's (1 Hz).")(command)
    command = record_options(command)
    command = click.option("--study", "study_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
                           metavar="FILE.toml", help="Study file giving masses and models (default the paper's).")(command)
    command = click.option("--suspension", required=True, metavar="NAME",
                           help="Suspension of the study: passive, skyhook or mr (or a study file's own).")(command)
    return click.argument("source", metavar="DIR|GLOB")(command)


def progress_bar(label):
    from ..report.progress import StepBar

    return StepBar(label)


@fleet.command(name="evaluate")
@common
@click.option("--param", "params", multiple=True, metavar="NAME=VALUE",
              help="Design parameter (repeat): passive k, c; skyhook k, c_sky; mr k, command. SI units.")
@click.option("--direction", type=click.Choice(["x", "y", "both"]), default="x", show_default=True)
def evaluate(source, suspension, study_path, fs, units, columns, highpass_hz, start, duration, strict,
             scheduler, json_path, out_dir, params, direction) -> None:
    """Every record of DIR (or matching GLOB) through one design.

    Per record and direction: the platform's a_w and RMS travel, and the floor's a_w over the
    same window after the same high-pass (the rigid-mount reference); a warning where the
    high-pass removed a large share of the floor's weighted vibration. --out DIR holds
    fleet.json, fleet.csv and fleet.png.
    """
    from ..excitation.loaders import record_files

    check_outputs(json_path, out_dir)
    window_args(start, duration)
    values = parse_params(params)
    files = record_files(source)  # a wrong folder is told before the models load

    from rich.markup import escape
    from rich.table import Table

    from .._io import atomic_dir, write_json_atomic, write_text_atomic
    from ..report import with_provenance
    from ..report.tables import stdout_console
    from ..report.tradeoff import fleet_summary_rows, plot_fleet
    from ..study import load_study
    from ..study.fleet import evaluate_fleet
    from ..study.scheduler import make_scheduler

    study = load_study(study_path)
    directions = ("x", "y") if direction == "both" else (direction,)
    with make_scheduler(scheduler) as sched, progress_bar("records") as bar:
        result = evaluate_fleet(files, suspension, values, study=study, directions=directions, fs=fs, units=units,
                                columns=columns, highpass_hz=highpass_hz, start_s=start, duration_s=duration,
                                strict=strict, scheduler=sched, progress=bar)
    console = stdout_console(highlight=False, soft_wrap=True)
    design = ", ".join(f"{k} = {v:g}" for k, v in values.items())
    console.print(f"{suspension} ({design}): {len({r.record for r in result.rows})} of {len(files)} records evaluated", markup=False)
    print_skipped(console, result.skipped)
    if result.rows:
        table = Table(show_header=True, header_style="bold")
        for col in ("direction", "statistic", "a_w [m/s^2]", "travel [mm]", "floor a_w [m/s^2]"):
            table.add_column(escape(col), justify="left" if col in ("direction", "statistic") else "right")
        for row in fleet_summary_rows(result.summary()):
            table.add_row(*row)
        console.print(table, soft_wrap=False)
    print_warnings(console, result.warnings)
    data = with_provenance(result.to_dict(), study=study, records=result.sources)
    if json_path is not None:
        write_json_atomic(json_path, data)
        console.print(f"wrote {json_path}", markup=False)
    if out_dir is not None:
        from ..report.figures import save_figure

        with atomic_dir(out_dir) as tmp:
            write_json_atomic(tmp / "fleet.json", data)
            write_text_atomic(tmp / "fleet.csv", rows_csv(data["rows"]))
            if result.rows:
                save_figure(plot_fleet(result), tmp / "fleet.png")
        console.print(f"wrote {out_dir}", markup=False)


def rows_csv(rows) -> str:
    from ..study.fleet import ROW_KEYS

    lines = [",".join(ROW_KEYS)]
    for r in rows:
        lines.append(",".join(str(r[k]) if isinstance(r[k], str) else repr(float(r[k])) for k in ROW_KEYS))
    return "\n".join(lines) + "\n"


@fleet.command(name="optimise")
@common
@click.option("--direction", type=click.Choice(["x", "y"]), required=True)
@click.option("--aggregate", "aggregate_by", type=click.Choice(["mean", "max", "p95"]), default="mean",
              show_default=True, help="How the records' f_acc and f_disp are combined before Eq. 27.")
@interval_option
@click.option("--seed", type=int, default=0, show_default=True)
def optimise(source, suspension, study_path, fs, units, columns, highpass_hz, start, duration, strict,
             scheduler, json_path, out_dir, direction, aggregate_by, intervals, seed) -> None:
    """One design for every record of DIR (or GLOB): Eq. 27 on the fleet's aggregated metrics.

    Prints and writes each record's a_w and travel at the optimum beside the floor's a_w, flags
    design variables whose optimum lies on a bound of the search interval (``at_bound``: the
    interval, not the trade-off, decided them) and records whose high-pass removed a large
    share of the floor's weighted vibration. --out DIR holds fleet_optimum.json, .csv and .png
    (the records' a_w, the floor's and the travel at the optimum).
    """
    from ..excitation.loaders import record_files

    check_outputs(json_path, out_dir)
    window_args(start, duration)
    bounds = parse_intervals(intervals)
    files = record_files(source)  # a wrong folder is told before the models load

    from rich.markup import escape
    from rich.table import Table

    from .._io import atomic_dir, write_json_atomic, write_text_atomic
    from ..report import ProgressBars, with_provenance
    from ..report.figures import save_figure
    from ..report.tables import stdout_console
    from ..report.tradeoff import plot_fleet
    from ..study import load_study
    from ..study.fleet import optimise_fleet
    from ..study.scheduler import make_scheduler

    study = load_study(study_path)
    with make_scheduler(scheduler) as sched:
        result = optimise_fleet(files, suspension, direction, study=study, aggregate_by=aggregate_by,
                                intervals=bounds or None, fs=fs, units=units, columns=columns,
                                highpass_hz=highpass_hz, start_s=start, duration_s=duration, strict=strict,
                                seed=seed, scheduler=sched, progress=ProgressBars())
    data = with_provenance(result.to_dict(), study=study, records=result.sources)
    console = stdout_console(highlight=False, soft_wrap=True)
    design = ", ".join(f"{k} = {v:.6g}" for k, v in result.parameters.items())
    console.print(f"{suspension} {direction}, Eq. 27 on the {aggregate_by} of {len(result.rows)} records: {design}", markup=False)
    print_skipped(console, result.skipped)
    table = Table(show_header=True, header_style="bold")
    for col in ("record", "a_w [m/s^2]", "travel [mm]", "floor a_w [m/s^2]"):
        table.add_column(escape(col), justify="left" if col == "record" else "right")
    for r in result.rows:
        table.add_row(r.record, f"{r.weighted_rms_acceleration_m_s2:.4f}", f"{1e3 * r.rms_relative_displacement_m:.3f}",
                      f"{r.floor_weighted_rms_acceleration_m_s2:.4f}")
    agg = data["aggregated"]
    table.add_row(f"[bold]{aggregate_by}[/bold]", f"{agg['weighted_rms_acceleration_m_s2']:.4f}",
                  f"{1e3 * agg['rms_relative_displacement_m']:.3f}", "")
    console.print(table, soft_wrap=False)
    print_warnings(console, result.warnings)
    if json_path is not None:
        write_json_atomic(json_path, data)
        console.print(f"wrote {json_path}", markup=False)
    if out_dir is not None:
        with atomic_dir(out_dir) as tmp:
            write_json_atomic(tmp / "fleet_optimum.json", data)
            write_text_atomic(tmp / "fleet_optimum.csv", rows_csv(data["rows"]))
            save_figure(plot_fleet(result, title=f"{len(result.rows)} records, the {suspension} {direction} design "
                                                 f"Eq. 27 finds for their {aggregate_by}"),
                        tmp / "fleet_optimum.png")
        console.print(f"wrote {out_dir}", markup=False)
