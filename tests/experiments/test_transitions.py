"""Transitions in the task set (thesis §3.4.1, Figs. 3.17-3.18), through ``wbc run``.

The iCub grabs the 0.1 kg box on its left, carries it to the chest, puts it on its right,
releases it and becomes idle. transitions_weighted moves every importance over 0.5 s
(Eq. 2.50); transitions_hierarchical runs the same sequence with the thesis's priority
levels, each change at once.
"""

from __future__ import annotations

import numpy as np

from tests.experiments.runs import logged, passed_metrics, row_at
from tests.plots.conftest import assert_drawn
from tests.scenarios.conftest import run_bundled
from wbc.plots import DPI
from wbc.plots.task_transitions import COLUMN_WIDTH, HEIGHT, plot_task_transitions
from wbc.scenarios.control import TRANSITION_ZERO

WEIGHTED, HIERARCHICAL = "transitions_weighted", "transitions_hierarchical"
CHEST = np.array([-0.21, 0.0, 0.56])  # the box's goal at the chest [m]
SEQUENCE = ["bend", "left_on_handle", "grasp", "hold", "straighten", "drop", "release"]


def _assert_box_carried_and_placed(name: str, events_after_release: list[str]) -> None:
    metrics = passed_metrics(name)
    log = logged(name, "frames/box")
    events = {e["event"]: e["t"] for e in metrics["events"]}
    assert list(events) == SEQUENCE + events_after_release
    at_chest = log["frames/box"][row_at(log, events["drop"]), :3]
    assert np.linalg.norm(at_chest - CHEST) < 0.01
    assert metrics["box_target_error"] < 0.02
    assert metrics["box_final_speed"] < 0.01  # at rest
    assert abs(metrics["box_lift"]) < 2e-3  # on the table's top face
    assert metrics["closure_violation"] < 1e-3
    assert metrics["zmp_inside"] == 1.0 and metrics["root_height_change"] < 0.005


def test_the_weighted_run_carries_the_box_and_puts_it_within_2_cm_of_its_place():
    _assert_box_carried_and_placed(WEIGHTED, ["let_go", "open", "idle"])


def test_the_hierarchical_run_carries_the_box_and_puts_it_within_2_cm_of_its_place():
    _assert_box_carried_and_placed(HIERARCHICAL, ["open", "idle"])


def test_the_weights_move_by_the_logarithmic_law_over_half_a_second():
    log = logged(WEIGHTED, *(f"control/tasks/{t}/weight" for t in
                             ("spine", "l_hand", "r_hand", "box", "pelvis", "com",
                              "standing_posture")))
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


def test_the_levels_change_at_once_at_the_events():
    metrics = passed_metrics(HIERARCHICAL)
    events = {e["event"]: e["t"] for e in metrics["events"]}
    log = logged(HIERARCHICAL, "control/tasks/spine/level", "control/tasks/box/level",
                 "control/tasks/box/active", "control/tasks/l_hand/active")
    t = log["timeline"]

    def changes(key):  # (time of the step, value from then on)
        values = log[key].astype(int)
        steps = np.flatnonzero(np.diff(values)) + 1
        return [(round(float(t[i]), 2), int(values[i])) for i in steps]

    # row i holds the step that started at t_{i-1}: a change at an event shows at t + dt
    at = {name: round(time + 0.01, 2) for name, time in events.items()}
    assert changes("control/tasks/spine/level") == [
        (at["bend"], 3), (at["straighten"], 1), (at["drop"], 3), (at["idle"], 1)]
    assert changes("control/tasks/box/level") == [(at["drop"], 1)]
    assert changes("control/tasks/box/active") == [(at["hold"], 1), (at["release"], 0)]
    assert changes("control/tasks/l_hand/active") == [
        (at["bend"], 1), (at["straighten"], 0), (at["release"], 1), (at["idle"], 0)]


def test_the_weighted_transitions_keep_the_torques_continuous():
    metrics = passed_metrics(WEIGHTED)
    # the largest per-step jump is where the closures switch on, abrupt in both runs
    assert metrics["max_torque_jump"] < 0.6  # [N·m] per 10 ms step, over torques up to 8 N·m
    grasp = metrics["grasp_time"]
    assert grasp < metrics["max_torque_jump_time"] <= grasp + 0.05


def test_the_weighted_run_jumps_at_most_a_third_of_the_hierarchical_run(tmp_path):
    weighted, hierarchical = passed_metrics(WEIGHTED), passed_metrics(HIERARCHICAL)
    assert weighted["max_torque_jump"] <= hierarchical["max_torque_jump"] / 3.0
    logs = [run_bundled(name)[2] / "log.h5" for name in (WEIGHTED, HIERARCHICAL)]
    figure = plot_task_transitions(logs, tmp_path / "fig_3_18.png", ["weighted", "hierarchical"],
                                   "Fig. 3.18: transitions in the task set")
    assert_drawn(figure, (2 * COLUMN_WIDTH + 1.2, HEIGHT), DPI)
