"""KKT residuals of a QP point: zero at the optimum, the violation elsewhere."""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers

from wbc.solvers.kkt import kkt_residuals

# min ½ ‖x − c‖²  s.t.  x0 + x1 = 1,  x2 ≤ 0.5,  x3 ≤ 1 (bound)
C = np.array([1.0, 2.0, 1.5, 3.0])
PROBLEM = qpsolvers.Problem(np.eye(4), -C, G=np.array([[0.0, 0.0, 1.0, 0.0]]), h=np.array([0.5]),
                            A=np.array([[1.0, 1.0, 0.0, 0.0]]), b=np.array([1.0]),
                            lb=np.full(4, -np.inf), ub=np.array([np.inf, np.inf, np.inf, 1.0]))
# optimum: x0, x1 = c0 − 1, c1 − 1 (y = 1), x2 = 0.5 (z = 1), x3 = 1 (z_box = +2)
X = np.array([0.0, 1.0, 0.5, 1.0])
Y, Z, Z_BOX = np.array([1.0]), np.array([1.0]), np.array([0.0, 0.0, 0.0, 2.0])


def test_exact_optimum_has_zero_residuals():
    residuals = kkt_residuals(PROBLEM, X, Y, Z, Z_BOX)
    assert residuals.primal == pytest.approx(0.0, abs=1e-15)
    assert residuals.dual == pytest.approx(0.0, abs=1e-15)
    assert residuals.gap == pytest.approx(0.0, abs=1e-14)
    assert residuals.within(1e-12, 1.0)


def test_residuals_measure_what_is_violated():
    shifted = X + np.array([0.1, 0.0, 0.2, 0.0])  # breaks the equality by 0.1, G by 0.2
    assert kkt_residuals(PROBLEM, shifted, Y, Z, Z_BOX).primal == pytest.approx(0.2)
    wrong_sign = kkt_residuals(PROBLEM, X, Y, -Z, Z_BOX)  # z < 0 is not dual feasible
    assert wrong_sign.dual == pytest.approx(2.0)  # stationarity off by 2 (and z = −1)
    lower_on_free_bound = kkt_residuals(PROBLEM, X, Y, Z, np.array([-0.5, 0, 0, 2.0]))
    assert lower_on_free_bound.dual >= 0.5  # a multiplier on the absent lower bound of x0
    slack = kkt_residuals(PROBLEM, X, Y, Z + 1.0, Z_BOX)
    assert slack.gap == pytest.approx(0.5)  # h·Δz: the extra multiplier is not complementary
    assert not slack.within(1e-8, 10.0)


def test_missing_multipliers_give_no_residuals():
    assert kkt_residuals(PROBLEM, X, None, Z, Z_BOX) is None
    assert kkt_residuals(PROBLEM, X, Y, Z, None) is None
