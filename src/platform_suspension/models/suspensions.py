"""Suspension models of one platform unit: passive, idealised skyhook and two MR dampers.

Each model is a small frozen dataclass holding the design of one 1-DOF unit of the platform
(SPEC 2): a mass m on four springs of stiffness k each (total 4k) between it and its base,
plus the unit's damping element. The equations of motion (study, Eq. 1-26), with x the
platform and u the base displacement, r = x - u:

* :class:`Passive`     ``m x'' + c (x' - u') + 4k (x - u) = 0``                      (Eq. 1-2)
* :class:`Skyhook`     ``m x'' + F_sa + 4k (x - u) = 0``, ``F_sa = c_sky x'`` when
  ``x' (x' - u') > 0``, else 0                                                       (Eq. 3-7)
* :class:`MRBoucWen`   ``m x'' + F_MR + 4k (x - u) = 0``, modified Bouc-Wen damper   (Eq. 8-15)
* :class:`MRLuGre`     ``m x'' + n_d F_LG + 4k (x - u) = 0``, LuGre dampers          (Eq. 16-26)

The MR dampers are commanded by the discrete (on-off) skyhook law: the command is the
design's level when ``x' (x' - u') > 0`` and 0 otherwise. The models hold parameters only;
:func:`platform_suspension.simulation.simulate` integrates them.

References
----------
.. [1] The study: "Comparison of Passive and Semi-Active Horizontal Platform Suspensions",
   Eq. 1-26.
.. [2] Karnopp D., Crosby M.J., Harwood R.A. (1974). Vibration control using semi-active
   force generators. J. Eng. Ind. 96(2), 619-626 (skyhook).
.. [3] Spencer B.F., Dyke S.J., Sain M.K., Carlson J.D. (1997). Phenomenological model for
   magnetorheological dampers. J. Eng. Mech. 123(3), 230-238.
.. [4] Canudas de Wit C., Olsson H., Astrom K.J., Lischinsky P. (1995). A new model for
   control of systems with friction. IEEE Trans. Autom. Control 40(3), 419-425 (LuGre).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import numbers
import warnings
from dataclasses import dataclass

from ..errors import InputError
from .bouc_wen import BOUC_WEN, bouc_wen_vector
from .damper_model import PARAMETER_VECTOR_SIZE, DamperModel
from .defaults import DEFAULT_BOUC_WEN_SET, DEFAULT_LUGRE_SET
from .lugre import LUGRE, lugre_vector
from .parameter_sets import DamperParameterSet, load_parameter_set
from .passive import VISCOUS
from .skyhook import SKYHOOK

#: Number of springs of one unit; each has stiffness k (SPEC 2).
SPRINGS_PER_UNIT = 4


class CommandRangeWarning(UserWarning):
    """A damper command lies above the range its parameter set was identified over."""


@contextlib.contextmanager
def command_range_notices_silenced():
    """Run without :class:`CommandRangeWarning`: for designs a caller has already judged (a
    study warns of an interval beyond its set's range once, not for every candidate)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CommandRangeWarning)
        yield


def _finite(value, name: str, model: str) -> float:
    if isinstance(value, bool):
        raise InputError(f"{model}: {name} must be a number, got {value!r}")
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{model}: {name} must be a number, got {value!r}") from None
    if not math.isfinite(value):
        raise InputError(f"{model}: {name} must be finite, got {value!r}; give a finite value")
    return value


def _positive(value, name: str, model: str, unit: str) -> float:
    value = _finite(value, name, model)
    if value <= 0:
        raise InputError(f"{model}: {name} must be > 0 {unit}, got {value:g}; give a positive value")
    return value


def _non_negative(value, name: str, model: str, unit: str) -> float:
    value = _finite(value, name, model)
    if value < 0:
        raise InputError(f"{model}: {name} must be >= 0 {unit}, got {value:g}; give zero or a positive value")
    return value


class _Replace:
    """Shared helpers of the suspension dataclasses.

    Every suspension names its damper's :class:`~platform_suspension.models.damper_model.DamperModel`
    (``damper_model``), the design variable that sets the damper's level (``level_variable``)
    and gives its packed parameter vector (:meth:`parameter_vector`): that is all a solver
    needs to know of it.
    """

    design_variables: tuple[str, ...] = ()
    damper_model = VISCOUS
    level_variable = "c"
    n_dampers = 1
    delay = 0.0

    @property
    def level(self) -> float:
        """Value of the damper's level: c or c_sky [N s/m], or the MR command [V or A]."""
        return float(getattr(self, self.level_variable))

    @property
    def lag(self) -> float:
        """Command lag time constant in use [s]; 0 when there is none."""
        return 0.0

    def parameter_vector(self) -> tuple:
        """The damper's packed parameter vector (zeros for a model without parameters)."""
        return (0.0,) * PARAMETER_VECTOR_SIZE

    def fastest_rate(self, mass: float) -> float:
        """Fastest mechanical rate the damper gives a unit of `mass` at the top of its command
        range [1/s] (0 when the model states none): the default time step keeps it small."""
        return 0.0

    def replace(self, **changes):
        """A copy with some fields changed (validated like a new instance).

        Parameters
        ----------
        **changes
            Field names and new values, e.g. ``k=4000.0``.
        """
        names = {f.name for f in dataclasses.fields(self)}
        unknown = sorted(set(changes) - names)
        if unknown:
            raise InputError(
                f"{type(self).__name__} has no field {', '.join(unknown)}; its fields are {', '.join(sorted(names))}"
            )
        return dataclasses.replace(self, **changes)

    @property
    def total_stiffness(self) -> float:
        """Stiffness of the unit's four springs together, 4k [N/m]."""
        return SPRINGS_PER_UNIT * self.k

    def natural_frequency(self, mass: float) -> float:
        """Undamped natural frequency of the unit on its springs, sqrt(4k / m) / (2 pi) [Hz]."""
        mass = _positive(mass, "mass", type(self).__name__, "kg")
        return math.sqrt(self.total_stiffness / mass) / (2.0 * math.pi)

    def design(self) -> dict[str, float]:
        """The design variables and their values."""
        return {name: getattr(self, name) for name in self.design_variables}

    def label(self) -> str:
        """Short description of the design, e.g. ``"Passive(k=4119.7 N/m, c=1108.8 N s/m)"``."""
        units = {"k": "N/m", "c": "N s/m", "c_sky": "N s/m", "command": getattr(self, "command_unit", "")}
        parts = ", ".join(f"{name}={getattr(self, name):.6g} {units[name]}".rstrip() for name in self.design_variables)
        return f"{type(self).__name__}({parts})"


@dataclass(frozen=True)
class Passive(_Replace):
    """Passive unit: four springs and a viscous damper (Eq. 1-2).

    ``m x'' + c (x' - u') + 4k (x - u) = 0``

    Parameters
    ----------
    k : float
        Stiffness of ONE of the unit's four springs [N/m] (total 4k). The study's optimum for
        the 220 kg lower part is k = 4119.7 N/m, a natural frequency sqrt(4k/m)/(2 pi) = 1.38 Hz.
    c : float
        Viscous damping coefficient [N s/m], >= 0.

    References
    ----------
    .. [1] The study, Eq. 1-2.
    """

    k: float
    c: float

    design_variables = ("k", "c")
    damper_model = VISCOUS
    level_variable = "c"

    def __post_init__(self) -> None:
        object.__setattr__(self, "k", _positive(self.k, "stiffness k", "Passive", "N/m"))
        object.__setattr__(self, "c", _non_negative(self.c, "damping c", "Passive", "N s/m"))


@dataclass(frozen=True)
class Skyhook(_Replace):
    """Idealised semi-active unit with the conventional skyhook law (Eq. 3-7).

    ``m x'' + F_sa + 4k (x - u) = 0``, ``F_sa = c_sky x'`` when ``x' (x' - u') > 0``, else 0:
    the damper produces the force of a dashpot to the "sky" whenever a passive damper could
    produce it (force and relative velocity of the same sign), and none otherwise, so it
    never supplies power.

    Parameters
    ----------
    k : float
        Stiffness of one of the four springs [N/m] (total 4k).
    c_sky : float
        Skyhook damping coefficient [N s/m], >= 0.

    References
    ----------
    .. [1] The study, Eq. 3-7.
    .. [2] Karnopp D., Crosby M.J., Harwood R.A. (1974). J. Eng. Ind. 96(2), 619-626.
    """

    k: float
    c_sky: float

    design_variables = ("k", "c_sky")
    damper_model = SKYHOOK
    level_variable = "c_sky"

    def __post_init__(self) -> None:
        object.__setattr__(self, "k", _positive(self.k, "stiffness k", "Skyhook", "N/m"))
        object.__setattr__(self, "c_sky", _non_negative(self.c_sky, "skyhook damping c_sky", "Skyhook", "N s/m"))


class _MR(_Replace):
    """Validation shared by the MR damper models."""

    _model_name = ""
    _default_set = ""

    def _validate_mr(self) -> None:
        name = type(self).__name__
        object.__setattr__(self, "k", _positive(self.k, "stiffness k", name, "N/m"))
        pset = load_parameter_set(self.parameter_set)
        if pset.model != self._model_name:
            raise InputError(
                f"{name}: parameter set {pset.name!r} is a {pset.model} set; give a {self._model_name} set "
                f"(e.g. {self._default_set!r})"
            )
        object.__setattr__(self, "parameter_set", pset)
        unit = pset.command_unit
        command = _non_negative(self.command, "command", name, unit)
        object.__setattr__(self, "command", command)
        if self.force_scale is not None:
            object.__setattr__(self, "force_scale", _positive(self.force_scale, "force_scale", name, ""))
        if self.command_lag is not None:
            object.__setattr__(self, "command_lag", _non_negative(self.command_lag, "command_lag", name, "s"))
        object.__setattr__(self, "delay", _non_negative(self.delay, "delay", name, "s"))
        lo, hi = pset.command_range
        if command > hi:
            excess = command - hi
            warnings.warn(
                f"{name}: command {command:g} {unit} is {excess:g} {unit} ({100 * excess / hi:.1f} %) above the "
                f"range {lo:g}-{hi:g} {unit} parameter set {pset.name!r} was identified over; the model extrapolates",
                CommandRangeWarning,
                stacklevel=4,
            )

    @property
    def command_unit(self) -> str:
        """Unit of the command, that of the parameter set (``"V"`` or ``"A"``)."""
        return self.parameter_set.command_unit

    @property
    def scale(self) -> float:
        """Force-size factor in use: `force_scale`, or the parameter set's own when None [-]."""
        return self.parameter_set.force_scale if self.force_scale is None else self.force_scale

    def damper_parameters(self) -> dict[str, float]:
        """The parameter set's values with the force-size factor applied (SI units)."""
        return self.parameter_set.scaled_parameters(self.scale)

    def fastest_rate(self, mass: float) -> float:
        top = self.parameter_set.command_range[1]
        return float(self.damper_model.fastest_rate(self.damper_parameters(), top, mass, self.n_dampers))

    @property
    def lag(self) -> float:
        """Command lag time constant in use [s]; 0 when there is none."""
        return 0.0 if self.command_lag is None else float(self.command_lag)


@dataclass(frozen=True)
class MRBoucWen(_MR):
    """Unit with one MR damper, modified Bouc-Wen model (Spencer et al. 1997; Eq. 8-15).

    ``m x'' + F_MR + 4k (x - u) = 0`` with r = x - u and

    ``F_MR = c1 y' + k1 (r - x0)``,
    ``y' = [alpha z + c0 r' + k0 (r - y)] / (c0 + c1)``,
    ``z' = -gamma |w| z |z|^(n-1) - beta w |z|^n + A w``,  ``w = r' - y'``,
    ``alpha = alpha_a + alpha_b I``, ``c0 = c0a + c0b I``, ``c1 = c1a + c1b I``,

    commanded by the discrete skyhook law: ``I = command`` when ``x' (x' - u') > 0``, else 0.

    The accumulator preload ``k1 x0`` is a constant force: a simulation starts at the static
    equilibrium ``r_eq = k1 x0 / (4k + k1)`` (z = 0, y = r_eq) and reports the relative
    displacement about it.

    Parameters
    ----------
    k : float
        Stiffness of one of the four springs [N/m] (total 4k).
    command : float
        Command level of the on-off law [A or V per set]: the unit is the parameter set's
        (V for Spencer's SD-1000, A for sets identified in amperes), >= 0. A command above
        the set's identified range warns (:class:`CommandRangeWarning`).
    parameter_set : str, path or DamperParameterSet
        A Bouc-Wen parameter set (name, file path or loaded set); default
        :data:`~platform_suspension.models.defaults.DEFAULT_BOUC_WEN_SET`.
    force_scale : float or None
        Force-size factor [-] multiplying every force coefficient (c0a, c0b, c1a, c1b, k0,
        k1, alpha_a, alpha_b) and keeping the hysteresis shape; None uses the set's own
        (1.0 for a published set).
    command_lag : float or None
        Time constant of a first-order lag of the command [s] (Spencer et al.: 1/eta =
        1/190 s), or None (0) for none.
    delay : float
        Pure time delay of the command [s], >= 0; the simulation applies it in whole
        integration sub-steps (rounded, 1.25 ms at the default 800 per second).

    References
    ----------
    .. [1] The study, Eq. 8-15 (its y' equation prints a stray "I" where "1" is meant).
    .. [2] Spencer B.F., Dyke S.J., Sain M.K., Carlson J.D. (1997). J. Eng. Mech. 123(3),
       230-238.
    """

    k: float
    command: float
    parameter_set: DamperParameterSet | str = DEFAULT_BOUC_WEN_SET
    force_scale: float | None = None
    command_lag: float | None = None
    delay: float = 0.0

    design_variables = ("k", "command")
    damper_model = BOUC_WEN
    level_variable = "command"
    _model_name = "bouc-wen"
    _default_set = DEFAULT_BOUC_WEN_SET

    def __post_init__(self) -> None:
        self._validate_mr()

    def parameter_vector(self) -> tuple:
        return bouc_wen_vector(self.damper_parameters())

    @property
    def static_offset(self) -> float:
        """Static equilibrium relative displacement r_eq = k1 x0 / (4k + k1) [m]."""
        p = self.damper_parameters()
        return p["k1"] * p["x0"] / (self.total_stiffness + p["k1"])


@dataclass(frozen=True)
class MRLuGre(_MR):
    """Unit with MR dampers described by the LuGre friction model (Eq. 16-26).

    ``m y'' + n_d F_LG + 4k (y - v) = 0`` (the study's upper part: n_d = 2 dampers) with the
    relative velocity s = y' - v' and

    ``F_LG = sigma0 z + sigma1 z' + sigma2 s``,
    ``z' = s - sigma0 |s| z / g(s)``, ``g(s) = F_C + (F_S - F_C) exp(-(s / v_S)^2)``,
    ``F_C(I) = F0 + A_C [coth(I / B_C) - B_C / I]`` (modified Langevin function, F0 at I = 0),
    ``sigma_i = sigma_iA I + sigma_ib``, ``F_S = F_SA I + F_SB``, ``v_S = v_sA I + v_sB``,

    commanded by the discrete skyhook law: ``I = command`` when ``y' (y' - v') > 0``, else 0.

    Parameters
    ----------
    k : float
        Stiffness of one of the four springs [N/m] (total 4k).
    command : float
        Command level of the on-off law [A or V per set], >= 0; above the set's identified
        range it warns (:class:`CommandRangeWarning`).
    parameter_set : str, path or DamperParameterSet
        A LuGre parameter set; default
        :data:`~platform_suspension.models.defaults.DEFAULT_LUGRE_SET`.
    force_scale : float or None
        Force-size factor [-] multiplying every force coefficient (sigma0*, sigma1*,
        sigma2*, F0, A_C, F_SA, F_SB), keeping the hysteresis shape; None uses the set's own.
    command_lag : float or None
        Time constant of a first-order lag of the command [s], or None (0) for none.
    delay : float
        Pure time delay of the command [s], >= 0; the simulation applies it in whole
        integration sub-steps (rounded, 1.25 ms at the default 800 per second).
    n_dampers : int
        Number of identical dampers acting in parallel, >= 1 (the study: 2).

    References
    ----------
    .. [1] The study, Eq. 16-26.
    .. [2] Canudas de Wit C., Olsson H., Astrom K.J., Lischinsky P. (1995). IEEE Trans.
       Autom. Control 40(3), 419-425.
    """

    k: float
    command: float
    parameter_set: DamperParameterSet | str = DEFAULT_LUGRE_SET
    force_scale: float | None = None
    command_lag: float | None = None
    delay: float = 0.0
    n_dampers: int = 2

    design_variables = ("k", "command")
    damper_model = LUGRE
    level_variable = "command"
    _model_name = "lugre"
    _default_set = DEFAULT_LUGRE_SET

    def __post_init__(self) -> None:
        self._validate_mr()
        n = self.n_dampers
        if isinstance(n, float) and n.is_integer():
            n = int(n)
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 1:
            raise InputError(f"MRLuGre: n_dampers must be a whole number >= 1, got {self.n_dampers!r}; "
                             f"give the number of dampers in parallel")
        n = int(n)
        object.__setattr__(self, "n_dampers", n)

    def parameter_vector(self) -> tuple:
        return lugre_vector(self.damper_parameters())

    @property
    def static_offset(self) -> float:
        """Static equilibrium relative displacement [m]: 0 (the LuGre damper has no preload)."""
        return 0.0


@dataclass(frozen=True)
class DamperSuspension(_Replace):
    """Unit with springs and a damper of any :class:`DamperModel`: the extension point.

    ``m x'' + n_d F + 4k (x - u) = 0`` with F the force law of `damper_model`: a model written
    outside the package runs wherever a built-in one does (one unit, the plate, batches).

    Parameters
    ----------
    model : DamperModel
        The damper's definition.
    k : float
        Stiffness of one of the four springs [N/m].
    level : float, default 0
        The damper's design level, passed to its force law (for an on-off law, the level
        applied while the law is on).
    parameters : mapping or sequence of float
        The model's parameters (by name, or in the model's order).
    n_dampers : int, default 1
        Identical dampers in parallel.
    command_lag : float or None
        First-order lag of the command [s].
    delay : float
        Pure delay of the command [s].

    Examples
    --------
    See ``examples/custom_damper.py``.
    """

    model: DamperModel
    k: float
    level: float = 0.0
    parameters: object = ()
    n_dampers: int = 1
    command_lag: float | None = None
    delay: float = 0.0

    design_variables = ("k", "level")
    level_variable = "level"

    def __post_init__(self) -> None:
        if not isinstance(self.model, DamperModel):
            raise InputError(f"model must be a DamperModel, got {type(self.model).__name__}; "
                             f"build one with platform_suspension.models.DamperModel")
        name = f"DamperSuspension({self.model.name})"
        object.__setattr__(self, "k", _positive(self.k, "stiffness k", name, "N/m"))
        object.__setattr__(self, "level", _non_negative(self.level, "level", name, self.damper_model.level_unit))
        object.__setattr__(self, "parameters", self.damper_model.pack(self.parameters))
        n = self.n_dampers
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 1:
            raise InputError(f"{name}: n_dampers must be a whole number >= 1, got {n!r}")
        if self.command_lag is not None:
            object.__setattr__(self, "command_lag", _non_negative(self.command_lag, "command_lag", name, "s"))
        object.__setattr__(self, "delay", _non_negative(self.delay, "delay", name, "s"))

    @property
    def damper_model(self) -> DamperModel:
        """The damper's definition (`model`)."""
        return self.model

    @property
    def lag(self) -> float:
        return 0.0 if self.command_lag is None else float(self.command_lag)

    def parameter_vector(self) -> tuple:
        return self.parameters

    def label(self) -> str:
        return f"{self.damper_model.name}(k={self.k:.6g} N/m, level={self.level:.6g} {self.damper_model.level_unit})"


#: The suspension model classes, by the names the command line uses.
SUSPENSION_TYPES = {"passive": Passive, "skyhook": Skyhook, "mr-bouc-wen": MRBoucWen, "mr-lugre": MRLuGre}
