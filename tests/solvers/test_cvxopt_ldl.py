"""cvxopt with its LDLᵀ KKT solver: whole-body-shaped QPs, infinite bounds, multipliers."""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers

from tests.solvers.conftest import contact_shaped_problem
from wbc.solvers import Constraints, Objective, QPError, SolverSettings, build_qp, solve_qp
from wbc.solvers.cvxopt_ldl import solve_with_cvxopt
from wbc.solvers.equalities import independent_equalities
from wbc.solvers.kkt import kkt_residuals

TOLERANCE_OPTIONS = {"abstol": 1e-10, "reltol": 1e-10, "feastol": 1e-10}


def _independent(objectives, constraints) -> qpsolvers.Problem:
    reduced = independent_equalities(constraints.A, constraints.b)
    return build_qp(objectives, Constraints(constraints.n, A=reduced.A, b=reduced.b,
                                            G=constraints.G, h=constraints.h,
                                            lb=constraints.lb, ub=constraints.ub))


def test_a_whole_body_shaped_qp_rejected_by_the_default_kkt_solver_is_solved(rng):
    """qpsolvers' cvxopt (chol2) calls it rank-deficient; the LDLᵀ solver finds its optimum."""
    for _ in range(3):
        problem = _independent(*contact_shaped_problem(rng))
        with pytest.raises(qpsolvers.ProblemError, match="Rank"):
            qpsolvers.solve_problem(problem, "cvxopt")
        solution = solve_with_cvxopt(problem, **TOLERANCE_OPTIONS)
        assert solution.found and solution.extras["status"] == "optimal"
        kkt = kkt_residuals(problem, solution.x, solution.y, solution.z, solution.z_box)
        assert kkt.within(1e-10, margin=10.0), kkt
        # the tasked accelerations are those of the exact active-set answer
        exact = qpsolvers.solve_problem(problem, "quadprog")
        np.testing.assert_allclose(solution.x[:6], exact.x[:6], rtol=0, atol=1e-8)


def test_infinite_bounds_are_no_rows_and_box_multipliers_carry_their_sign():
    """min ½ ‖x − c‖² with lb = (−1, −inf, −1), ub = (1, 1, +inf): z_box = c − clip(c)."""
    c = np.array([2.0, 3.0, -4.0])
    lb, ub = np.array([-1.0, -np.inf, -1.0]), np.array([1.0, 1.0, np.inf])
    problem = build_qp([Objective(np.eye(3), c)], Constraints(3, lb=lb, ub=ub),
                       regularization=0.0)
    solution = solve_with_cvxopt(problem, **TOLERANCE_OPTIONS)
    assert solution.found
    expected = np.clip(c, lb, ub)
    np.testing.assert_allclose(solution.x, expected, rtol=0, atol=1e-8)
    np.testing.assert_allclose(solution.z_box, c - expected, rtol=0, atol=1e-8)
    assert solution.z.shape == (0,)


def test_an_unknown_option_is_an_error_not_ignored():
    problem = build_qp([Objective(np.eye(2), np.ones(2))])
    with pytest.raises(QPError, match="unknown cvxopt options"):
        solve_qp(problem, SolverSettings("cvxopt", options={"kkt_solver": "chol"}))
