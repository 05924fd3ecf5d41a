"""cvxopt, chol2 then LDLᵀ KKT solver: whole-body-shaped QPs, infinite bounds, multipliers."""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers

from wbc.solvers import Constraints, Objective, QPError, SolverSettings, build_qp, solve_qp
from wbc.solvers.cvxopt_ldl import solve_with_cvxopt
from wbc.solvers.equalities import independent_equalities
from wbc.solvers.kkt import kkt_residuals

TOLERANCE_OPTIONS = {"abstol": 1e-10, "reltol": 1e-10, "feastol": 1e-10}


def _edge_contact_problem(rng) -> qpsolvers.Problem:
    """A base (6 DoF, 3 actuated) standing on four points along one edge of its foot.

    The points' Jacobians differ by multiples of one lever row (k = 0..3): the contact
    rows have rank 6, the force split is left to T0 (ω0 = 1e-7), q̈ is fixed by the contacts.
    """
    nv, na, n_points = 6, 3, 4
    X = rng.normal(size=(nv, nv))
    mass = X @ X.T + nv * np.eye(nv)
    base, lever = rng.normal(size=(3, nv)), rng.normal(size=(3, nv))
    jacobian = np.vstack([base + 0.1 * k * lever for k in range(n_points)])
    selection = np.hstack([np.zeros((na, nv - na)), np.eye(na)])
    nf = 3 * n_points
    n = nv + nf + na
    A = np.vstack([np.hstack([mass, -jacobian.T, -selection.T]),
                   np.hstack([jacobian, np.zeros((nf, nf + na))])])
    b = np.concatenate([rng.normal(size=nv), np.zeros(nf)])
    reduced = independent_equalities(A, b)
    G = np.zeros((n_points, n))
    G[np.arange(n_points), nv + 3 * np.arange(n_points) + 2] = -1.0
    lb, ub = np.full(n, -np.inf), np.full(n, np.inf)
    lb[-na:], ub[-na:] = -50.0, 50.0
    task = np.zeros((na, n))
    task[:, nv - na:nv] = np.eye(na)
    return build_qp([Objective(task, rng.normal(size=na))],
                    Constraints(n, A=reduced.A, b=reduced.b, G=G, h=np.zeros(n_points),
                                lb=lb, ub=ub))


def test_a_whole_body_shaped_qp_rejected_by_the_default_kkt_solver_is_solved(rng):
    """qpsolvers' cvxopt (chol2) calls it rank-deficient; the LDLᵀ solver finds its optimum."""
    for _ in range(3):
        problem = _edge_contact_problem(rng)
        with pytest.raises(qpsolvers.ProblemError, match="Rank"):
            qpsolvers.solve_problem(problem, "cvxopt")
        solution = solve_with_cvxopt(problem, **TOLERANCE_OPTIONS)
        assert solution.found and solution.extras["status"] == "optimal"
        assert solution.extras["kktsolver"] == "ldl"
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
    assert solution.found and solution.extras["kktsolver"] == "chol2"  # well posed: no retry
    expected = np.clip(c, lb, ub)
    np.testing.assert_allclose(solution.x, expected, rtol=0, atol=1e-8)
    np.testing.assert_allclose(solution.z_box, c - expected, rtol=0, atol=1e-8)
    assert solution.z.shape == (0,)


def test_an_unknown_option_is_an_error_not_ignored():
    problem = build_qp([Objective(np.eye(2), np.ones(2))])
    with pytest.raises(QPError, match="unknown cvxopt options"):
        solve_qp(problem, SolverSettings("cvxopt", options={"kkt_solver": "chol"}))
