"""Actuation limits: Eqs. 2.2-2.6 and 2.49 as bounds on X, and the whole-horizon position bound."""

from __future__ import annotations

import numpy as np
import pytest

from wbc import ConfigError, UnknownNameError
from wbc.lqp import DecisionVector, JointLimits, TorqueLimits, TorqueRateLimit, upper_acceleration_bound


def test_endpoint_prediction_is_eq_2_5():
    gap, rate = np.array([0.3, 0.05, -0.01]), np.array([1.0, -2.0, 0.5])
    bound = upper_acceleration_bound(gap, rate, horizon=0.1, step=0.01, prediction="endpoint")
    np.testing.assert_allclose(bound, 2 * (gap - 0.1 * rate) / 0.1**2)


def test_horizon_prediction_is_the_tightest_bound_over_the_horizon():
    gap, rate = np.array([0.3, 0.05, 0.2, 0.0, -0.01]), np.array([1.0, 2.0, -1.0, 0.0, 0.5])
    bound = upper_acceleration_bound(gap, rate, horizon=0.1, step=0.01)
    samples = np.linspace(0.01, 0.1, 20001)
    brute = np.min(2 * (gap[:, None] - samples * rate[:, None]) / samples**2, axis=1)
    np.testing.assert_allclose(bound[:4], brute[:4], rtol=1e-6)
    # stopping bound −ṙ²/(2g) when the stop point s* = 2g/r is inside the horizon
    assert bound[1] == pytest.approx(-(2.0**2) / (2 * 0.05))
    # behind the limit: the one-step return, at most a_r beyond Eq. 2.5 at the horizon
    at_horizon, at_step = 2 * (-0.01 - 0.1 * 0.5) / 0.1**2, 2 * (-0.01 - 0.01 * 0.5) / 0.01**2
    assert bound[4] == pytest.approx(at_step)
    recovering = upper_acceleration_bound(gap, rate, 0.1, 0.01, recovery=5.0)
    assert recovering[4] == pytest.approx(at_horizon - 5.0)
    np.testing.assert_allclose(recovering[:4], bound[:4])
    assert np.isinf(upper_acceleration_bound(np.array([np.inf]), np.array([3.0]), 0.1, 0.01))


@pytest.mark.parametrize("dt", [0.01, 0.001])
def test_horizon_bound_stops_a_joint_on_its_limit_where_eq_2_5_alone_overshoots(dt):
    """A joint pushed towards its limit, accelerations at the bound, semi-implicit Euler."""
    worst = {}
    for prediction in ("horizon", "endpoint"):
        overshoot = -np.inf
        for speed in np.linspace(0.0, 5.0, 11):
            position, velocity = -1.0, speed  # limit at 0
            for _ in range(int(3.0 / dt)):
                bound = upper_acceleration_bound(np.array([-position]), np.array([velocity]), 0.1, dt,
                                                 prediction)[0]
                velocity += dt * min(50.0, bound, (5.0 - velocity) / 0.2)
                position += dt * velocity
                overshoot = max(overshoot, position)
        worst[prediction] = overshoot
    assert worst["horizon"] <= 1e-12
    assert worst["endpoint"] > 1e-2  # the damping ratio 1/√2 of Eq. 2.5 alone


def test_joint_limits_merge_eqs_2_3_to_2_5_per_dof(heavy_arm):
    arm = heavy_arm
    q = np.array([2.45, 0.0, -1.0])
    v = np.array([1.0, -3.9, 0.0])
    arm.update(q, v)
    limits = JointLimits(acceleration_limit={"elbow": 7.0}, velocity_limit=5.0, step=0.01)
    layout = DecisionVector(arm)
    limits.bind(arm, layout)
    lower, upper = limits.acceleration_bounds(arm)
    v_max = np.minimum(5.0, arm.v_max)  # URDF: 4 rad/s
    expected_upper = np.minimum(
        upper_acceleration_bound(arm.q_max - q, v, 0.1, 0.01), (v_max - v) / 0.2)
    expected_lower = np.maximum(
        -upper_acceleration_bound(q - arm.q_min, -v, 0.1, 0.01), (-v_max - v) / 0.2)
    expected_upper[2], expected_lower[2] = min(expected_upper[2], 7.0), max(expected_lower[2], -7.0)
    np.testing.assert_allclose(upper, expected_upper)
    np.testing.assert_allclose(lower, expected_lower)
    full_lower, full_upper = np.full(layout.size, -np.inf), np.full(layout.size, np.inf)
    limits.tighten_bounds(arm, layout, full_lower, full_upper)
    np.testing.assert_allclose(full_upper[layout.acceleration], expected_upper)


def test_crossed_intervals_give_way_by_priority(heavy_arm):
    arm = heavy_arm
    q = np.array([2.499, 0.0, 0.0])  # 1 mrad from the yaw limit, arriving at 3 rad/s
    v = np.array([3.0, 0.0, 0.0])
    arm.update(q, v)
    limits = JointLimits(step=0.01)
    limits.bind(arm, DecisionVector(arm))
    lower, upper = limits.acceleration_bounds(arm)
    position_upper = upper_acceleration_bound(np.array([0.001]), np.array([3.0]), 0.1, 0.01)[0]
    assert position_upper < (-4.0 - 3.0) / 0.2  # the velocity bound asks for less braking
    assert upper[0] == pytest.approx(position_upper)  # the position limit wins
    assert lower[0] <= upper[0]


def test_torque_and_torque_rate_bounds(heavy_arm):
    arm = heavy_arm
    layout = DecisionVector(arm)
    torque = TorqueLimits(torque_limits={"elbow": 5.0})
    rate = TorqueRateLimit(rate_limit=100.0, step=0.01)
    for constraint in (torque, rate):
        constraint.bind(arm, layout)
    lower, upper = np.full(layout.size, -np.inf), np.full(layout.size, np.inf)
    rate.tighten_bounds(arm, layout, lower, upper)  # inactive before a previous torque exists
    assert np.all(np.isinf(lower))
    rate.set_previous_torque(np.array([19.5, 0.0, -4.5]))
    torque.tighten_bounds(arm, layout, lower, upper)
    rate.tighten_bounds(arm, layout, lower, upper)
    np.testing.assert_allclose(upper[layout.torque], [20.0, 1.0, -3.5])
    np.testing.assert_allclose(lower[layout.torque], [18.5, -1.0, -5.0])
    with pytest.raises(UnknownNameError, match="elbw"):
        TorqueLimits(torque_limits={"elbw": 1.0}).bind(arm, layout)
    with pytest.raises(ConfigError, match="prediction"):
        JointLimits(prediction="midpoint")
