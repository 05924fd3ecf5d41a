"""What a QP solve returns: the point, whether it is trustworthy, and the figures behind it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class LevelStatistics:
    """Report of one QP of a strategy (one per level of a cascade; one for a weighted QP).

    Attributes:
        level: index of the level (0 = highest priority); the weighted strategy
            reports its single QP as level 0.
        success: the QP was solved and its solution accepted.
        status: the backend's status, or why the solution was rejected.
        primal_residual: constraint violation of this QP's solution (its own
            constraints, including the equalities inherited from the levels above).
        solve_time: wall-clock time of the backend call [s].
        iterations: backend iterations, None if the backend does not report them.
        equality_rows: independent equality rows of this QP.
        dropped_rows: dependent equality rows removed before solving.
        stages: the stage (1: the whole QP, 2: its flat directions) of each backend call
            made for this level, in order; a level solved again with its rows moved
            out (:mod:`wbc.solvers.hierarchical`) lists both attempts' calls.
    """

    level: int
    success: bool
    status: str
    primal_residual: float
    solve_time: float
    iterations: int | None
    equality_rows: int
    dropped_rows: int
    stages: tuple[int, ...] = ()


@dataclass(frozen=True, eq=False)
class Solution:
    """Result of :func:`~wbc.solvers.solve_qp` or of a strategy's ``solve``.

    ``success`` is True only when the backend reports an optimal solution *and* its
    primal residual is below the threshold derived from the tolerance. A failed
    solve never raises: ``success`` is False, ``status`` says why, and ``x`` is None
    unless a hierarchical cascade failed below level 0, in which case ``x`` is the
    solution of the deepest level that succeeded (it satisfies the constraints and
    every level above ``failed_level``).

    Attributes:
        x: optimal point [(n,)] or None.
        success: see above.
        status: backend status or the reason of the failure.
        primal_residual: max(‖A x − b‖∞, [G x − h]⁺, [lb − x]⁺, [x − ub]⁺) of the
            problem as given (inf without x).
        dual_residual: ‖P x + q + Aᵀy + Gᵀz + z_box‖∞ if the backend returned
            multipliers, else None (strategies: that of the last QP).
        duality_gap: |xᵀPx + qᵀx + bᵀy + hᵀz + ...| if known, else None.
        objective: ½ xᵀ P x + qᵀ x of the QP (strategies: of the last QP), None without x.
        solve_time: wall-clock time in the backend calls [s] (strategies: summed).
        backend: qpsolvers keyword of the backend.
        iterations: backend iterations (strategies: summed), None if unknown.
        levels: per-QP statistics of a strategy (empty for :func:`solve_qp`).
        level_costs: Σ ω² ‖A x − b‖² of each level's objectives at ``x``
            (strategies only; empty otherwise).
        failed_level: index of the level whose QP failed, None if none did.
        stages: the stage (1: the whole QP, 2: its flat directions) of each backend call
            of a two-stage solve (:mod:`wbc.solvers.two_stage`), in order; () otherwise.
    """

    x: np.ndarray | None
    success: bool
    status: str
    primal_residual: float
    dual_residual: float | None
    objective: float | None
    solve_time: float
    backend: str
    iterations: int | None
    duality_gap: float | None = None
    levels: tuple[LevelStatistics, ...] = ()
    level_costs: tuple[float, ...] = ()
    failed_level: int | None = None
    stages: tuple[int, ...] = ()
