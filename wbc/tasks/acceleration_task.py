"""Acceleration tasks: ‖K_N K_H (J q̈ + J̇ q̇ − ẗ_des)‖² (Eqs. 2.27-2.28).

E = [J 0] and f = ẗ_des − J̇ q̇, with ẗ_des from a PD servo on the goal trajectory
(Eq. 2.41). A subclass gives the Jacobian, the drift J̇ q̇, the current position
and the position error ε to a goal; velocities are J q̇.
"""

from __future__ import annotations

from abc import abstractmethod
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import DimensionError
from wbc.tasks.layout import DecisionLayout
from wbc.tasks.servo import PDServo
from wbc.tasks.task import Task
from wbc.tasks.trajectory import Setpoint, Trajectory, TrajectoryPoint

if TYPE_CHECKING:
    from wbc.model import RobotModel


class AccelerationTask(Task):
    """A task on the acceleration of a part of the robot.

    Args:
        name: task name.
        kp: servo stiffness Kp [s⁻²] (scalar or per component).
        kd: servo damping Kd [s⁻¹]; default 2√Kp.
        target: constant goal (task-specific form), or None to hold the position
            found at the first evaluation.
        **task_options: weight, level, active, homogenization, normalization (:class:`Task`).
    """

    def __init__(self, name: str, *, kp=10.0, kd=None, target=None, **task_options) -> None:
        super().__init__(name, **task_options)
        self.servo = PDServo(kp, kd)
        self._pending_target = target
        self.trajectory: Trajectory | None = None

    # --- what a subclass provides --------------------------------------------------------

    @abstractmethod
    def compute_jacobian(self, model: RobotModel) -> np.ndarray:
        """Task Jacobian J [m × nv]."""

    @abstractmethod
    def compute_drift(self, model: RobotModel) -> np.ndarray:
        """J̇ q̇ [m]: the task acceleration at q̈ = 0."""

    @abstractmethod
    def current_position(self, model: RobotModel):
        """Current task position, in the form of a goal (vector, or SE3 for poses)."""

    @abstractmethod
    def compute_error(self, model: RobotModel, goal) -> np.ndarray:
        """Position error ε [m] from the current position to ``goal``."""

    def _setpoint(self, target) -> Trajectory:
        """Turn a user target into a trajectory; subclasses convert their own forms."""
        return Setpoint(target, self.dimension)

    # --- goals ---------------------------------------------------------------------------

    def set_target(self, target) -> None:
        """Reach a constant goal (zero goal velocity and acceleration)."""
        if self._model is None:
            self._pending_target = target
        else:
            self.trajectory = self._setpoint(target)

    def set_trajectory(self, trajectory: Trajectory) -> None:
        """Track ``trajectory``: a callable t -> TrajectoryPoint (feed-forward of Eq. 2.41)."""
        if not callable(trajectory):
            raise TypeError(f"task {self.name!r}: trajectory must be callable t -> TrajectoryPoint")
        self._pending_target = None
        self.trajectory = trajectory

    def bind(self, model: RobotModel) -> None:
        super().bind(model)
        if self._pending_target is not None:
            self.trajectory = self._setpoint(self._pending_target)
            self._pending_target = None

    def goal(self, model: RobotModel, t: float) -> TrajectoryPoint:
        """Goal at ``t``; without a target, the position held since the first evaluation."""
        self.bind(model)
        if self.trajectory is None:
            self.trajectory = Setpoint(self.current_position(model), self.dimension)
        return self.trajectory(t)

    def _goal_rate(self, label: str, value: np.ndarray) -> np.ndarray:
        value = np.asarray(value, dtype=float).reshape(-1)
        if value.shape != (self.dimension,):
            raise DimensionError(
                f"task {self.name!r}: goal {label} must have {self.dimension} entries, got {value.shape}"
            )
        return value

    # --- servo and terms -----------------------------------------------------------------

    def velocity(self, model: RobotModel) -> np.ndarray:
        """Task velocity J q̇ [m]."""
        return self.compute_jacobian(model) @ model.v

    def desired_acceleration(self, model: RobotModel, t: float) -> np.ndarray:
        """ẗ_des = ẗ_goal + Kp ε + Kd (ṫ_goal − ṫ) (Eq. 2.41)."""
        point = self.goal(model, t)
        error = self.compute_error(model, point.position)
        velocity_error = self._goal_rate("velocity", point.velocity) - self.velocity(model)
        return self.servo.desired_acceleration(
            error, velocity_error, self._goal_rate("acceleration", point.acceleration)
        )

    def task_matrix(
        self, model: RobotModel, layout: DecisionLayout, t: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """E = [J 0], f = ẗ_des − J̇ q̇ (Eq. 2.28)."""
        self.bind(model)
        jacobian = self.compute_jacobian(model)
        matrix = np.zeros((self.dimension, layout.size))
        matrix[:, layout.acceleration] = jacobian
        goal = self.desired_acceleration(model, t) - self.compute_drift(model)
        return matrix, goal, jacobian
