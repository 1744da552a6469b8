"""The package's compiled functions: numba's ``njit``, cached under a key of the sources they read.

numba keys the on-disk cache of a function on the source file that defines it. The compiled
scheme calls the damper models' laws, which live in other files; after an edit of a model
alone numba would load a scheme compiled with the old law. :func:`jit` therefore caches every
compiled function of the package in one folder named for the SHA-256 of the package's sources
that hold compiled code (``models/`` and ``simulation/``): an edit of any of them starts a fresh
folder, and the cache can never mix code compiled from two versions. The folder lies under
``NUMBA_CACHE_DIR`` (the Makefile sets it to the checkout's ``.numba_cache``); unset, under a
source checkout's ``.numba_cache`` if there is one, so that the command run directly finds what
``make kernels`` compiled; else under ``~/.cache/platform-suspension``. Folders of other versions
are left for the user to delete (``make clean``).
"""

from __future__ import annotations

import functools
import hashlib
import os
from pathlib import Path

import numba

#: The package's folders whose Python files hold compiled code (or code it calls).
COMPILED_SOURCES = ("models", "simulation")

#: numba options of every compiled function of the package: IEEE arithmetic (no fastmath),
#: division by zero gives inf or nan (caught as a divergence), not a check at every division.
OPTIONS = dict(fastmath=False, nogil=True, error_model="numpy")


@functools.cache
def sources_digest(root: Path | None = None) -> str:
    """SHA-256 of the package's compiled sources (their relative paths and contents), hex;
    `root` is the package's folder (default this package's)."""
    root = Path(__file__).parent if root is None else Path(root)
    h = hashlib.sha256()
    for folder in COMPILED_SOURCES:
        for path in sorted((root / folder).rglob("*.py")):
            h.update(str(path.relative_to(root)).encode())
            h.update(path.read_bytes())
    return h.hexdigest()


@functools.cache
def cache_folder() -> str:
    """The folder this version's compiled functions are cached in."""
    base = os.environ.get("NUMBA_CACHE_DIR") or numba.config.CACHE_DIR
    checkout = Path(__file__).resolve().parents[2] / ".numba_cache"  # a source checkout's, as make fills it
    if not base and checkout.is_dir():
        base = str(checkout)
    if not base:
        home = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        base = os.path.join(home, "platform-suspension")
    return os.path.join(base, f"platform_suspension-{sources_digest()[:16]}")


def jit(signature=None, **options):
    """``numba.njit(signature, cache=True, **OPTIONS, **options)`` in this version's cache folder.

    numba picks a function's cache folder when the function is decorated; the folder is set for
    that moment only, so functions a user compiles are cached where numba would put them.
    """

    def decorate(function):
        previous = numba.config.CACHE_DIR
        numba.config.CACHE_DIR = cache_folder()
        try:
            args = () if signature is None else (signature,)
            return numba.njit(*args, cache=True, **{**OPTIONS, **options})(function)
        finally:
            numba.config.CACHE_DIR = previous

    return decorate
