"""Suspension models of one platform unit and the MR damper parameter sets they use.

:class:`Passive` (Eq. 1-2), :class:`Skyhook` (Eq. 3-7), :class:`MRBoucWen` (Eq. 8-15) and
:class:`MRLuGre` (Eq. 16-26) are frozen dataclasses of design parameters; damper parameter
sets are TOML data files (:func:`load_parameter_set`, :func:`available_parameter_sets`).
"""

from .defaults import DEFAULT_BOUC_WEN_SET, DEFAULT_LUGRE_SET
from .suspensions import (
    SPRINGS_PER_UNIT,
    SUSPENSION_TYPES,
    CommandRangeWarning,
    MRBoucWen,
    MRLuGre,
    Passive,
    Skyhook,
)
from .parameter_sets import (
    DATA_DIR,
    SCALED_PARAMETERS,
    DamperParameterSet,
    available_parameter_sets,
    load_parameter_set,
)

__all__ = [
    "CommandRangeWarning",
    "DATA_DIR",
    "DEFAULT_BOUC_WEN_SET",
    "DEFAULT_LUGRE_SET",
    "DamperParameterSet",
    "MRBoucWen",
    "MRLuGre",
    "Passive",
    "SCALED_PARAMETERS",
    "SPRINGS_PER_UNIT",
    "SUSPENSION_TYPES",
    "Skyhook",
    "available_parameter_sets",
    "load_parameter_set",
]
