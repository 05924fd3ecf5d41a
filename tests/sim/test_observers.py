"""Observers: timings, energies against the model, the HDF5 log read back."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pinocchio as pin
import pytest

from wbc.exceptions import ConfigError
from wbc.sim import (
    EnergyMonitor,
    Hdf5Logger,
    JointLimits,
    Observer,
    PerfMonitor,
    Plane,
    Sphere,
    TorqueController,
    WeightController,
    World,
    simulate,
)
from wbc.sim.world import STEP_PARTS


def test_energy_monitor_matches_the_model(pendulum):
    world = World(pendulum, np.array([0.5, 0.2, -0.3]))
    world.add_controller(WeightController())
    energy = EnergyMonitor()
    simulate(world, np.linspace(0.0, 0.1, 11), [energy])
    assert energy.total.shape == (11,)
    pendulum.update(world.q, world.v)
    assert energy.kinetic[-1] == pytest.approx(0.5 * world.v @ pendulum.mass_matrix @ world.v, rel=1e-12)
    data = pendulum.model.createData()
    pin.centerOfMass(pendulum.model, data, world.q)
    assert energy.potential[-1] == pytest.approx(3.0 * 9.81 * data.com[0][2], rel=1e-9)
    assert energy.kinetic[0] == 0.0
    assert isinstance(energy, Observer)


def test_perf_monitor_times_every_part(pendulum):
    world = World(pendulum, np.array([0.5, 0.2, -0.3]))
    world.add_controller(WeightController())
    perf = PerfMonitor()
    simulate(world, np.linspace(0.0, 0.05, 6), [perf])
    stats = perf.statistics()
    for part in (*STEP_PARTS, "step", "loop"):
        assert len(perf.samples[part]) == 5 and stats[part]["median"] > 0.0
    assert stats["step"]["total"] == pytest.approx(sum(stats[p]["total"] for p in STEP_PARTS))
    assert "Gauss-Seidel" in perf.summary() and "model_update" in perf.summary()


class Zero:
    def update(self, q, v, t):
        return np.full(3, 0.5)


def test_hdf5_log_is_written_and_read_back(pendulum, ball, tmp_path):
    world = World(pendulum, np.array([0.5, 0.2, -0.3]))
    world.add_controller(WeightController())
    world.add_controller(TorqueController(Zero(), name="motors"))
    limits = world.add_constraint(JointLimits(["j0"], lower=[-0.2], upper=[0.6]))
    # the tip hangs 1.28 m below the pivot: the floor 8 mm under its ball, so the contact engages
    floor = Plane("floor", "universe", offset=-1.34)
    contact = world.add_contact(Sphere("tip_ball", "tip", radius=0.05), floor, mu=0.5)
    path = tmp_path / "run.h5"
    energy = EnergyMonitor()
    timeline = np.linspace(0.0, 0.2, 21)
    simulate(world, timeline, [Hdf5Logger(path, frames=["link0"]), energy])
    with h5py.File(path, "r") as file:
        assert file.attrs["format"] == "wbc.sim/1"
        assert json.loads(file.attrs["joint_names"]) == ["j0", "j1", "j2"]
        np.testing.assert_allclose(file["timeline"][:], timeline)
        np.testing.assert_allclose(file["q"][-1], world.q)
        np.testing.assert_allclose(file["v"][-1], world.v)
        np.testing.assert_allclose(file["energy/total"][:], energy.total)
        np.testing.assert_allclose(file["gforce"][-1], world.applied_gforce)
        np.testing.assert_allclose(file["controllers/motors/tau"][-1], [0.5, 0.5, 0.5])
        assert np.all(file["controllers/motors/tau"][0] == 0.0)  # row 0: no step yet
        np.testing.assert_allclose(file["constraints/joint_limits/force"][-1], limits.force)
        assert file["constraints/joint_limits/active"].dtype == bool
        assert file["constraints/tip_ball-floor/force"].shape == (21, 3)
        assert file["constraints/tip_ball-floor/active"][-1] == contact.is_active()
        assert file["constraints/tip_ball-floor/active"][:].any()  # the ball did touch the floor
        assert file["gauss_seidel/iterations"][-1] == world.gs_iterations
        pendulum.update(world.q, world.v)
        for frame in ("link0", "tip"):  # requested frame and the shape's frame
            np.testing.assert_allclose(
                file[f"frames/{frame}"][-1], pin.SE3ToXYZQUAT(pendulum.frame_placement(frame)), atol=1e-12
            )
        assert file["shapes/tip_ball"].attrs["kind"] == "Sphere"
        assert file["shapes/tip_ball"].attrs["radius"] == 0.05
        np.testing.assert_allclose(file["shapes/floor"].attrs["normal"], [0, 0, 1])


def test_hdf5_log_keeps_the_steps_done_before_an_error(pendulum, tmp_path):
    class Failing:
        def __init__(self):
            self.count = 0

        def update(self, q, v, t):
            self.count += 1
            return np.zeros(3) if self.count < 4 else np.full(3, np.nan)

    world = World(pendulum, np.array([0.5, 0.2, -0.3]))
    world.add_controller(TorqueController(Failing(), name="motors"))
    path = tmp_path / "partial.h5"
    with pytest.raises(ValueError, match="non-finite"):
        simulate(world, np.linspace(0.0, 1.0, 101), [Hdf5Logger(path)])
    with h5py.File(path, "r") as file:
        assert file["q"].shape == (4, 3)  # the initial state and three steps


def test_hdf5_log_records_added_channels_datasets_and_attributes(pendulum, tmp_path):
    world = World(pendulum, np.array([0.5, 0.2, -0.3]))
    world.add_controller(WeightController())
    logger = Hdf5Logger(tmp_path / "extra.h5")
    logger.add_channel("extra/time_squared", lambda: world.t ** 2)
    logger.add_channel("extra/q_copy", lambda: world.q, shape=(3,))
    logger.add_dataset("static/table", np.arange(6.0).reshape(2, 3), attrs={"unit": "m"})
    logger.attrs["experiment"] = "pendulum"
    logger.group_attrs["extra"] = {"unit": "s2"}
    with pytest.raises(ConfigError, match="already recorded"):
        logger.add_channel("extra/q_copy", lambda: world.q, shape=(3,))
    timeline = np.linspace(0.0, 0.1, 11)
    simulate(world, timeline, [logger])
    assert logger.rows == 11 and logger.series["extra/q_copy"].shape == (11, 3)
    with h5py.File(logger.path, "r") as file:
        np.testing.assert_allclose(file["extra/time_squared"][:], timeline ** 2, atol=1e-15)
        np.testing.assert_allclose(file["extra/q_copy"][:], file["q"][:])
        np.testing.assert_array_equal(file["static/table"][:], np.arange(6.0).reshape(2, 3))
        assert file["static/table"].attrs["unit"] == "m"
        assert file.attrs["experiment"] == "pendulum"
        assert file["extra"].attrs["unit"] == "s2"


def test_hdf5_channel_cannot_replace_a_layout_dataset(pendulum, tmp_path):
    world = World(pendulum, np.array([0.5, 0.2, -0.3]))
    logger = Hdf5Logger(tmp_path / "clash.h5")
    logger.add_channel("q", lambda: world.q, shape=(3,))
    with pytest.raises(ConfigError, match="collides"):
        simulate(world, np.linspace(0.0, 0.1, 11), [logger])
