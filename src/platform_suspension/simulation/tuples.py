"""Element-wise arithmetic on small tuples of floats in compiled code, for any length.

The integrator keeps a platform's state, its Runge-Kutta stages, the base motion at a point
and the measured velocities as tuples: values that live in registers, which arrays passed
between compiled functions do not (numba reference-counts every array it binds, and in a
Runge-Kutta stage those counts cost more than the physics). numba has no element-wise tuple
arithmetic, so each operation below is an overload whose implementation is generated for the
tuple's length when a kernel is compiled.
"""

from __future__ import annotations

from numba import types
from numba.core.errors import TypingError
from numba.extending import overload

# Not cached on their own: they are generated from source and inlined into the cached kernels.
_OVERLOAD = dict(jit_options=dict(fastmath=False, nogil=True), inline="always")


def _length(value, name):
    if not isinstance(value, types.UniTuple):
        raise TypingError(f"{name} takes tuples of floats of one type, got {value}")
    return value.count


def _generated(args: str, items: list[str]):
    """A function ``impl(args) -> (items...)`` compiled from source (one tuple per length)."""
    body = ", ".join(items) + ("," if len(items) == 1 else "")
    namespace: dict = {}
    exec(f"def impl({args}):\n    return ({body})\n", namespace)  # noqa: S102 - generated from indices only
    return namespace["impl"]


def axpy(x, a, y):
    """``x + a y`` element-wise."""


def rk4_combination(x, a, k1, k2, k3, k4):
    """``x + a (k1 + 2 k2 + 2 k3 + k4)`` element-wise (the classical Runge-Kutta update)."""


def add(x, y):
    """``x + y`` element-wise."""


def hermite_midpoint(x0, x1, h, d0, d1):
    """``(x0 + x1) / 2 + h (d0 - d1) / 8``: a cubic Hermite interpolant at mid-step."""


def difference_quotient(x1, x0, dt):
    """``(x1 - x0) / dt`` element-wise."""


def zeros_like(x):
    """A tuple of zeros of the length of `x`."""


def from_array(values, like):
    """The first elements of a 1-D array as a tuple of the length of `like`."""


def interpolate(c, bk0, bk1):
    """Channels interpolated with coefficients ``c`` (8 floats: displacement then velocity).

    ``bk0`` and ``bk1`` hold the channels' displacements then velocities at the samples k and
    k+1; the result holds the displacements then velocities at the point:
    ``c0 d0 + c1 v0 + c2 d1 + c3 v1`` and ``c4 d0 + c5 v0 + c6 d1 + c7 v1`` per channel.
    """


@overload(axpy, **_OVERLOAD)
def _axpy(x, a, y):
    n = _length(x, "axpy")
    return _generated("x, a, y", [f"x[{i}] + a * y[{i}]" for i in range(n)])


@overload(rk4_combination, **_OVERLOAD)
def _rk4(x, a, k1, k2, k3, k4):
    n = _length(x, "rk4_combination")
    return _generated("x, a, k1, k2, k3, k4",
                      [f"x[{i}] + a * (k1[{i}] + 2.0 * k2[{i}] + 2.0 * k3[{i}] + k4[{i}])" for i in range(n)])


@overload(add, **_OVERLOAD)
def _add(x, y):
    n = _length(x, "add")
    return _generated("x, y", [f"x[{i}] + y[{i}]" for i in range(n)])


@overload(hermite_midpoint, **_OVERLOAD)
def _hermite_midpoint(x0, x1, h, d0, d1):
    n = _length(x0, "hermite_midpoint")
    return _generated("x0, x1, h, d0, d1",
                      [f"0.5 * (x0[{i}] + x1[{i}]) + 0.125 * h * (d0[{i}] - d1[{i}])" for i in range(n)])


@overload(difference_quotient, **_OVERLOAD)
def _difference_quotient(x1, x0, dt):
    n = _length(x1, "difference_quotient")
    return _generated("x1, x0, dt", [f"(x1[{i}] - x0[{i}]) / dt" for i in range(n)])


@overload(zeros_like, **_OVERLOAD)
def _zeros_like(x):
    n = _length(x, "zeros_like")
    return _generated("x", ["0.0"] * n)


@overload(from_array, **_OVERLOAD)
def _from_array(values, like):
    n = _length(like, "from_array")
    return _generated("values, like", [f"values[{i}]" for i in range(n)])


@overload(interpolate, **_OVERLOAD)
def _interpolate(c, bk0, bk1):
    n = _length(bk0, "interpolate")
    if n % 2:
        raise TypingError(f"interpolate takes displacements then velocities (an even length), got {bk0}")
    m = n // 2
    disp = [f"c[0] * bk0[{i}] + c[1] * bk0[{m + i}] + c[2] * bk1[{i}] + c[3] * bk1[{m + i}]" for i in range(m)]
    vel = [f"c[4] * bk0[{i}] + c[5] * bk0[{m + i}] + c[6] * bk1[{i}] + c[7] * bk1[{m + i}]" for i in range(m)]
    return _generated("c, bk0, bk1", disp + vel)


def zeros_half(x):
    """A tuple of zeros of half the length of `x` (a state's number of coordinates)."""


def second_half(x):
    """The second half of `x` (a state derivative's accelerations)."""


@overload(zeros_half, **_OVERLOAD)
def _zeros_half(x):
    n = _length(x, "zeros_half")
    return _generated("x", ["0.0"] * (n // 2))


@overload(second_half, **_OVERLOAD)
def _second_half(x):
    n = _length(x, "second_half")
    return _generated("x", [f"x[{i}]" for i in range(n // 2, n)])
