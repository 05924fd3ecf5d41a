"""Shapes: signed distances of every supported pair against analytic values and derivatives."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from tests.conftest import random_configuration
from wbc import ConfigError, UnknownNameError, UnsupportedPairError
from wbc.model import (
    Box,
    Cylinder,
    Plane,
    Point,
    Sphere,
    check_pair,
    is_supported_pair,
    model_shape_distance,
    point_jacobian,
    shape_distance,
)
from wbc.model.shapes import check_frame, normal_basis

IDENTITY = pin.SE3.Identity()


def at(x: float, y: float, z: float, rotation: np.ndarray | None = None) -> pin.SE3:
    return pin.SE3(np.eye(3) if rotation is None else rotation, np.array([x, y, z], dtype=float))


def random_pose(rng: np.random.Generator) -> pin.SE3:
    return pin.SE3(pin.exp3(rng.normal(size=3)), rng.uniform(-0.5, 0.5, 3))


# --- analytic cases ----------------------------------------------------------------------


def test_point_above_a_tilted_plane():
    tilt = pin.exp3(np.array([0.3, 0.0, 0.0]))  # plane frame rotated about x
    plane = Plane("slope", "universe", normal=(0, 0, 2), offset=0.1)
    point = Point("p", "p")
    pose_plane = pin.SE3(tilt, np.array([0.0, 0.0, 0.5]))
    normal_world = tilt[:, 2]
    position = np.array([0.2, -0.3, 1.0])
    expected = normal_world @ (position - pose_plane.translation) - 0.1
    result = shape_distance(point, at(*position), plane, pose_plane)
    assert result.distance == pytest.approx(expected, abs=1e-12)
    np.testing.assert_allclose(result.normal, -normal_world, atol=1e-12)
    np.testing.assert_allclose(result.point_b, position - expected * normal_world, atol=1e-12)
    assert normal_world @ (result.point_b - pose_plane.translation) == pytest.approx(0.1)


def test_sphere_penetrating_a_floor():
    floor = Plane("floor", "universe")
    ball = Sphere("ball", "ball", radius=0.1)
    result = shape_distance(ball, at(1.0, 2.0, 0.07), floor, IDENTITY)
    assert result.distance == pytest.approx(-0.03, abs=1e-12)
    np.testing.assert_allclose(result.point_a, [1.0, 2.0, -0.03], atol=1e-12)
    np.testing.assert_allclose(result.point_b, [1.0, 2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(result.normal, [0.0, 0.0, -1.0], atol=1e-12)


def test_sphere_against_sphere_and_point_against_sphere():
    a, b = Sphere("a", "a", radius=0.2), Sphere("b", "b", radius=0.3)
    result = shape_distance(a, at(0, 0, 0), b, at(0.3, 0.4, 0.0))  # centres 0.5 apart
    assert result.distance == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(result.normal, [0.6, 0.8, 0.0], atol=1e-12)
    np.testing.assert_allclose(result.point_a, [0.12, 0.16, 0.0], atol=1e-12)
    np.testing.assert_allclose(result.point_b, [0.3 - 0.18, 0.4 - 0.24, 0.0], atol=1e-12)
    inside = shape_distance(Point("p", "p"), at(0.1, 0, 0), b, at(0, 0, 0))
    assert inside.distance == pytest.approx(-0.2)
    np.testing.assert_allclose(inside.point_b, [0.3, 0, 0], atol=1e-12)
    np.testing.assert_allclose(inside.normal, [-1, 0, 0], atol=1e-12)


BOX = Box("seat", "seat", half_extents=(0.2, 0.1, 0.05))


@pytest.mark.parametrize(
    ("position", "distance", "closest"),
    [
        ((0.05, 0.02, 0.25), 0.2, (0.05, 0.02, 0.05)),  # above the top face
        ((0.5, 0.5, 0.0), np.hypot(0.3, 0.4), (0.2, 0.1, 0.0)),  # beyond a vertical edge
        ((0.3, -0.2, -0.15), np.sqrt(0.01 + 0.01 + 0.01), (0.2, -0.1, -0.05)),  # corner
        ((0.05, 0.0, 0.04), -0.01, (0.05, 0.0, 0.05)),  # inside, nearest the top face
        ((-0.19, 0.0, 0.0), -0.01, (-0.2, 0.0, 0.0)),  # inside, nearest the −x face
    ],
)
def test_point_against_a_rotated_box(position, distance, closest):
    rotation = pin.exp3(np.array([0.0, 0.0, np.pi / 3]))
    pose_box = pin.SE3(rotation, np.array([1.0, -1.0, 0.5]))
    world = pose_box.act(np.array(position, dtype=float))
    result = shape_distance(Point("p", "p"), at(*world), BOX, pose_box)
    assert result.distance == pytest.approx(distance, abs=1e-12)
    np.testing.assert_allclose(result.point_b, pose_box.act(np.array(closest)), atol=1e-12)
    np.testing.assert_allclose(result.point_b, result.point_a + result.distance * result.normal, atol=1e-12)


def test_sphere_on_a_box_top_is_a_sphere_on_a_plane():
    ball = Sphere("ball", "ball", radius=0.1)
    result = shape_distance(ball, at(0.1, 0.0, 0.14), BOX, IDENTITY)
    assert result.distance == pytest.approx(-0.01, abs=1e-12)
    np.testing.assert_allclose(result.point_a, [0.1, 0.0, 0.04], atol=1e-12)
    np.testing.assert_allclose(result.normal, [0, 0, -1], atol=1e-12)


CYLINDER = Cylinder("pole", "pole", radius=0.1, length=1.0)


@pytest.mark.parametrize(
    ("position", "distance", "closest"),
    [
        ((0.3, 0.4, 0.2), 0.4, (0.06, 0.08, 0.2)),  # beside the lateral surface
        ((0.0, 0.05, 0.8), 0.3, (0.0, 0.05, 0.5)),  # above the top cap
        ((0.4, 0.0, -0.9), 0.5, (0.1, 0.0, -0.5)),  # beyond the lower rim: 0.3, 0.4 away
        ((0.05, 0.0, 0.0), -0.05, (0.1, 0.0, 0.0)),  # inside, nearest the side
        ((0.0, 0.0, 0.48), -0.02, (0.0, 0.0, 0.5)),  # inside, nearest the top cap
    ],
)
def test_point_against_a_cylinder(position, distance, closest):
    pose = pin.SE3(pin.exp3(np.array([0.4, -0.2, 0.1])), np.array([0.1, 0.2, 0.3]))
    world = pose.act(np.array(position, dtype=float))
    result = shape_distance(Point("p", "p"), at(*world), CYLINDER, pose)
    assert result.distance == pytest.approx(distance, abs=1e-12)
    np.testing.assert_allclose(result.point_b, pose.act(np.array(closest)), atol=1e-12)
    sphere = shape_distance(Sphere("s", "s", radius=0.05), at(*world), CYLINDER, pose)
    assert sphere.distance == pytest.approx(distance - 0.05, abs=1e-12)


# --- invariants over random poses --------------------------------------------------------

PAIRS = [
    (Point("a", "a"), Plane("b", "b", normal=(0.2, -0.1, 1.0), offset=0.05)),
    (Sphere("a", "a", radius=0.15), Plane("b", "b")),
    (Sphere("a", "a", radius=0.15), Sphere("b", "b", radius=0.25)),
    (Point("a", "a"), Sphere("b", "b", radius=0.25)),
    (Point("a", "a"), Box("b", "b", half_extents=(0.3, 0.2, 0.1))),
    (Sphere("a", "a", radius=0.05), Box("b", "b", half_extents=(0.3, 0.2, 0.1))),
    (Point("a", "a"), Cylinder("b", "b", radius=0.2, length=0.6)),
    (Sphere("a", "a", radius=0.05), Cylinder("b", "b", radius=0.2, length=0.6)),
]
PAIR_IDS = [f"{type(a).__name__}-{type(b).__name__}" for a, b in PAIRS]


@pytest.mark.parametrize(("shape_a", "shape_b"), PAIRS, ids=PAIR_IDS)
def test_closest_points_normal_and_order(shape_a, shape_b, rng):
    for _ in range(50):
        pose_a, pose_b = random_pose(rng), random_pose(rng)
        result = shape_distance(shape_a, pose_a, shape_b, pose_b)
        assert np.linalg.norm(result.normal) == pytest.approx(1.0, abs=1e-12)
        np.testing.assert_allclose(result.point_b, result.point_a + result.distance * result.normal, atol=1e-12)
        swapped = shape_distance(shape_b, pose_b, shape_a, pose_a)
        assert swapped.distance == pytest.approx(result.distance, abs=1e-14)
        np.testing.assert_allclose(swapped.normal, -result.normal, atol=1e-14)
        np.testing.assert_allclose(swapped.point_a, result.point_b, atol=1e-14)


@pytest.mark.parametrize(("shape_a", "shape_b"), PAIRS, ids=PAIR_IDS)
def test_distance_gradient_is_the_normal(shape_a, shape_b, rng):
    """Moving shape a by δ changes the distance by −normalᵀδ (away from the kinks)."""
    step = 1e-7
    checked = 0
    while checked < 30:
        pose_a, pose_b = random_pose(rng), random_pose(rng)
        result = shape_distance(shape_a, pose_a, shape_b, pose_b)
        direction = rng.normal(size=3)
        moved = pin.SE3(pose_a.rotation, pose_a.translation + step * direction)
        other = shape_distance(shape_a, moved, shape_b, pose_b)
        if np.linalg.norm(other.normal - result.normal) > 1e-4:
            continue  # a kink of the distance (medial axis of a box or cylinder)
        slope = (other.distance - result.distance) / step
        assert slope == pytest.approx(-result.normal @ direction, abs=1e-5)
        checked += 1


def test_normal_basis_is_a_rotation_with_z_on_the_normal(rng):
    for normal in [np.array([0, 0, 1.0]), np.array([1.0, 0, 0]), *rng.normal(size=(20, 3))]:
        normal = normal / np.linalg.norm(normal)
        basis = normal_basis(normal)
        np.testing.assert_allclose(basis.T @ basis, np.eye(3), atol=1e-12)
        assert np.linalg.det(basis) == pytest.approx(1.0)
        np.testing.assert_allclose(basis[:, 2], normal, atol=1e-12)


# --- errors ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("shape_a", "shape_b"),
    [
        (Plane("a", "a"), Plane("b", "b")),
        (Box("a", "a"), Box("b", "b")),
        (Point("a", "a"), Point("b", "b")),
        (Box("a", "a"), Plane("b", "b")),
        (Cylinder("a", "a"), Box("b", "b")),
    ],
)
def test_unsupported_pairs_raise_naming_the_shapes(shape_a, shape_b):
    assert not is_supported_pair(shape_a, shape_b)
    with pytest.raises(UnsupportedPairError, match=f"{type(shape_a).__name__} 'a'"):
        check_pair(shape_a, shape_b)
    with pytest.raises(UnsupportedPairError, match="supported pairs"):
        shape_distance(shape_a, IDENTITY, shape_b, IDENTITY)


def test_supported_pairs_in_either_order():
    for shape_a, shape_b in PAIRS:
        assert is_supported_pair(shape_a, shape_b) and is_supported_pair(shape_b, shape_a)


@pytest.mark.parametrize(
    "build",
    [
        lambda: Sphere("s", "f", radius=0.0),
        lambda: Sphere("s", "f", radius=float("nan")),
        lambda: Box("b", "f", half_extents=(0.1, -0.1, 0.1)),
        lambda: Box("b", "f", half_extents=(0.1, 0.1)),
        lambda: Plane("p", "f", normal=(0, 0, 0)),
        lambda: Cylinder("c", "f", radius=0.1, length=0.0),
        lambda: Point("", "f"),
    ],
)
def test_bad_shape_parameters_raise_config_errors(build):
    with pytest.raises(ConfigError):
        build()


# --- with the iCub -----------------------------------------------------------------------


def test_unknown_frame_is_reported(icub):
    with pytest.raises(UnknownNameError, match="l_sol"):
        check_frame(icub, Point("heel", "l_sol"))
    check_frame(icub, Plane("floor", "universe"))


def test_point_jacobian_equals_finite_differences(icub, rng):
    """A point fixed in a frame's body: J_p q̇ equals the derivative of its world position."""
    step = 1e-7
    for _ in range(5):
        q = random_configuration(icub, rng)
        velocity = rng.normal(size=icub.nv)
        icub.update(q, np.zeros(icub.nv))
        placement = icub.frame_placement("r_hand_palm")
        offset_local = np.array([0.02, -0.01, 0.05])
        point = placement.act(offset_local)
        predicted = point_jacobian(icub, "r_hand_palm", point) @ velocity
        icub.update(icub.integrate(q, step * velocity), np.zeros(icub.nv))
        moved = icub.frame_placement("r_hand_palm").act(offset_local)
        np.testing.assert_allclose((moved - point) / step, predicted, atol=2e-5)
    assert np.all(point_jacobian(icub, "universe", np.ones(3)) == 0.0)


def test_model_shape_distance_of_the_feet_on_the_floor(icub):
    from wbc.model.icub import FOOT_CONTACTS, root_on_floor

    icub.update(icub.configuration(root=root_on_floor()), np.zeros(icub.nv))
    floor = Plane("floor", "universe")
    for frame in FOOT_CONTACTS["l_sole"] + FOOT_CONTACTS["r_sole"]:
        result = model_shape_distance(icub, Point(frame, frame), floor)
        assert result.distance == pytest.approx(0.0, abs=1e-4)
        np.testing.assert_allclose(result.normal, [0, 0, -1], atol=1e-12)
