"""The ZMP measured from soft-finger contact forces: a box resting on the floor."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from tests.sim.conftest import BOX_CORNERS, BOX_HALF
from wbc.exceptions import ConfigError
from wbc.sim import Plane, Point, WeightController, World, simulate
from wbc.sim.zmp_monitor import ZMPMonitor, measured_zmp

CENTRE = np.array([0.2, -0.1])


def resting_box(model, height: float = BOX_HALF[2], yaw: float = 0.3):
    q = model.neutral()
    rotation = pin.exp3(np.array([0.0, 0.0, yaw]))
    q[:7] = pin.SE3ToXYZQUAT(pin.SE3(rotation, np.r_[CENTRE, height]))
    world = World(model, q)
    world.add_controller(WeightController())
    floor = Plane("floor", "universe")
    contacts = [world.add_contact(Point(c, c), floor, mu=0.8, name=c) for c in BOX_CORNERS]
    return world, contacts


def test_a_resting_box_has_its_zmp_below_its_centre_of_mass(box):
    world, contacts = resting_box(box)
    monitor = ZMPMonitor(contacts)
    simulate(world, np.arange(0.0, 0.5 + 1e-9, 0.01), observers=[monitor])
    assert monitor.times.shape == (50,) and monitor.times[-1] == pytest.approx(0.5)
    assert np.all(monitor.supports == 4)
    assert np.abs(monitor.zmp - CENTRE).max() < 1e-6
    # the ZMP at the centre is the half width away from the long edges
    assert np.allclose(monitor.margin, BOX_HALF[1], atol=1e-6)
    zmp, polygon = measured_zmp(contacts)
    assert polygon.area == pytest.approx(4 * BOX_HALF[0] * BOX_HALF[1], rel=1e-6)
    assert np.allclose(polygon.centroid, CENTRE, atol=1e-6)


def test_a_box_in_the_air_has_no_zmp(box):
    world, contacts = resting_box(box, height=0.5)
    monitor = ZMPMonitor(contacts)
    simulate(world, [0.0, 0.01, 0.02], observers=[monitor])
    assert np.all(np.isnan(monitor.zmp)) and np.all(monitor.margin == -np.inf)
    assert np.all(monitor.supports == 0)
    assert measured_zmp(contacts) is None


def test_monitor_options_are_checked(box):
    with pytest.raises(ConfigError, match="SoftFingerContact"):
        ZMPMonitor([])
    _, contacts = resting_box(box)
    with pytest.raises(ConfigError, match="min_normal_force"):
        ZMPMonitor(contacts, min_normal_force=-1.0)
