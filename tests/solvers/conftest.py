"""Backends under test, their accuracy on the known-answer QPs, and QP generators."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from wbc.solvers import Constraints, Objective, available_backends

BACKENDS = available_backends()


@dataclass(frozen=True)
class Accuracy:
    """What a backend reaches at the default ε = 1e-8 (max-norm errors on x).

    Attributes:
        x: error on x of a known-answer QP whose active constraints have multipliers
            of order one: interior-point and proximal backends stop at a duality gap
            ≈ ε, which leaves errors up to ≈ 1e-7 on x, and so does osqp when its
            polishing does not apply; active-set backends are exact up to rounding.
    """

    x: float


ACCURACY = {
    "clarabel": Accuracy(x=1e-6),
    "cvxopt": Accuracy(x=1e-6),
    "daqp": Accuracy(x=1e-10),
    "osqp": Accuracy(x=1e-6),
    "piqp": Accuracy(x=1e-6),
    "proxqp": Accuracy(x=1e-6),
    "quadprog": Accuracy(x=1e-10),
}


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    """Every test taking ``backend`` runs on every installed backend (test id = keyword)."""
    if "backend" in metafunc.fixturenames:
        metafunc.parametrize("backend", BACKENDS)


def orthonormal_rows(rng: np.random.Generator, n: int) -> np.ndarray:
    """A random orthogonal matrix [(n, n)] (its rows are orthonormal)."""
    q, r = np.linalg.qr(rng.normal(size=(n, n)))
    return q * np.sign(np.diag(r))


def two_level_problem(rng: np.random.Generator) -> tuple[Constraints, Objective, Objective]:
    """Constraints and two conflicting tasks whose rows span ℝⁿ with unit singular values.

    One equality, box bounds ±1 (inactive or weakly active), a 3-row level-0 task on
    orthonormal rows and a 5-row level-1 task: 4 rows for the remaining freedom (plus
    an overlap with level 0) and one row in level 0's span asking something else. The
    hierarchical solution is unique and the weighted one is well conditioned.
    """
    n = 8
    basis = orthonormal_rows(rng, n)
    constraints = Constraints(n, A=basis[:1], b=np.array([0.3]), lb=-np.ones(n), ub=np.ones(n),
                              name="equality and box")
    level0 = Objective(basis[1:4], rng.uniform(-0.5, 0.5, 3), name="level 0")
    level1_rows = np.vstack([basis[4:8] + 0.5 * rng.normal(size=(4, 3)) @ basis[1:4],
                             (basis[1] + basis[2]) / np.sqrt(2.0)])
    conflict = (level0.b[0] + level0.b[1]) / np.sqrt(2.0) + 0.5
    level1 = Objective(level1_rows, np.append(rng.uniform(-0.5, 0.5, 4), conflict),
                       name="level 1")
    return constraints, level0, level1


def contact_shaped_problem(rng: np.random.Generator, n_points: int = 4,
                           free: int = 3) -> tuple:
    """A whole-body-shaped QP in miniature, over X = [q̈ (nv), point forces (3 n_points), τ (na)].

    nv = 6 + ``free``, na = 3 + ``free``. Equation of motion M q̈ − Jᵀ f − Sᵀ τ = −n and
    contact J q̈ = 0 as equalities, with J the (3 n_points × nv) Jacobian of points on
    one rigid foot (rank 6: most contact rows and the force split are redundant); a
    task on the actuated accelerations, which the contacts leave ``free`` degrees of
    freedom; unilateral normal forces; |τ| ≤ 50.

    Returns:
        (objectives, constraints): the task :class:`Objective` list and the
        :class:`Constraints` block (dependent contact rows included).
    """
    nv, na = 6 + free, 3 + free
    X = rng.normal(size=(nv, nv))
    mass = X @ X.T + nv * np.eye(nv)
    motions = rng.normal(size=(6, nv))  # the six velocities of the foot's rigid body
    jacobian = np.vstack([rng.normal(size=(3, 6)) @ motions for _ in range(n_points)])
    selection = np.hstack([np.zeros((na, nv - na)), np.eye(na)])
    nf = 3 * n_points
    n = nv + nf + na
    A = np.vstack([np.hstack([mass, -jacobian.T, -selection.T]),
                   np.hstack([jacobian, np.zeros((nf, nf + na))])])
    b = np.concatenate([rng.normal(size=nv), np.zeros(nf)])
    G = np.zeros((n_points, n))
    G[np.arange(n_points), nv + 3 * np.arange(n_points) + 2] = -1.0
    lb, ub = np.full(n, -np.inf), np.full(n, np.inf)
    lb[-na:], ub[-na:] = -50.0, 50.0
    task = np.zeros((na, n))
    task[:, nv - na:nv] = np.eye(na)
    objectives = [Objective(task, rng.normal(size=na), name="joint accelerations")]
    constraints = Constraints(n, A=A, b=b, G=G, h=np.zeros(n_points), lb=lb, ub=ub,
                              name="dynamics and contacts")
    return objectives, constraints
