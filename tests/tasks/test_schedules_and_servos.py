"""Weight schedules (Eq. 2.50), trajectories and the PD servo (Eq. 2.41)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc import ConfigError
from wbc.tasks import (
    JointTask,
    MinimumJerkPose,
    MinimumJerkTrajectory,
    PDServo,
    SampledTrajectory,
    WeightSchedule,
)


def test_logarithmic_transition_follows_eq_2_50():
    schedule = WeightSchedule.transition(1e-2, 1.0, start=1.0, duration=2.0)
    assert schedule(0.0) == pytest.approx(1e-2)
    assert schedule(1.0) == pytest.approx(1e-2)
    assert schedule(2.0) == pytest.approx(1e-1)  # halfway on the log scale
    t = 2.5
    expected = np.exp((np.log(1.0) - np.log(1e-2)) * (t - 1.0) / 2.0 + np.log(1e-2))
    assert schedule(t) == pytest.approx(expected)
    assert schedule(3.0) == pytest.approx(1.0) and schedule(10.0) == pytest.approx(1.0)


def test_a_task_weight_can_be_scheduled():
    task = JointTask("posture", weight=1.0)
    task.schedule_weight(1e-4, start=0.5, duration=1.0)
    assert task.weight_at(0.0) == pytest.approx(1.0)
    assert task.weight_at(1.0) == pytest.approx(1e-2)
    assert task.weight_at(2.0) == pytest.approx(1e-4)
    with pytest.raises(ConfigError, match="positive"):
        WeightSchedule([(0.0, 0.0), (1.0, 1.0)])
    with pytest.raises(ConfigError, match="increase"):
        WeightSchedule([(1.0, 1.0), (1.0, 2.0)])


def test_minimum_jerk_trajectory_is_consistent_with_its_derivatives():
    trajectory = MinimumJerkTrajectory([0.0, 1.0], [1.0, -1.0], duration=2.0, t_start=0.5)
    np.testing.assert_allclose(trajectory(0.5).position, [0.0, 1.0])
    np.testing.assert_allclose(trajectory(2.5).position, [1.0, -1.0])
    np.testing.assert_allclose(trajectory(2.5).velocity, 0.0, atol=1e-12)
    h = 1e-6
    for t in (0.9, 1.5, 2.2):
        velocity = (trajectory(t + h).position - trajectory(t - h).position) / (2 * h)
        acceleration = (trajectory(t + h).velocity - trajectory(t - h).velocity) / (2 * h)
        np.testing.assert_allclose(trajectory(t).velocity, velocity, atol=1e-6)
        np.testing.assert_allclose(trajectory(t).acceleration, acceleration, atol=1e-5)


def test_sampled_trajectory_interpolates_and_holds():
    trajectory = SampledTrajectory([0.0, 1.0, 2.0], [[0.0], [2.0], [2.0]])
    np.testing.assert_allclose(trajectory(0.5).position, [1.0])
    np.testing.assert_allclose(trajectory(0.5).velocity, [1.5])  # np.gradient at the samples
    np.testing.assert_allclose(trajectory(5.0).position, [2.0])
    np.testing.assert_allclose(trajectory(5.0).velocity, [0.0])


def test_pd_servo_defaults_to_critical_damping():
    servo = PDServo(kp=16.0)
    assert servo.kd == pytest.approx(8.0)
    np.testing.assert_allclose(servo.desired_acceleration(np.array([0.1]), np.array([-0.2]), np.array([1.0])),
                               [1.0 + 1.6 - 1.6])
    with pytest.raises(ConfigError, match="kp"):
        PDServo(kp=-1.0)


def test_minimum_jerk_pose_reaches_the_goal_with_consistent_rates():
    start = pin.SE3(pin.rpy.rpyToMatrix(0.1, -0.2, 0.3), np.array([0.1, 0.2, 0.3]))
    goal = pin.SE3(pin.rpy.rpyToMatrix(-0.4, 0.5, 1.2), np.array([-0.2, 0.4, 0.1]))
    path = MinimumJerkPose(start, goal, duration=2.0, t_start=1.0)
    assert path(0.0).position.isApprox(start) and path(5.0).position.isApprox(goal)
    np.testing.assert_allclose(path(1.0).velocity, 0.0, atol=1e-15)
    np.testing.assert_allclose(path(3.0).acceleration, 0.0, atol=1e-12)
    h = 1e-6
    for t in (1.3, 2.0, 2.7):
        before, now, after = path(t - h), path(t), path(t + h)
        # the twist is the derivative of the pose in world axes: linear and angular parts
        linear = (after.position.translation - before.position.translation) / (2 * h)
        angular = pin.log3(after.position.rotation @ before.position.rotation.T) / (2 * h)
        np.testing.assert_allclose(now.velocity, np.concatenate([linear, angular]), atol=1e-7)
        np.testing.assert_allclose(now.acceleration, (after.velocity - before.velocity) / (2 * h),
                                   atol=1e-6)
    with pytest.raises(ConfigError, match="duration"):
        MinimumJerkPose(start, goal, duration=0.0)
