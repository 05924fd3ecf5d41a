"""The robot drawn from its URDF meshes, posed from the logged configuration.

yourdfpy parses the URDF; each visual's mesh file (``package://`` resolved against the
``share/`` folder of example-robot-data, other paths against the URDF's folder) is loaded
with trimesh, turned z-up when it is a COLLADA file declaring another up axis (trimesh
keeps the file's axes: the iCub's meshes are all ``Y_UP``, and without the turn its legs
lie horizontal), scaled and placed at the visual's origin. Each link that carries
meshes becomes one scene node ``<root>/<link>`` directly under the root, placed at the
link's world pose from Pinocchio's forward kinematics of q. Posing the robot is then one
C++ kinematics pass and one pose message per link — viser's own URDF helper walks the
kinematic tree in Python and takes ≈ 13 ms per pose of the iCub, too slow for a live view.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin
import trimesh
import viser
import yourdfpy

from wbc.exceptions import ConfigError
from wbc.model import RobotModel, example_robot_data_share
from wbc.viz.geometry import wxyz_from_xyzw

PACKAGE_PREFIX = "package://"
FREE_FLYER = "root_joint"
#: A link whose position [m] and quaternion moved less than this is not sent again (invisible).
POSE_TOLERANCE = 1e-6
#: Rotation taking a COLLADA file's axes to z-up ones. The COLLADA 1.4 spec's table of
#: (right, up, in) axes: X_UP (−y, +x, +z), Y_UP (+x, +y, +z, the default), Z_UP (+x, +z, −y).
UP_AXIS_TO_Z = {
    "Z_UP": np.eye(3),
    "Y_UP": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),  # y → z, z → −y
    "X_UP": np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]]),  # x→z, y→−x, z→−y
}


def resolve_mesh_filename(filename: str, urdf_dir: Path) -> Path:
    """File of a URDF mesh reference: ``package://<pkg>/<path>`` → example-robot-data's
    ``share/<pkg>/<path>``, ``file://<path>`` → ``<path>``, relative → ``urdf_dir``."""
    if filename.startswith(PACKAGE_PREFIX):
        return example_robot_data_share() / filename[len(PACKAGE_PREFIX):]
    if filename.startswith("file://"):
        return Path(filename[len("file://"):])
    path = Path(filename)
    return path if path.is_absolute() else urdf_dir / path


def collada_up_axis(path: Path) -> str:
    """The ``<up_axis>`` a COLLADA file declares (``Y_UP`` when it declares none)."""
    with open(path, "rb") as file:
        head = file.read(4096).decode("utf-8", errors="replace")
    match = re.search(r"<up_axis>\s*([XYZ]_UP)\s*</up_axis>", head)
    return match.group(1) if match else "Y_UP"


def load_mesh_file(path: Path) -> list[trimesh.Trimesh]:
    """The parts of a mesh file, each in the file's frame turned z-up [m]."""
    if not path.is_file():
        raise ConfigError(f"mesh file {str(path)!r} not found")
    try:
        loaded = trimesh.load(str(path))
    except (OSError, ValueError, KeyError) as exc:
        raise ConfigError(f"cannot read mesh file {str(path)!r}: {exc}") from exc
    turn = np.eye(4)
    if path.suffix.lower() == ".dae":
        turn[:3, :3] = UP_AXIS_TO_Z[collada_up_axis(path)]
    if isinstance(loaded, trimesh.Trimesh):
        loaded = trimesh.Scene(loaded)
    parts = []
    for node in loaded.graph.nodes_geometry:
        file_to_part, geometry = loaded.graph[node]
        part = loaded.geometry[geometry].copy()
        part.apply_transform(turn @ file_to_part)
        parts.append(part)
    return parts


def visual_meshes(visual: yourdfpy.Visual, urdf_dir: Path) -> list[trimesh.Trimesh]:
    """Meshes of one URDF visual in its link's frame (mesh file or box, cylinder, sphere)."""
    geometry = visual.geometry
    if geometry.mesh is not None:
        parts = load_mesh_file(resolve_mesh_filename(geometry.mesh.filename, urdf_dir))
        scale = np.ones(3)
        if geometry.mesh.scale is not None:
            scale = np.broadcast_to(geometry.mesh.scale, 3)
        scaling = np.diag([*scale, 1.0])
        for part in parts:
            part.apply_transform(scaling)
    elif geometry.box is not None:
        parts = [trimesh.creation.box(extents=geometry.box.size)]
    elif geometry.cylinder is not None:
        cylinder = geometry.cylinder
        parts = [trimesh.creation.cylinder(radius=cylinder.radius, height=cylinder.length)]
    elif geometry.sphere is not None:
        parts = [trimesh.creation.icosphere(radius=geometry.sphere.radius)]
    else:
        return []
    origin = np.eye(4) if visual.origin is None else np.asarray(visual.origin, dtype=float)
    for part in parts:
        part.apply_transform(origin)
    return parts


def load_urdf(urdf_path: Path) -> yourdfpy.URDF:
    """The URDF's description (links, visuals), meshes not loaded."""
    try:
        return yourdfpy.URDF.load(
            str(urdf_path), build_scene_graph=False, load_meshes=False,
            build_collision_scene_graph=False, load_collision_meshes=False,
        )
    except (OSError, ValueError, KeyError, SyntaxError) as exc:  # lxml's errors are SyntaxErrors
        raise ConfigError(f"cannot load the robot description {str(urdf_path)!r}: {exc}") from exc


def link_meshes(urdf_path: Path) -> dict[str, list[trimesh.Trimesh]]:
    """{link: its visual meshes in the link's frame [m]} for the links that have some."""
    urdf = load_urdf(urdf_path)
    meshes = {
        link.name: [
            mesh for visual in link.visuals for mesh in visual_meshes(visual, urdf_path.parent)
        ]
        for link in urdf.robot.links
    }
    return {link: parts for link, parts in meshes.items() if parts}


class RobotPose:
    """World poses of a robot's links from a logged configuration.

    Args:
        urdf_path: the robot description.
        joint_names: joints of the logged configuration, in order (root attr
            ``joint_names``); the robot's own joints must come first (scene objects'
            joints follow them), with the free flyer ``root_joint`` if floating.
        links: links whose poses :meth:`link_poses` returns.
    """

    def __init__(self, urdf_path: Path, joint_names: Sequence[str], links: Sequence[str]) -> None:
        floating = bool(joint_names) and joint_names[0] == FREE_FLYER
        self.robot = RobotModel.from_urdf(urdf_path, floating_base=floating)
        own = tuple(self.robot.joint_names)
        if tuple(joint_names[: len(own)]) != own:
            raise ConfigError(
                f"the log's joints do not start with those of {urdf_path.name}: "
                f"expected {list(own[:4])}..., got {list(joint_names[:4])}..."
            )
        self.nq = self.robot.nq
        self.links = tuple(links)
        self._frame_ids = [self.robot.frame_id(link) for link in self.links]
        self._data = self.robot.model.createData()
        self._poses = np.zeros((len(self.links), 7))

    def link_poses(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(positions [m] (L, 3), quaternions wxyz (L, 4)) of the links at the logged ``q``.

        ``q`` is a row of ``/q``: free flyer ``[x y z qx qy qz qw]`` then the joints; the
        scene objects' coordinates after the robot's are ignored.
        """
        robot_q = np.asarray(q[: self.nq], dtype=float)
        pin.framesForwardKinematics(self.robot.model, self._data, robot_q)
        for index, frame_id in enumerate(self._frame_ids):
            self._poses[index] = pin.SE3ToXYZQUAT(self._data.oMf[frame_id])
        return self._poses[:, :3], wxyz_from_xyzw(self._poses[:, 3:])


class RobotView:
    """The robot's visual meshes in a viser scene, posed by :meth:`show`.

    Args:
        server: the viser server.
        urdf_path: the robot description.
        joint_names: joints of the logged configuration (see :class:`RobotPose`).
        root: scene node under which the links are drawn.
    """

    def __init__(
        self,
        server: viser.ViserServer,
        urdf_path: Path,
        joint_names: Sequence[str],
        root: str = "/robot",
    ) -> None:
        meshes_by_link = link_meshes(urdf_path)
        self.pose = RobotPose(urdf_path, joint_names, sorted(meshes_by_link))
        self.root = server.scene.add_frame(root, show_axes=False)
        self.link_nodes: list[viser.FrameHandle] = []  # in the order of pose.links
        for link in self.pose.links:
            self.link_nodes.append(server.scene.add_frame(f"{root}/{link}", show_axes=False))
            for index, mesh in enumerate(meshes_by_link[link]):
                server.scene.add_mesh_trimesh(f"{root}/{link}/mesh_{index}", mesh)
        self._sent = np.full((len(self.link_nodes), 7), np.inf)  # last position + wxyz sent

    @property
    def visible(self) -> bool:
        return self.root.visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self.root.visible = value

    def show(self, q: np.ndarray) -> None:
        """Place every link at its pose for the logged configuration ``q``.

        Only the links that moved by more than :data:`POSE_TOLERANCE` are sent (one
        message per pose change: a robot standing still costs almost nothing).
        """
        positions, quaternions = self.pose.link_poses(q)
        poses = np.hstack([positions, quaternions])
        moved = np.flatnonzero(np.any(np.abs(poses - self._sent) > POSE_TOLERANCE, axis=1))
        for index in moved:
            self.link_nodes[index].position = positions[index]
            self.link_nodes[index].wxyz = quaternions[index]
        self._sent[moved] = poses[moved]
