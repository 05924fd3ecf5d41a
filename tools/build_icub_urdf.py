"""Write ``robots/icub.urdf`` from the iCub description shipped in example-robot-data.

The packaged model (robotology icub-models, CC-BY-SA-4.0) is kept as it is —
links, joints, masses, limits, meshes — except for the inertia fixes and the
extra frames listed in ``robots/README.md``. Run it again after an upgrade of
example-robot-data::

    python tools/build_icub_urdf.py
"""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from wbc.model.resources import example_robot_data_share  # noqa: E402

SOURCE = example_robot_data_share() / "example-robot-data/robots/icub_description/robots/icub.urdf"
TARGET = ROOT / "robots/icub.urdf"

#: Links of the right leg whose packaged inertia is zero (up to round-off)
#: while their left counterpart has one: they get the mirror image of it.
MIRRORED_FROM_LEFT = ["r_hip_1", "r_hip_2", "r_upper_leg", "r_lower_leg", "r_ankle_1"]

#: Links with mass but no rotational inertia, and the solid they are given:
#: ("sphere", radius) or ("box", (lx, ly, lz)) [m], axes of the inertial frame.
SOLID_APPROXIMATION = {
    "head": ("sphere", 0.07),  # 0.18 m wide head shell; a 0.14 m ball is conservative
    "root_link": ("box", (0.064, 0.047, 0.114)),  # bounding box of its mesh
    "neck_1": ("sphere", 0.02),
    "neck_2": ("sphere", 0.02),
    "torso": ("sphere", 0.02),
    "l_wrist_1": ("sphere", 0.015),
    "r_wrist_1": ("sphere", 0.015),
    "l_ankle_2": ("sphere", 0.02),
    "r_ankle_2": ("sphere", 0.02),
}

#: Hip flexion of the seated pose that places the buttock contact points [rad] (80°:
#: thighs 10° below the horizontal with the shanks vertical on a 0.238 m seat).
SEATED_HIP_FLEXION = 1.396263

#: Half-sizes of the thesis's foot contact rectangle [m]: 0.13 m long, 0.054 m wide.
FOOT_HALF_LENGTH, FOOT_HALF_WIDTH = 0.065, 0.027


def solid_inertia(mass: float, solid: tuple) -> np.ndarray:
    kind, size = solid
    if kind == "sphere":
        return np.eye(3) * 0.4 * mass * size**2
    lx, ly, lz = size
    return np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2]) * mass / 12.0


def set_inertia(link: ET.Element, inertia: np.ndarray) -> None:
    element = link.find("inertial/inertia")
    for key, (i, j) in {
        "ixx": (0, 0), "ixy": (0, 1), "ixz": (0, 2),
        "iyy": (1, 1), "iyz": (1, 2), "izz": (2, 2),
    }.items():
        element.set(key, f"{inertia[i, j]:.9g}")


def read_inertia(link: ET.Element) -> tuple[float, np.ndarray]:
    element = link.find("inertial/inertia")
    v = {k: float(element.get(k)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    inertia = np.array(
        [
            [v["ixx"], v["ixy"], v["ixz"]],
            [v["ixy"], v["iyy"], v["iyz"]],
            [v["ixz"], v["iyz"], v["izz"]],
        ]
    )
    return float(link.find("inertial/mass").get("value")), inertia


def add_frame(robot: ET.Element, name: str, parent: str, placement: pin.SE3) -> None:
    """Add a massless link ``name`` fixed to ``parent`` at ``placement`` (parent frame)."""
    ET.SubElement(robot, "link", name=name)
    joint = ET.SubElement(robot, "joint", name=f"{name}_fixed_joint", type="fixed")
    rpy = pin.rpy.matrixToRpy(placement.rotation)
    ET.SubElement(
        joint,
        "origin",
        xyz=" ".join(f"{x:.9g}" for x in placement.translation),
        rpy=" ".join(f"{x:.9g}" for x in rpy),
    )
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=name)


def main() -> None:
    tree = ET.parse(SOURCE)
    robot = tree.getroot()
    links = {link.get("name"): link for link in robot.findall("link")}

    model = pin.buildModelFromUrdf(str(SOURCE), pin.JointModelFreeFlyer())
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))

    def world_placement(frame: str) -> pin.SE3:
        return data.oMf[model.getFrameId(frame)]

    # Mirror of the sagittal plane (y -> -y) in the world at the neutral pose.
    mirror = np.diag([1.0, -1.0, 1.0])
    for right in MIRRORED_FROM_LEFT:
        left = "l_" + right[2:]
        _, inertia_left = read_inertia(links[left])
        rot_l = world_placement(left).rotation
        rot_r = world_placement(right).rotation
        mirrored = rot_r.T @ mirror @ rot_l @ inertia_left @ rot_l.T @ mirror @ rot_r
        set_inertia(links[right], mirrored)

    for name, solid in SOLID_APPROXIMATION.items():
        mass, inertia = read_inertia(links[name])
        if np.abs(inertia).max() > 1e-12:
            raise SystemExit(f"{name} already has an inertia; review the fix list")
        set_inertia(links[name], solid_inertia(mass, solid))

    def local(parent: str, world: pin.SE3) -> pin.SE3:
        return world_placement(parent).inverse() * world

    # Foot contact points: corners of the sole rectangle, same orientation as the sole
    # (x forward, z up out of the floor). Numbered front-left, front-right, back-right,
    # back-left in the sole frame.
    corners = [
        (FOOT_HALF_LENGTH, FOOT_HALF_WIDTH),
        (FOOT_HALF_LENGTH, -FOOT_HALF_WIDTH),
        (-FOOT_HALF_LENGTH, -FOOT_HALF_WIDTH),
        (-FOOT_HALF_LENGTH, FOOT_HALF_WIDTH),
    ]
    for side in "lr":
        for k, (x, y) in enumerate(corners, start=1):
            add_frame(robot, f"{side}f{k}", f"{side}_sole", pin.SE3(np.eye(3), np.array([x, y, 0.0])))

    # Buttock contacts: where the back of each thigh (3 cm below the hip joint, 5 cm
    # behind the thigh axis) rests on a seat with the hips flexed SEATED_HIP_FLEXION, z
    # the outward normal (down onto the seat). They are fixed to the pelvis (root_link),
    # as the ischia that bear a seated body: two points on one rigid body keep their
    # contact rows consistent, where points on the two thighs, with both feet fixed,
    # make one combination of the rows depend on the others.
    normal_backward = pin.SE3(pin.utils.rotate("y", np.pi / 2), np.zeros(3))
    seated = pin.neutral(model)
    for side in "lr":
        seated[model.joints[model.getJointId(f"{side}_hip_pitch")].idx_q] = SEATED_HIP_FLEXION
    seated_data = model.createData()
    pin.framesForwardKinematics(model, seated_data, seated)
    for side in "lr":
        hip = world_placement(f"{side}_upper_leg").translation
        neutral = pin.SE3(normal_backward.rotation, hip + np.array([0.05, 0.0, -0.03]))
        thigh = model.getFrameId(f"{side}_upper_leg")
        on_thigh = world_placement(f"{side}_upper_leg").inverse() * neutral
        world = seated_data.oMf[thigh] * on_thigh  # the root is at the origin in both poses
        add_frame(robot, f"{side}_gluteal", "root_link", local("root_link", world))

    # Palm grasp frame on the inner face of each hand (x along the fingers, z the
    # outward palm normal), and two handle points 3 cm apart along the fingers.
    flip = pin.SE3(pin.utils.rotate("x", np.pi), np.zeros(3))
    for side in "lr":
        palm = pin.SE3(np.eye(3), np.array([0.05, 0.0, -0.016])) * flip
        add_frame(robot, f"{side}_hand_palm", f"{side}_hand", palm)
        for k, x in enumerate((0.035, 0.065), start=1):
            handle = pin.SE3(flip.rotation, np.array([x, 0.0, -0.016]))
            add_frame(robot, f"{side}_hand_handle{k}", f"{side}_hand", handle)

    ET.indent(tree, space="    ")
    header = (
        "<?xml version=\"1.0\" ?>\n"
        "<!-- iCub from robotology/icub-models as shipped in example-robot-data,\n"
        "     CC-BY-SA-4.0. Modified for wbc: inertia fixes and extra frames, see\n"
        "     robots/README.md; generated by tools/build_icub_urdf.py. -->\n"
    )
    TARGET.write_text(header + ET.tostring(robot, encoding="unicode") + "\n")
    print(f"wrote {TARGET}")


if __name__ == "__main__":
    main()
