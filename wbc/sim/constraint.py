"""Base class of the simulator's constraints and their Gauss-Seidel interface (§1.2.3).

A constraint k replaces a kinematic loop (a closure, a joint limit, a contact) by a
Lagrange multiplier w_k [N, N·m] acting through its Jacobian J_k (rows × nv): it
adds τ_k = J_kᵀ w_k to Eq. 1.48, and its constrained velocity is t_k = J_k q̇.

Every step the world calls, for each enabled constraint:

1. :meth:`Constraint.update` ``(dt)`` at the current model state: decide the activity
   (a contact is active near its shapes), compute the Jacobian of the active rows and
   the gap the next position must close;
2. :meth:`Constraint.begin_solve` ``(admittance, dt, warm_start)`` once with its diagonal block
   Ȳ[k, k] = J_k Y J_kᵀ: it caches what the local solve needs and returns its warm
   start w_k⁰ (last step's multiplier, or zero);
3. :meth:`Constraint.solve` ``(velocity, admittance, dt)`` at every Gauss-Seidel sweep
   with the current t_k: it updates its multiplier and returns the change Δw_k
   (Algorithm 1, "solve constraint k according to (t̄[k], Ȳ[k, k], dt)");
4. :meth:`Constraint.end_solve` once the sweeps are over, to store the final force.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError

if TYPE_CHECKING:
    from wbc.sim.world import World


def inverse_or_pseudo_inverse(matrix: np.ndarray) -> np.ndarray:
    """Inverse of a small admittance block; its pseudo-inverse when singular."""
    try:
        inverse = np.linalg.inv(matrix)
    except np.linalg.LinAlgError:
        return np.linalg.pinv(matrix)
    residual = inverse @ matrix
    residual.flat[:: residual.shape[0] + 1] -= 1.0
    # not below the bound when a residual is NaN or infinite
    return inverse if np.abs(residual).max() < 1e-8 else np.linalg.pinv(matrix)


class Constraint(ABC):
    """A kinematic loop closed by a Lagrange multiplier, solved by Gauss-Seidel.

    Subclasses set :attr:`jacobian` (active rows × nv) in :meth:`update` and implement
    the local solve. Their multiplier of the active rows is ``self._w``.
    """

    def __init__(self, name: str) -> None:
        if not name:
            raise ConfigError("a constraint needs a non-empty name")
        self.name = name
        self._enabled = True
        self._active = False
        self._world: World | None = None
        self.jacobian = np.zeros((0, 0))
        self._w = np.zeros(0)

    # --- availability and activity --------------------------------------------------

    def enable(self) -> None:
        """Make the constraint available (the default)."""
        self._enabled = True

    def disable(self) -> None:
        """Remove the constraint from the next steps (its force becomes zero)."""
        self._enabled = False
        self._active = False
        self._clear_force()

    def is_enabled(self) -> bool:
        """User-defined availability."""
        return self._enabled

    def is_active(self) -> bool:
        """Whether the closure took part in the last step (enabled and, for a contact, near)."""
        return self._enabled and self._active

    @property
    def ndof(self) -> int:
        """Number of constrained rows in the last step ("degrees of linkage")."""
        return self.jacobian.shape[0] if self.is_active() else 0

    # --- life cycle -------------------------------------------------------------------

    def init(self, world: World) -> None:
        """Resolve names against ``world.model``; raise early on unknown ones."""
        self._world = world

    @property
    def world(self) -> World:
        if self._world is None:
            raise ConfigError(f"constraint {self.name!r} is not in a world (World.add_constraint)")
        return self._world

    @abstractmethod
    def update(self, dt: float) -> None:
        """Activity, Jacobian and gaps at the current model state."""

    @abstractmethod
    def begin_solve(self, admittance: np.ndarray, dt: float, warm_start: bool = True) -> np.ndarray:
        """Cache the local data for block Ȳ[k, k]; return the initial multiplier.

        The initial multiplier is last step's (``warm_start``) or zero.
        """

    @abstractmethod
    def solve(self, velocity: np.ndarray, admittance: np.ndarray, dt: float) -> np.ndarray:
        """Local update of Algorithm 1: new multiplier for the constrained velocity t_k.

        Args:
            velocity: current constrained velocity t_k (including the current w_k), shape (m,).
            admittance: Ȳ[k, k], shape (m, m).
            dt: time step [s].

        Returns:
            Δw_k, shape (m,); the constraint has added it to its multiplier.
        """

    def end_solve(self) -> None:
        """Store the final multiplier as the observable force (and the next warm start)."""

    def _clear_force(self) -> None:
        """Zero the observable force (inactive or disabled)."""

    def recorded(self) -> dict[str, np.ndarray | float]:
        """Quantities a logger records for this constraint, by name (fixed shapes)."""
        return {"force": np.asarray(self.force, dtype=float)}

    @property
    @abstractmethod
    def force(self) -> np.ndarray:
        """The constraint force (Lagrange multiplier) of the last step."""
