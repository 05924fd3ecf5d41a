"""FrameTask: LOCAL_WORLD_ALIGNED Jacobian and classical drift against finite differences, SE(3) error."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from tests.tasks.conftest import FD_STEP, PointLayout, tangent_step
from wbc import ConfigError, DimensionError, UnknownNameError
from wbc.tasks import FrameTask

FRAMES = ("l_sole", "r_hand_palm", "head")


def _pose_velocity(model, frame, q, v):
    """[ṗ; ω] of the frame by central differences on the manifold (world axes)."""
    model.update(tangent_step(model, q, v, FD_STEP), np.zeros(model.nv))
    after = model.frame_placement(frame)
    model.update(tangent_step(model, q, v, -FD_STEP), np.zeros(model.nv))
    before = model.frame_placement(frame)
    linear = (after.translation - before.translation) / (2 * FD_STEP)
    angular = pin.log3(after.rotation @ before.rotation.T) / (2 * FD_STEP)
    return np.r_[linear, angular]


@pytest.mark.parametrize("frame", FRAMES)
def test_jacobian_and_drift_match_finite_differences(icub_state, frame):
    model, q, v = icub_state
    task = FrameTask("frame", frame)
    jacobian = task.compute_jacobian(model).copy()
    drift = task.compute_drift(model).copy()
    np.testing.assert_allclose(jacobian @ v, _pose_velocity(model, frame, q, v), atol=1e-6)
    # classical drift: d/dt (J q̇) at q̈ = 0 (constant tangent velocity on the manifold)
    model.update(tangent_step(model, q, v, FD_STEP), v)
    ahead = task.compute_jacobian(model) @ v
    model.update(tangent_step(model, q, v, -FD_STEP), v)
    behind = task.compute_jacobian(model) @ v
    np.testing.assert_allclose(drift, (ahead - behind) / (2 * FD_STEP), atol=1e-5)


def test_components_select_rows_of_jacobian_error_and_goal(icub_state):
    model, q, v = icub_state
    full = FrameTask("full", "r_hand_palm")
    part = FrameTask("part", "r_hand_palm", components=("z", "rx"))
    np.testing.assert_array_equal(part.compute_jacobian(model), full.compute_jacobian(model)[[2, 3]])
    np.testing.assert_array_equal(part.compute_drift(model), full.compute_drift(model)[[2, 3]])
    goal = pin.SE3(pin.exp3(np.array([0.1, -0.2, 0.3])), np.array([0.1, 0.2, 0.3]))
    np.testing.assert_allclose(part.compute_error(model, goal), full.compute_error(model, goal)[[2, 3]])
    assert FrameTask("p", "head", components="position").components == ("x", "y", "z")
    assert FrameTask("o", "head", components="orientation").components == ("rx", "ry", "rz")


def test_pose_error_is_the_world_axis_logarithm(icub_state, rng):
    model, q, v = icub_state
    pose = model.frame_placement("l_sole")
    goal = pin.SE3(pin.exp3(rng.normal(scale=0.5, size=3)) @ pose.rotation, pose.translation + [0.1, -0.2, 0.05])
    error = FrameTask("sole", "l_sole").compute_error(model, goal)
    np.testing.assert_allclose(error[:3], [0.1, -0.2, 0.05], atol=1e-12)
    # a rotation by the world-axis vector ε_R brings the frame onto the goal orientation
    np.testing.assert_allclose(pin.exp3(error[3:]) @ pose.rotation, goal.rotation, atol=1e-10)


def test_terms_follow_eq_2_28_with_the_pd_servo(icub_state):
    model, q, v = icub_state
    goal = model.frame_position("head") + np.array([0.0, 0.0, 0.05])
    task = FrameTask("head", "head", components="position", target=goal, kp=16.0)
    layout = PointLayout(model)
    matrix, vector = task.terms(model, layout, 0.0)
    jacobian = task.compute_jacobian(model)
    expected = 16.0 * np.array([0, 0, 0.05]) + 8.0 * (0.0 - jacobian @ v) - task.compute_drift(model)
    np.testing.assert_allclose(vector, expected, atol=1e-12)
    np.testing.assert_array_equal(matrix[:, layout.acceleration], jacobian)


def test_bad_frames_components_and_targets_fail_early(icub_state):
    model, q, v = icub_state
    with pytest.raises(UnknownNameError, match="l_sol"):
        FrameTask("bad", "l_sol").bind(model)
    with pytest.raises(ConfigError, match="components"):
        FrameTask("bad", "head", components=("x", "w"))
    with pytest.raises(DimensionError, match="pin.SE3"):
        FrameTask("bad", "head", target=np.zeros(3)).bind(model)  # position of a pose task
