"""What one control step produced: the LQP's solution, or the fallback applied instead."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wbc.exceptions import UnknownNameError
from wbc.solvers import Solution


@dataclass(frozen=True, eq=False)
class ControlSolution:
    """Result of :meth:`wbc.lqp.LQPController.update`.

    Attributes:
        t: time of the step [s].
        success: the QP was solved and its solution used.
        status: the strategy's status, or why the fallback was applied.
        torque: torque applied [N·m] (na,), ``model.actuated_joint_names`` order.
        acceleration: q̈ of the solution [rad/s², m/s²] (nv,), None after a failure.
        wrenches: {contact or closure: wrench [N, N·m]} of the solution (empty after a failure).
        fallback: None, ``"previous torque"`` or ``"static equilibrium"`` (the policy
            of :mod:`wbc.lqp.controller`).
        qp: the strategy's :class:`~wbc.solvers.Solution` (None if the problem could not be built).
        update_time, build_time, solve_time: wall-clock times of the model update, of
            building tasks and constraints, and of the QP solve(s) [s].
        n_variables, n_equalities, n_inequalities: size of the QP.
    """

    t: float
    success: bool
    status: str
    torque: np.ndarray
    acceleration: np.ndarray | None = None
    wrenches: dict[str, np.ndarray] = field(default_factory=dict)
    fallback: str | None = None
    qp: Solution | None = None
    update_time: float = 0.0
    build_time: float = 0.0
    solve_time: float = 0.0
    n_variables: int = 0
    n_equalities: int = 0
    n_inequalities: int = 0

    def force(self, name: str) -> np.ndarray:
        """Wrench of contact or closure ``name`` [N, N·m]."""
        try:
            return self.wrenches[name]
        except KeyError:
            raise UnknownNameError("contact or closure", name, self.wrenches) from None

    @property
    def step_time(self) -> float:
        """update + build + solve [s]."""
        return self.update_time + self.build_time + self.solve_time
