"""Obstacle avoidance (thesis §3.3, Figs. 3.12-3.16), through ``wbc run``.

Fixed obstacles (§3.3.1): the left hand (a 3 cm sphere on the palm) reaches a target in
front of the chest past two spheres, never closer to them than the 2 mm margin minus
1 mm; the same run without the constraint goes through the lower sphere (Fig. 3.13).
Five spheres in a cross block the way: the hand stays stuck, still off the spheres
(Fig. 3.14). A moving obstacle (§3.3.2): the board of §3.2 is avoided, never touched,
and the hands are back on their goals when it is lowest, for h3 = 0.1 s and 0.5 s; the
longer anticipation sends them further away and brings them back later (Fig. 3.16).
"""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from tests.plots.conftest import assert_drawn, colour_fraction, ink_fraction, png_pixels
from tests.scenarios.conftest import run_bundled
from wbc.plots import DPI, FIGURE_SIZE
from wbc.plots.board_comparison import plot_board_comparison
from wbc.plots.distance_comparison import plot_minimal_distances

MARGIN = 0.002  # [m]
UNCONSTRAINED = ("--set", "controller.avoid_obstacles=false")
BOARD_RUNS = ("avoidance_board", "avoidance_board_anticipating")  # h3 = 0.1 s, 0.5 s


def _metrics(name: str, *options: str) -> dict:
    return run_bundled(name, *options)[1]


def test_the_hand_reaches_its_target_without_entering_the_margin():
    code, metrics, _ = run_bundled("avoidance")
    assert code == 0, metrics["expect"]
    assert metrics["final_hand_error"] < 0.01
    assert metrics["margin_violation"] < 1e-3  # d ≥ margin − 1 mm at every step
    assert all(d >= MARGIN - 1e-3 for d in metrics["min_distances"].values())
    assert metrics["min_distance"] < MARGIN + 1e-3  # it did go along an obstacle
    assert metrics["qp_failures"] == 0


def test_without_the_constraint_the_same_reach_goes_through_an_obstacle():
    code, metrics, _ = run_bundled("avoidance", *UNCONSTRAINED)
    assert code == 1 and not metrics["expect"]["margin_violation"]["passed"]
    assert metrics["min_distance"] < -0.01  # more than 1 cm inside the lower sphere
    assert metrics["final_hand_error"] < 0.01  # the same target, reached straight


def test_the_log_records_the_distances_the_metrics_measure(tmp_path):
    _, metrics, out = run_bundled("avoidance")
    _, unconstrained, free_out = run_bundled("avoidance", *UNCONSTRAINED)
    with h5py.File(out / "log.h5", "r") as log:
        logged = {name: log[f"distances/{name}"][()] for name in log["distances"]}
    assert sorted(logged) == sorted(metrics["min_distances"])
    for name, series in logged.items():
        assert series.min() == pytest.approx(metrics["min_distances"][name], abs=1e-12)
    assert_drawn(out / "plots" / "distances.png", FIGURE_SIZE, DPI)
    figure = plot_minimal_distances([out / "log.h5", free_out / "log.h5"],
                                    tmp_path / "fig_3_13.png", ["avoidance", "no avoidance"],
                                    MARGIN, "Fig. 3.13: smallest hand-obstacle distance")
    assert_drawn(figure, FIGURE_SIZE, DPI)
    assert unconstrained["min_distance"] < 0.0 < metrics["min_distance"]


def test_a_blocked_hand_stays_stuck_off_the_obstacles():
    code, metrics, _ = run_bundled("avoidance_blocked")
    assert code == 0, metrics["expect"]  # stuck is reported, not failed
    assert metrics["margin_violation"] < 1e-3
    assert metrics["hand_min_error"] > 0.1  # never within 10 cm of its target
    assert metrics["final_hand_error"] > 0.1
    assert metrics["final_hand_speed"] < 0.01  # and not on its way there [m/s]
    touching = [d for d in metrics["min_distances"].values() if d < MARGIN + 1e-3]
    assert len(touching) >= 2  # wedged against several spheres at once


@pytest.mark.parametrize("name", BOARD_RUNS)
def test_the_moving_board_is_never_touched_and_the_hands_come_back(name):
    code, metrics, _ = run_bundled(name)
    assert code == 0, metrics["expect"]
    assert metrics["obstacle_contact_force"] == 0.0
    assert metrics["contact_steps"] == 0
    assert metrics["obstacle_contact_distance"] > 0.01  # no contact point within 1 cm
    assert metrics["margin_violation"] < 1e-3
    assert metrics["hand_peak_error"] > 0.02  # the hands did move out of the board's way
    assert metrics["hand_error_at_board_low"] < 5e-3


def test_a_longer_anticipation_sends_the_hands_further_and_brings_them_back_later(tmp_path):
    reactive, anticipating = (_metrics(name) for name in BOARD_RUNS)
    assert anticipating["hand_peak_error"] > 1.2 * reactive["hand_peak_error"]
    assert anticipating["hand_error_at_board_low"] > 1.5 * reactive["hand_error_at_board_low"]
    logs = [run_bundled(name)[2] / "log.h5" for name in BOARD_RUNS]
    with h5py.File(logs[0], "r") as first, h5py.File(logs[1], "r") as second:
        np.testing.assert_allclose(first["drives/board/position"][()],
                                   second["drives/board/position"][()], atol=1e-12)
    figure = plot_board_comparison(logs, tmp_path / "fig_3_16.png", ["h3 = 0.1 s", "h3 = 0.5 s"],
                                   "Fig. 3.16: avoiding a moving board")
    pixels = png_pixels(figure)
    assert ink_fraction(pixels) > 0.01 and colour_fraction(pixels) > 1e-3
