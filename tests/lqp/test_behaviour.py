"""Behaviours act on the LQP controller before each of its steps (the walking's contacts)."""

from __future__ import annotations

import numpy as np
import pytest

from tests.lqp.conftest import foot_contacts, standing_configuration
from wbc.exceptions import ConfigError
from wbc.lqp import BehaviourController, LQPController
from wbc.model.icub import FOOT_CONTACTS
from wbc.solvers import SolverSettings
from wbc.tasks import JointTask, StepParameters, Walking


class StepCounter:
    """A behaviour that records the controller's step count when it is called."""

    def __init__(self) -> None:
        self.seen: list[tuple[float, int]] = []

    def update(self, t, controller):
        self.seen.append((t, controller.step_count))


def test_behaviours_run_before_the_step_and_switch_its_contacts(fresh_icub):
    model = fresh_icub
    q = standing_configuration(model)
    model.update(q, np.zeros(model.nv))
    walking = Walking(model, 0.01, parameters=StepParameters(initial_double_support=0.5))
    lqp = LQPController(model, [JointTask("posture", weight=1e-2), *walking.tasks], foot_contacts(),
                        settings=SolverSettings(backend="daqp"), dt=0.01)
    counter = StepCounter()
    controller = BehaviourController(lqp, [counter, walking])
    pattern = walking.goto([-0.2, 0.0])
    swing = pattern.phases[1]
    controller.update(q, np.zeros(model.nv), 0.0)
    controller.update(q, np.zeros(model.nv), swing.start)
    assert counter.seen == [(0.0, 0), (swing.start, 1)]
    swing_points = FOOT_CONTACTS[walking.soles[swing.swing]]
    stance_points = FOOT_CONTACTS[walking.soles[swing.stance]]
    assert all(not lqp.contact(name).closed for name in swing_points)
    assert all(lqp.contact(name).closed for name in stance_points)
    assert lqp.solution.success
    wrenches = lqp.solution.wrenches
    assert all(np.allclose(wrenches[name], 0.0, atol=1e-9) for name in swing_points)
    weight = model.total_mass * 9.81
    assert abs(sum(wrenches[name][2] for name in stance_points) / weight - 1.0) < 0.1
    controller.update(q, np.zeros(model.nv), swing.end)  # touch-down: closed again
    assert all(lqp.contact(name).closed for name in swing_points)


def test_behaviour_controller_checks_its_parts(fresh_icub):
    lqp = LQPController(fresh_icub, [JointTask("posture")], settings=SolverSettings(backend="daqp"))
    with pytest.raises(ConfigError, match="LQPController"):
        BehaviourController(object(), [])
    with pytest.raises(ConfigError, match="update"):
        BehaviourController(lqp, [object()])
