"""`platform-suspension reproduce`: run the paper's studies from scratch and print their tables."""

from __future__ import annotations

from pathlib import Path

import click

from ..errors import InputError
from .options import highpass_option, interval_option, parse_intervals, record_options, window_options
from .outputs import run_and_report

#: The paper's packaged studies, and both with their comparison; the first is the default.
_VARIANTS = ("two-unit", "plate-3dof", "all")


@click.command(name="reproduce")
@click.option("--out", "out_dir", type=click.Path(path_type=Path), default=None,
              help="Folder for the JSON, the CSV of Table 1 and the figures (created if missing).")
@click.option("--json", "json_file", type=click.Path(path_type=Path), default=None,
              help="Also write the reproduction's JSON document to FILE ({\"variants\": [...]} with --variant all).")
@click.option("--seed", type=int, default=0, show_default=True,
              help="Optimiser seed; the same seed gives bit-identical results.")
@click.option("--excitation", "excitation_file", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Measured record to use instead of the embedded synthetic cabin record (CSV, .mat, .npz, .npy).")
@click.option("--variant", type=click.Choice(_VARIANTS), default=_VARIANTS[0], show_default=True,
              help="The paper's study: the two-unit platform, the 3-DOF plate, or both with their comparison.")
@click.option("--study", "study_file", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="A study file to run instead of the packaged one (same as `study run FILE`).")
@record_options
@window_options(record_default=True)
@highpass_option
@interval_option
@click.option("--no-figures", is_flag=True, help="Skip the figures (with --out).")
@click.option("--quiet", "-q", is_flag=True, help="No progress bars.")
def reproduce(out_dir, json_file, seed, excitation_file, fs, units, columns, start, duration, highpass, intervals,
              variant, study_file, no_figures, quiet) -> None:
    """Optimise every suspension of the paper's study (Eq. 27) from scratch and print Table 1.

    For each suspension (passive, skyhook, MR) and direction the design variables are
    optimised by seeded differential evolution on the excitation; the table lists the RMS
    relative displacement (about the static equilibrium), the weighted RMS acceleration
    (ISO 2631-1 Wd), the improvement over passive and the optimum parameters, then the
    vibration total value a_V and its comfort class per suspension type. On the embedded
    record, with the study's window, high-pass and intervals, the paper's values stand beside
    ours, with our deviation and, where we cannot match, why; any other record or setting
    prints ours alone. The floor's own weighted acceleration over the window (rigid mount)
    stands beside each case.
    """
    from ..study import load_study
    from .outputs import check_options

    check_options(seed, json_file, out_dir)
    record = None
    if excitation_file is not None:
        from .options import load_record_from_options

        record, _ = load_record_from_options(excitation_file, fs, units, columns)
    else:
        given = [n for n, v in (("--fs", fs), ("--units", units), ("--columns", columns)) if v is not None]
        if given:
            raise InputError(f"{' and '.join(given)} apply to an --excitation file only; give --excitation FILE "
                             "or drop them")

    if study_file is not None:
        if variant != _VARIANTS[0]:
            raise InputError("--study runs that file alone; drop --variant or --study")
        studies = [load_study(study_file)]
    elif variant == "all":
        studies = [load_study(name) for name in _VARIANTS if name != "all"]
    else:
        studies = [load_study(variant)]
    run_and_report(studies, record=record, out_dir=out_dir, json_file=json_file, seed=seed,
                   figures=not no_figures, quiet=quiet, start=start, duration=duration, highpass=highpass,
                   intervals=parse_intervals(intervals))
