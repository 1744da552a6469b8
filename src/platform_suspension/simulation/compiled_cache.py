"""numba's notices the package's kernels silence, and the call of a kernel that takes laws.

A kernel's form for the laws of models written outside the package takes them as first-class
function values, a feature numba calls experimental on every compilation and call; inlined
helpers can make numba's SSA pass note that a variable "is not in scope" (bookkeeping only).
Both notices say nothing to a user and are silenced where such a form compiles or runs.

Where the kernels are cached (a folder keyed by the hash of the compiled sources, so that no
kernel is ever loaded from an older version of the code it inlines) is
:mod:`platform_suspension._compiled`.
"""

from __future__ import annotations

import contextlib

#: The message of numba's pedantic notice that an inlined variable "is not in scope" (numba
#: re-issues its compilation warnings at the kernel's source line: match the message).
_SCOPE_NOTICE = r"variable '.*' is not in scope\."


@contextlib.contextmanager
def quiet_compilation():
    """Within it, numba compiles and calls without the two notices above (a kernel compiled on
    first use runs inside a caller's code, whose warning filters may not hold them)."""
    import warnings

    from numba.core.errors import NumbaExperimentalFeatureWarning, NumbaIRAssumptionWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumbaExperimentalFeatureWarning)
        warnings.filterwarnings("ignore", message=_SCOPE_NOTICE, category=NumbaIRAssumptionWarning)
        yield


def compiled_for(function, signature, **options):
    """`function` compiled (or loaded from the cache) for `signature` only, without numba's
    notices: a kernel's form for laws as function values, compiled on its first use. Calls with
    other argument types are converted to it (a tuple of a model's compiled laws to function
    values), never compiled anew. `options` are numba's (:func:`platform_suspension._compiled.jit`)."""
    from .._compiled import jit

    form = jit(**options)(function)
    with quiet_compilation():
        form.compile(signature)
    form.disable_compile()
    return form


def call_kernel(kernel, laws, *args):
    """``kernel(*args, laws)``; with laws (function values), without numba's notice.

    The notice that first-class function values are experimental is issued at every call's
    argument typing; it says nothing to a user, and a caller that turns warnings into errors
    must not see it.
    """
    if laws is None:
        return kernel(*args, None)
    with quiet_compilation():
        return kernel(*args, laws)
