"""Platforms as data: the packaged platform files (``data/*.toml``) and their one loader.

A platform is a TOML file (:mod:`.files`): coordinates and a mass matrix, the record axes its
base moves in, elements (springs, dampers of any model, end stops) on relative coordinates, and
outputs. :func:`load_platform` reads a packaged name (``"seat"``) or a path into a
:class:`~platform_suspension.simulation.structure.Structure`, which any analysis of
:mod:`platform_suspension.simulation` runs. A new platform is a data file. What a design means
in a study of a platform (``TwoUnitPlatform``, ``PlatePlatform``, ``FilePlatform``, ``PLATFORMS``)
is :mod:`platform_suspension.study.platforms`.
"""

from .._lazy import lazy_names

# The loader loads on first use, so that importing the package imports no compiled model.
_load = lazy_names(__name__, globals(), {
    "files": ("DATA_DIR", "load_platform", "packaged_platforms", "parse_platform", "platform_path"),
})


def __getattr__(name):
    try:
        return _load(name)
    except AttributeError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r} (the platform files and their loader; "
                             "a study's platforms, PLATFORMS and TwoUnitPlatform, PlatePlatform, FilePlatform, "
                             "are in platform_suspension.study.platforms)") from None


__all__ = ["DATA_DIR", "load_platform", "packaged_platforms", "parse_platform", "platform_path"]
