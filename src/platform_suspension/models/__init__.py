"""Damper models (each defined once), suspension designs and the MR damper parameter sets.

Each damper model is one :class:`DamperModel` in its own module (``passive``, ``skyhook``,
``bouc_wen``, ``lugre``): parameters, internal states, force law and command law, which every
solver reads. A model written outside the package (see :mod:`.damper_model`) is used through
:class:`DamperSuspension`.

:class:`Passive` (Eq. 1-2), :class:`Skyhook` (Eq. 3-7), :class:`MRBoucWen` (Eq. 8-15) and
:class:`MRLuGre` (Eq. 16-26) are frozen dataclasses of design parameters; damper parameter
sets are TOML data files (:func:`load_parameter_set`, :func:`available_parameter_sets`).
"""

from .bouc_wen import BOUC_WEN
from .damper_model import PARAMETER_VECTOR_SIZE, DamperModel
from .defaults import DEFAULT_BOUC_WEN_SET, DEFAULT_LUGRE_SET
from .lugre import LUGRE
from .passive import VISCOUS
from .skyhook import SKYHOOK
from .suspensions import (
    SPRINGS_PER_UNIT,
    SUSPENSION_TYPES,
    CommandRangeWarning,
    DamperSuspension,
    MRBoucWen,
    MRLuGre,
    Passive,
    Skyhook,
    command_range_notices_silenced,
)
from .parameter_sets import (
    DATA_DIR,
    SCALED_PARAMETERS,
    DamperParameterSet,
    available_parameter_sets,
    load_parameter_set,
)

__all__ = [
    "BOUC_WEN",
    "DamperModel",
    "DamperSuspension",
    "LUGRE",
    "PARAMETER_VECTOR_SIZE",
    "SKYHOOK",
    "VISCOUS",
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
    "command_range_notices_silenced",
    "load_parameter_set",
]
