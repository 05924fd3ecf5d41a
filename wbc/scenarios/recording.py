"""The controller's side of a run log: torques, task weights, errors and goals, CoM, ZMP.

Adds channels to the simulator's :class:`~wbc.sim.Hdf5Logger` (layout ``wbc.run/1``):

    /control/tau (T, na), /control/success (T,), /control/{update,build,solve}_time (T,)
    /control/tasks/<task>/{weight, active, level} (T,) of the control step, error (T,) ‖ε‖
        of the row's state to the goal at the row's time, goal (T, 7) frame / (T, 3) CoM
    /control/contacts/<name>/closed (T,), force (T, 3) (point contacts, world axes)
    /com (T, 3), /zmp (T, 3) (NaN when no floor contact pushes), /support_polygon (T, K, 2)
    /walking/footsteps (N, 4): x, y, yaw, touch-down time; /events attrs log (JSON)
    /distances/<avoidance> (T,) signed distance [m] of each avoided pair at the row's state
    /drives/<object>/{position, reference} (T,) a driven object's joint coordinate and the
        drive's goal at the row's time [m or rad]
    /scene/objects/<object>, /scene/floor: attrs for a viewer

Row 0 is the initial state (no control step yet: zeros, NaN); row i holds the control
step that started at row i − 1 (its torque acted during the step ending at row i).
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from wbc.lqp import PointContact
from wbc.model.shapes import model_shape_distance
from wbc.scenarios.control import avoided_pairs
from wbc.scenarios.events import task_error
from wbc.sim import Hdf5Logger
from wbc.tasks import CoMTask, FrameTask, ZMPPreviewTask
from wbc.tasks.walking_pattern import yaw_of

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment

RUN_FORMAT = "wbc.run/1"


def _frame_goal(task: FrameTask, run: Experiment):
    def sample() -> np.ndarray:
        if task.trajectory is None:
            return np.full(7, np.nan)
        return pin.SE3ToXYZQUAT(task.trajectory(run.world.t).position)
    return sample


def _com_goal(task, run: Experiment):
    def sample() -> np.ndarray:
        goal = np.full(3, np.nan)
        if isinstance(task, ZMPPreviewTask):
            if task.reference is not None:
                dt = run.config.dt  # the window starts one period after its time
                goal[:2] = task.reference.window(run.world.t - dt, 1, dt)[0]
            goal[2] = 0.0
            return goal
        if task.trajectory is not None:
            goal[task.rows] = task.trajectory(run.world.t).position
        return goal
    return sample


def add_run_channels(logger: Hdf5Logger, run: Experiment) -> None:
    """Register the runner's series on ``logger`` (before the simulation starts)."""
    controller, model = run.controller, run.model

    def solution():
        return controller.solution if controller.solution is not None else None

    def control(attribute: str, default):
        def sample():
            current = solution()
            return default if current is None else getattr(current, attribute)
        return sample

    logger.add_channel("control/tau", control("torque", np.zeros(model.na)), (model.na,))
    logger.add_channel("control/success", control("success", False), dtype=bool)
    for part in ("update_time", "build_time", "solve_time"):
        logger.add_channel(f"control/{part}", control(part, 0.0))
    def step_weight(task) -> float:
        """ω used by the last control step (0 if inactive; row 0: the initial weight)."""
        current = solution()
        t = current.t if current is not None else run.world.t
        return task.weight_at(t) if task.active else 0.0

    for task in controller.tasks.values():
        key = f"control/tasks/{task.name}"
        logger.add_channel(f"{key}/weight", lambda task=task: step_weight(task))
        logger.add_channel(f"{key}/active", lambda task=task: task.active, dtype=bool)
        logger.add_channel(f"{key}/level", lambda task=task: task.level, dtype=int)
        logger.add_channel(f"{key}/error", lambda task=task: task_error(task, model, run.world.t))
        attrs = {"type": type(task).__name__, "level": task.level,
                 "frame": getattr(task, "frame", ""),
                 "components": json.dumps(list(getattr(task, "components", ())))}
        if isinstance(task, FrameTask):
            logger.add_channel(f"{key}/goal", _frame_goal(task, run), (7,))
        elif isinstance(task, CoMTask | ZMPPreviewTask):
            logger.add_channel(f"{key}/goal", _com_goal(task, run), (3,))
        logger.group_attrs[key] = attrs
    for name, interaction in controller.contacts.items():
        key = f"control/contacts/{name}"
        logger.add_channel(f"{key}/closed", lambda i=interaction: i.closed, dtype=bool)
        if isinstance(interaction, PointContact):
            def force(name=name):
                current = solution()
                if current is None or not current.success or name not in current.wrenches:
                    return np.zeros(3)
                return current.force(name)[:3]
            logger.add_channel(f"{key}/force", force, (3,))
        logger.group_attrs[key] = {"frame": interaction.frame}
    for name, (shape_a, shape_b) in avoided_pairs(run.config, run.scene.shapes).items():
        logger.add_channel(f"distances/{name}", lambda a=shape_a, b=shape_b:
                           model_shape_distance(model, a, b).distance)
    for name, drive in run.scene.drives.items():
        joint = model.q_slice(drive.joint_names[0]).start
        logger.add_channel(f"drives/{name}/position", lambda j=joint: run.world.q[j])
        logger.add_channel(f"drives/{name}/reference", lambda d=drive: d.goal(run.world.t)[0])
    if run.decision is not None:
        add_decision_channels(logger, run)
    measurements = run.measurements
    vertices = max(len(run.floor_contacts), 1)
    logger.add_channel("com", lambda: measurements.com, (3,))
    logger.add_channel("zmp", lambda: measurements.zmp, (3,))
    logger.add_channel("support_polygon", lambda: measurements.support_vertices(vertices),
                       (vertices, 2))
    config = run.config
    logger.attrs.update(run_format=RUN_FORMAT, experiment=config.name,
                        description=config.description, config=config.model_dump_json(),
                        dt=config.dt)
    for obj in config.environment.objects:
        geometry = obj.geometry
        logger.group_attrs[f"scene/objects/{obj.name}"] = {
            "geometry": geometry.kind, "size": np.array(geometry.size or [0.0, 0.0, 0.0]),
            "radius": geometry.radius or 0.0, "length": geometry.length or 0.0,
            "frame": obj.geometry.frame or obj.name, "rgba": np.array(obj.rgba)}
    if config.environment.floor is not None:
        logger.group_attrs["scene/floor"] = {"height": config.environment.floor.height,
                                             "rgba": np.array(config.environment.floor.rgba)}


def add_decision_channels(logger: Hdf5Logger, run: Experiment) -> None:
    """/decision/<action>/interest (T,) and /decision/percepts/<name> (T,) of the engine."""
    decision = run.decision

    def interest(name: str) -> float:
        return 0.0 if decision.decision is None else decision.decision.interests[name]

    def percept(name: str) -> float:
        return float(decision.percepts.get(name, np.nan))

    for name in decision.actions:
        logger.add_channel(f"decision/{name}/interest", lambda n=name: interest(n))
    names = [*decision.fuzzy, *sorted({k for a in decision.actions.values()
                                       for k in type(a).provides}), "dHandBox", "dHandBoxRate",
             "dFeetBox", "dCoMinCH", "dCapture", "dKnees", "dGlutealChair", "boxHeight", "feetX",
             "feetY"]
    for name in dict.fromkeys(names):
        logger.add_channel(f"decision/percepts/{name}", lambda n=name: percept(n))


def add_run_summary(logger: Hdf5Logger, run: Experiment) -> None:
    """Static datasets known at the end of the run: footsteps, events."""
    walking = run.walking
    if walking is not None and walking.pattern is not None:
        steps = walking.pattern.footsteps
        logger.add_dataset("walking/footsteps", np.array(
            [[*s.pose.translation[:2], yaw_of(s.pose.rotation), s.time] for s in steps]
        ).reshape(-1, 4),
            attrs={"feet": json.dumps([s.foot for s in steps])})
    logger.group_attrs["events"] = {"log": json.dumps([e.as_dict() for e in run.events.log])}

