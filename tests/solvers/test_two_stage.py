"""Two-stage solve of the stated least-squares QP on every backend: flat directions refined."""

from __future__ import annotations

import numpy as np
import scipy.linalg

import wbc.solvers.two_stage as two_stage_module
from tests.solvers.conftest import ACCURACY, contact_shaped_problem
from wbc.solvers import (
    Constraints,
    HierarchicalStrategy,
    Objective,
    SolverSettings,
    WeightedStrategy,
    independent_equalities,
    observe_qps,
    solve_least_squares,
    state_least_squares,
)
from wbc.solvers.build import weighted_rows
from wbc.solvers.solution import Solution
from wbc.solvers.two_stage import stage_settings


def _solve(objectives, constraints, settings, regularization=1e-7):
    rows, targets = weighted_rows(objectives, constraints.n)
    qp = state_least_squares(rows, targets, regularization, constraints, 1e-9)
    return qp, solve_least_squares(qp, settings)


def test_a_flat_direction_an_inequality_pins_is_refined(backend):
    """min ½ (x0 + x1 − 1)² + ½ ω0² ‖x‖² with x0 ≥ 0.8: x* = (0.8, 0.2).

    Along x0 − x1 only T0 acts; at x0 = 0.8 its multiplier is ω0² · 0.3 ≈ 3e-15, below
    every backend's dual tolerance: stage 2 alone places the point.
    """
    objective = [Objective(np.array([[1.0, 1.0]]), np.array([1.0]))]
    for constraints in (Constraints(2, lb=np.array([0.8, -5.0]), ub=np.array([5.0, 5.0])),
                        Constraints(2, G=np.array([[-1.0, 0.0]]), h=np.array([-0.8]))):
        qp, solution = _solve(objective, constraints, SolverSettings(backend, tolerance=1e-10))
        assert solution.success, solution.status
        assert "flat directions refined" in solution.status
        np.testing.assert_allclose(solution.x, [0.8, 0.2], rtol=0, atol=1e-8)


def test_the_stages_list_each_backend_call(backend):
    """() when the unconstrained optimum meets every row, (1, 2) with a refinement, and
    exactly as many entries as QPs reached the backend."""
    objective = [Objective(np.array([[1.0, 1.0]]), np.array([1.0]))]
    calls = []
    settings = SolverSettings(backend, tolerance=1e-10)
    with observe_qps(lambda problem, _: calls.append(problem)):
        _, free = _solve(objective, Constraints(2, lb=-np.ones(2), ub=np.ones(2)), settings)
        assert free.stages == () and not calls
        _, pinned = _solve(objective, Constraints(2, lb=np.array([0.8, -5.0]),
                                                  ub=np.array([5.0, 5.0])), settings)
    assert pinned.stages == (1, 2) and len(calls) == 2


def test_the_force_split_is_the_least_norm_one_on_every_backend(backend, rng):
    """The contact-shaped QP: x* is the least-norm minimiser of the task on A x = b (by SVD)."""
    objectives, given = contact_shaped_problem(rng)
    reduced = independent_equalities(given.A, given.b)
    constraints = Constraints(given.n, A=reduced.A, b=reduced.b, lb=given.lb, ub=given.ub)
    rows, targets = weighted_rows(objectives, given.n)
    particular = np.linalg.lstsq(reduced.A, reduced.b, rcond=None)[0]
    null = scipy.linalg.null_space(reduced.A)
    exact = particular + null @ np.linalg.lstsq(rows @ null, targets - rows @ particular,
                                                rcond=1e-10)[0]
    assert np.all(np.abs(exact[-3:]) < 50.0 - 1e-3)  # no torque bound active
    _, solution = _solve(objectives, constraints, SolverSettings(backend, tolerance=1e-10))
    assert solution.success, solution.status
    scale = np.abs(exact).max()
    np.testing.assert_allclose(solution.x, exact, rtol=0, atol=1e-8 * scale)


def test_without_regularisation_the_least_norm_minimiser_is_returned(backend, rng):
    """ω0 = 0, a rank-2 task over 4 variables in loose bounds: x* = E⁺ f (the limit ω0 → 0)."""
    E, f = rng.normal(size=(2, 4)), rng.normal(size=2)
    constraints = Constraints(4, lb=np.full(4, -100.0), ub=np.full(4, 100.0))
    _, solution = _solve([Objective(E, f)], constraints, SolverSettings(backend),
                         regularization=0.0)
    assert solution.success, solution.status
    np.testing.assert_allclose(solution.x, np.linalg.pinv(E) @ f, rtol=0,
                               atol=10 * ACCURACY[backend].x)


def test_a_failed_refinement_keeps_the_first_stage_point(monkeypatch):
    objective = [Objective(np.array([[1.0, 1.0]]), np.array([1.0]))]
    constraints = Constraints(2, lb=np.array([0.8, -5.0]), ub=np.array([5.0, 5.0]))
    settings = SolverSettings("daqp")
    real_solve = two_stage_module.solve_checked_qp
    calls = []

    def fail_second_stage(problem, settings, initvals=None):
        calls.append(problem)
        if len(calls) == 2:
            return Solution(x=None, success=False, status="maximum iterations reached",
                            primal_residual=np.inf, dual_residual=None, objective=None,
                            solve_time=1e-4, backend=settings.backend, iterations=3)
        return real_solve(problem, settings, initvals)

    monkeypatch.setattr(two_stage_module, "solve_checked_qp", fail_second_stage)
    _, solution = _solve(objective, constraints, settings)
    assert solution.success and len(calls) == 2
    assert solution.status.endswith("flat directions not refined (maximum iterations reached)")
    # stage 1's point: feasible, the task met to ε (its flat curvature ε pulls on it)
    assert solution.x[0] >= 0.8 - 1e-9 and abs(solution.x.sum() - 1.0) < settings.tolerance


def test_a_row_the_equalities_violate_fails_before_any_backend_runs(monkeypatch):
    def unreachable(*args, **kwargs):
        raise AssertionError("no stage may run")

    monkeypatch.setattr(two_stage_module, "solve_checked_qp", unreachable)
    constraints = Constraints(3, A=np.array([[1.0, 0.0, 0.0]]), b=np.array([2.0]),
                              ub=np.array([1.0, 5.0, 5.0]))
    _, solution = _solve([Objective(np.eye(3), np.zeros(3))], constraints,
                         SolverSettings("daqp"))
    assert not solution.success and solution.x is None
    assert solution.status.startswith("infeasible: a constraint row is constant where the "
                                      "equalities hold, and violated there by 1")


def test_crossed_bounds_fail_before_any_backend_runs(monkeypatch):
    def unreachable(*args, **kwargs):
        raise AssertionError("no stage may run")

    monkeypatch.setattr(two_stage_module, "solve_checked_qp", unreachable)
    constraints = Constraints(3, lb=[0.0, 2.0, 0.0], ub=[1.0, 1.0, 1.0])
    for strategy in (WeightedStrategy(), HierarchicalStrategy()):
        solution = strategy.solve([[Objective(np.eye(3), np.zeros(3))]], constraints,
                                  SolverSettings("daqp"))
        assert not solution.success and "lb > ub for variables [1]" in solution.status


def test_the_tolerance_shrinks_with_the_data_when_the_optimum_is_far_outside():
    """Target 100 for x in [−1, 1]: h − G x* is 101, ε is divided by 101 for the stages."""
    constraints = Constraints(2, lb=-np.ones(2), ub=np.ones(2))
    rows, targets = weighted_rows([Objective(np.eye(2), np.array([100.0, 0.0]))], 2)
    qp = state_least_squares(rows, targets, 1e-7, constraints, 1e-9)
    settings = SolverSettings("daqp", tolerance=1e-8)
    assert stage_settings(qp, settings).tolerance == np.float64(1e-8) / np.abs(qp.h).max()
    near = state_least_squares(rows, np.zeros(2), 1e-7, constraints, 1e-9)
    assert stage_settings(near, settings) is settings
    solution = WeightedStrategy().solve([[Objective(np.eye(2), np.array([100.0, 0.0]))]],
                                        constraints, settings)
    np.testing.assert_allclose(solution.x, [1.0, 0.0], rtol=0, atol=1e-8)


def test_an_origin_inside_every_row_is_returned_without_a_backend(monkeypatch, rng):
    """The unconstrained optimum on the equalities meets the bounds: no QP is solved."""
    def unreachable(*args, **kwargs):
        raise AssertionError("no stage may run")

    objectives, given = contact_shaped_problem(rng)
    reduced = independent_equalities(given.A, given.b)
    constraints = Constraints(given.n, A=reduced.A, b=reduced.b, lb=given.lb, ub=given.ub)
    rows, targets = weighted_rows(objectives, given.n)
    settings = SolverSettings("daqp", tolerance=1e-10)
    stated = state_least_squares(rows, targets, 1e-7, constraints, 1e-9)
    first = two_stage_module.solve_checked_qp(stated.first_stage(settings.tolerance), settings)
    assert first.success  # what the backend finds: u = 0 up to its tolerance
    reference = stated.point(first.x)
    monkeypatch.setattr(two_stage_module, "solve_checked_qp", unreachable)
    for defer in (True, False):
        qp = state_least_squares(rows, targets, 1e-7, constraints, 1e-9, defer_rows=defer)
        solution = solve_least_squares(qp, settings)
        assert solution.success and solution.iterations == 0
        assert two_stage_module.UNCONSTRAINED_OPTIMUM in solution.status
        np.testing.assert_array_equal(solution.x, qp.origin)
        np.testing.assert_allclose(solution.x, reference, rtol=0,
                                   atol=1e-9 * np.abs(reference).max())
