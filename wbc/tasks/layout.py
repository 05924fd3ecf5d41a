"""What a task needs to know of the decision vector X = [q̈, χ], χ = [w_c, τ] (Eq. 2.1).

The controller's decision vector (``wbc.lqp.DecisionVector``) owns the layout;
tasks only see this protocol, so that no task does offset arithmetic and the
task package does not depend on the controller package.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


class DecisionLayout(Protocol):
    """Columns of the dynamic variable X [size] by name."""

    @property
    def size(self) -> int:
        """Number of entries of X."""

    @property
    def acceleration(self) -> slice:
        """Columns of the generalized acceleration q̈ [nv]."""

    @property
    def torque(self) -> slice:
        """Columns of the actuator torques τ [na], in ``model.actuated_joint_names`` order."""

    def wrench(self, name: str) -> slice:
        """Columns of the wrench of contact or closure ``name`` (3 or 6 entries)."""

    def wrench_jacobian(self, name: str) -> np.ndarray:
        """Jacobian J_w [k × nv] through which wrench ``name`` acts (J_wᵀ w is its generalized force)."""
