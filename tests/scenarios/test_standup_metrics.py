"""The ``standup`` metric set: its standing height, its seat, and what it refuses."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from tests.scenarios.conftest import CONFIGS, standing_document
from wbc.config import parse_config
from wbc.exceptions import ConfigError
from wbc.model.icub import SOLE_DEPTH
from wbc.scenarios import METRIC_SETS, Experiment


def _standup_document() -> dict:
    return yaml.safe_load(CONFIGS["standup"].read_text())


def test_the_standing_height_is_that_of_the_posture_target_and_leaves_the_model_alone():
    run = Experiment(parse_config(_standup_document()))
    com = run.model.com().copy()
    metrics = METRIC_SETS["standup"](run)
    # straight legs, soles on the floor: the neutral pose's sole depth
    assert metrics.height == pytest.approx(SOLE_DEPTH, abs=1e-6)
    assert run.q0[2] < SOLE_DEPTH - 0.15  # seated: the root is far lower
    np.testing.assert_array_equal(run.model.com(), com)  # the cache is still at q0


def test_the_standing_height_follows_the_standing_posture_target():
    document = _standup_document()
    posture = next(t for t in document["tasks"] if t["name"] == "standing_posture")
    posture["target"].update(l_knee=-0.4, r_knee=-0.4)  # bent knees stand lower
    run = Experiment(parse_config(document))
    assert METRIC_SETS["standup"](run).height < SOLE_DEPTH - 0.005


def test_the_seat_is_every_simulator_contact_off_the_floor():
    run = Experiment(parse_config(_standup_document()))
    metrics = METRIC_SETS["standup"](run)
    assert sorted(c.name for c in metrics.seat) == ["l_gluteal", "r_gluteal"]


def test_a_run_without_a_standing_posture_task_is_refused_by_name():
    document = _standup_document()
    for task in document["tasks"]:
        if task["name"] == "standing_posture":
            task["name"] = "upright"
    document["events"][0]["do"] = [a for a in document["events"][0]["do"]
                                   if a.get("weight") != "standing_posture"]
    run = Experiment(parse_config(document))
    with pytest.raises(ConfigError, match="standing_posture"):
        METRIC_SETS["standup"](run)


def test_a_run_without_a_seat_is_refused():
    run = Experiment(parse_config(standing_document(
        tasks=[{"name": "standing_posture", "type": "joint"}])))
    with pytest.raises(ConfigError, match="seat"):
        METRIC_SETS["standup"](run)
