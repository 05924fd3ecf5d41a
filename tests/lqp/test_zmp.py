"""The ZMP planned by the controller, from its solution's contact forces."""

from __future__ import annotations

import numpy as np
import pytest

from tests.lqp.conftest import (
    BACKENDS,
    FOOT_POINTS,
    foot_contacts,
    settings,
    standing_configuration,
)
from wbc.exceptions import ConfigError
from wbc.lqp import LQPController, planned_support_polygon, planned_zmp
from wbc.model.icub import FOOT_CONTACTS
from wbc.tasks import JointTask


def _standing_controller(model, backend):
    posture = JointTask("posture", kp=10.0)
    return LQPController(model, [posture], foot_contacts(), settings=settings(backend))


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_still_robot_plans_its_zmp_below_its_centre_of_mass(fresh_icub, backend):
    controller = _standing_controller(fresh_icub, backend)
    q = standing_configuration(fresh_icub)
    controller.update(q, np.zeros(fresh_icub.nv), 0.0)
    assert controller.solution.success
    com = fresh_icub.com()
    # at rest with q̈ ≈ 0 the ZMP is the CoM's projection (the LIPM at c̈ = 0, Eq. 2.43)
    assert np.linalg.norm(planned_zmp(controller) - com[:2]) < 1e-4
    polygon = planned_support_polygon(controller)
    assert polygon.signed_distance(com[:2]) > 0.02
    corners = np.array([fresh_icub.frame_position(name) for name in FOOT_POINTS])
    assert polygon.area == pytest.approx(
        float(np.ptp(corners[:, 0]) * np.ptp(corners[:, 1])), rel=1e-3
    )  # the feet are nearly parallel: the hull is about their bounding rectangle


def test_one_closed_foot_makes_the_support_polygon(fresh_icub):
    controller = _standing_controller(fresh_icub, "daqp")
    for name in FOOT_CONTACTS["r_sole"]:
        controller.open_contact(name)
    fresh_icub.update(standing_configuration(fresh_icub), np.zeros(fresh_icub.nv))
    polygon = planned_support_polygon(controller)
    assert polygon.area == pytest.approx(0.13 * 0.054, rel=1e-3)
    assert polygon.contains(fresh_icub.frame_position("l_sole"), margin=0.02)
    assert not polygon.contains(fresh_icub.frame_position("r_sole"))


def test_no_planned_zmp_before_a_solution_or_without_contacts(fresh_icub):
    controller = _standing_controller(fresh_icub, "daqp")
    with pytest.raises(ConfigError, match="no solved contact forces"):
        planned_zmp(controller)
    for name in FOOT_POINTS:
        controller.open_contact(name)
    with pytest.raises(ConfigError, match="no closed point contact"):
        planned_support_polygon(controller)
