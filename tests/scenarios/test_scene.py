"""The simulated world of a config (wbc.scenarios.scene): object drives, geometry frames."""

from __future__ import annotations

import numpy as np
import pytest

from tests.scenarios.conftest import standing_document
from wbc.config import parse_config
from wbc.exceptions import ConfigError
from wbc.scenarios import build_model, initial_configuration
from wbc.scenarios.scene import build_world

BOARD_MASS = 1.0  # [kg]
KP, KD = 100.0, 20.0  # a critically damped drive, ω = 10 rad/s


def _board_world(gravity_compensation: bool):
    board = {"name": "board", "joint": "prismatic", "mass": BOARD_MASS,
             "geometry": {"kind": "box", "size": [0.1, 0.4, 0.02]},
             "pose": {"position": [-0.3, 0.0, 0.6]},
             "drive": {"kp": KP, "kd": KD, "gravity_compensation": gravity_compensation}}
    config = parse_config(standing_document(environment={"objects": [board]},
                                            simulation={}), "board.yaml")
    model = build_model(config)
    scene = build_world(config, model, initial_configuration(config, model))
    return scene, model.q_slice("board_joint").start


@pytest.mark.parametrize("compensated", [True, False])
def test_a_drive_carries_the_board_weight_only_when_asked(compensated):
    scene, index = _board_world(compensated)
    assert set(scene.drives) == {"board"}
    world = scene.world
    for _ in range(100):  # 1 s: the robot falls freely beside the board, which it never touches
        world.step(0.01)
    sag = BOARD_MASS * 9.81 / KP  # the PD's static deflection under the weight [m]
    if compensated:
        assert abs(world.q[index]) < 1e-9
    else:
        assert world.q[index] == pytest.approx(-sag, rel=0.01)


def test_the_drive_follows_its_sinusoid_at_the_next_step():
    scene, _ = _board_world(True)
    drive = scene.drives["board"]
    drive.offset, drive.amplitude, drive.period = 0.01, 0.04, 3.0
    position, velocity = drive.goal(0.75)  # a quarter period: the top, at rest
    assert position == pytest.approx(0.05)
    assert velocity == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(drive.goal(0.0), (0.01, 0.04 * 2 * np.pi / 3.0))


DOOR = {"name": "door", "joint": "revolute", "mass": 6.0, "axis": [0.0, 0.0, 1.0],
        "geometry": {"kind": "box", "size": [0.03, 0.6, 1.0], "frame": "panel"},
        "pose": {"position": [-0.4, 0.3, 0.5]},
        "frames": {"panel": {"position": [0.0, -0.3, 0.0]}, "knob": {"position": [0.0, -0.5, 0.0]}}}


def _door_scene(door=DOOR):
    config = parse_config(standing_document(environment={"objects": [door]}, simulation={}),
                          "door.yaml")
    model = build_model(config)
    return model, build_world(config, model, initial_configuration(config, model))


def test_a_door_hangs_its_panel_beside_the_hinge():
    model, scene = _door_scene()
    shape = scene.shapes["door"]
    assert shape.frame == "panel"
    np.testing.assert_allclose(model.frame_position("panel"), [-0.4, 0.0, 0.5], atol=1e-12)
    # the panel turns about its edge: I = m (w²/12 + (w/2)²) = m w²/3 (thin panel, w = 0.6 m)
    dof = model.v_slice("door_joint").start
    assert model.mass_matrix[dof, dof] == pytest.approx(6.0 * (0.6**2 + 0.03**2) / 12.0
                                                        + 6.0 * 0.3**2, rel=1e-9)


def test_a_geometry_frame_must_be_one_of_the_object_frames():
    door = {**DOOR, "geometry": {**DOOR["geometry"], "frame": "pannel"}}
    with pytest.raises(ConfigError, match="geometry.frame 'pannel' must be one of"):
        _door_scene(door)
