"""Frame acceleration task: any subset of the 6 components of a frame's motion.

The frame's twist is taken in its LOCAL_WORLD_ALIGNED form, t = [v_o; ω] = J q̇
(origin velocity and angular velocity, world axes), and J̇ q̇ is the classical
acceleration drift. The pose error to a goal (p*, R*) is, in the same axes,

    ε = [p* − p ; R log₃(Rᵀ R*)]                  (matrix logarithm of SO(3))

so that a PD servo on ε drives the frame to the goal pose along the geodesic.
Components are named ``x y z`` (position) and ``rx ry rz`` (orientation).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from wbc.exceptions import ConfigError, DimensionError
from wbc.tasks.acceleration_task import AccelerationTask
from wbc.tasks.trajectory import Setpoint, Trajectory

if TYPE_CHECKING:
    from wbc.model import RobotModel

COMPONENTS: tuple[str, ...] = ("x", "y", "z", "rx", "ry", "rz")
POSITION: tuple[str, ...] = COMPONENTS[:3]
ORIENTATION: tuple[str, ...] = COMPONENTS[3:]
_NAMED_SETS = {"pose": COMPONENTS, "position": POSITION, "orientation": ORIENTATION}


def component_rows(task: str, components: str | Sequence[str], valid: Sequence[str]) -> np.ndarray:
    """Row indices of named ``components`` among ``valid`` (a set name or a sequence)."""
    if isinstance(components, str):
        if components in _NAMED_SETS and set(_NAMED_SETS[components]) <= set(valid):
            components = _NAMED_SETS[components]
        else:
            components = (components,)
    components = tuple(components)
    unknown = [c for c in components if c not in valid]
    if unknown or not components or len(set(components)) != len(components):
        raise ConfigError(
            f"task {task!r}: components must be distinct names among {tuple(valid)} "
            f"(or 'pose', 'position', 'orientation'), got {components}"
        )
    return np.array([valid.index(c) for c in components], dtype=int)


def select_rate(task: str, label: str, value, full_size: int, rows: np.ndarray) -> np.ndarray:
    """A goal velocity/acceleration given for all components or only the selected ones."""
    value = np.asarray(value, dtype=float).reshape(-1)
    if value.size == full_size:
        return value[rows]
    if value.size == rows.size:
        return value
    raise DimensionError(
        f"task {task!r}: goal {label} must have {full_size} or {rows.size} entries, got {value.size}"
    )


class FrameTask(AccelerationTask):
    """Servo the pose (or part of it) of frame ``frame``.

    Args:
        name: task name.
        frame: model frame name.
        components: ``"pose"`` (default), ``"position"``, ``"orientation"``, or a
            sequence of names among ``x y z rx ry rz``.
        target: goal pose (``pin.SE3``), or a world position [m] (3,) for tasks without
            orientation components; None holds the pose found at the first evaluation.
        kp, kd, **task_options: see :class:`AccelerationTask`.
    """

    def __init__(
        self,
        name: str,
        frame: str,
        *,
        components: str | Sequence[str] = "pose",
        target: pin.SE3 | np.ndarray | None = None,
        **options,
    ) -> None:
        self.frame = frame
        self.rows = component_rows(name, components, COMPONENTS)
        self.components = tuple(COMPONENTS[i] for i in self.rows)
        super().__init__(name, target=target, **options)

    def _resolve(self, model: RobotModel) -> None:
        model.frame_id(self.frame)  # raises UnknownNameError listing the frames

    @property
    def dimension(self) -> int:
        return int(self.rows.size)

    def _goal_pose(self, target) -> pin.SE3:
        """A goal as a pose: an SE3, a position (3,) or a rotation (3, 3) as the task allows."""
        if isinstance(target, pin.SE3):
            return target
        target = np.asarray(target, dtype=float)
        if target.shape == (3,) and np.all(self.rows < 3):
            return pin.SE3(np.eye(3), target)
        if target.shape == (3, 3) and np.all(self.rows >= 3):
            return pin.SE3(target, np.zeros(3))
        raise DimensionError(
            f"task {self.name!r}: goal must be a pin.SE3, a position (3,) for a position-only "
            f"task, or a rotation (3, 3) for an orientation-only task; got shape {target.shape}"
        )

    def _setpoint(self, target) -> Trajectory:
        return Setpoint(self._goal_pose(target), 6)

    def _goal_rate(self, label: str, value: np.ndarray) -> np.ndarray:
        return select_rate(self.name, label, value, 6, self.rows)

    def compute_jacobian(self, model: RobotModel) -> np.ndarray:
        """Rows of the LOCAL_WORLD_ALIGNED frame Jacobian [m × nv]."""
        return model.frame_jacobian(self.frame, "local_world_aligned")[self.rows]

    def compute_drift(self, model: RobotModel) -> np.ndarray:
        """Classical acceleration drift J̇ q̇ of the frame [m/s², rad/s²]."""
        return model.frame_drift(self.frame, "local_world_aligned")[self.rows]

    def current_position(self, model: RobotModel) -> pin.SE3:
        """The frame's world pose."""
        return model.frame_placement(self.frame)

    def pose_error(self, model: RobotModel, goal: pin.SE3) -> np.ndarray:
        """ε = [p* − p; R log₃(Rᵀ R*)] [m, rad], all 6 components."""
        pose = model.frame_placement(self.frame)
        rotation_error = pose.rotation @ pin.log3(pose.rotation.T @ goal.rotation)
        return np.concatenate((goal.translation - pose.translation, rotation_error))

    def compute_error(self, model: RobotModel, goal: pin.SE3) -> np.ndarray:
        """Selected components of :meth:`pose_error`."""
        return self.pose_error(model, self._goal_pose(goal))[self.rows]
