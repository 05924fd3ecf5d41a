"""Geometric shapes attached to model frames, and signed distances between pairs of them.

Pure geometry: a shape is a primitive fixed in a frame of the model (by name;
``"universe"`` is the world frame). For a pair of shapes in given world poses,
:func:`shape_distance` returns a :class:`Proximity`: the signed distance d [m]
(negative when they interpenetrate), the two closest points and the unit normal,
with

    point_b ≈ point_a + d · normal          (normal pointing from shape a to shape b)

so that d grows when b moves away from a along the normal: to first order
ḋ = normalᵀ (v_b − v_a), the velocities of the two closest points as material
points of their bodies (see :func:`point_jacobian`). The simulator's contacts and
the controller's obstacle avoidance both linearise the distance this way.

Supported pairs (either order): point/sphere vs plane, sphere vs sphere,
point vs sphere, point/sphere vs box, point/sphere vs cylinder. Any other pair raises
:class:`~wbc.exceptions.UnsupportedPairError` (:func:`check_pair`).

Conventions: a plane is the half-space boundary {x : nᵀx = offset} in its frame,
its normal pointing out of the solid side; a box is centred on its frame with
``half_extents`` along the frame axes; a cylinder is centred on its frame, its axis
along the frame z, capped (flat ends) at ±length/2.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from wbc.exceptions import ConfigError, UnsupportedPairError

#: Name of the world (ground) frame a shape may be attached to.
WORLD_FRAME = "universe"


def _positive(shape: str, field_name: str, value: float) -> float:
    value = float(value)
    if not np.isfinite(value) or value <= 0.0:
        raise ConfigError(f"shape {shape!r}: {field_name} must be positive, got {value}")
    return value


# --- shapes ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Shape:
    """A geometric primitive fixed in the model frame ``frame`` (by name)."""

    name: str
    frame: str

    def __post_init__(self) -> None:
        if not self.name or not self.frame:
            raise ConfigError(f"a shape needs a name and a frame, got {self.name!r}, {self.frame!r}")


@dataclass(frozen=True)
class Point(Shape):
    """The origin of its frame."""


@dataclass(frozen=True)
class Sphere(Shape):
    """A ball of ``radius`` [m] centred on its frame."""

    radius: float = 0.1

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "radius", _positive(self.name, "radius", self.radius))


@dataclass(frozen=True)
class Plane(Shape):
    """The plane {x : normalᵀx = offset} of its frame; ``normal`` (made unit) points outwards."""

    normal: tuple[float, float, float] = (0.0, 0.0, 1.0)
    offset: float = 0.0

    def __post_init__(self) -> None:
        super().__post_init__()
        normal = np.asarray(self.normal, dtype=float)
        norm = float(np.linalg.norm(normal)) if normal.shape == (3,) else 0.0
        if not np.isfinite(norm) or norm < 1e-12:
            raise ConfigError(f"plane {self.name!r}: normal must be a non-zero 3-vector, got {self.normal}")
        object.__setattr__(self, "normal", tuple((normal / norm).tolist()))
        object.__setattr__(self, "offset", float(self.offset))


@dataclass(frozen=True)
class Box(Shape):
    """A box centred on its frame, of ``half_extents`` [m] along the frame axes."""

    half_extents: tuple[float, float, float] = (0.1, 0.1, 0.1)

    def __post_init__(self) -> None:
        super().__post_init__()
        if len(self.half_extents) != 3:
            raise ConfigError(f"box {self.name!r}: half_extents must have 3 entries, got {self.half_extents}")
        extents = tuple(_positive(self.name, "half_extents", h) for h in self.half_extents)
        object.__setattr__(self, "half_extents", extents)


@dataclass(frozen=True)
class Cylinder(Shape):
    """A capped cylinder centred on its frame, axis z, of ``radius`` and ``length`` [m]."""

    radius: float = 0.05
    length: float = 0.5

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "radius", _positive(self.name, "radius", self.radius))
        object.__setattr__(self, "length", _positive(self.name, "length", self.length))


# --- pair results ------------------------------------------------------------------------


@dataclass(frozen=True)
class Proximity:
    """Signed distance between shapes a and b and where it is measured (world frame).

    Attributes:
        distance: signed distance [m]; negative when the shapes interpenetrate.
        point_a: closest point on (or deepest in) shape a [m], shape (3,).
        point_b: closest point on shape b [m], shape (3,).
        normal: unit vector from a to b, shape (3,): point_b ≈ point_a + distance·normal.
    """

    distance: float
    point_a: np.ndarray
    point_b: np.ndarray
    normal: np.ndarray = field(repr=False)

    def swapped(self) -> Proximity:
        """The same result seen from b to a."""
        return Proximity(self.distance, self.point_b, self.point_a, -self.normal)

    def contact_rotation(self) -> np.ndarray:
        """Rotation [3×3] of a contact frame whose z axis is ``normal``."""
        return normal_basis(self.normal)


def normal_basis(normal: np.ndarray) -> np.ndarray:
    """Orthonormal right-handed basis [t1 t2 n] (columns) with n = ``normal`` (unit)."""
    n = np.asarray(normal, dtype=float)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = helper - (helper @ n) * n
    t1 /= np.linalg.norm(t1)
    t2 = np.array([n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2], n[0] * t1[1] - n[1] * t1[0]])
    return np.column_stack((t1, t2, n))


# --- a point against the surface of each primitive ---------------------------------------
# Each returns (signed distance of the point to the surface, closest surface point,
# outward unit normal of the surface there), in the world frame.

Surface = tuple[float, np.ndarray, np.ndarray]


def _point_to_plane(point: np.ndarray, plane: Plane, pose: pin.SE3) -> Surface:
    rotation, origin = pose.rotation, pose.translation
    normal = rotation @ np.asarray(plane.normal)
    distance = float(normal @ (point - origin)) - plane.offset
    return distance, point - distance * normal, normal


def _point_to_sphere(point: np.ndarray, sphere: Sphere, pose: pin.SE3) -> Surface:
    centre = pose.translation
    offset = point - centre
    norm = float(np.linalg.norm(offset))
    outward = offset / norm if norm > 1e-12 else pose.rotation[:, 2].copy()
    return norm - sphere.radius, centre + sphere.radius * outward, outward


def _point_to_box(point: np.ndarray, box: Box, pose: pin.SE3) -> Surface:
    rotation, origin = pose.rotation, pose.translation
    local = rotation.T @ (point - origin)
    half = np.asarray(box.half_extents)
    excess = np.abs(local) - half
    if np.any(excess > 0.0):  # outside: the clamped point is the closest one
        closest = np.clip(local, -half, half)
        gap = local - closest
        distance = float(np.linalg.norm(gap))
        outward = gap / distance
    else:  # inside: leave through the nearest face
        axis = int(np.argmax(excess))
        distance = float(excess[axis])
        sign = 1.0 if local[axis] >= 0.0 else -1.0
        closest = local.copy()
        closest[axis] = sign * half[axis]
        outward = np.zeros(3)
        outward[axis] = sign
    return distance, origin + rotation @ closest, rotation @ outward


def _point_to_cylinder(point: np.ndarray, cylinder: Cylinder, pose: pin.SE3) -> Surface:
    rotation, origin = pose.rotation, pose.translation
    x, y, z = rotation.T @ (point - origin)
    rho = float(np.hypot(x, y))
    radial = np.array([x / rho, y / rho, 0.0]) if rho > 1e-12 else np.array([1.0, 0.0, 0.0])
    axial = np.array([0.0, 0.0, 1.0 if z >= 0.0 else -1.0])
    half_length = 0.5 * cylinder.length
    radial_excess, axial_excess = rho - cylinder.radius, abs(z) - half_length
    rim = cylinder.radius * radial + half_length * axial
    local = np.array([x, y, z])
    if radial_excess > 0.0 and axial_excess > 0.0:  # beyond the rim circle
        closest = rim
        gap = local - closest
        distance = float(np.linalg.norm(gap))
        outward = gap / distance
    elif radial_excess > axial_excess:  # nearest to the lateral surface
        closest = np.array([cylinder.radius * radial[0], cylinder.radius * radial[1], z])
        distance, outward = radial_excess, radial
    else:  # nearest to a cap
        closest = np.array([x, y, half_length * axial[2]])
        distance, outward = axial_excess, axial
    return float(distance), origin + rotation @ closest, rotation @ outward


_SURFACES: dict[type, Callable[[np.ndarray, Shape, pin.SE3], Surface]] = {
    Plane: _point_to_plane,
    Sphere: _point_to_sphere,
    Box: _point_to_box,
    Cylinder: _point_to_cylinder,
}


# --- pairs -------------------------------------------------------------------------------


def _point_vs(point: Point, pose_point: pin.SE3, other: Shape, pose_other: pin.SE3) -> Proximity:
    position = pose_point.translation.copy()
    distance, closest, outward = _SURFACES[type(other)](position, other, pose_other)
    return Proximity(distance, position, closest, -outward)


def _sphere_vs(sphere: Sphere, pose_sphere: pin.SE3, other: Shape, pose_other: pin.SE3) -> Proximity:
    centre = pose_sphere.translation.copy()
    distance, closest, outward = _SURFACES[type(other)](centre, other, pose_other)
    return Proximity(distance - sphere.radius, centre - sphere.radius * outward, closest, -outward)


#: (type of a, type of b) -> distance function, for the supported pairs in canonical order.
_PAIRS: dict[tuple[type, type], Callable[..., Proximity]] = {
    (Point, Plane): _point_vs,
    (Point, Sphere): _point_vs,
    (Point, Box): _point_vs,
    (Point, Cylinder): _point_vs,
    (Sphere, Plane): _sphere_vs,
    (Sphere, Sphere): _sphere_vs,
    (Sphere, Box): _sphere_vs,
    (Sphere, Cylinder): _sphere_vs,
}

SUPPORTED_PAIRS: tuple[tuple[str, str], ...] = tuple((a.__name__, b.__name__) for a, b in _PAIRS)


def is_supported_pair(shape_a: Shape, shape_b: Shape) -> bool:
    """Whether :func:`shape_distance` handles ``shape_a`` and ``shape_b`` (in either order)."""
    kinds = (type(shape_a), type(shape_b))
    return kinds in _PAIRS or kinds[::-1] in _PAIRS


def check_pair(shape_a: Shape, shape_b: Shape) -> None:
    """Raise :class:`UnsupportedPairError` naming the shapes if the pair is not supported."""
    if not is_supported_pair(shape_a, shape_b):
        listing = ", ".join(f"{a}/{b}" for a, b in SUPPORTED_PAIRS)
        raise UnsupportedPairError(
            f"no distance function for {type(shape_a).__name__} {shape_a.name!r} and "
            f"{type(shape_b).__name__} {shape_b.name!r} (supported pairs: {listing})"
        )


def shape_distance(shape_a: Shape, pose_a: pin.SE3, shape_b: Shape, pose_b: pin.SE3) -> Proximity:
    """Signed distance, closest points and normal (a → b) of two shapes at world poses."""
    function = _PAIRS.get((type(shape_a), type(shape_b)))
    if function is not None:
        return function(shape_a, pose_a, shape_b, pose_b)
    function = _PAIRS.get((type(shape_b), type(shape_a)))
    if function is None:
        check_pair(shape_a, shape_b)
    return function(shape_b, pose_b, shape_a, pose_a).swapped()


# --- with a RobotModel -------------------------------------------------------------------


def check_frame(model, shape: Shape) -> None:
    """Raise :class:`~wbc.exceptions.UnknownNameError` if ``shape.frame`` is not in ``model``."""
    if shape.frame != WORLD_FRAME:
        model.frame_id(shape.frame)


def shape_pose(model, shape: Shape) -> pin.SE3:
    """World pose of the frame of ``shape`` at the model's last update."""
    if shape.frame == WORLD_FRAME:
        return pin.SE3.Identity()
    return model.frame_placement(shape.frame)


def model_shape_distance(model, shape_a: Shape, shape_b: Shape) -> Proximity:
    """:func:`shape_distance` at the configuration of the model's last update."""
    return shape_distance(shape_a, shape_pose(model, shape_a), shape_b, shape_pose(model, shape_b))


def skew(vector: np.ndarray) -> np.ndarray:
    """Cross-product matrix [u]× with [u]× w = u × w, shape (3, 3)."""
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def point_jacobian(model, frame: str, point: np.ndarray) -> np.ndarray:
    """Jacobian [3×nv] of the velocity of ``point`` (world [m]) moving with ``frame``'s body.

    v_p = v_o + ω × (p − o) = (J_v − [p − o]× J_ω) q̇, with J_v, J_ω the
    local-world-aligned Jacobian of the frame at its origin o. Zero for the world frame.
    """
    if frame == WORLD_FRAME:
        return np.zeros((3, model.nv))
    jacobian = model.frame_jacobian(frame, "local_world_aligned")
    lever = np.asarray(point, dtype=float) - model.data.oMf[model.frame_id(frame)].translation
    return jacobian[:3] - skew(lever) @ jacobian[3:]
