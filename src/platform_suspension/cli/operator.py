"""`platform-suspension operator`: the operator's working day with and without platform and seat."""

from __future__ import annotations

from pathlib import Path

import click

from .options import check_record_path, check_window_options, load_record_from_options, record_options, window_options


@click.command(name="operator")
@click.argument("record", required=False, type=click.Path(dir_okay=False, path_type=Path))
@record_options
@window_options(record_default=True)
@click.option("--platform-study", default="two-unit", show_default=True, metavar="FILE|NAME",
              help="A two-unit platform study (file or packaged name).")
@click.option("--platform-suspension", default="passive", show_default=True, metavar="NAME",
              help="The platform study's suspension to optimise and use in x and y.")
@click.option("--seat-study", default="seat", show_default=True, metavar="FILE|NAME",
              help="A seat study: a study of a platform file whose base moves in z (file or packaged name).")
@click.option("--seat-suspension", default="passive", show_default=True, metavar="NAME",
              help="The seat study's suspension to optimise and use in z.")
@click.option("--exposure-hours", type=float, default=8.0, show_default=True, metavar="H",
              help="Daily exposure [h], more than 0 and at most 24.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of both optimisations.")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), default=None, metavar="FILE",
              help="Also write the results to FILE as JSON.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), default=None, metavar="DIR",
              help="Write the JSON and the figure (operator.json, operator.png) to DIR (created).")
def operator(record, fs, units, columns, start, duration, platform_study, platform_suspension, seat_study,
             seat_suspension, exposure_hours, seed, json_path, out_dir) -> None:
    """The operator's seat pan on RECORD (default the embedded cabin record, x, y, z) in four
    configurations: rigid (the floor), platform (x, y through the platform study's optimum),
    seat (z through the seat study's optimum) and platform+seat; per configuration a_w per axis,
    the vibration total value and comfort class, the health value and its caution zone, and for
    the working day A(8), its axis, the hours to the action and limit values and the daily VDV.

    Each study's suspension is optimised on the record as the study defines it; the four
    configurations are then simulated on the record with only its mean and linear trend removed
    (no band removal) over the platform study's window (--start / --duration override it).
    """
    from .._io import check_output_path, check_shared_dir, make_shared_dir, write_json_atomic
    from ..iso2631 import working_day_exposure
    from ..study import load_study

    check_window_options(0.0 if start is None else start, duration)
    working_day_exposure({"x": 0.0}, exposure_hours)
    if json_path is not None:
        check_output_path(json_path)
    if out_dir is not None:
        check_shared_dir(out_dir)
    check_record_path(record)
    pstudy = load_study(platform_study)
    sstudy = load_study(seat_study)
    # The rest loads the compiled models (seconds): after the inputs are checked.
    from ..report import with_provenance
    from ..report.figures import save_figure
    from ..report.operator import operator_table, plot_operator
    from ..report.tables import stdout_console
    from ..study.operator import operator_exposure

    rec, label = load_record_from_options(record, fs, units, columns)
    result = operator_exposure(rec, pstudy, platform_suspension, sstudy, seat_suspension, exposure_h=exposure_hours,
                               start_s=start, duration_s=duration, seed=seed)
    doc = with_provenance({"record": label, **result.to_dict()}, record=rec)
    written = []
    if json_path is not None:
        write_json_atomic(json_path, doc)
        written.append(json_path)
    if out_dir is not None:
        make_shared_dir(out_dir)
        if json_path is None:
            write_json_atomic(out_dir / "operator.json", doc)
            written.append(out_dir / "operator.json")
        written.append(save_figure(plot_operator(result), out_dir / "operator.png"))
    console = stdout_console(highlight=False, soft_wrap=True)
    for c in result.platform:
        console.print(f"platform {c.direction}: {c.suspension} ({c.model}) "
                      + ", ".join(f"{k} = {v:.4g}" for k, v in c.parameters.items()), markup=False)
    console.print(f"seat: {result.seat.suspension} ({result.seat.model}) "
                  + ", ".join(f"{k} = {v:.4g}" for k, v in result.seat.parameters.items()), markup=False)
    console.print(operator_table(result), soft_wrap=False)
    for path in written:
        console.print(f"wrote {path}", markup=False)
