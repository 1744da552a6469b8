"""Trade-offs: the non-dominated set of a problem's objectives (a Pareto front).

``Problem`` + :class:`NSGA2` (a seeded adapter of pymoo's NSGA-II with the
:class:`~platform_suspension.optimization.algorithm.Algorithm` interface) + ``Termination``
-> :func:`pareto` -> :class:`ParetoFront`. No scalarisation is needed: every objective of the
problem is minimised at once. It knows no physics.

References
----------
.. [1] Deb, K., Pratap, A., Agarwal, S., Meyarivan, T. (2002). A fast and elitist
   multiobjective genetic algorithm: NSGA-II. IEEE Trans. Evol. Comput. 6(2), 182-197.
.. [2] Blank, J., Deb, K. (2020). pymoo: Multi-objective optimization in Python. IEEE Access
   8, 89497-89509.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Callable, Mapping, Sequence

import numpy as np

from ..errors import InputError
from .algorithm import AlgorithmOutcome, Termination
from .problem import Problem


def non_dominated(F) -> np.ndarray:
    """Indices of the mutually non-dominated rows of `F` (all minimised), duplicates kept once.

    Parameters
    ----------
    F : array_like
        Objective values, shape (n, n_obj).

    Returns
    -------
    numpy.ndarray
        Row indices, sorted by the first objective (then the next ones).
    """
    F = np.atleast_2d(np.asarray(F, dtype=float))
    order = np.lexsort(F.T[::-1])
    S = F[order]
    keep = np.zeros(S.shape[0], dtype=bool)
    kept = S[:0]
    # In the sorted order, a block of rows at a time: a row goes if a row kept before it is no
    # worse in every objective (it dominates or repeats it), or if a row of its own block
    # dominates it or repeats it earlier.
    for a in range(0, S.shape[0], 64):
        B = S[a:a + 64]
        rows = np.flatnonzero(~np.any(np.all(kept[None, :, :] <= B[:, None, :], axis=2), axis=1))
        R = B[rows]
        no_worse = np.all(R[None, :, :] <= R[:, None, :], axis=2)
        better = np.any(R[None, :, :] < R[:, None, :], axis=2)
        earlier = np.arange(R.shape[0])[None, :] < np.arange(R.shape[0])[:, None]
        rows = rows[~np.any(no_worse & (better | earlier), axis=1)]
        keep[a + rows] = True
        kept = np.vstack([kept, B[rows]])
    return order[keep]


def hypervolume(F, reference) -> float:
    """Hypervolume dominated by the points `F` up to the `reference` point (pymoo's indicator).

    Parameters
    ----------
    F : array_like
        Objective values, shape (n, n_obj), all minimised.
    reference : array_like
        Reference point, shape (n_obj,), in the objectives' units; points not better than it
        in every objective add nothing.

    Returns
    -------
    float
        The hypervolume, in the product of the objectives' units.
    """
    from pymoo.indicators.hv import HV

    F = np.atleast_2d(np.asarray(F, dtype=float))
    ref = np.asarray(reference, dtype=float).reshape(-1)
    if ref.size != F.shape[1] or not np.all(np.isfinite(ref)):
        raise InputError(f"reference point must have {F.shape[1]} finite values, got {list(ref)}")
    inside = np.all(F < ref, axis=1)
    if not np.any(inside):
        return 0.0
    return float(HV(ref_point=ref)(F[inside]))


@dataclass(frozen=True)
class NSGA2:
    """Seeded NSGA-II (pymoo) over a box: a multi-objective algorithm.

    Each generation is evaluated as one batch (one call of ``fn``). The outcome's ``x`` is the
    non-dominated set of every design evaluated during the search (an archive, so no good
    design found early is lost), ``fun`` its objectives.

    Parameters
    ----------
    population_size : int, default 40
        Designs per generation.
    n_objectives : int, default 2
        Objectives it handles at once.
    crossover_eta, mutation_eta : float, default 15, 20
        Distribution indices of the simulated binary crossover and the polynomial mutation [-].

    Notes
    -----
    Only ``Termination.max_generations`` stops the search (the tolerances apply to a
    single-objective search). The same seed gives bit-identical results.
    """

    population_size: int = 40
    n_objectives: int = 2
    crossover_eta: float = 15.0
    mutation_eta: float = 20.0

    def __post_init__(self) -> None:
        if int(self.population_size) != self.population_size or self.population_size < 4:
            raise InputError(f"population size must be an integer >= 4, got {self.population_size!r}; use e.g. 40")
        if int(self.n_objectives) != self.n_objectives or self.n_objectives < 2:
            raise InputError(f"NSGA-II needs at least 2 objectives, got {self.n_objectives!r}; "
                             "use minimize with a single-objective algorithm for one")
        for label, value in (("crossover eta", self.crossover_eta), ("mutation eta", self.mutation_eta)):
            if not (np.isfinite(value) and value > 0):
                raise InputError(f"{label} must be positive, got {value!r}; use e.g. 15")

    def run(self, fn: Callable[[np.ndarray], np.ndarray], lower, upper, termination: Termination, *,
            seed: int, on_generation=None, n_constraints: int = 0) -> AlgorithmOutcome:
        """NSGA-II of `fn` over the box ``[lower, upper]``.

        Parameters
        ----------
        fn : callable
            ``fn(X) -> F`` for a batch of shape (n, n_var); F of shape (n, n_objectives), or
            (n, n_objectives + n_constraints) with the constraint values ``g`` (feasible: all
            <= 0) in the last columns.
        n_constraints : int, default 0
            Inequality constraints: pymoo's constrained NSGA-II (feasibility first in its
            tournament and survival, Deb's rule), and the outcome holds the non-dominated
            feasible designs only (none feasible: the least infeasible design, ``success``
            False).
        lower, upper : numpy.ndarray
            The box.
        termination : Termination
            ``max_generations`` generations.
        seed : int
            Seed of the search.
        on_generation : callable, optional
            ``on_generation(generation, size)`` after every generation, with the size of the
            archive's non-dominated set.

        Returns
        -------
        AlgorithmOutcome
            ``x`` (n, n_var) and ``fun`` (n, n_objectives) of the front; ``history`` the size
            of the front after each generation.
        """
        from pymoo.algorithms.moo.nsga2 import NSGA2 as PymooNSGA2
        from pymoo.config import Config
        from pymoo.core.callback import Callback
        from pymoo.core.problem import Problem as PymooProblem
        from pymoo.operators.crossover.sbx import SBX
        from pymoo.operators.mutation.pm import PM
        from pymoo.optimize import minimize as pymoo_minimize

        Config.warnings["not_compiled"] = False
        lower = np.asarray(lower, dtype=float)
        upper = np.asarray(upper, dtype=float)
        n_obj = int(self.n_objectives)
        archive_x: list[np.ndarray] = []
        archive_f: list[np.ndarray] = []
        history: list[float] = []

        n_con = int(n_constraints)
        archive_g: list[np.ndarray] = []

        class Wrapped(PymooProblem):
            def __init__(self):
                super().__init__(n_var=lower.size, n_obj=n_obj, n_ieq_constr=n_con, xl=lower, xu=upper)

            def _evaluate(self, x, out, *args, **kwargs):
                X = np.clip(np.ascontiguousarray(x, dtype=float), lower, upper)
                FG = np.asarray(fn(X), dtype=float).reshape(X.shape[0], n_obj + n_con)
                archive_x.append(X)
                archive_f.append(FG[:, :n_obj])
                archive_g.append(FG[:, n_obj:])
                out["F"] = FG[:, :n_obj]
                if n_con:
                    out["G"] = FG[:, n_obj:]

        def feasible_rows() -> np.ndarray:
            G = np.vstack(archive_g)
            return np.flatnonzero(np.all(G <= 0.0, axis=1)) if n_con else np.arange(G.shape[0])

        def front_size() -> int:
            rows = feasible_rows()
            return len(non_dominated(np.vstack(archive_f)[rows])) if rows.size else 0

        class Progress(Callback):
            def notify(self, algorithm):
                history.append(float(front_size()))
                if on_generation is not None:
                    on_generation(len(history) - 1, history[-1])

        algorithm = PymooNSGA2(pop_size=int(self.population_size), crossover=SBX(eta=self.crossover_eta, prob=0.9),
                               mutation=PM(eta=self.mutation_eta), eliminate_duplicates=True)
        res = pymoo_minimize(Wrapped(), algorithm, ("n_gen", int(termination.max_generations)), seed=int(seed),
                             callback=Progress(), verbose=False, save_history=False)
        X_all, F_all, G_all = np.vstack(archive_x), np.vstack(archive_f), np.vstack(archive_g)
        rows = feasible_rows()
        if rows.size == 0:
            least = int(np.argmin(np.max(G_all, axis=1)))
            return AlgorithmOutcome(x=X_all[[least]], fun=F_all[[least]], nit=int(res.algorithm.n_gen),
                                    success=False, message="no feasible design: the least infeasible one",
                                    history=np.array(history))
        idx = rows[non_dominated(F_all[rows])]
        return AlgorithmOutcome(x=X_all[idx], fun=F_all[idx], nit=int(res.algorithm.n_gen),
                                success=True, message="maximum generations reached", history=np.array(history))


@dataclass(frozen=True)
class ParetoPoint:
    """One design of a front: its parameters and objectives (in their units)."""

    parameters: Mapping[str, float]
    objectives: Mapping[str, float]


@dataclass(frozen=True)
class ParetoFront:
    """The non-dominated designs of a problem, sorted by the first objective.

    Attributes
    ----------
    X : numpy.ndarray
        Designs, shape (n, n_var).
    F : numpy.ndarray
        Their objectives, shape (n, n_obj), all minimised.
    variables, units : tuple of str
        Design variables and their units.
    objectives : tuple of str
        Objective names (column order of `F`).
    lower, upper : numpy.ndarray
        Search intervals.
    reference_point : numpy.ndarray
        Default reference of :meth:`hypervolume`: the worst value of each objective on the
        front plus 10 % of its range on the front.
    seed, nit, nfev : int
        Seed, generations and designs evaluated.
    name : str
        The problem's label.
    feasible : bool
        False when no design of the intervals met the problem's constraints: the front is then
        the least infeasible design alone.
    """

    X: np.ndarray
    F: np.ndarray
    variables: tuple[str, ...]
    units: tuple[str, ...]
    objectives: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    reference_point: np.ndarray
    seed: int = 0
    nit: int = 0
    nfev: int = 0
    name: str = "problem"
    history: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    feasible: bool = True

    def __post_init__(self) -> None:
        for attr in ("X", "F", "lower", "upper", "reference_point", "history"):
            arr = np.array(getattr(self, attr), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, attr, arr)

    def __len__(self) -> int:
        return int(self.F.shape[0])

    @property
    def points(self) -> tuple[ParetoPoint, ...]:
        """Every design of the front with its objectives."""
        return tuple(ParetoPoint(MappingProxyType(dict(zip(self.variables, map(float, x)))),
                                 MappingProxyType(dict(zip(self.objectives, map(float, f)))))
                     for x, f in zip(self.X, self.F))

    @property
    def intervals(self) -> dict[str, list[float]]:
        """``{variable: [lower, upper]}``."""
        return {n: [float(lo), float(hi)] for n, lo, hi in zip(self.variables, self.lower, self.upper)}

    def hypervolume(self, reference=None) -> float:
        """Hypervolume of the front up to `reference` (default :attr:`reference_point`), pymoo's indicator."""
        return hypervolume(self.F, self.reference_point if reference is None else reference)

    def to_dict(self, reference=None) -> dict:
        """JSON-ready: ``intervals``, ``points`` (parameters and objectives), ``hypervolume``, ``reference_point``."""
        ref = self.reference_point if reference is None else np.asarray(reference, dtype=float)
        return {
            "intervals": self.intervals,
            "points": [{"parameters": dict(p.parameters), **dict(p.objectives)} for p in self.points],
            "hypervolume": self.hypervolume(ref),
            "reference_point": [float(v) for v in ref],
            "seed": self.seed,
            "generations": self.nit,
            "evaluations": self.nfev,
            "feasible": bool(self.feasible),
        }

    def to_pandas(self):
        """One row per design: the variables' and the objectives' columns (the JSON keys)."""
        try:
            import pandas as pd
        except ImportError:
            raise InputError("to_pandas() needs pandas, which is not installed; pip install pandas") from None
        data = {n: self.X[:, i] for i, n in enumerate(self.variables)}
        data.update({o: self.F[:, j] for j, o in enumerate(self.objectives)})
        return pd.DataFrame(data)

    def plot(self, ax, x: str | None = None, y: str | None = None, **kwargs):
        """Draw the front on the axes `ax` (first objective along x by default); returns `ax`.

        The optimisation layer draws nothing by itself: it needs the axes to draw on
        (:func:`platform_suspension.report.tradeoff.plot_front` makes a figure of a front).
        """
        if ax is None or not callable(getattr(ax, "plot", None)):
            raise InputError("plot() needs the axes to draw on; pass ax=..., or use report.tradeoff.plot_front(front)")
        x = self.objectives[0] if x is None else x
        y = self.objectives[1] if y is None else y
        i, j = self.objectives.index(x), self.objectives.index(y)
        order = np.argsort(self.F[:, i], kind="stable")
        kwargs.setdefault("marker", ".")
        kwargs.setdefault("label", self.name)
        ax.plot(self.F[order, i], self.F[order, j], **kwargs)
        ax.set_xlabel(x)
        ax.set_ylabel(y)
        return ax


def pareto(problem: Problem, algorithm=None, termination: Termination | None = None, *, seed: int = 0,
           callback: Callable[[int, float], None] | None = None) -> ParetoFront:
    """The non-dominated designs of every objective of `problem` (no scalarisation).

    Parameters
    ----------
    problem : Problem
        Design variables, intervals and the batch evaluation of at least two objectives.
    algorithm : object, optional
        A multi-objective algorithm (``n_objectives`` equal to the problem's); default
        ``NSGA2()``.
    termination : Termination, optional
        Default ``Termination(max_generations=40)``.
    seed : int, default 0
        Seed; the same problem and seed give bit-identical fronts.
    callback : callable, optional
        ``callback(generation, front_size)`` after every generation.

    Returns
    -------
    ParetoFront

    Examples
    --------
    >>> front = pareto(problem, NSGA2(population_size=40), Termination(max_generations=40), seed=0)
    >>> front.hypervolume(), len(front)
    """
    if not isinstance(problem, Problem):
        raise InputError(f"problem must be a Problem, got {type(problem).__name__}")
    if problem.n_obj < 2:
        raise InputError(f"{problem.name}: a front needs at least two objectives, it has {problem.n_obj}; "
                         "use minimize for one")
    algorithm = NSGA2(n_objectives=problem.n_obj) if algorithm is None else algorithm
    termination = Termination(max_generations=40) if termination is None else termination
    if not callable(getattr(algorithm, "run", None)):
        raise InputError(f"algorithm must have a run() method, got {type(algorithm).__name__}")
    if not isinstance(termination, Termination):
        raise InputError(f"termination must be a Termination, got {type(termination).__name__}")
    if isinstance(seed, bool) or int(seed) != seed or seed < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}; use e.g. --seed 0")
    if int(getattr(algorithm, "n_objectives", 1)) != problem.n_obj:
        raise InputError(f"{type(algorithm).__name__} handles {getattr(algorithm, 'n_objectives', 1)} objectives, "
                         f"the problem has {problem.n_obj}; give a multi-objective algorithm for {problem.n_obj}")
    nfev = 0

    def fn(X: np.ndarray) -> np.ndarray:
        nonlocal nfev
        nfev += X.shape[0]
        F, G = problem.evaluate_with_constraints(X)
        return np.hstack([F, G]) if problem.n_con else F

    extra = {"n_constraints": problem.n_con} if problem.n_con else {}
    outcome = algorithm.run(fn, problem.lower, problem.upper, termination, seed=int(seed), on_generation=callback,
                            **extra)
    X = np.atleast_2d(np.asarray(outcome.x, dtype=float))
    F = np.atleast_2d(np.asarray(outcome.fun, dtype=float))
    idx = non_dominated(F)
    front = front_from(X[idx], F[idx], problem, seed=int(seed), nit=int(outcome.nit), nfev=nfev,
                       history=outcome.history)
    if problem.n_con and not outcome.success:
        import dataclasses

        front = dataclasses.replace(front, feasible=False)
    return front


def front_from(X, F, problem: Problem, *, seed: int = 0, nit: int = 0, nfev: int = 0, history=None,
               reference=None) -> ParetoFront:
    """A :class:`ParetoFront` of the non-dominated rows of (X, F) of `problem` (e.g. a grid search)."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    F = np.atleast_2d(np.asarray(F, dtype=float))
    idx = non_dominated(F)
    X, F = X[idx], F[idx]
    if reference is None:
        hi, lo = F.max(axis=0), F.min(axis=0)
        reference = hi + 0.1 * np.where(hi > lo, hi - lo, np.abs(hi))
    return ParetoFront(X=X, F=F, variables=problem.names, units=tuple(v.unit for v in problem.variables),
                       objectives=problem.objectives, lower=problem.lower, upper=problem.upper,
                       reference_point=np.asarray(reference, dtype=float), seed=seed, nit=nit, nfev=nfev,
                       name=problem.name, history=np.zeros(0) if history is None else history)


def grid_front(problem: Problem, n: int | Sequence[int] = 41) -> ParetoFront:
    """Brute force: the non-dominated designs of a full grid over the box (one batch).

    Parameters
    ----------
    problem : Problem
    n : int or sequence of int, default 41
        Grid points per variable.
    """
    counts = [int(n)] * problem.n_var if np.ndim(n) == 0 else [int(v) for v in n]
    axes = [np.linspace(v.lower, v.upper, c) for v, c in zip(problem.variables, counts)]
    X = np.column_stack([g.reshape(-1) for g in np.meshgrid(*axes, indexing="ij")])
    return front_from(X, problem.evaluate(X), problem, nfev=X.shape[0])
