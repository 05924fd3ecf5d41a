"""Controllers: gravity, the anticipating PD of Eq. 1.45-1.46, the torque adapter."""

from __future__ import annotations

import numpy as np
import pytest

from tests.conftest import random_configuration
from wbc import ConfigError, DimensionError, NonFiniteError, UnknownNameError
from wbc.sim import Controller, JointPDController, TorqueController, WeightController, World


def test_weight_controller_returns_the_generalized_gravity_force(icub, rng):
    q = random_configuration(icub, rng)
    world = World(icub, q)
    weight = world.add_controller(WeightController())
    icub.update(q, np.zeros(icub.nv))
    gforce, impedance = weight.update(0.01)
    np.testing.assert_allclose(gforce, -icub.data.g, atol=1e-12)  # RHS sign of Eq. 1.39
    assert np.all(impedance == 0.0)
    assert isinstance(weight, Controller)


def test_pd_law_is_eq_1_46_and_anticipates_the_next_state(three_r_arm):
    q = np.array([0.1, -0.2, 0.3])
    world = World(three_r_arm, q, np.array([0.5, 0.0, -0.4]))
    kp, kd = np.array([10.0, 20.0, 30.0]), 2.0
    pd = world.add_controller(JointPDController(["j2", "j0"], kp=kp[:2], kd=kd, q_des={"j0": 0.5}, v_des=[0.1, 0.0]))
    dt = 0.01
    gforce, impedance = pd.update(dt)
    expected = np.zeros(3)
    expected[2] = 10.0 * (0.0 - 0.3) + 2.0 * 0.1
    expected[0] = 20.0 * (0.5 - 0.1)
    np.testing.assert_allclose(gforce, expected)
    np.testing.assert_allclose(np.diag(impedance), [-(dt * 20.0 + 2.0), 0.0, -(dt * 10.0 + 2.0)])
    world.step(dt)  # applied: Kp (q_des − q(t+dt)) + Kd (v_des − v(t+dt)), q(t+dt) = q + v(t+dt) dt
    v_next = world.v
    applied = world.applied_gforce
    assert applied[2] == pytest.approx(10.0 * (0.0 - (0.3 + v_next[2] * dt)) + 2.0 * (0.1 - v_next[2]))
    assert applied[0] == pytest.approx(20.0 * (0.5 - (0.1 + v_next[0] * dt)) + 2.0 * (0.0 - v_next[0]))
    assert applied[1] == 0.0


def test_pd_converges_to_its_target(three_r_arm):
    world = World(three_r_arm, np.zeros(3))
    world.add_controller(JointPDController(["j0", "j1", "j2"], kp=400.0, kd=60.0, q_des=[0.3, -0.2, 0.1]))
    for _ in range(1500):
        world.step(0.01)
    np.testing.assert_allclose(world.q, [0.3, -0.2, 0.1], atol=1e-6)  # no gravity error: none applied


def test_pd_rejects_bad_parameters(three_r_arm):
    with pytest.raises(DimensionError, match="kp"):
        JointPDController(["j0", "j1"], kp=np.ones(3), kd=1.0)
    with pytest.raises(ConfigError, match="does not drive"):
        JointPDController(["j0"], kp=1.0, kd=1.0, q_des={"j1": 0.0})
    with pytest.raises(NonFiniteError):
        JointPDController(["j0"], kp=float("nan"), kd=1.0)
    with pytest.raises(UnknownNameError):
        World(three_r_arm).add_controller(JointPDController(["elbow"], kp=1.0, kd=1.0))


class Recorded:
    """An update(q, v, t) -> τ controller that records its calls."""

    def __init__(self, tau):
        self.tau, self.calls = tau, []

    def update(self, q, v, t):
        self.calls.append((q.copy(), v.copy(), t))
        return self.tau


def test_torque_controller_applies_s_transpose_tau(icub, rng):
    tau = rng.normal(size=icub.na)
    inner = Recorded(tau)
    world = World(icub, icub.configuration(root=None))
    world.t = 0.25
    adapter = world.add_controller(TorqueController(inner, name="wbc"))
    gforce, impedance = adapter.update(0.01)
    np.testing.assert_allclose(gforce, icub.selection.T @ tau)
    assert np.all(impedance == 0.0)
    np.testing.assert_allclose(adapter.tau, tau)
    q, v, t = inner.calls[-1]
    np.testing.assert_allclose(q, world.q) and np.testing.assert_allclose(v, world.v)
    assert t == 0.25
    world.step(0.01)
    np.testing.assert_allclose(world.controller_gforces["wbc"], icub.selection.T @ tau)


@pytest.mark.parametrize(
    ("tau", "error", "match"),
    [(np.zeros(31), DimensionError, r"shape \(31,\), expected \(32,\)"),
     (np.r_[np.zeros(31), np.nan], NonFiniteError, "non-finite torque")],
)
def test_torque_controller_never_passes_a_bad_torque(icub, tau, error, match):
    world = World(icub)
    adapter = world.add_controller(TorqueController(Recorded(tau), name="wbc"))
    with pytest.raises(error, match=match):
        world.step(0.01)
    assert np.all(adapter.tau == 0.0)  # nothing bad was applied
    assert world.t == 0.0
    with pytest.raises(ConfigError, match="update"):
        TorqueController(object())
