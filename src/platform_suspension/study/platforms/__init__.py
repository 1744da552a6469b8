"""A study's platforms: what a design means on each platform and how a batch of designs is evaluated.

:data:`PLATFORMS` maps a study's ``platform`` name to its class; each class builds itself
from the study's ``[platform]`` table (``from_options``), turns the study's cases into
:class:`~platform_suspension.optimization.Problem` objects (objective arrays for a batch of
designs, through ``simulate_batch`` / ``simulate_plate_batch``) and an optimum into the
numbers and time histories a report needs (through ``simulate`` / ``simulate_plate``).
Any other ``platform`` is a platform file (:mod:`platform_suspension.platforms`: a path or a
packaged name) read by :class:`~.file_platform.FilePlatform`.
"""

from ..._lazy import lazy_names

# Each name loads its module on first use, so that reading a study or platform file imports
# neither the platform classes nor the compiled models they use.
_load = lazy_names(__name__, globals(), {
    "base": ("MODEL_VARIABLES", "MR_MODELS", "OBJECTIVES", "VARIABLE_UNITS", "CaseOutcome", "Direction", "History",
             "OptimisationUnit", "OptimumRun", "SuspensionCase"),
    "file_platform": ("FilePlatform",),
    "plate": ("PlateEvaluation", "PlatePlatform", "direction_view"),
    "two_unit": ("TwoUnitEvaluation", "TwoUnitPlatform"),
}, aliases={"PLATE_OBJECTIVE_NOTE": ("plate", "OBJECTIVE_NOTE")})


def __getattr__(name):
    if name != "PLATFORMS":
        return _load(name)
    from .plate import PlatePlatform
    from .two_unit import TwoUnitPlatform

    # Platform name (the study file's ``[study] platform``) -> platform class, made once.
    globals()[name] = {platform.name: platform for platform in (TwoUnitPlatform, PlatePlatform)}
    return globals()[name]


__all__ = [
    "CaseOutcome", "Direction", "FilePlatform", "History", "MODEL_VARIABLES", "MR_MODELS", "OBJECTIVES", "OptimisationUnit",
    "OptimumRun", "PLATE_OBJECTIVE_NOTE", "PLATFORMS", "PlateEvaluation", "PlatePlatform", "SuspensionCase",
    "TwoUnitEvaluation", "TwoUnitPlatform", "VARIABLE_UNITS", "direction_view",
]
