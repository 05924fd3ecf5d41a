"""JointLimits and BallAndSocketConstraint: local solves, a joint on its limit, a closed four-bar."""

from __future__ import annotations

import numpy as np
import pytest

from tests.sim.conftest import FOUR_BAR
from wbc import ConfigError, DimensionError
from wbc.sim import (
    BallAndSocketConstraint,
    JointLimits,
    JointPDController,
    TorqueController,
    WeightController,
    World,
)


def test_joint_limit_local_solve_follows_eq_1_51(three_r_arm):
    """Free inside the bounds; on a violated bound, the force that puts q(t + dt) on it."""
    world = World(three_r_arm, np.array([0.0, 0.5, 0.0]))
    limits = world.add_constraint(JointLimits(["j1"], lower=[-1.0], upper=[0.5]))
    three_r_arm.update(world.q, world.v)
    limits.update(0.01)
    assert limits.is_active() and limits.ndof == 1
    admittance = np.array([[0.02]])
    limits.begin_solve(admittance, 0.01, warm_start=False)
    assert np.all(limits.solve(np.array([-0.3]), admittance, 0.01) == 0.0)  # moving away: no force
    change = limits.solve(np.array([0.4]), admittance, 0.01)  # towards the bound
    assert change[0] == pytest.approx(-0.4 / 0.02)
    assert 0.5 + (0.4 + admittance[0, 0] * change[0]) * 0.01 == pytest.approx(0.5)
    change = limits.solve(np.array([0.4 + 0.02 * change[0]]), admittance, 0.01)  # converged
    assert change[0] == pytest.approx(0.0, abs=1e-12)


def test_joint_limits_default_to_the_model_and_are_active_near_bounds(icub):
    q = icub.configuration(joints={"l_knee": icub.q_min[icub.q_slice("l_knee")][0] + 0.005})
    world = World(icub, q)
    limits = world.add_constraint(JointLimits())
    assert len(limits.joint_names) == 32
    icub.update(world.q, world.v)
    limits.update(0.01)
    active = [limits.joint_names[i] for i in limits._rows]
    assert "l_knee" in active and "r_knee" not in active


def test_joint_limits_reject_bad_bounds(three_r_arm):
    world = World(three_r_arm)
    with pytest.raises(ConfigError, match="lower bound above upper"):
        world.add_constraint(JointLimits(["j0"], lower=[1.0], upper=[0.0]))
    with pytest.raises(DimensionError, match="lower must have shape"):
        world.add_constraint(JointLimits(["j0", "j1"], lower=[1.0], upper=[2.0, 2.0], name="b"))
    with pytest.raises(ConfigError, match="unlimited"):
        world.add_constraint(JointLimits(["j0"], lower={"j2": 0.0}, upper=[2.0], name="c"))


class ConstantTorque:
    def __init__(self, tau):
        self.tau = np.asarray(tau, float)

    def update(self, q, v, t):
        return self.tau


@pytest.mark.parametrize("dt", [0.01, 0.001])
def test_a_joint_driven_into_its_limit_never_exceeds_it(three_r_arm, dt):
    world = World(three_r_arm, np.zeros(3))
    world.add_controller(WeightController())
    world.add_controller(TorqueController(ConstantTorque([80.0, -400.0, 10.0])))
    world.add_controller(JointPDController(["j2"], kp=50.0, kd=5.0, q_des=[2.0]))  # target past the bound
    limits = world.add_constraint(JointLimits(["j0", "j1", "j2"], lower=[-0.8, -0.5, -1.0], upper=[0.5, 0.6, 1.2]))
    worst = 0.0
    for _ in range(int(round(1.5 / dt))):
        world.step(dt)
        q = world.q
        worst = max(worst, *(limits.lower - q), *(q - limits.upper))
    assert worst < 1e-3
    q = world.q
    np.testing.assert_allclose(q[[0, 2]], [0.5, 1.2], atol=1e-3)  # pressed on their upper bounds
    assert limits.force[0] < 0.0 and limits.force[2] < 0.0


def test_ball_and_socket_local_solve_is_eq_1_53(four_bar):
    world = World(four_bar, np.zeros(3))
    closure = world.add_constraint(BallAndSocketConstraint("tip", "anchor"))
    four_bar.update(world.q, world.v)
    closure.update(0.01)
    admittance = np.diag([0.1, 0.2, 0.3]) + 0.01
    closure.begin_solve(admittance, 0.01, warm_start=False)
    velocity = np.array([0.1, -0.2, 0.05])
    change = closure.solve(velocity, admittance, 0.01)
    np.testing.assert_allclose(change, -np.linalg.solve(admittance, velocity + closure.gap / 0.01))
    np.testing.assert_allclose(closure.gap + (velocity + admittance @ change) * 0.01, 0.0, atol=1e-12)


def test_four_bar_closed_by_a_ball_and_socket_holds_under_gravity(four_bar):
    """A parallelogram 0.3-0.4-0.3 m swinging under gravity for 5 s: the loop stays closed."""
    tilt = 0.3
    q = np.array([tilt, np.pi / 2 - tilt, np.pi / 2 + tilt])
    world = World(four_bar, q, np.array([1.0, -1.0, 1.0]) * 0.0)
    world.add_controller(WeightController())
    closure = world.add_constraint(BallAndSocketConstraint("anchor", "tip"))
    four_bar.update(q, np.zeros(3))
    assert np.linalg.norm(four_bar.frame_position("tip") - four_bar.frame_position("anchor")) < 1e-12
    worst, swing = 0.0, 0.0
    for _ in range(5000):
        world.step(1e-3)
        four_bar.update(world.q, world.v)
        worst = max(worst, np.linalg.norm(four_bar.frame_position("tip") - four_bar.frame_position("anchor")))
        swing = max(swing, abs(world.q[0] - tilt))
    assert worst < 1e-3
    assert swing > 0.5  # it really moved
    assert np.linalg.norm(closure.force) > 0.0
    assert FOUR_BAR[1] == pytest.approx(four_bar.frame_position("anchor")[0])
