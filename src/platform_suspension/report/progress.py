"""Progress bars for long runs (rich, on standard error), as the study driver's ``progress``."""

from __future__ import annotations

import contextlib


class ProgressBars:
    """``progress(label, total)`` -> context manager yielding ``advance(generation, best)``.

    One transient bar per optimisation on standard error, showing the best f_op so far.
    Pass an instance as ``run_study(..., progress=ProgressBars())``.
    """

    @contextlib.contextmanager
    def __call__(self, label: str, total: int):
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

        columns = (TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                   TextColumn("best f_op {task.fields[best]}"), TimeElapsedColumn())
        with Progress(*columns, console=Console(stderr=True), transient=True) as bar:
            task = bar.add_task(label, total=total, best="-")

            def advance(generation: int, best: float) -> None:
                bar.update(task, completed=generation, best=f"{best:.5f}")

            yield advance
