"""Homogenisation K_H and normalisation K_N of a task (§2.3.1.4-2.3.1.5, §2.3.3).

For a task of Jacobian J [m × nv] (the motion Jacobian of an acceleration task,
or the Jacobian through which the wrench of a wrench task acts), the task-space
inertia is Λ = (J M⁻¹ Jᵀ)⁻¹. Then

- K_H ∈ {I, Λ, Λ⁻¹}: ``"identity"``, ``"inertia"`` (an acceleration error made a
  wrench, Eq. 2.31), ``"inverse_inertia"`` (a wrench error made an acceleration, Eq. 2.32);
- K_N ∈ {I, √Λ⁻¹}: ``"identity"`` or ``"inverse_inertia"`` (the Λ⁻¹-weighted norm, Eq. 2.33).

With K_H = Λ and K_N = √Λ⁻¹ an acceleration task costs εᵀ Λ ε (Eq. 2.40), the
task space dynamics representation of Khatib. A rank-deficient J gives the
pseudo-inverse of J M⁻¹ Jᵀ.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from wbc.exceptions import ConfigError

Homogenization = Literal["identity", "inertia", "inverse_inertia"]
Normalization = Literal["identity", "inverse_inertia"]

HOMOGENIZATIONS: tuple[str, ...] = ("identity", "inertia", "inverse_inertia")
NORMALIZATIONS: tuple[str, ...] = ("identity", "inverse_inertia")

#: Relative eigenvalue below which J M⁻¹ Jᵀ is taken as singular.
RANK_TOLERANCE = 1e-10


def check_homogenization(task: str, value: str) -> str:
    if value not in HOMOGENIZATIONS:
        raise ConfigError(f"task {task!r}: homogenization must be one of {HOMOGENIZATIONS}, got {value!r}")
    return value


def check_normalization(task: str, value: str) -> str:
    if value not in NORMALIZATIONS:
        raise ConfigError(f"task {task!r}: normalization must be one of {NORMALIZATIONS}, got {value!r}")
    return value


def task_scaling(
    mass_matrix_inverse: np.ndarray,
    jacobian: np.ndarray,
    homogenization: str,
    normalization: str,
) -> np.ndarray | None:
    """The product K_N K_H [m × m] for a task of Jacobian ``jacobian``, or None for I.

    Λ⁻¹ = J M⁻¹ Jᵀ = U diag(λ) Uᵀ is factored once; Λ, Λ⁻¹ and √Λ⁻¹ follow from it.
    """
    if homogenization == "identity" and normalization == "identity":
        return None
    mobility = jacobian @ mass_matrix_inverse @ jacobian.T  # Λ⁻¹
    mobility = 0.5 * (mobility + mobility.T)
    eigenvalues, basis = np.linalg.eigh(mobility)
    eigenvalues = np.clip(eigenvalues, 0.0, None)
    threshold = RANK_TOLERANCE * max(float(eigenvalues.max(initial=0.0)), 1e-300)
    kept = eigenvalues > threshold
    if homogenization == "inertia":
        homogenization_diag = np.where(kept, 1.0 / np.where(kept, eigenvalues, 1.0), 0.0)
    elif homogenization == "inverse_inertia":
        homogenization_diag = eigenvalues
    else:
        homogenization_diag = np.ones_like(eigenvalues)
    if normalization == "inverse_inertia":
        normalization_diag = np.sqrt(eigenvalues)
    else:
        normalization_diag = np.ones_like(eigenvalues)
    # K_N and K_H are both functions of Λ⁻¹: their product is U diag(kn · kh) Uᵀ.
    return (basis * (normalization_diag * homogenization_diag)) @ basis.T
