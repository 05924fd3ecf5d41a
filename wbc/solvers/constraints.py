"""Linear constraints of a QP: equalities, inequalities and bounds (Eq. 2.45)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wbc.exceptions import DimensionError, QPError
from wbc.solvers._checks import as_matrix, as_vector


@dataclass(frozen=True, eq=False)
class Constraints:
    """What x must satisfy: A x = b, G x ≤ h and lb ≤ x ≤ ub (Eq. 2.45).

    Any pair may be ``None`` (absent), but a matrix needs its vector. Bounds may hold
    ±inf where a variable is free (−inf in ``lb``, +inf in ``ub``); everything else
    must be finite. Crossed bounds (lb > ub) are accepted here: they make the QP
    infeasible, which :func:`~wbc.solvers.solve_qp` reports without raising.

    Attributes:
        n: number of optimisation variables.
        A: equality matrix [(p, n)];  b: [(p,)].
        G: inequality matrix [(m, n)]; h: [(m,)].
        lb, ub: bounds on x [(n,)].
        name: label of the block in error messages (e.g. ``"contact l_sole"``).
        magnitude: size of data this block was reduced from but no longer holds (e.g.
            eliminated equality rows) [units of the rows]; the relative criteria of the
            strategies measure residuals against at least it (default 0).
    """

    n: int
    A: np.ndarray | None = None
    b: np.ndarray | None = None
    G: np.ndarray | None = None
    h: np.ndarray | None = None
    lb: np.ndarray | None = None
    ub: np.ndarray | None = None
    name: str = ""
    magnitude: float = 0.0

    def __post_init__(self) -> None:
        owner = self.label
        magnitude = float(self.magnitude)
        if not (np.isfinite(magnitude) and magnitude >= 0.0):
            raise QPError(f"{owner}: magnitude must be finite and ≥ 0, got {self.magnitude!r}")
        object.__setattr__(self, "magnitude", magnitude)
        if isinstance(self.n, bool) or not isinstance(self.n, (int, np.integer)) or self.n < 1:
            raise QPError(f"{owner}: n must be a positive integer, got {self.n!r}")
        n = int(self.n)
        object.__setattr__(self, "n", n)
        for matrix_name, vector_name in (("A", "b"), ("G", "h")):
            matrix, vector = getattr(self, matrix_name), getattr(self, vector_name)
            if (matrix is None) != (vector is None):
                given, missing = ((matrix_name, vector_name) if vector is None
                                  else (vector_name, matrix_name))
                raise QPError(f"{owner}: {given} is given without {missing}")
            if matrix is None:
                continue
            matrix = as_matrix(matrix, owner, matrix_name, n)
            vector = as_vector(vector, owner, vector_name, matrix.shape[0])
            object.__setattr__(self, matrix_name, matrix)
            object.__setattr__(self, vector_name, vector)
        if self.lb is not None:
            object.__setattr__(self, "lb", as_vector(self.lb, owner, "lb", n, allow="lower"))
        if self.ub is not None:
            object.__setattr__(self, "ub", as_vector(self.ub, owner, "ub", n, allow="upper"))

    @property
    def label(self) -> str:
        """How error messages name this block."""
        return f"constraint block {self.name!r}" if self.name else "constraint block"

    @property
    def n_eq(self) -> int:
        """Number of equality rows."""
        return 0 if self.A is None else self.A.shape[0]

    @property
    def n_ineq(self) -> int:
        """Number of inequality rows (bounds not included)."""
        return 0 if self.G is None else self.G.shape[0]

    def violation(self, x: np.ndarray) -> float:
        """Largest violation at ``x``: max(‖A x − b‖∞, [G x − h]⁺, [lb − x]⁺, [x − ub]⁺)."""
        worst = 0.0
        if self.A is not None:
            worst = max(worst, float(np.max(np.abs(self.A @ x - self.b), initial=0.0)))
        if self.G is not None:
            worst = max(worst, float(np.max(self.G @ x - self.h, initial=0.0)))
        if self.lb is not None:
            worst = max(worst, float(np.max(self.lb - x, initial=0.0)))
        if self.ub is not None:
            worst = max(worst, float(np.max(x - self.ub, initial=0.0)))
        return worst

    def with_equalities(self, A: np.ndarray | None, b: np.ndarray | None) -> Constraints:
        """The same block with the equalities A x = b instead (only they are checked again)."""
        if (A is None) != (b is None):
            raise QPError(f"{self.label}: A and b must be given together")
        if A is not None:
            A = as_matrix(A, self.label, "A", self.n)
            b = as_vector(b, self.label, "b", A.shape[0])
        other = object.__new__(Constraints)
        for name in ("n", "G", "h", "lb", "ub", "name", "magnitude"):
            object.__setattr__(other, name, getattr(self, name))
        object.__setattr__(other, "A", A)
        object.__setattr__(other, "b", b)
        return other

    def loosened_to(self, x: np.ndarray, margin: float = 0.0) -> Constraints:
        """The same block with each inequality and bound moved out to contain ``x``.

        h ← max(h, G x + margin), lb ← min(lb, x − margin), ub ← max(ub, x + margin):
        only rows within ``margin`` of ``x`` or violated there move, and a point
        ``x`` that violates rows by its solver's tolerance is then strictly feasible.
        Equalities are unchanged.
        """
        x = as_vector(x, self.label, "x", self.n)
        other = object.__new__(Constraints)
        for name in ("n", "A", "b", "G", "name", "magnitude"):
            object.__setattr__(other, name, getattr(self, name))
        h = None if self.G is None else np.maximum(self.h, self.G @ x + margin)
        lb = None if self.lb is None else np.minimum(self.lb, x - margin)
        ub = None if self.ub is None else np.maximum(self.ub, x + margin)
        object.__setattr__(other, "h", h)
        object.__setattr__(other, "lb", lb)
        object.__setattr__(other, "ub", ub)
        return other

    def with_fixed_variables_as_equalities(self) -> Constraints:
        """The same set, with each variable whose bounds coincide (lb_j = ub_j) an equality.

        x_j = lb_j joins A x = b as a unit row and its bounds are removed: a fixed
        variable (e.g. the force of an open contact) is then exact on the equality
        manifold, not a pair of inequalities held to a solver's tolerance.
        """
        if self.lb is None or self.ub is None:
            return self
        fixed = np.flatnonzero(self.lb == self.ub)
        if fixed.size == 0:
            return self
        rows = np.zeros((fixed.size, self.n))
        rows[np.arange(fixed.size), fixed] = 1.0
        lb, ub = self.lb.copy(), self.ub.copy()
        values = lb[fixed].copy()
        lb[fixed], ub[fixed] = -np.inf, np.inf
        return Constraints(
            self.n,
            A=rows if self.A is None else np.vstack((self.A, rows)),
            b=values if self.b is None else np.concatenate((self.b, values)),
            G=self.G, h=self.h, lb=lb, ub=ub, name=self.name, magnitude=self.magnitude)

    @classmethod
    def stack(cls, blocks: Sequence[Constraints], n: int | None = None,
              name: str = "") -> Constraints:
        """Concatenate blocks: rows of A and G one after the other, bounds intersected.

        Args:
            blocks: constraint blocks over the same n variables.
            n: number of variables, required only when ``blocks`` is empty.
            name: label of the stacked block.
        """
        blocks = list(blocks)
        if not blocks:
            if n is None:
                raise QPError("Constraints.stack: no blocks and no n given")
            return cls(n, name=name)
        n = blocks[0].n if n is None else n
        for block in blocks:
            if not isinstance(block, Constraints):
                raise QPError(f"Constraints.stack: expected Constraints, "
                              f"got {type(block).__name__}")
            if block.n != n:
                raise DimensionError(f"Constraints.stack: {block.label} has n = {block.n}, "
                                     f"expected {n}")
        with_eq = [block for block in blocks if block.A is not None]
        with_ineq = [block for block in blocks if block.G is not None]
        with_lb = [block.lb for block in blocks if block.lb is not None]
        with_ub = [block.ub for block in blocks if block.ub is not None]
        return cls(
            n,
            A=np.vstack([block.A for block in with_eq]) if with_eq else None,
            b=np.concatenate([block.b for block in with_eq]) if with_eq else None,
            G=np.vstack([block.G for block in with_ineq]) if with_ineq else None,
            h=np.concatenate([block.h for block in with_ineq]) if with_ineq else None,
            lb=np.max(with_lb, axis=0) if with_lb else None,
            ub=np.min(with_ub, axis=0) if with_ub else None,
            name=name,
            magnitude=max(block.magnitude for block in blocks),
        )
