"""`platform-suspension simulate`: one suspension design on one axis of a record."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import click

from ..errors import InputError

#: Platform masses of the study per direction [kg] (SPEC 2).
DEFAULT_MASS = {"x": 220.0, "y": 170.0}

#: Simulated time when --duration is not given [s] (the study's integration time T).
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
    # The study's MR units: one Bouc-Wen damper in x, two LuGre dampers in y (SPEC 3).
    cls = MRBoucWen if direction == "x" else MRLuGre
    kwargs = {key: params[key] for key in _OPTIONAL["mr"] if key in params}
    if parameter_set is not None:
        kwargs["parameter_set"] = parameter_set
    return cls(params["k"], params["command"], **kwargs)


@click.command(name="simulate")
@click.option("--suspension", "kind", type=click.Choice(["passive", "skyhook", "mr"]), required=True,
              help="Suspension type; mr is the Bouc-Wen damper in x and the two LuGre dampers in y.")
@click.option("--direction", type=click.Choice(["x", "y"]), default="x", show_default=True,
              help="Platform unit and record axis.")
@click.option("--param", "params", multiple=True, metavar="NAME=VALUE",
              help="Design parameter (repeat): passive k, c; skyhook k, c_sky; mr k, command "
                   "[and optionally force_scale, command_lag, delay]. SI units; k is ONE of the four springs.")
@click.option("--mass", type=float, default=None, metavar="KG",
              help="Platform mass [kg]; default 220 in x, 170 in y (the study).")
@click.option("--parameter-set", default=None, metavar="NAME|PATH",
              help="Damper parameter set of the mr suspension (a name from suspensions/data or a .toml file).")
@click.option("--excitation", type=click.Path(dir_okay=False, path_type=Path), default=None, metavar="FILE",
              help="Acceleration record to load; default the embedded excavator-cabin record.")
@click.option("--duration", type=float, default=DEFAULT_DURATION_S, show_default=True, metavar="S",
              help="Simulated time [s].")
@click.option("--start", type=float, default=None, metavar="S",
              help="Start of the simulated window in the record [s]; default the study's window start "
                   "(10 s) for the embedded record, 0 for a file.")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
              metavar="FILE", help="Also write the results to FILE as JSON.")
def simulate(kind, direction, params, mass, parameter_set, excitation, duration, start, json_path) -> None:
    """Simulate one suspension design on one axis and print the study's metrics.

    Prints the frequency-weighted (Wd) RMS of the platform's absolute acceleration, the RMS
    and peak of the relative displacement (about the static equilibrium) and the RMS and peak
    of the damper force.
    """
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from .. import excitation as exc
    from ..simulation import simulate as run
    from ..models import CommandRangeWarning

    values = _parse_params(kind, params)
    if mass is None:
        mass = DEFAULT_MASS[direction]
    if json_path is not None and not json_path.resolve().parent.is_dir():
        raise InputError(f"output folder {str(json_path.parent)!r} does not exist; create it or choose another path")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CommandRangeWarning)
        suspension = _build(kind, direction, values, parameter_set)
    notes = [str(w.message) for w in caught]
    if excitation is None:
        record = exc.excavator_cabin()
        label = getattr(record, "name", "embedded excavator-cabin record")
        if start is None:
            # The study's window: clear of the integration's edge error at the record's start.
            from ..study import load_study

            start = load_study().window_start_s
    else:
        if not excitation.is_file():
            raise InputError(f"excitation file {str(excitation)!r} does not exist; check the path")
        record = exc.load(excitation)
        label = excitation.name
        if start is None:
            start = 0.0
    result = run(suspension, mass, record.axis(direction), duration, start=start)
    metrics = result.metrics("Wd")

    if json_path is not None:
        from .._io import write_json_atomic

        write_json_atomic(json_path, {
            "suspension": type(suspension).__name__,
            "design": suspension.design(),
            "parameters": values,
            "parameter_set": getattr(getattr(suspension, "parameter_set", None), "name", None),
            "direction": direction,
            "mass_kg": mass,
            "excitation": label,
            "start_s": start,
            "duration_s": duration,
            "substeps": result.substeps,
            "static_offset_m": result.static_offset,
            "metrics": metrics.to_dict(),
        })

    console = Console(highlight=False, soft_wrap=True)
    console.print(f"[bold]{escape(suspension.label())}[/bold], direction {direction}, m = {mass:g} kg")
    console.print(f"excitation: {escape(label)}, {start:g}-{start + duration:g} s at {result.fs:g} samples/s")
    table = Table(show_header=True, header_style="bold")
    table.add_column("metric")
    table.add_column("value", justify="right")
    table.add_column("unit")
    table.add_row("weighted RMS acceleration (Wd)", f"{metrics.weighted_rms_acceleration:.4f}", "m/s^2")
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
    for note in notes:
        console.print(f"note: {escape(note)}")
    if json_path is not None:
        console.print(f"wrote {json_path}")
