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
from scipy.linalg import solve_triangular
from scipy.linalg.lapack import dgeqp3, dorgqr

DEFAULT_RANK_TOLERANCE = 1e-9
"""Sine of the angle below which a row is taken as dependent on the kept rows."""


def _pivoted_rank(directions: np.ndarray, tolerance: float, limit: int
                  ) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """Column-pivoted QR of directionsᵀ: (independent count ≤ limit, pivots, factors, tau).

    Calls LAPACK's dgeqp3 directly: the scipy wrapper costs twice as much at this size.
    """
    factors, pivots, tau, _, info = dgeqp3(np.asfortranarray(directions.T))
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


def independent_equalities(A: np.ndarray, b: np.ndarray,
                           tolerance: float = DEFAULT_RANK_TOLERANCE) -> IndependentEqualities:
    """Independent rows of A x = b, and the inconsistency of the removed ones.

    A removed row is (up to ``tolerance``) a combination of the kept rows; the system
    has the same solutions as its kept rows only if the right-hand sides combine the
    same way, which ``inconsistency`` measures before anything is solved.
    """
    norms = np.linalg.norm(A, axis=1)
    nonzero = np.flatnonzero(norms > 0.0)
    zero = np.flatnonzero(norms == 0.0)
    worst, worst_row = 0.0, None
    if zero.size:  # 0 · x = b_j
        j = int(zero[np.argmax(np.abs(b[zero]))])
        worst, worst_row = float(abs(b[j])), j
    if nonzero.size == 0:
        return IndependentEqualities(A[:0], b[:0], A.shape[0], worst, worst_row)
    directions = A[nonzero] / norms[nonzero, None]
    count, pivots, factors, _ = _pivoted_rank(directions, tolerance, A.shape[1])
    if count == A.shape[0]:
        return IndependentEqualities(A, b, 0, 0.0, None)
    kept, removed = pivots[:count], pivots[count:]
    if removed.size:
        # directions[removed] ≈ C directions[kept] with C = (R11⁻¹ R12)ᵀ
        coefficients = solve_triangular(factors[:count, :count], factors[:count, count:],
                                        check_finite=False)
        unit_rhs = b[nonzero] / norms[nonzero]
        mismatch = np.abs(unit_rhs[removed] - coefficients.T @ unit_rhs[kept])
        mismatch *= norms[nonzero][removed]
        j = int(np.argmax(mismatch))
        if mismatch[j] > worst:
            worst, worst_row = float(mismatch[j]), int(nonzero[removed[j]])
    rows = np.sort(nonzero[kept])
    return IndependentEqualities(A[rows], b[rows], A.shape[0] - rows.size, worst, worst_row)
