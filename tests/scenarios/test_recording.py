"""The runner's log (wbc.scenarios.recording): avoided pairs' distances and object drives."""

from __future__ import annotations

import h5py
import numpy as np
import pinocchio as pin
import pytest

from tests.scenarios.conftest import standing_document
from wbc.config import parse_config
from wbc.model.shapes import Box, Point, Sphere, shape_distance
from wbc.scenarios import Experiment

SPHERE = {"name": "ball", "geometry": {"kind": "sphere", "radius": 0.05},
          "pose": {"position": [-0.15, -0.12, 0.45]}}
BOARD = {"name": "board", "joint": "prismatic", "mass": 1.0,
         "geometry": {"kind": "box", "size": [0.1, 0.4, 0.02]},
         "pose": {"position": [-0.4, 0.0, 0.5]},
         "drive": {"kp": 10.0, "amplitude": 0.04, "period": 3.0, "gravity_compensation": True}}
HAND_RADIUS = 0.03


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    document = standing_document(duration=0.2, environment={"objects": [SPHERE, BOARD]},
                                 outputs={"frames": ["l_hand_palm"]}, expect={})
    document["controller"] = {**document["controller"], "avoidance": [
        {"name": "hand_ball", "frame": "l_hand_palm", "radius": HAND_RADIUS, "obstacle": "ball"},
        {"name": "hand_board", "frame": "l_hand_palm", "obstacle": "board"}]}
    experiment = Experiment(parse_config(document, "recording.yaml"))
    out = tmp_path_factory.mktemp("recording")
    experiment.run(out, plots=False)
    with h5py.File(out / "log.h5", "r") as log:
        return {key: log[key][()] for key in (
            "timeline", "q", "frames/l_hand_palm", "frames/board", "distances/hand_ball",
            "distances/hand_board",
            "drives/board/position", "drives/board/reference")}, experiment


def test_the_distance_of_each_avoided_pair_is_measured_at_each_row(run):
    series, _ = run
    hand = Sphere("hand", "l_hand_palm", radius=HAND_RADIUS)
    palm_point = Point("palm", "l_hand_palm")  # a zero radius: the frame's origin
    ball = Sphere("ball", "universe", radius=0.05)
    board = Box("board", "board", half_extents=(0.05, 0.2, 0.01))
    centre = pin.SE3(np.eye(3), np.array(SPHERE["pose"]["position"]))
    for row in (0, len(series["timeline"]) - 1):
        palm = pin.XYZQUATToSE3(series["frames/l_hand_palm"][row])
        board_pose = pin.XYZQUATToSE3(series["frames/board"][row])
        assert series["distances/hand_ball"][row] == pytest.approx(
            shape_distance(hand, palm, ball, centre).distance, abs=1e-12)
        assert series["distances/hand_board"][row] == pytest.approx(
            shape_distance(palm_point, palm, board, board_pose).distance, abs=1e-12)
    assert series["distances/hand_ball"][0] > 0.0 and series["distances/hand_board"][0] > 0.0


def test_a_driven_object_logs_its_coordinate_and_its_reference(run):
    series, experiment = run
    index = experiment.model.q_slice("board_joint").start
    np.testing.assert_array_equal(series["drives/board/position"], series["q"][:, index])
    expected = 0.04 * np.sin(2 * np.pi * series["timeline"] / 3.0)
    np.testing.assert_allclose(series["drives/board/reference"], expected, atol=1e-15)
