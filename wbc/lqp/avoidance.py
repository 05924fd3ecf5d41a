"""Obstacle avoidance between two shapes, linearised at the closest points (Eq. 2.7).

With d the signed distance of the pair, n the unit normal from shape a to shape b
and p_a, p_b the closest points as material points of their bodies
(:mod:`wbc.model.shapes`),

    ḋ = J_d q̇,   J_d = nᵀ (J_b(p_b) − J_a(p_a)),   d̈ ≈ J_d q̈ + J̇_d q̇,
    J̇_d q̇ = nᵀ (ȧ_b − ȧ_a),   ȧ_p = a_o + α × r + ω × (ω × r) at q̈ = 0,

the motion of the normal and of the closest points being neglected, as in the thesis
(smooth shapes, low speeds). An obstacle moved by something the controller does not
model (a driven board, §3.3.2) has only its position and velocity observed: with
``obstacle_acceleration="zero"`` its point's acceleration (J_b q̈ + ȧ_b) is taken as zero.
The constraint keeps the predicted distance above the
margin: d + s ḋ + s² d̈ / 2 ≥ margin at s = h3 (Eq. 2.7, ``prediction="endpoint"``) or
for every s in [dt, h3] (default, see :mod:`wbc.lqp.anticipation`). It is one row
G X ≤ h: −J_d q̈ ≤ U + J̇_d q̇, U the acceleration bound on −d.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError
from wbc.lqp.anticipation import PREDICTIONS, upper_acceleration_bound
from wbc.lqp.constraint import Constraint
from wbc.model.shapes import WORLD_FRAME, Shape, check_frame, check_pair, model_shape_distance, point_jacobian

if TYPE_CHECKING:
    from wbc.lqp.decision_vector import DecisionVector
    from wbc.model import RobotModel

DEFAULT_AVOIDANCE_HORIZON = 0.1  # h3 [s], as h2
DEFAULT_AVOIDANCE_RECOVERY = 2.0  # a_r [m/s²]
#: How the acceleration of shape b (the obstacle) enters d̈: the model's, or zero.
OBSTACLE_ACCELERATIONS: tuple[str, ...] = ("model", "zero")


def point_drift(model: RobotModel, frame: str, point: np.ndarray) -> np.ndarray:
    """Classical acceleration [m/s²] at q̈ = 0 of the material point ``point`` of ``frame``'s body."""
    if frame == WORLD_FRAME:
        return np.zeros(3)
    lever = np.asarray(point, dtype=float) - model.frame_position(frame)
    drift = model.frame_drift(frame, "local_world_aligned")
    omega = model.frame_velocity(frame, "local_world_aligned")[3:]
    return drift[:3] + np.cross(drift[3:], lever) + np.cross(omega, np.cross(omega, lever))


class ObstacleAvoidance(Constraint):
    """Keep shapes ``shape_a`` and ``shape_b`` at least ``margin`` apart (Eq. 2.7).

    Args:
        name: constraint name.
        shape_a, shape_b: a supported pair (:func:`wbc.model.shapes.check_pair`).
        margin: smallest allowed distance [m].
        horizon: anticipation h3 [s].
        step: control period [s], the shortest prediction checked.
        prediction: ``"horizon"`` or ``"endpoint"`` (Eq. 2.7 as written).
        recovery: a_r [m/s²], the extra separation acceleration asked when closer than
            the margin (see :mod:`wbc.lqp.anticipation`).
        obstacle_acceleration: ``"model"`` (shape b's acceleration as the controller's
            model predicts it) or ``"zero"`` (observed position and velocity only).
    """

    def __init__(
        self,
        name: str,
        shape_a: Shape,
        shape_b: Shape,
        *,
        margin: float = 0.0,
        horizon: float = DEFAULT_AVOIDANCE_HORIZON,
        step: float = 0.01,
        prediction: str = "horizon",
        recovery: float = DEFAULT_AVOIDANCE_RECOVERY,
        obstacle_acceleration: str = "model",
    ) -> None:
        super().__init__(name)
        check_pair(shape_a, shape_b)
        self.shape_a, self.shape_b = shape_a, shape_b
        for label, value, low in (("margin", margin, 0.0), ("horizon", horizon, 1e-12),
                                  ("step", step, 1e-12), ("recovery", recovery, 0.0)):
            if not np.isfinite(value) or value < low:
                raise ConfigError(f"avoidance {name!r}: {label} must be finite and ≥ {low:g}, got {value}")
        if prediction not in PREDICTIONS:
            raise ConfigError(f"avoidance {name!r}: prediction must be one of {PREDICTIONS}, got {prediction!r}")
        if obstacle_acceleration not in OBSTACLE_ACCELERATIONS:
            raise ConfigError(f"avoidance {name!r}: obstacle_acceleration must be one of "
                              f"{OBSTACLE_ACCELERATIONS}, got {obstacle_acceleration!r}")
        self.obstacle_acceleration = obstacle_acceleration
        self.margin, self.horizon, self.step = float(margin), float(horizon), float(step)
        self.prediction, self.recovery = prediction, float(recovery)
        self.distance = np.inf  # at the last write [m]

    def bind(self, model: RobotModel, layout: DecisionVector) -> None:
        check_frame(model, self.shape_a)
        check_frame(model, self.shape_b)

    def inequality_count(self) -> int:
        return 1

    def _side_terms(self, model: RobotModel):
        """(d [m], (nᵀJ_b, −nᵀJ_a) [nv], (nᵀȧ_b, −nᵀȧ_a) [m/s²]) at the model's last update:
        the shapes' parts of J_d and J̇_d q̇."""
        proximity = model_shape_distance(model, self.shape_a, self.shape_b)
        frame_a, frame_b = self.shape_a.frame, self.shape_b.frame
        normal = proximity.normal
        jacobians = (normal @ point_jacobian(model, frame_b, proximity.point_b),
                     -normal @ point_jacobian(model, frame_a, proximity.point_a))
        drifts = (float(normal @ point_drift(model, frame_b, proximity.point_b)),
                  -float(normal @ point_drift(model, frame_a, proximity.point_a)))
        return proximity.distance, jacobians, drifts

    def distance_terms(self, model: RobotModel) -> tuple[float, np.ndarray, float]:
        """(d [m], J_d [nv], J̇_d q̇ [m/s²]) at the model's last update."""
        distance, jacobians, drifts = self._side_terms(model)
        return distance, jacobians[0] + jacobians[1], drifts[0] + drifts[1]

    def write_inequalities(self, model, layout, matrix, vector) -> None:
        """−J_d q̈ ≤ U + J̇_d q̇ with U the bound on −d̈ keeping d above the margin
        (shape b's terms left out of d̈ when its acceleration is taken as zero)."""
        distance, (jacobian_b, jacobian_a), (drift_b, drift_a) = self._side_terms(model)
        rate = float((jacobian_a + jacobian_b) @ model.v)
        bound = upper_acceleration_bound(np.array([distance - self.margin]), np.array([-rate]),
                                         self.horizon, self.step, self.prediction, self.recovery)[0]
        if self.obstacle_acceleration == "zero":
            matrix[0, layout.acceleration] = -jacobian_a
            vector[0] = bound + drift_a
        else:
            matrix[0, layout.acceleration] = -(jacobian_a + jacobian_b)
            vector[0] = bound + drift_a + drift_b
        self.distance = distance
