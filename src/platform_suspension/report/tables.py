"""Printed tables and CSV text of a finished study (no simulation).

:func:`print_report` prints Table 1 (per case: RMS relative displacement, weighted RMS
acceleration, improvement over passive, optimum parameters; for a packaged paper study on its
default record the paper's values and our deviation beside ours, and the findings where we
cannot match), the total values with their comfort class, and the platform's own tables (the
plate's a_V, travel, yaw and modes; a comparison with another study). :func:`stdout_console`
is the console every command prints its tables on.
"""

from __future__ import annotations

import csv
import io

from ..excitation import removal_note

#: The reference of the relative displacement, stated with every table.
DISPLACEMENT_NOTE = ("Relative displacement is measured about the static equilibrium "
                     "(the MR damper's accumulator preload shifts it; the run starts there).")
IMPROVEMENT_NOTE = "Improvement over passive = 100 (1 - a_w / a_w,passive), same direction."
FLOOR_NOTE = ("floor a_w: the cabin floor's own weighted RMS acceleration over the same window after the same "
              "high-pass (a rigid mount)")
TRAVEL_NOTE = ("peak travel: the largest relative displacement over the window, within half the stroke (end stop "
               "to end stop) where one is given; ! beyond it (no design of the intervals is within it)")
#: Width [characters] of the standard-output console off a terminal (a file, a pipe): wide enough
#: that every table keeps its natural width, neither cut nor wrapped.
UNBOUNDED_WIDTH = 10_000
BOUND_NOTE = "* optimum on the bound of its search interval (see the warnings below the tables)."
WORSE_NOTE = "! worse than passive in the same direction (see the warnings)."

#: A case's stiffness of each physical spring [N/m], where its direction has other than four
#: springs of the 1-DOF unit's k (a plate geometry's own count).
PER_SPRING_KEY = "k_per_spring_N_per_m"

CSV_COLUMNS = ("variant", "suspension", "direction", "model", "k_N_per_m", "c_N_s_per_m", "c_sky_N_s_per_m",
               "command", "command_unit", "rms_relative_displacement_m", "weighted_rms_acceleration_m_s2",
               "improvement_percent", "objective", "evaluations", "parameter_set", "force_scale",
               "paper_k", "paper_c_or_command", "paper_rms_relative_displacement_m",
               "paper_weighted_rms_acceleration_m_s2", "paper_improvement_percent",
               "floor_weighted_rms_acceleration_m_s2", "removed_band_share", "peak_relative_displacement_m",
               "stroke_m")


def stdout_console(**options):
    """The rich console on standard output that every command prints on.

    On a terminal it takes the terminal's width. Off one (output to a file or a pipe) rich would
    take 80 columns, or the width of a terminal on another stream, and cut or wrap wider tables;
    there it is :data:`UNBOUNDED_WIDTH` wide, so a table keeps its full width.

    Parameters
    ----------
    **options
        Other keyword arguments of :class:`rich.console.Console` (e.g. ``highlight=False``).

    Returns
    -------
    rich.console.Console
    """
    import sys

    from rich.console import Console

    return Console(width=None if sys.stdout.isatty() else UNBOUNDED_WIDTH, **options)


def print_report(result, console=None) -> None:
    """Print Table 1 and the total values of a reproduced study (rich tables).

    Parameters
    ----------
    result : StudyResult
        The reproduction.
    console : rich.console.Console, optional
        Where to print; default standard output.
    """
    from rich.markup import escape
    from rich.table import Table

    if console is None:
        console = stdout_console()
    study = result.study
    paper = result.paper
    exc = result.excitation
    caption = (f"{window_caption(exc)} {DISPLACEMENT_NOTE} {IMPROVEMENT_NOTE} {FLOOR_NOTE}"
               f"{removed_band_caption(result)}. {TRAVEL_NOTE}. {BOUND_NOTE}")
    if any(_worse(c) for c in result.cases):
        caption += f" {WORSE_NOTE}"
    if paper is not None:
        caption += f" In parentheses: the paper's value and our deviation from it; {paper.citation}."
    for note in result.notes:
        caption += f" {note[0].upper()}{note[1:]}."
    table = Table(title=f"Table 1 ({result.variant}): optimised suspensions, T = {result.integration_time_s:g} s, "
                        f"w = {result.weight:g}, optimiser seed {result.seed}",
                  caption=escape(caption), caption_justify="left")
    table.add_column("suspension")
    table.add_column("dir.")
    sub = "\n[dim](paper)[/dim]" if paper is not None else ""
    table.add_column(escape("floor a_w [m/s^2]"), justify="right")
    # A platform file's design is its element values ("suspension_spring.k"), listed in one column.
    by_element = any("." in n for c in result.cases for n in c.parameters)
    per_spring = not by_element and any(PER_SPRING_KEY in case.extra for case in result.cases)
    k_header = "k, 1 of 4 equiv. [N/m]" if per_spring else "k [N/m]"
    headers = ("design",) if by_element else (k_header, level_header(result.cases))
    for header in ("rms rel. disp. [m]", "a_w [m/s^2]", "improv. [%]") + headers:
        table.add_column(escape(header) + sub, justify="right")
        if header == "rms rel. disp. [m]":
            # The travel a stroke limits: the peak over the window, and the stroke (end stop to
            # end stop; the peak must stay within half of it).
            table.add_column(escape("peak travel [m]"), justify="right")
            table.add_column(escape("stroke [m]"), justify="right")
    if per_spring:
        table.add_column(escape("k per spring [N/m]"), justify="right")
    for case in result.cases:
        values = {} if paper is None else dict(paper.cases.get((case.suspension, case.direction), {}))
        deviation = {} if paper is None else dict(paper.deviations.get((case.suspension, case.direction), {}))
        bound = case.optimization.at_bound

        def cell(value, fmt, key, name=None):
            text = fmt.format(value)
            if name is not None and name in bound:
                text += " [yellow]*[/yellow]"
            if key in values:
                paper_fmt = "{:.3f} A" if key == "command" else fmt  # the paper gives currents in A
                dev = ""
                if f"{key}_percent" in deviation:
                    dev = f", {deviation[key + '_percent']:+.1f} %"
                elif key == "improvement_percent" and "improvement_points" in deviation:
                    dev = f", {deviation['improvement_points']:+.1f} pt"
                text += f"\n[dim]({paper_fmt.format(values[key])}{dev})[/dim]"
            return text

        if case.improvement_percent is None or case.improvement_percent == 0.0 and case.model == "passive":
            improvement = "-"
        else:
            improvement = cell(case.improvement_percent, "{:.1f}", "improvement_percent")
            if _worse(case):
                improvement = improvement.replace("\n", " [red]![/red]\n", 1) if "\n" in improvement \
                    else improvement + " [red]![/red]"
        floor = case.floor_weighted_rms_acceleration_m_s2
        row = [
            case.suspension, case.direction, "-" if floor is None else f"{floor:.4f}",
            cell(case.rms_relative_displacement_m, "{:.5f}", "rms_relative_displacement_m"),
            *_travel_cells(case),
            cell(case.weighted_rms_acceleration_m_s2, "{:.4f}", "weighted_rms_acceleration_m_s2"),
            improvement,
            *(_design_cells(case, cell) if by_element else _unit_cells(case, cell)),
        ]
        if per_spring:
            row.append(per_spring_cell(case))
        table.add_row(*row)
    console.print(table)

    if result.total_values:
        totals = Table(title="Vibration total value a_V = sqrt(a_wx^2 + a_wy^2 + a_wz^2) (Eq. 30, comfort, k = 1) "
                             "and ISO 2631-1 Annex C comfort class")
        totals.add_column("suspension")
        totals.add_column(escape("a_V [m/s^2]"), justify="right")
        totals.add_column("comfort")
        for t in result.total_values:
            p = {} if paper is None else paper.totals.get(t.suspension, {})
            a = f"{t.a_v_m_s2:.4f}" + (
                f" [dim](paper {p['a_v_m_s2']:.4f}, {p['deviation_percent']:+.1f} %)[/dim]" if p else "")
            c = t.comfort + (f" [dim](paper: {p['comfort']})[/dim]" if p.get("comfort") else "")
            totals.add_row(t.suspension, a, c)
        console.print(totals)
    without = [n for n in study.suspension_names if n not in {t.suspension for t in result.total_values}]
    if without:
        # Named, so that a suspension given in one direction only does not lose its a_V unnoticed.
        console.print(escape(f"No total value a_V for {', '.join(without)}: it needs every direction of the seat "
                             "in each suspension."))
    for extra in platform_tables(result):
        console.print(extra)
    if paper is not None and paper.findings:
        console.print("[bold]Where the reproduction cannot match the paper[/bold]")
        for finding in paper.findings:
            console.print(escape(f"- {finding}"))
    for warning in result.warnings:
        console.print(escape(f"warning: {warning}"), soft_wrap=True)


def _travel_cells(case) -> tuple[str, str]:
    """The peak travel (marked when beyond half the stroke) and the stroke."""
    peak = case.peak_relative_displacement_m
    text = "-" if peak is None else f"{peak:.4f}"
    if case.within_stroke is False:
        text += " [red]![/red]"
    return text, "none given" if case.stroke_m is None else f"{case.stroke_m:g}"


def _unit_cells(case, cell) -> tuple[str, str]:
    """The two-unit platform's k and its damper's level (c, c_sky or the MR command)."""
    level_name = next(n for n in case.parameters if n != "k")
    level_unit = {"c": "", "c_sky": "", "command": f" {case.units.get('command', '')}"}.get(level_name, "")
    level_fmt = "{:.3f}" + level_unit if level_name == "command" else "{:.1f}"
    return cell(case.parameters["k"], "{:.1f}", "k", "k"), cell(case.parameters[level_name], level_fmt, level_name,
                                                                 level_name)


def _design_cells(case, cell) -> tuple[str]:
    """A platform file's design, one ``element.value = number unit`` per line."""
    from rich.markup import escape

    lines = []
    for name, value in case.parameters.items():
        unit = case.units.get(name, "")
        lines.append(escape(f"{name} = {value:.4g}" + (f" {unit}" if unit else "")) + (
            " [yellow]*[/yellow]" if name in case.optimization.at_bound else ""))
    for name, value in dict(case.extra).get("fixed", {}).items():
        lines.append(escape(f"{name} = {value}"))
    return ("\n".join(lines),)


def per_spring_cell(case) -> str:
    """``1333.3 (3 springs)``: each physical spring's stiffness of a plate case whose direction
    has other than four springs; the k column's value otherwise."""
    if PER_SPRING_KEY not in case.extra:
        return f"{case.parameters['k']:.1f}"
    return f"{case.extra[PER_SPRING_KEY]:.1f} ({case.extra['springs']} springs)"


def level_header(cases) -> str:
    """Header of the damping-level column, with the unit of each level its cases hold.

    ``c [N s/m]`` and ``c_sky [N s/m]`` for passive and skyhook cases, ``command [V]`` or
    ``command [A]`` (each MR case's command unit, from its parameter set), in that order and
    joined with " | ": e.g. ``c, c_sky [N s/m] | command [V, A]``.

    Parameters
    ----------
    cases : sequence of CaseResult
        The table's cases (their ``parameters`` and ``units``).

    Returns
    -------
    str
    """
    dampings = [name for name in ("c", "c_sky") if any(name in case.parameters for case in cases)]
    command_units = list(dict.fromkeys(case.units.get("command", "") or "?" for case in cases
                                       if "command" in case.parameters))
    parts = []
    if dampings:
        parts.append(f"{', '.join(dampings)} [N s/m]")
    if command_units:
        parts.append(f"command [{', '.join(command_units)}]")
    return " | ".join(parts) or "damping level"


def window_caption(excitation) -> str:
    """``Excitation: NAME, 162 s at 400 samples/s; window 10-30 s (20 s), 0-1 Hz removed.``"""
    exc = excitation
    seed = f", seed {exc['seed']}" if exc.get("seed") is not None and f"seed {exc['seed']}" not in exc["name"] else ""
    text = f"Excitation: {exc['name']}{seed}, {exc['duration_s']:g} s at {exc['fs']:g} samples/s"
    if "window_start_s" in exc:
        start, length = exc["window_start_s"], exc["window_duration_s"]
        text += f"; window {start:g}-{start + length:g} s ({length:g} s), {removal_note(exc['highpass_hz'])}"
    return text + "."


def removed_band_caption(result) -> str:
    """``; the high-pass removed x 3.6 %, y 5.3 % of the floor's weighted vibration``."""
    shares = {}
    for c in result.cases:
        if c.removed_band_share is not None:
            shares.setdefault(c.direction, c.removed_band_share)
    if not shares or not result.excitation.get("highpass_hz"):
        return ""  # no band removed: nothing to share out
    return ("; the high-pass removed " + ", ".join(f"{d} {100 * v:.1f} %" for d, v in shares.items())
            + " of the floor's weighted vibration (energy share)")


def _worse(case) -> bool:
    return case.model != "passive" and case.improvement_percent is not None and case.improvement_percent < 0


def platform_tables(result) -> tuple:
    """Rich tables printed after Table 1: the plate's own quantities and a comparison."""
    from rich.markup import escape
    from rich.table import Table

    tables = []
    g = getattr(result.study.platform, "geometry", None)
    if result.summaries and g is not None:
        note = result.notes[0] if result.notes else ""
        t = Table(title=f"3-DOF plate: {g.mass:g} kg, J = {g.yaw_inertia:.2f} kg m^2, centre of mass "
                        f"({1e3 * g.com[0]:.0f}, {1e3 * g.com[1]:.0f}) mm from the plate centre",
                  caption=escape(f"Optimised jointly: {note}."), caption_justify="left")
        t.add_column("suspension")
        for header in ("a_V [m/s^2]", "rms travel [mm]", "yaw rms [mrad]", "natural frequencies [Hz]"):
            t.add_column(escape(header), justify="right")
        for name, s in result.summaries.items():
            freqs = ", ".join(f"{f:.2f}" for f in s["natural_frequencies_hz"])
            t.add_row(name, f"{s['total_value_m_s2']:.4f}", f"{1e3 * s['rms_travel_m']:.3f}",
                      f"{1e3 * s['rotation_rms_rad']:.3f}", freqs)
        tables.append(t)
    if result.comparison is not None:
        tables.append(comparison_table(result.comparison))
    return tuple(tables)


def comparison_table(comparison):
    """A :class:`~platform_suspension.study.PlatformComparison` as a rich Table."""
    from rich.markup import escape
    from rich.table import Table

    a, b = comparison.names
    t = Table(title=f"{a} vs {b} (optimised, same excitation and intervals)", caption=escape(comparison.note),
              caption_justify="left")
    t.add_column("suspension")
    for header in (f"a_V {a} [m/s^2]", f"a_V {b} [m/s^2]", "change [%]", f"travel {a} [mm]",
                   f"travel {b} [mm]", "change [%]", f"{b} yaw [mrad]", "better"):
        t.add_column(escape(header), justify="right")
    for r in comparison.rows:
        t.add_row(r.suspension, f"{r.a_v_m_s2[0]:.4f}", f"{r.a_v_m_s2[1]:.4f}", f"{r.a_v_change_percent:+.1f}",
                  f"{1e3 * r.travel_m[0]:.3f}", f"{1e3 * r.travel_m[1]:.3f}", f"{r.travel_change_percent:+.1f}",
                  f"{1e3 * r.rotation_rms_rad:.3f}", r.better)
    return t


def table_csv(result) -> str:
    """Table 1 of a finished study as CSV text (one row per case, :data:`CSV_COLUMNS`).

    A plate whose geometry has other than four springs in a direction adds ``springs`` and
    ``k_per_spring_N_per_m`` (each physical spring's stiffness, 4k / N; k and N for the others).

    The ``paper_*`` columns are filled only where the result carries the paper's values.
    """
    paper = result.paper
    buffer = io.StringIO()
    per_spring = any(PER_SPRING_KEY in case.extra for case in result.cases)
    columns = CSV_COLUMNS + (("springs", PER_SPRING_KEY) if per_spring else ())
    writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for case in result.cases:
        p = case.parameters
        if per_spring:
            per_spring_values = {"springs": case.extra.get("springs", 4),
                            PER_SPRING_KEY: repr(float(case.extra.get(PER_SPRING_KEY, p["k"])))}
        else:
            per_spring_values = {}
        values = {} if paper is None else dict(paper.cases.get((case.suspension, case.direction), {}))
        writer.writerow({
            "variant": result.variant, "suspension": case.suspension, "direction": case.direction,
            "model": case.model, "k_N_per_m": repr(p["k"]) if "k" in p else "",
            "c_N_s_per_m": repr(p["c"]) if "c" in p else "",
            "c_sky_N_s_per_m": repr(p["c_sky"]) if "c_sky" in p else "",
            "command": repr(p["command"]) if "command" in p else "",
            "command_unit": case.units.get("command", "") if "command" in p else "",
            "rms_relative_displacement_m": repr(case.rms_relative_displacement_m),
            "weighted_rms_acceleration_m_s2": repr(case.weighted_rms_acceleration_m_s2),
            "improvement_percent": "" if case.improvement_percent is None else repr(case.improvement_percent),
            "objective": repr(float(case.optimization.fun)), "evaluations": case.optimization.nfev,
            "parameter_set": case.parameter_set or "",
            "force_scale": "" if case.force_scale is None else repr(case.force_scale),
            "paper_k": values.get("k", ""),
            "paper_c_or_command": values.get("c", values.get("c_sky", values.get("command", ""))),
            "paper_rms_relative_displacement_m": values.get("rms_relative_displacement_m", ""),
            "paper_weighted_rms_acceleration_m_s2": values.get("weighted_rms_acceleration_m_s2", ""),
            "paper_improvement_percent": values.get("improvement_percent", ""),
            "floor_weighted_rms_acceleration_m_s2": ("" if case.floor_weighted_rms_acceleration_m_s2 is None
                                                     else repr(case.floor_weighted_rms_acceleration_m_s2)),
            "removed_band_share": "" if case.removed_band_share is None else repr(case.removed_band_share),
            "peak_relative_displacement_m": ("" if case.peak_relative_displacement_m is None
                                             else repr(case.peak_relative_displacement_m)),
            "stroke_m": "" if case.stroke_m is None else repr(case.stroke_m),
            **per_spring_values,
        })
    return buffer.getvalue()
