"""The viscous damper of the passive suspension (the study's Eq. 1-2), defined once.

``F = c (x' - u')``: the level is the damping coefficient c [N s/m]; no internal state, no
command law.

References
----------
.. [1] The study, Eq. 1-2.
"""

from __future__ import annotations

from numba import njit

from . import damper_model as dm
from .damper_model import DamperModel

_NJIT = dict(cache=True, fastmath=False, nogil=True)


@njit(dm.FORCE_SIGNATURE, **_NJIT)
def force(p, cc, r, rdot, v_abs, level, y, z):
    """Force of a viscous damper [N]: ``c (x' - u')`` with c = `level` (Eq. 1-2)."""
    return level * rdot, 0.0


VISCOUS = DamperModel(
    name="viscous",
    force=force,
    level="c",
    level_unit="N s/m",
    description="linear viscous damper",
    kernel_code=dm.VISCOUS_CODE,
    references=("The study, Eq. 1-2",),
)
