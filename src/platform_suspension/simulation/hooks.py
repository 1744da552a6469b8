"""The hooks through which a platform plugs into the one integrator (:mod:`.integrator`).

A platform is a :class:`typing.NamedTuple` class of floats (its masses, spring layout and
the candidate's design), per-damper geometry ``G`` (an array of GEOMETRY_ROWS rows, one column
per damper, its meaning the platform's), and numba overloads of the hooks below, dispatched on
that class (``platform_class(P) is MyPlatform``); :mod:`.unit_kernels` and :mod:`.plate_kernels`
are the two of the package. States, base points and derivatives are tuples (see
:mod:`.tuples`): the state holds the N coordinates then their velocities, a base point the C
channels' displacements then velocities. The hooks:

``platform_dampers(P, w)``
    The number of dampers (a constant where the platform has a fixed number, so that the
    loops over them unroll; else the columns of the scratch array `w`).
``platform_group(P, g)``, ``platform_share(P, g)``, ``platform_level(P, a)``
    The model group of the damper of geometry g, the factor of its model's force; group a's
    design level.
``platform_geometry(P, s) -> geo``
    What every damper's kinematics and the accelerations share at state s (e.g. cos, sin).
``platform_damper_kinematics(P, g, s, b, geo) -> (deflection, relative velocity, absolute velocity, lever)``
    Of one damper, at state s and base point b; ``lever`` is what the platform needs to turn
    its force into generalised forces.
``platform_damper_load(P, g, force, lever) -> tuple``
    The damper's generalised force ``F d delta / dq`` (N values; summed by the integrator).
``platform_derivative(P, s, b, geo, load) -> tuple``
    The state derivative (velocities, then accelerations from the springs and ``-load``).
``platform_equilibrium(P, laws, params, cc_off, w, rest_base) -> eq``, ``platform_reference(P, eq, base)``
    Static equilibrium coordinates relative to the base (:func:`~.integrator.rest_equilibrium` solves it
    for any platform); what the outputs need of it.
``platform_initial_state(P, eq, b0)``, ``platform_base_sample(P, base, k)``
    The state at rest on the base at the first sample; the base channels at sample k.
``platform_sample(P, k, s, b, eq, ref, w, sums, hist, store) -> bool``
    Sample k's outputs and sums of squares; False when the motion diverged.
``platform_measured(P, s)``, ``platform_store_mean(P, k, mean, s_sample, acc, hist, store)``
    The measured velocities; store their interval-mean derivatives.

A class attribute ``INLINE_STEP = True`` (not a field) makes the integrator inline the
platform's Runge-Kutta step instead of calling it: worth it where a sub-step is short (the
unit's, where the call costs a third), not for a large platform (a much longer compile).

numba compiles a called function once per argument type, and a literal (``store=False``
written out) is a type of its own: ``integrate`` turns ``store`` into a run-time value before
the scheme, so a literal costs only its small wrapper again, but a platform's own wrappers of
``integrate`` should pass other arguments (sizes, counts) as run-time values too.

The functions below are the Python-side names of the hooks: numba ``overload`` attaches each
platform's compiled implementations to them; they never run in Python.
"""

from __future__ import annotations

__all__ = [
    "platform_base_sample", "platform_class", "platform_damper_kinematics", "platform_damper_load",
    "platform_dampers", "platform_derivative", "platform_equilibrium", "platform_geometry", "platform_group",
    "platform_initial_state", "platform_level", "platform_measured", "platform_reference", "platform_sample",
    "platform_share", "platform_store_mean",
]


def platform_class(P):
    """The NamedTuple class of a platform's data (for the hooks' dispatch at typing time)."""
    return getattr(P, "instance_class", None)


def _hook(name):
    def stub(*args):
        raise NotImplementedError(f"{name} is a compiled platform hook; call it from compiled code")
    stub.__name__ = name
    stub.__qualname__ = name
    return stub


platform_group = _hook("platform_group")
platform_share = _hook("platform_share")
platform_level = _hook("platform_level")
platform_dampers = _hook("platform_dampers")
platform_geometry = _hook("platform_geometry")
platform_damper_kinematics = _hook("platform_damper_kinematics")
platform_damper_load = _hook("platform_damper_load")
platform_derivative = _hook("platform_derivative")
platform_equilibrium = _hook("platform_equilibrium")
platform_reference = _hook("platform_reference")
platform_initial_state = _hook("platform_initial_state")
platform_base_sample = _hook("platform_base_sample")
platform_sample = _hook("platform_sample")
platform_measured = _hook("platform_measured")
platform_store_mean = _hook("platform_store_mean")
