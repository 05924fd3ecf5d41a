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

2'. (the default, ``method="qr"``) the same split without an SVD, which costs about ten
   QR factorisations of its size: a column-pivoted QR of (E Z)ᵀ separates the task
   directions from the flat ones, and the QR of the task rows stacked over ω0 I gives a
   triangular F with u_T = F (w_T − w_T*) (:func:`_qr_coordinates`). The cost in u is the
   same ½ ‖u_T‖² + ½ ω0² ‖u_F‖² + constant, the task coordinates are rotated within
   their subspace, and the flat subspace is the same (up to the rank decision).

Inequalities and finite bounds become rows over u. Nothing is approximated but the rank
decision. A row constant on the equality manifold (a bound on a variable the equalities
fix) is checked, not passed on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import qpsolvers
from scipy.linalg import solve_triangular
from scipy.linalg.blas import dtrsm
from scipy.linalg.lapack import dgeqp3, dgeqrf, dorgqr, dormqr, dtrtrs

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
        basis: orthonormal columns W [(n, k)] spanning null(A): the eigenvectors Z V of
            the cost (``"svd"``), or the task directions Z Q₁ then the flat ones (``"qr"``).
        scale: D [(k,)], so that directions = basis · diag(scale) · blockdiag(F⁻¹, I).
        flat: which of the k directions no task constrains [(k,)].
        G, h: inequality and finite bound rows over u [(r, k)], [(r,)]; None while
            deferred (``state_least_squares(..., defer_rows=True)``, see :meth:`with_rows`).
        row_norms: ‖G_j W‖ of each row over the orthonormal coordinates [(r,)] (or None).
        constant_violation: largest violation of a row constant on A x = b (0 if none;
            None while the rows are deferred).
        task_factor: F [(t, t)], upper triangular, on the task directions (``"qr"``);
            None for the identity (``"svd"``).
    """

    constraints: Constraints
    rows: np.ndarray
    targets: np.ndarray
    regularization: float
    origin: np.ndarray
    basis: np.ndarray
    scale: np.ndarray
    flat: np.ndarray
    G: np.ndarray | None
    h: np.ndarray | None
    row_norms: np.ndarray | None
    constant_violation: float | None
    task_factor: np.ndarray | None = None

    @property
    def rows_stated(self) -> bool:
        """False while the rows over u are deferred (:meth:`with_rows` states them)."""
        return self.G is not None

    def coordinates_of_task(self) -> TaskCoordinates:
        """The task coordinates of this statement (step 2 of the module docstring)."""
        return TaskCoordinates(self.origin, self.basis, self.scale, self.flat, self.task_factor)

    def with_rows(self) -> LeastSquaresQP:
        """This QP with its rows over u stated (itself if they are)."""
        if self.rows_stated:
            return self
        return _with_rows(self.constraints, self.rows, self.targets, self.regularization,
                          self.coordinates_of_task())

    @property
    def size(self) -> int:
        """k = n − rank(A), the number of variables u."""
        return self.scale.size

    def point(self, u: np.ndarray) -> np.ndarray:
        """x [(n,)] of u [(k,)]."""
        w = self.scale * u
        if self.task_factor is not None:
            w[~self.flat] = solve_triangular(self.task_factor, w[~self.flat],
                                             check_finite=False)
        return self.origin + self.basis @ w

    def coordinates(self, x: np.ndarray) -> np.ndarray:
        """u [(k,)] of the point of the equality manifold closest to x [(n,)]."""
        w = self.basis.T @ (x - self.origin)
        if self.task_factor is not None:
            w[~self.flat] = self.task_factor @ w[~self.flat]
        return w / self.scale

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
    factors, tau, _, info = dgeqrf(A.T)
    if info != 0:
        raise np.linalg.LinAlgError(f"dgeqrf failed with info = {info}")
    square = np.zeros((n, n), order="F")
    square[:, :p] = factors
    q, _, info = dorgqr(square, tau, overwrite_a=True)
    if info != 0:
        raise np.linalg.LinAlgError(f"dorgqr failed with info = {info}")
    particular = q[:, :p] @ solve_triangular(factors[:p], b, trans="T", check_finite=False)
    return particular, q[:, p:]


class TaskCoordinates(NamedTuple):
    """Step 2 of the module docstring: x = origin + basis · diag(scale) · F⁻¹ u.

    Attributes:
        origin: the minimiser of the cost on A x = b [(n,)].
        basis: orthonormal W [(n, k)]: task directions, then the flat ones.
        scale: D [(k,)].
        flat: which of the k directions no task constrains [(k,)].
        task_factor: F on the task directions (upper triangular, ``"qr"`` statement),
            None for the identity (``"svd"`` statement).
    """

    origin: np.ndarray
    basis: np.ndarray
    scale: np.ndarray
    flat: np.ndarray
    task_factor: np.ndarray | None


def _svd_coordinates(rows, targets, regularization, origin, null, rank_tolerance
                     ) -> TaskCoordinates:
    """Task coordinates by the SVD E Z = U Σ Vᵀ: a diagonal cost (module docstring)."""
    k = null.shape[1]
    if rows.shape[0] and k:
        left, singular, right_t = np.linalg.svd(rows @ null, full_matrices=True)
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
    scale = np.where(flat, 1.0, 1.0 / np.sqrt(np.where(flat, 1.0, curvature)))
    return TaskCoordinates(origin + basis @ optimum, basis, scale, flat, None)


def _qr_coordinates(rows, targets, regularization, origin, null, rank_tolerance
                    ) -> TaskCoordinates:
    """Task coordinates by a rank-revealing QR, without an SVD (module docstring, step 2').

    (E Z)ᵀ Π = Q R (column pivoting) splits null(A) into t task directions W_T = Z Q₁,
    on which E Z W = Π R₁ᵀ, and flat ones W_F = Z Q₂ (|R_jj| ≤ ``rank_tolerance`` ‖E‖_F:
    rounding, as for the singular values). On w = Qᵀ Zᵀ (x − x_A) the cost is
    ½ ‖R₁ᵀ w_T − Πᵀ g‖² + ½ ω0² ‖w‖²; the QR of [R₁ᵀ; ω0 I] gives its factor F
    (Fᵀ F = R₁ R₁ᵀ + ω0² I, no product formed) and w_T*, so that with u_T = F (w_T − w_T*)
    the cost is ½ ‖u_T‖² + ½ ω0² ‖w_F‖² + constant, the statement of the SVD but for a
    rotation of the task coordinates, at the cost of QR factorisations only.
    """
    k = null.shape[1]
    m = rows.shape[0]
    if not (m and k):
        return TaskCoordinates(origin, null, np.ones(k), np.ones(k, dtype=bool), None)
    tasked = rows @ null
    factors, pivots, tau, _, info = dgeqp3(tasked.T, overwrite_a=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"dgeqp3 failed with info = {info}")
    threshold = rank_tolerance * math.sqrt(float(np.vdot(rows, rows)))  # · ‖E‖_F
    count = int(np.count_nonzero(np.abs(np.diagonal(factors)) > threshold))
    flat = np.arange(k) >= count
    if count == 0:
        return TaskCoordinates(origin, null, np.ones(k), flat, None)
    square = np.zeros((k, k), order="F")
    square[:, :count] = factors[:, :count]
    rotation, _, info = dorgqr(square, tau[:count], overwrite_a=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"dorgqr failed with info = {info}")
    basis = null @ rotation
    # the task rows in w_T, permuted by Π: R₁ᵀ [(m, t)], with the ω0 rows below
    stacked = np.zeros((m + count, count), order="F")
    stacked[:m] = np.triu(factors[:count]).T  # without the reflectors below the diagonal
    stacked[m + np.arange(count), np.arange(count)] = regularization
    gradient = np.zeros((m + count, 1), order="F")
    gradient[:m, 0] = (targets - rows @ origin)[pivots - 1]
    stacked, tau_h, _, info = dgeqrf(stacked, overwrite_a=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"dgeqrf failed with info = {info}")
    projected, _, info = dormqr("L", "T", stacked, tau_h, gradient, lwork=m + count,
                                overwrite_c=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"dormqr failed with info = {info}")
    factor = np.triu(stacked[:count])
    optimum, info = dtrtrs(factor, projected[:count, 0], lower=0)
    if info != 0:
        raise np.linalg.LinAlgError(f"dtrtrs: singular task factor (info = {info})")
    return TaskCoordinates(origin + basis[:, :count] @ optimum, basis, np.ones(k), flat, factor)


COORDINATE_METHODS = {"qr": _qr_coordinates, "svd": _svd_coordinates}


def task_coordinates(rows: np.ndarray, targets: np.ndarray, regularization: float,
                     particular: np.ndarray, null: np.ndarray, rank_tolerance: float,
                     method: str = "qr") -> TaskCoordinates:
    """Step 2 of the module docstring on the manifold x = ``particular`` + ``null`` y.

    Args:
        rows, targets: weighted objective rows E [(m, n)] and targets f [(m,)] (m may be 0).
        regularization: ω0 ≥ 0.
        particular, null: least-norm solution of A x = b [(n,)] and orthonormal basis of
            null(A) [(n, k)].
        rank_tolerance: singular values (``"svd"``) or pivots (``"qr"``) of E Z below this
            times ‖E‖_F are zero.
        method: ``"qr"`` (rank-revealing QR, the default: no SVD) or ``"svd"``.
    """
    try:
        compute = COORDINATE_METHODS[method]
    except KeyError:
        raise ValueError(f"method must be one of {tuple(COORDINATE_METHODS)}, "
                         f"got {method!r}") from None
    return compute(rows, targets, regularization, particular, null, rank_tolerance)


def state_least_squares(rows: np.ndarray, targets: np.ndarray, regularization: float,
                        constraints: Constraints, rank_tolerance: float, *,
                        method: str = "qr", manifold: tuple[np.ndarray, np.ndarray] | None = None,
                        coordinates: TaskCoordinates | None = None,
                        defer_rows: bool = False) -> LeastSquaresQP:
    """The QP of the module docstring for E = ``rows``, f = ``targets``, ω0, ``constraints``.

    Args:
        rows, targets: weighted objective rows E [(m, n)] and targets f [(m,)] (m may be 0).
        regularization: ω0 ≥ 0.
        constraints: A of full row rank (:func:`~wbc.solvers.independent_equalities`).
        rank_tolerance: singular values of E Z below this times ‖E‖_F are zero.
        method: how the task coordinates are found, ``"qr"`` or ``"svd"``
            (:func:`task_coordinates`).
        manifold: (x_A, Z) of A x = b when already known (:func:`equality_manifold`).
        coordinates: the task coordinates when already known (they fix ``method``).
        defer_rows: leave the rows over u to :meth:`LeastSquaresQP.with_rows` (they are
            not needed when the origin satisfies every constraint: see
            :func:`~wbc.solvers.solve_least_squares`).
    """
    n = constraints.n
    if coordinates is None:
        particular, null = (manifold if manifold is not None
                            else _null_space(constraints.A, constraints.b, n))
        coordinates = task_coordinates(rows, targets, regularization, particular, null,
                                       rank_tolerance, method)
    if defer_rows:
        origin, basis, scale, flat, factor = coordinates
        return LeastSquaresQP(
            constraints=constraints, rows=rows, targets=targets,
            regularization=float(regularization), origin=origin, basis=basis, scale=scale,
            flat=flat, G=None, h=None, row_norms=None, constant_violation=None,
            task_factor=factor)
    return _with_rows(constraints, rows, targets, regularization, coordinates)


def _with_rows(constraints: Constraints, rows: np.ndarray, targets: np.ndarray,
               regularization: float, coordinates: TaskCoordinates) -> LeastSquaresQP:
    """The statement with every inequality and finite bound as a row over u."""
    origin, basis, scale, flat, factor = coordinates
    k = basis.shape[1]
    blocks, rhs, norms = [], [], []
    if constraints.G is not None:
        blocks.append(constraints.G @ basis)
        rhs.append(constraints.h - constraints.G @ origin)
        norms.append(_row_norms(constraints.G))
    for bound, sign in ((constraints.ub, 1.0), (constraints.lb, -1.0)):
        if bound is not None:
            finite = np.flatnonzero(np.isfinite(bound))
            if finite.size:
                blocks.append(sign * basis[finite])
                rhs.append(sign * (bound[finite] - origin[finite]))
                norms.append(np.ones(finite.size))
    if blocks:
        over_s = np.concatenate(blocks) if len(blocks) > 1 else blocks[0]
        h, given_norms = np.concatenate(rhs), np.concatenate(norms)
    else:
        over_s, h, given_norms = np.zeros((0, k)), np.zeros(0), np.zeros(0)
    row_norms = _row_norms(over_s)
    constant = row_norms <= ZERO_ROW * given_norms
    if constant.any():
        violation = float(np.max(-h[constant], initial=0.0))
        keep = ~constant
        over_s, h, row_norms = over_s[keep], h[keep], row_norms[keep]
    else:
        violation = 0.0
    return LeastSquaresQP(
        constraints=constraints, rows=rows, targets=targets,
        regularization=float(regularization), origin=origin, basis=basis, scale=scale,
        flat=flat, G=_directions(over_s, scale, flat, factor), h=h, row_norms=row_norms,
        constant_violation=violation, task_factor=factor)


def _row_norms(matrix: np.ndarray) -> np.ndarray:
    """Euclidean norm of each row [(m,)]."""
    return np.sqrt(np.einsum("ij,ij->i", matrix, matrix))


def _directions(over_s: np.ndarray, scale: np.ndarray, flat: np.ndarray,
                factor: np.ndarray | None) -> np.ndarray:
    """M · diag(scale) · blockdiag(F⁻¹, I) for rows M over the orthonormal coordinates.

    With M = W: the directions x moves along per unit of u [(n, k)]; with M = G W: the
    rows over u.
    """
    if factor is None:
        return over_s * scale
    directions = over_s * scale if np.any(scale != 1.0) else over_s.copy()
    if directions.shape[0]:
        task = ~flat
        # (M_T F⁻¹)ᵀ = F⁻ᵀ M_Tᵀ: the transposes are Fortran-ordered, so nothing is copied
        directions[:, task] = dtrsm(1.0, factor, directions[:, task].T, lower=0, trans_a=1).T
    return directions
