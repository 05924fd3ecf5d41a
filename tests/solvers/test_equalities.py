"""RowSpace: an independent subset of stacked equality rows (full-rank extraction, §2.2.2)."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.solvers import RowSpace, equality_manifold, independent_equalities


def test_duplicates_combinations_and_zero_rows_are_dropped(rng):
    n = 6
    base = rng.normal(size=(3, n))
    rows = np.vstack([base, base[1], 2.0 * base[0] - 0.5 * base[2], np.zeros(n)])
    kept = RowSpace(n).add(rows)
    assert kept.size == 3
    assert np.linalg.matrix_rank(rows[kept]) == 3
    assert 5 not in kept  # the zero row


def test_blocks_are_checked_against_the_rows_kept_before(rng):
    n = 7
    space = RowSpace(n)
    first = rng.normal(size=(3, n))
    np.testing.assert_array_equal(space.add(first), [0, 1, 2])
    second = np.vstack([first[2] - first[0], rng.normal(size=(2, n)), first[1]])
    kept = space.add(second)
    np.testing.assert_array_equal(kept, [1, 2])
    assert space.rank == 5 and not space.is_full
    assert space.add(rng.normal(size=(4, n))).size == 2  # only n − 5 more fit
    assert space.is_full and space.add(rng.normal(size=(1, n))).size == 0


def test_incremental_and_batch_extraction_span_the_same_rows(rng):
    n = 9
    rows = rng.normal(size=(5, n))
    rows = np.vstack([rows, rows[0] + rows[1], 0.5 * rows[2] - rows[4]])  # rank 5 of 7
    batch = RowSpace(n)
    kept_batch = rows[batch.add(rows)]
    incremental = RowSpace(n)
    kept_incremental = np.vstack([block[incremental.add(block)]
                                  for block in (rows[:2], rows[2:6], rows[6:])])
    assert batch.rank == incremental.rank == 5
    assert len(kept_batch) == len(kept_incremental) == 5
    assert np.linalg.matrix_rank(np.vstack([kept_batch, kept_incremental])) == 5


def test_tolerance_separates_nearly_dependent_rows(rng):
    n = 4
    row = rng.normal(size=n)
    row /= np.linalg.norm(row)
    other = rng.normal(size=n)
    other -= (other @ row) * row
    other /= np.linalg.norm(other)
    for sine, kept_rows in ((1e-12, 1), (1e-6, 2)):
        near = np.sqrt(1.0 - sine**2) * row + sine * other  # at angle ≈ sine from row
        assert RowSpace(n, tolerance=1e-9).add(np.vstack([row, near])).size == kept_rows


def test_independent_equalities_keeps_original_rows_and_counts_the_rest(rng):
    n = 5
    A = rng.normal(size=(3, n))
    A = np.vstack([A, A[0] + A[1]])
    b = rng.normal(size=3)
    b = np.append(b, b[0] + b[1])  # consistent
    reduced = independent_equalities(A, b)
    assert reduced.dropped == 1 and reduced.A.shape == (3, n)
    assert reduced.inconsistency < 1e-13
    for row, value in zip(reduced.A, reduced.b):
        index = int(np.flatnonzero(np.all(A == row, axis=1))[0])
        assert b[index] == value
    x = np.linalg.lstsq(reduced.A, reduced.b, rcond=None)[0]
    np.testing.assert_allclose(A @ x, b, rtol=0, atol=1e-12)  # the full system holds


def test_inconsistency_is_the_mismatch_of_the_combined_targets(rng):
    n = 4
    A = rng.normal(size=(2, n))
    A = np.vstack([A, 3.0 * A[0] - A[1], np.zeros(n)])
    b = np.array([1.0, 2.0, 3.0 * 1.0 - 2.0 + 0.25, 0.0])  # row 2 off by 0.25
    reduced = independent_equalities(A, b)
    assert reduced.dropped == 2
    assert reduced.inconsistency == pytest.approx(0.25 / 3.0 if reduced.worst_row == 0
                                                  else 0.25, rel=1e-9)
    b[3] = 0.5  # 0 · x = 0.5
    assert independent_equalities(A, b).inconsistency >= 0.5


def test_the_manifold_of_the_kept_rows_comes_from_the_same_factorisation(rng):
    """equality_manifold: the rows independent_equalities keeps, x_A least norm, Z = null(A)."""
    n = 9
    base = rng.normal(size=(4, n))
    A = np.vstack([base, base[2] - 3.0 * base[0], np.zeros(n), 2.0 * base[1]])
    x = rng.normal(size=n)
    b = A @ x
    reduced, particular, null = equality_manifold(A, b)
    expected = independent_equalities(A, b)
    np.testing.assert_array_equal(reduced.A, expected.A)
    assert reduced.dropped == expected.dropped == 3
    assert abs(reduced.inconsistency - expected.inconsistency) < 1e-12
    np.testing.assert_allclose(A @ particular, b, atol=1e-12 * np.abs(b).max())
    np.testing.assert_allclose(particular, np.linalg.pinv(A) @ b, atol=1e-12)  # least norm
    assert null.shape == (n, n - 4)
    np.testing.assert_allclose(null.T @ null, np.eye(n - 4), atol=1e-13)
    assert np.abs(A @ null).max() < 1e-12 * np.abs(A).max()
