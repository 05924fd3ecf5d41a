"""Objective: the weighted task term ω² ‖A x − b‖²."""

from __future__ import annotations

import numpy as np
import pytest

from wbc import DimensionError, NonFiniteError
from wbc.solvers import Objective, QPError


def test_cost_is_weight_squared_times_squared_error(rng):
    A, b, x = rng.normal(size=(4, 6)), rng.normal(size=4), rng.normal(size=6)
    objective = Objective(A, b, weight=0.3, name="hand")
    assert objective.m == 4 and objective.n == 6
    np.testing.assert_allclose(objective.error(x), A @ x - b, rtol=0, atol=1e-14)
    assert objective.cost(x) == pytest.approx(0.09 * np.sum((A @ x - b) ** 2), rel=1e-14)


def test_integer_weight_and_lists_are_accepted_as_floats():
    objective = Objective([[1, 0], [0, 2]], [1, 1], weight=2, name="int")
    assert objective.A.dtype == float and objective.b.dtype == float
    assert isinstance(objective.weight, float) and objective.weight == 2.0
    assert objective.cost(np.zeros(2)) == pytest.approx(8.0)


def test_shape_errors_name_the_objective_and_the_field():
    with pytest.raises(DimensionError,
                       match=r"objective 'com': b must have shape \(3,\), got \(2,\)"):
        Objective(np.zeros((3, 5)), np.zeros(2), name="com")
    with pytest.raises(DimensionError, match=r"objective 'com': A must have shape \(m, n\)"):
        Objective(np.zeros(5), np.zeros(1), name="com")


def test_non_finite_data_is_rejected_with_its_position():
    A = np.ones((2, 3))
    A[1, 2] = np.nan
    with pytest.raises(NonFiniteError,
                       match=r"objective 'posture': A has 1 non-finite entries \(at \(1, 2\)\)"):
        Objective(A, np.zeros(2), name="posture")
    with pytest.raises(NonFiniteError, match=r"b has 1 non-finite entries \(at 0\)"):
        Objective(np.ones((2, 3)), [np.inf, 0.0])


@pytest.mark.parametrize("weight, error", [(-1.0, QPError), (np.nan, NonFiniteError),
                                           ("heavy", QPError)])
def test_bad_weights_are_rejected(weight, error):
    with pytest.raises(error, match="objective 'w': weight"):
        Objective(np.eye(2), np.zeros(2), weight=weight, name="w")
