"""Keep numba's on-disk cache of compiled kernels consistent with the modules they inline.

numba keys the cache of a function on the source file that defines it only. A kernel that
inlines compiled helpers of another file (the plate kernels use the unit scheme's helpers in
``kernels.py``) would, after an edit of that file alone, load code compiled from the old
helpers. :func:`flush_if_dependencies_changed` records a digest of the dependency files next
to each kernel's cache and flushes that cache when the digest changes. The damper models'
laws are not inlined: the kernels call them as function values, and each law's own cache
follows its own file.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from .._io import write_text_atomic


def _digest(paths) -> str:
    h = hashlib.sha256()
    for path in paths:
        h.update(Path(path).read_bytes())
    return h.hexdigest()


def flush_if_dependencies_changed(dispatchers, dependencies) -> None:
    """Flush the on-disk cache of each dispatcher whose dependency files changed.

    Parameters
    ----------
    dispatchers : iterable of numba dispatchers
        Functions compiled with ``cache=True``.
    dependencies : iterable of path
        Source files whose code the dispatchers inline (beyond their own file, which numba
        tracks itself).

    Notes
    -----
    Called at import, before any of the dispatchers is used. Any failure (no cache, read-only
    cache folder, a numba without the cache attribute) leaves numba's own behaviour.
    """
    try:
        digest = _digest(dependencies)
    except OSError:
        return
    for dispatcher in dispatchers:
        cache = getattr(dispatcher, "_cache", None)
        path = getattr(cache, "cache_path", None)
        if cache is None or path is None or not hasattr(cache, "flush"):
            continue
        stamp = Path(path) / f"{dispatcher.py_func.__module__}.{dispatcher.py_func.__qualname__}.deps"
        try:
            if stamp.is_file() and stamp.read_text(encoding="ascii") == digest:
                continue
            cache.flush()
            stamp.parent.mkdir(parents=True, exist_ok=True)
            write_text_atomic(stamp, digest)
        except (OSError, ValueError):
            continue


def quiet_first_class_functions() -> None:
    """Silence numba's notice that first-class function values are experimental.

    The integrators take each damper model's compiled laws as function values (one cached
    kernel for every model, a user's included); numba warns about that feature on every
    compilation, which is noise to a user.
    """
    import warnings

    from numba.core.errors import NumbaExperimentalFeatureWarning

    warnings.filterwarnings("ignore", category=NumbaExperimentalFeatureWarning)


def call_kernel(kernel, *args):
    """Call a compiled kernel that takes damper laws as function values, without numba's notice.

    The notice that first-class function values are experimental is issued at every call's
    argument typing; it says nothing to a user, and a caller that turns warnings into errors
    must not see it.
    """
    import warnings

    from numba.core.errors import NumbaExperimentalFeatureWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumbaExperimentalFeatureWarning)
        return kernel(*args)
