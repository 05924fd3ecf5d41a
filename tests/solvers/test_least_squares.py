"""The least-squares QP stated where its cost is diagonal: an equivalent statement, checked."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from tests.solvers.conftest import contact_shaped_problem
from wbc.solvers import (
    Constraints,
    Objective,
    build_qp,
    independent_equalities,
    state_least_squares,
)
from wbc.solvers.build import weighted_rows


def _stated(objectives, constraints, regularization=1e-7, rank_tolerance=1e-9):
    reduced = independent_equalities(constraints.A, constraints.b)
    block = Constraints(constraints.n, A=reduced.A, b=reduced.b, G=constraints.G,
                        h=constraints.h, lb=constraints.lb, ub=constraints.ub)
    rows, targets = weighted_rows(objectives, constraints.n)
    return state_least_squares(rows, targets, regularization, block, rank_tolerance), block


def test_every_u_is_a_point_of_the_equality_manifold_with_the_same_rows(rng):
    objectives, constraints = contact_shaped_problem(rng)
    qp, block = _stated(objectives, constraints)
    assert qp.size == constraints.n - block.n_eq
    for _ in range(5):
        u = rng.normal(size=qp.size)
        x = qp.point(u)
        assert np.abs(block.A @ x - block.b).max() < 1e-12 * max(1.0, np.abs(x).max())
        finite_lb, finite_ub = np.isfinite(block.lb), np.isfinite(block.ub)
        given = np.concatenate((block.G @ x - block.h, x[finite_ub] - block.ub[finite_ub],
                                block.lb[finite_lb] - x[finite_lb]))
        size = max(1.0, np.abs(x).max())
        np.testing.assert_allclose(qp.G @ u - qp.h, given, rtol=0, atol=1e-12 * size)
        np.testing.assert_allclose(qp.coordinates(x), u, rtol=0, atol=1e-12 * size)


def test_the_cost_is_the_given_one_diagonal_in_u_and_least_at_the_origin(rng):
    """cost(x(u)) − cost(x(0)) = ½ ‖u_T‖² + ½ ω0² ‖u_F‖², with cost = ½ xᵀPx + qᵀx of build_qp."""
    objectives, constraints = contact_shaped_problem(rng)
    qp, block = _stated(objectives, constraints, regularization=1e-3)
    problem = build_qp(objectives, block, regularization=1e-3)
    for _ in range(5):
        u = rng.normal(size=qp.size)
        x = qp.point(u)
        given = 0.5 * x @ problem.P @ x + problem.q @ x
        assert abs(qp.cost(x) - given) < 1e-10 * max(1.0, abs(given))
        curvature = np.where(qp.flat, 1e-6, 1.0)
        expected = qp.cost(qp.origin) + 0.5 * u @ (curvature * u)
        assert abs(qp.cost(x) - expected) < 1e-9 * max(1.0, abs(expected))


def test_flat_directions_are_those_no_task_constrains_on_the_equality_manifold(rng):
    """The flat subspace is null(A) ∩ null(E): its dimension, and E vanishing on it."""
    objectives, constraints = contact_shaped_problem(rng)
    qp, block = _stated(objectives, constraints)
    rows, _ = weighted_rows(objectives, constraints.n)
    null = scipy.linalg.null_space(np.vstack((block.A, rows)))
    flat_basis = qp.basis[:, qp.flat]
    assert flat_basis.shape[1] == null.shape[1] > 0
    assert np.abs(rows @ flat_basis).max() < 1e-12
    # same subspace: the principal angles vanish
    assert np.linalg.svd(null.T @ flat_basis, compute_uv=False).min() > 1 - 1e-10


def test_rounding_below_the_rank_tolerance_leaves_no_task_gradient_along_flat_directions(rng):
    """A task row repeated with a 1e-13 perturbation: the extra direction it opens is rounding."""
    n = 5
    base = rng.normal(size=(2, n))
    rows = np.vstack((base, base[0] + 1e-13 * rng.normal(size=n)))
    objectives = [Objective(rows, np.array([1.0, 2.0, 1.0 + 5e-13]))]
    rows_e, targets = weighted_rows(objectives, n)
    qp = state_least_squares(rows_e, targets, 1e-7, Constraints(n), rank_tolerance=1e-9)
    assert int((~qp.flat).sum()) == 2  # the perturbed copy adds no task direction
    # the origin is the least-squares solution of the two independent rows, least norm
    expected = np.linalg.pinv(base) @ np.array([1.0, 2.0])
    np.testing.assert_allclose(qp.origin, expected, rtol=0, atol=1e-9)


def test_a_row_fixed_by_the_equalities_is_checked_not_passed_on():
    """x0 = 2 by an equality: the bound x0 ≤ 3 vanishes on the manifold, x0 ≤ 1 is violated."""
    A, b = np.array([[1.0, 0.0, 0.0]]), np.array([2.0])
    objective = [Objective(np.eye(3), np.zeros(3))]
    rows, targets = weighted_rows(objective, 3)
    for upper, violation in ((3.0, 0.0), (1.0, 1.0)):
        block = Constraints(3, A=A, b=b, lb=np.full(3, -5.0), ub=np.array([upper, 5.0, 5.0]))
        qp = state_least_squares(rows, targets, 1e-7, block, 1e-9)
        assert qp.G.shape == (4, 2)  # the two bounds of x0 are constant on the manifold
        assert qp.constant_violation == violation


def test_the_qr_statement_is_the_svd_one_up_to_a_rotation_of_the_task_coordinates(rng):
    """Same origin, same flat subspace, same cost over x (the default "qr" against "svd")."""
    objectives, constraints = contact_shaped_problem(rng)
    reduced = independent_equalities(constraints.A, constraints.b)
    block = Constraints(constraints.n, A=reduced.A, b=reduced.b, G=constraints.G,
                        h=constraints.h, lb=constraints.lb, ub=constraints.ub)
    rows, targets = weighted_rows(objectives, constraints.n)
    qr = state_least_squares(rows, targets, 1e-3, block, 1e-9, method="qr")
    svd = state_least_squares(rows, targets, 1e-3, block, 1e-9, method="svd")
    assert qr.task_factor is not None and svd.task_factor is None
    np.testing.assert_allclose(qr.origin, svd.origin, rtol=0, atol=1e-12 * np.abs(svd.origin).max())
    assert qr.flat.sum() == svd.flat.sum() > 0
    angles = np.linalg.svd(qr.basis[:, qr.flat].T @ svd.basis[:, svd.flat], compute_uv=False)
    assert angles.min() > 1 - 1e-10
    for _ in range(3):  # a point of the manifold has the same stage-1 cost in both
        x = qr.point(rng.normal(size=qr.size))
        u_qr, u_svd = qr.coordinates(x), svd.coordinates(x)
        curvature_qr = np.where(qr.flat, 1e-6, 1.0)
        curvature_svd = np.where(svd.flat, 1e-6, 1.0)
        assert abs(u_qr @ (curvature_qr * u_qr) - u_svd @ (curvature_svd * u_svd)) < 1e-9 * (
            1.0 + u_svd @ u_svd)
    np.testing.assert_allclose(qr.G @ qr.coordinates(x) - qr.h, svd.G @ svd.coordinates(x) - svd.h,
                               atol=1e-10 * max(1.0, np.abs(x).max()))


def test_deferred_rows_are_the_rows_stated_at_once(rng):
    objectives, constraints = contact_shaped_problem(rng)
    qp, block = _stated(objectives, constraints)
    rows, targets = weighted_rows(objectives, constraints.n)
    deferred = state_least_squares(rows, targets, 1e-7, block, 1e-9, defer_rows=True)
    assert qp.rows_stated and not deferred.rows_stated and deferred.G is None
    stated = deferred.with_rows()
    assert stated.rows_stated and stated.with_rows() is stated
    np.testing.assert_allclose(stated.origin, qp.origin, rtol=0, atol=1e-12)
    np.testing.assert_allclose(stated.G, qp.G, rtol=0, atol=1e-12)
    np.testing.assert_allclose(stated.h, qp.h, rtol=0, atol=1e-12)
    assert stated.constant_violation == qp.constant_violation
