"""ISO 2631-1 vibration total value and the Annex C comfort reactions.

References
----------
.. [1] ISO 2631-1:1997, 6.5 (Eq. 10, total value), 7.2.3 and 8.2 (multiplying factors),
   Annex C (comfort reactions).
"""

from __future__ import annotations

import math
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ..errors import InputError

__all__ = ["COMFORT_BANDS", "MULTIPLYING_FACTORS", "comfort_class", "comfort_reactions", "total_value"]

#: Multiplying factors (kx, ky, kz) for a seated person, seat surface: comfort (8.2, all 1)
#: and health (7.2.3: 1.4 horizontal, 1 vertical).
MULTIPLYING_FACTORS: Mapping[str, tuple[float, float, float]] = MappingProxyType(
    {"comfort": (1.0, 1.0, 1.0), "health": (1.4, 1.4, 1.0)}
)

#: ISO 2631-1 Annex C: likely reactions to the vibration total value a_v [m/s^2] in public
#: transport. (label, lower, upper): the bands overlap; the first is a_v < 0.315, the last
#: a_v > 2, every other one a closed interval.
COMFORT_BANDS: tuple[tuple[str, float, float], ...] = (
    ("not uncomfortable", 0.0, 0.315),
    ("a little uncomfortable", 0.315, 0.63),
    ("fairly uncomfortable", 0.5, 1.0),
    ("uncomfortable", 0.8, 1.6),
    ("very uncomfortable", 1.25, 2.5),
    ("extremely uncomfortable", 2.0, math.inf),
)


def total_value(a_wx, a_wy, a_wz=0.0, factors="comfort"):
    """Vibration total value a_v = sqrt(kx^2 a_wx^2 + ky^2 a_wy^2 + kz^2 a_wz^2).

    With the comfort factors (k = 1) and a_wz = 0 this is Eq. 30 of the study,
    a_V = sqrt(a_wx^2 + a_wy^2).

    Parameters
    ----------
    a_wx, a_wy, a_wz : float or array_like
        Weighted RMS accelerations [m/s^2] (broadcast together).
    factors : {"comfort", "health"} or tuple of 3 floats, default "comfort"
        Multiplying factors (kx, ky, kz), seated person, seat surface: "comfort" is
        (1, 1, 1) (ISO 2631-1 8.2), "health" is (1.4, 1.4, 1) (7.2.3).

    Returns
    -------
    float or numpy.ndarray
        a_v [m/s^2].

    References
    ----------
    .. [1] ISO 2631-1:1997, 6.5, Eq. (10); 7.2.3; 8.2.
    """
    if isinstance(factors, str):
        try:
            k = MULTIPLYING_FACTORS[factors]
        except KeyError:
            raise InputError(
                f"unknown multiplying factors {factors!r}; use 'comfort', 'health' or a tuple (kx, ky, kz)"
            ) from None
    else:
        k = tuple(float(v) for v in factors)
        if len(k) != 3 or not all(math.isfinite(v) and v >= 0.0 for v in k):
            raise InputError(f"multiplying factors must be three non-negative numbers (kx, ky, kz), got {factors!r}")
    a = [np.asarray(v, dtype=float) for v in (a_wx, a_wy, a_wz)]
    for name, v in zip(("a_wx", "a_wy", "a_wz"), a):
        if not np.all(np.isfinite(v)) or np.any(v < 0.0):
            raise InputError(f"{name} must be a finite non-negative acceleration [m/s^2]")
    value = np.sqrt(sum((ki * ai) ** 2 for ki, ai in zip(k, a)))
    return float(value) if np.ndim(value) == 0 else value


def comfort_reactions(a_v: float) -> tuple[str, ...]:
    """Annex C comfort labels whose band contains the total value `a_v` (bands overlap).

    Bands [m/s^2]: below 0.315 not uncomfortable; 0.315-0.63 a little uncomfortable;
    0.5-1 fairly uncomfortable; 0.8-1.6 uncomfortable; 1.25-2.5 very uncomfortable;
    above 2 extremely uncomfortable. Band limits belong to the band (0.315 is "a little
    uncomfortable", 2 is "very uncomfortable" only).

    Parameters
    ----------
    a_v : float
        Vibration total value [m/s^2].

    Returns
    -------
    tuple of str
        One or two labels, in increasing order of discomfort.

    References
    ----------
    .. [1] ISO 2631-1:1997, Annex C.
    """
    a = float(a_v)
    if not math.isfinite(a) or a < 0.0:
        raise InputError(f"total value must be a finite non-negative acceleration [m/s^2], got {a_v!r}")
    labels = []
    for label, lower, upper in COMFORT_BANDS:
        if lower == 0.0:
            inside = a < upper
        elif math.isinf(upper):
            inside = a > lower
        else:
            inside = lower <= a <= upper
        if inside:
            labels.append(label)
    return tuple(labels)


def comfort_class(a_v: float) -> str:
    """Annex C comfort class of `a_v` [m/s^2] as one string: a label, or two joined by " / ".

    Examples: 0.4547 -> "a little uncomfortable"; 0.55 -> "a little uncomfortable / fairly
    uncomfortable".

    References
    ----------
    .. [1] ISO 2631-1:1997, Annex C.
    """
    return " / ".join(comfort_reactions(a_v))
