"""Wrench tasks: torque and contact-force selection (Eq. 2.30), force PI servo (Eq. 2.42)."""

from __future__ import annotations

import numpy as np
import pytest

from tests.tasks.conftest import PointLayout
from wbc import DimensionError, UnknownNameError
from wbc.tasks import ContactForceTask, ForcePIServo, TorqueTask


def test_torque_task_selects_the_named_torques(icub_state):
    model, q, v = icub_state
    layout = PointLayout(model, ["lf1"])
    task = TorqueTask("torques", ["r_elbow", "l_knee"], target={"r_elbow": 2.0, "l_knee": -3.0})
    matrix, vector = task.terms(model, layout, 0.0)
    columns = layout.torque.start + np.array([model.actuated_index("r_elbow"), model.actuated_index("l_knee")])
    expected = np.zeros((2, layout.size))
    expected[[0, 1], columns] = 1.0
    np.testing.assert_array_equal(matrix, expected)
    np.testing.assert_array_equal(vector, [2.0, -3.0])
    np.testing.assert_array_equal(task.wrench_jacobian(model, layout), model.selection[columns - layout.torque.start])
    with pytest.raises(UnknownNameError, match="r_elbw"):
        TorqueTask("bad", ["r_elbw"]).bind(model)


def test_contact_force_task_selects_the_contact_columns(icub_state):
    model, q, v = icub_state
    layout = PointLayout(model, ["lf1", "rf2"])
    task = ContactForceTask("push", "rf2", components=[2], target=[40.0])
    matrix, vector = task.terms(model, layout, 0.0)
    assert matrix.shape == (1, layout.size)
    assert matrix[0, layout.wrench("rf2").start + 2] == 1.0 and matrix.sum() == 1.0
    np.testing.assert_array_equal(vector, [40.0])
    np.testing.assert_array_equal(task.wrench_jacobian(model, layout), layout.wrench_jacobian("rf2")[[2]])
    with pytest.raises(DimensionError, match="out of range"):
        ContactForceTask("bad", "rf2", components=[3]).bind_layout(layout)


def test_force_pi_servo_integrates_the_wrench_error():
    servo = ForcePIServo(kp=0.5, ki=2.0)
    goal = np.array([10.0, 0.0, 50.0])
    measured = np.array([8.0, 1.0, 45.0])
    first = servo.desired_wrench(goal, measured, t=0.0)
    np.testing.assert_allclose(first, goal + 0.5 * (goal - measured))
    second = servo.desired_wrench(goal, measured, t=0.1)  # ∫ε dt = 0.1 ε
    np.testing.assert_allclose(second, goal + 0.5 * (goal - measured) + 2.0 * 0.1 * (goal - measured))
    servo.reset()
    np.testing.assert_allclose(servo.desired_wrench(goal, goal, t=1.0), goal)


def test_wrench_task_uses_the_measurement_in_its_servo(icub_state):
    model, q, v = icub_state
    layout = PointLayout(model, ["lf1"])
    task = ContactForceTask("press", "lf1", target=[0.0, 0.0, 30.0], servo=ForcePIServo(kp=1.0))
    task.bind_layout(layout)
    task.measure([0.0, 0.0, 20.0])
    _, vector = task.terms(model, layout, 0.0)
    np.testing.assert_allclose(vector, [0.0, 0.0, 40.0])  # 30 + 1·(30 − 20)
    with pytest.raises(DimensionError, match="measured"):
        task.measure([1.0, 2.0])


@pytest.mark.parametrize("joints", [[], ["l_knee", "l_knee"]])
def test_torque_task_joints_must_be_distinct_names(joints):
    from wbc import ConfigError

    with pytest.raises(ConfigError, match="task 'tau': joints"):
        TorqueTask("tau", joints)
