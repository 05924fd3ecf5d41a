"""solve_qp on every backend: known answers, failures reported, checks, warm start."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import qpsolvers

import wbc.solvers.solve as solve_module
from tests.solvers.conftest import ACCURACY, orthonormal_rows
from wbc import DimensionError, NonFiniteError
from wbc.solvers import (
    WARM_START_BACKENDS,
    Constraints,
    Objective,
    QPError,
    SolverSettings,
    build_qp,
    solve_qp,
)


def test_equality_constrained_least_squares_matches_the_kkt_solution(backend, rng):
    """min ‖E x − f‖² s.t. A x = b: x* from the KKT system (Eq. 2.19)."""
    n, p = 10, 3
    E, f = rng.normal(size=(n + 4, n)), rng.normal(size=n + 4)
    A, b = rng.normal(size=(p, n)), rng.normal(size=p)
    kkt = np.block([[E.T @ E, A.T], [A, np.zeros((p, p))]])
    expected = np.linalg.solve(kkt, np.concatenate([E.T @ f, b]))[:n]
    problem = build_qp([Objective(E, f)], Constraints(n, A=A, b=b), regularization=0.0)
    solution = solve_qp(problem, SolverSettings(backend))
    assert solution.success, solution.status
    np.testing.assert_allclose(solution.x, expected, rtol=0, atol=ACCURACY[backend].x)
    assert solution.primal_residual < 1e-8
    x = solution.x
    assert solution.objective == pytest.approx(0.5 * x @ problem.P @ x + problem.q @ x, rel=1e-12)
    optimal = 0.5 * expected @ problem.P @ expected + problem.q @ expected
    assert abs(solution.objective - optimal) <= 1e-7 * max(1.0, abs(optimal))
    assert solution.backend == backend and solution.solve_time > 0.0


def test_active_bounds_clip_the_unconstrained_minimum(backend):
    """min ½ ‖x − c‖² s.t. lb ≤ x ≤ ub: x* = clip(c), multipliers |c − clip(c)| ≥ 0.5."""
    c = np.array([2.0, -3.0, 0.25, 0.9, -0.5, 1.5])
    lb, ub = -np.ones(6), np.ones(6)
    problem = build_qp([Objective(np.eye(6), c)], Constraints(6, lb=lb, ub=ub), regularization=0.0)
    solution = solve_qp(problem, SolverSettings(backend))
    assert solution.success, solution.status
    np.testing.assert_allclose(solution.x, np.clip(c, lb, ub), rtol=0, atol=ACCURACY[backend].x)


def test_active_inequality_projects_onto_its_half_space(backend):
    """min ½ ‖x − c‖² s.t. aᵀx ≤ β (active) and gᵀx ≤ 10 (inactive): x* = c − (aᵀc − β) a/‖a‖²."""
    a, beta = np.array([1.0, 2.0, -1.0, 0.5]), 0.5
    c = np.array([1.0, 1.0, -1.0, 1.0])  # aᵀc = 4.5 > β
    G = np.vstack([a, [1.0, 1.0, 1.0, 1.0]])
    constraints = Constraints(4, G=G, h=np.array([beta, 10.0]))
    problem = build_qp([Objective(np.eye(4), c)], constraints, regularization=0.0)
    solution = solve_qp(problem, SolverSettings(backend))
    assert solution.success, solution.status
    expected = c - (a @ c - beta) / (a @ a) * a
    np.testing.assert_allclose(solution.x, expected, rtol=0, atol=ACCURACY[backend].x)
    assert a @ solution.x <= beta + 1e-8


@pytest.mark.parametrize("case", ["equality vs bounds", "opposite inequalities"])
def test_infeasible_problem_fails_with_a_status_and_no_point(backend, case):
    n = 3
    if case == "equality vs bounds":  # x0 + x1 = 3 with x in [0, 1]³
        constraints = Constraints(n, A=np.array([[1.0, 1.0, 0.0]]), b=np.array([3.0]),
                                  lb=np.zeros(n), ub=np.ones(n))
    else:  # x0 ≤ −1 and x0 ≥ 1
        constraints = Constraints(n, G=np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]),
                                  h=np.array([-1.0, -1.0]))
    problem = build_qp([Objective(np.eye(n), np.ones(n))], constraints)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a failed solve reports, it does not warn
        solution = solve_qp(problem, SolverSettings(backend))
    assert not solution.success
    assert solution.x is None and solution.status
    # of the returned point (inf when none): every point violates these by ≥ 1/3
    assert solution.primal_residual >= 1.0 / 3.0 - 1e-9


def test_crossed_bounds_fail_before_reaching_the_backend(backend, monkeypatch):
    def unreachable(*args, **kwargs):
        raise AssertionError("the backend must not be called")

    monkeypatch.setattr(solve_module, "call_backend", unreachable)
    problem = build_qp([Objective(np.eye(3), np.zeros(3))],
                       Constraints(3, lb=[0.0, 2.0, 0.0], ub=[1.0, 1.0, 1.0]))
    solution = solve_qp(problem, SolverSettings(backend))
    assert not solution.success and "lb > ub for variables [1]" in solution.status


def unit_scale_problem(rng: np.random.Generator) -> qpsolvers.Problem:
    """A well-conditioned QP: P = I, orthonormal equalities, unit inequalities, ‖q‖∞ ≤ 1."""
    n = 20
    basis = orthonormal_rows(rng, n)
    G = rng.normal(size=(10, n))
    G /= np.linalg.norm(G, axis=1, keepdims=True)
    constraints = Constraints(n, A=basis[:4], b=0.3 * rng.uniform(-1, 1, 4), G=G,
                              h=rng.uniform(0.0, 0.5, 10), lb=np.full(n, -0.4), ub=np.full(n, 0.4))
    return build_qp([Objective(np.eye(n), rng.uniform(-1, 1, n))], constraints, regularization=0.0)


def test_fine_tolerance_reaches_1e_minus_10_residuals(backend, rng):
    """ε = 1e-10: primal residual ≤ 1e-10 and dual residual, gap ≤ ε (1 + scale) ≤ 3e-10."""
    for _ in range(3):
        problem = unit_scale_problem(rng)
        reference = solve_qp(problem, SolverSettings("quadprog"))
        solution = solve_qp(problem, SolverSettings(backend, tolerance=1e-10))
        assert solution.success, solution.status
        assert solution.primal_residual <= 1e-10
        assert solution.dual_residual <= 3e-10
        assert solution.duality_gap <= 3e-10
        # with ε = 1e-10 every backend agrees with the exact active-set answer to 1e-6
        np.testing.assert_allclose(solution.x, reference.x, rtol=0, atol=1e-6)


def test_solution_reports_iterations_when_the_backend_does(backend, rng):
    solution = solve_qp(unit_scale_problem(rng), SolverSettings(backend))
    assert solution.success, solution.status
    if backend in ("clarabel", "daqp"):  # qpsolvers does not forward their counts
        assert solution.iterations is None
    else:
        assert solution.iterations >= 1


def test_iteration_limit_makes_the_solve_fail(backend, rng):
    if backend == "quadprog":  # no limit: refused by SolverSettings (test_settings)
        return
    problem = unit_scale_problem(rng)
    solution = solve_qp(problem, SolverSettings(backend, max_iter=1))
    assert not solution.success and solution.x is None
    assert solve_qp(problem, SolverSettings(backend)).success


def test_initial_guess_reaches_only_the_backends_that_use_it(backend, rng, monkeypatch):
    problem = unit_scale_problem(rng)
    cold = solve_qp(problem, SolverSettings(backend))
    seen = []
    original = solve_module.call_backend

    def spy(problem, backend, initvals, options):
        seen.append(initvals)
        return original(problem, backend, initvals, options)

    monkeypatch.setattr(solve_module, "call_backend", spy)
    guess = cold.x + 0.01
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warm = solve_qp(problem, SolverSettings(backend), initvals=guess)
        unused = solve_qp(problem, SolverSettings(backend, warm_start=False), initvals=guess)
    assert warm.success and unused.success
    if backend in WARM_START_BACKENDS:
        np.testing.assert_array_equal(seen[0], guess)
    else:
        assert seen[0] is None
    assert seen[1] is None
    np.testing.assert_allclose(warm.x, cold.x, rtol=0, atol=10 * ACCURACY[backend].x)


def test_malformed_problems_raise_before_solving():
    settings = SolverSettings("daqp")
    with pytest.raises(NonFiniteError, match="QP: q has 1 non-finite entries"):
        solve_qp(qpsolvers.Problem(np.eye(2), np.array([np.nan, 0.0])), settings)
    with pytest.raises(DimensionError, match=r"QP: P must have shape \(2, 2\), got \(3, 3\)"):
        solve_qp(qpsolvers.Problem(np.eye(3), np.zeros(2)), settings)
    with pytest.raises(DimensionError, match=r"QP: G must have shape \(m, 2\)"):
        solve_qp(qpsolvers.Problem(np.eye(2), np.zeros(2), np.ones((1, 3)), np.ones(1)), settings)
    with pytest.raises(DimensionError, match=r"solve_qp: initvals must have shape \(2,\)"):
        solve_qp(qpsolvers.Problem(np.eye(2), np.zeros(2)), settings, initvals=np.zeros(3))
    with pytest.raises(QPError, match="settings must be SolverSettings"):
        solve_qp(qpsolvers.Problem(np.eye(2), np.zeros(2)), "daqp")


def test_options_the_backend_rejects_raise_a_qp_error():
    problem = build_qp([Objective(np.eye(2), np.ones(2))], Constraints(2, lb=-np.ones(2)))
    with pytest.raises(QPError, match="quadprog rejected the options"):
        solve_qp(problem, SolverSettings("quadprog", options={"no_such_option": 1}))
