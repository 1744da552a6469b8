"""Reports of a reproduced study: the printed tables, the CSV and JSON files.

:func:`print_report` prints Table 1 (per case: RMS relative displacement, weighted RMS
acceleration, improvement over passive, optimum parameters, with the paper's values beside
ours where it gives them) and the total values with their comfort class;
:func:`write_outputs` writes the JSON, the CSV and the figures, every file atomically.
"""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path

from .._io import write_json_atomic, write_text_atomic

#: The reference of the relative displacement, stated with every table.
DISPLACEMENT_NOTE = ("Relative displacement is measured about the static equilibrium "
                     "(the MR damper's accumulator preload shifts it; the run starts there).")
IMPROVEMENT_NOTE = "Improvement over passive = 100 (1 - a_w / a_w,passive), same direction."

CSV_COLUMNS = ("variant", "suspension", "direction", "model", "k_N_per_m", "c_N_s_per_m", "c_sky_N_s_per_m",
               "command", "command_unit", "rms_relative_displacement_m", "weighted_rms_acceleration_m_s2",
               "improvement_percent", "objective", "evaluations", "parameter_set", "force_scale",
               "paper_k", "paper_c_or_command", "paper_rms_relative_displacement_m",
               "paper_weighted_rms_acceleration_m_s2", "paper_improvement_percent")


def print_report(result, console=None) -> None:
    """Print Table 1 and the total values of a reproduced study (rich tables).

    Parameters
    ----------
    result : StudyResult
        The reproduction.
    console : rich.console.Console, optional
        Where to print; default standard output.
    """
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    if console is None:
        import sys

        # Off a terminal rich assumes 80 columns; the table needs a little more.
        console = Console(width=None if sys.stdout.isatty() else 120)
    study = result.study
    exc = result.excitation
    seed = f", seed {exc['seed']}" if exc.get("seed") is not None and f"seed {exc['seed']}" not in exc["name"] else ""
    table = Table(title=f"Table 1 ({result.variant}): optimised suspensions, T = {result.integration_time_s:g} s, "
                        f"w = {result.weight:g}, optimiser seed {result.seed}",
                  caption=f"Excitation: {exc['name']}{seed}, {exc['duration_s']:g} s at {exc['fs']:g} samples/s. "
                          f"{DISPLACEMENT_NOTE} {IMPROVEMENT_NOTE} * optimum on the bound of its search "
                          f"interval. In parentheses: the paper's value and our deviation from it; {study.paper.get('citation', study.citation)}.",
                  caption_justify="left")
    table.add_column("suspension")
    table.add_column("dir.")
    for header in ("rms rel. disp. [m]", "a_w [m/s^2]", "improv. [%]", "k [N/m]", "c, c_sky [N s/m] | I"):
        table.add_column(escape(header) + "\n[dim](paper)[/dim]", justify="right")
    for case in result.cases:
        paper = study.paper.get(case.suspension, {}).get(case.direction, {})
        bound = case.optimization.at_bound

        level_name = next(n for n in case.parameters if n != "k")

        def cell(value, fmt, key, name=None):
            text = fmt.format(value)
            if name is not None and name in bound:
                text += " [yellow]*[/yellow]"
            if key in paper:
                paper_fmt = "{:.3f} A" if key == "command" else fmt  # the paper gives currents in A
                deviation = ""
                if key in ("rms_relative_displacement_m", "weighted_rms_acceleration_m_s2", "k") or (
                        key == level_name and key != "command"):
                    deviation = f", {100 * (value / paper[key] - 1):+.1f} %"
                elif key == "improvement_percent":
                    deviation = f", {value - paper[key]:+.1f} pt"
                text += f"\n[dim]({paper_fmt.format(paper[key])}{deviation})[/dim]"
            return text

        level_unit = {"c": "", "c_sky": "", "command": f" {case.units.get('command', '')}"}.get(level_name, "")
        level_fmt = "{:.3f}" + level_unit if level_name == "command" else "{:.1f}"
        improvement = "-" if case.suspension == "passive" else cell(case.improvement_percent, "{:.1f}",
                                                                    "improvement_percent")
        table.add_row(
            case.suspension, case.direction,
            cell(case.rms_relative_displacement_m, "{:.5f}", "rms_relative_displacement_m"),
            cell(case.weighted_rms_acceleration_m_s2, "{:.4f}", "weighted_rms_acceleration_m_s2"),
            improvement,
            cell(case.parameters["k"], "{:.1f}", "k", "k"),
            cell(case.parameters[level_name], level_fmt, level_name, level_name),
        )
    console.print(table)

    totals = Table(title="Vibration total value a_V = sqrt(a_wx^2 + a_wy^2) (Eq. 30, comfort, k = 1) "
                         "and ISO 2631-1 Annex C comfort class")
    totals.add_column("suspension")
    totals.add_column(escape("a_V [m/s^2]"), justify="right")
    totals.add_column("comfort")
    paper_totals = study.paper.get("total_values", {})
    for t in result.total_values:
        p = paper_totals.get(t.suspension)
        a = f"{t.a_v_m_s2:.4f}" + (
            f" [dim](paper {p['a_v_m_s2']:.4f}, {100 * (t.a_v_m_s2 / p['a_v_m_s2'] - 1):+.1f} %)[/dim]" if p else "")
        c = t.comfort + (f" [dim](paper: {p['comfort']})[/dim]" if p else "")
        totals.add_row(t.suspension, a, c)
    console.print(totals)
    # Variants may add tables of their own (the 3-DOF plate: rotation, modes, comparison).
    for table in getattr(result, "extra_tables", lambda: ())():
        console.print(table)


def table_csv(result) -> str:
    """Table 1 of a reproduced study as CSV text (one row per case, :data:`CSV_COLUMNS`)."""
    study = result.study
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=CSV_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for case in result.cases:
        p = case.parameters
        paper = study.paper.get(case.suspension, {}).get(case.direction, {})
        writer.writerow({
            "variant": result.variant, "suspension": case.suspension, "direction": case.direction,
            "model": case.model, "k_N_per_m": repr(p["k"]) if "k" in p else "",
            "c_N_s_per_m": repr(p["c"]) if "c" in p else "",
            "c_sky_N_s_per_m": repr(p["c_sky"]) if "c_sky" in p else "",
            "command": repr(p["command"]) if "command" in p else "",
            "command_unit": case.units.get("command", "") if "command" in p else "",
            "rms_relative_displacement_m": repr(case.rms_relative_displacement_m),
            "weighted_rms_acceleration_m_s2": repr(case.weighted_rms_acceleration_m_s2),
            "improvement_percent": repr(case.improvement_percent),
            "objective": repr(float(case.optimization.fun)), "evaluations": case.optimization.nfev,
            "parameter_set": case.parameter_set or "", "force_scale": "" if case.force_scale is None else repr(case.force_scale),
            "paper_k": paper.get("k", ""), "paper_c_or_command": paper.get("c", paper.get("command", "")),
            "paper_rms_relative_displacement_m": paper.get("rms_relative_displacement_m", ""),
            "paper_weighted_rms_acceleration_m_s2": paper.get("weighted_rms_acceleration_m_s2", ""),
            "paper_improvement_percent": paper.get("improvement_percent", ""),
        })
    return buffer.getvalue()


def write_json(result, path) -> Path:
    """The reproduction's JSON document (:meth:`StudyResult.to_dict`), written atomically."""
    write_json_atomic(path, result.to_dict())
    return Path(os.fspath(path))


def write_outputs(result, out_dir, *, figures: bool = True) -> list[Path]:
    """Write the JSON, the CSV of Table 1 and (optionally) the figures into `out_dir`.

    Parameters
    ----------
    result : StudyResult
        The reproduction.
    out_dir : path
        Output folder; created if missing.
    figures : bool, default True
        Also write the figures (:func:`platform_suspension.report.figures.study_figures`).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    out = Path(os.fspath(out_dir))
    out.mkdir(parents=True, exist_ok=True)
    stem = result.variant.replace("-", "_")
    written = [write_json(result, out / f"reproduction_{stem}.json")]
    csv_path = out / f"table1_{stem}.csv"
    write_text_atomic(csv_path, table_csv(result))
    written.append(csv_path)
    comparison_csv = getattr(result, "comparison_csv", None)
    if comparison_csv is not None:
        comparison_path = out / f"comparison_{stem}.csv"
        write_text_atomic(comparison_path, comparison_csv())
        written.append(comparison_path)
    if figures:
        figure_dir = out / f"figures_{stem}"
        figure_dir.mkdir(exist_ok=True)
        # A variant with models of its own draws its own figures (the plate is not two 1-DOF units).
        variant_figures = getattr(result, "study_figures", None)
        if variant_figures is not None:
            written.extend(variant_figures(figure_dir))
        else:
            from .figures import study_figures

            written.extend(study_figures(result, figure_dir))
    return written
