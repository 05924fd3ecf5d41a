"""Distance plot: non-floor pairs and /distances series, the d = 0 line, floor pairs recognised."""

from __future__ import annotations

import numpy as np
import pytest

from tests.plots.conftest import OBSTACLE_AHEAD, OBSTACLE_RADIUS
from wbc.exceptions import MissingDataError
from wbc.plots import RunLog, distances_figure, is_floor_contact


def test_floor_contacts_are_recognised_from_the_geometry(standing_log):
    with RunLog(standing_log) as log:
        assert all(is_floor_contact(log, f"{side}f{i}") for side in "lr" for i in range(1, 5))
        assert not is_floor_contact(log, "hand_obstacle")


def test_a_lowered_floor_no_longer_matches(edited_log):
    """The test is geometric: with the plane 1 cm lower, no point's height equals its distance."""
    def lower(file):
        file["shapes/floor"].attrs["offset"] = -0.01

    with RunLog(edited_log(lower)) as log:
        assert not is_floor_contact(log, "lf1")


def test_hand_obstacle_distance_is_drawn_from_the_step_start(standing_log):
    with RunLog(standing_log) as log:
        timeline = log.timeline
        distance = log.series("/constraints/hand_obstacle/distance")
        figure = distances_figure(log)
    ax = figure.axes[0]
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert sorted(lines) == ["contact (d = 0)", "hand_obstacle"]
    np.testing.assert_array_equal(lines["hand_obstacle"].get_xdata(), timeline[:-1])
    np.testing.assert_array_equal(lines["hand_obstacle"].get_ydata(), distance[1:])
    # at t = 0 the palm is OBSTACLE_AHEAD from the sphere's centre: d = 0.12 − 0.04 m
    assert lines["hand_obstacle"].get_ydata()[0] == pytest.approx(OBSTACLE_AHEAD - OBSTACLE_RADIUS,
                                                                  abs=1e-12)
    np.testing.assert_array_equal(lines["contact (d = 0)"].get_ydata(), [0.0, 0.0])
    assert ax.get_ylabel() == "signed distance [m]"


def test_distances_group_series_are_drawn(edited_log):
    def add(file):
        file.create_dataset("distances/hand_table", data=np.linspace(0.1, -0.01, 31))

    with RunLog(edited_log(add)) as log:
        lines = {line.get_label(): line for line in distances_figure(log).axes[0].get_lines()}
    np.testing.assert_array_equal(lines["hand_table"].get_ydata(), np.linspace(0.1, -0.01, 31))
    assert "hand_obstacle" in lines


def test_only_floor_contacts_name_the_missing_dataset(edited_log):
    with RunLog(edited_log(lambda file: file.__delitem__("constraints/hand_obstacle"))) as log:
        with pytest.raises(MissingDataError, match="/distances/<name>"):
            distances_figure(log)
