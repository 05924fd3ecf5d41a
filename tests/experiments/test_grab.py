"""Grabbing a box (thesis §3.1.3, Figs. 3.8-3.9), through ``wbc run``.

grab: a 0.1 kg box on a table ahead; the hands' task (ω 0 → 0.1 in 0.25 s, Kp = 200)
brings the palms onto two handles; once both are within 5 mm the closures switch on in
the controller and the simulator, and the hands rise 0.15 m in 1.5 s. The transitions
of §3.4.1, the same grasp in a longer sequence, are in ``test_transitions.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.experiments.runs import logged, passed_metrics, row_at

GRAB = "grab"
CLOSURES = ("l_hand_handle1", "l_hand_handle2", "r_hand_handle1", "r_hand_handle2")
LIFT = 0.15  # the hands' rise [m]


def test_the_box_rests_on_the_table_until_the_grasp():
    metrics = passed_metrics(GRAB)
    log = logged(GRAB, "frames/box")
    grasp = row_at(log, metrics["grasp_time"])
    height = log["frames/box"][:, 2]
    assert 1.0 < metrics["grasp_time"] < 2.0  # the reach starts at 0.5 s and takes 1 s
    assert np.ptp(height[:grasp + 1]) < 5e-4  # on its four corner contacts [m]


def test_the_closures_switch_on_together_once_the_hands_are_within_5_mm():
    metrics = passed_metrics(GRAB)
    log = logged(GRAB, *(f"constraints/{c}/active" for c in CLOSURES),
               "control/contacts/l_grasp/closed", "control/contacts/r_grasp/closed")
    grasp = row_at(log, metrics["grasp_time"])
    for key in log:
        if key != "timeline":
            flags = log[key].astype(bool)
            # row i holds the step that started at t_{i-1}: closed from the grasp step on
            assert not flags[:grasp + 1].any() and flags[grasp + 1:].all(), key
    assert metrics["closure_gap_at_grasp"] < 5e-3  # the hand points' gaps when switched on [m]


def test_the_closures_hold_the_box_to_the_hands_within_1_mm():
    assert passed_metrics(GRAB)["closure_violation"] < 1e-3


def test_the_box_is_lifted_more_than_0_1_m_above_the_table():
    metrics = passed_metrics(GRAB)
    assert metrics["box_lift"] > 0.1
    assert metrics["box_rise"] == pytest.approx(LIFT, abs=5e-3)  # as far as the hands rose


def test_the_robot_stays_upright_while_it_grabs_and_lifts():
    # upright: the chest tilted by at most 0.35 rad (it bends 0.25 rad to reach), the root
    # within 1 cm of its height, the CoM over the feet and the ZMP inside their polygon
    metrics = passed_metrics(GRAB)
    assert metrics["chest_tilt"] < 0.35
    assert metrics["root_height_change"] < 0.01
    assert metrics["final_com_margin"] > 0.02
    assert metrics["zmp_inside"] == 1.0


def test_the_grasp_is_the_torque_discontinuity_of_fig_3_9():
    # no transition is managed when the closures appear: the largest per-step torque jump
    # of the run is at the first step with the box in the loop
    metrics = passed_metrics(GRAB)
    assert metrics["max_torque_jump_time"] == pytest.approx(metrics["grasp_time"] + 0.01, abs=1e-6)


