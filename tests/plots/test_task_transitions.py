"""Runs side by side through changes of their task set: importances over torques (Fig. 3.18).

Two 0.3 s runs of the bundled standing iCub through ``wbc run``: weighted, an elbow task's
weight rising from 0 to 1 over 0.1 s from t = 0.1 s; hierarchical, the same task moved
from level 2 to level 0 at t = 0.1 s and a second one switched on at t = 0.2 s.
"""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from tests.plots.conftest import assert_drawn, colour_fraction, png_pixels
from tests.scenarios.conftest import standing_document
from wbc.cli import main
from wbc.exceptions import ConfigError, MissingDataError
from wbc.plots import DPI, RunLog
from wbc.plots.task_transitions import (
    COLUMN_WIDTH,
    HEIGHT,
    plot_task_transitions,
    strategy_of,
    task_levels,
    task_transitions_figure,
)

ELBOW = {"name": "elbow", "type": "joint", "joints": ["l_elbow"], "kp": 10.0,
         "target": {"l_elbow": 0.7}}
WRIST = {"name": "wrist", "type": "joint", "joints": ["l_wrist_pitch"], "kp": 10.0,
         "target": {"l_wrist_pitch": -0.2}}


def _run(folder, strategy: str, tasks: list[dict], events: list[dict]):
    document = standing_document(duration=0.3, tasks=tasks, events=events, expect={})
    document["controller"] = {**document["controller"], "strategy": strategy}
    path = folder / f"{strategy}.yaml"
    path.write_text(yaml.safe_dump(document))
    out = folder / strategy
    assert main(["run", str(path), "--out", str(out), "--quiet", "--no-plots"]) == 0
    return out / "log.h5"


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("task_transitions")
    posture = {"name": "posture", "type": "joint", "kp": 10.0}
    weighted = _run(folder, "weighted", [posture, {**ELBOW, "weight": 0.0}],
                    [{"name": "ramp", "when": {"time": 0.1},
                      "do": [{"weight": "elbow", "value": 1.0, "duration": 0.1}]}])
    hierarchical = _run(folder, "hierarchical",
                        [{**posture, "level": 1}, {**ELBOW, "level": 2},
                         {**WRIST, "level": 0, "active": False}],
                        [{"name": "promote", "when": {"time": 0.1},
                          "do": [{"level": "elbow", "value": 0}]},
                         {"name": "wrist_on", "when": {"time": 0.2}, "do": [{"activate": "wrist"}]}])
    return weighted, hierarchical


def test_the_strategy_is_read_from_the_run_config(logs):
    weighted, hierarchical = logs
    with RunLog(weighted) as log:
        assert strategy_of(log) == "weighted"
    with RunLog(hierarchical) as log:
        assert strategy_of(log) == "hierarchical"


def test_levels_follow_the_level_actions_and_vanish_while_inactive(logs):
    with RunLog(logs[1]) as log:
        levels = task_levels(log)
        timeline = log.timeline
    row = lambda t: int(np.argmin(np.abs(timeline - t)))  # noqa: E731
    assert sorted(levels) == ["elbow", "posture", "wrist"]
    assert np.all(levels["posture"] == 1.0)
    # row i holds the step that started at t_{i-1}: the action at 0.1 s shows from row 0.11
    assert np.all(levels["elbow"][1:row(0.1) + 1] == 2.0)
    assert np.all(levels["elbow"][row(0.11):] == 0.0)
    assert np.all(np.isnan(levels["wrist"][:row(0.2) + 1]))
    assert np.all(levels["wrist"][row(0.21):] == 0.0)


def test_a_log_without_levels_names_the_missing_dataset(edited_log):
    with RunLog(edited_log(lambda file: None)) as log, pytest.raises(MissingDataError,
                                                                     match="level"):
        task_levels(log)


def test_the_figure_has_one_column_per_run_and_shares_the_torque_range(logs, tmp_path):
    opened = [RunLog(path) for path in logs]
    try:
        figure = task_transitions_figure(opened, ["smooth", "strict"])
        grid = np.array(figure.axes[:4]).reshape(2, 2)  # rows: importances, torques
        weights_axes, levels_axes = grid[0]
        assert weights_axes.get_yscale() == "symlog"  # ω from 1e-9 to 1: nine decades
        assert levels_axes.get_ylim()[0] > levels_axes.get_ylim()[1]  # level 0 on top
        assert grid[1, 0].get_ylim() == grid[1, 1].get_ylim()
        assert "hierarchical" in levels_axes.get_title()
    finally:
        for log in opened:
            log.close()
    path = plot_task_transitions(logs, tmp_path / "fig.png", ["smooth", "strict"])
    assert_drawn(path, (2 * COLUMN_WIDTH + 1.2, HEIGHT), DPI)
    assert colour_fraction(png_pixels(path)) > 5e-3


def test_labels_must_match_the_logs(logs):
    with RunLog(logs[0]) as log:
        with pytest.raises(ConfigError, match="one label per log"):
            task_transitions_figure([log], ["a", "b"])
    with pytest.raises(ConfigError, match="at least one run log"):
        task_transitions_figure([])
