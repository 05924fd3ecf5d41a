"""Swing-foot trajectories: end conditions, apex, derivatives consistent with the poses."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc.exceptions import ConfigError
from wbc.tasks.swing_trajectory import FootPath, SwingFootTrajectory

LIFT_OFF = pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, np.pi), np.array([0.02, -0.068, 0.0]))
TOUCH_DOWN = pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, np.pi + 0.2), np.array([-0.06, -0.05, 0.0]))
T0, DURATION, HEIGHT = 1.0, 0.56, 0.01


@pytest.fixture
def swing() -> SwingFootTrajectory:
    return SwingFootTrajectory(LIFT_OFF, TOUCH_DOWN, T0, DURATION, HEIGHT)


def _twist_between(a: pin.SE3, b: pin.SE3, dt: float) -> np.ndarray:
    """[v; ω] (world axes) that carries pose a to pose b in dt."""
    return np.concatenate(((b.translation - a.translation) / dt,
                           a.rotation @ pin.log3(a.rotation.T @ b.rotation) / dt))


def test_ends_at_the_poses_with_zero_velocity_and_acceleration(swing):
    for t, pose in ((T0, LIFT_OFF), (T0 + DURATION, TOUCH_DOWN)):
        point = swing(t)
        assert np.allclose(point.position.homogeneous, pose.homogeneous, atol=1e-12)
        assert np.allclose(point.velocity, 0.0, atol=1e-12)
        assert np.allclose(point.acceleration, 0.0, atol=1e-12)
    assert np.allclose(swing(T0 - 1.0).position.homogeneous, LIFT_OFF.homogeneous)
    assert np.allclose(swing(T0 + 5.0).position.homogeneous, TOUCH_DOWN.homogeneous)


def test_apex_is_the_step_height_at_mid_swing(swing):
    times = np.linspace(T0, T0 + DURATION, 2001)
    heights = np.array([swing(t).position.translation[2] for t in times])
    assert abs(heights.max() - HEIGHT) < 1e-12
    assert abs(times[np.argmax(heights)] - (T0 + DURATION / 2)) < 1e-3
    assert heights.min() >= -1e-15  # never below the ground


def test_velocity_and_acceleration_are_the_derivatives_of_the_pose(swing):
    h = 1e-6
    for t in np.linspace(T0 + 0.01, T0 + DURATION - 0.01, 9):
        before, point, after = swing(t - h), swing(t), swing(t + h)
        central = 0.5 * (_twist_between(before.position, point.position, h)
                         + _twist_between(point.position, after.position, h))
        assert np.allclose(point.velocity, central, atol=1e-6)
        derivative = (after.velocity - before.velocity) / (2 * h)
        assert np.allclose(point.acceleration, derivative, atol=1e-5)


def test_orientation_turns_about_one_vertical_axis(swing):
    middle = swing(T0 + DURATION / 2).position.rotation
    # halfway along the quintic: half the 0.2 rad yaw, no roll or pitch
    assert np.allclose(pin.log3(LIFT_OFF.rotation.T @ middle), [0.0, 0.0, 0.1], atol=1e-12)


def test_foot_path_holds_between_swings():
    second = SwingFootTrajectory(TOUCH_DOWN, LIFT_OFF, T0 + 1.0, DURATION, HEIGHT)
    first = SwingFootTrajectory(LIFT_OFF, TOUCH_DOWN, T0, DURATION, HEIGHT)
    path = FootPath(LIFT_OFF, [first, second])
    assert path.swing_at(0.5) is None and path.swing_at(T0 + 0.1) is not None
    assert path.swing_at(T0 + DURATION + 0.1) is None and path.swing_at(T0 + 1.2) is second
    assert np.allclose(path(0.0).position.homogeneous, LIFT_OFF.homogeneous)
    held = path(T0 + DURATION + 0.2)
    assert np.allclose(held.position.homogeneous, TOUCH_DOWN.homogeneous)
    assert np.allclose(held.velocity, 0.0) and np.allclose(held.acceleration, 0.0)
    with pytest.raises(ConfigError, match="overlap"):
        late = SwingFootTrajectory(LIFT_OFF, TOUCH_DOWN, T0 + 1.1, DURATION, HEIGHT)
        FootPath(LIFT_OFF, [second, late])


@pytest.mark.parametrize("duration, height", [(0.0, 0.01), (0.5, -0.01), (np.nan, 0.01)])
def test_bad_swing_is_refused(duration, height):
    with pytest.raises(ConfigError):
        SwingFootTrajectory(LIFT_OFF, TOUCH_DOWN, 0.0, duration, height)
