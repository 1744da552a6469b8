"""`platform-suspension simulate --platform FILE|NAME`: one design of any platform file."""

from __future__ import annotations

import math
import warnings
from typing import Mapping

from ..errors import InputError, SimulationError

#: Element values given as text on the command line (the others are numbers).
TEXT_VALUES = ("model", "parameter_set")


def parse_element_values(items: tuple[str, ...]) -> dict[str, object]:
    """``--param ELEMENT.VALUE=NUMBER`` items as ``{"element.value": value}`` (a model as text)."""
    values: dict[str, object] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        name, dot, var = key.partition(".")
        if not sep or not dot or not name or not var:
            raise InputError(f"--param {item!r} is not ELEMENT.VALUE=NUMBER; write e.g. "
                             f"--param suspension_damper.c=800")
        if key in values:
            raise InputError(f"--param {key} is given twice; give each value once")
        if var in TEXT_VALUES:
            values[key] = text.strip()
            continue
        try:
            value = float(text)
        except ValueError:
            raise InputError(f"--param {key}={text!r} is not a number; give it in SI units") from None
        if not math.isfinite(value):
            raise InputError(f"--param {key} must be finite, got {text!r}")
        values[key] = value
    # A model first, so that its values replace those of the file's model.
    return dict(sorted(values.items(), key=lambda kv: not kv[0].endswith(".model")))


def resonance_entry(run, output: str) -> dict:
    """An output's resonance (:meth:`~platform_suspension.simulation.structure_results.StructureRun.resonance`):
    ``resonance_frequency_hz``, ``resonance_transmissibility`` and ``resonance_method``."""
    r, method = run.resonance(output)
    entry = {"resonance_frequency_hz": r.frequency_hz, "resonance_transmissibility": r.transmissibility,
             "resonance_method": method}
    if r.edge:
        entry["resonance_on_band_edge"] = r.edge
    return entry


def resonance_text(entry: Mapping) -> str:
    """``1.29 (x2.04)``; ``<=1.20`` or ``>=20.00`` where the peak is on the lower or upper edge of
    the band searched (the resonance may lie beyond it); ``-`` without one."""
    if "resonance_frequency_hz" not in entry:
        return "-"
    mark = {"lower": "<=", "upper": ">="}.get(entry.get("resonance_on_band_edge", ""), "")
    return f"{mark}{entry['resonance_frequency_hz']:.2f} (x{entry['resonance_transmissibility']:.2f})"


def simulate_platform(platform, params, excitation, fs, units, columns, start, duration, highpass, substeps,
                      json_path, figures=None) -> None:
    """Simulate one design of a platform file and print each output's and element's metrics."""
    from ..platforms.files import platform_path

    platform_path(platform)  # a missing file is told before the models load (seconds)
    from rich.markup import escape
    from rich.table import Table

    from ..excitation import removal_note
    from ..iso2631 import comfort_class, seat_value
    from ..models import CommandRangeWarning
    from ..platforms.files import load_platform
    from ..report.tables import stdout_console
    from ..simulation.floor import floor_reference
    from ..simulation.structure_run import simulate_structure
    from ..study.results import excitation_summary
    from .options import check_highpass, load_record_from_options, resolve_window

    if json_path is not None:
        from .._io import check_output_path

        check_output_path(json_path)
    if figures is not None:
        from .._io import check_shared_dir

        check_shared_dir(figures)
    check_highpass(highpass)
    if substeps is not None and substeps < 1:
        raise InputError(f"--substeps must be a whole number >= 1, got {substeps}; e.g. --substeps 8")
    values = parse_element_values(params)
    structure = load_platform(platform)
    if values:
        structure = structure.with_values(values)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        record, label = load_record_from_options(excitation, fs, units, columns)
        if excitation is not None:
            label = excitation.name
        start, duration = resolve_window(record, start, duration)
        hz = record.highpass_hz if highpass is None else float(highpass)
        try:
            run = simulate_structure(structure, record, duration, start_s=start, highpass_hz=hz, substeps=substeps)
        except SimulationError as exc:
            raise SimulationError(str(exc).replace("more sub-steps", "more sub-steps (--substeps)")) from None
        metrics = run.metrics()
        floors = {o.name: floor_reference(record, o.axis, start, duration, hz, o.weighting)
                  for o in structure.outputs if o.axis in structure.base}
    notes = list(dict.fromkeys(" ".join(str(w.message).split()) for w in caught
                               if issubclass(w.category, (UserWarning, RuntimeWarning, CommandRangeWarning))))
    warning_list = list(dict.fromkeys(w for w in (f.warning(f"output {n}") for n, f in floors.items()) if w))
    outputs = {}
    for name, m in metrics.outputs.items():
        entry = m.to_dict()
        if name in floors:
            entry.update(floors[name].to_dict())
            # The seat's effective amplitude transmissibility (ISO 10326-1): its a_w over the floor's.
            o = structure.outputs[[x.name for x in structure.outputs].index(name)]
            floor_acc = run.base_acceleration[structure.base.index(o.axis)]
            moving = floors[name].weighted_rms_acceleration_m_s2 > 0
            entry["seat_value"] = (o.factor * seat_value(run.acceleration(name), floor_acc, run.fs, o.weighting)
                                   if moving else None)
            entry.update(resonance_entry(run, name) if moving else {})
        outputs[name] = entry
    points = {p: {"outputs": list(metrics.points[p]), "total_value_m_s2": v, "comfort": comfort_class(v)}
              for p, v in metrics.total_values().items()}
    elements = {name: e.to_dict() for name, e in metrics.elements.items()}
    for name, e in metrics.elements.items():
        if getattr(e, "contacts", 0):
            warning_list.append(f"element {name}: {e.contacts} end-stop contacts, peak force {e.peak_force_N:.0f} N; "
                                "the design uses its whole stroke")

    if json_path is not None:
        from .._io import write_json_atomic
        from ..report import with_provenance

        summary = excitation_summary(record, start, duration)
        summary.update(name=label, highpass_hz=hz)
        write_json_atomic(json_path, with_provenance({
            "platform": structure.describe(),
            "parameters": {k: v for k, v in values.items()},
            "excitation": summary,
            "start_s": start,
            "duration_s": duration,
            "substeps": run.substeps,
            "outputs": outputs,
            **({"points": points} if points else {}),
            "elements": elements,
            "warnings": warning_list + notes,
        }, record=record, platform=structure))

    written = [] if json_path is None else [json_path]
    if figures is not None:
        from .._io import make_shared_dir
        from ..report.figures import save_figure
        from ..report.structure_figures import plot_output_transmissibility

        make_shared_dir(figures)
        for name in floors:
            if outputs[name].get("seat_value") is not None:
                written.append(save_figure(plot_output_transmissibility(run, name),
                                           figures / f"{structure.name}_{name}_transmissibility.png"))
    console = stdout_console(highlight=False, soft_wrap=True)
    console.print(f"[bold]{escape(structure.title or structure.name)}[/bold] ({escape(structure.name)}), "
                  f"{len(structure.coordinates)} coordinates, base {', '.join(structure.base)}")
    console.print(f"excitation: {escape(label)}, window {start:g}-{start + duration:g} s ({duration:g} s) at "
                  f"{run.fs:g} samples/s, {removal_note(hz)}; {run.substeps} sub-steps")
    table = Table(show_header=True, header_style="bold")
    for column in ("output", "weighting", "a_w [m/s^2]", "floor a_w [m/s^2]", "a_w / floor [-]", "resonance [Hz]",
                   "RMS travel [mm]", "peak travel [mm]"):
        table.add_column(escape(column), justify="left" if column in ("output", "weighting") else "right")
    for name, entry in outputs.items():
        floor = entry.get("floor_weighted_rms_acceleration_m_s2")
        seat = entry.get("seat_value")
        table.add_row(name, f"{entry['weighting']} ({entry['axis']})", f"{entry['weighted_rms_acceleration_m_s2']:.4f}",
                      "-" if floor is None else f"{floor:.4f}", "-" if seat is None else f"{seat:.3f}",
                      resonance_text(entry),
                      f"{1e3 * entry['rms_travel_m']:.3f}", f"{1e3 * entry['peak_travel_m']:.3f}")
    console.print(table, soft_wrap=False)
    for p, entry in points.items():
        console.print(f"vibration total value at {escape(p)} ({', '.join(entry['outputs'])}): a_V = "
                      f"{entry['total_value_m_s2']:.4f} m/s^2, {entry['comfort']}")
    table = Table(show_header=True, header_style="bold")
    for column in ("element", "kind", "RMS deflection [mm]", "peak deflection [mm]", "peak force [N]", "contacts"):
        table.add_column(escape(column), justify="left" if column in ("element", "kind") else "right")
    for name, e in elements.items():
        force = e.get("peak_force_N")
        table.add_row(name, e["kind"], f"{1e3 * e['rms_relative_displacement_m']:.3f}",
                      f"{1e3 * e['peak_relative_displacement_m']:.3f}", "-" if force is None else f"{force:.1f}",
                      str(e["contacts"]) if "contacts" in e else "-")
    console.print(table, soft_wrap=False)
    console.print("deflections and travels are about the static equilibrium (the ride height under gravity)")
    for text in warning_list:
        console.print(f"warning: {escape(text)}")
    for note in notes:
        console.print(f"note: {escape(note)}")
    for path in written:
        console.print(f"wrote {path}", markup=False)
