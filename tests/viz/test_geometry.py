"""Pose conversion, force-arrow scaling and floor outlines of the overlays."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc.exceptions import DimensionError
from wbc.viz.geometry import (
    footprint_segments,
    force_arrow_segments,
    polygon_outline_segments,
    split_pose,
    wxyz_from_xyzw,
)


def test_logged_pose_becomes_position_and_scalar_first_quaternion():
    rotation = pin.utils.rpyToMatrix(0.3, -0.2, 1.1)
    pose = pin.SE3ToXYZQUAT(pin.SE3(rotation, np.array([0.1, -0.2, 0.3])))  # xyz + quaternion xyzw
    position, wxyz = split_pose(pose)
    np.testing.assert_allclose(position, [0.1, -0.2, 0.3])
    w, x, y, z = wxyz
    np.testing.assert_allclose(pin.Quaternion(w, x, y, z).toRotationMatrix(), rotation, atol=1e-12)
    # a 90° turn about z: xyzw (0, 0, s, c) → wxyz (c, 0, 0, s)
    s = np.sqrt(0.5)
    np.testing.assert_allclose(wxyz_from_xyzw([0.0, 0.0, s, s * 1.0]), [s, 0.0, 0.0, s])
    batch = np.array([[1.0, 2.0, 3.0, 4.0]] * 2)
    np.testing.assert_allclose(wxyz_from_xyzw(batch), [[4.0, 1.0, 2.0, 3.0]] * 2)


def test_bad_pose_shapes_name_what_was_expected():
    with pytest.raises(DimensionError, match=r"\(7,\)"):
        split_pose(np.zeros(6))
    with pytest.raises(DimensionError, match="4 entries"):
        wxyz_from_xyzw(np.zeros(3))


def test_force_arrows_start_at_the_points_and_scale_with_the_force():
    points = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.2, 0.0, 0.0], [0.3, 0.0, 0.0]])
    forces = np.array([[0.0, 0.0, 40.0], [3.0, -4.0, 12.0], [0.0, 0.0, 0.0], [np.nan, 0.0, 1.0]])
    segments, shown = force_arrow_segments(points, forces, metres_per_newton=0.005)
    np.testing.assert_array_equal(shown, [0, 1])  # zero and NaN forces get no arrow
    np.testing.assert_allclose(segments[:, 0], points[:2])
    lengths = np.linalg.norm(segments[:, 1] - segments[:, 0], axis=1)
    np.testing.assert_allclose(lengths, [0.2, 0.065], rtol=1e-12)  # 0.005 m/N × (40 N, 13 N)
    np.testing.assert_allclose(segments[1, 1] - segments[1, 0], 0.005 * forces[1], rtol=1e-12)
    doubled, _ = force_arrow_segments(points, forces, metres_per_newton=0.01)
    np.testing.assert_allclose(doubled[:, 1] - doubled[:, 0], 2 * (segments[:, 1] - segments[:, 0]))


def test_force_arrows_reject_mismatched_inputs():
    with pytest.raises(DimensionError):
        force_arrow_segments(np.zeros((3, 3)), np.zeros((2, 3)), 0.01)
    with pytest.raises(ValueError, match="positive"):
        force_arrow_segments(np.zeros((1, 3)), np.ones((1, 3)), 0.0)


def test_support_polygon_outline_closes_over_its_finite_vertices():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [np.nan, np.nan]])
    segments = polygon_outline_segments(square, height=0.01)
    assert segments.shape == (4, 2, 3)
    np.testing.assert_allclose(segments[:, :, 2], 0.01)
    # each side ends where the next one starts
    np.testing.assert_allclose(segments[:, 1, :2], np.roll(square[:4], -1, axis=0))
    assert polygon_outline_segments(square[[0, 1, 4]], 0.0).shape == (1, 2, 3)  # an edge
    assert polygon_outline_segments(square[[0, 4]], 0.0).shape == (0, 2, 3)  # a point: nothing


def test_footprints_are_rectangles_turned_by_the_yaw():
    footsteps = np.array([[1.0, 2.0, np.pi / 2, 0.5]])
    segments = footprint_segments(footsteps, length=0.2, width=0.1, height=0.0)
    assert segments.shape == (4, 2, 3)
    corners = segments[:, 0, :2]
    np.testing.assert_allclose(corners.mean(axis=0), [1.0, 2.0], atol=1e-12)
    sides = np.linalg.norm(segments[:, 1] - segments[:, 0], axis=1)
    np.testing.assert_allclose(sorted(sides), [0.1, 0.1, 0.2, 0.2], atol=1e-12)
    # turned a quarter: the 0.2 m length lies along y
    np.testing.assert_allclose(np.ptp(corners, axis=0), [0.1, 0.2], atol=1e-12)
