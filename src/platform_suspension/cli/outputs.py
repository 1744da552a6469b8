"""Shared by `reproduce` and `study run`: run studies, print their tables, write their files."""

from __future__ import annotations

import sys
import time

import click

from ..errors import InputError


def check_options(seed: int, json_file) -> None:
    """One-line errors for a negative seed or a --json file in a folder that does not exist."""
    if seed < 0:
        raise InputError(f"--seed must be a non-negative integer, got {seed}; use e.g. --seed 0")
    if json_file is not None and not json_file.resolve().parent.is_dir():
        raise InputError(f"folder of --json {str(json_file)!r} does not exist; create it or choose another path")


def progress_bars(quiet: bool):
    """Progress bars on standard error when it is a terminal and not `quiet`."""
    if quiet or not sys.stderr.isatty():
        return None
    from ..report import ProgressBars

    return ProgressBars()


def run_and_report(studies, *, record=None, out_dir=None, json_file=None, seed: int = 0, figures: bool = True,
                   quiet: bool = False) -> list:
    """Run each study (a later one compares with an earlier one it names), print, write; return the results."""
    from ..report import print_report, write_json, write_outputs
    from ..study import run_study

    check_options(seed, json_file)
    progress = progress_bars(quiet)
    results, written = [], []
    by_path = {}
    started = time.perf_counter()
    for definition in studies:
        compare = None
        if definition.compare_with is not None and definition.compare_with in by_path:
            compare = by_path[definition.compare_with]  # reuse the finished study instead of running it again
        result = run_study(definition, record, seed=seed, progress=progress, compare=compare)
        by_path[definition.path] = result
        results.append(result)
        print_report(result)
        if out_dir is not None:
            written.extend(write_outputs(result, out_dir, figures=figures))
    elapsed = time.perf_counter() - started
    if json_file is not None:
        if len(results) == 1:
            write_json(results[0], json_file)
        else:
            from .._io import write_json_atomic

            write_json_atomic(json_file, {"variants": [r.to_dict() for r in results]})
        written.append(json_file)
    click.echo(f"optimised {sum(len(r.cases) for r in results)} cases in {elapsed:.1f} s")
    for path in written:
        click.echo(f"  wrote {path}")
    if out_dir is not None:
        click.echo(f"outputs written to {out_dir.resolve()}")
    elif json_file is not None:
        click.echo(f"JSON written to {json_file}")
    sys.stdout.flush()
    return results
