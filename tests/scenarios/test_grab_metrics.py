"""The grab metric set's geometry (wbc.scenarios.metric_sets.grab): corners, tilt, objects."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
import yaml

from tests.scenarios.conftest import standing_document
from wbc.exceptions import ConfigError
from wbc.model import FixedBody, RobotModel
from wbc.model.shapes import Box
from wbc.scenarios import Experiment
from wbc.scenarios.metric_sets.grab import box_corners, tilt

BOX = {"name": "box", "joint": "free", "mass": 0.1, "geometry": {"kind": "box", "size": [0.1, 0.2, 0.3]},
       "pose": {"position": [-0.3, 0.0, 0.75]}, "frames": {"c": {"position": [0.0, 0.0, -0.15]}}}
TABLE = {"name": "table", "geometry": {"kind": "box", "size": [0.3, 0.6, 0.04]},
         "pose": {"position": [-0.3, 0.0, 0.58]}}


def test_the_corners_of_a_turned_box_span_its_rotated_extents():
    placement = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, math.pi / 2), np.array([1.0, 2.0, 3.0]))
    model = RobotModel.icub(objects=[FixedBody("crate", placement)])
    model.update(model.neutral(), np.zeros(model.nv))
    corners = box_corners(model, Box("crate", "crate", half_extents=(0.1, 0.2, 0.3)))
    assert corners.shape == (8, 3)
    # turned a quarter about z: the x extent is the box's y half-extent and vice versa
    np.testing.assert_allclose(corners.min(axis=0), [0.8, 1.9, 2.7], atol=1e-12)
    np.testing.assert_allclose(corners.max(axis=0), [1.2, 2.1, 3.3], atol=1e-12)


def test_the_tilt_is_the_angle_of_the_frames_z_axis_from_its_start():
    start = pin.rpy.rpyToMatrix(0.0, 0.0, 0.7)  # a yaw alone tilts nothing
    assert tilt(pin.rpy.rpyToMatrix(0.0, 0.0, -1.0) @ start, start) == pytest.approx(0.0, abs=1e-12)
    leaned = pin.rpy.rpyToMatrix(0.3, 0.0, 0.0) @ pin.rpy.rpyToMatrix(0.0, 0.2, 0.0) @ start
    expected = math.acos(math.cos(0.3) * math.cos(0.2))  # z axis of R_x(0.3) R_y(0.2)
    assert tilt(leaned, start) == pytest.approx(expected, abs=1e-12)


def _experiment(tmp_path, objects, contacts):
    document = standing_document(duration=0.1, expect={})
    document["environment"] = {"objects": objects}
    document["simulation"]["contacts"] += contacts
    document["outputs"] = {"metrics": ["grab"]}
    path = tmp_path / "grab.yaml"
    path.write_text(yaml.safe_dump(document))
    return Experiment.from_file(path)


def test_a_box_resting_on_a_table_measures_no_lift_and_no_target(tmp_path):
    experiment = _experiment(tmp_path, [TABLE, BOX], [{"frames": ["c"], "against": "table"}])
    metrics = experiment.run(tmp_path / "run", plots=False).metrics
    # the box (bottom at 0.6 m) rests on the table's top face (0.58 + 0.02 m)
    assert metrics["box_lift"] == pytest.approx(0.0, abs=1e-4)
    assert abs(metrics["box_rise"]) < 1e-4 and metrics["box_final_speed"] < 0.01
    assert metrics["box_target_error"] is None  # no frame box_target: NaN, null in JSON
    assert metrics["closure_violation"] == 0.0 and metrics["grasp_time"] is None


@pytest.mark.parametrize("objects, contacts, message", [
    ([TABLE], [], "exactly one free object"),
    ([TABLE, BOX, {**BOX, "name": "other", "frames": {}}], [], "exactly one free object"),
    ([TABLE, BOX], [], "against one object"),
])
def test_the_box_and_its_table_must_be_unambiguous(tmp_path, objects, contacts, message):
    experiment = _experiment(tmp_path, objects, contacts)
    with pytest.raises(ConfigError, match=message):
        experiment.run(None, plots=False)
