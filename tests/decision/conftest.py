"""A standing iCub before a table with a box it can grab, built once (not run)."""

from __future__ import annotations

import pytest

from tests.scenarios.conftest import CONFIGS
from wbc.scenarios import Experiment


@pytest.fixture
def box_scene() -> Experiment:
    """decision_move_heavy at its initial state: 2.5 kg box on the table, closures open."""
    return Experiment.from_file(CONFIGS["decision_move_heavy"])


@pytest.fixture
def door_scene() -> Experiment:
    """decision_door at its initial state: the door closed, the knob ahead on the left."""
    return Experiment.from_file(CONFIGS["decision_door"])
