"""Platforms: what a design means on each platform and how a batch of designs is evaluated.

:data:`PLATFORMS` maps a study's ``platform`` name to its class; each class builds itself
from the study's ``[platform]`` table (``from_options``), turns the study's cases into
:class:`~platform_suspension.optimization.Problem` objects (objective arrays for a batch of
designs, through ``simulate_batch`` / ``simulate_plate_batch``) and an optimum into the
numbers and time histories a report needs (through ``simulate`` / ``simulate_plate``).
Any other ``platform`` is a platform file (:mod:`.files`: a path or a packaged name) read by
:class:`~.file_platform.FilePlatform`: a new platform is a data file.
"""

# Each name loads its module on first use, so that reading a platform file (``.files``) imports
# neither the study's platform classes nor the compiled models they use.
_NAMES = {
    **dict.fromkeys(("MODEL_VARIABLES", "MR_MODELS", "OBJECTIVES", "VARIABLE_UNITS", "CaseOutcome", "Direction",
                     "History", "OptimisationUnit", "OptimumRun", "SuspensionCase"), "base"),
    "FilePlatform": "file_platform",
    "PLATE_OBJECTIVE_NOTE": "plate", "PlateEvaluation": "plate", "PlatePlatform": "plate", "direction_view": "plate",
    "TwoUnitEvaluation": "two_unit", "TwoUnitPlatform": "two_unit",
}


def __getattr__(name):
    if name == "PLATFORMS":
        from .plate import PlatePlatform
        from .two_unit import TwoUnitPlatform

        # Platform name (the study file's ``[study] platform``) -> platform class.
        value = {platform.name: platform for platform in (TwoUnitPlatform, PlatePlatform)}
    elif name in _NAMES:
        import importlib

        module = importlib.import_module(f".{_NAMES[name]}", __name__)
        value = getattr(module, "OBJECTIVE_NOTE" if name == "PLATE_OBJECTIVE_NOTE" else name)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # loaded once: later uses find it here
    return value


__all__ = [
    "CaseOutcome", "Direction", "FilePlatform", "History", "MODEL_VARIABLES", "MR_MODELS", "OBJECTIVES", "OptimisationUnit",
    "OptimumRun", "PLATE_OBJECTIVE_NOTE", "PLATFORMS", "PlateEvaluation", "PlatePlatform", "SuspensionCase",
    "TwoUnitEvaluation", "TwoUnitPlatform", "VARIABLE_UNITS", "direction_view",
]
