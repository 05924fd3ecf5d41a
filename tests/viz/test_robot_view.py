"""The robot's meshes: mesh files found, COLLADA axes turned z-up, links posed from /q."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from tests.conftest import random_configuration
from wbc.exceptions import ConfigError
from wbc.model import example_robot_data_share, icub_urdf
from wbc.model.icub import root_on_floor
from wbc.viz.robot_view import (
    UP_AXIS_TO_Z,
    RobotPose,
    collada_up_axis,
    link_meshes,
    resolve_mesh_filename,
)

ICUB_HEIGHT = 1.046  # [m] soles to the top of the head, in the neutral pose
HEAD_MESH = "package://example-robot-data/robots/icub_description/meshes/upmc/visual/icub_head.dae"


@pytest.fixture(scope="module")
def meshes():
    return link_meshes(icub_urdf())


def rotation_from_wxyz(wxyz: np.ndarray) -> np.ndarray:
    w, x, y, z = wxyz
    return pin.Quaternion(w, x, y, z).toRotationMatrix()


def test_mesh_references_resolve_to_installed_files(tmp_path):
    path = resolve_mesh_filename(HEAD_MESH, tmp_path)
    assert path.is_file() and path.is_relative_to(example_robot_data_share())
    assert resolve_mesh_filename("meshes/a.stl", tmp_path) == tmp_path / "meshes" / "a.stl"
    assert resolve_mesh_filename("file:///x/a.stl", tmp_path).as_posix() == "/x/a.stl"


def test_up_axis_turns_are_rotations_taking_the_files_up_to_z(tmp_path):
    for axis, turn in UP_AXIS_TO_Z.items():
        np.testing.assert_allclose(turn @ turn.T, np.eye(3), atol=1e-15)
        assert np.linalg.det(turn) == pytest.approx(1.0)
        up = np.eye(3)["XYZ".index(axis[0])]
        np.testing.assert_allclose(turn @ up, [0.0, 0.0, 1.0])
    head = resolve_mesh_filename(HEAD_MESH, tmp_path)
    assert collada_up_axis(head) == "Y_UP"
    (tmp_path / "z.dae").write_text("<COLLADA><asset><up_axis> Z_UP </up_axis></asset></COLLADA>")
    assert collada_up_axis(tmp_path / "z.dae") == "Z_UP"


def test_link_poses_are_pinocchios_with_the_quaternion_scalar_first(icub, rng, meshes):
    """A random configuration, root turned anyhow: every link's (position, wxyz) is its
    frame placement; reading the logged xyzw quaternion as wxyz would not be."""
    links = sorted(meshes)
    pose = RobotPose(icub_urdf(), icub.joint_names, links)
    q = random_configuration(icub, rng)
    positions, quaternions = pose.link_poses(q)
    icub.update(q, np.zeros(icub.nv))
    for link, position, wxyz in zip(links, positions, quaternions):
        placement = icub.frame_placement(link)
        np.testing.assert_allclose(position, placement.translation, atol=1e-12)
        np.testing.assert_allclose(rotation_from_wxyz(wxyz), placement.rotation, atol=1e-12)
    root = links.index("root_link")
    np.testing.assert_allclose(positions[root], q[:3], atol=1e-12)
    # the same unit quaternion as the logged one, up to its sign (both give the rotation)
    assert abs(np.dot(quaternions[root], [q[6], *q[3:6]])) == pytest.approx(1.0, abs=1e-12)
    swapped = q.copy()
    swapped[3:7] = [q[6], q[3], q[4], q[5]]  # the same numbers in the wrong order
    swapped[3:7] /= np.linalg.norm(swapped[3:7])
    _, wrong = pose.link_poses(swapped)
    right = rotation_from_wxyz(quaternions[root])
    assert not np.allclose(rotation_from_wxyz(wrong[root]), right, atol=1e-3)


def test_standing_robot_meshes_stand_on_the_floor_upright(icub, meshes):
    """With the COLLADA files turned z-up the soles touch z = 0, the head tops out at the
    iCub's height and the thighs hang vertically (unturned, they lay horizontal)."""
    pose = RobotPose(icub_urdf(), icub.joint_names, sorted(meshes))
    positions, quaternions = pose.link_poses(icub.configuration(root=root_on_floor()))
    extents = {}
    for link, position, wxyz in zip(pose.links, positions, quaternions):
        vertices = np.vstack([mesh.vertices for mesh in meshes[link]])
        world = vertices @ rotation_from_wxyz(wxyz).T + position
        extents[link] = (world.min(axis=0), world.max(axis=0))
    lowest = min(low[2] for low, _ in extents.values())
    highest = max(high[2] for _, high in extents.values())
    assert abs(lowest) < 1e-3
    assert highest == pytest.approx(ICUB_HEIGHT, abs=5e-3)
    for side in ("l", "r"):
        assert abs(extents[f"{side}_foot"][0][2]) < 1e-3
        low, high = extents[f"{side}_upper_leg"]
        size = high - low  # about (0.12, 0.10, 0.26) m upright; (0.17, 0.10, 0.06) lying
        assert size[2] > 1.5 * max(size[0], size[1]), f"{side} thigh extents {size}"
    assert extents["l_foot"][1][1] < 0.0 < extents["r_foot"][0][1]  # left foot at −y


def test_a_log_of_another_robot_is_refused(meshes):
    with pytest.raises(ConfigError, match="do not start with"):
        RobotPose(icub_urdf(), ("root_joint", "shoulder_yaw", "elbow"), sorted(meshes))
