"""The idealised conventional skyhook damper (the study's Eq. 3-7), defined once.

``F_sa = c_sky x'`` while ``x' (x' - u') > 0``, else 0 (Eq. 5-7). The on-off condition is the
model's command law, evaluated by the scheme (which locates its switches); the prepared
command ``cc[0]`` is the law's state (1 on, 0 off) and the level is c_sky [N s/m].

References
----------
.. [1] The study, Eq. 3-7.
.. [2] Karnopp D., Crosby M.J., Harwood R.A. (1974). Vibration control using semi-active force
   generators. J. Eng. Ind. 96(2), 619-626.
"""

from __future__ import annotations

from numba import njit

from . import damper_model as dm
from .damper_model import DamperModel

_NJIT = dict(cache=True, fastmath=False, nogil=True)


@njit(dm.FORCE_SIGNATURE, **_NJIT)
def force(p, cc, r, rdot, v_abs, level, y, z):
    """Skyhook force [N]: ``c_sky x'`` times the law's state ``cc[0]`` (1 on, 0 off)."""
    return cc[0] * level * v_abs, 0.0


SKYHOOK = DamperModel(
    name="skyhook",
    force=force,
    level="c_sky",
    level_unit="N s/m",
    command_law="on-off skyhook",
    description="idealised conventional skyhook damper (on-off)",
    kernel_code=dm.SKYHOOK_CODE,
    references=("The study, Eq. 3-7", "Karnopp, Crosby, Harwood (1974)"),
)
