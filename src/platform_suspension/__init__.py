"""platform-suspension: passive, semi-active and MR suspensions of operator platforms.

Layers (imports go one way): ``models``, ``excitation``, ``iso2631``, ``optimization`` (leaves)
-> ``simulation`` -> ``platforms`` -> ``study`` -> ``report`` -> ``cli``.
"""

import os
from importlib.metadata import PackageNotFoundError, version

from threadpoolctl import threadpool_limits

# Linear algebra on one thread. The package parallelises over designs (numba's threads) and
# records (Dask); a multi-threaded BLAS would make its numbers depend, in their last bits, on the
# machine's core count (its dot and matrix products sum in another order), and its idle threads
# spin on the cores the designs run on. The variable holds for a BLAS loaded later (scipy's);
# threadpoolctl sets one already loaded (numpy imported before this package).
os.environ["OPENBLAS_NUM_THREADS"] = "1"
threadpool_limits(limits=1, user_api="blas")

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
