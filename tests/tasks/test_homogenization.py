"""K_H ∈ {I, Λ, Λ⁻¹} and K_N ∈ {I, √Λ⁻¹} (§2.3.1.4-2.3.1.5) and the special case of Eq. 2.40."""

from __future__ import annotations

import numpy as np
import pytest

from tests.tasks.conftest import PointLayout
from wbc import ConfigError
from wbc.tasks import FrameTask, task_scaling


def test_task_space_dynamics_case_costs_the_inertia_weighted_error(icub_state, rng):
    model, q, v = icub_state
    layout = PointLayout(model)
    plain = FrameTask("plain", "r_hand_palm", kp=10.0)
    consistent = FrameTask("consistent", "r_hand_palm", kp=10.0,
                           homogenization="inertia", normalization="inverse_inertia")
    e_plain, f_plain = plain.terms(model, layout, 0.0)
    e_cons, f_cons = consistent.terms(model, layout, 0.0)
    jacobian = plain.compute_jacobian(model)
    inertia = model.task_inertia(jacobian)  # Λ
    x = rng.normal(size=layout.size)
    error = e_plain @ x - f_plain  # ε: acceleration error of the frame
    cost = np.sum((e_cons @ x - f_cons) ** 2)
    assert cost == pytest.approx(error @ inertia @ error, rel=1e-8)  # Eq. 2.40: εᵀ Λ ε


def test_each_factor_alone(icub_state, rng):
    model, q, v = icub_state
    jacobian = model.frame_jacobian("l_sole")[:3]
    inertia = model.task_inertia(jacobian)
    minv = model.mass_matrix_inverse
    np.testing.assert_allclose(task_scaling(minv, jacobian, "inertia", "identity"), inertia, rtol=1e-8)
    np.testing.assert_allclose(task_scaling(minv, jacobian, "inverse_inertia", "identity"),
                               jacobian @ minv @ jacobian.T, rtol=1e-10)
    root = task_scaling(minv, jacobian, "identity", "inverse_inertia")
    np.testing.assert_allclose(root @ root, jacobian @ minv @ jacobian.T, rtol=1e-8)  # √Λ⁻¹
    assert task_scaling(minv, jacobian, "identity", "identity") is None


def test_rank_deficient_jacobian_uses_the_pseudo_inverse(icub_state):
    model, q, v = icub_state
    jacobian = np.vstack([model.com_jacobian(), model.com_jacobian()[:1]])  # a repeated row
    scaling = task_scaling(model.mass_matrix_inverse, jacobian, "inertia", "identity")
    np.testing.assert_allclose(scaling, model.task_inertia(jacobian), rtol=1e-6, atol=1e-6)


def test_unknown_options_are_rejected():
    with pytest.raises(ConfigError, match="homogenization"):
        FrameTask("bad", "head", homogenization="lambda")
    with pytest.raises(ConfigError, match="normalization"):
        FrameTask("bad", "head", normalization="inertia")
