"""Checks of numbers and arrays shared by every package.

One place for the checks that turn bad input into an :class:`~platform_suspension.errors.InputError`
with a one-line "problem; fix" message, so the same mistake reads the same everywhere.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import InputError

__all__ = ["finite_samples", "nonnegative_number", "positive_number", "sampling_rate"]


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
