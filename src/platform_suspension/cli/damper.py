"""`platform-suspension damper`: MR dampers from test data (predict, identify) and damper sizing."""

from __future__ import annotations

import shlex
from pathlib import Path

import click

from ..errors import InputError, SimulationError
from .options import check_window_options, window_options


class _DamperGroup(click.Group):
    """A group whose user errors print one line and exit with status 2, also when run on its own."""

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except (InputError, SimulationError) as exc:
            click.echo(f"error: {exc}", err=True)
            ctx.exit(2)


@click.group(name="damper", cls=_DamperGroup)
def damper() -> None:
    """MR dampers from test data: predict a test's force, identify a set, size a damper."""


def _check_parent(path: Path, option: str) -> None:
    parent = path.expanduser().resolve().parent
    if not parent.is_dir():
        raise InputError(f"{option}: folder {str(path.parent)!r} does not exist; create it or choose another path")


def _check_folder(path: Path, option: str) -> None:
    """`option`'s folder can take the outputs: it exists, or will be created in an existing folder."""
    from .._io import check_shared_dir

    try:
        check_shared_dir(path)
    except InputError as exc:
        raise InputError(f"{option}: {exc}") from None


def _identify_command_line(records, model, out, start_from, validate, train_fraction, seed, no_delay, maxiter,
                           popsize, span, name) -> str:
    """The `damper identify` command that reproduces a set (all settings explicit)."""
    args = ["platform-suspension", "damper", "identify", *map(str, records), "--model", model, "--out", str(out)]
    if start_from:
        args += ["--start-from", str(start_from)]
    for v in validate:
        args += ["--validate", str(v)]
    args += ["--train-fraction", f"{train_fraction:g}", "--seed", str(seed), "--maxiter", str(maxiter),
             "--popsize", str(popsize), "--span", f"{span:g}"]
    if no_delay:
        args.append("--no-delay")
    if name:
        args += ["--name", name]
    return " ".join(shlex.quote(a) for a in args)


def _floats(text: str | None, option: str):
    """A comma-separated list of numbers (None or 'none': None)."""
    if text is None or text.strip().lower() == "none":
        return None
    try:
        return tuple(float(t) for t in text.split(",") if t.strip())
    except ValueError:
        raise InputError(f"{option} must be comma-separated numbers, got {text!r}; e.g. 0.05,0.1,1") from None


@damper.command(name="predict")
@click.argument("parameter_set", metavar="SET")
@click.argument("record", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path), metavar="PRED.csv",
              help="Predicted force, columns time_s, force_N, on the record's time base (the window's samples).")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), default=None, metavar="F",
              help="Also write the errors and settings as JSON.")
@window_options
@click.option("--figures", "figures", type=click.Path(path_type=Path), default=None, metavar="DIR",
              help="Folder (created if missing) for a figure of measured and predicted force against time and velocity.")
@click.option("--force-scale", type=float, default=1.0, show_default=True,
              help="Force-size factor on top of the set's own.")
@click.option("--substeps", type=int, default=None, help="Sub-steps per sample (default: 20 kHz integration).")
def predict(parameter_set: str, record: Path, out: Path, json_path: Path | None, start: float,
            duration: float | None, figures: Path | None, force_scale: float, substeps: int | None) -> None:
    """Predict the force of damper test RECORD with parameter set SET (a built-in name or a .toml file).

    The set's command filter (eta) and delay are used when it has them. The model runs from
    the record's first sample; --start / --duration choose the window the outputs and errors
    cover. Prints the normalised RMS error: RMS of the force error / standard deviation of
    the measured force; spans where the measured force or displacement is clipped at its
    extreme are named, and the errors without them shown beside.
    """
    import time

    from .._io import make_shared_dir, write_json_atomic, write_text_atomic
    from ..identification import load_damper_test

    check_window_options(start, duration)
    _check_parent(out, "--out")
    if json_path is not None:
        _check_parent(json_path, "--json")
    if figures is not None:
        _check_folder(figures, "--figures")
    test = load_damper_test(record)
    # The rest loads the compiled models (seconds): after the record is read.
    from ..identification import predict_test_force
    from ..models import load_parameter_set
    from ..report import with_provenance

    pset = load_parameter_set(parameter_set)
    t0 = time.perf_counter()
    pred = predict_test_force(pset, test, start_s=start, duration_s=duration, force_scale=force_scale,
                              substeps=substeps)
    computing_time = time.perf_counter() - t0
    lines = ["time_s,force_N"] + [f"{t:.9g},{f:.9g}" for t, f in zip(pred.window.time, pred.force)]
    write_text_atomic(out, "\n".join(lines) + "\n")
    notes = [_saturation_warning(s) for s in pred.spans]
    if json_path is not None:
        write_json_atomic(json_path, with_provenance(_prediction_document(pred, pset, test, record, notes,
                                                                           computing_time), record=test))
    written = [out] + ([json_path] if json_path else [])
    if figures is not None:
        from ..report.figures import save_figure
        from ..report.identification import plot_force_prediction

        fig = plot_force_prediction(pred, title=f"{pset.name} on {pred.window.name}")
        make_shared_dir(figures)
        written.append(save_figure(fig, figures / f"{out.stem}_prediction.png"))
    for text in notes:
        click.echo(f"warning: {text}", err=True)
    _print_prediction(pred, pset, test)
    click.echo(f"computing time {computing_time:.2f} s; wrote " + ", ".join(str(p) for p in written))


def _saturation_warning(span) -> str:
    """The one-line warning of a clipped span, saying what it does to the errors."""
    return (f"saturation: {span.describe()}, flat at the record's {span.side}: the {span.channel} sensor or its "
            "amplifier clipped there, so the model cannot match it; the errors without the clipped spans are "
            "shown beside those over all samples (check the test's range settings)")


def _print_prediction(pred, pset, test) -> None:
    """The record's and the window's length, and the errors (all samples; clipped spans excluded)."""
    end = pred.start_s + pred.duration_s
    click.echo(f"{pset.name} on {test.name}: record {test.n_samples / test.fs:.2f} s long ({test.n_samples} samples "
               f"at {test.fs:g}/s); window {pred.start_s:.3f}-{end:.3f} s ({pred.duration_s:.2f} s, "
               f"{pred.window.n_samples} samples)")
    rows = [("all samples of the window", pred.error)]
    if pred.error_unsaturated is not None:
        rows.append(("clipped spans excluded", pred.error_unsaturated))
    for label, e in rows:
        click.echo(f"  {label + ':':27s} normalised RMS force error {e.normalised_rms_error:.4f} (RMS force error "
                   f"{e.rms_force_error_N:.1f} N, measured force std {e.measured_force_std_N:.1f} N; {e.samples} "
                   f"samples, {e.duration_s:.2f} s)")


def _prediction_document(pred, pset, test, record, warnings, computing_time: float) -> dict:
    """The JSON document of `damper predict`."""
    r = pred.response
    return {
        "parameter_set": pset.name, "parameter_set_path": pset.path, "record": str(record),
        "record_duration_s": test.n_samples / test.fs, "record_samples": test.n_samples, "fs": test.fs,
        "window": {"start_s": pred.start_s, "duration_s": pred.duration_s, "samples": pred.window.n_samples,
                   "note": "seconds from the record's first sample; the model runs from that sample"},
        "normalised_rms_error": pred.error.normalised_rms_error, "rms_force_error_N": pred.error.rms_force_error_N,
        "measured_force_std_N": pred.error.measured_force_std_N, "samples": pred.error.samples,
        "saturated_spans": [s.to_dict() for s in pred.spans],
        "errors_without_saturated_spans": None if pred.error_unsaturated is None else pred.error_unsaturated.to_dict(),
        "warnings": warnings,
        "force_scale": r.force_scale, "eta_1_s": r.eta, "delay_s": r.delay, "substeps": r.substeps,
        "velocity_source": test.velocity_source, "computing_time_s": computing_time,
        "normalised_rms_error_definition": "RMS(F_model - F_measured) / std(F_measured), over the window's samples",
    }


@damper.command(name="identify")
@click.argument("records", nargs=-1, required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--model", type=click.Choice(["bouc-wen", "lugre"]), default="bouc-wen", show_default=True)
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path), metavar="SET.toml",
              help="Identified parameter set (TOML, status identified).")
@click.option("--start-from", default=None, metavar="SET",
              help="Start set (default: spencer_1997_sd1000 / lord_rd1097_lugre_assumed).")
@click.option("--validate", "validate", multiple=True, type=click.Path(dir_okay=False, path_type=Path),
              metavar="RECORD", help="Validation record (repeatable); evaluated, not fitted.")
@click.option("--train-fraction", type=float, default=0.6, show_default=True,
              help="Share of each training record fitted (from its start); the rest is held out for validation, "
                   "as the record's continuation.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the global search.")
@click.option("--no-delay", is_flag=True, help="Do not fit a command delay.")
@click.option("--maxiter", type=int, default=40, show_default=True, help="Generations of the global search.")
@click.option("--popsize", type=int, default=6, show_default=True, help="Population per variable.")
@click.option("--span", type=float, default=10.0, show_default=True,
              help="Search bounds of each coefficient: its start value divided and multiplied by this factor.")
@click.option("--figures", "figures", type=click.Path(path_type=Path), default=None, metavar="DIR",
              help="Folder of the figures, created if missing (default: next to the set file).")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), default=None, metavar="F",
              help="Also write the parameters, errors and the parameters that ended on a bound as JSON.")
@click.option("--name", default=None, help="Set name (default: the file stem).")
def identify(records, model, out, start_from, validate, train_fraction, seed, no_delay, maxiter, popsize, span,
             figures, json_path, name) -> None:
    """Identify a damper parameter set from test RECORDs (measured force).

    Fits every parameter of the model (command dependence, filter rate eta, preload k1 x0,
    optionally a command delay) by a seeded differential evolution plus a least-squares
    polish; writes the set (status identified, with the records, settings and errors it
    came from) and, per record, a figure of measured and model force per command level.
    Parameters that ended on a bound of their search interval are named as warnings.
    """
    from .._io import make_shared_dir, write_json_atomic, write_text_atomic
    from ..identification import load_damper_test

    if out.suffix.lower() != ".toml":
        raise InputError(f"--out must end in .toml, got {str(out)!r}; choose a .toml name")
    _check_parent(out, "--out")
    if json_path is not None:
        _check_parent(json_path, "--json")
    fig_dir = out.expanduser().resolve().parent if figures is None else figures
    _check_folder(fig_dir, "--figures")
    tests = [load_damper_test(r) for r in records]
    valid = [load_damper_test(r) for r in validate]
    # The rest loads the compiled models (seconds): after the records are read.
    from ..identification.fit import identified_set_text, identify_damper
    from ..models import load_parameter_set
    from ..report.figures import save_figure
    from ..report.identification import plot_force_fit

    set_name = name or out.stem
    result = identify_damper(tests, model=model, start_from=start_from, validation=valid,
                             train_fraction=train_fraction, seed=seed, fit_delay=not no_delay, maxiter=maxiter,
                             popsize=popsize, span=span, name=set_name, progress=True)
    command_line = _identify_command_line(records, model, out, start_from, validate, train_fraction, seed, no_delay,
                                          maxiter, popsize, span, name)
    text = identified_set_text(result, name=set_name, command_line=command_line,
                               records=[str(r) for r in records], validation_records=[str(v) for v in validate])
    write_text_atomic(out, text)
    pset = load_parameter_set(out)  # read back: the file is a set like any other
    written = []
    make_shared_dir(fig_dir)
    for i, (t, f, e) in enumerate(zip(result.tests, result.forces, result.errors)):
        role = e.role
        fig = plot_force_fit(t, f, title=f"{set_name} on {t.name} ({role})", unit=pset.command_unit)
        written.append(save_figure(fig, fig_dir / f"{out.stem}_{i + 1}_{role}.png"))
    click.echo(f"identified {model} set {set_name!r} (computing time {result.elapsed_s:.1f} s, "
               f"{result.evaluations} simulations, seed {seed}); normalised RMS force error (start set {result.start_set} "
               f"x{result.start_force_scale:.3f} -> identified):")
    for e0, e in zip(result.start_errors, result.errors):
        click.echo(f"  {e.role:10s} {e.record}: {e0.normalised_rms_error:.4f} -> {e.normalised_rms_error:.4f}")
    notes = [_bound_warning(h, span) for h in result.bound_hits]
    for note in notes:
        click.echo(f"warning: {note}", err=True)
    if json_path is not None:
        write_json_atomic(json_path, {
            "parameter_set": set_name, "path": str(out), "model": model, "command": command_line,
            "parameters": dict(result.parameters), "command_unit": result.command_unit,
            "command_range": list(result.command_range),
            "errors": [e.to_dict() for e in result.errors], "start_errors": [e.to_dict() for e in result.start_errors],
            "at_bound": [h.to_dict() for h in result.bound_hits], "warnings": notes,
            "evaluations": result.evaluations, "elapsed_s": result.elapsed_s})
    click.echo(f"wrote {out}" + (f", {json_path}" if json_path else "") + f" and {len(written)} figures in {fig_dir}")


def _bound_warning(hit, span: float) -> str:
    """One line naming a parameter that ended on a bound, its value, the bound, and what to do."""
    unit = f" {hit.unit}" if hit.unit and hit.unit != "-" else ""
    what = (f"{hit.name} = {hit.value:.4g}{unit} ended on the {hit.side} bound {hit.bound:.4g}{unit} of its search "
            f"interval [{hit.lower:.4g}, {hit.upper:.4g}]{unit}, so the bound, not the data, set it; ")
    if hit.log:
        return what + (f"widen the bounds (--span, now {span:g}: start / span to start x span) or start from a set "
                       "nearer the data (--start-from), or check the record")
    if hit.side == "lower" and hit.bound == 0.0:
        return what + "0 means none: if the damper has one, check the record (its force offset, command and timing)"
    return what + _UPPER_HINTS.get(hit.name if hit.side == "upper" else "", _RANGE_HINT)


#: What to do about a linear searched quantity on its upper bound (bounds of the search, not of the model).
_UPPER_HINTS = {
    "delay": "the command acts later than the delays searched: check that command and force are aligned in time "
             "in the record",
    "tau": "a command filter slower than the ones searched: check the record's command column and its unit",
    "preload": "start from a set with a larger accumulator force (--start-from) or check the record's force offset",
}
#: What to do about a quantity on a bound of the model's physical range (n, beta / gamma).
_RANGE_HINT = ("the interval is the model's physical range: check the record (units, clipped spans: `damper predict` "
               "names them) or try the other --model")


@damper.command(name="sizing")
@click.option("--study", "study_file", type=click.Path(dir_okay=False, path_type=Path), default=None, metavar="FILE",
              help="A two-unit study file: size its MR damper on its machine (mass, springs), record and window "
                   "(default: the paper's study on the embedded record).")
@click.option("--direction", type=click.Choice(["x", "y"]), default=None,
              help="Direction to size [default: x; with --study every direction that has an MR and a passive "
                   "suspension].")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), default=None, metavar="F",
              help="Write the sweep as JSON (several directions: one document listing them).")
@click.option("--out", "out_dir", type=click.Path(path_type=Path), default=None, metavar="DIR",
              help="Folder (created if missing) for the figure and JSON of each direction.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of every optimisation.")
@click.option("--generations", type=int, default=20, show_default=True, help="Generations per optimisation.")
@click.option("--scales", default=None, metavar="LIST",
              help="Comma-separated force-size factors (default: 10 from 0.02 to 1 plus the calibrated one).")
@click.option("--off-state", "off_state", default="0.25,0.5,1,2,4", show_default=True, metavar="LIST",
              help="Factors on the zero-command coefficients at the calibrated size ('none' to skip).")
@click.option("--delays-ms", "delays_ms", default="0,5,10,20,30", show_default=True, metavar="LIST",
              help="Command delays at the calibrated size [ms] ('none' to skip).")
def sizing(study_file, direction, json_path, out_dir, seed, generations, scales, off_state, delays_ms) -> None:
    """Improvement of the optimised MR suspension over passive against the damper's force size.

    Default, the paper's platform on the embedded record: x, the 220 kg lower part, one MR
    damper (Bouc-Wen, spencer_1997_sd1000 scaled); y, the 170 kg upper part, two LuGre
    dampers (lord_rd1097_lugre_assumed scaled). With --study, the study file's machine: per
    direction its mass, spring count, record, window and high-pass, its MR suspension
    (model, parameter set; its force size is the calibrated one) and its passive one. Each
    point is a seeded optimisation of k and the command (the study's intervals, Eq. 27).
    """
    from .._io import make_shared_dir, write_json_atomic
    from ..study import load_study

    if json_path is not None:
        _check_parent(json_path, "--json")
    if out_dir is not None:
        _check_folder(out_dir, "--out")
    force_scales = _floats(scales, "--scales")
    off_state_factors = _floats(off_state, "--off-state")
    delays = _floats(delays_ms, "--delays-ms")
    study = load_study(study_file)  # default: the packaged two-unit paper study
    # The rest loads the compiled models and the optimisers (seconds): after the study is read.
    from ..report import with_provenance
    from ..report.figures import save_figure
    from ..report.progress import StepBar
    from ..report.sizing import plot_sizing
    from ..study import default_record
    from ..study.sizing import damper_sizing

    directions = [direction] if direction is not None else (
        ["x"] if study_file is None else _sized_directions(study))
    stem = "damper_sizing" if study_file is None else f"{study.name}_damper_sizing"
    record = None
    if study_file is not None and not study.excitation.is_default:
        from ..study import load_excitation

        record = load_excitation(study)  # read once for every direction
    provenance_record = record if record is not None else default_record()
    results = []
    for d in directions:
        with StepBar(f"sizing {d}") as step:
            results.append(damper_sizing(d, study=study, record=record, seed=seed, max_generations=generations,
                                         progress=step, force_scales=force_scales,
                                         off_state_factors=off_state_factors,
                                         delays_s=None if delays is None else tuple(1e-3 * v for v in delays)))
    written = []
    if out_dir is not None:
        make_shared_dir(out_dir)
        for result in results:
            path = out_dir / f"{stem}_{result.direction}.json"
            if json_path is None:
                write_json_atomic(path, with_provenance(result.to_dict(), study=study, record=provenance_record))
                written.append(path)
            written.append(save_figure(plot_sizing(result), out_dir / f"{stem}_{result.direction}.png"))
    if json_path is not None:
        doc = results[0].to_dict() if len(results) == 1 else {
            "study": study.name, "study_path": study.path, "sizings": [r.to_dict() for r in results]}
        write_json_atomic(json_path, with_provenance(doc, study=study, record=provenance_record))
        written.insert(0, json_path)
    for result in results:
        _print_sizing(result, study_file is not None)
    if written:
        click.echo("wrote " + ", ".join(str(p) for p in written))


def _sized_directions(study) -> list[str]:
    """The directions of a study that have an MR and a passive suspension (one-line error if none)."""
    from ..study.platforms import MR_MODELS
    from ..study.driver import passive_reference

    found = [d for d in study.directions
             if any(c.direction == d and c.model in MR_MODELS for c in study.cases) and passive_reference(study, d)]
    if not found:
        raise InputError(f"study {study.name!r} has no direction with both an MR and a passive suspension; add "
                         "e.g. [suspensions.mr.x] (model = \"mr-bouc-wen\") and [suspensions.passive.x]")
    return found


def _print_sizing(study, user_study: bool) -> None:
    """The sweep's table: improvement and command per force-size factor, then the other sweeps."""
    s = study.settings
    machine = (f"{s['study']}: {s['mass_kg']:g} kg on {s['springs']} springs, record {s['excitation']} axis "
               f"{s['record_axis']}, window {s['window_start_s']:g} s + {s['integration_time_s']:g} s; "
               if user_study else "")
    click.echo(f"direction {study.direction}: {machine}optimised passive a_w "
               f"{study.passive['weighted_rms_acceleration_m_s2']:.4f} m/s^2 (k {study.passive['k']:.4g} N/m per "
               f"spring, c {study.passive['c']:.4g} N s/m); MR improvement by force-size factor of "
               f"{study.parameter_set} (calibrated {study.calibrated_force_scale:.4g}):")
    for p in study.points:
        mark = " (command on bound)" if p.command_at_bound else ""
        click.echo(f"  {p.force_scale:8.4g}: {p.improvement_percent:+7.2f} %, command {p.command:.3g}, "
                   f"k {p.k:.4g} N/m{mark}")
    for label, pts, fmt in (("off-state factor", study.off_state_points, lambda p: f"x{p.off_state_factor:g}"),
                            ("command delay", study.delay_points, lambda p: f"{1e3 * p.delay_s:g} ms")):
        if pts:
            click.echo(f"  at the calibrated size, {label}: " + ", ".join(
                f"{fmt(p)} {p.improvement_percent:+.1f} %" for p in pts))
    click.echo(f"peak {study.peak.improvement_percent:.2f} % at {study.peak.force_scale:.4g}; computing time "
               f"{study.elapsed_s:.0f} s")
