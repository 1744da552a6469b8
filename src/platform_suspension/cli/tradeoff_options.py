"""Options shared by `pareto` and `fleet`: search intervals, parameters and the scheduler."""

from __future__ import annotations

import math

import click

from ..errors import InputError

__all__ = ["parse_intervals", "parse_params", "scheduler_option", "interval_option"]


def scheduler_option(command):
    """Decorator adding ``--scheduler`` (keyword argument scheduler)."""
    return click.option(
        "--scheduler", default="local", show_default=True, metavar="local|dask|ADDRESS",
        help="Where the simulations run: local (this process, all cores), dask (a local cluster of 2 "
             "worker processes) or the address of a running Dask scheduler, e.g. tcp://host:8786.",
    )(command)


def interval_option(command):
    """Decorator adding ``--interval NAME=LO:HI`` (repeatable; keyword argument intervals)."""
    return click.option(
        "--interval", "intervals", multiple=True, metavar="NAME=LO:HI",
        help="Search interval of a design variable (repeat), e.g. --interval c=200:2500; default the study's.",
    )(command)


def parse_intervals(items) -> dict[str, tuple[float, float]]:
    """``("c=200:2500", ...)`` -> ``{"c": (200.0, 2500.0)}`` with one-line errors."""
    out: dict[str, tuple[float, float]] = {}
    for item in items:
        name, sep, text = item.partition("=")
        lo_text, colon, hi_text = text.partition(":")
        name = name.strip()
        if not sep or not colon or not name:
            raise InputError(f"--interval {item!r} is not NAME=LO:HI; write e.g. --interval c=200:2500")
        try:
            lo, hi = float(lo_text), float(hi_text)
        except ValueError:
            raise InputError(f"--interval {item!r}: bounds must be numbers; write e.g. --interval c=200:2500") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise InputError(f"--interval {item!r}: give finite bounds with LO < HI")
        if name in out:
            raise InputError(f"--interval {name} is given twice; give each interval once")
        out[name] = (lo, hi)
    return out


def parse_params(items) -> dict[str, float]:
    """``("k=4000", ...)`` -> ``{"k": 4000.0}`` with one-line errors."""
    out: dict[str, float] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise InputError(f"--param {item!r} is not NAME=VALUE; write e.g. --param k=4119.7")
        try:
            value = float(text)
        except ValueError:
            raise InputError(f"--param {name}={text!r} is not a number; give a value in SI units") from None
        if not math.isfinite(value):
            raise InputError(f"--param {name} must be finite, got {text!r}")
        if name in out:
            raise InputError(f"--param {name} is given twice; give each parameter once")
        out[name] = value
    return out
