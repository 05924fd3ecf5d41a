"""Gauss-Seidel resolution of the constraint forces (Algorithm 1, Eq. 1.49).

With J̄ the stacked Jacobians of the active constraints and Y the admittance of the
world, the constrained velocities after the step are affine in the multipliers,

    t̄ = J̄ q̇_free + Ȳ w̄,    Ȳ = J̄ Y J̄ᵀ,   q̇_free = Y (M q̇/dt + Σ τ_c0)     (Eq. 1.49)

and each sweep lets every constraint k in turn change its own multiplier by Δw_k
from (t̄[k], Ȳ[k, k], dt), then updates all the velocities, t̄ ← t̄ + Ȳ[:, k] Δw_k,
until ‖t̄ − t̄₋₁‖ < ε or the iteration cap.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from wbc.exceptions import ConfigError
from wbc.sim.constraint import Constraint


@dataclass(frozen=True)
class GaussSeidel:
    """Settings of the constraint solver.

    Attributes:
        tolerance: ε on ‖t̄ − t̄₋₁‖ between two sweeps [m/s, rad/s].
        max_iterations: cap on the number of sweeps.
        warm_start: start from the last step's multipliers (otherwise from zero).
    """

    tolerance: float = 1e-6
    max_iterations: int = 200
    warm_start: bool = True

    def __post_init__(self) -> None:
        if not (np.isfinite(self.tolerance) and self.tolerance > 0.0):
            raise ConfigError(f"Gauss-Seidel tolerance must be positive, got {self.tolerance}")
        if int(self.max_iterations) != self.max_iterations or self.max_iterations < 1:
            raise ConfigError(f"Gauss-Seidel max_iterations must be an integer >= 1, got {self.max_iterations}")


@dataclass
class ConstraintSolution:
    """What one step's constraint resolution found (for inspection and logging).

    Attributes:
        jacobian: J̄, shape (m, nv).
        admittance: Ȳ = J̄ Y J̄ᵀ, shape (m, m).
        free_velocity: J̄ q̇_free, the constrained velocities without any force, shape (m,).
        velocity: t̄ at the end, shape (m,).
        forces: w̄ at the end, shape (m,).
        iterations: sweeps done; residual: the last ‖t̄ − t̄₋₁‖.
        slices: rows of each constraint in the stacked vectors, by name.
    """

    jacobian: np.ndarray
    admittance: np.ndarray
    free_velocity: np.ndarray
    velocity: np.ndarray
    forces: np.ndarray
    iterations: int = 0
    residual: float = 0.0
    slices: dict[str, slice] = field(default_factory=dict)


def solve_constraints(
    constraints: Sequence[Constraint],
    jacobian: np.ndarray,
    admittance_jacobian_t: np.ndarray,
    free_velocity: np.ndarray,
    dt: float,
    settings: GaussSeidel,
) -> ConstraintSolution:
    """Multipliers of the active ``constraints`` (Algorithm 1).

    Args:
        constraints: the active constraints, their rows stacked in this order in ``jacobian``.
        jacobian: J̄, shape (m, nv).
        admittance_jacobian_t: Y J̄ᵀ, shape (nv, m).
        free_velocity: q̇_free, shape (nv,).
        dt: time step [s].
        settings: tolerance, iteration cap, warm start.
    """
    admittance = jacobian @ admittance_jacobian_t
    slices, start = [], 0
    for constraint in constraints:
        stop = start + constraint.jacobian.shape[0]
        slices.append(slice(start, stop))
        start = stop
    forces = np.empty(start)
    blocks = []
    for constraint, rows in zip(constraints, slices):
        block = admittance[rows, rows]
        blocks.append(block)
        forces[rows] = constraint.begin_solve(block, dt, settings.warm_start)
    unconstrained = jacobian @ free_velocity
    velocity = unconstrained + admittance @ forces
    columns = [admittance[:, rows] for rows in slices]
    iterations, residual = 0, np.inf
    previous = np.empty_like(velocity)
    while iterations < settings.max_iterations:
        previous[:] = velocity
        for constraint, rows, block, column in zip(constraints, slices, blocks, columns):
            change = constraint.solve(velocity[rows], block, dt)
            forces[rows] += change
            velocity += column @ change
        iterations += 1
        residual = float(np.linalg.norm(velocity - previous))
        if residual < settings.tolerance:
            break
    for constraint in constraints:
        constraint.end_solve()
    return ConstraintSolution(
        jacobian=jacobian,
        admittance=admittance,
        free_velocity=unconstrained,
        velocity=velocity,
        forces=forces,
        iterations=iterations,
        residual=residual,
        slices={c.name: rows for c, rows in zip(constraints, slices)},
    )
