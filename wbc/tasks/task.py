"""Base of every task: T = ‖K_N K_H (E X − f)‖², weighted by ω (Eqs. 2.26, 2.48).

A concrete task only says what it controls (:meth:`Task.task_matrix`: E over the
decision vector X, the goal f, and the Jacobian J that defines its task-space
inertia Λ = (J M⁻¹ Jᵀ)⁻¹). The base class turns them once into the cost terms
A = K_N K_H E, b = K_N K_H f (:meth:`Task.terms`) and gives the weight ω(t)
(:meth:`Task.weight_at`); the cost in a weighted sum is ω² ‖A X − b‖² (Algorithm 6).
Tasks know nothing of solvers: ``wbc.lqp`` turns the terms into QP objectives.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError
from wbc.tasks.homogenization import check_homogenization, check_normalization, task_scaling
from wbc.tasks.layout import DecisionLayout
from wbc.tasks.weight_schedule import WeightSchedule

if TYPE_CHECKING:
    from wbc.model import RobotModel


def check_weight(task: str, weight: float | WeightSchedule) -> float | WeightSchedule:
    if isinstance(weight, WeightSchedule):
        return weight
    value = float(weight)
    if not np.isfinite(value) or value < 0.0:
        raise ConfigError(f"task {task!r}: weight must be finite and non-negative, got {weight}")
    return value


def check_joint_names(task: str, joints: Sequence[str] | None) -> tuple[str, ...] | None:
    """``joints`` as a tuple of distinct names (None: every actuated joint, resolved later)."""
    if joints is None:
        return None
    joints = tuple(joints)
    if len(joints) == 0:
        raise ConfigError(f"task {task!r}: joints must name at least one joint")
    if len(set(joints)) != len(joints):
        raise ConfigError(f"task {task!r}: joints are repeated in {joints}")
    return joints


class Task(ABC):
    """A task of the LQP: what the robot should do (§2.3.1).

    Args:
        name: unique name of the task in a controller.
        weight: ω [-] (cost ω² T in the weighted strategy), or a :class:`WeightSchedule`.
        level: priority in the hierarchical strategy (0 is the highest).
        active: whether the task enters the problem.
        homogenization: K_H, ``"identity"``, ``"inertia"`` (Λ) or ``"inverse_inertia"`` (Λ⁻¹).
        normalization: K_N, ``"identity"`` or ``"inverse_inertia"`` (√Λ⁻¹).
    """

    def __init__(
        self,
        name: str,
        *,
        weight: float | WeightSchedule = 1.0,
        level: int = 0,
        active: bool = True,
        homogenization: str = "identity",
        normalization: str = "identity",
    ) -> None:
        if not isinstance(name, str) or not name:
            raise ConfigError(f"a task needs a non-empty name, got {name!r}")
        self.name = name
        self._weight = check_weight(name, weight)
        self.level = self._check_level(level)
        self.active = bool(active)
        self.homogenization = check_homogenization(name, homogenization)
        self.normalization = check_normalization(name, normalization)
        self._model: RobotModel | None = None

    def _check_level(self, level: int) -> int:
        if int(level) != level or level < 0:
            raise ConfigError(f"task {self.name!r}: level must be a non-negative integer, got {level}")
        return int(level)

    # --- weight, level, activity ---------------------------------------------------------

    @property
    def weight(self) -> float | WeightSchedule:
        """The weight ω, constant or scheduled."""
        return self._weight

    @weight.setter
    def weight(self, value: float | WeightSchedule) -> None:
        self._weight = check_weight(self.name, value)

    def weight_at(self, t: float) -> float:
        """ω(t) [-]."""
        return self._weight(t) if isinstance(self._weight, WeightSchedule) else self._weight

    def schedule_weight(self, weight: float, start: float, duration: float) -> None:
        """Move the weight to ``weight`` from ``start`` over ``duration`` [s] (Eq. 2.50)."""
        self._weight = WeightSchedule.transition(self.weight_at(start), weight, start, duration)

    def activate(self) -> None:
        self.active = True

    def deactivate(self) -> None:
        self.active = False

    # --- names ---------------------------------------------------------------------------

    def bind(self, model: RobotModel) -> None:
        """Resolve the task's names against ``model`` (raises on unknown names); idempotent."""
        if self._model is not model:
            self._resolve(model)
            self._model = model

    def _resolve(self, model: RobotModel) -> None:
        """Look names up in ``model`` and keep indices; subclasses override."""

    def bind_layout(self, layout: DecisionLayout) -> None:
        """Resolve names of the decision vector (contacts); subclasses that need it override."""

    # --- terms ---------------------------------------------------------------------------

    @property
    @abstractmethod
    def dimension(self) -> int:
        """Number of rows m of the task."""

    @abstractmethod
    def task_matrix(
        self, model: RobotModel, layout: DecisionLayout, t: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(E [m × size], f [m], J [m × nv]) at the model's last update and time ``t`` [s]."""

    def terms(
        self, model: RobotModel, layout: DecisionLayout, t: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """(A, b) = (K_N K_H E, K_N K_H f): the cost is ‖A X − b‖² = T (Eq. 2.26)."""
        self.bind_layout(layout)
        self.bind(model)
        matrix, goal, jacobian = self.task_matrix(model, layout, t)
        if self.homogenization == "identity" and self.normalization == "identity":
            return matrix, goal
        scaling = task_scaling(
            model.mass_matrix_inverse, jacobian, self.homogenization, self.normalization
        )
        return scaling @ matrix, scaling @ goal

    def __repr__(self) -> str:
        state = "active" if self.active else "inactive"
        return f"{type(self).__name__}({self.name!r}, weight={self._weight}, level={self.level}, {state})"
