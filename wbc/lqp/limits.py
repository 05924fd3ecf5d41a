"""Actuation limits as bounds on X: torques (2.2), torque rate (2.49), q̈ / q̇ / q (2.3-2.6).

Joint limits bound q̈ of every actuated DoF by the tightest of

    q̈_min ≤ q̈ ≤ q̈_max                                                    (2.3)
    (q̇_min − q̇)/h1 ≤ q̈ ≤ (q̇_max − q̇)/h1                                (2.4)
    q_min ≤ q + s q̇ + s² q̈ / 2 ≤ q_max   for s = h2 (or every s ≤ h2)     (2.5)

merged per DoF as in Eq. 2.6. Where these intervals do not intersect (a joint
arriving fast at its stop), the bound of lower priority gives way — position,
then velocity, then acceleration — instead of leaving an infeasible QP. The
position prediction is checked over the whole horizon by default (see
:mod:`wbc.lqp.anticipation`, which explains why Eq. 2.5 alone overshoots).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError, DimensionError, UnknownNameError
from wbc.lqp.anticipation import PREDICTIONS, upper_acceleration_bound
from wbc.lqp.constraint import Constraint

if TYPE_CHECKING:
    from wbc.lqp.decision_vector import DecisionVector
    from wbc.model import RobotModel

#: Thesis §3 defaults.
DEFAULT_VELOCITY_LIMIT = 5.0  # [rad/s]
DEFAULT_VELOCITY_HORIZON = 0.2  # h1 [s]
DEFAULT_POSITION_HORIZON = 0.1  # h2 [s]
DEFAULT_RECOVERY_ACCELERATION = 20.0  # a_r [rad/s²], see wbc.lqp.anticipation


def _positive(owner: str, label: str, value: float) -> float:
    value = float(value)
    if not np.isfinite(value) or value <= 0.0:
        raise ConfigError(f"{owner}: {label} must be positive and finite, got {value}")
    return value


def per_joint(
    owner: str, label: str, value, joints: tuple[str, ...], default: np.ndarray
) -> np.ndarray:
    """A per-joint array from a scalar, a {joint: value} mapping (others: ``default``) or None."""
    out = np.array(default, dtype=float)
    if value is None:
        return out
    if isinstance(value, Mapping):
        for joint, entry in value.items():
            if joint not in joints:
                raise UnknownNameError("actuated joint", joint, joints)
            out[joints.index(joint)] = float(entry)
    else:
        array = np.asarray(value, dtype=float)
        if array.ndim != 0:
            raise DimensionError(f"{owner}: {label} must be a scalar or a {{joint: value}} mapping")
        out[:] = float(array)
    if np.any(np.isnan(out)) or np.any(out <= 0.0):
        raise ConfigError(f"{owner}: {label} must be positive, got {out.tolist()}")
    return out


class JointLimits(Constraint):
    """Bounds on q̈ of the actuated DoF from acceleration, velocity and position limits.

    Args:
        name: constraint name.
        velocity_limit: |q̇| bound [rad/s]: scalar or {joint: value}; the URDF limit
            applies where it is tighter. Default 5 rad/s (thesis §3).
        acceleration_limit: |q̈| bound [rad/s²]: scalar, {joint: value} or None (none).
        position_limits: {joint: (q_min, q_max)} overriding the URDF limits [rad].
        velocity_horizon: h1 [s] of Eq. 2.4 (default 0.2).
        position_horizon: h2 [s] of Eq. 2.5 (default 0.1).
        step: control period [s], the shortest prediction checked.
        prediction: ``"horizon"`` (Eq. 2.5 for every s in [step, h2]) or ``"endpoint"``
            (Eq. 2.5 at s = h2 only, as written in the thesis).
        recovery_acceleration: a_r [rad/s²], the largest extra deceleration asked of a
            joint found beyond its limit (``"horizon"`` prediction only).
    """

    def __init__(
        self,
        name: str = "joint_limits",
        *,
        velocity_limit=DEFAULT_VELOCITY_LIMIT,
        acceleration_limit=None,
        position_limits: Mapping[str, tuple[float, float]] | None = None,
        velocity_horizon: float = DEFAULT_VELOCITY_HORIZON,
        position_horizon: float = DEFAULT_POSITION_HORIZON,
        step: float = 0.01,
        prediction: str = "horizon",
        recovery_acceleration: float = DEFAULT_RECOVERY_ACCELERATION,
    ) -> None:
        super().__init__(name)
        self.recovery_acceleration = float(recovery_acceleration)
        if not self.recovery_acceleration >= 0.0:
            raise ConfigError(f"{name}: recovery_acceleration must be ≥ 0, got {recovery_acceleration}")
        self.velocity_horizon = _positive(name, "velocity_horizon", velocity_horizon)
        self.position_horizon = _positive(name, "position_horizon", position_horizon)
        self.step = _positive(name, "step", step)
        if prediction not in PREDICTIONS:
            raise ConfigError(f"{name}: prediction must be one of {PREDICTIONS}, got {prediction!r}")
        self.prediction = prediction
        self._velocity_option = velocity_limit
        self._acceleration_option = acceleration_limit
        self._position_option = dict(position_limits or {})

    def bind(self, model: RobotModel, layout: DecisionVector) -> None:
        joints = model.actuated_joint_names
        self.dofs = model.actuated_dofs.copy()
        self.q_indices = np.array([model.q_slice(j).start for j in joints], dtype=int)
        one_coordinate = np.array(
            [model.q_slice(j).stop - model.q_slice(j).start == 1 for j in joints], dtype=bool
        )
        self.q_min = np.where(one_coordinate, model.q_min[self.q_indices], -np.inf)
        self.q_max = np.where(one_coordinate, model.q_max[self.q_indices], np.inf)
        for joint, (low, high) in self._position_option.items():
            if joint not in joints:
                raise UnknownNameError("actuated joint", joint, joints)
            if not low < high:
                raise ConfigError(f"{self.name}: position limits of {joint!r} must satisfy q_min < q_max")
            index = joints.index(joint)
            self.q_min[index], self.q_max[index] = float(low), float(high)
        velocity = per_joint(self.name, "velocity_limit", self._velocity_option, joints,
                             np.full(len(joints), np.inf))
        self.v_max = np.minimum(velocity, model.v_max[self.dofs])
        self.a_max = per_joint(self.name, "acceleration_limit", self._acceleration_option, joints,
                               np.full(len(joints), np.inf))
        self._acceleration_limited = bool(np.isfinite(self.a_max).any())

    def acceleration_bounds(self, model: RobotModel) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) bounds on q̈ of the actuated DoF [rad/s²] (Eq. 2.6, merged)."""
        q = model.q[self.q_indices]
        v = model.v[self.dofs]
        options = (self.position_horizon, self.step, self.prediction, self.recovery_acceleration)
        # both stops in one evaluation: the lower one is the upper one of −q
        both = upper_acceleration_bound(np.concatenate((self.q_max - q, q - self.q_min)),
                                        np.concatenate((v, -v)), *options)
        count = q.size
        position_upper, position_lower = both[:count], -both[count:]
        velocity_upper = (self.v_max - v) / self.velocity_horizon
        velocity_lower = (-self.v_max - v) / self.velocity_horizon
        lower = np.maximum(position_lower, velocity_lower)
        upper = np.minimum(position_upper, velocity_upper)
        crossed = lower > upper
        if crossed.any():
            lower[crossed], upper[crossed] = position_lower[crossed], position_upper[crossed]
        if self._acceleration_limited:
            with_acceleration_lower = np.maximum(lower, -self.a_max)
            with_acceleration_upper = np.minimum(upper, self.a_max)
            kept = with_acceleration_lower <= with_acceleration_upper
            lower[kept], upper[kept] = with_acceleration_lower[kept], with_acceleration_upper[kept]
        return lower, upper

    def tighten_bounds(
        self, model: RobotModel, layout: DecisionVector, lower: np.ndarray, upper: np.ndarray
    ) -> None:
        low, high = self.acceleration_bounds(model)
        columns = layout.acceleration.start + self.dofs
        np.maximum(lower[columns], low, out=low)
        np.minimum(upper[columns], high, out=high)
        lower[columns], upper[columns] = low, high


class TorqueLimits(Constraint):
    """−τ_max ≤ τ ≤ τ_max (Eq. 2.2), τ_max from the URDF unless overridden by joint name.

    Args:
        name: constraint name.
        torque_limits: {joint: τ_max [N·m]} overriding ``model.tau_max``, or a scalar for all.
    """

    def __init__(self, name: str = "torque_limits", *, torque_limits=None) -> None:
        super().__init__(name)
        self._option = torque_limits

    def bind(self, model: RobotModel, layout: DecisionVector) -> None:
        self.tau_max = per_joint(self.name, "torque_limits", self._option,
                                 model.actuated_joint_names, model.tau_max)

    def tighten_bounds(
        self, model: RobotModel, layout: DecisionVector, lower: np.ndarray, upper: np.ndarray
    ) -> None:
        columns = layout.torque
        np.maximum(lower[columns], -self.tau_max, out=lower[columns])
        np.minimum(upper[columns], self.tau_max, out=upper[columns])


class TorqueRateLimit(Constraint):
    """|τ − τ_p| ≤ τ̇_max dt around the previous torque τ_p (Eq. 2.49).

    Inactive until :meth:`set_previous_torque` has been called (the first step).

    Args:
        name: constraint name.
        rate_limit: τ̇_max [N·m/s], scalar or {joint: value} (other joints unbounded).
        step: dt [s], the time between two successive torques.
    """

    def __init__(self, name: str = "torque_rate_limit", *, rate_limit, step: float = 0.01) -> None:
        super().__init__(name)
        self._option = rate_limit
        self.step = _positive(name, "step", step)
        self.previous_torque: np.ndarray | None = None

    def bind(self, model: RobotModel, layout: DecisionVector) -> None:
        self.rate_max = per_joint(self.name, "rate_limit", self._option, model.actuated_joint_names,
                                  np.full(model.na, np.inf))
        self._na = model.na

    def set_previous_torque(self, torque: np.ndarray | None) -> None:
        """τ_p [N·m] of Eq. 2.49: the torque applied at the previous step (None: inactive)."""
        if torque is None:
            self.previous_torque = None
            return
        torque = np.asarray(torque, dtype=float)
        if torque.shape != (self._na,):
            raise DimensionError(f"{self.name}: previous torque must have shape ({self._na},), got {torque.shape}")
        self.previous_torque = torque.copy()

    def tighten_bounds(
        self, model: RobotModel, layout: DecisionVector, lower: np.ndarray, upper: np.ndarray
    ) -> None:
        if self.previous_torque is None:
            return
        columns = layout.torque
        reach = self.rate_max * self.step
        np.maximum(lower[columns], self.previous_torque - reach, out=lower[columns])
        np.minimum(upper[columns], self.previous_torque + reach, out=upper[columns])
