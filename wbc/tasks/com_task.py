"""Centre-of-mass acceleration task: any subset of the CoM's x, y, z.

J = J_com, J̇ q̇ = J̇_com q̇, ε = c* − c (world frame).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import DimensionError
from wbc.tasks.acceleration_task import AccelerationTask
from wbc.tasks.frame_task import component_rows, select_rate
from wbc.tasks.trajectory import Setpoint, Trajectory

if TYPE_CHECKING:
    from wbc.model import RobotModel

COM_COMPONENTS: tuple[str, ...] = ("x", "y", "z")


class CoMTask(AccelerationTask):
    """Servo the centre of mass of the whole model.

    Args:
        name: task name.
        components: ``"position"`` (default: x, y, z) or a sequence among ``x y z``.
        target: goal CoM position [m], all 3 coordinates or only the selected ones;
            None holds the CoM found at the first evaluation.
        kp, kd, **task_options: see :class:`AccelerationTask`.
    """

    def __init__(
        self,
        name: str,
        *,
        components: str | Sequence[str] = "position",
        target: np.ndarray | None = None,
        **options,
    ) -> None:
        self.rows = component_rows(name, components, COM_COMPONENTS)
        self.components = tuple(COM_COMPONENTS[i] for i in self.rows)
        super().__init__(name, target=target, **options)

    @property
    def dimension(self) -> int:
        return int(self.rows.size)

    def _setpoint(self, target) -> Trajectory:
        target = np.asarray(target, dtype=float).reshape(-1)
        if target.size == 3:
            target = target[self.rows]
        elif target.size != self.rows.size:
            raise DimensionError(
                f"task {self.name!r}: target must have 3 or {self.rows.size} entries, got {target.size}"
            )
        return Setpoint(target, self.dimension)

    def _goal_rate(self, label: str, value: np.ndarray) -> np.ndarray:
        return select_rate(self.name, label, value, 3, self.rows)

    def compute_jacobian(self, model: RobotModel) -> np.ndarray:
        return model.com_jacobian()[self.rows]

    def compute_drift(self, model: RobotModel) -> np.ndarray:
        return model.com_drift()[self.rows]

    def current_position(self, model: RobotModel) -> np.ndarray:
        return model.com()[self.rows]

    def compute_error(self, model: RobotModel, goal: np.ndarray) -> np.ndarray:
        """ε = c* − c on the selected components [m]."""
        goal = np.asarray(goal, dtype=float).reshape(-1)
        if goal.size == 3 and self.rows.size != 3:
            goal = goal[self.rows]
        return goal - model.com()[self.rows]
