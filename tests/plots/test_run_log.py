"""RunLog: read-only arrays, attributes, events, and errors naming what is missing."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from tests.plots.conftest import COM_RAMP, DT, DURATION
from wbc.exceptions import ConfigError, MissingDataError
from wbc.plots import RunLog


def test_reads_the_timeline_names_and_events(standing_log):
    with RunLog(standing_log) as log:
        steps = int(round(DURATION / DT))
        np.testing.assert_allclose(log.timeline, np.arange(steps + 1) * DT, atol=1e-12)
        assert log.experiment == "standing"
        assert len(log.actuated_joint_names) == 32 and log.actuated_joint_names[0] == "l_hip_pitch"
        assert [(e["t"], e["event"]) for e in log.events] == [(COM_RAMP[0], "balance")]
        assert log.children("/control/tasks") == ["com", "posture", "reach", "spine"]
        assert log.series("/control/tau").shape == (steps + 1, 32)


def test_opens_read_only(standing_log):
    with RunLog(standing_log) as log:
        with pytest.raises((OSError, ValueError)):
            log._file.create_dataset("scratch", data=np.zeros(1))


def test_missing_dataset_names_it(standing_log):
    with RunLog(standing_log) as log:
        assert not log.has("/walking/footsteps")
        with pytest.raises(MissingDataError, match="'/walking/footsteps'") as error:
            log.series("walking/footsteps")
        assert error.value.dataset == "/walking/footsteps"
        assert isinstance(error.value, ConfigError)
        assert log.children("/nothing") == [] and log.attrs("/nothing") == {}


def test_experiment_name_falls_back_to_the_folder(edited_log):
    path = edited_log(lambda file: file.attrs.__delitem__("experiment"))
    with RunLog(path) as log:
        assert log.experiment == path.parent.name
        assert log.events  # the rest is still read


def test_rejects_a_missing_file_and_a_non_hdf5_file(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        RunLog(tmp_path / "absent.h5")
    text = tmp_path / "log.h5"
    text.write_text("not hdf5")
    with pytest.raises(ConfigError, match="not an HDF5 file"):
        RunLog(text)


def test_a_group_is_not_a_dataset(standing_log):
    with RunLog(standing_log) as log:
        assert log.has_group("/control") and not log.has("/control")
        with h5py.File(standing_log, "r") as file:
            assert isinstance(file["/control"], h5py.Group)
