"""How the integrators call a damper model's laws: the one place that knows the models.

The compiled kernels take a model's laws in one of two forms and are compiled for both:

* the package's own models (``DamperModel.kernel_code`` > 0) as their code, an integer: the
  kernels then call the laws of :mod:`platform_suspension.models` directly, so they are
  inlined (the fast path, what the study runs);
* any other model as the tuple of its laws (``DamperModel.laws``), function values of fixed
  signatures: one compiled, cached kernel serves every model written outside the package,
  which needs no edit here.

Each ``law_*`` function below dispatches on that form at compile time (numba ``overload``); a
new built-in model needs a code in :mod:`platform_suspension.models.damper_model` and a
branch here, or nothing at all if it is content with the function-value path.
"""

from __future__ import annotations

from numba import types as nt
from numba.extending import overload

from ..models import bouc_wen, lugre, passive, skyhook
from ..models.damper_model import BOUC_WEN_CODE, LUGRE_CODE, SKYHOOK_CODE, VISCOUS_CODE
from .compiled_cache import refresh_if_dependencies_changed

# Positions of the laws in DamperModel.laws.
LAW_PREPARE, LAW_FORCE, LAW_Z_MID, LAW_Z_END, LAW_STATIC_OFFSET = 0, 1, 2, 3, 4

_OVERLOAD = dict(jit_options=dict(cache=True, fastmath=False, nogil=True))


def model_files() -> list[str]:
    """Source files whose code the built-in path inlines (for the kernels' cache check)."""
    from ..models import damper_model

    return [__file__] + [m.__file__ for m in (passive, skyhook, bouc_wen, lugre, damper_model)]


# The laws below inline the models' own: recompile them when a model's file changes.
refresh_if_dependencies_changed(__file__, model_files()[1:])


def law_prepare(laws, p, command):
    """The model's ``prepare(p, command)`` (prepared coefficients; element 0 the command)."""
    return laws[LAW_PREPARE](p, command)


def law_force(laws, p, cc, r, rd, v, level, y, z):
    """The model's ``force(p, cc, r, rdot, v_abs, level, y, z) -> (force, ydot)``."""
    return laws[LAW_FORCE](p, cc, r, rd, v, level, y, z)


def law_z_mid(laws, p, cc_quarter, cc_mid, r, rd, y, z0, dt, s_mid):
    """The model's ``z_mid``: the stiff state after half a step."""
    return laws[LAW_Z_MID](p, cc_quarter, cc_mid, r, rd, y, z0, dt, s_mid)


def law_z_end(laws, p, cc_end, cc_mid, r, rd, y, z0, zm, dt, s_mid):
    """The model's ``z_end``: the stiff state after the whole step."""
    return laws[LAW_Z_END](p, cc_end, cc_mid, r, rd, y, z0, zm, dt, s_mid)


def law_static_offset(laws, p, total_stiffness):
    """The model's ``static_offset``: the static relative displacement of a unit [m]."""
    return laws[LAW_STATIC_OFFSET](p, total_stiffness)


@overload(law_prepare, **_OVERLOAD)
def _law_prepare(laws, p, command):
    if isinstance(laws, nt.Integer):
        def builtin(laws, p, command):
            if laws == BOUC_WEN_CODE:
                return bouc_wen.prepare(p, command)
            if laws == LUGRE_CODE:
                return lugre.prepare(p, command)
            return (command, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        return builtin

    def generic(laws, p, command):
        return laws[LAW_PREPARE](p, command)
    return generic


@overload(law_force, **_OVERLOAD)
def _law_force(laws, p, cc, r, rd, v, level, y, z):
    if isinstance(laws, nt.Integer):
        def builtin(laws, p, cc, r, rd, v, level, y, z):
            if laws == VISCOUS_CODE:
                return passive.force(p, cc, r, rd, v, level, y, z)
            if laws == SKYHOOK_CODE:
                return skyhook.force(p, cc, r, rd, v, level, y, z)
            if laws == BOUC_WEN_CODE:
                return bouc_wen.force(p, cc, r, rd, v, level, y, z)
            return lugre.force(p, cc, r, rd, v, level, y, z)
        return builtin

    def generic(laws, p, cc, r, rd, v, level, y, z):
        return laws[LAW_FORCE](p, cc, r, rd, v, level, y, z)
    return generic


@overload(law_z_mid, **_OVERLOAD)
def _law_z_mid(laws, p, cc_quarter, cc_mid, r, rd, y, z0, dt, s_mid):
    if isinstance(laws, nt.Integer):
        def builtin(laws, p, cc_quarter, cc_mid, r, rd, y, z0, dt, s_mid):
            if laws == BOUC_WEN_CODE:
                return bouc_wen.z_mid(p, cc_quarter, cc_mid, r, rd, y, z0, dt, s_mid)
            if laws == LUGRE_CODE:
                return lugre.z_mid(p, cc_quarter, cc_mid, r, rd, y, z0, dt, s_mid)
            return z0
        return builtin

    def generic(laws, p, cc_quarter, cc_mid, r, rd, y, z0, dt, s_mid):
        return laws[LAW_Z_MID](p, cc_quarter, cc_mid, r, rd, y, z0, dt, s_mid)
    return generic


@overload(law_z_end, **_OVERLOAD)
def _law_z_end(laws, p, cc_end, cc_mid, r, rd, y, z0, zm, dt, s_mid):
    if isinstance(laws, nt.Integer):
        def builtin(laws, p, cc_end, cc_mid, r, rd, y, z0, zm, dt, s_mid):
            if laws == BOUC_WEN_CODE:
                return bouc_wen.z_end(p, cc_end, cc_mid, r, rd, y, z0, zm, dt, s_mid)
            if laws == LUGRE_CODE:
                return lugre.z_end(p, cc_end, cc_mid, r, rd, y, z0, zm, dt, s_mid)
            return z0
        return builtin

    def generic(laws, p, cc_end, cc_mid, r, rd, y, z0, zm, dt, s_mid):
        return laws[LAW_Z_END](p, cc_end, cc_mid, r, rd, y, z0, zm, dt, s_mid)
    return generic


@overload(law_static_offset, **_OVERLOAD)
def _law_static_offset(laws, p, total_stiffness):
    if isinstance(laws, nt.Integer):
        def builtin(laws, p, total_stiffness):
            if laws == BOUC_WEN_CODE:
                return bouc_wen.static_offset(p, total_stiffness)
            return 0.0
        return builtin

    def generic(laws, p, total_stiffness):
        return laws[LAW_STATIC_OFFSET](p, total_stiffness)
    return generic
