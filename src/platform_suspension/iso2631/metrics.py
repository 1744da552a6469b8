"""Former home of the ISO 2631-1 evaluation quantities, kept so existing imports still work.

The quantities now live in :mod:`.quantities`, :mod:`.comfort`, :mod:`.health`,
:mod:`.directive` and :mod:`.evaluation`; import them from :mod:`platform_suspension.iso2631`.
"""

from .comfort import COMFORT_BANDS, MULTIPLYING_FACTORS, comfort_class, comfort_reactions, total_value
from .directive import (
    A8_ACTION_VALUE,
    A8_LIMIT_VALUE,
    VDV_ACTION_VALUE,
    VDV_LIMIT_VALUE,
    DailyExposure,
    daily_exposure_a8,
)
from .evaluation import DEFAULT_WEIGHTINGS, AxisEvaluation, RecordEvaluation, evaluate_axis, evaluate_record
from .health import (
    HEALTH_GUIDANCE_8H,
    HEALTH_GUIDANCE_VDV,
    AllowableExposure,
    HealthGuidance,
    allowable_daily_exposure,
    allowable_daily_exposure_vdv,
    caution_zone_boundaries,
    health_guidance_zone,
    health_guidance_zone_vdv,
)
from .quantities import BASIC_METHOD_CREST_FACTOR, crest_factor, mtvv, rms, running_rms, vdv, weighted_rms

__all__ = [
    "A8_ACTION_VALUE", "A8_LIMIT_VALUE", "AllowableExposure", "AxisEvaluation", "BASIC_METHOD_CREST_FACTOR",
    "COMFORT_BANDS", "DEFAULT_WEIGHTINGS", "DailyExposure", "HEALTH_GUIDANCE_8H", "HEALTH_GUIDANCE_VDV",
    "HealthGuidance", "MULTIPLYING_FACTORS", "RecordEvaluation", "VDV_ACTION_VALUE", "VDV_LIMIT_VALUE",
    "allowable_daily_exposure", "allowable_daily_exposure_vdv", "caution_zone_boundaries", "comfort_class",
    "comfort_reactions", "crest_factor", "daily_exposure_a8", "evaluate_axis", "evaluate_record",
    "health_guidance_zone", "health_guidance_zone_vdv", "mtvv", "rms", "running_rms", "total_value", "vdv",
    "weighted_rms",
]
