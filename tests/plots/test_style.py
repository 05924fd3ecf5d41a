"""Shared look: figure size and resolution, step series, failed-step intervals, no leak."""

from __future__ import annotations

import gc

import numpy as np

from tests.plots.conftest import colour_fraction, ink_fraction, png_pixels
from wbc.plots import DPI, FIGURE_SIZE, RunLog
from wbc.plots.style import failed_intervals, new_figure, save_figure, step_values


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
