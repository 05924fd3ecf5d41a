"""Weight plot: one line per task with its ω(t), a scale that shows every decade, the events."""

from __future__ import annotations

import numpy as np
import pytest

from tests.plots.conftest import COM_RAMP, TASK_WEIGHTS
from wbc.exceptions import MissingDataError
from wbc.plots import RunLog, weight_scale, weights_figure


def test_scale_is_linear_below_three_decades_and_symlog_beyond():
    assert weight_scale(np.array([0.0, 2e-3, 1.0])) == ("linear", None)  # span 500
    assert weight_scale(np.zeros(4)) == ("linear", None)
    scale, threshold = weight_scale(np.array([[0.0, 1e-5], [0.5, 1.0]]))  # span 1e5
    assert scale == "symlog" and threshold == pytest.approx(1e-5)
    assert weight_scale(np.array([1e-3, 1.0]))[0] == "symlog"  # exactly 1e3: not linear


def test_one_line_per_task_with_its_weight(standing_log):
    with RunLog(standing_log) as log:
        timeline = log.timeline
        figure = weights_figure(log)
    ax = figure.axes[0]
    tasks = [line for line in ax.get_lines() if line.get_label() in TASK_WEIGHTS]
    assert sorted(line.get_label() for line in tasks) == sorted(TASK_WEIGHTS)
    for line in tasks:
        expected = TASK_WEIGHTS[line.get_label()]
        y = line.get_ydata()
        if isinstance(expected, tuple):  # the CoM ramp, Eq. 2.50: log-linear from ω0 to ω1
            start, duration = COM_RAMP
            before, after = timeline[1:] <= start, timeline[1:] >= start + duration + 1e-9
            np.testing.assert_allclose(y[1:][before], expected[0], rtol=1e-12)
            np.testing.assert_allclose(y[1:][after], expected[1], rtol=1e-12)
            assert np.all(np.diff(y) >= 0.0)
        else:
            np.testing.assert_allclose(y, expected, rtol=1e-12)
    # ω_max / ω_min = 1 / 1e-3: the largest span that the linear scale would show, per the thesis
    assert ax.get_yscale() == "symlog"


def test_events_are_dashed_vertical_lines_with_names(standing_log):
    with RunLog(standing_log) as log:
        figure = weights_figure(log)
    ax = figure.axes[0]
    verticals = [line for line in ax.get_lines() if line.get_label() not in TASK_WEIGHTS]
    assert len(verticals) == 1 and verticals[0].get_linestyle() == "--"
    np.testing.assert_allclose(verticals[0].get_xdata(), [COM_RAMP[0]] * 2)
    assert [text.get_text() for text in ax.texts] == ["balance"]


def test_linear_scale_from_zero_when_weights_are_close(edited_log):
    def compress(file):  # ω of every task in [0.01, 1]: span 100
        for task in file["control/tasks"]:
            weight = file[f"control/tasks/{task}/weight"]
            weight[...] = np.clip(weight[()], 0.01, None)

    with RunLog(edited_log(compress)) as log:
        ax = weights_figure(log).axes[0]
    assert ax.get_yscale() == "linear" and ax.get_ylim()[0] == 0.0


def test_no_task_weights_name_the_dataset(edited_log):
    with RunLog(edited_log(lambda file: file.__delitem__("control/tasks"))) as log:
        with pytest.raises(MissingDataError, match="/control/tasks/<task>/weight"):
            weights_figure(log)
