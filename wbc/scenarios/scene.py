"""From a config to the robot model, its initial state and the simulated world (chapter 1).

The robot and the environment objects share one Pinocchio model (objects appended as
in :mod:`wbc.model.scene_objects`); the world gets the floor, one shape per object
(its geometry on its body frame), the soft-finger contacts and ball-and-socket
closures of the config, the object drives and the robot's torque controller.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from wbc.config import ExperimentConfig, Pose, SceneObjectConfig
from wbc.exceptions import ConfigError
from wbc.model import RobotModel, icub_urdf
from wbc.model.scene_objects import (
    FixedBody,
    FloatingBody,
    PrismaticBody,
    RevoluteBody,
    SceneObject,
    box_inertia,
)
from wbc.model.shapes import Box, Cylinder, Plane, Point, Shape, Sphere
from wbc.sim import (
    BallAndSocketConstraint,
    JointLimits,
    JointPDController,
    SoftFingerContact,
    WeightController,
    World,
)
from wbc.sim.gauss_seidel import GaussSeidel

FLOOR = "floor"


def placement(pose: Pose) -> pin.SE3:
    """SE3 of a config pose (position [m], roll-pitch-yaw [rad])."""
    return pin.SE3(pin.rpy.rpyToMatrix(*pose.rpy), np.array(pose.position, dtype=float))


def geometry_frame(obj: SceneObjectConfig) -> str:
    """The frame the object's geometry and mass are centred on (default its body frame)."""
    return obj.geometry.frame or obj.name


def _inertia(obj: SceneObjectConfig) -> pin.Inertia:
    """Inertia in the body frame of a homogeneous box, cylinder (axis z) or sphere of the
    object's mass, centred on its geometry frame."""
    if obj.joint == "fixed":
        return pin.Inertia.Zero()
    geometry, mass = obj.geometry, float(obj.mass)
    if geometry.kind == "box":
        inertia = box_inertia(mass, tuple(geometry.size))
    elif geometry.kind == "sphere":
        inertia = pin.Inertia(mass, np.zeros(3), np.eye(3) * 0.4 * mass * geometry.radius**2)
    else:
        radial = mass * (3.0 * geometry.radius**2 + geometry.length**2) / 12.0
        axial = 0.5 * mass * geometry.radius**2
        inertia = pin.Inertia(mass, np.zeros(3), np.diag([radial, radial, axial]))
    if geometry.frame is None:
        return inertia
    return placement(obj.frames[geometry.frame]).act(inertia)


def scene_object(obj: SceneObjectConfig) -> SceneObject:
    """The model's body for an environment object."""
    common = dict(name=obj.name, placement=placement(obj.pose), inertia=_inertia(obj),
                  frames={name: placement(pose) for name, pose in obj.frames.items()})
    if obj.joint == "fixed":
        return FixedBody(**common)
    if obj.joint == "free":
        return FloatingBody(**common)
    body = RevoluteBody if obj.joint == "revolute" else PrismaticBody
    return body(axis=tuple(obj.axis), **common)


def object_shape(obj: SceneObjectConfig) -> Shape:
    """The object's geometry on its geometry frame, for contacts and avoidance."""
    geometry, frame = obj.geometry, geometry_frame(obj)
    if geometry.kind == "box":
        return Box(obj.name, frame, half_extents=tuple(0.5 * s for s in geometry.size))
    if geometry.kind == "sphere":
        return Sphere(obj.name, frame, radius=geometry.radius)
    return Cylinder(obj.name, frame, radius=geometry.radius, length=geometry.length)


def build_model(config: ExperimentConfig, base_dir: Path | None = None) -> RobotModel:
    """The robot of ``config.robot`` with the environment objects appended."""
    objects = [scene_object(obj) for obj in config.environment.objects]
    urdf = config.robot.urdf
    if urdf == "icub":
        path = icub_urdf()
    else:
        path = Path(urdf)
        if not path.is_absolute() and base_dir is not None:
            path = base_dir / path
        if not path.is_file():
            raise ConfigError(f"robot.urdf: no such file {str(path)!r}")
    return RobotModel.from_urdf(path, floating_base=config.robot.floating_base, objects=objects)


def initial_configuration(config: ExperimentConfig, model: RobotModel) -> np.ndarray:
    """q0: the joint angles of the config, the root pose, then the ``on_floor`` frames
    lowered or raised onto the floor (their mean height), objects at their positions."""
    robot = config.robot
    root = placement(robot.root) if robot.root is not None else pin.SE3.Identity()
    joints = dict(robot.joints)
    for obj in config.environment.objects:
        if obj.joint in ("revolute", "prismatic"):
            joints[f"{obj.name}_joint"] = obj.position
    q = model.configuration(joints=joints, root=root if model.has_free_flyer else None)
    if robot.on_floor and model.has_free_flyer:
        model.update(q, np.zeros(model.nv))
        height = float(np.mean([model.frame_position(f)[2] for f in robot.on_floor]))
        floor = config.environment.floor.height if config.environment.floor else 0.0
        q[2] += floor - height
    model.update(q, np.zeros(model.nv))
    return q


class ObjectDrive(JointPDController):
    """PD servo of an object's joint on ``offset + amplitude sin(2π t / period)`` (Eq. 1.46).

    With ``gravity_compensation`` it adds −g(q) on the joint's DoF [N or N·m]: the weight
    the joint carries, so that the PD only tracks (the thesis's board, §3.2).
    """

    def __init__(self, joint: str, kp: float, kd: float, offset: float, amplitude: float,
                 period: float, *, name: str, gravity_compensation: bool = False) -> None:
        super().__init__([joint], kp, kd, name=name)
        self.offset, self.amplitude, self.period = offset, amplitude, period
        self.gravity_compensation = gravity_compensation
        self._clock: World | None = None

    def goal(self, t: float) -> tuple[float, float]:
        """Goal position and velocity at ``t``."""
        phase = 2.0 * math.pi * t / self.period
        rate = 2.0 * math.pi / self.period
        return (self.offset + self.amplitude * math.sin(phase),
                self.amplitude * rate * math.cos(phase))

    def init(self, world: World) -> None:
        super().init(world)
        self._clock = world

    def update(self, dt: float):
        position, velocity = self.goal(self._clock.t + dt)
        self.set_target([position], [velocity])
        gforce, impedance = super().update(dt)
        if self.gravity_compensation:
            dofs = self._v_indices
            gforce[dofs] -= self._clock.model.gravity_force[dofs]
        return gforce, impedance


@dataclass
class Scene:
    """The simulated world and its named parts."""

    world: World
    shapes: dict[str, Shape] = field(default_factory=dict)
    contacts: dict[str, SoftFingerContact] = field(default_factory=dict)
    closures: dict[str, BallAndSocketConstraint] = field(default_factory=dict)
    drives: dict[str, ObjectDrive] = field(default_factory=dict)  # by object name

    def interaction(self, name: str):
        """A simulator contact or closure by name (None if the simulator has none)."""
        return self.contacts.get(name) or self.closures.get(name)


def build_world(config: ExperimentConfig, model: RobotModel, q0: np.ndarray) -> Scene:
    """The world of ``config`` at q0 (gravity compensation is not added: the robot's
    torque controller is attached by the experiment)."""
    simulation = config.simulation
    world = World(model, q=q0, viscosity=simulation.viscosity or None,
                  coriolis_scheme=simulation.coriolis_scheme,
                  solver=GaussSeidel(tolerance=simulation.gauss_seidel_tolerance,
                                     max_iterations=simulation.gauss_seidel_iterations))
    world.add_controller(WeightController())
    scene = Scene(world)
    if config.environment.floor is not None:
        scene.shapes[FLOOR] = world.add_shape(
            Plane(FLOOR, "universe", offset=config.environment.floor.height))
    for obj in config.environment.objects:
        scene.shapes[obj.name] = world.add_shape(object_shape(obj))
        joint = f"{obj.name}_joint"
        if obj.drive is not None:
            drive = obj.drive
            kd = drive.kd if drive.kd is not None else 2.0 * math.sqrt(drive.kp)
            scene.drives[obj.name] = world.add_controller(ObjectDrive(
                joint, drive.kp, kd + obj.damping, drive.offset, drive.amplitude, drive.period,
                name=f"{obj.name}_drive", gravity_compensation=drive.gravity_compensation))
        elif obj.damping > 0.0:
            world.add_controller(JointPDController([joint], 0.0, obj.damping, name=f"{obj.name}_damping"))
    if simulation.joint_limits:
        world.add_constraint(JointLimits())
    for group in simulation.contacts:
        if group.against not in scene.shapes:
            raise ConfigError(f"simulation.contacts: 'against' must be {FLOOR!r} or an object, "
                              f"got {group.against!r}")
        for frame, name in zip(group.frames, group.contact_names()):
            point = Sphere(name, frame, radius=group.radius) if group.radius else Point(name, frame)
            contact = world.add_contact(point, scene.shapes[group.against], mu=group.mu, name=name)
            if not group.enabled:
                contact.disable()
            scene.contacts[name] = contact
    for closure in simulation.closures:
        constraint = world.add_constraint(
            BallAndSocketConstraint(closure.frame, closure.other_frame, name=closure.name))
        if not closure.enabled:
            constraint.disable()
        scene.closures[closure.name] = constraint
    return scene
