"""The comparison of runs through a contact-set change: jumps, seat, release, bound, figure."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tests.plots.conftest import assert_drawn
from wbc.exceptions import ConfigError
from wbc.plots import DPI, RunLog
from wbc.plots.transition_comparison import (
    COLUMN_WIDTH,
    HEIGHT,
    plot_transition_comparison,
    rate_bound,
    release_time,
    seat_contacts,
    torque_jumps,
    transition_comparison_figure,
)


def test_torque_jumps_are_the_largest_change_between_two_commands(standing_log):
    with RunLog(standing_log) as log:
        tau = log.series("/control/tau")
        jumps = torque_jumps(log)
    assert np.isnan(jumps[:2]).all()  # row 0: no command, row 1: no previous one
    k = 5
    assert jumps[k] == pytest.approx(np.abs(tau[k] - tau[k - 1]).max(), abs=0.0)
    assert np.all(jumps[2:] >= 0.0)


def test_the_seat_is_every_contact_off_the_floor(standing_log):
    with RunLog(standing_log) as log:
        assert seat_contacts(log) == ["hand_obstacle"]
        # the controller has no such contact: nothing is released
        assert release_time(log, seat_contacts(log)) is None


def test_the_release_is_the_first_step_with_the_contacts_open(edited_log):
    def open_lf1_from_row_10(file):
        closed = file["control/contacts/lf1/closed"]
        flags = closed[()]
        flags[10:] = False
        closed[...] = flags

    with RunLog(edited_log(open_lf1_from_row_10)) as log:
        assert release_time(log, ["lf1"]) == pytest.approx(log.timeline[9])
        assert release_time(log, ["lf1", "lf2"]) is None  # lf2 stays closed


def test_the_rate_bound_comes_from_the_run_config(edited_log):
    def limit(file):
        file.attrs["config"] = json.dumps({"dt": 0.01, "controller": {"torque_rate_limit": 50.0}})

    with RunLog(edited_log(limit)) as log:
        assert rate_bound(log) == pytest.approx(0.5)
    with RunLog(edited_log(lambda file: None)) as log:
        assert rate_bound(log) is None


def test_the_figure_has_one_column_per_run(standing_log, tmp_path):
    with RunLog(standing_log) as log:
        figure = transition_comparison_figure({"first": log, "second": log})
        assert len(figure.axes) == 6
        assert [ax.get_title() for ax in figure.axes[:2]] == ["first", "second"]
    runs = {"one": standing_log, "two": standing_log}
    path = plot_transition_comparison(runs, tmp_path / "comparison.png")
    assert_drawn(path, (COLUMN_WIDTH * 2, HEIGHT), DPI)


def test_no_run_is_refused():
    with pytest.raises(ConfigError, match="at least one"):
        transition_comparison_figure({})
