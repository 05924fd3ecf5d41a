"""build_qp: the canonical QP of Eqs. 2.45-2.48, inspected without any backend."""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers

from wbc import DimensionError
from wbc.solvers import Constraints, Objective, QPError, build_qp


def test_cost_is_half_the_weighted_sum_plus_regularisation(rng):
    n = 7
    objectives = [Objective(rng.normal(size=(3, n)), rng.normal(size=3), weight=2.0),
                  Objective(rng.normal(size=(5, n)), rng.normal(size=5), weight=0.1)]
    problem = build_qp(objectives, regularization=1e-3)
    assert isinstance(problem, qpsolvers.Problem)
    expected_P = sum(o.weight**2 * o.A.T @ o.A for o in objectives) + 1e-6 * np.eye(n)
    expected_q = -sum(o.weight**2 * o.A.T @ o.b for o in objectives)
    np.testing.assert_allclose(problem.P, expected_P, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(problem.q, expected_q, rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(problem.P, problem.P.T)  # exactly symmetric
    # ½ xᵀPx + qᵀx + r equals ½ (Σ ω² ‖A x − b‖² + ω0² ‖x‖²) at any x
    x = rng.normal(size=n)
    r = 0.5 * sum(o.weight**2 * o.b @ o.b for o in objectives)
    cost = 0.5 * (sum(o.cost(x) for o in objectives) + 1e-6 * x @ x)
    assert 0.5 * x @ problem.P @ x + problem.q @ x + r == pytest.approx(cost, rel=1e-12)


def test_default_regularisation_is_omega0_1e_minus_7():
    problem = build_qp([Objective(np.zeros((1, 3)), np.zeros(1))])
    np.testing.assert_allclose(problem.P, 1e-14 * np.eye(3), rtol=1e-12, atol=0)


def test_constraints_are_passed_as_they_are_with_bounds_as_bounds(rng):
    n = 5
    constraints = Constraints(n, A=rng.normal(size=(2, n)), b=rng.normal(size=2),
                              G=rng.normal(size=(3, n)), h=rng.normal(size=3),
                              lb=-np.ones(n), ub=np.full(n, np.inf))
    problem = build_qp([Objective(np.eye(n), np.ones(n))], constraints)
    for field in ("A", "b", "G", "h", "lb", "ub"):
        np.testing.assert_array_equal(getattr(problem, field), getattr(constraints, field))
    assert problem.G.shape == (3, n)  # the bounds did not become inequality rows


def test_zero_weight_objectives_do_not_enter_the_cost(rng):
    n = 4
    kept = Objective(rng.normal(size=(2, n)), rng.normal(size=2))
    ignored = Objective(rng.normal(size=(3, n)), rng.normal(size=3), weight=0.0)
    np.testing.assert_array_equal(build_qp([kept, ignored]).P, build_qp([kept]).P)


def test_sizes_must_agree_and_name_the_objective():
    with pytest.raises(DimensionError, match="objective 'gaze': A has 3 columns, the QP has n = 4"):
        build_qp([Objective(np.eye(3), np.zeros(3), name="gaze")], Constraints(4))
    with pytest.raises(QPError, match="at least one objective or a Constraints block"):
        build_qp([])
    with pytest.raises(QPError, match="regularization"):
        build_qp([Objective(np.eye(2), np.zeros(2))], regularization=-1.0)
