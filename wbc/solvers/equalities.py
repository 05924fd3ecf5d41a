"""Keeping an independent subset of stacked equality rows (full-rank extraction, §2.2.2).

The thesis requires a full-rank equality matrix before solving (footnote 6 of §2.2.2,
done there by an SVD). Here rows are chosen, block after block, by a rank-revealing
(column-pivoted) QR of the part of each new row that is orthogonal to the rows already
kept: a row whose unit direction lies within ``tolerance`` of their span is dropped.
Kept rows are original rows, so their meaning and scale are untouched, and the cost of
a new block is O(m_new · n · rank) instead of refactorising the whole stack.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.linalg.lapack import dgeqp3, dorgqr, dtrtrs

DEFAULT_RANK_TOLERANCE = 1e-9
"""Sine of the angle below which a row is taken as dependent on the kept rows."""


def _pivoted_rank(directions: np.ndarray, tolerance: float, limit: int
                  ) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """Column-pivoted QR of directionsᵀ: (independent count ≤ limit, pivots, factors, tau).

    Calls LAPACK's dgeqp3 directly: the scipy wrapper costs twice as much at this size.
    """
    factors, pivots, tau, _, info = dgeqp3(directions.T, overwrite_a=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"dgeqp3 failed with info = {info}")
    count = int(np.count_nonzero(np.abs(np.diagonal(factors)) > tolerance))
    return min(count, limit), pivots - 1, factors, tau  # LAPACK pivots are 1-based


class RowSpace:
    """Orthonormal basis of the span of the equality rows kept so far.

    Args:
        n: number of variables (row length).
        tolerance: a row is dependent when the component of its unit direction
            orthogonal to the kept rows is shorter than this.
    """

    def __init__(self, n: int, tolerance: float = DEFAULT_RANK_TOLERANCE) -> None:
        self.n = n
        self.tolerance = float(tolerance)
        self._basis = np.zeros((n, 0))  # orthonormal columns spanning the kept rows

    @property
    def rank(self) -> int:
        """Number of independent rows kept so far."""
        return self._basis.shape[1]

    @property
    def is_full(self) -> bool:
        """True when the kept rows determine x entirely (rank n)."""
        return self.rank >= self.n

    def copy(self) -> RowSpace:
        """An independent copy (to try a block without committing it)."""
        other = RowSpace(self.n, self.tolerance)
        other._basis = self._basis.copy()
        return other

    def add(self, rows: np.ndarray) -> np.ndarray:
        """Keep the rows of ``rows`` [(m, n)] independent of each other and of the span.

        Returns:
            Sorted indices of the kept rows; the span grows by them.
        """
        m = rows.shape[0]
        if m == 0 or self.is_full:
            return np.zeros(0, dtype=int)
        norms = np.linalg.norm(rows, axis=1)
        nonzero = np.flatnonzero(norms > 0.0)
        if nonzero.size == 0:
            return np.zeros(0, dtype=int)
        directions = rows[nonzero] / norms[nonzero, None]
        basis = self._basis
        if basis.shape[1]:
            # twice is enough: classical Gram-Schmidt re-orthogonalised once
            directions = directions - (directions @ basis) @ basis.T
            directions = directions - (directions @ basis) @ basis.T
        count, pivots, factors, tau = _pivoted_rank(directions, self.tolerance,
                                                    self.n - self.rank)
        if count == 0:
            return np.zeros(0, dtype=int)
        q, _, info = dorgqr(factors[:, :count], tau[:count])
        if info != 0:
            raise np.linalg.LinAlgError(f"dorgqr failed with info = {info}")
        self._basis = np.hstack([basis, q])
        return np.sort(nonzero[pivots[:count]])


class IndependentEqualities(NamedTuple):
    """An equality system reduced to independent rows, and how consistent the rest was.

    Attributes:
        A, b: the kept rows [(r, n)], [(r,)], original rows in their original order.
        dropped: number of rows removed.
        inconsistency: largest |b_j − Σ_k c_jk b_k| over the removed rows j, where
            A_j = Σ_k c_jk A_k on the kept rows k (zero when the system is consistent);
            in the units of b.
        worst_row: index in the original system of the row reaching it (None if none).
    """

    A: np.ndarray
    b: np.ndarray
    dropped: int
    inconsistency: float
    worst_row: int | None


class EqualityManifold(NamedTuple):
    """{x : A x = b} as x = ``particular`` + ``null`` y, from one factorisation.

    Attributes:
        reduced: the independent rows kept and the consistency of the others.
        particular: least-norm solution of A x = b [(n,)] (of the kept rows).
        null: orthonormal basis of null(A) [(n, n − rank)].
    """

    reduced: IndependentEqualities
    particular: np.ndarray
    null: np.ndarray


def _row_norms(matrix: np.ndarray) -> np.ndarray:
    """Euclidean norm of each row [(m,)]."""
    return np.sqrt(np.einsum("ij,ij->i", matrix, matrix))


def _solve_upper(factor: np.ndarray, rhs: np.ndarray, transposed: bool = False) -> np.ndarray:
    """R⁻¹ rhs (or R⁻ᵀ rhs) for the upper triangle R of ``factor`` (LAPACK dtrtrs)."""
    solution, info = dtrtrs(factor, rhs, lower=0, trans=int(transposed))
    if info != 0:
        raise np.linalg.LinAlgError(f"dtrtrs: singular triangular factor (info = {info})")
    return solution


def _reduce(A: np.ndarray, b: np.ndarray, tolerance: float):
    """Independent rows of A x = b (see :func:`independent_equalities`) and their factors.

    Returns (reduced, factors, tau, count, unit_rhs_kept): the pivoted QR of the unit
    directions of the non-zero rows, transposed, whose first ``count`` Householder
    reflectors span the kept rows, and the kept rows' targets divided by their norms.
    """
    norms = _row_norms(A)
    worst, worst_row = 0.0, None
    if norms.min(initial=np.inf) > 0.0:
        nonzero = None
        directions, unit_rhs = A / norms[:, None], b / norms
    else:
        nonzero = np.flatnonzero(norms > 0.0)
        zero = np.flatnonzero(norms == 0.0)  # 0 · x = b_j
        j = int(zero[np.argmax(np.abs(b[zero]))])
        worst, worst_row = float(abs(b[j])), j
        if nonzero.size == 0:
            reduced = IndependentEqualities(A[:0], b[:0], A.shape[0], worst, worst_row)
            return reduced, None, None, 0, None
        directions, unit_rhs = A[nonzero] / norms[nonzero, None], b[nonzero] / norms[nonzero]
    count, pivots, factors, tau = _pivoted_rank(directions, tolerance, A.shape[1])
    kept, removed = pivots[:count], pivots[count:]
    if removed.size:
        # directions[removed] ≈ C directions[kept] with C = (R11⁻¹ R12)ᵀ
        coefficients = _solve_upper(factors[:count, :count], factors[:count, count:])
        mismatch = np.abs(unit_rhs[removed] - coefficients.T @ unit_rhs[kept])
        mismatch *= norms[removed] if nonzero is None else norms[nonzero][removed]
        j = int(np.argmax(mismatch))
        if mismatch[j] > worst:
            worst = float(mismatch[j])
            worst_row = int(removed[j] if nonzero is None else nonzero[removed[j]])
    if count == A.shape[0]:
        reduced = IndependentEqualities(A, b, 0, 0.0, None)
    else:
        rows = np.sort(kept if nonzero is None else nonzero[kept])
        reduced = IndependentEqualities(A[rows], b[rows], A.shape[0] - rows.size, worst,
                                        worst_row)
    return reduced, factors, tau, count, unit_rhs[kept]


def independent_equalities(A: np.ndarray, b: np.ndarray,
                           tolerance: float = DEFAULT_RANK_TOLERANCE) -> IndependentEqualities:
    """Independent rows of A x = b, and the inconsistency of the removed ones.

    A removed row is (up to ``tolerance``) a combination of the kept rows; the system
    has the same solutions as its kept rows only if the right-hand sides combine the
    same way, which ``inconsistency`` measures before anything is solved.
    """
    return _reduce(A, b, tolerance)[0]


def equality_manifold(A: np.ndarray, b: np.ndarray,
                      tolerance: float = DEFAULT_RANK_TOLERANCE) -> EqualityManifold:
    """:func:`independent_equalities` and the manifold of the kept rows, in one pivoted QR.

    With Âᵀ Π = Q R the pivoted QR of the unit rows (transposed) and r kept rows,
    Q = [Q₁ Q₂]: the least-norm solution is Q₁ R₁₁⁻ᵀ β (β the kept targets over their
    row norms) and Q₂ is an orthonormal basis of null(A) — the factorisation that
    chooses the rows also gives the null space (§2.2.2, Eqs. 2.16-2.17).
    """
    n = A.shape[1]
    reduced, factors, tau, count, unit_rhs = _reduce(A, b, tolerance)
    if count == 0:
        return EqualityManifold(reduced, np.zeros(n), np.eye(n))
    square = np.zeros((n, n), order="F")
    square[:, :count] = factors[:, :count]
    q, _, info = dorgqr(square, tau[:count], overwrite_a=True)
    if info != 0:
        raise np.linalg.LinAlgError(f"dorgqr failed with info = {info}")
    coefficients = _solve_upper(factors[:count, :count], unit_rhs, transposed=True)
    return EqualityManifold(reduced, q[:, :count] @ coefficients, q[:, count:])
