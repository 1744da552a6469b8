"""Platforms as data: the packaged platform files (``data/*.toml``) and their one loader.

A platform is a TOML file (:mod:`.files`): coordinates and a mass matrix, the record axes its
base moves in, elements (springs, dampers of any model, end stops) on relative coordinates, and
outputs. :func:`load_platform` reads a packaged name (``"seat"``) or a path into a
:class:`~platform_suspension.simulation.structure.Structure`, which any analysis of
:mod:`platform_suspension.simulation` runs. A new platform is a data file.
"""

from .._lazy import lazy_names

# The loader loads on first use, so that importing the package imports no compiled model.
__getattr__ = lazy_names(__name__, globals(), {
    "files": ("DATA_DIR", "load_platform", "packaged_platforms", "parse_platform", "platform_path"),
})

__all__ = ["DATA_DIR", "load_platform", "packaged_platforms", "parse_platform", "platform_path"]
