"""Optimisation algorithms and termination criteria.

An algorithm is any object with

* ``n_objectives``: 1 for a single-objective algorithm (it minimises a scalarisation of the
  problem's objectives, e.g. Eq. 27), or the number of objectives it handles at once (a
  multi-objective algorithm such as an NSGA-II adapter, which needs no scalarisation), and
* ``run(fn, lower, upper, termination, *, seed, on_generation) -> AlgorithmOutcome``, where
  ``fn(X)`` maps a batch of designs of shape ``(n, n_var)`` to values of shape ``(n,)``
  (or ``(n, n_objectives)``) and ``on_generation(generation, best)`` is called after every
  generation.

:func:`~platform_suspension.optimization.minimize` runs one on a problem.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np

from ..errors import InputError

_STRATEGIES = ("best1bin", "best1exp", "rand1bin", "rand1exp", "rand2bin", "rand2exp",
               "randtobest1bin", "randtobest1exp", "currenttobest1bin", "currenttobest1exp",
               "best2bin", "best2exp")


@dataclass(frozen=True)
class AlgorithmOutcome:
    """What an algorithm's :meth:`run` returns.

    Attributes
    ----------
    x : numpy.ndarray
        Best design, shape (n_var,) (a multi-objective algorithm: the front, (n, n_var)).
    fun : float or numpy.ndarray
        Its value(s).
    nit : int
        Generations (iterations) of the search.
    success : bool
        True if the search met its tolerance before its limit.
    message : str
        Why it stopped.
    history : numpy.ndarray
        Best value after each generation (index 0: the initial population).
    polished : bool
        True if a local refinement improved on the global search.
    """

    x: np.ndarray
    fun: float | np.ndarray
    nit: int
    success: bool
    message: str
    history: np.ndarray
    polished: bool = False


class Algorithm(Protocol):
    """The interface :func:`~platform_suspension.optimization.minimize` expects (see the module docstring)."""

    n_objectives: int

    def run(self, fn: Callable[[np.ndarray], np.ndarray], lower: np.ndarray, upper: np.ndarray,
            termination: "Termination", *, seed: int,
            on_generation: Callable[[int, float], None] | None = None) -> AlgorithmOutcome: ...


@dataclass(frozen=True)
class DifferentialEvolution:
    """Seeded differential evolution with a gradient polish of the best member.

    The global search is :func:`scipy.optimize.differential_evolution` with the whole
    generation evaluated as one batch (``vectorized=True, updating="deferred"``), so every
    generation is a single parallel simulation call. The polish is L-BFGS-B in coordinates
    scaled to the unit box, with central-difference gradients evaluated as one batch of
    ``2 n_var + 1`` designs; it is kept only if it improves the objective. Then, where the best
    design lies within :data:`BOUND_SNAP` of the interval from a bound but not on it, the design
    with those variables on their bounds is evaluated once and kept if it is better: an optimum on
    a bound (the study's MR suspensions end on the corner of their box) is not left a rounding's
    worth of noise inside it by a polish whose finite differences the objective's roughness
    misleads.

    Parameters
    ----------
    population_size : int, default 10
        Population per design variable (SciPy's ``popsize``); the generation holds
        ``population_size * n_var`` designs.
    mutation : float or (float, float), default (0.5, 1.0)
        Differential weight, or a dithering range.
    recombination : float, default 0.7
        Crossover probability.
    strategy : str, default "best1bin"
        SciPy's strategy name.
    init : str, default "latinhypercube"
        Initial population sampling.
    polish : bool, default True
        Refine the best member with L-BFGS-B.
    polish_step : float, default 1e-4
        Finite-difference step of the polish, as a fraction of each search interval [-].
    polish_maxiter : int, default 60
        Maximum L-BFGS-B iterations.

    References
    ----------
    .. [1] Storn, R., Price, K. (1997). Differential evolution - a simple and efficient
       heuristic for global optimization over continuous spaces. J. Global Optim. 11, 341-359.
    """

    population_size: int = 10
    mutation: float | tuple[float, float] = (0.5, 1.0)
    recombination: float = 0.7
    strategy: str = "best1bin"
    init: str = "latinhypercube"
    polish: bool = True
    polish_step: float = 1e-4
    polish_maxiter: int = 60

    #: A single-objective algorithm: it minimises a scalarisation (Eq. 27).
    n_objectives = 1

    def __post_init__(self) -> None:
        if int(self.population_size) != self.population_size or self.population_size < 5:
            raise InputError(f"population size must be an integer >= 5, got {self.population_size!r}; use e.g. 10")
        mut = np.atleast_1d(np.asarray(self.mutation, dtype=float))
        if mut.size not in (1, 2) or np.any(~np.isfinite(mut)) or np.any(mut < 0) or np.any(mut > 2):
            raise InputError(f"mutation must be a number or a range within [0, 2], got {self.mutation!r}; use e.g. (0.5, 1.0)")
        if not (0.0 <= self.recombination <= 1.0):
            raise InputError(f"recombination must lie in [0, 1], got {self.recombination!r}; use e.g. 0.7")
        if self.strategy not in _STRATEGIES:
            raise InputError(f"unknown strategy {self.strategy!r}; choose one of {', '.join(_STRATEGIES)}")
        if self.init not in ("latinhypercube", "sobol", "halton", "random"):
            raise InputError(f"unknown initialisation {self.init!r}; choose latinhypercube, sobol, halton or random")
        if not (0.0 < self.polish_step < 0.1):
            raise InputError(f"polish step must lie in (0, 0.1) of the interval, got {self.polish_step!r}; use e.g. 1e-4")
        if int(self.polish_maxiter) != self.polish_maxiter or self.polish_maxiter < 1:
            raise InputError(f"polish iterations must be a positive integer, got {self.polish_maxiter!r}")

    def run(self, fn, lower, upper, termination: "Termination", *, seed: int,
            on_generation=None) -> AlgorithmOutcome:
        """Seeded differential evolution of `fn` over the box, then the polish.

        Parameters
        ----------
        fn : callable
            ``fn(X) -> f`` for a batch of shape (n, n_var); f of shape (n,).
        lower, upper : numpy.ndarray
            The box.
        termination : Termination
            When the global search stops.
        seed : int
            Seed of the search; the same seed gives bit-identical results.
        on_generation : callable, optional
            ``on_generation(generation, best)`` after every generation.

        Returns
        -------
        AlgorithmOutcome
        """
        from scipy.optimize import differential_evolution

        history: list[float] = []

        def de_func(xt: np.ndarray) -> np.ndarray:
            # SciPy hands a vectorised objective the designs as columns, shape (n_var, S).
            f = fn(np.ascontiguousarray(np.atleast_2d(xt.T)))
            if not history:  # first call: the initial population
                history.append(float(np.min(f)))
            return f

        def callback(intermediate_result):
            history.append(float(intermediate_result.fun))
            if on_generation is not None:
                on_generation(len(history) - 1, history[-1])

        with warnings.catch_warnings():
            # SciPy warns that `updating` is forced to "deferred" when vectorised: we ask for it.
            warnings.simplefilter("ignore", UserWarning)
            de = differential_evolution(
                de_func, list(zip(lower, upper)), strategy=self.strategy,
                maxiter=int(termination.max_generations), popsize=int(self.population_size),
                tol=termination.tol, atol=termination.atol, mutation=self.mutation,
                recombination=self.recombination, rng=seed, callback=callback,
                polish=False, init=self.init, updating="deferred", vectorized=True,
            )
        x_best, f_best = np.asarray(de.x, dtype=float), float(de.fun)
        polished = False
        if self.polish:
            x_pol, f_pol = polish_box(fn, x_best, lower, upper, self.polish_step, self.polish_maxiter)
            if f_pol < f_best:
                x_best, f_best, polished = x_pol, f_pol, True
        snapped = snapped_to_bounds(x_best, lower, upper)
        if snapped is not None:
            f_snap = float(fn(snapped[None, :])[0])
            if f_snap < f_best:
                x_best, f_best = snapped, f_snap
        return AlgorithmOutcome(x=x_best, fun=f_best, nit=int(de.nit), success=bool(de.success),
                                message=str(de.message), history=np.array(history), polished=polished)


#: Distance from a bound, as a fraction of the interval, within which a best design's variable is
#: tried on the bound [-].
BOUND_SNAP = 0.02


def snapped_to_bounds(x, lower, upper):
    """`x` with every variable within :data:`BOUND_SNAP` of the interval from a bound set on that
    bound, or None when no variable is near a bound without lying on it."""
    span = upper - lower
    near_lower = (x - lower <= BOUND_SNAP * span) & (x != lower)
    near_upper = (upper - x <= BOUND_SNAP * span) & (x != upper) & ~near_lower
    if not (np.any(near_lower) or np.any(near_upper)):
        return None
    return np.where(near_lower, lower, np.where(near_upper, upper, x))


def polish_box(fn, x0, lower, upper, step, maxiter):
    """L-BFGS-B from `x0` in unit-box coordinates; the value and the central-difference
    gradient come from one batch of 2 n + 1 designs (one parallel evaluation)."""
    from scipy.optimize import minimize as scipy_minimize

    span = upper - lower
    n = x0.size
    eye = np.eye(n)

    def value_and_gradient(u):
        up = np.minimum(u + step * eye, 1.0)
        dn = np.maximum(u - step * eye, 0.0)
        f = fn(to_box(np.vstack([u[None, :], up, dn]), lower, upper))
        h = np.diag(up) - np.diag(dn)  # one-sided at a bound: the actual spacing
        return float(f[0]), (f[1:n + 1] - f[n + 1:]) / h

    u0 = np.clip((x0 - lower) / span, 0.0, 1.0)
    res = scipy_minimize(value_and_gradient, u0, jac=True, method="L-BFGS-B",
                         bounds=[(0.0, 1.0)] * n, options={"maxiter": int(maxiter)})
    return to_box(np.clip(res.x, 0.0, 1.0), lower, upper), float(res.fun)


def to_box(u, lower, upper):
    """Unit-box coordinates to design values, never outside [lower, upper] by rounding."""
    return np.clip(lower + (upper - lower) * u, lower, upper)


@dataclass(frozen=True)
class Termination:
    """When the global search stops.

    Parameters
    ----------
    max_generations : int, default 100
        Maximum number of generations.
    tol : float, default 1e-3
        Relative tolerance: stop when the standard deviation of the generation's objective
        values falls below ``atol + tol * |mean|`` (SciPy's criterion).
    atol : float, default 0
        Absolute tolerance of the same criterion [-] (f_op is dimensionless, about 1).
    """

    max_generations: int = 100
    tol: float = 1e-3
    atol: float = 0.0

    def __post_init__(self) -> None:
        if int(self.max_generations) != self.max_generations or self.max_generations < 1:
            raise InputError(f"maximum generations must be a positive integer, got {self.max_generations!r}; use e.g. 100")
        for label, value in (("tol", self.tol), ("atol", self.atol)):
            if not (np.isfinite(value) and value >= 0):
                raise InputError(f"termination {label} must be >= 0, got {value!r}; use e.g. {label} = 1e-3")
        if self.tol == 0 and self.atol == 0:
            raise InputError("termination needs tol > 0 or atol > 0; otherwise only max_generations stops the search")
