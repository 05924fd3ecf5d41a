"""Events: triggers on the state and actions on the controller and the simulator (§2.3.6).

Runs the bundled standing iCub for a fraction of a second with events added, and reads
what happened in the run log (times, task weights, contact states) and metrics.json.
"""

from __future__ import annotations

import functools
import json
import math

import h5py
import numpy as np
import pytest
import yaml

from tests.scenarios.conftest import standing_document
from wbc.cli import main
from wbc.model import RobotModel
from wbc.scenarios.control import TRANSITION_ZERO
from wbc.tasks import WeightSchedule

FEET = ["lf1", "lf2", "lf3", "lf4", "rf1", "rf2", "rf3", "rf4"]


def run_events(tmp_path, events, duration=0.4, tasks=None):
    """Run the standing experiment with ``events``; (log arrays, fired events by name)."""
    document = standing_document(duration=duration, events=events, expect={})
    if tasks is not None:
        document["tasks"] = tasks
    path = tmp_path / "events.yaml"
    path.write_text(yaml.safe_dump(document))
    out = tmp_path / "run"
    assert main(["run", str(path), "--out", str(out), "--quiet", "--no-plots"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    with h5py.File(out / "log.h5") as file:
        log = {key: file[key][()] for key in _datasets(file)}
        log["events"] = json.loads(file["events"].attrs["log"])
    return log, {e["event"]: e for e in metrics["events"]}


def _datasets(file):
    keys = []
    file.visititems(lambda key, node: keys.append(key) if isinstance(node, h5py.Dataset) else None)
    return keys


def row(log, t):
    return int(np.argmin(np.abs(log["timeline"] - t)))


def test_a_weight_transition_follows_the_logarithmic_law(tmp_path):
    events = [{"name": "soften", "when": {"time": 0.1},
               "do": [{"weight": "posture", "value": 0.01, "duration": 0.2}]}]
    log, fired = run_events(tmp_path, events)
    assert fired["soften"]["t"] == pytest.approx(0.1)
    # a control step at t (row of t + dt) uses ω(t) of Eq. 2.50 between (0.1, 1) and (0.3, 0.01)
    expected = WeightSchedule.transition(1.0, 0.01, 0.1, 0.2)
    times = log["timeline"][1:] - 0.01
    weights = log["control/tasks/posture/weight"][1:]
    np.testing.assert_allclose(weights, [expected(t) for t in times], rtol=1e-12)
    middle = row(log, 0.21)  # the step at t = 0.2, half-way: the geometric mean
    assert weights[middle - 1] == pytest.approx(math.sqrt(1.0 * 0.01), rel=1e-9)


def test_chained_events_express_a_release_sequence(tmp_path):
    # as the thesis's stand-up (§3.1.1): once the CoM is over the feet, raise a flag; the
    # flag opens two contacts in the controller only; 0.1 s after that, in the simulator too
    events = [
        {"name": "over_feet", "when": {"com_inside": FEET, "margin": 0.01},
         "do": [{"set_flag": "ready", "delay": 0.1}]},
        {"name": "release_controller", "when": {"flag": "ready"},
         "do": [{"open": ["lf1", "rf1"], "where": "controller"}]},
        {"name": "release_world", "when": {"time": 0.0}, "after": "release_controller",
         "delay": 0.1, "do": [{"open": ["lf1", "rf1"], "where": "simulator"}]},
    ]
    log, fired = run_events(tmp_path, events)
    assert fired["over_feet"]["t"] == pytest.approx(0.0)
    assert fired["release_controller"]["t"] == pytest.approx(0.1)
    assert fired["release_world"]["t"] == pytest.approx(0.2)
    closed = log["control/contacts/lf1/closed"]
    assert closed[row(log, 0.1)] and not closed[row(log, 0.11)]
    assert log["control/contacts/lf2/closed"].all()
    active = log["constraints/lf1/active"]
    assert active[row(log, 0.2)] and not active[row(log, 0.21):].any()
    # opened in the controller only, the point still bears load in the simulator
    force = log["constraints/lf1/force"][:, 2]
    assert force[row(log, 0.15)] > 1.0 and np.all(force[row(log, 0.21):] == 0.0)
    assert np.max(log["q"][0, 2] - log["q"][:, 2]) < 5e-3  # still standing on six points


def test_task_error_contact_force_and_distance_triggers(tmp_path):
    events = [
        {"name": "bend_elbow", "when": {"time": 0.05},
         "do": [{"goal": "posture", "target": {"l_elbow": 0.8}}]},
        {"name": "elbow_there", "after": "bend_elbow", "when": {"task_error": "posture", "below": 0.1},
         "do": [{"set_flag": "bent"}]},
        {"name": "lift_toe", "when": {"time": 0.1}, "do": [{"open": ["lf1"]}]},
        {"name": "toe_unloaded", "when": {"contact_force": ["lf1"], "below": 0.5},
         "after": "lift_toe", "do": [{"set_flag": "unloaded"}]},
        {"name": "hands_apart", "when": {"distance": ["l_hand_palm", "r_hand_palm"], "below": 10.0},
         "do": [{"set_flag": "apart"}]},
        {"name": "hands_touch", "when": {"distance": ["l_hand_palm", "r_hand_palm"], "below": 1e-3},
         "do": [{"set_flag": "touch"}]},
    ]
    log, fired = run_events(tmp_path, events, duration=1.0)
    error = log["control/tasks/posture/error"]
    t_goal = fired["bend_elbow"]["t"]
    assert error[row(log, t_goal) + 1] == pytest.approx(0.3, abs=0.01)  # the new goal, 0.3 rad away
    t_there = fired["elbow_there"]["t"]
    assert t_there > t_goal + 0.1
    # the trigger saw the error of the state at t_there (row of t_there), below its threshold
    assert error[row(log, t_there)] < 0.1 < error[row(log, t_there) - 1]
    assert fired["toe_unloaded"]["t"] == pytest.approx(0.1)  # opened in both: no force at once
    assert fired["hands_apart"]["t"] == 0.0 and "hands_touch" not in fired


def test_tasks_are_deactivated_and_activated_by_events(tmp_path):
    tasks = [{"name": "posture", "type": "joint", "kp": 10.0},
             {"name": "arm", "type": "joint", "joints": ["l_elbow"], "kp": 100.0, "active": False,
              "target": {"l_elbow": 0.7}}]
    events = [{"name": "switch", "when": {"time": 0.1},
               "do": [{"activate": "arm"}, {"weight": "posture", "value": 0.0}]},
              {"name": "back", "when": {"time": 0.3}, "do": [{"deactivate": "arm"},
                                                            {"weight": "posture", "value": 1.0}]}]
    log, fired = run_events(tmp_path, events, tasks=tasks)
    arm = log["control/tasks/arm/active"]
    assert not arm[row(log, 0.1)] and arm[row(log, 0.11)] and arm[row(log, 0.3)]
    assert not arm[row(log, 0.31)]
    assert log["control/tasks/arm/weight"][row(log, 0.1)] == 0.0
    assert log["control/tasks/posture/weight"][row(log, 0.2)] == 0.0
    elbow = log["q"][:, RobotModel.icub().q_slice("l_elbow").start]
    # the elbow (0.5 rad at the start) moved towards the arm task's 0.7 while it was active
    assert elbow[row(log, 0.3)] - elbow[row(log, 0.1)] > 0.08  # 0.12 for a PD of 10 rad/s
    assert fired["switch"]["actions"] == ["activate arm", "weight posture → 0 in 0 s"]


def test_a_transition_from_zero_starts_from_a_negligible_weight(tmp_path):
    tasks = [{"name": "posture", "type": "joint", "kp": 10.0},
             {"name": "arm", "type": "joint", "joints": ["l_elbow"], "kp": 10.0, "weight": 0.0}]
    events = [{"name": "ramp", "when": {"time": 0.1},
               "do": [{"weight": "arm", "value": 1.0, "duration": 0.2}]}]
    log, _ = run_events(tmp_path, events, tasks=tasks)
    weight = log["control/tasks/arm/weight"]
    assert weight[row(log, 0.1)] == 0.0
    assert weight[row(log, 0.11)] == pytest.approx(TRANSITION_ZERO, rel=1e-9)
    assert weight[row(log, 0.31)] == pytest.approx(1.0)
    assert np.all(np.diff(weight[row(log, 0.11):]) >= 0.0)


def test_a_level_action_moves_a_task_between_priorities(tmp_path):
    # hierarchical strategy (Algorithm 5): an elbow task below a posture of every joint has
    # no freedom left; moved above it, it bends the elbow towards its 0.9 rad
    tasks = [{"name": "posture", "type": "joint", "kp": 10.0, "level": 0},
             {"name": "arm", "type": "joint", "joints": ["l_elbow"], "kp": 100.0, "level": 1,
              "target": {"l_elbow": 0.9}}]
    events = [{"name": "promote", "when": {"time": 0.1},
               "do": [{"level": "arm", "value": 0}, {"level": "posture", "value": 1}]}]
    document = standing_document(duration=0.3, events=events, expect={}, tasks=tasks)
    document["controller"] = {**document["controller"], "strategy": "hierarchical"}
    path = tmp_path / "levels.yaml"
    path.write_text(yaml.safe_dump(document))
    out = tmp_path / "run"
    assert main(["run", str(path), "--out", str(out), "--quiet", "--no-plots"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    with h5py.File(out / "log.h5") as file:
        log = {"timeline": file["timeline"][()], "q": file["q"][()],
               "arm": file["control/tasks/arm/level"][()],
               "posture": file["control/tasks/posture/level"][()]}
    assert metrics["qp_failures"] == 0
    assert log["arm"][row(log, 0.1)] == 1 and np.all(log["arm"][row(log, 0.11):] == 0)
    assert log["posture"][row(log, 0.1)] == 0 and np.all(log["posture"][row(log, 0.11):] == 1)
    elbow = log["q"][:, RobotModel.icub().q_slice("l_elbow").start]
    assert abs(elbow[row(log, 0.1)] - elbow[0]) < 1e-3  # held by the posture above it
    assert elbow[row(log, 0.3)] - elbow[row(log, 0.1)] > 0.1  # 0.4 rad to go at Kp = 100
    assert metrics["events"][0]["actions"] == ["level arm → 0", "level posture → 1"]


@functools.cache
def _standing_text() -> str:
    return yaml.safe_dump(standing_document(duration=1.0))


def test_a_run_is_deterministic(tmp_path):
    path = tmp_path / "standing.yaml"
    path.write_text(_standing_text())
    logs = []
    for attempt in range(2):
        out = tmp_path / f"run{attempt}"
        assert main(["run", str(path), "--out", str(out), "--quiet", "--no-plots"]) == 0
        with h5py.File(out / "log.h5") as file:
            logs.append((file["q"][()], file["control/tau"][()]))
    assert logs[0][0].shape[0] == 101
    assert np.array_equal(logs[0][0], logs[1][0])  # bitwise, 100 steps
    assert np.array_equal(logs[0][1], logs[1][1])
