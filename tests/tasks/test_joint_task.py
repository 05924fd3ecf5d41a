"""JointTask: DoF selection by name (free flyer included), manifold error, PD servo, (E, f)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from tests.tasks.conftest import FD_STEP, PointLayout, tangent_step
from wbc import ConfigError, DimensionError, UnknownNameError
from wbc.tasks import JointTask

JOINTS = ("root_joint", "l_knee", "torso_yaw", "r_wrist_pitch")


def test_jacobian_selects_the_named_dofs_and_matches_the_manifold_derivative(icub_state):
    model, q, v = icub_state
    task = JointTask("joints", JOINTS)
    task.bind(model)
    jacobian = task.compute_jacobian(model)
    assert jacobian.shape == (9, model.nv)
    expected_dofs = np.r_[0:6, model.dof_indices(["l_knee", "torso_yaw", "r_wrist_pitch"])]
    np.testing.assert_array_equal(task.dof_indices, expected_dofs)
    # finite difference on the manifold: the task's tangent displacement over a step
    displaced = tangent_step(model, q, v, FD_STEP)
    tangent = pin.difference(model.model, q, displaced)[task.dof_indices] / FD_STEP
    np.testing.assert_allclose(jacobian @ v, tangent, atol=1e-8)
    np.testing.assert_array_equal(task.compute_drift(model), np.zeros(9))


def test_error_is_the_manifold_difference_including_the_free_flyer(icub_state, rng):
    model, q, v = icub_state
    goal_pose = pin.SE3(pin.exp3(rng.normal(scale=0.3, size=3)), rng.normal(scale=0.1, size=3))
    root_now = pin.XYZQUATToSE3(q[:7])
    goal_root = root_now * goal_pose
    target = np.r_[pin.SE3ToXYZQUAT(goal_root), 0.2, -0.1, 0.05]
    task = JointTask("joints", JOINTS, target=target)
    task.bind(model)
    error = task.compute_error(model, task.goal(model, 0.0).position)
    np.testing.assert_allclose(error[:6], pin.log6(goal_pose).vector, atol=1e-10)
    knee, yaw, pitch = (q[model.q_slice(j).start] for j in JOINTS[1:])
    np.testing.assert_allclose(error[6:], [0.2 - knee, -0.1 - yaw, 0.05 - pitch], atol=1e-12)


def test_pd_servo_and_terms_follow_eqs_2_28_and_2_41(icub_state):
    model, q, v = icub_state
    target = {"l_knee": -0.5, "torso_yaw": 0.3}
    task = JointTask("joints", ("l_knee", "torso_yaw"), target=target, kp=25.0)
    layout = PointLayout(model)
    matrix, goal = task.terms(model, layout, 0.0)
    dofs = model.dof_indices(["l_knee", "torso_yaw"])
    position = q[[model.q_slice(j).start for j in ("l_knee", "torso_yaw")]]
    expected = 25.0 * (np.array([-0.5, 0.3]) - position) + 2 * np.sqrt(25.0) * (0.0 - v[dofs])
    np.testing.assert_allclose(goal, expected, atol=1e-12)  # drift is zero
    assert matrix.shape == (2, layout.size)
    np.testing.assert_array_equal(matrix[:, layout.acceleration], task.compute_jacobian(model))
    assert np.all(matrix[:, model.nv:] == 0.0)


def test_without_target_the_task_holds_the_first_configuration(icub, rng):
    from tests.conftest import random_configuration

    q0 = random_configuration(icub, rng)
    icub.update(q0, np.zeros(icub.nv))
    task = JointTask("posture")
    assert np.allclose(task.compute_error(icub, task.goal(icub, 0.0).position), 0.0)
    icub.update(random_configuration(icub, rng), np.zeros(icub.nv))
    error = task.compute_error(icub, task.goal(icub, 1.0).position)
    np.testing.assert_allclose(error, (q0 - icub.q)[7:], atol=1e-12)
    assert task.dimension == icub.na


def test_feed_forward_trajectory_enters_the_desired_acceleration(arm):
    from wbc.tasks import MinimumJerkTrajectory

    arm.update(np.zeros(3), np.zeros(3))
    task = JointTask("arm", kp=4.0, kd=1.0)
    trajectory = MinimumJerkTrajectory(np.zeros(3), np.ones(3), duration=2.0)
    task.set_trajectory(trajectory)
    point = trajectory(0.5)
    expected = point.acceleration + 4.0 * point.position + 1.0 * point.velocity
    np.testing.assert_allclose(task.desired_acceleration(arm, 0.5), expected, atol=1e-12)


def test_bad_joint_names_and_targets_fail_early(icub):
    icub.update(icub.neutral(), np.zeros(icub.nv))
    with pytest.raises(UnknownNameError, match="l_knie"):
        JointTask("bad", ["l_knie"]).bind(icub)
    with pytest.raises(ConfigError, match="repeated"):
        JointTask("bad", ["l_knee", "l_knee"])
    with pytest.raises(DimensionError, match="2 coordinates"):
        JointTask("bad", ["l_knee", "r_knee"], target=[0.1]).bind(icub)
    with pytest.raises(ConfigError, match="misses"):
        JointTask("bad", ["l_knee", "r_knee"], target={"l_knee": 0.1}).bind(icub)
    with pytest.raises(ConfigError, match="weight"):
        JointTask("bad", ["l_knee"], weight=-1.0)
    with pytest.raises(ConfigError, match="level"):
        JointTask("bad", ["l_knee"], level=-1)


def test_the_weight_at_t_follows_its_schedule(arm):
    from wbc.tasks import WeightSchedule

    task = JointTask("arm", target=np.zeros(3), weight=WeightSchedule.transition(1e-2, 1.0, 0.0, 1.0))
    assert task.weight_at(0.5) == pytest.approx(1e-1)  # geometric midpoint (Eq. 2.50)
