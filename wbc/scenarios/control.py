"""From a config to the LQP controller: tasks, contacts, closures, limits, walking (chapter 2).

Task targets are resolved against the initial state: a joint task holds the initial
posture except the joints given; a frame or CoM target may be relative to the initial
pose; a CoM target may lie above the mean of some frames (the feet).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from wbc.config import (
    CoMTarget,
    CoMTaskConfig,
    ContactForceTaskConfig,
    ExperimentConfig,
    FrameTarget,
    FrameTaskConfig,
    JointTaskConfig,
    TorqueTaskConfig,
    WalkGoal,
    WeightRamp,
    ZMPPreviewTaskConfig,
)
from wbc.lqp import BilateralClosure, LQPController, ObstacleAvoidance, PointContact
from wbc.model import RobotModel
from wbc.model.shapes import Point, Shape, Sphere
from wbc.solvers import SolverSettings
from wbc.tasks import (
    CoMTask,
    ConstantZMP,
    ContactForceTask,
    FrameTask,
    JointTask,
    MinimumJerkPose,
    MinimumJerkTrajectory,
    SinusoidalZMP,
    StepParameters,
    Task,
    TorqueTask,
    Walking,
    WeightSchedule,
    ZMPPreviewController,
    ZMPPreviewTask,
)
from wbc.tasks.walking_pattern import mean_heading


#: Stand-in for a zero weight at the end of a transition: the logarithmic law of Eq. 2.50
#: has no zero, and ω² = 1e-18 is nothing against the weights of tasks (1e-4 … 1).
TRANSITION_ZERO = 1e-9


def weight_transition(start_value: float, value: float, at: float, duration: float) -> WeightSchedule:
    """ω from ``start_value`` to ``value`` over [at, at + duration] (Eq. 2.50); a zero end is
    :data:`TRANSITION_ZERO`."""
    return WeightSchedule.transition(max(start_value, TRANSITION_ZERO), max(value, TRANSITION_ZERO),
                                     at, duration)


def weight_of(weight: float | WeightRamp) -> float | WeightSchedule:
    """A constant ω, or the logarithmic transition of Eq. 2.50."""
    if isinstance(weight, WeightRamp):
        return weight_transition(weight.start_value, weight.value, weight.at, weight.duration)
    return float(weight)


def _common(task) -> dict:
    return dict(weight=weight_of(task.weight), level=task.level, active=task.active,
                homogenization=task.homogenization, normalization=task.normalization)


def _gain(value):
    return None if value is None else (np.array(value) if isinstance(value, list) else value)


def frame_goal(target: FrameTarget, current: pin.SE3, reference: pin.SE3 | None = None) -> pin.SE3:
    """The goal pose of a frame target, from the frame's ``current`` pose, or offsets from
    ``reference`` (the pose of ``target.frame``)."""
    base = reference if reference is not None else current
    relative = target.relative or reference is not None
    rotation = base.rotation.copy()
    position = base.translation.copy()
    if target.rpy is not None:
        turn = pin.rpy.rpyToMatrix(*target.rpy)
        rotation = turn @ rotation if relative else turn
    if target.position is not None:
        offset = np.array(target.position, dtype=float)
        position = position + offset if relative else offset
    return pin.SE3(rotation, position)


def com_goal(target: CoMTarget, model: RobotModel) -> np.ndarray:
    """The CoM goal [m] (3,) of a target, at the model's last update."""
    goal = model.com().copy()
    if target.above:
        goal[:2] = np.mean([model.frame_position(f)[:2] for f in target.above], axis=0)
    if target.position is not None:
        offset = np.array(target.position, dtype=float)
        if target.relative:
            goal += offset
        elif target.above:
            goal[2] = offset[2]
        else:
            goal = offset
    return goal


def set_task_goal(task: Task, target, model: RobotModel, t: float, posture: dict[str, float]) -> None:
    """Give ``task`` the goal ``target`` (a config target) at time ``t`` [s].

    The model must be updated at the current state (relative goals start there).
    """
    if isinstance(task, FrameTask):
        target = FrameTarget.model_validate(target) if isinstance(target, dict) else target
        current = model.frame_placement(task.frame)
        reference = model.frame_placement(target.frame) if target.frame else None
        goal = frame_goal(target, current, reference)
        if target.duration:
            task.set_trajectory(MinimumJerkPose(current, goal, target.duration, t))
        else:
            task.set_target(goal)
    elif isinstance(task, CoMTask):
        target = CoMTarget.model_validate(target) if isinstance(target, dict) else target
        goal = com_goal(target, model)
        rows = list(task.rows)
        if target.duration:
            task.set_trajectory(MinimumJerkTrajectory(model.com()[rows], goal[rows], target.duration, t))
        else:
            task.set_target(goal)
    elif isinstance(task, JointTask):
        joints = task.joints if task.joints is not None else model.actuated_joint_names
        task.set_target({j: float({**posture, **target}.get(j, 0.0)) for j in joints})


def build_task(config, model: RobotModel, posture: dict[str, float], dt: float) -> Task:
    """One task of the config, with its goal at the initial state (model updated at q0)."""
    common = _common(config)
    if isinstance(config, JointTaskConfig):
        joints = config.joints if config.joints is not None else model.actuated_joint_names
        target = {j: float({**posture, **config.target}.get(j, 0.0)) for j in joints}
        return JointTask(config.name, config.joints, target=target, kp=_gain(config.kp),
                         kd=_gain(config.kd), **common)
    if isinstance(config, FrameTaskConfig):
        task = FrameTask(config.name, config.frame, components=config.components,
                         kp=_gain(config.kp), kd=_gain(config.kd), **common)
        task.bind(model)
        set_task_goal(task, config.target or FrameTarget(), model, 0.0, posture)
        return task
    if isinstance(config, CoMTaskConfig):
        task = CoMTask(config.name, components=config.components, kp=_gain(config.kp),
                       kd=_gain(config.kd), **common)
        task.bind(model)
        set_task_goal(task, config.target or CoMTarget(), model, 0.0, posture)
        return task
    if isinstance(config, ZMPPreviewTaskConfig):
        com = model.com()
        preview = ZMPPreviewController(dt, float(com[2]), config.horizon, config.jerk_weight)
        reference = config.reference
        if reference.kind == "sinusoid":
            zmp = SinusoidalZMP(reference.amplitude, reference.period, reference.axis,
                                center=com[:2].copy(), start=reference.start)
        else:
            zmp = ConstantZMP(com[:2].copy())
        return ZMPPreviewTask(config.name, preview, zmp, **common)
    if isinstance(config, ContactForceTaskConfig):
        target = None if config.target is None else np.array(config.target, dtype=float)
        return ContactForceTask(config.name, config.contact, target=target, **common)
    if isinstance(config, TorqueTaskConfig):
        return TorqueTask(config.name, config.joints, target=dict(config.target) or None, **common)
    raise TypeError(f"no builder for task config {type(config).__name__}")


def build_walking(config: ExperimentConfig, model: RobotModel) -> Walking | None:
    walking = config.walking
    if walking is None:
        return None
    steps = walking.steps
    parameters = StepParameters(length=steps.length, side=steps.side, height=steps.height,
                                step_time=steps.step_time, ratio=steps.ratio,
                                starting_foot=steps.starting_foot,
                                lateral_length=steps.lateral_length, turn=steps.turn)
    return Walking(model, config.dt, parameters=parameters, horizon=walking.horizon,
                   com_height=walking.com_height, homogenization=walking.homogenization,
                   normalization=walking.normalization,
                   jerk_weight=walking.jerk_weight, foot_kp=walking.foot_kp, weight=walking.weight,
                   soles=dict(walking.soles),
                   sole_contacts={foot: tuple(n) for foot, n in walking.sole_contacts.items()})


def walk_target(walking: Walking, goal: WalkGoal) -> tuple[np.ndarray, float]:
    """(mid-feet goal [m] (2,), final heading [rad]) of a walk goal relative to the soles now."""
    poses = walking.sole_poses()
    start = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
    heading = mean_heading(poses.values())
    c, s = math.cos(heading), math.sin(heading)
    target = start + goal.forward * np.array([c, s]) + goal.leftward * np.array([-s, c])
    return target, heading + goal.turn


def avoided_pairs(config: ExperimentConfig, shapes: dict[str, Shape]) -> dict[str, tuple[Shape, Shape]]:
    """{avoidance name: (sphere on its frame, the obstacle's shape)} of ``controller.avoidance``.

    A radius of 0 stands for a point (the frame's origin)."""
    pairs = {}
    for avoid in config.controller.avoidance:
        name = f"{avoid.name}_{avoid.frame}"
        body = (Sphere(name, avoid.frame, radius=avoid.radius) if avoid.radius > 0.0
                else Point(name, avoid.frame))
        pairs[avoid.name] = (body, shapes[avoid.obstacle])
    return pairs


def initial_posture(model: RobotModel) -> dict[str, float]:
    """{actuated joint: angle [rad]} at the model's last update (the goals' base)."""
    q = model.q
    return {j: float(q[model.q_slice(j)][0]) for j in model.actuated_joint_names}


def build_controller(config: ExperimentConfig, model: RobotModel, shapes: dict[str, Shape],
                     walking: Walking | None, posture: dict[str, float] | None = None
                     ) -> LQPController:
    """The LQP controller of ``config`` (model updated at the initial state)."""
    controller = config.controller
    posture = initial_posture(model) if posture is None else posture
    tasks = [build_task(t, model, posture, config.dt) for t in config.tasks]
    if walking is not None:
        tasks.extend(walking.tasks)
    contacts = [PointContact(frame, frame, mu=group.mu, normal=tuple(group.normal),
                             npan=group.npan, closed=group.closed)
                for group in controller.contacts for frame in group.frames]
    closures = [BilateralClosure(c.name, c.frame, c.other_frame, kind=c.kind, closed=c.closed)
                for c in controller.closures]
    constraints = []
    pairs = avoided_pairs(config, shapes)
    for avoid in controller.avoidance if controller.avoid_obstacles else ():
        options = {} if avoid.h3 is None else {"horizon": avoid.h3}
        constraints.append(ObstacleAvoidance(
            avoid.name, *pairs[avoid.name], margin=avoid.margin, step=config.dt,
            obstacle_acceleration=avoid.obstacle_acceleration, **options))
    settings = dict(backend=controller.backend)
    if controller.tolerance is not None:
        settings["tolerance"] = controller.tolerance
    if controller.max_iterations is not None:
        settings["max_iter"] = controller.max_iterations
    options = {}
    for key, value in (("regularization", controller.regularization),
                       ("velocity_horizon", controller.h1), ("position_horizon", controller.h2),
                       ("velocity_limit", controller.velocity_limit),
                       ("torque_rate_limit", controller.torque_rate_limit)):
        if value is not None:
            options[key] = value
    if controller.position_limits:
        options["position_limits"] = {j: tuple(b) for j, b in controller.position_limits.items()}
    return LQPController(model, tasks, contacts, closures, constraints=constraints,
                         strategy=controller.strategy, formalism=controller.formalism,
                         settings=SolverSettings(**settings), dt=config.dt,
                         joint_limits=controller.joint_limits, **options)
