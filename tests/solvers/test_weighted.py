"""WeightedStrategy (Algorithm 6) on every backend: one QP, priorities from the weights."""

from __future__ import annotations

import numpy as np
import pytest

import wbc.solvers.weighted as weighted_module
from tests.solvers.conftest import ACCURACY, two_level_problem
from wbc.solvers import (
    WARM_START_BACKENDS,
    Constraints,
    HierarchicalStrategy,
    Objective,
    SolverSettings,
    WeightedStrategy,
)


def test_small_weight_approaches_the_hierarchy(backend, rng):
    """Weights 1 and 1e-3 (costs 1 and 1e-6): within 1e-3 of the hierarchical solution.

    ε = 1e-10: a direction of cost 1e-6 is resolved only to ≈ ε / 1e-6 by the
    backends' stopping criteria, so ε = 1e-8 would allow errors ≈ 1e-2.
    """
    settings = SolverSettings(backend, tolerance=1e-10)
    for _ in range(3):
        constraints, level0, level1 = two_level_problem(rng)
        strict = HierarchicalStrategy().solve([[level0], [level1]], constraints, settings)
        weights = {}
        for weight in (0.3, 1e-3):
            low = Objective(level1.A, level1.b, weight=weight)
            weights[weight] = WeightedStrategy().solve([[level0], [low]], constraints, settings)
        assert strict.success and all(s.success for s in weights.values())
        assert np.abs(weights[1e-3].x - strict.x).max() <= 1e-3
        assert np.abs(weights[0.3].x - strict.x).max() >= 1e-2  # a real compromise
        assert weights[1e-3].level_costs[0] < weights[0.3].level_costs[0]


def test_level_index_is_ignored(rng):
    constraints, level0, level1 = two_level_problem(rng)
    low = Objective(level1.A, level1.b, weight=0.1)
    settings = SolverSettings("quadprog")
    stacked = WeightedStrategy().solve([[level0, low]], constraints, settings)
    split = WeightedStrategy().solve([[low], [], [level0]], constraints, settings)
    np.testing.assert_allclose(stacked.x, split.x, rtol=0, atol=1e-12)  # same QP up to rounding
    assert split.level_costs == pytest.approx((low.cost(split.x), 0.0, level0.cost(split.x)))


def test_regularisation_is_the_ridge_term_of_eq_2_46(backend, rng):
    """One objective, no constraint: x = (Eᵀ E + ω0² I)⁻¹ Eᵀ f (here ω0 = 0.1)."""
    n = 6
    E, f = rng.normal(size=(3, n)), rng.normal(size=3)
    constraints = Constraints(n, lb=np.full(n, -100.0), ub=np.full(n, 100.0))
    solution = WeightedStrategy(regularization=0.1).solve([[Objective(E, f)]], constraints,
                                                          SolverSettings(backend))
    assert solution.success, solution.status
    expected = np.linalg.solve(E.T @ E + 0.01 * np.eye(n), E.T @ f)
    np.testing.assert_allclose(solution.x, expected, rtol=0, atol=10 * ACCURACY[backend].x)


def dependent_equalities(rng, n=6):
    A, b = rng.normal(size=(2, n)), rng.normal(size=2)
    return np.vstack([A, A[1], 3 * A[0] + A[1]]), np.concatenate([b, [b[1], 3 * b[0] + b[1]]])


def test_dependent_equality_rows_are_dropped_before_solving(backend, rng):
    n = 6
    A, b = dependent_equalities(rng, n)
    constraints = Constraints(n, A=A, b=b, lb=-5 * np.ones(n), ub=5 * np.ones(n))
    solution = WeightedStrategy().solve([[Objective(np.eye(n), rng.normal(size=n))]],
                                        constraints, SolverSettings(backend))
    assert solution.success, solution.status
    assert (solution.levels[0].equality_rows, solution.levels[0].dropped_rows) == (2, 2)
    assert np.abs(A @ solution.x - b).max() <= 1e-8


@pytest.mark.parametrize("strategy", [WeightedStrategy, HierarchicalStrategy])
def test_inconsistent_dependent_rows_are_reported_as_a_failure(backend, strategy):
    """x0 + x1 = 1 and 2 x0 + 2 x1 = 3: dropping one row must not hide the infeasibility."""
    A = np.array([[1.0, 1.0, 0.0], [2.0, 2.0, 0.0]])
    solution = strategy().solve([[Objective(np.eye(3), np.zeros(3))]],
                                Constraints(3, A=A, b=np.array([1.0, 3.0]), name="closure"),
                                SolverSettings(backend))
    assert not solution.success and solution.x is None and solution.failed_level == 0
    assert solution.status.startswith("infeasible: equality row 1 of constraint block "
                                      "'closure' depends on the others but its target "
                                      "differs by 1 ")


def test_warm_start_gives_the_same_solution(backend, rng, monkeypatch):
    constraints, level0, level1 = two_level_problem(rng)
    levels = [[level0], [Objective(level1.A, level1.b, weight=0.1)]]
    strategy = WeightedStrategy()
    settings = SolverSettings(backend)
    cold = strategy.solve(levels, constraints, settings)
    guesses = []
    real_solve = weighted_module.solve_least_squares

    def spy(qp, settings, initvals=None):
        guesses.append(initvals)
        return real_solve(qp, settings, initvals)

    monkeypatch.setattr(weighted_module, "solve_least_squares", spy)
    warm = strategy.solve(levels, constraints, settings)
    assert cold.success and warm.success
    np.testing.assert_allclose(warm.x, cold.x, rtol=0, atol=10 * ACCURACY[backend].x)
    if backend in WARM_START_BACKENDS:
        np.testing.assert_array_equal(guesses[0], cold.x)
    else:
        assert guesses[0] is None


def test_solution_reports_the_single_qp(rng):
    constraints, level0, level1 = two_level_problem(rng)
    solution = WeightedStrategy().solve([[level0], [level1]], constraints,
                                        SolverSettings("daqp"))
    assert solution.success and len(solution.levels) == 1
    assert solution.levels[0].solve_time == solution.solve_time
    assert solution.level_costs == pytest.approx((level0.cost(solution.x), level1.cost(solution.x)))
    assert solution.failed_level is None


def test_a_variable_with_equal_bounds_is_exact(backend, rng):
    """Bounds 0.3 ≤ x2 ≤ 0.3 (an open contact's zero force, shifted): x2 = 0.3 to rounding."""
    n = 4
    lb, ub = np.full(n, -5.0), np.full(n, 5.0)
    lb[2] = ub[2] = 0.3
    solution = WeightedStrategy().solve([[Objective(rng.normal(size=(3, n)), rng.normal(size=3))]],
                                        Constraints(n, lb=lb, ub=ub), SolverSettings(backend))
    assert solution.success, solution.status
    assert abs(solution.x[2] - 0.3) < 1e-14
