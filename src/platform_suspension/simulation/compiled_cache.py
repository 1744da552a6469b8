"""Keep numba's on-disk cache of compiled kernels consistent with the modules they inline.

numba keys the cache of a function on the source file that defines it only. A kernel that
inlines compiled code of other files (the platforms' kernels inline the integrator, its
helpers and the damper models' laws) would, after an edit of one of those files alone, load
code compiled from the old version. :func:`refresh_if_dependencies_changed`, called by a kernel
module before it defines its kernels (those with explicit signatures are compiled, or loaded
from the cache, as they are defined), records a digest of the dependency files and, when it
changes, renews the module file's modification time: numba then finds its cache stale and
compiles afresh.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from .._io import write_text_atomic


def _digest(paths) -> str:
    h = hashlib.sha256()
    for path in paths:
        h.update(Path(path).read_bytes())
    return h.hexdigest()


def _stamp_path(module_file: str) -> Path:
    from numba.core import config

    here = Path(module_file).resolve()
    folder = Path(config.CACHE_DIR) if config.CACHE_DIR else here.parent / "__pycache__"
    tag = hashlib.sha1(str(here).encode()).hexdigest()[:12]
    return folder / f"{here.stem}-{tag}.dependencies"


def refresh_if_dependencies_changed(module_file: str, dependencies) -> None:
    """Make numba recompile a module's kernels when a file they inline changed.

    Parameters
    ----------
    module_file : path
        The kernel module (``__file__``).
    dependencies : iterable of path
        Source files whose code its kernels inline (beyond their own file, which numba
        tracks itself).

    Notes
    -----
    Any failure (a read-only install, no cache folder) leaves numba's own behaviour.
    """
    try:
        digest = _digest(dependencies)
        stamp = _stamp_path(module_file)
        if stamp.is_file() and stamp.read_text(encoding="ascii") == digest:
            return
        os.utime(module_file)  # a new source stamp: numba's index of this file is stale
        stamp.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(stamp, digest)
    except (OSError, ValueError):
        return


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
