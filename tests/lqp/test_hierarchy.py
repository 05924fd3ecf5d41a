"""Hierarchical against weighted strategy (acceptance 3).

Level 0: the right hand's position, feasible on the standing iCub; level 1: a posture
asking for something else. The level-0 error must not depend on level 1 at all, and
the weighted strategy with weights 1 and 1e-6 must come close to it.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.lqp.conftest import BACKENDS, foot_contacts, settings, standing_configuration
from wbc.lqp import LQPController
from wbc.tasks import FrameTask, JointTask

#: clarabel stops at "AlmostSolved" below 1e-8 on the degenerate level 0 (3 rows over 94 variables).
TOLERANCE = {"clarabel": 1e-8}


def _level_zero_error(model, q, v, backend, strategy, posture_goal, posture_weight=1.0):
    hand_goal = model.frame_position("r_hand_palm") + np.array([-0.05, 0.03, 0.04])
    hand = FrameTask("hand", "r_hand_palm", components="position", target=hand_goal, kp=20.0,
                     level=0, weight=1.0)
    posture = JointTask("posture", kp=10.0, target=posture_goal, level=1, weight=posture_weight)
    controller = LQPController(model, [hand, posture], foot_contacts(), strategy=strategy,
                               settings=settings(backend, TOLERANCE.get(backend)))
    controller.update(q, v, 0.0)
    assert controller.solution.success, controller.solution.status
    matrix, vector = hand.terms(model, controller.layout, 0.0)
    x = np.concatenate((controller.solution.acceleration,
                        *controller.solution.wrenches.values(), controller.solution.torque))
    return matrix @ x - vector


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_feasible_level_zero_task_ignores_level_one(icub, backend):
    q = standing_configuration(icub)
    v = np.zeros(icub.nv)
    icub.update(q, v)
    goals = [standing_configuration(icub, joints)[7:] for joints in (
        {"r_elbow": 1.2, "r_shoulder_pitch": -0.8},
        {"r_elbow": 0.2, "r_shoulder_pitch": 0.3, "torso_yaw": 0.4},
    )]
    errors = [_level_zero_error(icub, q, v, backend, "hierarchical", goal) for goal in goals]
    assert np.max(np.abs(errors[0] - errors[1])) < 1e-8
    assert np.max(np.abs(errors[0])) < 1e-6  # feasible: achieved
    weighted = _level_zero_error(icub, q, v, backend, "weighted", goals[0], posture_weight=1e-6)
    assert np.max(np.abs(weighted - errors[0])) < 1e-3
    # without the hierarchy, an equal weight does disturb the hand
    disturbed = _level_zero_error(icub, q, v, backend, "weighted", goals[0], posture_weight=1.0)
    assert np.max(np.abs(disturbed - errors[0])) > 1e-2
