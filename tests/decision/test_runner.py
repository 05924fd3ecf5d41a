"""The decision engine inside a run: percepts measured, weights set each step, logged."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest
import yaml

from tests.scenarios.conftest import standing_document
from wbc.cli import main
from wbc.exceptions import ConfigError
from wbc.scenarios import Experiment

RULES = {
    "threshold": 0.5,
    "percepts": {"isStanding": "LIN(0.8, dKnees, 0.2)", "isSitting": "LIN(1.2, dKnees, 2.4)",
                 "isWellBalanced": "ABOVE(dCapture, 0.01)"},
    "goals": [
        {"name": "to_keep_balance", "action": "balance", "adequacy": 1,
         "opportunity": "NOT isSitting"},
        {"name": "to_stand", "action": "stand", "adequacy": "1", "opportunity": "isStanding"},
        {"name": "to_sit", "action": "sit", "adequacy": "Tired", "opportunity": "isSitting"},
    ],
    "actions": {
        "balance": {"kind": "balance", "tasks": {"com": 1.0}, "options": {"com_task": "com"}},
        "stand": {"kind": "stand", "tasks": {"posture": 1.0e-2}},
        "sit": {"kind": "sit", "tasks": {"arm": 0.5}},
    },
}


def write(tmp_path, rules=RULES, **changes):
    (tmp_path / "rules.yaml").write_text(yaml.safe_dump(rules))
    document = standing_document(duration=0.5, expect={}, **changes)
    document["tasks"] = [
        {"name": "posture", "type": "joint", "kp": 10.0, "weight": 0.0},
        {"name": "com", "type": "com", "components": ["x", "y"], "kp": 10.0, "weight": 0.0},
        {"name": "arm", "type": "joint", "joints": ["l_elbow"], "kp": 10.0, "weight": 0.0},
    ]
    document["decision"] = {"rules": "rules.yaml", "mission": {"Tired": 0.0}}
    document["outputs"] = {"metrics": ["decision"]}
    path = tmp_path / "decide.yaml"
    path.write_text(yaml.safe_dump(document))
    return path


def test_the_engine_weights_the_tasks_of_a_standing_robot(tmp_path):
    path = write(tmp_path)
    out = tmp_path / "run"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert (out / "plots" / "decision.png").stat().st_size > 10_000
    assert metrics["action_sequence"] == ["balance", "stand"]  # sit is never wanted
    assert metrics["peak_interests"]["sit"] == 0.0
    with h5py.File(out / "log.h5") as log:
        standing = log["decision/percepts/isStanding"][1:]
        assert np.all(standing == 1.0)  # the standing robot's knees are straight
        # ω = β δ* (Eq. 4.2): the posture gets 1e-2 · 1, the CoM 1 · 1, the arm 0.5 · 0
        np.testing.assert_allclose(log["control/tasks/posture/weight"][1:], 1e-2)
        np.testing.assert_allclose(log["control/tasks/com/weight"][1:], 1.0)
        np.testing.assert_allclose(log["control/tasks/arm/weight"][1:], 0.0)
        np.testing.assert_allclose(log["decision/balance/interest"][1:], 1.0)
        assert log["q"][-1, 2] == pytest.approx(log["q"][0, 2], abs=5e-3)


def test_rules_with_unknown_percepts_or_tasks_fail_before_the_run(tmp_path):
    bad = json.loads(json.dumps(RULES))
    bad["goals"][1]["opportunity"] = "isStnding"
    with pytest.raises(ConfigError, match="goals.to_stand.opportunity: unknown percept 'isStnding'"):
        Experiment.from_file(write(tmp_path, bad))
    bad = json.loads(json.dumps(RULES))
    bad["actions"]["stand"]["tasks"] = {"postur": 1.0}
    with pytest.raises(ConfigError, match="unknown task 'postur'"):
        Experiment.from_file(write(tmp_path, bad))
    bad = json.loads(json.dumps(RULES))
    bad["actions"]["stand"]["kind"] = "fly"
    with pytest.raises(ConfigError, match="actions.stand.kind"):
        Experiment.from_file(write(tmp_path, bad))
