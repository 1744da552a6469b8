"""ISO 2631-1 Annex B health guidance: caution zone and allowable daily exposure.

References
----------
.. [1] ISO 2631-1:1997, 6.3.2 (VDV) and Annex B (health guidance, Eq. B.1, B.2, Figure B.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

from .._validate import nonnegative_number
from ..errors import InputError

__all__ = [
    "AllowableExposure",
    "HEALTH_GUIDANCE_8H",
    "HEALTH_GUIDANCE_VDV",
    "HealthGuidance",
    "allowable_daily_exposure",
    "allowable_daily_exposure_vdv",
    "caution_zone_boundaries",
    "health_guidance_zone",
    "health_guidance_zone_vdv",
]

_T8_H = 8.0  # reference duration of the daily exposure [h]
_T8_S = _T8_H * 3600.0

#: Health guidance caution zone (ISO 2631-1 Annex B, Figure B.1) as boundary values of the
#: weighted RMS acceleration at an 8 h daily exposure [m/s^2], (lower, upper), for each time
#: dependence, taken from secondary sources rather than read from the standard's figure:
#: - Eq. B.1 (a_w T^(1/2) = const): 0.45 / 0.90 m/s^2, the 8 h reading of Figure B.1 most
#:   often quoted in the literature; a reading of 0.43 / 0.87 m/s^2 also circulates. Pass
#:   ``boundaries_8h`` to the functions below to use another reading.
#: - Eq. B.2 (a_w T^(1/4) = const): derived from the zone's VDV boundaries 8.5 / 17
#:   m/s^1.75 (ISO 2631-1 Annex B) through the estimated VDV 1.4 a_w T^(1/4) at T = 8 h =
#:   28 800 s: 0.466 / 0.932 m/s^2, the 0.47 / 0.93 m/s^2 that published assessments quote
#:   as the 8 h bounds (e.g. Orelaja et al. 2019, J. Healthc. Eng., doi:10.1155/2019/5723830).
HEALTH_GUIDANCE_VDV: tuple[float, float] = (8.5, 17.0)
HEALTH_GUIDANCE_8H: Mapping[str, tuple[float, float]] = MappingProxyType(
    {
        "B.1": (0.45, 0.90),
        "B.2": tuple(v / (1.4 * _T8_S**0.25) for v in HEALTH_GUIDANCE_VDV),
    }
)
_EXPONENT = {"B.1": 0.5, "B.2": 0.25}

# Durations covered by Figure B.1 [h]; the guidance rests mainly on 4 h to 8 h exposures.
_FIGURE_RANGE_H = (10.0 / 60.0, 24.0)


@dataclass(frozen=True)
class HealthGuidance:
    """Position of an exposure relative to the ISO 2631-1 health guidance caution zone.

    Attributes
    ----------
    equation : str
        "B.1", "B.2" (weighted RMS [m/s^2]) or "VDV" (daily VDV [m/s^1.75]).
    value : float
        The evaluated magnitude (a_w or VDV).
    exposure_h : float
        Daily exposure duration [h] (8 for the VDV form, whose value is the daily dose).
    lower, upper : float
        Zone boundaries at that duration, in the unit of `value`.
    zone : str
        "below caution zone", "within caution zone" or "above caution zone".
    """

    equation: str
    value: float
    exposure_h: float
    lower: float
    upper: float
    zone: str


@dataclass(frozen=True)
class AllowableExposure:
    """Daily exposure durations [h] at which the caution-zone boundaries are reached.

    Attributes
    ----------
    lower_h : float
        Duration at which the exposure enters the caution zone [h] (inf for no vibration).
    upper_h : float
        Duration at which it leaves the zone above (health risks likely) [h].
    equation : str
        "B.1", "B.2" or "VDV".
    """

    lower_h: float
    upper_h: float
    equation: str

    @property
    def within_figure_range(self) -> tuple[bool, bool]:
        """Whether each duration lies within the 10 min - 24 h span of Figure B.1."""
        lo, hi = _FIGURE_RANGE_H
        return (lo <= self.lower_h <= hi, lo <= self.upper_h <= hi)


def _equation(equation: str) -> str:
    key = str(equation).upper().removeprefix("EQ.").strip()
    if key not in _EXPONENT:
        raise InputError(f"unknown health guidance equation {equation!r}; use 'B.1' or 'B.2'")
    return key


def _exposure_hours(exposure_h) -> float:
    t = float(exposure_h)
    lo, hi = _FIGURE_RANGE_H
    if not math.isfinite(t) or not lo <= t <= hi:
        raise InputError(
            f"daily exposure {exposure_h!r} h is outside the 10 min - 24 h range of the ISO 2631-1 "
            f"health guidance (Figure B.1); give a duration between {lo:.3g} and {hi:g} h"
        )
    return t


def _zone(value: float, lower: float, upper: float) -> str:
    if value < lower:
        return "below caution zone"
    if value > upper:
        return "above caution zone"
    return "within caution zone"


def caution_zone_boundaries(exposure_h: float, equation: str = "B.1",
                            boundaries_8h: tuple[float, float] | None = None) -> tuple[float, float]:
    """Lower and upper boundary of the health guidance caution zone at a daily duration.

    a(T) = a(8 h) (8 h / T)^e, e = 1/2 for Eq. B.1 (a_w T^(1/2) = const) and 1/4 for Eq. B.2
    (a_w T^(1/4) = const), from the 8 h values in :data:`HEALTH_GUIDANCE_8H`: Eq. B.1
    0.45 / 0.90 m/s^2 (the most often quoted 8 h reading of ISO 2631-1 Figure B.1; 0.43 /
    0.87 m/s^2 also circulates), Eq. B.2 0.466 / 0.932 m/s^2 (the VDV boundaries 8.5 / 17
    m/s^1.75 through the estimated VDV 1.4 a_w T^(1/4)). The guidance rests mainly on exposures of 4 h to 8 h; Figure B.1 spans
    10 min to 24 h, and durations outside that span are refused.

    Parameters
    ----------
    exposure_h : float
        Daily exposure duration T [h], 10 min to 24 h.
    equation : {"B.1", "B.2"}
        Time dependence.
    boundaries_8h : tuple of float, optional
        (lower, upper) at 8 h [m/s^2] to use instead of :data:`HEALTH_GUIDANCE_8H`.

    Returns
    -------
    tuple of float
        (lower, upper) weighted RMS acceleration [m/s^2].

    References
    ----------
    .. [1] ISO 2631-1:1997, Annex B (Eq. B.1, B.2, Figure B.1).
    """
    key = _equation(equation)
    t = _exposure_hours(exposure_h)
    scale = (_T8_H / t) ** _EXPONENT[key]
    lower8, upper8 = _boundaries(key, boundaries_8h)
    return lower8 * scale, upper8 * scale


def _boundaries(key: str, boundaries_8h) -> tuple[float, float]:
    if boundaries_8h is None:
        return HEALTH_GUIDANCE_8H[key]
    try:
        lower, upper = (float(v) for v in boundaries_8h)
    except (TypeError, ValueError):
        raise InputError(
            f"boundaries_8h must be two numbers (lower, upper) in m/s^2, got {boundaries_8h!r}"
        ) from None
    if not (math.isfinite(lower) and math.isfinite(upper) and 0.0 < lower < upper):
        raise InputError(f"boundaries_8h must satisfy 0 < lower < upper, got {boundaries_8h!r}")
    return lower, upper


def health_guidance_zone(a_w: float, exposure_h: float, equation: str = "B.1",
                         boundaries_8h: tuple[float, float] | None = None) -> HealthGuidance:
    """Where a daily exposure lies relative to the ISO 2631-1 health guidance caution zone.

    Below the zone health effects have not been clearly documented; within it caution with
    respect to potential health risks is indicated; above it health risks are likely. Use
    the dominant axis with the health multiplying factors (1.4 a_wx, 1.4 a_wy, a_wz).
    Boundaries: :func:`caution_zone_boundaries`.

    Parameters
    ----------
    a_w : float
        Weighted RMS acceleration, factor applied [m/s^2].
    exposure_h : float
        Daily exposure duration [h], 10 min to 24 h.
    equation : {"B.1", "B.2"}
        Time dependence.
    boundaries_8h : tuple of float, optional
        (lower, upper) at 8 h [m/s^2] to use instead of :data:`HEALTH_GUIDANCE_8H`.

    Returns
    -------
    HealthGuidance

    References
    ----------
    .. [1] ISO 2631-1:1997, Annex B (Figure B.1).
    """
    a = nonnegative_number(a_w, "weighted acceleration a_w [m/s^2]")
    lower, upper = caution_zone_boundaries(exposure_h, equation, boundaries_8h)
    return HealthGuidance(_equation(equation), a, float(exposure_h), lower, upper, _zone(a, lower, upper))


def allowable_daily_exposure(a_w: float, equation: str = "B.1",
                             boundaries_8h: tuple[float, float] | None = None) -> AllowableExposure:
    """Daily exposure durations at which `a_w` reaches the lower and upper zone boundary.

    T = 8 h (a(8 h) / a_w)^(1/e), e = 1/2 (Eq. B.1) or 1/4 (Eq. B.2), with the 8 h boundary
    values of :data:`HEALTH_GUIDANCE_8H`. Durations outside 10 min - 24 h are extrapolations
    beyond Figure B.1 (see :attr:`AllowableExposure.within_figure_range`).

    Parameters
    ----------
    a_w : float
        Weighted RMS acceleration, factor applied [m/s^2].
    equation : {"B.1", "B.2"}
        Time dependence.
    boundaries_8h : tuple of float, optional
        (lower, upper) at 8 h [m/s^2] to use instead of :data:`HEALTH_GUIDANCE_8H`.

    Returns
    -------
    AllowableExposure
        Durations [h]; inf for a_w = 0.

    References
    ----------
    .. [1] ISO 2631-1:1997, Annex B (Eq. B.1, B.2, Figure B.1).
    """
    key = _equation(equation)
    a = nonnegative_number(a_w, "weighted acceleration a_w [m/s^2]")
    lower8, upper8 = _boundaries(key, boundaries_8h)
    p = 1.0 / _EXPONENT[key]
    if a == 0.0:
        return AllowableExposure(math.inf, math.inf, key)
    return AllowableExposure(_T8_H * (lower8 / a) ** p, _T8_H * (upper8 / a) ** p, key)


def health_guidance_zone_vdv(vdv_daily: float) -> HealthGuidance:
    """Where a daily vibration dose value lies relative to the caution zone, 8.5-17 m/s^1.75.

    Parameters
    ----------
    vdv_daily : float
        VDV of the whole day's exposure [m/s^1.75] (dominant axis, factors applied). The VDVs
        of several periods combine as (sum VDV_i^4)^(1/4).

    Returns
    -------
    HealthGuidance
        With equation "VDV" and exposure_h 8 (the boundaries do not depend on duration).

    References
    ----------
    .. [1] ISO 2631-1:1997, Annex B.
    """
    v = nonnegative_number(vdv_daily, "vibration dose value [m/s^1.75]")
    lower, upper = HEALTH_GUIDANCE_VDV
    return HealthGuidance("VDV", v, _T8_H, lower, upper, _zone(v, lower, upper))


def allowable_daily_exposure_vdv(vdv_value: float, duration_s: float) -> AllowableExposure:
    """Daily exposure durations until a steady exposure's VDV reaches 8.5 and 17 m/s^1.75.

    A VDV measured over `duration_s` of a stationary exposure grows as the fourth root of
    time (VDV^4 is additive), so the boundary VDV_b is reached after
    T = duration_s (VDV_b / vdv_value)^4.

    Parameters
    ----------
    vdv_value : float
        VDV measured over `duration_s` [m/s^1.75] (factors applied).
    duration_s : float
        Measurement duration [s].

    Returns
    -------
    AllowableExposure
        Durations [h]; inf for a zero VDV.

    References
    ----------
    .. [1] ISO 2631-1:1997, 6.3.2 and Annex B.
    """
    v = nonnegative_number(vdv_value, "vibration dose value [m/s^1.75]")
    t = float(duration_s)
    if not math.isfinite(t) or t <= 0.0:
        raise InputError(f"measurement duration must be a positive number of seconds, got {duration_s!r}")
    if v == 0.0:
        return AllowableExposure(math.inf, math.inf, "VDV")
    lower, upper = HEALTH_GUIDANCE_VDV
    return AllowableExposure(t * (lower / v) ** 4 / 3600.0, t * (upper / v) ** 4 / 3600.0, "VDV")

