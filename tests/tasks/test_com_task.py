"""CoMTask: Jacobian and drift against finite differences, component selection."""

from __future__ import annotations

import numpy as np
import pytest

from tests.tasks.conftest import FD_STEP, PointLayout, tangent_step
from wbc import ConfigError
from wbc.tasks import CoMTask


def test_jacobian_and_drift_match_finite_differences(icub_state):
    model, q, v = icub_state
    task = CoMTask("com")
    jacobian = task.compute_jacobian(model).copy()
    drift = task.compute_drift(model).copy()
    model.update(tangent_step(model, q, v, FD_STEP), v)
    com_ahead, rate_ahead = model.com(), task.compute_jacobian(model) @ v
    model.update(tangent_step(model, q, v, -FD_STEP), v)
    com_behind, rate_behind = model.com(), task.compute_jacobian(model) @ v
    np.testing.assert_allclose(jacobian @ v, (com_ahead - com_behind) / (2 * FD_STEP), atol=1e-7)
    np.testing.assert_allclose(drift, (rate_ahead - rate_behind) / (2 * FD_STEP), atol=1e-5)


def test_components_and_targets(icub_state):
    model, q, v = icub_state
    com = model.com()
    task = CoMTask("com_xy", components=("x", "y"), target=com + [0.01, -0.02, 5.0], kp=9.0, kd=0.0)
    np.testing.assert_allclose(task.desired_acceleration(model, 0.0), [0.09, -0.18], atol=1e-12)
    matrix, vector = task.terms(model, PointLayout(model), 0.0)
    assert matrix.shape[0] == 2
    np.testing.assert_allclose(vector, [0.09, -0.18] - model.com_drift()[:2], atol=1e-12)
    with pytest.raises(ConfigError, match="components"):
        CoMTask("bad", components=("rx",))
