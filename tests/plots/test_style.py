"""Shared look: figure size and resolution, step series, failed-step intervals, no leak."""

from __future__ import annotations

import gc

import numpy as np
import pytest

from tests.plots.conftest import colour_fraction, ink_fraction, png_pixels
from wbc.plots import DPI, FIGURE_SIZE, RunLog
from wbc.exceptions import ConfigError
from wbc.plots.style import (
    column_labels,
    failed_intervals,
    new_figure,
    plot_logs,
    save_figure,
    step_values,
)


def test_step_values_take_row_one_for_row_zero():
    values = np.array([[0.0, np.nan], [2.0, 3.0], [4.0, 5.0]])
    held = step_values(values)
    np.testing.assert_array_equal(held, [[2.0, 3.0], [2.0, 3.0], [4.0, 5.0]])
    assert np.isnan(values[0, 1])  # the input is left alone


def test_failed_intervals_cover_the_failed_steps_merged():
    timeline = np.arange(8) * 0.01
    success = np.array([False, True, False, False, True, True, False, True])  # row 0 is no step
    intervals = failed_intervals(timeline, success)
    np.testing.assert_allclose(intervals, [(0.01, 0.03), (0.05, 0.06)], atol=1e-15)
    assert failed_intervals(timeline, np.ones(8, bool)) == []


def test_saved_figure_is_a_png_of_the_nominal_size_and_is_freed(standing_log, tmp_path):
    from matplotlib.figure import Figure

    gc.collect()  # other tests of this worker process may hold figures of their own
    before = {id(obj) for obj in gc.get_objects() if isinstance(obj, Figure)}
    with RunLog(standing_log) as log:
        figure = new_figure(log, "a line")
        figure.subplots().plot([0.0, 1.0], [0.0, 1.0], lw=3)
        assert figure._suptitle.get_text() == "standing: a line"
        path = save_figure(figure, tmp_path / "sub" / "line.png")
    pixels = png_pixels(path)
    assert pixels.shape[:2] == (round(FIGURE_SIZE[1] * DPI), round(FIGURE_SIZE[0] * DPI))
    assert 0.002 < ink_fraction(pixels) < 0.5
    assert colour_fraction(pixels) > 1e-3  # the blue line
    del figure
    gc.collect()
    assert not {id(obj) for obj in gc.get_objects() if isinstance(obj, Figure)} - before


def test_an_axes_without_data_is_not_taken_for_a_plot(standing_log, tmp_path):
    with RunLog(standing_log) as log:
        figure = new_figure(log, "nothing")
        ax = figure.subplots()
        ax.set_xlabel("time [s]")
        ax.set_ylabel("torque [N·m]")
        path = save_figure(figure, tmp_path / "empty.png")
    pixels = png_pixels(path)
    assert ink_fraction(pixels) > 0.01  # frame, ticks and labels are ink ...
    assert colour_fraction(pixels) == 0.0  # ... but no data line


def test_column_labels_default_to_the_experiments_and_must_match_the_logs(standing_log):
    with RunLog(standing_log) as log:
        assert column_labels([log, log], None, "a figure") == [log.experiment] * 2
        assert column_labels([log], ["mine"], "a figure") == ["mine"]
        with pytest.raises(ConfigError, match="a figure needs one label per log"):
            column_labels([log], ["a", "b"], "a figure")
    with pytest.raises(ConfigError, match="a figure needs at least one run log"):
        column_labels([], None, "a figure")


def test_plot_logs_writes_the_figure_and_closes_the_logs_even_on_an_error(standing_log,
                                                                           tmp_path):
    seen = []

    def draw(logs):
        assert all(log.has("/timeline") for log in logs)  # open while drawn
        seen.extend(logs)
        return new_figure(logs[0], "test")

    path = plot_logs([standing_log, standing_log], tmp_path / "fig.png", draw)
    assert path.is_file() and len(seen) == 2
    assert not any(log.has("/timeline") for log in seen)  # closed: no dataset reads

    def fail(logs):
        seen[:] = logs
        raise ValueError("no figure")

    with pytest.raises(ValueError):
        plot_logs([standing_log], tmp_path / "other.png", fail)
    assert not seen[0].has("/timeline") and not (tmp_path / "other.png").exists()
