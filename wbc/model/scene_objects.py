"""Rigid objects of the scene, appended to the robot's Pinocchio model.

A scene object is a rigid body attached to the world by no joint (fixed: table,
chair, obstacles), a free-flyer (a box to carry), a revolute joint (a door) or a
prismatic joint (a moving board). Its body frame is named after the object;
``frames`` adds named frames on it (handles, a knob, a seat top).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from wbc.exceptions import ConfigError


def box_inertia(mass: float, size: tuple[float, float, float]) -> pin.Inertia:
    """Inertia of a homogeneous box of ``mass`` [kg] and edge lengths ``size`` [m], at its centre."""
    if mass <= 0.0:
        raise ConfigError(f"box mass must be positive, got {mass} kg")
    if min(size) <= 0.0:
        raise ConfigError(f"box size must be positive, got {size} m")
    lx, ly, lz = size
    rotational = np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2]) * mass / 12.0
    return pin.Inertia(mass, np.zeros(3), rotational)


@dataclass(frozen=True)
class SceneObject:
    """A rigid body of the scene.

    Attributes:
        name: name of the object and of its body frame.
        placement: pose of the joint (or, for a fixed body, of the body) in the world at q = 0.
        inertia: spatial inertia in the body frame; a fixed body has none (it never moves).
        frames: extra frames on the body, by name, placements in the body frame.
    """

    name: str
    placement: pin.SE3 = field(default_factory=pin.SE3.Identity)
    inertia: pin.Inertia = field(default_factory=pin.Inertia.Zero)
    frames: dict[str, pin.SE3] = field(default_factory=dict)

    @property
    def joint_name(self) -> str:
        """Name of the object's joint in the model (``<name>_joint``)."""
        return f"{self.name}_joint"

    def joint_model(self) -> pin.JointModel | None:
        """The Pinocchio joint that attaches the body to the world, or None if fixed."""
        return None


@dataclass(frozen=True)
class FixedBody(SceneObject):
    """A body welded to the world (table, chair, obstacle)."""


@dataclass(frozen=True)
class FloatingBody(SceneObject):
    """A free-floating body (6 DoF, free-flyer joint)."""

    def joint_model(self) -> pin.JointModel:
        return pin.JointModelFreeFlyer()


def _unit_axis(name: str, axis: np.ndarray) -> np.ndarray:
    axis = np.asarray(axis, dtype=float)
    norm = np.linalg.norm(axis)
    if axis.shape != (3,) or not np.isfinite(norm) or norm < 1e-12:
        raise ConfigError(f"object {name!r}: joint axis must be a non-zero 3-vector, got {axis}")
    return axis / norm


@dataclass(frozen=True)
class RevoluteBody(SceneObject):
    """A body on a revolute joint about ``axis`` (joint frame), e.g. a door on its hinge."""

    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def joint_model(self) -> pin.JointModel:
        return pin.JointModelRevoluteUnaligned(_unit_axis(self.name, self.axis))


@dataclass(frozen=True)
class PrismaticBody(SceneObject):
    """A body on a prismatic joint along ``axis`` (joint frame), e.g. a moving board."""

    axis: tuple[float, float, float] = (1.0, 0.0, 0.0)

    def joint_model(self) -> pin.JointModel:
        return pin.JointModelPrismaticUnaligned(_unit_axis(self.name, self.axis))


def append_object(model: pin.Model, obj: SceneObject) -> None:
    """Append ``obj`` to ``model`` in place: its joint (if any), body and frames."""
    existing = set(model.names) | {frame.name for frame in model.frames}
    new_names = [obj.name, obj.joint_name, *obj.frames]
    clashes = [name for name in new_names if name in existing]
    if clashes:
        raise ConfigError(f"object {obj.name!r}: names already in the model: {clashes}")
    joint_model = obj.joint_model()
    if joint_model is None:
        if obj.inertia.mass != 0.0:
            raise ConfigError(f"fixed object {obj.name!r} cannot have a mass: it never moves")
        body_frame = pin.Frame(obj.name, 0, 0, obj.placement, pin.FrameType.FIXED_JOINT)
        body_id = model.addFrame(body_frame, False)
        parent_joint, body_placement = 0, obj.placement
    else:
        parent_joint = model.addJoint(0, joint_model, obj.placement, obj.joint_name)
        model.appendBodyToJoint(parent_joint, obj.inertia, pin.SE3.Identity())
        body_id = model.addBodyFrame(obj.name, parent_joint, pin.SE3.Identity(), 0)
        body_placement = pin.SE3.Identity()
    for frame_name, placement in obj.frames.items():
        model.addFrame(
            pin.Frame(
                frame_name, parent_joint, body_id, body_placement * placement, pin.FrameType.OP_FRAME
            )
        )
