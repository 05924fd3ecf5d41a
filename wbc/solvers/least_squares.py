"""The strategies' least-squares QP, stated where its cost is diagonal (Eqs. 2.45-2.48).

    min ½ (‖E x − f‖² + ω0² ‖x‖²)   s.t.   A x = b,  G x ≤ h,  lb ≤ x ≤ ub

with E, f the stacked weighted rows of the objectives (Eq. 2.48) and A of full row rank.

Why not P = EᵀE + ω0² I as a matrix: on whole-body problems its eigenvalues run from
σ_max(E)² ≈ 3e7 (action formalism, through M⁻¹) down to ω0² = 1e-14 on the directions
no task constrains, e.g. the split of the contact forces among redundant foot points.
The rounding of P (≈ ε_mach σ_max² ≈ 1e-9) and of q = −Eᵀf along those directions
dwarfs ω0²: an exact solve of the QP so formed sets the force split by rounding noise
(measured: 14 % of τ on the standing iCub), and a backend stopping on a dual tolerance
cannot resolve a curvature of 1e-14 at all.

The same QP, over variables in which its cost is diagonal:

1. x = x_A + Z y, the variable substitution of Eqs. 2.16-2.17: x_A the least-norm solution
   of A x = b, Z an orthonormal basis of null(A) (complete QR of Aᵀ);
2. E Z = U Σ Vᵀ (SVD), y = V s: the cost is ½ Σ_i ((σ_i s_i − g_i)² + ω0² s_i²) with
   g = Uᵀ (f − E x_A). Singular values below ``rank_tolerance`` · ‖E‖_F are rounding and
   count as zero (the numerical rank, as for equality rows, §2.2.2); the directions they
   leave are *flat*: T0 alone decides them, with no task gradient at all;
3. s = s* + D u, with s*_i = σ_i g_i / (σ_i² + ω0²) the minimiser on the equality manifold
   and D = diag(1 / √(σ_i² + ω0²)) on the task directions, 1 on the flat ones: the cost is
   ½ ‖u_T‖² + ½ ω0² ‖u_F‖² + constant, with q = 0, so that the backends' relative stopping
   criteria measure corrections to the unconstrained optimum.

Inequalities and finite bounds become rows over u. Nothing is approximated but the rank
decision. A row constant on the equality manifold (a bound on a variable the equalities
fix) is checked, not passed on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import qpsolvers
from scipy.linalg import solve_triangular

from wbc.solvers.constraints import Constraints

#: Part of a row's norm on the equality manifold below which it counts as zero there.
ZERO_ROW = 1e-9


@dataclass(frozen=True, eq=False)
class LeastSquaresQP:
    """The QP of the module docstring over u, x = ``origin`` + ``directions`` u.

    Attributes:
        constraints: the constraints as given (A of full row rank), for the final check.
        rows, targets: E [(m, n)] and f [(m,)], the weighted objective rows.
        regularization: ω0.
        origin: x at u = 0, the unconstrained minimiser on A x = b [(n,)].
        basis: orthonormal columns W = Z V [(n, k)], the eigenvectors of the cost on null(A).
        scale: D [(k,)], so that directions = basis · diag(scale).
        flat: which of the k directions no task constrains [(k,)].
        G, h: inequality and finite bound rows over u [(r, k)], [(r,)].
        row_norms: ‖G_j W‖ of each row over s, before the scaling D [(r,)].
        constant_violation: largest violation of a row constant on A x = b (0 if none).
    """

    constraints: Constraints
    rows: np.ndarray
    targets: np.ndarray
    regularization: float
    origin: np.ndarray
    basis: np.ndarray
    scale: np.ndarray
    flat: np.ndarray
    G: np.ndarray
    h: np.ndarray
    row_norms: np.ndarray
    constant_violation: float

    @property
    def size(self) -> int:
        """k = n − rank(A), the number of variables u."""
        return self.scale.size

    def point(self, u: np.ndarray) -> np.ndarray:
        """x [(n,)] of u [(k,)]."""
        return self.origin + self.basis @ (self.scale * u)

    def coordinates(self, x: np.ndarray) -> np.ndarray:
        """u [(k,)] of the point of the equality manifold closest to x [(n,)]."""
        return (self.basis.T @ (x - self.origin)) / self.scale

    def cost(self, x: np.ndarray) -> float:
        """½ xᵀPx + qᵀx = ½ (‖E x − f‖² + ω0² ‖x‖² − ‖f‖²) of the QP as given."""
        residual = self.rows @ x - self.targets
        return 0.5 * float(residual @ residual + self.regularization**2 * (x @ x)
                           - self.targets @ self.targets)

    def first_stage(self, flat_curvature: float) -> qpsolvers.Problem:
        """min ½ ‖u_T‖² + ½ c ‖u_F‖² over the rows, c = ``flat_curvature`` (see two_stage)."""
        curvature = np.where(self.flat, flat_curvature, 1.0)
        if self.G.shape[0] == 0:
            return qpsolvers.Problem(np.diag(curvature), np.zeros(self.size))
        return qpsolvers.Problem(np.diag(curvature), np.zeros(self.size), self.G, self.h)

    def second_stage(self, u: np.ndarray, relaxation: float) -> qpsolvers.Problem | None:
        """min ½ ‖u_F‖² with u_T fixed at ``u``, over the rows that involve u_F.

        Each row is relaxed to contain ``u`` and by ``relaxation`` (see
        :func:`solve_least_squares`). None when no row involves the flat directions:
        then u_F = 0 solves it.
        """
        flat = self.flat
        if not flat.any() or self.G.shape[0] == 0:
            return None
        G_flat = self.G[:, flat]
        involved = np.linalg.norm(G_flat, axis=1) > ZERO_ROW * self.row_norms
        if not involved.any():
            return None
        G_flat = G_flat[involved]
        rhs = self.h[involved] - self.G[involved][:, ~flat] @ u[~flat]
        rhs = np.maximum(rhs, G_flat @ u[flat]) + relaxation
        count = int(flat.sum())
        return qpsolvers.Problem(np.eye(count), np.zeros(count), G_flat, rhs)


def _null_space(A: np.ndarray | None, b: np.ndarray | None, n: int
                ) -> tuple[np.ndarray, np.ndarray]:
    """(x_A, Z): least-norm solution of A x = b and orthonormal basis of null(A) (A full rank)."""
    if A is None or A.shape[0] == 0:
        return np.zeros(n), np.eye(n)
    p = A.shape[0]
    q, r = np.linalg.qr(A.T, mode="complete")
    particular = q[:, :p] @ solve_triangular(r[:p], b, trans="T", check_finite=False)
    return particular, q[:, p:]


def state_least_squares(rows: np.ndarray, targets: np.ndarray, regularization: float,
                        constraints: Constraints, rank_tolerance: float) -> LeastSquaresQP:
    """The QP of the module docstring for E = ``rows``, f = ``targets``, ω0, ``constraints``.

    Args:
        rows, targets: weighted objective rows E [(m, n)] and targets f [(m,)] (m may be 0).
        regularization: ω0 ≥ 0.
        constraints: A of full row rank (:func:`~wbc.solvers.independent_equalities`).
        rank_tolerance: singular values of E Z below this times ‖E‖_F are zero.
    """
    n = constraints.n
    origin, null = _null_space(constraints.A, constraints.b, n)
    k = null.shape[1]
    tasked = rows @ null
    if rows.shape[0] and k:
        left, singular, right_t = np.linalg.svd(tasked, full_matrices=True)
        basis = null @ right_t.T
        sigma = np.zeros(k)
        sigma[:singular.size] = singular
        sigma[sigma <= rank_tolerance * np.linalg.norm(rows)] = 0.0
        gradient = np.zeros(k)
        count = min(rows.shape[0], k)
        gradient[:count] = left.T[:count] @ (targets - rows @ origin)
    else:
        basis, sigma, gradient = null, np.zeros(k), np.zeros(k)
    flat = sigma == 0.0
    curvature = sigma**2 + regularization**2
    optimum = np.zeros(k)
    optimum[~flat] = sigma[~flat] * gradient[~flat] / curvature[~flat]
    origin = origin + basis @ optimum
    scale = np.where(flat, 1.0, 1.0 / np.sqrt(np.where(flat, 1.0, curvature)))

    blocks, rhs, norms = [], [], []
    if constraints.G is not None:
        blocks.append(constraints.G @ basis)
        rhs.append(constraints.h - constraints.G @ origin)
        norms.append(np.linalg.norm(constraints.G, axis=1))
    for bound, sign in ((constraints.ub, 1.0), (constraints.lb, -1.0)):
        if bound is not None:
            finite = np.flatnonzero(np.isfinite(bound))
            blocks.append(sign * basis[finite])
            rhs.append(sign * (bound[finite] - origin[finite]))
            norms.append(np.ones(finite.size))
    G = np.vstack(blocks) if blocks else np.zeros((0, k))
    h = np.concatenate(rhs) if rhs else np.zeros(0)
    given_norms = np.concatenate(norms) if norms else np.zeros(0)
    row_norms = np.linalg.norm(G, axis=1)
    constant = row_norms <= ZERO_ROW * given_norms
    violation = float(np.max(-h[constant], initial=0.0))
    keep = ~constant
    return LeastSquaresQP(
        constraints=constraints, rows=rows, targets=targets,
        regularization=float(regularization), origin=origin, basis=basis, scale=scale,
        flat=flat, G=G[keep] * scale, h=h[keep], row_norms=row_norms[keep],
        constant_violation=violation)
