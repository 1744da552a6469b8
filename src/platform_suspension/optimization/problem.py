"""Optimisation problems: design variables in a box and the Eq. 27 objective, evaluated in batches.

A :class:`Problem` knows *what* is optimised (variables, bounds, weight, how to get the two
metrics of a batch of designs); the :mod:`~platform_suspension.optimization.algorithm` knows
*how*; :func:`~platform_suspension.optimization.minimize.minimize` runs one on the other.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np

from ..errors import InputError, SimulationError
from .objective import DEFAULT_WEIGHT, validate_weight, weighted_objective

#: A metrics function maps a batch of designs, ``{variable name: array of n values}``, to the
#: pair (f_acc [m/s^2], f_disp [m]) of arrays of n values.
MetricsFunction = Callable[[Mapping[str, np.ndarray]], tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class DesignVariable:
    """One design variable and its search interval.

    Attributes
    ----------
    name : str
        Parameter name of the suspension model (``"k"``, ``"c"``, ``"c_sky"``, ``"command"``).
    lower, upper : float
        Search interval, ``lower < upper``, in the variable's unit.
    unit : str
        Unit, for display (``"N/m"``, ``"N s/m"``, ``"A"``).
    """

    name: str
    lower: float
    upper: float
    unit: str = ""

    def __post_init__(self) -> None:
        try:
            lo, hi = float(self.lower), float(self.upper)
        except (TypeError, ValueError):
            raise InputError(
                f"interval of {self.name!r} must be two numbers, got [{self.lower!r}, {self.upper!r}]; give [lower, upper]"
            ) from None
        if not (np.isfinite(lo) and np.isfinite(hi)):
            raise InputError(f"interval of {self.name!r} is not finite: [{lo:g}, {hi:g}]; give finite bounds")
        if lo >= hi:
            what = "empty" if lo == hi else "inverted"
            raise InputError(
                f"interval of {self.name!r} is {what}: [{lo:g}, {hi:g}]; give lower < upper"
            )
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)

    @property
    def midpoint(self) -> float:
        """Centre of the interval: the nominal value of Eq. 27."""
        return 0.5 * (self.lower + self.upper)


@dataclass(frozen=True)
class Metrics:
    """The two metrics of Eq. 27 for one design or a batch.

    Attributes
    ----------
    weighted_rms_acceleration : numpy.ndarray or float
        f_acc, RMS of the Wd-weighted absolute platform acceleration (Eq. 28) [m/s^2].
    rms_relative_displacement : numpy.ndarray or float
        f_disp, RMS of the relative displacement about the static equilibrium (Eq. 29) [m].
    """

    weighted_rms_acceleration: np.ndarray | float
    rms_relative_displacement: np.ndarray | float


class Problem:
    """Minimise Eq. 27 over a box of design variables.

    Parameters
    ----------
    variables : sequence of DesignVariable
        The design variables and their search intervals.
    metrics : callable
        ``metrics({name: values}) -> (f_acc, f_disp)`` for a batch of designs (arrays of equal
        length); e.g. a wrapper of :func:`platform_suspension.simulation.simulate_batch`.
    weight : float, default 0.9
        Weight w of the comfort term of Eq. 27, 0 < w < 1.
    name : str
        Label for progress and reports.

    Notes
    -----
    The nominal metrics (the normalisers of Eq. 27) are those of the design at the midpoint
    of every interval; they are computed once, on first use.

    References
    ----------
    .. [1] The study, Eq. 27-29.
    """

    def __init__(self, variables: Sequence[DesignVariable], metrics: MetricsFunction, *,
                 weight: float = DEFAULT_WEIGHT, name: str = "problem") -> None:
        variables = tuple(variables)
        if not variables:
            raise InputError("a problem needs at least one design variable; give e.g. k and c with their intervals")
        names = [v.name for v in variables]
        if len(set(names)) != len(names):
            raise InputError(f"design variables must have distinct names, got {names}; remove the duplicate")
        self.variables = variables
        self.metrics = metrics
        self.weight = validate_weight(weight)
        self.name = name
        self._nominal: Metrics | None = None

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.variables)

    @property
    def n_var(self) -> int:
        return len(self.variables)

    @property
    def lower(self) -> np.ndarray:
        return np.array([v.lower for v in self.variables])

    @property
    def upper(self) -> np.ndarray:
        return np.array([v.upper for v in self.variables])

    @property
    def midpoint(self) -> np.ndarray:
        """The nominal design: the centre of every search interval."""
        return np.array([v.midpoint for v in self.variables])

    def designs(self, X) -> dict[str, np.ndarray]:
        """``{name: column}`` of a batch `X` of shape (n, n_var) (or one design of shape (n_var,))."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if X.shape[1] != self.n_var:
            raise InputError(f"designs must have {self.n_var} columns ({', '.join(self.names)}), got {X.shape[1]}")
        return {name: np.ascontiguousarray(X[:, i]) for i, name in enumerate(self.names)}

    def evaluate(self, X) -> Metrics:
        """The two metrics of each design of the batch `X` (shape (n, n_var))."""
        f_acc, f_disp = self.metrics(self.designs(X))
        f_acc = np.asarray(f_acc, dtype=float)
        f_disp = np.asarray(f_disp, dtype=float)
        bad = ~(np.isfinite(f_acc) & np.isfinite(f_disp))
        if np.any(bad):
            x_bad = np.atleast_2d(X)[int(np.flatnonzero(bad)[0])]
            design = ", ".join(f"{n}={v:g}" for n, v in zip(self.names, x_bad))
            raise SimulationError(f"{self.name}: non-finite metrics at design {design}; narrow the search intervals")
        return Metrics(f_acc, f_disp)

    @property
    def nominal(self) -> Metrics:
        """Metrics at the midpoint of the intervals (scalars), the normalisers of Eq. 27."""
        if self._nominal is None:
            m = self.evaluate(self.midpoint[None, :])
            self._nominal = Metrics(float(m.weighted_rms_acceleration[0]), float(m.rms_relative_displacement[0]))
        return self._nominal

    def objective_from_metrics(self, metrics: Metrics) -> np.ndarray:
        """Eq. 27 of already evaluated metrics."""
        nom = self.nominal
        return weighted_objective(metrics.weighted_rms_acceleration, metrics.rms_relative_displacement,
                                  nom.weighted_rms_acceleration, nom.rms_relative_displacement, self.weight)

    def objective(self, X) -> np.ndarray:
        """f_op (Eq. 27) of each design of the batch `X` (shape (n, n_var)) [-]."""
        return self.objective_from_metrics(self.evaluate(X))

    def __repr__(self) -> str:
        box = ", ".join(f"{v.name} in [{v.lower:g}, {v.upper:g}]" for v in self.variables)
        return f"Problem({self.name!r}: {box}, w={self.weight:g})"


class SimulatedMetrics:
    """Metrics function backed by the compiled simulation of one suspension template.

    Calling it with ``{name: values}`` simulates every candidate in one parallel batch
    (:func:`platform_suspension.simulation.simulate_batch`) over the integration window and
    returns ``(f_acc, f_disp)``.

    Parameters
    ----------
    template : Passive, Skyhook, MRBoucWen or MRLuGre
        Fixes the model, damper parameter set, force-size factor and command dynamics.
    mass : float
        Moving mass [kg].
    base : AxisMotion
        Base motion (one axis of a record).
    integration_time_s : float
        T of Eq. 28-29 [s].
    start_s : float, default 0
        Start of the window in the record [s].
    weighting : str, default "Wd"
        Weighting of the acceleration.
    """

    def __init__(self, template, mass: float, base, integration_time_s: float, *, start_s: float = 0.0,
                 weighting: str = "Wd") -> None:
        self.template = template
        self.mass = mass
        self.base = base
        self.integration_time_s = float(integration_time_s)
        self.start_s = float(start_s)
        self.weighting = weighting

    def __call__(self, designs):
        from ..simulation import simulate_batch

        m = simulate_batch(self.template, designs, self.mass, self.base, self.integration_time_s,
                           start=self.start_s, weighting=self.weighting)
        return m.weighted_rms_acceleration, m.rms_relative_displacement


def suspension_problem(template, variables: Sequence[DesignVariable], mass: float, base, *,
                       integration_time_s: float = 20.0, start_s: float = 0.0,
                       weight: float = DEFAULT_WEIGHT, weighting: str = "Wd",
                       name: str | None = None) -> Problem:
    """The Eq. 27 problem of one suspension on one axis, evaluated by simulation.

    Parameters
    ----------
    template : Passive, Skyhook, MRBoucWen or MRLuGre
        Suspension model; its design-variable values are replaced by the candidates'.
    variables : sequence of DesignVariable
        Design variables (names among ``template.design_variables``) and intervals.
    mass : float
        Moving mass [kg].
    base : AxisMotion
        Base motion, e.g. ``record.axis("x")``.
    integration_time_s : float, default 20
        T of Eq. 28-29 [s].
    start_s : float, default 0
        Start of the window in the record [s].
    weight : float, default 0.9
        w of Eq. 27.
    weighting : str, default "Wd"
        Weighting of the acceleration (Eq. 28).
    name : str, optional
        Label; default the template's class name.

    Returns
    -------
    Problem

    Raises
    ------
    InputError
        A variable the model does not have, a non-positive T, or a record shorter than
        `start_s` + T.

    References
    ----------
    .. [1] The study, Eq. 27-29.
    """
    allowed = getattr(template, "design_variables", ())
    for v in variables:
        if v.name not in allowed:
            raise InputError(
                f"{type(template).__name__} has no design variable {v.name!r}; its design variables are {', '.join(allowed)}"
            )
    T = float(integration_time_s)
    if not (np.isfinite(T) and T > 0):
        raise InputError(f"integration time must be positive, got {integration_time_s!r} s; use e.g. 20 s")
    available = base.duration_s - start_s
    if available + 0.5 / base.fs < T:
        raise InputError(
            f"the excitation's {getattr(base, 'name', '')} axis lasts {base.duration_s:g} s, too short for "
            f"T = {T:g} s from {start_s:g} s; give a record of at least {start_s + T:g} s or a shorter integration time"
        )
    metrics = SimulatedMetrics(template, mass, base, T, start_s=start_s, weighting=weighting)
    return Problem(variables, metrics, weight=weight, name=name or type(template).__name__)
