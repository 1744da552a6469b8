"""`platform-suspension simulate`: one suspension design on one axis of a record."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import click

from ..errors import InputError, SimulationError
from .options import check_highpass, check_record_path, highpass_option, record_options, resolve_window, window_options

#: Platform masses of the study per direction [kg] (SPEC 2).
DEFAULT_MASS = {"x": 220.0, "y": 170.0}

#: Simulated time on the embedded record when --duration is not given [s] (the study's T).
DEFAULT_DURATION_S = 20.0

# Required and optional --param names per suspension type.
_REQUIRED = {"passive": ("k", "c"), "skyhook": ("k", "c_sky"), "mr": ("k", "command")}
_OPTIONAL = {"passive": (), "skyhook": (), "mr": ("force_scale", "command_lag", "delay")}
_UNITS = {"k": "N/m", "c": "N s/m", "c_sky": "N s/m", "force_scale": "-", "command_lag": "s", "delay": "s"}


def _parse_params(kind: str, items: tuple[str, ...]) -> dict[str, float]:
    allowed = _REQUIRED[kind] + _OPTIONAL[kind]
    values: dict[str, float] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise InputError(f"--param {item!r} is not NAME=VALUE; write e.g. --param k=4119.7")
        if name not in allowed:
            raise InputError(
                f"--param {name} does not apply to --suspension {kind}; it takes {', '.join(allowed)}"
            )
        if name in values:
            raise InputError(f"--param {name} is given twice; give each parameter once")
        try:
            value = float(text)
        except ValueError:
            raise InputError(f"--param {name}={text!r} is not a number; give a value in {_UNITS.get(name, 'SI units')}") from None
        if not math.isfinite(value):
            raise InputError(f"--param {name} must be finite, got {text!r}")
        values[name] = value
    missing = [name for name in _REQUIRED[kind] if name not in values]
    if missing:
        raise InputError(
            f"--suspension {kind} needs {', '.join('--param ' + m + '=...' for m in missing)}; "
            f"e.g. --param k=4119.7"
        )
    return values


def _build(kind: str, direction: str, params: dict[str, float], parameter_set: str | None):
    from ..models import MRBoucWen, MRLuGre, Passive, Skyhook

    if parameter_set is not None and kind != "mr":
        raise InputError("--parameter-set applies to --suspension mr only; drop it or choose mr")
    if kind == "passive":
        return Passive(params["k"], params["c"])
    if kind == "skyhook":
        return Skyhook(params["k"], params["c_sky"])
    kwargs = {key: params[key] for key in _OPTIONAL["mr"] if key in params}
    if parameter_set is not None:
        from ..models import load_parameter_set

        # The set names its model: a LuGre set is simulated as LuGre dampers in either direction.
        kwargs["parameter_set"] = load_parameter_set(parameter_set)
        cls = MRLuGre if kwargs["parameter_set"].model == "lugre" else MRBoucWen
    else:
        # The study's MR units: one Bouc-Wen damper in x, two LuGre dampers in y (SPEC 3).
        cls = MRBoucWen if direction == "x" else MRLuGre
    return cls(params["k"], params["command"], **kwargs)


@click.command(name="simulate")
@click.option("--suspension", "kind", type=click.Choice(["passive", "skyhook", "mr"]), default=None,
              help="Suspension type of the study's unit; mr is the study's MR unit of the direction (one Bouc-Wen "
                   "damper in x, two LuGre dampers in y), or the model of --parameter-set.")
@click.option("--platform", "platform", default=None, metavar="FILE|NAME",
              help="A platform file (.toml) or a packaged platform's name (unit, seat, ...) instead of "
                   "--suspension; --param then takes ELEMENT.VALUE=NUMBER, e.g. suspension_damper.c=800.")
@click.option("--direction", type=click.Choice(["x", "y"]), default="x", show_default=True,
              help="Platform unit and record axis.")
@click.option("--param", "params", multiple=True, metavar="NAME=VALUE",
              help="Design parameter (repeat): passive k, c; skyhook k, c_sky; mr k, command "
                   "[and optionally force_scale, command_lag, delay]. SI units; k is ONE of the four springs. "
                   "With --platform: ELEMENT.VALUE=NUMBER (ELEMENT.model=skyhook changes a damper's model).")
@click.option("--mass", type=float, default=None, metavar="KG",
              help="Platform mass [kg]; default 220 in x, 170 in y (the study).")
@click.option("--parameter-set", default=None, metavar="NAME|PATH",
              help="Damper parameter set of the mr suspension (a name from models/data or a .toml file); its "
                   "model (bouc-wen or lugre) is the one simulated.")
@click.option("--excitation", type=click.Path(dir_okay=False, path_type=Path), default=None, metavar="FILE",
              help="Acceleration record to load; default the embedded excavator-cabin record.")
@record_options
@window_options(record_default=True)
@highpass_option
@click.option("--substeps", type=int, default=None, metavar="N",
              help="Integration sub-steps per sample interval (default: enough for the model and design).")
@click.option("--json", "json_path", type=click.Path(path_type=Path), default=None,
              metavar="FILE", help="Also write the results to FILE as JSON.")
@click.option("--figures", "figures", type=click.Path(file_okay=False, path_type=Path), default=None, metavar="DIR",
              help="With --platform: write each output's transmissibility over its floor (and both accelerations "
                   "over time) to DIR (created).")
def simulate(kind, platform, direction, params, mass, parameter_set, excitation, fs, units, columns, start, duration,
             highpass, substeps, json_path, figures) -> None:
    """Simulate one suspension design on one axis and print the study's metrics.

    Prints the frequency-weighted (Wd) RMS of the platform's absolute acceleration beside the
    floor's own over the same window after the same high-pass (a rigid mount), the share of
    the floor's weighted vibration the high-pass removed, the RMS and peak of the relative
    displacement (about the static equilibrium) and the RMS and peak of the damper force.
    The window defaults to the study's (10-30 s) on the embedded record and to all of a
    record file but 4 s at each end.

    With --platform, any platform file: every output's weighted RMS acceleration (and the
    floor's, and their ratio, the SEAT value), every element's deflection, force and end-stop
    contacts.
    """
    check_record_path(excitation)  # a missing record is told before the models load
    if platform is not None:
        from .simulate_platform import simulate_platform

        if kind is not None or mass is not None or parameter_set is not None or direction != "x":
            raise InputError("--platform takes its design from the file; drop --suspension, --direction, --mass "
                             "and --parameter-set (set values with --param ELEMENT.VALUE=NUMBER)")
        return simulate_platform(platform, params, excitation, fs, units, columns, start, duration, highpass,
                                 substeps, json_path, figures)
    if figures is not None:
        raise InputError("--figures applies to --platform; drop it or simulate a platform file")
    if kind is None:
        raise InputError("give --suspension passive|skyhook|mr (the study's unit) or --platform FILE|NAME")
    # The arguments are checked before the compiled models load (seconds).
    if json_path is not None:
        from .._io import check_output_path

        check_output_path(json_path)
    check_highpass(highpass)
    if substeps is not None and substeps < 1:
        raise InputError(f"--substeps must be a whole number >= 1, got {substeps}; e.g. --substeps 8")
    values = _parse_params(kind, params)
    from rich.markup import escape
    from rich.table import Table

    from ..excitation import removal_note
    from ..models import CommandRangeWarning
    from ..report.tables import stdout_console
    from ..simulation import simulate as run
    from ..simulation.floor import floor_reference
    from ..study.results import excitation_summary
    from .options import load_record_from_options

    if mass is None:
        mass = DEFAULT_MASS[direction]
    # Every warning (parameter range, loader notes, band limits) is printed as one line below.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        suspension = _build(kind, direction, values, parameter_set)
        record, label = load_record_from_options(excitation, fs, units, columns)
        if excitation is not None:
            label = excitation.name
        start, duration = resolve_window(record, start, duration)
        hz = record.highpass_hz if highpass is None else float(highpass)
        base = record.axis(direction, hz)
        try:
            result = run(suspension, mass, base, duration, start=start, substeps=substeps)
        except SimulationError as exc:
            raise SimulationError(str(exc).replace("(substeps=", "(--substeps ")) from None
        metrics = result.metrics("Wd")
        floor = floor_reference(record, direction, start, duration, hz, "Wd")
    notes = list(dict.fromkeys(" ".join(str(w.message).split()) for w in caught
                               if issubclass(w.category, (UserWarning, RuntimeWarning, CommandRangeWarning))))
    from ..study.warnings import low_natural_frequency_warning

    rigid = floor.weighted_rms_acceleration_m_s2
    worse = (f"{suspension.label()}: worse than a rigid mount: a_w {metrics.weighted_rms_acceleration:.4g} m/s^2 is "
             f"above the floor's own {rigid:.4g} m/s^2 (Wd, axis {direction}); the platform amplifies the floor's "
             f"vibration" if metrics.weighted_rms_acceleration > rigid else None)
    warning_list = [w for w in (floor.warning(f"direction {direction}"), worse,
                                low_natural_frequency_warning(suspension.label(), suspension.natural_frequency(mass),
                                                              hz)) if w]

    if json_path is not None:
        from .._io import write_json_atomic
        from ..report import with_provenance

        summary = excitation_summary(record, start, duration)
        summary.update(name=label, highpass_hz=hz)
        write_json_atomic(json_path, with_provenance({
            "suspension": type(suspension).__name__,
            "design": suspension.design(),
            "parameters": values,
            "parameter_set": getattr(getattr(suspension, "parameter_set", None), "name", None),
            "direction": direction,
            "mass_kg": mass,
            "excitation": summary,
            "start_s": start,
            "duration_s": duration,
            "substeps": result.substeps,
            "static_offset_m": result.static_offset,
            "metrics": metrics.to_dict(),
            **floor.to_dict(),
            "warnings": warning_list + notes,
        }, record=record))

    console = stdout_console(highlight=False, soft_wrap=True)
    console.print(f"[bold]{escape(suspension.label())}[/bold], direction {direction}, m = {mass:g} kg")
    console.print(f"excitation: {escape(label)}, window {start:g}-{start + duration:g} s ({duration:g} s) at "
                  f"{result.fs:g} samples/s, {removal_note(hz)}; {result.substeps} sub-steps")
    table = Table(show_header=True, header_style="bold")
    table.add_column("metric")
    table.add_column("value", justify="right")
    table.add_column("unit")
    table.add_row("weighted RMS acceleration (Wd)", f"{metrics.weighted_rms_acceleration:.4f}", "m/s^2")
    table.add_row("floor weighted RMS acceleration (rigid mount)", f"{floor.weighted_rms_acceleration_m_s2:.4f}",
                  "m/s^2")
    table.add_row("share of the floor's weighted vibration removed by the high-pass",
                  f"{100 * floor.removed_band_share:.1f}", "%")
    table.add_row("RMS relative displacement", f"{1e3 * metrics.rms_relative_displacement:.3f}", "mm")
    table.add_row("peak relative displacement", f"{1e3 * metrics.peak_relative_displacement:.3f}", "mm")
    table.add_row("damper force RMS", f"{metrics.damper_force_rms:.2f}", "N")
    table.add_row("damper force peak", f"{metrics.damper_force_peak:.2f}", "N")
    console.print(table, soft_wrap=False)
    if result.static_offset != 0.0:
        console.print(
            f"relative displacement is about the static equilibrium, {1e3 * result.static_offset:.3f} mm "
            f"from the springs' free length (accumulator preload of the damper)"
        )
    for text in warning_list:
        console.print(f"warning: {escape(text)}")
    for note in notes:
        console.print(f"note: {escape(note)}")
    if json_path is not None:
        console.print(f"wrote {json_path}", markup=False)
