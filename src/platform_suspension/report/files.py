"""Files of a finished study: JSON, CSV of Table 1 (and of a comparison), figures; all atomic."""

from __future__ import annotations

import os
from pathlib import Path

from .._io import write_json_atomic, write_text_atomic
from .tables import table_csv


def write_json(result, path) -> Path:
    """The study's JSON document (:meth:`StudyResult.to_dict`), written atomically."""
    write_json_atomic(path, result.to_dict())
    return Path(os.fspath(path))


def write_outputs(result, out_dir, *, figures: bool = True) -> list[Path]:
    """Write the JSON, the CSV of Table 1, a comparison's CSV and (optionally) the figures.

    Parameters
    ----------
    result : StudyResult
        A finished study.
    out_dir : path
        Output folder; created if missing.
    figures : bool, default True
        Also write the figures (:func:`platform_suspension.report.figures.study_figures`),
        drawn from the result (nothing is simulated again).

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
    if result.comparison is not None:
        comparison_path = out / f"comparison_{stem}.csv"
        write_text_atomic(comparison_path, result.comparison.to_csv())
        written.append(comparison_path)
    if figures:
        from .figures import study_figures

        figure_dir = out / f"figures_{stem}"
        figure_dir.mkdir(exist_ok=True)
        written.extend(study_figures(result, figure_dir))
    return written
