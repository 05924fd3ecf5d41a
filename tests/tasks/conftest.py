"""Shared fixtures of the task tests: a robot state and a minimal decision layout."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from tests.conftest import random_configuration
from tests.serial_arm import serial_arm
from wbc.model import RobotModel

FD_STEP = 1e-6


class PointLayout:
    """X = [q̈, w_<frame> (3 per contact frame), τ]: the layout protocol of ``wbc.tasks``."""

    def __init__(self, model: RobotModel, contact_frames=()) -> None:
        self.model = model
        self._frames = dict.fromkeys(contact_frames)
        offset = model.nv
        self._slices = {}
        for frame in contact_frames:
            self._slices[frame] = slice(offset, offset + 3)
            offset += 3
        self._torque = slice(offset, offset + model.na)
        self.size = offset + model.na
        self.acceleration = slice(0, model.nv)

    @property
    def torque(self) -> slice:
        return self._torque

    def wrench(self, name: str) -> slice:
        return self._slices[name]

    def wrench_jacobian(self, name: str) -> np.ndarray:
        return self.model.frame_jacobian(name, "local_world_aligned")[:3]


@pytest.fixture
def icub_state(icub, rng):
    """The iCub updated at a random configuration and velocity."""
    q = random_configuration(icub, rng)
    v = rng.normal(scale=0.5, size=icub.nv)
    icub.update(q, v)
    return icub, q, v


@pytest.fixture
def arm():
    return serial_arm(gravity=(0.0, 0.0, 0.0))


def tangent_step(model: RobotModel, q: np.ndarray, v: np.ndarray, step: float) -> np.ndarray:
    """q ⊕ step·v on the configuration manifold."""
    return pin.integrate(model.model, q, step * v)
