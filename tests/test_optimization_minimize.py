"""The optimiser on exact (frequency-domain) objectives of the passive unit."""

import numpy as np
import pytest
from scipy.optimize import minimize as scipy_minimize

from platform_suspension.errors import InputError
from platform_suspension.optimization import (
    AlgorithmOutcome, DesignVariable, DifferentialEvolution, OptimizationResult, Problem, Termination, WeightedSum,
    minimize)
from platform_suspension.study.spectral import passive_unit_spectral_metrics

DF = 0.05
F = np.arange(4, 1000) * DF  # 0.2-50 Hz


def _band(a, b):
    return ((F >= a) & (F <= b)).astype(float)


class Counting:
    """Exact passive-unit metrics on a fixed spectrum; counts the designs it evaluates."""

    def __init__(self, power, mass=220.0):
        self.power, self.mass, self.count = power, mass, 0

    def __call__(self, X):
        self.count += X.shape[0]
        f_acc, f_disp = passive_unit_spectral_metrics(X[:, 0], X[:, 1], self.mass, F, self.power)
        return {"f_acc": f_acc, "f_disp": f_disp}


SPECTRA = {
    # white noise above 1 Hz: the softest spring wins, the damping is interior
    "white": (1e-3 * DF * _band(1.0, 50.0), (3000.0, 6000.0), (200.0, 4000.0)),
    # low-frequency band that a soft spring resonates with, plus a high band: interior stiffness
    "two-band": (1e-3 * DF * (_band(0.4, 0.7) + _band(2.0, 10.0)), (500.0, 8000.0), (20.0, 3000.0)),
}


def _problem(name, weight=0.9):
    power, kb, cb = SPECTRA[name]
    return Problem([DesignVariable("k", *kb, "N/m"), DesignVariable("c", *cb, "N s/m")], Counting(power),
                   objectives=("f_acc", "f_disp"), name=name)


def _objective(problem, X, weight=0.9):
    s, _ = WeightedSum(weight).prepare(problem)
    return s(problem.evaluate(X), problem.objectives)


def _reference_optimum(problem):
    """Independent: the best point of an 81 x 81 grid, refined by bounded Nelder-Mead."""
    lo, hi = problem.lower, problem.upper
    u = np.linspace(0.0, 1.0, 81)
    U = np.stack(np.meshgrid(u, u, indexing="ij"), -1).reshape(-1, 2)
    f = _objective(problem, lo + (hi - lo) * U)
    u0 = U[np.argmin(f)]
    res = scipy_minimize(lambda v: _objective(problem, (lo + (hi - lo) * v)[None, :])[0], u0, method="Nelder-Mead",
                         bounds=[(0, 1), (0, 1)], options={"xatol": 1e-7, "fatol": 1e-12, "maxiter": 4000})
    return lo + (hi - lo) * res.x, res.fun


@pytest.mark.parametrize("name, bound", [("white", "k"), ("two-band", "c")])
def test_optimiser_finds_the_optimum_of_the_exact_objective(name, bound):
    problem = _problem(name)
    result = minimize(problem, seed=3)
    x_ref, f_ref = _reference_optimum(problem)
    span = problem.upper - problem.lower
    assert np.all(np.abs(result.x - x_ref) <= 2e-3 * span), (result.x, x_ref)
    assert result.fun <= f_ref + 1e-9
    assert result.at_bound == (bound,)
    # The interior variable is really interior (the optimum is not an artefact of the box).
    free = 1 - problem.names.index(bound)
    assert 0.05 * span[free] < result.x[free] - problem.lower[free] < 0.95 * span[free]


def test_result_reports_metrics_history_and_evaluations():
    problem = _problem("white")
    result = minimize(problem, DifferentialEvolution(population_size=8), Termination(max_generations=40), seed=1)
    assert isinstance(result, OptimizationResult)
    assert result.nfev == problem.evaluate_function.count  # every design evaluated is counted, nominal included
    assert result.history.size == result.nit + 1
    assert np.all(np.diff(result.history) <= 0)  # the best of a generation never gets worse
    assert result.fun <= result.history[-1]
    a, d = passive_unit_spectral_metrics(result.x[:1], result.x[1:], 220.0, F, SPECTRA["white"][0])
    assert result.objectives["f_acc"] == pytest.approx(a[0], rel=1e-12)
    assert result.objectives["f_disp"] == pytest.approx(d[0], rel=1e-12)
    n = problem.evaluate(problem.midpoint[None, :])[0]
    assert result.nominal["f_acc"] == n[0] and result.nominal["f_disp"] == n[1]
    assert result.fun == pytest.approx(_objective(problem, result.x[None, :])[0], rel=1e-14)
    np.testing.assert_array_equal(result.nominal_x, [4500.0, 2100.0])
    assert result.parameters.keys() == {"k", "c"}
    assert result.success and result.seed == 1
    d = result.to_dict()
    assert d["evaluations"] == result.nfev and d["intervals"]["k"] == [3000.0, 6000.0]


def test_same_seed_is_bit_identical_and_another_seed_agrees_within_tolerance():
    a = minimize(_problem("two-band"), seed=5)
    b = minimize(_problem("two-band"), seed=5)
    c = minimize(_problem("two-band"), seed=6)
    assert a.x.tobytes() == b.x.tobytes() and a.fun == b.fun
    assert a.history.tobytes() == b.history.tobytes() and a.nfev == b.nfev
    span = a.upper - a.lower
    assert np.all(np.abs(a.x - c.x) <= 2e-3 * span)
    assert abs(a.fun - c.fun) <= 1e-6


def test_polish_refines_the_global_search():
    problem = _problem("two-band")
    rough = minimize(problem, DifferentialEvolution(polish=False), Termination(tol=0.05), seed=2)
    fine = minimize(problem, DifferentialEvolution(polish=True), Termination(tol=0.05), seed=2)
    assert fine.fun <= rough.fun and fine.polished


def test_convergence_plot_is_labelled():
    from platform_suspension.report.figures import plot_history

    result = minimize(_problem("white"), termination=Termination(max_generations=10), seed=0)
    ax = plot_history(result.history, label="white")
    assert "generation" in ax.get_xlabel() and "f_op" in ax.get_ylabel()
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), result.history)


def test_callback_sees_every_generation_and_bad_settings_are_refused():
    seen = []
    result = minimize(_problem("white"), termination=Termination(max_generations=3), seed=0,
                      callback=lambda g, best: seen.append((g, best)))
    assert [g for g, _ in seen] == list(range(1, result.nit + 1))
    assert [b for _, b in seen] == list(result.history[1:])
    with pytest.raises(InputError, match="termination="):
        minimize(_problem("white"), Termination())


class RandomSearch:
    """A minimal algorithm of another kind: the interface minimize accepts from any search."""

    n_objectives = 1

    def run(self, fn, lower, upper, termination, *, seed, on_generation=None):
        rng = np.random.default_rng(seed)
        X = lower + (upper - lower) * rng.random((200, lower.size))
        f = fn(X)
        i = int(np.argmin(f))
        return AlgorithmOutcome(X[i], float(f[i]), 1, True, "sampled", np.array([f[i]]))


def test_any_algorithm_object_runs_and_the_same_problem_serves_another_scalarisation():
    problem = _problem("two-band")
    rough = minimize(problem, RandomSearch(), seed=1)
    de = minimize(problem, seed=1)
    assert de.fun <= rough.fun + 1e-9 and rough.nfev == 1 + 200 + 1 and rough.message == "sampled"
    # Comfort-heavier weight: the same problem, another scalarisation, a softer optimum no worse in f_acc.
    heavy = minimize(problem, scalarization=WeightedSum(weight=0.99), seed=1)
    assert heavy.objectives["f_acc"] <= de.objectives["f_acc"] * (1 + 1e-9)
    assert heavy.weight == 0.99


class TwoObjective(RandomSearch):
    n_objectives = 2


def test_a_multi_objective_algorithm_is_refused_by_the_single_optimum_minimize():
    with pytest.raises(InputError, match="2-objective"):
        minimize(_problem("white"), TwoObjective())


def _rough_corner(X):
    """Minimum 0 on the corner (0, 0) of the unit box; a ripple of 1e-3 at about the polish's
    finite-difference step misleads its gradient near the corner."""
    X = np.atleast_2d(X)
    return X.sum(axis=1) + 1e-3 * np.sin(2e4 * X).sum(axis=1) ** 2


def test_an_optimum_on_a_bound_is_not_left_a_rough_objectives_noise_inside_it():
    """The best design near a bound is tried on it: every seed ends on the corner exactly (without
    that step, seed 0's polish stops at (2.3e-4, 5.3e-5))."""
    for seed in range(6):
        out = DifferentialEvolution(population_size=10).run(_rough_corner, np.zeros(2), np.ones(2),
                                                            Termination(max_generations=30, tol=1e-2), seed=seed)
        assert np.array_equal(out.x, [0.0, 0.0]) and out.fun == 0.0, seed
