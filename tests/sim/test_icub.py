"""The iCub dropped 1 cm onto the floor on its eight foot contacts, torques zero (acceptance 5)."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.model.icub import FOOT_CONTACTS, SOLE_DEPTH, root_on_floor
from wbc.sim import JointLimits, Plane, Point, TorqueController, WeightController, World

FOOT_POINTS = FOOT_CONTACTS["l_sole"] + FOOT_CONTACTS["r_sole"]


class ZeroTorque:
    def __init__(self, na: int):
        self.na = na

    def update(self, q, v, t):
        return np.zeros(self.na)


@pytest.mark.parametrize("dt", [0.01, 0.001])
def test_dropped_icub_stays_on_the_floor(icub, dt):
    """Unactuated, it lands, crouches to its joint limits and tips over; its feet never sink."""
    world = World(icub, icub.configuration(root=root_on_floor(SOLE_DEPTH + 0.01)))
    world.add_controller(WeightController())
    motors = world.add_controller(TorqueController(ZeroTorque(icub.na), name="motors"))
    world.add_constraint(JointLimits())  # the URDF's, as any simulator of this robot enforces
    floor = Plane("floor", "universe")
    contacts = [world.add_contact(Point(frame, frame), floor, mu=0.8) for frame in FOOT_POINTS]
    lowest, landed = np.inf, False
    for _ in range(int(round(1.0 / dt))):
        world.step(dt)
        assert np.all(np.isfinite(world.q)) and np.all(np.isfinite(world.v))
        icub.update(world.q, world.v)
        heights = [icub.frame_position(frame)[2] for frame in FOOT_POINTS]
        lowest = min(lowest, *heights)
        landed = landed or any(c.normal_force > 0.0 for c in contacts)
    assert landed
    assert lowest > -2e-3
    assert np.all(motors.tau == 0.0)
    assert world.t == pytest.approx(1.0)
