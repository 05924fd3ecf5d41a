"""CoM/ZMP plot: top view with supports and footsteps (forward to the right), x and y vs time."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest

from wbc.exceptions import MissingDataError
from wbc.model.icub import FOOT_CONTACTS
from wbc.model.support import SupportPolygon
from wbc.plots import RunLog, com_zmp_figure, sole_outline
from wbc.plots.com_zmp import SOLE_LENGTH, SOLE_WIDTH, polygon_rows, support_extent


def _sole_poses(log: RunLog, row: int = 0) -> dict[str, pin.SE3]:
    return {sole: pin.XYZQUATToSE3(log.series(f"/frames/{sole}")[row]) for sole in FOOT_CONTACTS}


def _yaw(pose: pin.SE3) -> float:
    return float(np.arctan2(pose.rotation[1, 0], pose.rotation[0, 0]))


def test_sole_outline_is_the_foot_contact_rectangle(standing_log):
    """At the soles' pose, the outline's corners are the four contact points of each foot."""
    with RunLog(standing_log) as log:
        for sole, pose in _sole_poses(log).items():
            outline = sole_outline(*pose.translation[:2], _yaw(pose))
            points = np.array([log.series(f"/frames/{p}")[0, :2] for p in FOOT_CONTACTS[sole]])
            distances = np.linalg.norm(outline[:, None, :] - points[None, :, :], axis=2)
            assert distances.min(axis=1).max() < 1e-6  # each corner is a contact point
    sides = np.linalg.norm(np.diff(np.vstack([outline, outline[:1]]), axis=0), axis=1)
    np.testing.assert_allclose(sorted(sides), [SOLE_WIDTH] * 2 + [SOLE_LENGTH] * 2, atol=1e-12)
    turned = sole_outline(0.0, 0.0, np.pi / 2)  # heading +y: the long side along y
    np.testing.assert_allclose(np.ptp(turned, axis=0), [SOLE_WIDTH, SOLE_LENGTH], atol=1e-12)


def test_support_extent_and_instants():
    polygons = np.full((4, 3, 2), np.nan)
    polygons[1, :2] = [[0.0, 1.0], [2.0, -1.0]]
    polygons[3] = [[-1.0, 0.0], [1.0, 0.5], [0.0, 3.0]]
    low, high = support_extent(polygons, 1)
    np.testing.assert_array_equal(low[[1, 3]], [-1.0, 0.0])
    np.testing.assert_array_equal(high[[1, 3]], [1.0, 3.0])
    assert np.isnan(low[[0, 2]]).all() and np.isnan(high[[0, 2]]).all()
    assert polygon_rows(polygons) == [1, 3]
    assert polygon_rows(np.full((5, 3, 2), np.nan)) == []


def test_axes_carry_com_zmp_and_supports(standing_log):
    with RunLog(standing_log) as log:
        com, zmp, timeline = log.series("/com"), log.series("/zmp"), log.timeline
        polygons = log.series("/support_polygon")
        figure = com_zmp_figure(log)
    plane, along_x, along_y = figure.axes
    lines = {line.get_label(): line for line in plane.get_lines()}
    np.testing.assert_array_equal(lines["CoM (ground projection)"].get_xydata(), com[:, :2])
    np.testing.assert_array_equal(lines["ZMP"].get_xydata(), zmp[1:, :2])
    # a true top view with the iCub facing −x: both axes reversed
    assert plane.get_xlim()[0] > plane.get_xlim()[1] and plane.get_ylim()[0] > plane.get_ylim()[1]
    outlines = plane.patches
    rows = polygon_rows(polygons)
    assert len(outlines) == len(rows) == 4
    for patch, row in zip(outlines, rows):
        vertices = polygons[row][np.isfinite(polygons[row, :, 0])]
        np.testing.assert_allclose(patch.get_xy()[: len(vertices)], vertices)
    for axis, ax in enumerate((along_x, along_y)):
        series = {line.get_label(): line for line in ax.get_lines()}
        np.testing.assert_array_equal(series["CoM"].get_ydata(), com[:, axis])
        np.testing.assert_array_equal(series["ZMP"].get_ydata()[1:], zmp[1:, axis])
        assert ax.get_ylabel() == f"{'xy'[axis]} [m]"
    assert along_y.get_xlabel() == "time [s]"
    # the measured ZMP of a robot that stands stays inside its support polygon: it does not
    # tip (measured: 12 mm from the front edge at the closest, when the CoM task takes over)
    margins = [SupportPolygon(polygon[np.isfinite(polygon[:, 0])]).signed_distance(point[:2])
               for polygon, point in zip(polygons[1:], zmp[1:])]
    assert min(margins) > 5e-3
    assert timeline.size == com.shape[0]


@pytest.mark.parametrize("feet_on", ["walking/footsteps", "walking"])
def test_footsteps_are_drawn_as_turned_soles(edited_log, feet_on):
    steps = np.array([[0.02, -0.07, np.pi, 0.5], [-0.06, 0.07, np.pi - 0.3, 1.0],
                      [-0.14, -0.07, np.pi - 0.6, 1.5]])

    def add_footsteps(file):
        file.create_dataset("walking/footsteps", data=steps)
        file[feet_on].attrs["feet"] = json.dumps(["left", "right", "left"])

    with RunLog(edited_log(add_footsteps)) as log:
        plane = com_zmp_figure(log).axes[0]
    soles = [patch for patch in plane.patches if patch.get_linestyle() == "--"]
    assert len(soles) == len(steps)
    for patch, (x, y, yaw, _) in zip(soles, steps):
        np.testing.assert_allclose(patch.get_xy()[:4], sole_outline(x, y, yaw), atol=1e-12)
    labels = plane.get_legend_handles_labels()[1]
    assert labels.count("left footsteps (touch-down time)") == 1
    assert labels.count("right footsteps (touch-down time)") == 1
    assert [text.get_text() for text in plane.texts] == ["0.50 s", "1.00 s", "1.50 s"]


def test_missing_com_names_the_dataset_and_missing_zmp_is_said(edited_log):
    with RunLog(edited_log(lambda file: file.__delitem__("com"))) as log:
        with pytest.raises(MissingDataError, match="'/com'"):
            com_zmp_figure(log)

    def strip(file):
        del file["zmp"], file["support_polygon"]

    with RunLog(edited_log(strip)) as log:
        figure = com_zmp_figure(log)
    assert [line.get_label() for line in figure.axes[1].get_lines()] == ["CoM"]
    assert any("/zmp" in text.get_text() and "/support_polygon" in text.get_text()
               for text in figure.texts)
