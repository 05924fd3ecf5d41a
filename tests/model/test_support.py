"""ZMP of point forces and the support polygon: known answers and invariants."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.exceptions import DimensionError, NoSupportError, NonFiniteError
from wbc.model.icub import FOOT_CONTACTS
from wbc.model.support import SupportPolygon, zmp_from_point_forces

RECTANGLE = np.array([[0.0, 0.0, 0.0], [0.13, 0.0, 0.0], [0.13, 0.054, 0.0], [0.0, 0.054, 0.0]])


def test_equal_normal_forces_at_the_corners_put_the_zmp_at_the_centroid():
    forces = np.tile([0.0, 0.0, 50.0], (4, 1))
    assert np.allclose(zmp_from_point_forces(RECTANGLE, forces), [0.065, 0.027], atol=1e-12)


def test_zmp_is_the_force_weighted_mean_of_the_points_for_vertical_forces(rng):
    points = np.column_stack([rng.uniform(-1, 1, (6, 2)), np.zeros(6)])
    normal = rng.uniform(1.0, 100.0, 6)
    forces = np.column_stack([np.zeros((6, 2)), normal])
    expected = (normal[:, None] * points[:, :2]).sum(axis=0) / normal.sum()
    assert np.allclose(zmp_from_point_forces(points, forces), expected, atol=1e-12)


def test_zmp_has_no_horizontal_moment_for_any_forces(rng):
    points = rng.uniform(-0.3, 0.3, (5, 3))
    forces = np.column_stack([rng.normal(scale=20.0, size=(5, 2)), rng.uniform(10.0, 80.0, 5)])
    height = 0.07
    zmp = zmp_from_point_forces(points, forces, height)
    about_zmp = np.cross(points - np.r_[zmp, height], forces).sum(axis=0)
    assert np.allclose(about_zmp[:2], 0.0, atol=1e-10)


def test_tangential_forces_on_raised_points_shift_the_zmp_as_a_lever():
    # one point 0.1 m above the plane pushing down 100 N and sideways 10 N along x:
    # the moment about the plane's point below it is 10 N · 0.1 m, the ZMP moves 1 cm along x
    zmp = zmp_from_point_forces([[0.0, 0.0, 0.1]], [[10.0, 0.0, 100.0]], height=0.0)
    assert np.allclose(zmp, [-0.01, 0.0], atol=1e-12)


def test_zmp_without_normal_force_is_refused():
    with pytest.raises(NoSupportError, match="normal force"):
        zmp_from_point_forces(RECTANGLE, np.tile([1.0, 0.0, 0.0], (4, 1)))
    with pytest.raises(NoSupportError):
        zmp_from_point_forces(RECTANGLE, np.tile([0.0, 0.0, -1.0], (4, 1)))


def test_zmp_rejects_bad_shapes_and_values():
    with pytest.raises(DimensionError, match="forces"):
        zmp_from_point_forces(RECTANGLE, np.ones((3, 3)))
    with pytest.raises(DimensionError, match="points"):
        zmp_from_point_forces(RECTANGLE[:, :2], np.ones((4, 3)))
    with pytest.raises(NonFiniteError, match="forces"):
        zmp_from_point_forces(RECTANGLE, np.full((4, 3), np.nan))


def test_hull_keeps_the_extreme_points_counter_clockwise(rng):
    inner = rng.uniform(0.01, 0.04, (10, 2))
    polygon = SupportPolygon.from_points(np.vstack([RECTANGLE[:, :2], inner]))
    assert polygon.vertices.shape == (4, 2)
    assert polygon.area == pytest.approx(0.13 * 0.054, rel=1e-12)
    assert np.allclose(polygon.centroid, [0.065, 0.027], atol=1e-12)


def test_centroid_is_the_area_centroid_not_the_vertex_mean():
    triangle_and_point = SupportPolygon.from_points([[0, 0], [3, 0], [0, 3], [0.1, 0.0]])
    assert np.allclose(triangle_and_point.centroid, [1.0, 1.0], atol=1e-12)
    pentagon = SupportPolygon.from_points([[0, 0], [2, 0], [2, 2], [0, 2], [1, 2.001]])
    assert np.allclose(pentagon.centroid[0], 1.0, atol=1e-9)


def test_signed_distance_inside_outside_and_on_the_edge():
    polygon = SupportPolygon.from_points(RECTANGLE)
    assert polygon.signed_distance([0.065, 0.027]) == pytest.approx(0.027, abs=1e-12)
    assert polygon.signed_distance([0.01, 0.027]) == pytest.approx(0.01, abs=1e-12)
    assert polygon.signed_distance([0.13, 0.02]) == pytest.approx(0.0, abs=1e-12)
    assert polygon.signed_distance([0.2, 0.027]) == pytest.approx(-0.07, abs=1e-12)
    # outside a corner: Euclidean distance to the vertex
    assert polygon.signed_distance([0.16, 0.094]) == pytest.approx(-0.05, abs=1e-12)
    many = polygon.signed_distance(np.array([[0.065, 0.027, 1.0], [0.2, 0.027, 0.0]]))
    assert np.allclose(many, [0.027, -0.07], atol=1e-12)


def test_contains_with_margin_shrinks_and_grows_the_polygon():
    polygon = SupportPolygon.from_points(RECTANGLE)
    point = [0.12, 0.027]  # 1 cm from the front edge
    assert polygon.contains(point)
    assert polygon.contains(point, margin=0.009)
    assert not polygon.contains(point, margin=0.011)
    assert not polygon.contains([0.135, 0.027])
    assert polygon.contains([0.135, 0.027], margin=-0.006)
    assert list(polygon.contains(np.array([[0.06, 0.02], [0.5, 0.5]]))) == [True, False]


def test_two_feet_make_one_hull_around_the_gap():
    left = RECTANGLE[:, :2] + [0.0, -0.1]
    right = RECTANGLE[:, :2] + [0.0, 0.05]
    polygon = SupportPolygon.from_points(np.vstack([left, right]))
    assert polygon.contains([0.065, 0.0])  # between the feet
    assert polygon.area == pytest.approx(0.13 * (0.104 + 0.1), rel=1e-12)  # y from −0.1 to 0.104


def test_collinear_points_make_a_segment_with_no_interior():
    segment = SupportPolygon.from_points([[0, 0], [1, 0], [0.5, 0], [0.2, 0]])
    assert segment.vertices.shape == (2, 2)
    assert segment.area == 0.0
    assert segment.signed_distance([0.5, 0.0]) == pytest.approx(0.0, abs=1e-12)
    assert segment.signed_distance([0.5, 0.3]) == pytest.approx(-0.3, abs=1e-12)
    assert not segment.contains([0.5, 0.0], margin=1e-6)
    single = SupportPolygon.from_points([[0.2, 0.1, 0.0]])
    assert single.signed_distance([0.2, 0.4]) == pytest.approx(-0.3, abs=1e-12)


def test_hull_of_the_icub_soles_contains_the_feet_centres(icub):
    icub.update(icub.configuration(), np.zeros(icub.nv))
    names = [name for feet in FOOT_CONTACTS.values() for name in feet]
    corners = np.array([icub.frame_position(name) for name in names])
    polygon = SupportPolygon.from_points(corners)
    for sole in FOOT_CONTACTS:
        assert polygon.signed_distance(icub.frame_position(sole)) > 0.02


def test_from_points_rejects_bad_shapes():
    with pytest.raises(DimensionError, match="points"):
        SupportPolygon.from_points(np.ones((3, 4)))
    with pytest.raises(DimensionError, match="points"):
        SupportPolygon.from_points(np.ones((0, 2)))


def test_signed_distance_agrees_with_a_triangulation_of_the_hull(rng):
    from scipy.spatial import Delaunay

    for _ in range(10):
        polygon = SupportPolygon.from_points(rng.uniform(-0.2, 0.2, (8, 2)))
        probes = rng.uniform(-0.3, 0.3, (100, 2))
        distance = polygon.signed_distance(probes)
        inside = Delaunay(polygon.vertices).find_simplex(probes) >= 0
        clear = np.abs(distance) > 1e-9
        assert np.array_equal(distance[clear] > 0.0, inside[clear])
        # |distance| is the distance to the boundary, sampled densely along the edges
        s = np.linspace(0.0, 1.0, 1001)[:, None, None]  # edges ≤ 0.57 m: spacing ≤ 0.6 mm
        edges = polygon.vertices + s * (np.roll(polygon.vertices, -1, axis=0) - polygon.vertices)
        samples = edges.reshape(-1, 2)
        nearest = np.linalg.norm(probes[:, None, :] - samples[None], axis=2).min(axis=1)
        assert np.all(nearest - np.abs(distance) >= -1e-12)  # never beyond the boundary
        assert np.allclose(np.abs(distance), nearest, atol=3e-4)
