"""`platform-suspension pareto`: the trade-off between travel and comfort (NSGA-II fronts)."""

from __future__ import annotations

from pathlib import Path

import click

from ..errors import InputError
from .options import check_highpass, highpass_option, load_record_from_options, record_options, window_options
from .tradeoff_options import interval_option, parse_intervals, scheduler_option


@click.command(name="pareto")
@click.option("--suspension", required=True, metavar="NAME",
              help="Suspension of the study (the packaged one's: passive, skyhook, mr); all: every one the study "
                   "has in the direction, on one figure, each with its Eq. 27 optimum.")
@click.option("--direction", type=click.Choice(["x", "y"]), default=None,
              help="Platform unit of a two-unit study (required there); a plate study's front is over x and y "
                   "together, so it takes none.")
@click.option("--study", "study_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
              metavar="FILE.toml", help="Study file, or a packaged study's name (two-unit, plate-3dof); default "
                                        "the paper's two-unit study.")
@click.option("--excitation", type=click.Path(dir_okay=False, path_type=Path), default=None, metavar="RECORD",
              help="Acceleration record; default the study's.")
@record_options
@window_options(record_default=True)
@highpass_option
@interval_option
@click.option("--population", type=int, default=40, show_default=True, help="NSGA-II population.")
@click.option("--generations", type=int, default=40, show_default=True, help="NSGA-II generations.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed (same seed, same front).")
@scheduler_option
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
              metavar="FILE", help="Write the front(s) as JSON.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), default=None, metavar="DIR",
              help="Write the JSON and the figure (fronts with the Eq. 27 optima) into DIR.")
def pareto(suspension, direction, study_path, excitation, fs, units, columns, start, duration, highpass, intervals,
           population, generations, seed, scheduler, json_path, out_dir) -> None:
    """Non-dominated designs in (travel, comfort): the two objectives Eq. 27 weighs.

    Two-unit study: per direction, (RMS relative displacement, weighted RMS acceleration a_w);
    plate study: over x and y together, (RMS resultant travel, vibration total value a_V). The
    front is found by NSGA-II on the compiled batch simulation over the window (the study's on
    its own record, all of an --excitation file but 4 s at each end, unless --start / --duration
    say otherwise) after the high-pass (--highpass, default the study's); its hypervolume
    (pymoo's indicator) is given up to the reference point printed with it.
    """
    from .._io import atomic_dir, check_output_dir, check_output_path, write_json_atomic
    from ..study import load_study

    if json_path is not None:
        check_output_path(json_path, ".json")
    if out_dir is not None:
        check_output_dir(out_dir)
    check_highpass(highpass)
    bounds = parse_intervals(intervals)
    study = load_study(study_path)
    # The rest loads the compiled models and the optimisers (seconds): after the study is read.
    from rich.markup import escape
    from rich.table import Table

    from ..excitation import removal_note
    from ..study.platforms import FilePlatform
    from ..report import with_provenance
    from ..report.tables import stdout_console
    from ..report.tradeoff import FrontBars
    from ..study import load_excitation, with_highpass
    from ..study.pareto import check_scheduler, front_cases, pareto_case
    from ..study.scheduler import make_scheduler
    from .outputs import prepare

    if suspension == "all":
        names = tuple(dict.fromkeys(c.suspension for c in study.cases if direction in (None, c.direction)))
        if not names:
            raise InputError(f"the study has no suspension in direction {direction!r}; it has "
                             + ", ".join(c.label for c in study.cases))
    else:
        names = (suspension,)
    for name in names:
        front_cases(study, name, direction)  # a one-line error before any front is computed
    check_scheduler(study, scheduler in (None, "local"))  # before a cluster starts
    if excitation is None:
        given = [n for n, v in (("--fs", fs), ("--units", units), ("--columns", columns)) if v is not None]
        if given:
            raise InputError(f"{given[0]} applies to a record file; give --excitation RECORD or drop it")
        record, label = None, "the study's record"
    else:
        record, label = load_record_from_options(excitation, fs, units, columns)
    # The window and high-pass as `reproduce` takes them: the study's on its own record.
    study, record = prepare(study, record, start=start, duration=duration, highpass=highpass)
    record = load_excitation(study) if record is None else with_highpass(record, study.highpass_for(record))
    with_paper = study.packaged and excitation is None and study.excitation.is_default and not study.overrides
    fronts = {}
    with make_scheduler(scheduler) as sched:
        for name in names:
            fronts[name] = pareto_case(study, name, direction, record, intervals=bounds or None,
                                       population_size=population, generations=generations, seed=seed,
                                       scheduler=sched, progress=FrontBars(),
                                       with_optimum=out_dir is not None or suspension == "all",
                                       with_paper=with_paper)
    data = (fronts[names[0]].to_dict() if len(names) == 1
            else {"direction": direction, "fronts": {n: f.to_dict() for n, f in fronts.items()}})
    data = with_provenance(data, study=study, record=record)
    if direction is not None:
        where = f"direction {direction}"
    elif isinstance(study.platform, FilePlatform):
        where = f"direction {study.platform.directions[0]} (output {study.platform.output!r} of {study.platform.name})"
    else:
        where = "x and y together"
    tag = direction if direction is not None else "plate"  # the output files' suffix
    console = stdout_console(highlight=False, soft_wrap=True)
    console.print(f"Pareto fronts, {where}, {label}: window {study.window_start_s:g} s + "
                  f"{study.integration_time_s:g} s, {removal_note(record.highpass_hz)}, "
                  f"NSGA-II {population} x {generations}, seed {seed}", markup=False)
    for name, cf in fronts.items():
        if cf.stroke_m is None:
            console.print(f"note: {name}: no stroke given: the front's travel is not limited", markup=False)
        elif not cf.front.feasible:
            console.print(f"warning: {name}: no design of the intervals keeps the peak travel within half the stroke "
                          f"({0.5 * cf.stroke_m:g} m of {cf.stroke_m:g} m); the front is the least infeasible design", markup=False)
        else:
            console.print(f"{name}: every design of the front keeps its peak travel within half the stroke "
                          f"({0.5 * cf.stroke_m:g} m of {cf.stroke_m:g} m; constrained NSGA-II)", markup=False)
    table = Table(show_header=True, header_style="bold")
    comfort = "a_w [m/s^2]" if direction is not None or isinstance(study.platform, FilePlatform) else "a_V [m/s^2]"
    for col in ("suspension", "points", "travel [mm]", comfort, "hypervolume", "reference point"):
        table.add_column(escape(col), justify="left" if col == "suspension" else "right")
    for name, cf in fronts.items():
        F = cf.front.F
        ref = cf.front.reference_point
        table.add_row(name, str(len(cf.front)), f"{1e3 * F[:, 0].min():.3f}-{1e3 * F[:, 0].max():.3f}",
                      f"{F[:, 1].min():.4f}-{F[:, 1].max():.4f}", f"{cf.hypervolume():.4g}",
                      f"({1e3 * ref[0]:.3f} mm, {ref[1]:.4f})")
    console.print(table, soft_wrap=False)
    if json_path is not None:
        write_json_atomic(json_path, data)
        console.print(f"wrote {json_path}", markup=False)
    if out_dir is not None:
        from ..report.figures import save_figure
        from ..report.tradeoff import plot_fronts

        with atomic_dir(out_dir) as tmp:
            write_json_atomic(tmp / f"pareto_{tag}.json", data)
            save_figure(plot_fronts(fronts, direction), tmp / f"pareto_{tag}.png")
        console.print(f"wrote {out_dir}/pareto_{tag}.json, pareto_{tag}.png", markup=False)
