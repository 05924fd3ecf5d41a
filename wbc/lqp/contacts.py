"""Frictional point contacts of the robot with its environment (Eqs. 2.9-2.10).

The force w [N] of a point contact is the force the environment exerts on the
robot at the point, a world-frame 3-vector; its generalized force is J_cᵀ w with J_c
the translational LOCAL_WORLD_ALIGNED Jacobian of the contact frame.

Closed (Eq. 2.10): the point does not accelerate, J_c q̈ + J̇_c q̇ = 0, and the force
stays in the Coulomb cone ‖w − (w·n) n‖ ≤ μ (w·n) (Eq. 2.9), linearised by ``npan``
facets C w ≤ 0. The polyhedral cone is *inscribed*: its edges (generators)

    g_k = n + μ (cos θ_k t₁ + sin θ_k t₂),   θ_k = 2πk / npan,

lie on the true cone, so every force it admits is admissible; its facets are

    (cos φ_k t₁ + sin φ_k t₂)·w − μ cos(π / npan) (n·w) ≤ 0,   φ_k = (2k + 1)π / npan.

Open: w = 0 (bounds), the point moves freely; the columns of w stay in X.

The drift of the kinematic rows is the body's *spatial* acceleration at the point,
J̇_c q̇ = a_p − ω × v_p (a_p the classical acceleration at q̈ = 0). It equals the
classical drift while the contact sticks (v_p = 0); when a simulated foot rotates
slightly (ω ≠ 0), it keeps the rows of the foot's points consistent, whereas zero
classical accelerations of three or more points of a spinning body contradict each
other (their centripetal parts ω × (ω × r) are not a rigid acceleration field).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError
from wbc.lqp.constraint import Interaction
from wbc.model.shapes import normal_basis

if TYPE_CHECKING:
    from wbc.lqp.decision_vector import DecisionVector
    from wbc.model import RobotModel

DEFAULT_FACETS = 8


def _unit_normal(owner: str, normal: Sequence[float]) -> np.ndarray:
    normal = np.asarray(normal, dtype=float)
    norm = float(np.linalg.norm(normal)) if normal.shape == (3,) else 0.0
    if not np.isfinite(norm) or norm < 1e-12:
        raise ConfigError(f"{owner}: normal must be a non-zero 3-vector, got {normal}")
    return normal / norm


def friction_cone_generators(mu: float, normal: np.ndarray, npan: int = DEFAULT_FACETS) -> np.ndarray:
    """Edges g_k of the inscribed linearised cone [npan × 3], unit normal component."""
    basis = normal_basis(normal)
    angles = 2.0 * np.pi * np.arange(npan) / npan
    tangential = np.cos(angles)[:, None] * basis[:, 0] + np.sin(angles)[:, None] * basis[:, 1]
    return basis[:, 2] + mu * tangential


def friction_cone_facets(mu: float, normal: np.ndarray, npan: int = DEFAULT_FACETS) -> np.ndarray:
    """C [npan × 3] with C w ≤ 0 the inscribed linearised cone (module docstring)."""
    basis = normal_basis(normal)
    angles = (2.0 * np.arange(npan) + 1.0) * np.pi / npan
    outward = np.cos(angles)[:, None] * basis[:, 0] + np.sin(angles)[:, None] * basis[:, 1]
    return outward - mu * np.cos(np.pi / npan) * basis[:, 2]


class PointContact(Interaction):
    """A frictional point contact at model frame ``frame`` (Eq. 2.10).

    Args:
        name: contact name (its force is reported under it).
        frame: model frame at the contact point.
        mu: friction coefficient μ ≥ 0.
        normal: contact normal n in the world, pointing from the environment into
            the robot (default +z, the floor).
        npan: number of facets of the linearised cone (≥ 3, default 8).
        closed: initial state.
    """

    wrench_size = 3

    def __init__(
        self,
        name: str,
        frame: str,
        *,
        mu: float = 1.5,
        normal: Sequence[float] = (0.0, 0.0, 1.0),
        npan: int = DEFAULT_FACETS,
        closed: bool = True,
    ) -> None:
        super().__init__(name, closed)
        self.frame = frame
        self.mu = float(mu)
        if not np.isfinite(self.mu) or self.mu < 0.0:
            raise ConfigError(f"contact {name!r}: mu must be finite and ≥ 0, got {mu}")
        if int(npan) != npan or npan < 3:
            raise ConfigError(f"contact {name!r}: npan must be an integer ≥ 3, got {npan}")
        self.npan = int(npan)
        self.normal = _unit_normal(f"contact {name!r}", normal)
        self.facets = friction_cone_facets(self.mu, self.normal, self.npan)

    def bind(self, model: RobotModel, layout: DecisionVector) -> None:
        model.frame_id(self.frame)  # raises UnknownNameError listing the frames

    def jacobian(self, model: RobotModel) -> np.ndarray:
        """J_c [3 × nv]: the point's world velocity is J_c q̇."""
        return model.frame_jacobian(self.frame, "local_world_aligned")[:3]

    def drift(self, model: RobotModel) -> np.ndarray:
        """J̇_c q̇ [3]: spatial acceleration of the body at the point at q̈ = 0 [m/s²].

        The classical drift minus ω × v_p (module docstring), read from the model cache.
        """
        return model.frame_spatial_drift(self.frame, "local_world_aligned")[:3]

    def equality_count(self) -> int:
        return 3 if self.closed else 0

    def inequality_count(self) -> int:
        return self.npan if self.closed else 0

    def write_equalities(self, model, layout, matrix, vector) -> None:
        """[J_c 0] X = −J̇_c q̇."""
        matrix[:, layout.acceleration] = self.jacobian(model)
        np.negative(self.drift(model), out=vector)

    def write_inequalities(self, model, layout, matrix, vector) -> None:
        """[0 C S_w] X ≤ 0."""
        matrix[:, layout.wrench(self.name)] = self.facets

    def __repr__(self) -> str:
        state = "closed" if self.closed else "open"
        return f"PointContact({self.name!r}, frame={self.frame!r}, mu={self.mu}, {state})"
