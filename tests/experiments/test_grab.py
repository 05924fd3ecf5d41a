"""Grabbing a box (thesis §3.1.3, Figs. 3.8-3.9) and transitions in the task set (§3.4.1,
Figs. 3.17-3.18), through ``wbc run``.

grab: a 0.1 kg box on a table ahead; the hands' task (ω 0 → 0.1 in 0.25 s, Kp = 200)
brings the palms onto two handles; once both are within 5 mm the closures switch on in
the controller and the simulator, and the hands rise 0.15 m in 1.5 s.

transitions_weighted: the box on the left is grabbed, carried to the chest, put on the
right and released, every importance moving over 0.5 s (Eq. 2.50). Its hierarchical twin
(``benchmarks/configs/transitions_hierarchical.yaml``, run with the comparison figure by
``benchmarks/task_transitions.py``) is not bundled: under the hierarchical strategy the
reach fails from t = 1.03 s (see the config).
"""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from tests.plots.conftest import assert_drawn
from tests.scenarios.conftest import run_bundled
from wbc.plots import DPI
from wbc.plots.task_transitions import COLUMN_WIDTH, HEIGHT, plot_task_transitions
from wbc.scenarios.control import TRANSITION_ZERO

GRAB, WEIGHTED = "grab", "transitions_weighted"
CLOSURES = ("l_hand_handle1", "l_hand_handle2", "r_hand_handle1", "r_hand_handle2")
LIFT = 0.15  # the hands' rise [m]
CHEST = np.array([-0.21, 0.0, 0.56])  # the box's goal at the chest [m]


def _metrics(name: str) -> dict:
    code, metrics, _ = run_bundled(name)
    assert code == 0, metrics["expect"]
    assert metrics["qp_failures"] == 0 and metrics["error"] is None
    return metrics


def _log(name: str, *datasets: str) -> dict[str, np.ndarray]:
    _, _, out = run_bundled(name)
    with h5py.File(out / "log.h5", "r") as file:
        return {key: file[key][()] for key in ("timeline", *datasets)}


def _row(log: dict, t: float) -> int:
    return int(np.argmin(np.abs(log["timeline"] - t)))


def test_the_box_rests_on_the_table_until_the_grasp():
    metrics = _metrics(GRAB)
    log = _log(GRAB, "frames/box")
    grasp = _row(log, metrics["grasp_time"])
    height = log["frames/box"][:, 2]
    assert 1.0 < metrics["grasp_time"] < 2.0  # the reach starts at 0.5 s and takes 1 s
    assert np.ptp(height[:grasp + 1]) < 5e-4  # on its four corner contacts [m]


def test_the_closures_switch_on_together_once_the_hands_are_within_5_mm():
    metrics = _metrics(GRAB)
    log = _log(GRAB, *(f"constraints/{c}/active" for c in CLOSURES),
               "control/contacts/l_grasp/closed", "control/contacts/r_grasp/closed")
    grasp = _row(log, metrics["grasp_time"])
    for key in log:
        if key != "timeline":
            flags = log[key].astype(bool)
            # row i holds the step that started at t_{i-1}: closed from the grasp step on
            assert not flags[:grasp + 1].any() and flags[grasp + 1:].all(), key
    assert metrics["closure_gap_at_grasp"] < 5e-3  # the hand points' gaps when switched on [m]


def test_the_closures_hold_the_box_to_the_hands_within_1_mm():
    assert _metrics(GRAB)["closure_violation"] < 1e-3
    assert _metrics(WEIGHTED)["closure_violation"] < 1e-3


def test_the_box_is_lifted_more_than_0_1_m_above_the_table():
    metrics = _metrics(GRAB)
    assert metrics["box_lift"] > 0.1
    assert metrics["box_rise"] == pytest.approx(LIFT, abs=5e-3)  # as far as the hands rose


def test_the_robot_stays_upright_while_it_grabs_and_lifts():
    # upright: the chest tilted by at most 0.35 rad (it bends 0.25 rad to reach), the root
    # within 1 cm of its height, the CoM over the feet and the ZMP inside their polygon
    metrics = _metrics(GRAB)
    assert metrics["chest_tilt"] < 0.35
    assert metrics["root_height_change"] < 0.01
    assert metrics["final_com_margin"] > 0.02
    assert metrics["zmp_inside"] == 1.0


def test_the_grasp_is_the_torque_discontinuity_of_fig_3_9():
    # no transition is managed when the closures appear: the largest per-step torque jump
    # of the run is at the first step with the box in the loop
    metrics = _metrics(GRAB)
    assert metrics["max_torque_jump_time"] == pytest.approx(metrics["grasp_time"] + 0.01, abs=1e-6)


def test_the_box_is_carried_to_the_chest_and_put_within_2_cm_of_its_place():
    metrics = _metrics(WEIGHTED)
    log = _log(WEIGHTED, "frames/box")
    events = {e["event"]: e["t"] for e in metrics["events"]}
    assert list(events) == ["bend", "left_on_handle", "grasp", "hold", "straighten", "drop",
                            "release", "open", "idle"]
    at_chest = log["frames/box"][_row(log, events["drop"]), :3]
    assert np.linalg.norm(at_chest - CHEST) < 0.01
    assert metrics["box_target_error"] < 0.02
    assert metrics["box_final_speed"] < 0.01  # at rest
    assert abs(metrics["box_lift"]) < 2e-3  # on the table's top face


def test_the_weights_move_by_the_logarithmic_law_over_half_a_second():
    log = _log(WEIGHTED, *(f"control/tasks/{t}/weight" for t in
                           ("spine", "l_hand", "r_hand", "box", "pelvis", "com", "standing_posture")))
    steepest = np.log(0.1 / TRANSITION_ZERO) / 50  # eight decades in 50 steps: ln ω per step
    changes = 0
    for key, weight in log.items():
        if key == "timeline" or not np.any(weight[1:] > 0.0):
            continue
        logs = np.log(np.maximum(weight[1:], TRANSITION_ZERO))  # a zero weight is ω = 1e-9
        moving = np.flatnonzero(np.abs(np.diff(logs)) > 1e-12)
        assert np.abs(np.diff(logs)).max() <= steepest + 1e-9, key
        changes += moving.size
    # fifteen transitions (hands 2 × 4, spine 4, box 3) of 50 steps each, none at once
    assert changes == 15 * 50


def test_the_weighted_transitions_keep_the_torques_continuous(tmp_path):
    metrics = _metrics(WEIGHTED)
    assert metrics["max_torque_jump"] < 1.5  # [N·m] per 10 ms step, over torques up to 8 N·m
    assert metrics["zmp_inside"] == 1.0 and metrics["root_height_change"] < 0.005
    _, _, out = run_bundled(WEIGHTED)
    figure = plot_task_transitions([out / "log.h5"], out / "plots" / "fig_3_18.png",
                                   ["weighted"], "Fig. 3.18: transitions in the task set")
    assert_drawn(figure, (COLUMN_WIDTH + 1.2, HEIGHT), DPI)
