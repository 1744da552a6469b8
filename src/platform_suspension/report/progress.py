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


class StepBar:
    """A progress bar over a run of steps: ``with StepBar("sizing") as step: ... step(done, total, text)``.

    The callable is what :func:`platform_suspension.study.sizing.damper_sizing` takes as
    ``progress``. Drawn on standard error when it is a terminal; silent otherwise.
    """

    def __init__(self, label: str, enabled: bool | None = None) -> None:
        import sys

        self.label = label
        self.enabled = sys.stderr.isatty() if enabled is None else bool(enabled)
        self._bar = None
        self._task = None

    def __enter__(self) -> "StepBar":
        if self.enabled:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

            self._bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                                 TimeElapsedColumn(), console=Console(stderr=True), transient=True)
            self._bar.__enter__()
            self._task = self._bar.add_task(self.label, total=None)
        return self

    def __exit__(self, *exc) -> bool:
        if self._bar is not None:
            self._bar.__exit__(*exc)
        return False

    def __call__(self, done: int, total: int, text: str) -> None:
        if self._bar is not None:
            self._bar.update(self._task, completed=done, total=total, description=text)
