"""The definition of a damper model: what every solver reads, and how to write a new one.

A damper model is one :class:`DamperModel`: its name, the design variable that sets its level
(``c``, ``c_sky`` or ``command``) with its unit, the names of its parameters, whether its
command follows the on-off skyhook law, and five compiled functions with fixed signatures:

``prepare(p, command) -> cc``
    The command-dependent coefficients, evaluated once per command level (the on-off law has
    two); ``cc[0]`` is the command itself. :data:`PREPARED` is a tuple of 7 floats.
``force(p, cc, r, rdot, v_abs, level, y, z) -> (force, ydot)``
    The force of ONE damper [N] (positive opposes positive relative motion: it enters the
    equation of motion as ``m x'' + F + ... = 0``) and the rate of its explicit internal state
    y [unit/s]. ``r``, ``rdot``: relative displacement [m] and velocity [m/s] (platform minus
    base); ``v_abs``: absolute velocity of the platform at the damper [m/s]; ``level``: the
    design level (c, c_sky; for MR models the command, already in ``cc``).
``z_mid(p, cc_quarter, cc_mid, r, rdot, y, z0, dt, s_mid) -> z``
    The stiff internal state z after ``dt`` (half a step) from ``z0``, by an update stable for
    any dt, with the kinematics of the step's mid-point stage and ``s_mid`` the mean relative
    velocity over the half step; the commands at the step's quarter and mid-point are given
    and the model uses the one its scheme needs.
``z_end(p, cc_end, cc_mid, r, rdot, y, z0, zm, dt, s_mid) -> z``
    The stiff state at the end of the step of length dt (``zm`` its mid-point value).
``static_offset(p, total_stiffness) -> r_eq``
    The static equilibrium's relative displacement [m] of a 1-DOF unit with this damper and
    springs of total stiffness ``total_stiffness`` [N/m] (a preloaded damper shifts it).

``p`` is the parameter vector, a tuple of :data:`PARAMETER_VECTOR_SIZE` floats (a tuple is
passed by value into compiled code). The compiled scheme takes the five functions as
first-class function values, so one compiled (and cached) scheme serves every model, a model
written outside the package included: it needs no edit anywhere else. Models without internal states
use :func:`no_preparation`, :func:`no_internal_state_mid`, :func:`no_internal_state_end` and
:func:`no_static_offset`.

Examples
--------
A bilinear viscous damper (1500 N s/m in extension, 700 N s/m in compression)::

    from numba import njit
    from platform_suspension.models import damper_model as dm

    @njit(dm.FORCE_SIGNATURE, cache=True)
    def bilinear_force(p, cc, r, rdot, v_abs, level, y, z):
        return (p[0] if rdot > 0.0 else p[1]) * rdot, 0.0

    BILINEAR = dm.DamperModel(
        name="bilinear", force=bilinear_force, parameters=("c_extension", "c_compression"),
        parameter_units=("N s/m", "N s/m"))
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from numba import njit, types

from ..errors import InputError

#: Length of every packed damper parameter vector (one compiled signature for all models).
PARAMETER_VECTOR_SIZE = 14
#: Number of prepared command-dependent coefficients.
PREPARED_SIZE = 7

_F = types.float64
#: numba type of a parameter vector and of prepared coefficients.
PARAMETERS = types.UniTuple(_F, PARAMETER_VECTOR_SIZE)
PREPARED = types.UniTuple(_F, PREPARED_SIZE)

#: Signatures of the five functions of a model (see the module docstring).
PREPARE_SIGNATURE = PREPARED(PARAMETERS, _F)
FORCE_SIGNATURE = types.UniTuple(_F, 2)(PARAMETERS, PREPARED, _F, _F, _F, _F, _F, _F)
Z_MID_SIGNATURE = _F(PARAMETERS, PREPARED, PREPARED, _F, _F, _F, _F, _F, _F)
Z_END_SIGNATURE = _F(PARAMETERS, PREPARED, PREPARED, _F, _F, _F, _F, _F, _F, _F)
STATIC_OFFSET_SIGNATURE = _F(PARAMETERS, _F)


def _laws_type():
    # numba notes on every function type that the feature is experimental: noise to a user.
    import warnings

    from numba.core.errors import NumbaExperimentalFeatureWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumbaExperimentalFeatureWarning)
        return types.Tuple((types.FunctionType(PREPARE_SIGNATURE), types.FunctionType(FORCE_SIGNATURE),
                            types.FunctionType(Z_MID_SIGNATURE), types.FunctionType(Z_END_SIGNATURE),
                            types.FunctionType(STATIC_OFFSET_SIGNATURE)))


#: numba type of a model's five laws as the kernels take them (``DamperModel.laws``): function
#: values of the fixed signatures above, so one compiled kernel serves every model.
LAWS_TYPE = _laws_type()

#: Codes of the package's own models: the scheme calls their laws directly (inlined, the fast
#: path; :mod:`platform_suspension.simulation.element_laws`). Any other model keeps GENERIC and
#: is called through its laws as function values.
GENERIC, VISCOUS_CODE, SKYHOOK_CODE, BOUC_WEN_CODE, LUGRE_CODE = 0, 1, 2, 3, 4

#: Command laws a model can follow.
COMMAND_LAWS = ("none", "on-off skyhook")

_NJIT = dict(cache=True, fastmath=False, nogil=True)


@njit(PREPARE_SIGNATURE, **_NJIT)
def no_preparation(p, command):
    """Prepared coefficients of a model without command-dependent coefficients."""
    return (command, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(Z_MID_SIGNATURE, **_NJIT)
def no_internal_state_mid(p, cc_quarter, cc_mid, r, rdot, y, z0, dt, s_mid):
    """The stiff state of a model that has none: unchanged."""
    return z0


@njit(Z_END_SIGNATURE, **_NJIT)
def no_internal_state_end(p, cc_end, cc_mid, r, rdot, y, z0, zm, dt, s_mid):
    """The stiff state of a model that has none: unchanged."""
    return z0


@njit(STATIC_OFFSET_SIGNATURE, **_NJIT)
def no_static_offset(p, total_stiffness):
    """Static offset of an unloaded damper: 0 m."""
    return 0.0


def _signature_of(function) -> Any:
    """The one compiled signature of a dispatcher (None if it has none or several)."""
    signatures = getattr(function, "nopython_signatures", None)
    if not signatures or len(signatures) != 1:
        return None
    return signatures[0]


@dataclass(frozen=True, eq=False)
class DamperModel:
    """One damper model: its design level, parameters, internal states and compiled laws.

    Parameters
    ----------
    name : str
        Model name (e.g. ``"bouc-wen"``).
    force : numba dispatcher
        The force law, compiled with :data:`FORCE_SIGNATURE`.
    level : str, default "c"
        Name of the design variable that sets the damper's level: ``"c"`` (a damping
        coefficient, passed to `force` as ``level``), ``"c_sky"`` or ``"command"`` (MR models:
        prepared into ``cc``).
    level_unit : str, default "N s/m"
        Unit of the level.
    parameters : tuple of str
        Names of the parameter vector's entries, in order (at most
        :data:`PARAMETER_VECTOR_SIZE`).
    parameter_units : tuple of str
        Their units.
    command_law : {"none", "on-off skyhook"}
        ``"on-off skyhook"``: the level is applied while ``v_abs (r') > 0`` (Eq. 5-7 per
        damper), else 0; ``"none"``: the level is applied all the time.
    internal_states : tuple of str
        Names of the internal states used (``"y"``: explicit, integrated by RK4 from the
        ``ydot`` that `force` returns; ``"z"``: stiff, by `z_mid` / `z_end`).
    prepare, z_mid, z_end, static_offset : numba dispatcher, optional
        The other laws (module docstring); defaults for a model without them.
    z_rate : callable, optional
        ``z_rate(p, cc, r, rdot, y, z) -> z'``, the stiff state's rate in ODE form, for
        solvers that integrate it as an ordinary state (the SciPy reference); None for a model
        without z.
    z_tolerance : float, default 1e-12
        Absolute tolerance of z [its unit] for solvers that integrate it adaptively.
    fastest_rate : callable, optional
        ``fastest_rate(parameters, command, mass, n_dampers) -> float`` [1/s], the fastest
        mechanical rate the damper gives a unit of `mass` at `command`; the default time step
        keeps the step times this rate small. None: no constraint.
    description : str
        One line for reports.
    references : tuple of str
        Where the model comes from.
    kernel_code : int, default GENERIC
        Only the package's own models set it: the code by which the scheme calls their laws
        directly. Any other model keeps the default.
    """

    name: str
    force: Callable
    level: str = "c"
    level_unit: str = "N s/m"
    parameters: tuple = ()
    parameter_units: tuple = ()
    command_law: str = "none"
    internal_states: tuple = ()
    prepare: Callable = no_preparation
    z_mid: Callable = no_internal_state_mid
    z_end: Callable = no_internal_state_end
    static_offset: Callable = no_static_offset
    z_rate: Callable | None = None
    z_tolerance: float = 1e-12
    fastest_rate: Callable | None = None
    description: str = ""
    references: tuple = field(default=())
    kernel_code: int = GENERIC

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"a damper model needs a name, got {self.name!r}; give e.g. name='bilinear'")
        if self.level not in ("c", "c_sky", "command"):
            raise InputError(f"damper model {self.name!r}: level must be 'c', 'c_sky' or 'command', got {self.level!r}")
        if self.command_law not in COMMAND_LAWS:
            raise InputError(f"damper model {self.name!r}: command_law must be one of {', '.join(COMMAND_LAWS)}, "
                             f"got {self.command_law!r}")
        if len(self.parameters) > PARAMETER_VECTOR_SIZE:
            raise InputError(f"damper model {self.name!r} has {len(self.parameters)} parameters, at most "
                             f"{PARAMETER_VECTOR_SIZE} fit the compiled parameter vector; combine some")
        if len(self.parameter_units) not in (0, len(self.parameters)):
            raise InputError(f"damper model {self.name!r}: give one unit per parameter "
                             f"({len(self.parameters)}), got {len(self.parameter_units)}")
        expected = {"force": FORCE_SIGNATURE, "prepare": PREPARE_SIGNATURE, "z_mid": Z_MID_SIGNATURE,
                    "z_end": Z_END_SIGNATURE, "static_offset": STATIC_OFFSET_SIGNATURE}
        for role, signature in expected.items():
            found = _signature_of(getattr(self, role))
            if found is None:
                raise InputError(f"damper model {self.name!r}: {role} must be compiled with exactly one signature; "
                                 f"decorate it with @njit(damper_model.{role.upper()}_SIGNATURE)")
            if found.args != signature.args or found.return_type != signature.return_type:
                raise InputError(f"damper model {self.name!r}: {role} has signature {found}, expected {signature}; "
                                 f"compile it with @njit(damper_model.{role.upper()}_SIGNATURE)")

    @property
    def switching(self) -> bool:
        """True when the command follows the on-off skyhook law."""
        return self.command_law == "on-off skyhook"

    @property
    def laws(self) -> tuple:
        """The compiled laws in the order the scheme takes them:
        ``(prepare, force, z_mid, z_end, static_offset)``."""
        return (self.prepare, self.force, self.z_mid, self.z_end, self.static_offset)

    def pack(self, values) -> tuple:
        """The parameter vector: `values` (a mapping by parameter name or a sequence), padded.

        Returns
        -------
        tuple of float
            :data:`PARAMETER_VECTOR_SIZE` values.
        """
        if hasattr(values, "keys"):
            missing = [name for name in self.parameters if name not in values]
            if missing:
                raise InputError(f"damper model {self.name!r} needs parameter(s) {', '.join(missing)}; give them")
            seq = [values[name] for name in self.parameters]
        else:
            seq = list(values)
        if len(seq) > PARAMETER_VECTOR_SIZE:
            raise InputError(f"damper model {self.name!r}: at most {PARAMETER_VECTOR_SIZE} parameters, got {len(seq)}")
        try:
            numbers = [float(v) for v in seq]
        except (TypeError, ValueError):
            raise InputError(f"damper model {self.name!r}: parameters must be numbers, got {seq!r}") from None
        return tuple(numbers + [0.0] * (PARAMETER_VECTOR_SIZE - len(numbers)))
