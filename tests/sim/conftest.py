"""Small worlds of the simulator tests: the thesis's 3R arm, a ball, a box, chains."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc.model import FixedBody, FloatingBody, RobotModel
from wbc.model.scene_objects import box_inertia

BAR_LENGTH = 0.5
BAR_MASS = 10.0
BAR_RADIUS = 0.05
#: A solid bar of radius 0.05 m and length 0.5 m: diag(0.2146, 0.2146, 0.0125) kg·m² at its CoM.
BAR_INERTIA = np.diag(
    [BAR_MASS * (3 * BAR_RADIUS**2 + BAR_LENGTH**2) / 12] * 2 + [BAR_MASS * BAR_RADIUS**2 / 2]
)


def serial_chain(
    joint: pin.JointModel,
    lengths: tuple[float, ...],
    masses: tuple[float, ...],
    inertias: tuple[np.ndarray, ...],
    axis_sign: float = 1.0,
) -> pin.Model:
    """Bars along their own z (or −z with ``axis_sign`` = −1), each joint at the end of the last."""
    model = pin.Model()
    parent, offset = 0, 0.0
    for i, (length, mass, inertia) in enumerate(zip(lengths, masses, inertias)):
        placement = pin.SE3(np.eye(3), np.array([0.0, 0.0, axis_sign * offset]))
        parent = model.addJoint(parent, joint, placement, f"j{i}")
        model.appendBodyToJoint(
            parent, pin.Inertia(mass, np.array([0.0, 0.0, axis_sign * length / 2]), inertia), pin.SE3.Identity()
        )
        model.addBodyFrame(f"link{i}", parent, pin.SE3.Identity(), 0)
        offset = length
    tip = pin.SE3(np.eye(3), np.array([0.0, 0.0, axis_sign * lengths[-1]]))
    model.addFrame(pin.Frame("tip", parent, 0, tip, pin.FrameType.OP_FRAME))
    return model


@pytest.fixture(scope="session")
def three_r_arm() -> RobotModel:
    """The 3R robot of thesis §1.2.5: revolute-x joints, bars along z, y-up gravity."""
    model = serial_chain(pin.JointModelRX(), (BAR_LENGTH,) * 3, (BAR_MASS,) * 3, (BAR_INERTIA,) * 3)
    return RobotModel(model, gravity=(0.0, -9.81, 0.0))


@pytest.fixture(scope="session")
def pendulum() -> RobotModel:
    """A hanging 3-link pendulum (revolute-y, links 0.5 m, 1 kg), z-up gravity."""
    inertia = np.diag([1.0 * 0.5**2 / 12] * 2 + [1e-3])
    model = serial_chain(pin.JointModelRY(), (0.5,) * 3, (1.0,) * 3, (inertia,) * 3, axis_sign=-1.0)
    return RobotModel(model)


BALL_RADIUS = 0.1
BALL_MASS = 1.0


@pytest.fixture(scope="session")
def ball() -> RobotModel:
    """A free solid ball (r 0.1 m, 1 kg), z-up gravity."""
    inertia = pin.Inertia(BALL_MASS, np.zeros(3), np.eye(3) * 0.4 * BALL_MASS * BALL_RADIUS**2)
    return RobotModel(pin.Model(), objects=[FloatingBody("ball", inertia=inertia)])


BOX_HALF = np.array([0.15, 0.1, 0.05])
BOX_CORNERS = ("c1", "c2", "c3", "c4")


@pytest.fixture(scope="session")
def box() -> RobotModel:
    """A free 2 kg box of 0.3 × 0.2 × 0.1 m with frames at its four bottom corners."""
    signs = ((1, 1), (1, -1), (-1, 1), (-1, -1))
    frames = {
        name: pin.SE3(np.eye(3), np.array([sx * BOX_HALF[0], sy * BOX_HALF[1], -BOX_HALF[2]]))
        for name, (sx, sy) in zip(BOX_CORNERS, signs)
    }
    body = FloatingBody("box", inertia=box_inertia(2.0, tuple(2 * BOX_HALF)), frames=frames)
    return RobotModel(pin.Model(), objects=[body])


FOUR_BAR = (0.3, 0.4, 0.3)


@pytest.fixture(scope="session")
def four_bar() -> RobotModel:
    """Three bars on revolute-y joints from the origin; an anchor frame 0.4 m along x closes the loop."""
    inertias = tuple(np.diag([1.0 * length**2 / 12] * 2 + [1e-4]) for length in FOUR_BAR)
    model = serial_chain(pin.JointModelRY(), FOUR_BAR, (1.0, 1.0, 1.0), inertias)
    anchor = FixedBody("anchor", placement=pin.SE3(np.eye(3), np.array([FOUR_BAR[1], 0.0, 0.0])))
    return RobotModel(model, objects=[anchor])
