"""The end stop (bump stop) of a suspension's travel, defined once.

No force while the deflection d lies within the free travel ``-gap <= d <= gap`` about the
static position; beyond it a contact spring and damper:

    f = max(0, k (d - gap) + c d')    for d > gap,
    f = min(0, k (d + gap) + c d')    for d < -gap,

so the stop pushes the travel back and never pulls (a separating contact with a fast
rebound leaves the stop rather than sticking to it). The contact side (``side``: +1, -1 or
0) is what the scheme holds over a step and locate the crossings of.

Parameter vector: ``[k, gap, c, 0, ...]`` (:func:`end_stop_vector`).

References
----------
.. [1] Hunt K.H., Crossley F.R.E. (1975). Coefficient of restitution interpreted as damping
   in vibroimpact. J. Appl. Mech. 42(2), 440-445 (contact as a spring and damper).
.. [2] ISO 7096:2020, Earth-moving machinery - Laboratory evaluation of operator seat
   vibration (the seat's travel and its end stops).
"""

from __future__ import annotations

from .._compiled import jit
from .damper_model import PARAMETER_VECTOR_SIZE

#: The code by which the scheme calls the end stop's law.
END_STOP_CODE = 5

#: Positions in the parameter vector.
STOP_K, STOP_GAP, STOP_C = 0, 1, 2


def end_stop_vector(k: float, gap: float, c: float = 0.0) -> tuple:
    """The parameter vector of an end stop: contact stiffness k [N/m], free travel gap [m] each
    side of the static position, contact damping c [N s/m]."""
    return (float(k), float(gap), float(c)) + (0.0,) * (PARAMETER_VECTOR_SIZE - 3)


@jit()
def side(p, d):
    """Contact side of a deflection d [m]: +1 beyond +gap, -1 beyond -gap, else 0."""
    gap = p[STOP_GAP]
    if d > gap:
        return 1.0
    if d < -gap:
        return -1.0
    return 0.0


@jit()
def force(p, held_side, d, dd):
    """Force of the stop [N] on the held contact side at deflection d [m] and rate dd [m/s]."""
    if held_side > 0.0:
        return max(0.0, p[STOP_K] * (d - p[STOP_GAP]) + p[STOP_C] * dd)
    if held_side < 0.0:
        return min(0.0, p[STOP_K] * (d + p[STOP_GAP]) + p[STOP_C] * dd)
    return 0.0
