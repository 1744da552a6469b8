"""Checks of numbers and arrays shared by every package.

One place for the checks that turn bad input into an :class:`~platform_suspension.errors.InputError`
with a one-line "problem; fix" message, so the same mistake reads the same everywhere.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import InputError

__all__ = ["design_columns", "finite_samples", "substep_count", "nonnegative_number", "positive_number", "sampling_rate"]


def finite_samples(signal, what: str = "signal") -> np.ndarray:
    """`signal` as a float array, checked to be non-empty and finite.

    Parameters
    ----------
    signal : array_like
        Samples [any unit], any shape with at least one element.
    what : str, default "signal"
        Name of the quantity, used in the error message.

    Returns
    -------
    numpy.ndarray
        The samples, float64 (no copy when already float64).

    Raises
    ------
    InputError
        A scalar, an empty array, or NaN / inf values.
    """
    x = np.asarray(signal, dtype=float)
    if x.ndim == 0 or x.size == 0:
        raise InputError(f"{what} must be a non-empty array of samples; pass the whole record")
    if not np.all(np.isfinite(x)):
        raise InputError(f"{what} contains NaN or inf; clean or remove those samples")
    return x


def sampling_rate(fs) -> float:
    """`fs` as a float, checked to be a finite positive sampling rate [1/s].

    Raises
    ------
    InputError
        Not a number, not finite, or not positive.
    """
    try:
        value = float(fs)
    except (TypeError, ValueError):
        raise InputError(f"sampling rate must be a number, got {fs!r}; pass fs in samples per second") from None
    if not math.isfinite(value) or value <= 0.0:
        raise InputError(f"sampling rate must be a positive number, got {fs!r}; pass fs in samples per second")
    return value


def nonnegative_number(value, what: str) -> float:
    """`value` as a float, checked to be finite and >= 0; `what` names it (with its unit).

    Raises
    ------
    InputError
        Not a number, not finite, or negative.
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number, got {value!r}") from None
    if not math.isfinite(v) or v < 0.0:
        raise InputError(f"{what} must be finite and non-negative, got {value!r}")
    return v


def positive_number(value, what: str, unit: str) -> float:
    """`value` as a float, checked to be finite and > 0; the message names `what` in `unit`.

    Raises
    ------
    InputError
        Not a number, not finite, or not positive.
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a positive number of {unit}, got {value!r}") from None
    if not math.isfinite(v) or v <= 0.0:
        raise InputError(f"{what} must be a positive number of {unit}, got {value!r}")
    return v


def substep_count(substeps) -> int:
    """`substeps` (integration sub-steps per sample interval) as an int, checked to be whole and >= 1.

    Raises
    ------
    InputError
        Not a whole number, or below 1.
    """
    if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)) or substeps < 1:
        raise InputError(f"substeps must be a whole number >= 1, got {substeps!r}")
    return int(substeps)


def design_columns(designs, allowed, owner: str) -> tuple[dict[str, np.ndarray], int]:
    """The candidates of a batch, ``{design variable: values}``, checked: known names, finite
    1-D arrays of one length.

    Parameters
    ----------
    designs : mapping of str to array_like
    allowed : sequence of str
        The design variables `owner` has.
    owner : str
        What has them (e.g. the model's class name), for the messages.

    Returns
    -------
    columns : dict of str to numpy.ndarray
    n : int
        The number of candidates.

    Raises
    ------
    InputError
        Not a non-empty mapping, an unknown name, a value that is not a non-empty 1-D array of
        numbers, unequal lengths, a non-finite value.
    """
    from collections.abc import Mapping

    if not isinstance(designs, Mapping) or not designs:
        raise InputError(f"designs must map design variable names to arrays, e.g. {{'{allowed[0]}': [...]}}")
    columns: dict[str, np.ndarray] = {}
    n = None
    for name, values in designs.items():
        if name not in allowed:
            raise InputError(f"{owner} has no design variable {name!r}; its design variables are {', '.join(allowed)}")
        try:
            arr = np.asarray(values, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"design variable {name!r} must be an array of numbers") from None
        if arr.ndim != 1 or arr.size == 0:
            raise InputError(f"design variable {name!r} must be a non-empty 1-D array, got shape {arr.shape}")
        if n is not None and arr.size != n:
            raise InputError(f"design variable {name!r} has {arr.size} values, the others {n}; "
                             "give one value per candidate each")
        if not np.all(np.isfinite(arr)):
            raise InputError(f"candidate {int(np.flatnonzero(~np.isfinite(arr))[0])}: {name} is not finite; "
                             "give finite values")
        n = arr.size
        columns[name] = arr
    return columns, int(n)
