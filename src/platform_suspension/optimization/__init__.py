"""Optimisation of design variables in a box; it knows no physics.

``Problem`` (what: variables, intervals, objective arrays for a batch of designs) +
``WeightedSum`` (how the objectives become one number: Eq. 27) + ``DifferentialEvolution``
(how to search; any object with the :class:`Algorithm` interface) + ``Termination`` (when to
stop) -> :func:`minimize` -> :class:`OptimizationResult`; or, for the trade-off, ``NSGA2`` ->
:func:`pareto` -> :class:`ParetoFront` (no scalarisation).
"""

from .algorithm import Algorithm, AlgorithmOutcome, DifferentialEvolution, Termination
from .minimize import minimize
from .pareto import NSGA2, ParetoFront, ParetoPoint, front_from, grid_front, hypervolume, non_dominated, pareto
from .problem import DesignVariable, Problem, design_columns
from .result import OptimizationResult
from .scalarize import DEFAULT_WEIGHT, WeightedSum, validate_weight, weighted_objective

__all__ = [
    "Algorithm", "AlgorithmOutcome", "DEFAULT_WEIGHT", "DesignVariable", "DifferentialEvolution", "NSGA2",
    "ParetoFront", "ParetoPoint", "front_from", "grid_front", "hypervolume", "non_dominated", "pareto",
    "OptimizationResult", "Problem", "Termination", "WeightedSum", "design_columns", "minimize",
    "validate_weight", "weighted_objective",
]
