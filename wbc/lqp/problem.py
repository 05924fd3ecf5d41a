"""Assembling one step's LQP: tasks as objectives, constraints as rows, in a formalism (§2.3.5).

The builder owns preallocated matrices over X for the equality and inequality rows
of its constraints (reallocated only when a contact opens or closes and the row
counts change), writes every constraint into them from the model cache, maps the
result through the formalism (X = T x + t) and returns a :class:`LQPProblem`: the
objectives grouped in levels and one :class:`~wbc.solvers.Constraints` block, ready
for a strategy — nothing is solved here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError
from wbc.lqp.constraint import Constraint
from wbc.lqp.decision_vector import DecisionVector
from wbc.lqp.dynamics import EquationOfMotion
from wbc.lqp.formalism import Formalism
from wbc.solvers import Constraints, Objective
from wbc.tasks import Task

if TYPE_CHECKING:
    from wbc.model import RobotModel

STRATEGIES: tuple[str, ...] = ("weighted", "hierarchical")


@dataclass(frozen=True, eq=False)
class LQPProblem:
    """One step's QP over the formalism's variable x (X = T x + t).

    Attributes:
        levels: objectives by priority (one level for the weighted strategy).
        constraints: A x = b, G x ≤ h, lb ≤ x ≤ ub.
        formalism: the map back to X.
        rows_over_x: the constraint rows over X before mapping (A, b, G, h, lower, upper).
    """

    levels: list[list[Objective]]
    constraints: Constraints
    formalism: Formalism
    rows_over_x: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]

    @property
    def size(self) -> int:
        """Number of QP variables."""
        return self.constraints.n

    def recover(self, x: np.ndarray) -> np.ndarray:
        """X = T x + t."""
        return self.formalism.recover(x)


class ProblemBuilder:
    """Builds the LQP of each step for fixed constraints and layout.

    Args:
        model: the robot model (its cache is read, never updated here).
        layout: the decision vector X.
        constraints: physical constraints (contacts, closures, limits, avoidance).
        formalism: how X is parametrised; the equation of motion is added when the
            formalism keeps it.
    """

    def __init__(
        self,
        model: RobotModel,
        layout: DecisionVector,
        constraints: Sequence[Constraint],
        formalism: Formalism,
    ) -> None:
        self.model = model
        self.layout = layout
        self.formalism = formalism
        self.constraints: list[Constraint] = []
        if formalism.keeps_equation_of_motion:
            self.constraints.append(EquationOfMotion())
        self.constraints.extend(constraints)
        names = [c.name for c in self.constraints]
        duplicated = sorted({n for n in names if names.count(n) > 1})
        if duplicated:
            raise ConfigError(f"constraint names must be unique, repeated: {duplicated}")
        for constraint in self.constraints:
            constraint.bind(model, layout)
        self._counts: tuple[tuple[int, int], ...] | None = None
        self._lower = np.empty(layout.size)
        self._upper = np.empty(layout.size)

    def _allocate(self, counts: tuple[tuple[int, int], ...]) -> None:
        size = self.layout.size
        self._equalities = np.zeros((sum(c[0] for c in counts), size))
        self._equality_rhs = np.zeros(self._equalities.shape[0])
        self._inequalities = np.zeros((sum(c[1] for c in counts), size))
        self._inequality_rhs = np.zeros(self._inequalities.shape[0])
        self._counts = counts

    @property
    def row_counts(self) -> tuple[int, int]:
        """(equality, inequality) rows over X of the constraints at the last build."""
        counts = self._counts or ()
        return sum(c[0] for c in counts), sum(c[1] for c in counts)

    def constraint_rows(
        self,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A, b, G, h, lower, upper) over X at the model's last update (arrays reused)."""
        model, layout = self.model, self.layout
        counts = tuple((c.equality_count(), c.inequality_count()) for c in self.constraints)
        if counts != self._counts:
            self._allocate(counts)
        A, b = self._equalities, self._equality_rhs
        G, h = self._inequalities, self._inequality_rhs
        A.fill(0.0), b.fill(0.0), G.fill(0.0), h.fill(0.0)
        self._lower.fill(-np.inf)
        self._upper.fill(np.inf)
        row_eq = row_in = 0
        for constraint, (n_eq, n_in) in zip(self.constraints, counts):
            if n_eq:
                constraint.write_equalities(model, layout, A[row_eq:row_eq + n_eq], b[row_eq:row_eq + n_eq])
                row_eq += n_eq
            if n_in:
                constraint.write_inequalities(model, layout, G[row_in:row_in + n_in], h[row_in:row_in + n_in])
                row_in += n_in
            constraint.tighten_bounds(model, layout, self._lower, self._upper)
        return A, b, G, h, self._lower, self._upper

    def objectives(self, tasks: Sequence[Task], t: float) -> list[tuple[Task, Objective]]:
        """Each active task as an objective over the formalism's variable."""
        out = []
        for task in tasks:
            if not task.active:
                continue
            matrix, vector = task.terms(self.model, self.layout, t)
            matrix, vector = self.formalism.map_rows(matrix, vector)
            out.append((task, Objective(matrix, vector, weight=task.weight_at(t), name=task.name)))
        return out

    def build(self, tasks: Sequence[Task], t: float, strategy: str = "weighted") -> LQPProblem:
        """The LQP of this step (``strategy`` decides how objectives are grouped in levels).

        The rows of the constraints and of the tasks are mapped to the formalism's
        variable in one product (the same as mapping each block).
        """
        if strategy not in STRATEGIES:
            raise ConfigError(f"strategy must be one of {STRATEGIES}, got {strategy!r}")
        formalism = self.formalism
        formalism.prepare(self.model)
        rows = self.constraint_rows()
        A, b, G, h, lower, upper = rows
        active = [task for task in tasks if task.active]
        terms = [task.terms(self.model, self.layout, t) for task in active]
        if formalism.is_identity:
            A_x, b_x, G_x, h_x = A, b, G, h
            task_rows = terms
        else:
            blocks = [A, G, *(matrix for matrix, _ in terms)]
            stacked, stacked_rhs = formalism.map_rows(
                np.vstack(blocks), np.concatenate([b, h, *(vector for _, vector in terms)]))
            ends = np.cumsum([block.shape[0] for block in blocks])
            pieces = [(stacked[stop - block.shape[0]:stop], stacked_rhs[stop - block.shape[0]:stop])
                      for block, stop in zip(blocks, ends)]
            (A_x, b_x), (G_x, h_x) = pieces[0], pieces[1]
            task_rows = pieces[2:]
        G_bounds, h_bounds, lb, ub = formalism.map_bounds(lower, upper)
        if G_bounds is not None:
            G_x, h_x = np.vstack((G_x, G_bounds)), np.concatenate((h_x, h_bounds))
        fixed = formalism.fixed_equalities(lower, upper)
        if fixed is not None:
            A_x, b_x = np.vstack((A_x, fixed[0])), np.concatenate((b_x, fixed[1]))
        constraints = Constraints(
            formalism.size,
            A=A_x if A_x.shape[0] else None,
            b=b_x if A_x.shape[0] else None,
            G=G_x if G_x.shape[0] else None,
            h=h_x if G_x.shape[0] else None,
            lb=lb,
            ub=ub,
            name="lqp",
            magnitude=formalism.eliminated_magnitude(self.model),
        )
        weighted = [(task, Objective(matrix, vector, weight=task.weight_at(t), name=task.name))
                    for task, (matrix, vector) in zip(active, task_rows)]
        if strategy == "weighted":
            levels = [[objective for _, objective in weighted]]
        else:
            by_level: dict[int, list[Objective]] = {}
            for task, objective in weighted:
                by_level.setdefault(task.level, []).append(objective)
            levels = [by_level[level] for level in sorted(by_level)]
        return LQPProblem(levels, constraints, self.formalism, rows)
