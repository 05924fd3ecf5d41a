"""Joint torque task: servo the torques of actuated joints, by name (Eq. 2.29, joint space)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError, UnknownNameError
from wbc.tasks.layout import DecisionLayout
from wbc.tasks.task import check_joint_names
from wbc.tasks.wrench_task import WrenchTask

if TYPE_CHECKING:
    from wbc.model import RobotModel


class TorqueTask(WrenchTask):
    """Ask the actuators of ``joints`` for torques ``target`` [N·m].

    Args:
        name: task name.
        joints: actuated joint names; None for all, in ``model.actuated_joint_names`` order.
        target: {joint: torque} or a vector in the order of ``joints``; zero if None.
        **options: servo, measurement and the :class:`Task` options (see :class:`WrenchTask`).

    The generalized force of these torques is S_jᵀ τ_j, so J_w = S_j (rows of S).
    """

    def __init__(
        self,
        name: str,
        joints: Sequence[str] | None = None,
        *,
        target: Mapping[str, float] | np.ndarray | None = None,
        **options,
    ) -> None:
        self.joints: tuple[str, ...] | None = check_joint_names(name, joints)
        self._dict_target = target if isinstance(target, Mapping) else None
        super().__init__(name, target=None if self._dict_target is not None else target, **options)
        self._actuated = np.zeros(0, dtype=int)

    def _resolve(self, model: RobotModel) -> None:
        joints = self.joints if self.joints is not None else model.actuated_joint_names
        self._actuated = np.array([model.actuated_index(j) for j in joints], dtype=int)
        self.joints = tuple(joints)
        self._selection = model.selection[self._actuated]
        if self._dict_target is not None:
            unknown = [j for j in self._dict_target if j not in self.joints]
            if unknown:
                raise UnknownNameError("joint of task " + repr(self.name), unknown[0], self.joints)
            self._pending_target = np.array([float(self._dict_target.get(j, 0.0)) for j in self.joints])
            self._dict_target = None

    @property
    def dimension(self) -> int:
        if self._model is None and self.joints is None:
            raise ConfigError(f"task {self.name!r}: dimension is known once bound to a model")
        return len(self.joints)

    def columns(self, layout: DecisionLayout) -> np.ndarray:
        return layout.torque.start + self._actuated

    def wrench_jacobian(self, model: RobotModel, layout: DecisionLayout) -> np.ndarray:
        return self._selection
