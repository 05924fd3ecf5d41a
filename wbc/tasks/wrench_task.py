"""Wrench tasks: ‖K_N K_H (w − w_des)‖² on part of the action variable χ (Eqs. 2.29-2.30).

E = [0 S_w] selects the wrench w = S_w χ; f = w_des, the goal wrench, or the output
of a force PI servo (Eq. 2.42) fed with a measured wrench. Unless told otherwise
the controller feeds back the wrench it commanded at its previous step
(``measurement="command"``); with ``measurement="external"`` the user calls
:meth:`WrenchTask.measure` (e.g. with a force sensor's reading) before each step.
"""

from __future__ import annotations

from abc import abstractmethod
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError, DimensionError
from wbc.tasks.layout import DecisionLayout
from wbc.tasks.servo import ForcePIServo
from wbc.tasks.task import Task
from wbc.tasks.trajectory import Setpoint, Trajectory

if TYPE_CHECKING:
    from wbc.model import RobotModel

MEASUREMENTS: tuple[str, ...] = ("command", "external")


class WrenchTask(Task):
    """A task on a wrench of the action variable χ = [w_c, τ].

    Args:
        name: task name.
        target: goal wrench [N, N·m] (zero if None), or set a trajectory with
            :meth:`set_trajectory` (its ``position`` is the goal wrench).
        servo: a :class:`ForcePIServo` (Eq. 2.42), or None for w_des = w_goal.
        measurement: ``"command"`` (the controller's previous command) or ``"external"``.
        **task_options: weight, level, active, homogenization, normalization (:class:`Task`).
    """

    def __init__(
        self,
        name: str,
        *,
        target: np.ndarray | None = None,
        servo: ForcePIServo | None = None,
        measurement: str = "command",
        **task_options,
    ) -> None:
        super().__init__(name, **task_options)
        if servo is not None and not isinstance(servo, ForcePIServo):
            raise ConfigError(f"task {name!r}: servo must be a ForcePIServo or None")
        if measurement not in MEASUREMENTS:
            raise ConfigError(f"task {name!r}: measurement must be one of {MEASUREMENTS}, got {measurement!r}")
        self.servo = servo
        self.measurement = measurement
        self.measured: np.ndarray | None = None
        self._pending_target = target
        self.trajectory: Trajectory | None = None

    # --- what a subclass provides --------------------------------------------------------

    @abstractmethod
    def columns(self, layout: DecisionLayout) -> np.ndarray:
        """Columns of X holding the task's wrench entries [m]."""

    @abstractmethod
    def wrench_jacobian(self, model: RobotModel, layout: DecisionLayout) -> np.ndarray:
        """J_w [m × nv]: the wrench's generalized force is J_wᵀ w (defines Λ for K_H, K_N)."""

    # --- goal and measurement ------------------------------------------------------------

    def _check_wrench(self, label: str, value) -> np.ndarray:
        value = np.asarray(value, dtype=float).reshape(-1)
        if value.shape != (self.dimension,):
            raise DimensionError(
                f"task {self.name!r}: {label} must have {self.dimension} entries, got {value.shape}"
            )
        if not np.all(np.isfinite(value)):
            raise DimensionError(f"task {self.name!r}: {label} must be finite, got {value}")
        return value

    def set_target(self, target) -> None:
        """A constant goal wrench (checked against the task size at the next evaluation)."""
        self._pending_target = target
        self.trajectory = None

    def set_trajectory(self, trajectory: Trajectory) -> None:
        """A goal wrench varying in time (callable t -> TrajectoryPoint; ``position`` is used)."""
        if not callable(trajectory):
            raise TypeError(f"task {self.name!r}: trajectory must be callable t -> TrajectoryPoint")
        self._pending_target = None
        self.trajectory = trajectory

    def _goal_trajectory(self) -> Trajectory:
        if self.trajectory is None:
            target = np.zeros(self.dimension) if self._pending_target is None else self._pending_target
            self.trajectory = Setpoint(self._check_wrench("target", target))
            self._pending_target = None
        return self.trajectory

    def measure(self, wrench: np.ndarray) -> None:
        """Record the measured wrench fed to the PI servo at the next evaluation."""
        self.measured = self._check_wrench("measured wrench", wrench)

    def desired_wrench(self, t: float) -> np.ndarray:
        """w_des at ``t`` [N, N·m] (Eq. 2.42 with a servo, else the goal)."""
        goal = self._check_wrench("goal", self._goal_trajectory()(t).position)
        if self.servo is None:
            return goal
        measured = goal if self.measured is None else self.measured
        return self.servo.desired_wrench(goal, measured, t)

    # --- terms ---------------------------------------------------------------------------

    def task_matrix(
        self, model: RobotModel, layout: DecisionLayout, t: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """E = [0 S_w], f = w_des (Eq. 2.30)."""
        self.bind(model)
        matrix = np.zeros((self.dimension, layout.size))
        matrix[np.arange(self.dimension), self.columns(layout)] = 1.0
        return matrix, self.desired_wrench(t), self.wrench_jacobian(model, layout)
