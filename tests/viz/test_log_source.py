"""Log sources: a finished HDF5 log read once, a running simulation's logger, missing groups."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest

from tests.serial_arm import serial_arm
from wbc.exceptions import ConfigError
from wbc.sim import Hdf5Logger, World
from wbc.viz import RUNNER_GROUPS, Hdf5LogSource, LiveLogSource

STANDING_ROWS = 31  # 0.3 s at dt 0.01, the initial state included


def test_finished_log_holds_every_dataset_and_attribute(standing_log):
    source = Hdf5LogSource(standing_log)
    assert source.rows == STANDING_ROWS
    np.testing.assert_allclose(source.timeline, np.arange(STANDING_ROWS) * 0.01, atol=1e-12)
    with h5py.File(standing_log, "r") as file:
        np.testing.assert_array_equal(source.series["q"], file["q"][()])
        force = "constraints/lf1/force"
        np.testing.assert_array_equal(source.series[force], file[force][()])
        assert source.joint_names == tuple(json.loads(file.attrs["joint_names"]))
    assert source.series["q"].shape == (STANDING_ROWS, 39)
    assert source.joint_names[0] == "root_joint" and len(source.joint_names) == 33
    assert source.urdf_path is not None and source.urdf_path.name == "icub.urdf"
    assert source.children("control/tasks") == ("com", "posture", "r_hand")
    assert source.group_attrs["control/tasks/r_hand"]["type"] == "FrameTask"
    assert source.group_attrs["scene/objects/box"]["geometry"] == "box"
    np.testing.assert_allclose(source.group_attrs["scene/objects/box"]["size"], [0.3, 0.3, 0.3])
    assert source.floor_height == 0.0
    # a standing run has every runner group but the walking one
    assert source.missing_groups() == ("walking/footsteps",)


def test_missing_groups_of_an_older_log_are_named(edited_log):
    def strip(file: h5py.File) -> None:
        for group in ("control", "com", "zmp", "support_polygon", "scene", "events"):
            del file[group]

    source = Hdf5LogSource(edited_log(strip))
    assert set(source.missing_groups()) == set(RUNNER_GROUPS)
    assert not source.has("com") and source.has("constraints/lf1")
    assert source.children("control/tasks") == ()
    assert source.floor_height == 0.0  # no /scene/floor: the floor at z = 0


def test_row_at_gives_the_last_row_not_after_a_time(standing_log):
    source = Hdf5LogSource(standing_log)
    assert source.row_at(0.0) == 0
    assert source.row_at(0.0149) == 1
    assert source.row_at(0.02 + 1e-12) == 2
    assert source.row_at(-1.0) == 0
    assert source.row_at(99.0) == STANDING_ROWS - 1


def test_files_that_are_not_run_logs_are_refused(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        Hdf5LogSource(tmp_path / "none.h5")
    (tmp_path / "text.h5").write_text("not hdf5")
    with pytest.raises(ConfigError, match="not an HDF5 file"):
        Hdf5LogSource(tmp_path / "text.h5")
    with h5py.File(tmp_path / "other.h5", "w") as file:
        file["timeline"] = np.zeros(3)
    with pytest.raises(ConfigError, match="no /q"):
        Hdf5LogSource(tmp_path / "other.h5")


def test_live_source_shows_the_loggers_rows_as_they_are_recorded(tmp_path):
    """The arrays are the logger's own (no copy), rows follow its progress, attrs are the file's."""
    model = serial_arm()
    world = World(model, q=np.array([0.2, -0.4, 0.8]))
    logger = Hdf5Logger(tmp_path / "arm.h5", frames=["end_effector"])
    logger.attrs["experiment"] = "arm"
    source = LiveLogSource(logger)
    assert not source.ready and source.rows == 0
    timeline = np.arange(6) * 0.01
    logger.init(world, timeline)
    source.attach(world)
    assert source.ready and source.rows == 1
    for step in range(1, 4):
        world.step(0.01)
        world.t = timeline[step]
        logger.update(0.01)
        assert source.rows == step + 1
        np.testing.assert_array_equal(source.series["q"][step], world.q)
        np.testing.assert_allclose(source.timeline, timeline[: step + 1])
    assert source.series["q"] is logger.series["q"]
    assert source.row_at(1.0) == 3  # the last row filled, not the preallocated end
    logger.finish()
    finished = Hdf5LogSource(tmp_path / "arm.h5")
    for key in ("format", "nq", "nv", "na", "joint_names", "actuated_joint_names", "urdf_path",
                "experiment"):
        assert np.all(np.asarray(source.attrs[key]) == np.asarray(finished.attrs[key])), key
    np.testing.assert_allclose(source.attrs["gravity"], finished.attrs["gravity"])
