"""Eq. 27 objective, design variables and the Problem object."""

import math

import numpy as np
import pytest

from platform_suspension.errors import InputError
from platform_suspension.optimization import DesignVariable, Problem, WeightedSum, validate_weight, weighted_objective


def test_objective_is_one_at_the_nominal_design_and_weights_the_two_terms():
    assert weighted_objective(0.3, 0.002, 0.3, 0.002, 0.9) == pytest.approx(1.0, abs=1e-15)
    # Halving the acceleration alone removes half of the weight w (the paper's w = 0.9).
    assert weighted_objective(0.15, 0.002, 0.3, 0.002, 0.9) == pytest.approx(1.0 - 0.45, abs=1e-15)
    # The travel term carries 1 - w (the paper prints "w - 1", which would reward travel).
    assert weighted_objective(0.3, 0.004, 0.3, 0.002, 0.9) == pytest.approx(1.1, abs=1e-15)
    np.testing.assert_allclose(weighted_objective(np.array([0.3, 0.6]), np.array([0.002, 0.0]), 0.3, 0.002, 0.5),
                               [1.0, 1.0])


@pytest.mark.parametrize("w", [0.0, 1.0, -0.1, 1.5, math.nan, math.inf, "heavy", None])
def test_weight_outside_the_open_unit_interval_is_refused(w):
    with pytest.raises(InputError, match="weight"):
        validate_weight(w)


def test_non_positive_nominal_metrics_are_refused():
    with pytest.raises(InputError, match="nominal"):
        weighted_objective(0.3, 0.002, 0.0, 0.002)


@pytest.mark.parametrize("lo, hi, word", [(5.0, 1.0, "inverted"), (2.0, 2.0, "empty"), (math.nan, 1.0, "not finite"),
                                          (0.0, math.inf, "not finite"), ("a", 1.0, "two numbers")])
def test_bad_intervals_are_refused_with_one_line(lo, hi, word):
    with pytest.raises(InputError, match=word) as info:
        DesignVariable("k", lo, hi)
    assert "\n" not in str(info.value) and "; " in str(info.value)


def test_problem_returns_objective_arrays_and_the_weighted_sum_normalises_at_the_midpoint():
    calls = []

    def evaluate(X):
        calls.append(X.copy())
        return {"f_acc": X[:, 0] * 1e-4, "f_disp": 1.0 / X[:, 1]}

    p = Problem([DesignVariable("k", 1000.0, 3000.0), DesignVariable("c", 100.0, 300.0)], evaluate,
                objectives=("f_acc", "f_disp"))
    F = p.evaluate(np.array([[1000.0, 400.0], [2000.0, 200.0]]))
    assert F.shape == (2, 2)
    np.testing.assert_allclose(F, [[0.1, 1 / 400], [0.2, 1 / 200]])
    s, spent = WeightedSum(weight=0.8).prepare(p)
    assert spent == 1 and s.nominal == {"f_acc": pytest.approx(0.2), "f_disp": pytest.approx(1 / 200)}
    np.testing.assert_array_equal(calls[-1], [[2000.0, 200.0]])  # the nominal design: the midpoints
    np.testing.assert_allclose(s(F, p.objectives), [0.8 * 0.5 + 0.2 * 0.5, 1.0])
    # Objectives in another order (or as an array) give the same Eq. 27.
    q = Problem(p.variables, lambda X: np.column_stack([1.0 / X[:, 1], X[:, 0] * 1e-4]), objectives=("f_disp", "f_acc"))
    np.testing.assert_allclose(s(q.evaluate(np.array([[1000.0, 400.0]])), q.objectives), [0.5])
    # A given nominal is used as it is and costs no evaluation.
    fixed, spent = WeightedSum(weight=0.8, nominal={"f_acc": 0.1, "f_disp": 0.01}).prepare(p)
    assert spent == 0 and fixed.nominal["f_acc"] == 0.1
    with pytest.raises(InputError, match="2 columns"):
        p.evaluate(np.ones((3, 3)))
    with pytest.raises(InputError, match="weight"):
        WeightedSum(weight=1.0)
    with pytest.raises(InputError, match="distinct"):
        Problem([DesignVariable("k", 1, 2), DesignVariable("k", 1, 2)], evaluate, objectives=("f_acc", "f_disp"))
    with pytest.raises(InputError, match="no objective 'f_disp'"):
        Problem(p.variables, lambda X: {"f_acc": X[:, 0]}, objectives=("f_acc", "f_disp")).evaluate([[1500.0, 150.0]])
    with pytest.raises(InputError, match="no objective 'a_v'"):
        WeightedSum(objectives=("a_v", "f_disp")).prepare(p)


def test_non_finite_objectives_raise_a_simulation_error():
    from platform_suspension.errors import SimulationError

    p = Problem([DesignVariable("k", 1.0, 2.0)], lambda X: np.column_stack([np.full(len(X), np.nan), X[:, 0]]),
                objectives=("f_acc", "f_disp"))
    with pytest.raises(SimulationError, match="non-finite"):
        p.evaluate(np.array([[1.5]]))


def test_optimization_package_imports_no_physics():
    """The optimisation layer is a leaf: no models, simulation, excitation or ISO 2631 imports."""
    import ast
    from pathlib import Path

    import platform_suspension.optimization as opt

    for path in Path(opt.__file__).parent.glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level >= 2:
                assert node.module in ("errors",), f"{path.name} imports {node.module}"
