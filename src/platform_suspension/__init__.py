"""platform-suspension: passive, semi-active and MR suspensions of operator platforms.

Layers (imports go one way): ``models``, ``excitation``, ``iso2631``, ``optimization`` (leaves)
-> ``simulation`` -> ``platforms`` -> ``study`` -> ``report`` -> ``cli``.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("platform-suspension")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0"


def __getattr__(name):
    # `platform_suspension.simulate` without importing numba at package import time.
    if name == "simulate":
        from .simulation import simulate

        return simulate
    raise AttributeError(f"module 'platform_suspension' has no attribute {name!r}")


__all__ = ["simulate", "__version__"]
