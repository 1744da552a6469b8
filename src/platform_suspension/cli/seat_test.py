"""`platform-suspension seat-test`: a seat design on the ISO 7096 input classes EM1-EM9."""

from __future__ import annotations

from pathlib import Path

import click

from ..errors import InputError


@click.command(name="seat-test")
@click.option("--platform", "platform", default="seat", show_default=True, metavar="FILE|NAME",
              help="A seat's platform file (.toml) or a packaged platform's name; its base moves in z.")
@click.option("--param", "params", multiple=True, metavar="ELEMENT.VALUE=NUMBER",
              help="Change an element value of the file (repeat), e.g. suspension_damper.c=1200.")
@click.option("--output", "output", default=None, metavar="NAME",
              help="The seat-pan output (default the file's first output).")
@click.option("--classes", default="all", show_default=True, metavar="EM1,EM2,...|all",
              help="Input spectral classes of ISO 7096 to run.")
@click.option("--duration", type=float, default=60.0, show_default=True, metavar="S",
              help="Length of each class's synthetic record [s] (4 s at each end are left out).")
@click.option("--seed", type=int, default=1, show_default=True, help="Seed of the synthetic records.")
@click.option("--json", "json_path", type=click.Path(path_type=Path), default=None, metavar="FILE",
              help="Also write the table to FILE as JSON.")
def seat_test(platform, params, output, classes, duration, seed, json_path) -> None:
    """SEAT value (ISO 10326-1: Wk-weighted RMS on the seat over the floor's), resonance, travel and
    end-stop contacts of one seat design on seeded synthetic records of each ISO 7096 class.

    Each class's record is white noise shaped to the class's PSD and scaled to its RMS
    (`excitation synthetic`), simulated with its mean and linear trend removed (no band
    removal), over the record less 4 s at each end.
    """
    from rich.markup import escape
    from rich.table import Table

    from ..excitation.iso7096 import NAMED_RECORD_FS, iso7096_classes, iso7096_record
    from ..platforms.files import platform_path

    if json_path is not None:
        from .._io import check_output_path

        check_output_path(json_path)
    known = list(iso7096_classes())
    names = known if classes.strip().lower() == "all" else [c.strip().upper() for c in classes.split(",") if c.strip()]
    unknown = [c for c in names if c not in known]
    if unknown or not names:
        raise InputError(f"--classes: unknown class {unknown[0] if unknown else classes!r}; choose from "
                         f"{', '.join(known)} or all")
    if not duration > 12.0:
        raise InputError(f"--duration must be more than 12 s (4 s are left out at each end), got {duration:g}")
    platform_path(platform)
    # The rest loads the compiled models (seconds): after the inputs are checked.
    from ..iso2631 import seat_value, weighted_rms
    from ..platforms.files import load_platform
    from ..report import with_provenance
    from ..report.tables import stdout_console
    from ..simulation.structure_run import simulate_structure
    from .simulate_platform import parse_element_values, resonance_entry, resonance_text

    structure = load_platform(platform)
    values = parse_element_values(params)
    if values:
        structure = structure.with_values(values)
    if structure.base != ("z",):
        raise InputError(f"platform {structure.name!r} moves in {', '.join(structure.base)}; a seat test needs a "
                         "platform whose base moves in z only")
    out = output or structure.outputs[0].name
    if out not in [o.name for o in structure.outputs]:
        raise InputError(f"--output {out!r} is no output of {structure.name}; choose one of "
                         f"{', '.join(o.name for o in structure.outputs)}")
    stops = [e.name for e in structure.elements if e.kind == "end-stop"]
    rows = {}
    for name in names:
        record = iso7096_record(name, duration, NAMED_RECORD_FS, seed)
        run = simulate_structure(structure, record, duration - 8.0, start_s=4.0, highpass_hz=0.0)
        metrics = run.metrics()
        floor = run.base_acceleration[0]
        seat = run.acceleration(out)
        o = metrics.outputs[out]
        rows[name] = {
            "floor_weighted_rms_acceleration_m_s2": float(weighted_rms(floor, run.fs, "Wk")),
            "weighted_rms_acceleration_m_s2": o.weighted_rms_acceleration_m_s2,
            "seat_value": seat_value(seat, floor, run.fs),
            **resonance_entry(run, out),
            "peak_travel_m": o.peak_travel_m,
            "end_stop_contacts": {s: metrics.elements[s].contacts for s in stops},
        }
    if json_path is not None:
        from .._io import write_json_atomic

        write_json_atomic(json_path, with_provenance({
            "platform": structure.describe(), "parameters": values, "output": out, "duration_s": duration,
            "seed": seed, "window": {"start_s": 4.0, "duration_s": duration - 8.0}, "classes": rows,
        }, platform=structure))

    console = stdout_console(highlight=False, soft_wrap=True)
    table = Table(title=f"ISO 7096 input classes: {structure.title or structure.name}, output {out}, "
                        f"{duration:g} s records (seed {seed}), mean and trend removed",
                  caption="SEAT = a_w,seat / a_w,floor (Wk, ISO 10326-1); below 1 the seat isolates.",
                  caption_justify="left")
    for column in ("class", "floor a_w [m/s^2]", "seat a_w [m/s^2]", "SEAT [-]", "resonance [Hz]",
                   "peak travel [mm]", "end-stop contacts"):
        table.add_column(escape(column), justify="left" if column == "class" else "right")
    for name, r in rows.items():
        table.add_row(name, f"{r['floor_weighted_rms_acceleration_m_s2']:.3f}", f"{r['weighted_rms_acceleration_m_s2']:.3f}",
                      f"{r['seat_value']:.3f}",
                      resonance_text(r),
                      f"{1e3 * r['peak_travel_m']:.1f}", str(sum(r["end_stop_contacts"].values())))
    console.print(table, soft_wrap=False)
    hits = [n for n, r in rows.items() if sum(r["end_stop_contacts"].values())]
    if hits:
        console.print(f"warning: the design reaches its end stops on {', '.join(hits)}: its stroke is used up there", markup=False)
    if json_path is not None:
        console.print(f"wrote {json_path}", markup=False)
