"""Ball-and-socket closure: two frames kept at the same point (§1.2.3.2, Eq. 1.52-1.53).

The constrained velocity is the translational velocity of frame b's origin relative
to the point of frame a's body that coincides with it, in world axes,

    t_k = (J_b − J_a(p_b)) q̇,    p_ab = p_b − p_a                  (Eq. 1.52, world-aligned)

and the local solve imposes p_ab(t + dt) = p_ab(t) + t_k dt = 0:

    Δw_k = −Ȳ[k, k]⁻¹ (t_k⁽ⁱ⁾ + p_ab(t)/dt)                            (Eq. 1.53)

w_k [N] is the force frame a's body exerts on frame b's body at p_b (world axes);
the closure is always active when enabled and warm-started from the last step.
"""

from __future__ import annotations

import numpy as np

from wbc.model.shapes import WORLD_FRAME, point_jacobian
from wbc.sim.constraint import Constraint, inverse_or_pseudo_inverse


class BallAndSocketConstraint(Constraint):
    """Keep the origins of ``frame_a`` and ``frame_b`` coincident (3 rows).

    Args:
        frame_a, frame_b: model frame names (``"universe"`` for the world).
        name: constraint name (default ``"<frame_a>-<frame_b>"``).
    """

    def __init__(self, frame_a: str, frame_b: str, *, name: str | None = None) -> None:
        super().__init__(name or f"{frame_a}-{frame_b}")
        self.frames = (frame_a, frame_b)
        self._force = np.zeros(3)
        self.gap = np.zeros(3)

    def init(self, world) -> None:
        super().init(world)
        for frame in self.frames:
            if frame != WORLD_FRAME:
                world.model.frame_id(frame)

    def _position(self, frame: str) -> np.ndarray:
        return np.zeros(3) if frame == WORLD_FRAME else self.world.model.frame_position(frame)

    def update(self, dt: float) -> None:
        frame_a, frame_b = self.frames
        position_b = self._position(frame_b)
        self.gap = position_b - self._position(frame_a)
        self.jacobian = point_jacobian(self.world.model, frame_b, position_b) - point_jacobian(
            self.world.model, frame_a, position_b
        )
        self._active = True

    def begin_solve(self, admittance: np.ndarray, dt: float, warm_start: bool = True) -> np.ndarray:
        self._inverse = inverse_or_pseudo_inverse(admittance)
        self._w = self._force.copy() if warm_start else np.zeros(3)
        self._gap_velocity = self.gap / dt
        return self._w.copy()

    def solve(self, velocity: np.ndarray, admittance: np.ndarray, dt: float) -> np.ndarray:
        delta = -self._inverse @ (velocity + self._gap_velocity)  # Eq. 1.53
        self._w += delta
        return delta

    def end_solve(self) -> None:
        self._force = self._w.copy()

    def _clear_force(self) -> None:
        self._force = np.zeros(3)

    @property
    def force(self) -> np.ndarray:
        """Force on frame b's body by frame a's body at b's origin, world axes [N], shape (3,)."""
        return self._force.copy()
