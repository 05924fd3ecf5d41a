"""Joint (multi-joint) acceleration task: any subset of the DoF by joint name.

J selects the velocity DoF of the joints, J̇ q̇ = 0, and the position error is the
difference on the configuration manifold, ε = q_goal ⊖ q (``pin.difference``),
so that the free flyer (``root_joint``: 7 coordinates, 6 DoF in its local frame)
is handled like any joint.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from wbc.exceptions import ConfigError, DimensionError, UnknownNameError
from wbc.tasks.acceleration_task import AccelerationTask
from wbc.tasks.task import check_joint_names
from wbc.tasks.trajectory import Setpoint, Trajectory

if TYPE_CHECKING:
    from wbc.model import RobotModel


class JointTask(AccelerationTask):
    """Servo the positions of ``joints`` (default: every actuated joint).

    Args:
        name: task name.
        joints: joint names, in the order of the task rows; None for all actuated joints.
        target: goal positions, as {joint name: value} (one-coordinate joints) or a vector
            of the joints' configuration coordinates in order [rad, m; quaternion for the
            free flyer]; None holds the configuration found at the first evaluation.
        kp, kd, **task_options: see :class:`AccelerationTask`.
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
        super().__init__(name, target=target, **options)
        self._q_indices = np.zeros(0, dtype=int)
        self._v_indices = np.zeros(0, dtype=int)
        self._jacobian: np.ndarray | None = None
        self._drift: np.ndarray | None = None

    def _resolve(self, model: RobotModel) -> None:
        joints = self.joints if self.joints is not None else model.actuated_joint_names
        for joint in joints:
            if joint not in model.joint_names:
                raise UnknownNameError("joint", joint, model.joint_names)
        self.joints = tuple(joints)
        self._q_indices = np.concatenate(
            [np.arange(model.nq)[model.q_slice(j)] for j in self.joints]
        ).astype(int)
        self._v_indices = model.dof_indices(self.joints)
        self._jacobian = np.zeros((self._v_indices.size, model.nv))
        self._jacobian[np.arange(self._v_indices.size), self._v_indices] = 1.0
        self._drift = np.zeros(self._v_indices.size)

    @property
    def dimension(self) -> int:
        if self._model is None:
            raise ConfigError(f"task {self.name!r}: dimension is known once bound to a model")
        return int(self._v_indices.size)

    @property
    def dof_indices(self) -> np.ndarray:
        """Velocity indices of the task rows (after binding)."""
        return self._v_indices.copy()

    def _setpoint(self, target) -> Trajectory:
        if isinstance(target, Mapping):
            positions = np.full(self._q_indices.size, np.nan)
            offsets = np.cumsum([0] + [self._model.q_slice(j).stop - self._model.q_slice(j).start
                                       for j in self.joints])
            for joint, value in target.items():
                if joint not in self.joints:
                    raise UnknownNameError("joint of task " + repr(self.name), joint, self.joints)
                start, stop = offsets[self.joints.index(joint)], offsets[self.joints.index(joint) + 1]
                if stop - start != 1:
                    raise DimensionError(f"joint {joint!r} has {stop - start} coordinates: give a vector target")
                positions[start] = float(value)
            missing = [j for j, s in zip(self.joints, offsets[:-1]) if np.isnan(positions[s])]
            if missing:
                raise ConfigError(f"task {self.name!r}: target misses joints {missing}")
            target = positions
        target = np.asarray(target, dtype=float).reshape(-1)
        if target.shape != self._q_indices.shape:
            raise DimensionError(
                f"task {self.name!r}: target must have {self._q_indices.size} coordinates "
                f"(joints {self.joints}), got {target.shape}"
            )
        return Setpoint(target, self.dimension)

    def compute_jacobian(self, model: RobotModel) -> np.ndarray:
        """Selection of the task DoF [m × nv]."""
        self.bind(model)
        return self._jacobian

    def compute_drift(self, model: RobotModel) -> np.ndarray:
        """Zero: joint velocities are the coordinates of q̇ [m]."""
        self.bind(model)
        return self._drift

    def current_position(self, model: RobotModel) -> np.ndarray:
        """The joints' configuration coordinates [Σ nq_j]."""
        self.bind(model)
        return model.q[self._q_indices]

    def compute_error(self, model: RobotModel, goal: np.ndarray) -> np.ndarray:
        """ε = q_goal ⊖ q on the task DoF [rad, m]."""
        self.bind(model)
        q = model.q
        q_goal = q.copy()
        q_goal[self._q_indices] = goal
        return pin.difference(model.model, q, q_goal)[self._v_indices]

    def velocity(self, model: RobotModel) -> np.ndarray:
        self.bind(model)
        return model.v[self._v_indices]
