"""Impedance with a moving board (thesis §3.2, Figs. 3.10-3.11), through ``wbc run``.

A 1 kg board on a vertical prismatic joint tracks 0.04 sin(2πt/3) m with its own PD
(Kp = 10 s⁻², Kd = 2√Kp s⁻¹, its weight carried) and meets the hands at eight simulator
contact points that the LQP does not know of; the hands' goals lie 2 cm into the board's
sweep. Stiffer hands (Kp 50 instead of 10 s⁻²) bear a larger force, hold the board further
from its reference, and return to their goals faster once the contact ends.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.experiments.runs import log_file, passed_metrics
from tests.plots.conftest import assert_drawn, colour_fraction, ink_fraction, png_pixels
from tests.scenarios.conftest import run_bundled
from wbc.plots import DPI, FIGURE_SIZE, RunLog
from wbc.plots.board import board_heights, frame_task_heights, hand_forces
from wbc.plots.board_comparison import plot_board_comparison

SOFT, STIFF = "board_soft", "board_stiff"
BOARD_REST_TOP = 0.58  # the board's top face at rest [m]
HAND_HEIGHT = 0.6  # every palm point, and the hands' goals [m]


def test_the_board_meets_the_hands_at_eight_points_the_controller_ignores():
    with log_file(SOFT) as log:
        board_contacts = sorted(n for n in log["constraints"] if n.startswith("board_"))
        forces = np.array([log[f"constraints/{n}/force"][()][:, 2] for n in board_contacts])
        controller_contacts = sorted(log["control/contacts"])
    assert len(board_contacts) == 8
    assert controller_contacts == ["lf1", "lf2", "lf3", "lf4", "rf1", "rf2", "rf3", "rf4"]
    assert forces.sum(axis=0).max() > 0.1  # the board pushes the hands up [N]
    assert np.all(forces >= -1e-9)  # and never pulls them
    for name in (SOFT, STIFF):
        metrics = passed_metrics(name)
        assert 0.2 < metrics["contact_start"] < metrics["contact_end"] < 1.5
        assert metrics["qp_failures"] == 0


def test_stiffer_hands_bear_a_larger_contact_force():
    soft, stiff = passed_metrics(SOFT), passed_metrics(STIFF)
    assert stiff["peak_contact_force"] > 1.5 * soft["peak_contact_force"] > 0.1
    assert stiff["contact_impulse"] > 1.5 * soft["contact_impulse"]


def test_stiffer_hands_track_the_board_worse():
    soft, stiff = passed_metrics(SOFT), passed_metrics(STIFF)
    assert stiff["board_contact_tracking_error"] > 1.25 * soft["board_contact_tracking_error"]
    assert stiff["board_tracking_error"] > soft["board_tracking_error"]
    assert stiff["board_peak"] < soft["board_peak"] - 0.004  # held ≥ 4 mm lower [m]
    assert stiff["hand_peak_error"] < 0.7 * soft["hand_peak_error"]


def test_stiffer_hands_return_to_their_goals_faster():
    soft, stiff = passed_metrics(SOFT), passed_metrics(STIFF)
    assert 0.0 <= stiff["hand_return_time"] < 0.5 * soft["hand_return_time"]
    assert soft["hand_return_time"] < 1.5
    for metrics in (soft, stiff):
        assert metrics["final_hand_error"] < 2e-3


def test_the_board_plot_shows_the_board_the_hands_their_goals_and_the_forces(tmp_path):
    _, _, soft_out = run_bundled(SOFT)
    _, _, stiff_out = run_bundled(STIFF)
    assert_drawn(soft_out / "plots" / "board.png", FIGURE_SIZE, DPI)
    with RunLog(soft_out / "log.h5") as log:
        top, reference = board_heights(log)["board"]
        hands = frame_task_heights(log)
        forces = hand_forces(log)
    assert top[0] == pytest.approx(BOARD_REST_TOP, abs=1e-9)
    assert reference[0] == pytest.approx(BOARD_REST_TOP, abs=1e-9)
    assert np.max(reference) == pytest.approx(BOARD_REST_TOP + 0.04, abs=1e-3)
    assert sorted(hands) == ["l_hand", "r_hand"]  # the pelvis's frame is not recorded
    for height, goal in hands.values():
        assert goal[1:] == pytest.approx(HAND_HEIGHT, abs=1e-3)
        assert height.max() > HAND_HEIGHT + 0.005  # pushed up by the board
    assert sorted(forces) == ["board_l", "board_r"]
    figure = plot_board_comparison([soft_out / "log.h5", stiff_out / "log.h5"],
                                   tmp_path / "fig_3_11.png", ["Kp = 10 s⁻²", "Kp = 50 s⁻²"],
                                   "Fig. 3.11: hand stiffness against a moving board")
    pixels = png_pixels(figure)
    assert pixels.shape[0] == round(FIGURE_SIZE[1] * DPI)
    assert ink_fraction(pixels) > 0.01 and colour_fraction(pixels) > 1e-3
