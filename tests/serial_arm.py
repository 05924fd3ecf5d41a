"""A spatial 3R arm (yaw, shoulder pitch, elbow pitch) on a fixed base, for controller tests."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from wbc.model import RobotModel

JOINTS = ("shoulder_yaw", "shoulder_pitch", "elbow")
LINK_LENGTHS = (0.1, 0.3, 0.3)  # base column, upper arm, forearm [m]
MASSES = (1.0, 1.5, 1.0)  # [kg]
EFFORT_LIMITS = (20.0, 30.0, 15.0)  # [N·m]
VELOCITY_LIMITS = (4.0, 4.0, 4.0)  # [rad/s]
POSITION_LIMITS = ((-2.5, 2.5), (-1.5, 1.5), (-2.0, 2.0))  # [rad]


def _rod_inertia(mass: float, length: float, axis: int) -> pin.Inertia:
    """A thin rod of ``length`` along ``axis`` starting at the joint."""
    com = np.zeros(3)
    com[axis] = length / 2
    transverse = mass * length**2 / 12.0
    diagonal = np.full(3, transverse)
    diagonal[axis] = 1e-3 * mass * length**2  # a thin but not degenerate rod
    return pin.Inertia(mass, com, np.diag(diagonal))


def serial_arm(gravity=(0.0, 0.0, -9.81)) -> RobotModel:
    """The arm with its ``end_effector`` frame at the forearm's tip."""
    model = pin.Model()
    model.name = "serial_arm"
    placements = (
        pin.SE3.Identity(),
        pin.SE3(np.eye(3), np.array([0.0, 0.0, LINK_LENGTHS[0]])),
        pin.SE3(np.eye(3), np.array([LINK_LENGTHS[1], 0.0, 0.0])),
    )
    joint_models = (pin.JointModelRZ(), pin.JointModelRY(), pin.JointModelRY())
    inertias = (
        _rod_inertia(MASSES[0], LINK_LENGTHS[0], 2),
        _rod_inertia(MASSES[1], LINK_LENGTHS[1], 0),
        _rod_inertia(MASSES[2], LINK_LENGTHS[2], 0),
    )
    parent = 0
    parent_frame = 0
    for index, name in enumerate(JOINTS):
        low, high = POSITION_LIMITS[index]
        parent = model.addJoint(
            parent,
            joint_models[index],
            placements[index],
            name,
            np.array([EFFORT_LIMITS[index]]),
            np.array([VELOCITY_LIMITS[index]]),
            np.array([low]),
            np.array([high]),
        )
        joint_frame = model.addJointFrame(parent, parent_frame)
        model.appendBodyToJoint(parent, inertias[index], pin.SE3.Identity())
        parent_frame = model.addBodyFrame(f"{name}_link", parent, pin.SE3.Identity(), joint_frame)
    tip = pin.SE3(np.eye(3), np.array([LINK_LENGTHS[2], 0.0, 0.0]))
    model.addFrame(pin.Frame("end_effector", parent, parent_frame, tip,
                             pin.FrameType.OP_FRAME))
    return RobotModel(model, gravity=gravity)
