"""Scene objects appended to the robot's Pinocchio model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc import ConfigError
from wbc.model import FixedBody, FloatingBody, PrismaticBody, RevoluteBody, RobotModel
from wbc.model.scene_objects import box_inertia


@pytest.fixture(scope="module")
def scene() -> RobotModel:
    box = FloatingBody(
        "box",
        placement=pin.SE3(np.eye(3), np.array([-0.3, 0.0, 0.8])),
        inertia=box_inertia(0.1, (0.2, 0.1, 0.1)),
        frames={"box_handle_l": pin.SE3(np.eye(3), np.array([0.0, -0.05, 0.0]))},
    )
    door = RevoluteBody(
        "door",
        placement=pin.SE3(np.eye(3), np.array([-1.0, 0.5, 0.0])),
        inertia=pin.Inertia(5.0, np.array([0.0, -0.4, 1.0]), np.diag([0.5, 0.5, 0.1])),
        axis=(0.0, 0.0, 1.0),
        frames={"knob": pin.SE3(np.eye(3), np.array([0.0, -0.7, 1.0]))},
    )
    board = PrismaticBody("board", inertia=box_inertia(1.0, (0.3, 0.3, 0.02)), axis=(1.0, 0.0, 0.0))
    table = FixedBody("table", placement=pin.SE3(np.eye(3), np.array([-0.4, 0.0, 0.6])))
    return RobotModel.icub(objects=[box, door, board, table])


def test_objects_add_their_dofs_but_no_actuation(scene):
    assert scene.nv == 38 + 6 + 1 + 1
    assert scene.nq == 39 + 7 + 1 + 1
    assert scene.na == 32
    for joint in ("box_joint", "door_joint", "board_joint"):
        assert not scene.selection[:, scene.v_slice(joint)].any()
    assert scene.total_mass == pytest.approx(RobotModel.icub().total_mass + 0.1 + 5.0 + 1.0)


def test_object_frames_follow_their_joints(scene):
    q = scene.configuration({"door_joint": np.pi / 2, "board_joint": 0.25})
    scene.update(q, np.zeros(scene.nv))
    # knob at (0, -0.7) from the hinge, rotated by 90° about z -> (0.7, 0)
    np.testing.assert_allclose(scene.frame_position("knob"), [-1.0 + 0.7, 0.5, 1.0], atol=1e-12)
    np.testing.assert_allclose(scene.frame_position("board"), [0.25, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(scene.frame_position("box_handle_l"), [-0.3, -0.05, 0.8], atol=1e-12)
    np.testing.assert_allclose(scene.frame_position("table"), [-0.4, 0.0, 0.6], atol=1e-12)


def test_task_inertia_of_a_free_box_is_its_spatial_inertia(scene):
    scene.update(scene.neutral(), np.zeros(scene.nv))
    jacobian = scene.frame_jacobian("box", "local")
    expected = box_inertia(0.1, (0.2, 0.1, 0.1)).matrix()
    np.testing.assert_allclose(scene.task_inertia(jacobian), expected, atol=1e-9)


def test_invalid_objects_are_rejected():
    with pytest.raises(ConfigError, match="'l_sole'"):
        RobotModel.icub(objects=[FixedBody("l_sole")])
    with pytest.raises(ConfigError, match="fixed object 'table' cannot have a mass"):
        RobotModel.icub(objects=[FixedBody("table", inertia=box_inertia(1.0, (1, 1, 1)))])
    with pytest.raises(ConfigError, match="object 'door': joint axis"):
        RobotModel.icub(objects=[RevoluteBody("door", axis=(0.0, 0.0, 0.0))])
    with pytest.raises(ConfigError, match="box mass must be positive"):
        box_inertia(0.0, (1, 1, 1))
