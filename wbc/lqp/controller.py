"""The LQP-based whole-body controller: ``update(q, v, t) -> τ`` (chapter 2, Algorithms 5-6).

Each step: one model update; every active task becomes an objective and every
constraint rows over X = [q̈, w_c, τ], mapped to the chosen formalism; the chosen
strategy solves the QP (warm-started from the previous step); τ is read from the
solution. The full formalism's QP is solved over the reduced formalism's n_action
variables (:class:`~wbc.lqp.formalism.ReducedFormalism`: the same QP, its equation of
motion eliminated), unless ``eliminate_dynamics=False``. Defaults are the thesis's
(§3): |q̇| ≤ 5 rad/s, h1 = 0.2 s, h2 = 0.1 s, dt = 0.01 s, ω0 = 1e-7, torque and joint
limits from the URDF.

Fallback policy, when the QP fails (infeasible, not converged, rejected residual):

1. if the controller has a previous torque (solved or itself a fallback), it applies
   it again, clipped to the torque limits ("previous torque");
2. otherwise (first step, or after :meth:`LQPController.reset`) it applies the static
   equilibrium ("static equilibrium"): the least-norm χ = [w_c, τ] with
   J_cᵀ w_c + Sᵀ τ = n(q, q̇), the equation of motion (Eq. 2.1) at q̈ = 0 over the
   closed contacts and closures, solved by least squares (no QP), τ clipped to the
   torque limits. On a floating base it holds the robot through its contacts, where
   gravity compensation of the joints alone (τ = −S g) leaves the base unsupported.

Every failure is recorded (:attr:`LQPController.status`, the step's
:class:`ControlSolution`, :attr:`~LQPController.failure_count`,
:attr:`~LQPController.failure_streak`) and warned once per streak of failed steps. The
returned torque is always finite.
"""

from __future__ import annotations

import dataclasses
import time
import warnings
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError, UnknownNameError
from wbc.lqp.closures import BilateralClosure
from wbc.lqp.constraint import Constraint
from wbc.lqp.contacts import PointContact
from wbc.lqp.decision_vector import DecisionVector
from wbc.lqp.formalism import ReducedFormalism, make_formalism
from wbc.lqp.limits import (
    DEFAULT_POSITION_HORIZON,
    DEFAULT_RECOVERY_ACCELERATION,
    DEFAULT_VELOCITY_HORIZON,
    DEFAULT_VELOCITY_LIMIT,
    JointLimits,
    TorqueLimits,
    TorqueRateLimit,
)
from wbc.lqp.problem import STRATEGIES, LQPProblem, ProblemBuilder
from wbc.lqp.solution import ControlSolution
from wbc.solvers import (
    DEFAULT_REGULARIZATION,
    HierarchicalStrategy,
    SolverSettings,
    WeightedStrategy,
    available_backends,
)
from wbc.tasks import Task, WrenchTask

if TYPE_CHECKING:
    from wbc.model import RobotModel

#: Preferred backends for the default settings, fastest first on these problems.
PREFERRED_BACKENDS: tuple[str, ...] = ("daqp", "quadprog", "proxqp")


def default_settings() -> SolverSettings:
    """SolverSettings of the fastest installed backend (tolerance 1e-8)."""
    installed = available_backends()
    if not installed:
        raise ConfigError("no QP backend is installed (pip install qpsolvers[daqp])")
    backend = next((b for b in PREFERRED_BACKENDS if b in installed), installed[0])
    return SolverSettings(backend=backend)


class LQPController:
    """Whole-body dynamic control by weighted or hierarchical LQP.

    Args:
        model: the robot model (shared with a simulator is fine: updates are cached).
        tasks: what the robot should do (names must be unique).
        contacts: frictional point contacts (:class:`PointContact`).
        closures: bilateral closures (:class:`BilateralClosure`).
        constraints: further constraints (e.g. :class:`ObstacleAvoidance`).
        strategy: ``"weighted"`` (Algorithm 6) or ``"hierarchical"`` (Algorithm 5).
        formalism: ``"full"`` (variable X), ``"action"`` (variable χ, Eqs. 2.37-2.38) or
            ``"reduced"`` (the full formalism's QP over n_action variables, see
            :class:`~wbc.lqp.formalism.ReducedFormalism`).
        settings: QP backend and tolerance; default: the fastest installed backend.
        dt: control period [s] (torque-rate limit and shortest joint-limit prediction).
        regularization: ω0 of T0 = ‖x‖².
        joint_limits: add the q̈ / q̇ / q limits of Eq. 2.6.
        velocity_limit: |q̇| bound [rad/s], scalar or {joint: value}.
        velocity_horizon, position_horizon: h1, h2 [s].
        acceleration_limit: |q̈| bound [rad/s²], scalar, {joint: value} or None.
        position_limits: {joint: (q_min, q_max)} overriding the URDF [rad].
        position_prediction: ``"horizon"`` or ``"endpoint"`` (see :class:`JointLimits`).
        recovery_acceleration: a_r [rad/s²] of a joint found beyond its limit (see :class:`JointLimits`).
        torque_limits: τ_max override ({joint: value} or scalar); default the URDF's.
        torque_rate_limit: τ̇_max [N·m/s] (scalar or {joint: value}) for Eq. 2.49, or None.
        name: controller name.
        eliminate_dynamics: with the full formalism, solve its QP in the reduced formalism
            (the same QP without the nv rows of the equation of motion, several times
            cheaper); :meth:`build_problem` and the solution stay over X.
    """

    def __init__(
        self,
        model: RobotModel,
        tasks: Sequence[Task] = (),
        contacts: Sequence[PointContact] = (),
        closures: Sequence[BilateralClosure] = (),
        *,
        constraints: Sequence[Constraint] = (),
        strategy: str = "weighted",
        formalism: str = "full",
        settings: SolverSettings | None = None,
        dt: float = 0.01,
        regularization: float = DEFAULT_REGULARIZATION,
        joint_limits: bool = True,
        velocity_limit=DEFAULT_VELOCITY_LIMIT,
        velocity_horizon: float = DEFAULT_VELOCITY_HORIZON,
        position_horizon: float = DEFAULT_POSITION_HORIZON,
        acceleration_limit=None,
        position_limits: Mapping[str, tuple[float, float]] | None = None,
        position_prediction: str = "horizon",
        recovery_acceleration: float = DEFAULT_RECOVERY_ACCELERATION,
        torque_limits=None,
        torque_rate_limit=None,
        name: str = "lqp",
        eliminate_dynamics: bool = True,
    ) -> None:
        if strategy not in STRATEGIES:
            raise ConfigError(f"strategy must be one of {STRATEGIES}, got {strategy!r}")
        dt = float(dt)
        if not np.isfinite(dt) or dt <= 0.0:
            raise ConfigError(f"dt must be positive and finite, got {dt}")
        self.model = model
        self.name = name
        self.dt = dt
        self.strategy_name = strategy
        self.settings = settings if settings is not None else default_settings()
        if not isinstance(self.settings, SolverSettings):
            raise ConfigError(f"settings must be SolverSettings, got {type(self.settings).__name__}")
        strategy_class = WeightedStrategy if strategy == "weighted" else HierarchicalStrategy
        self.strategy = strategy_class(regularization=regularization)

        self.tasks: dict[str, Task] = {}
        for task in tasks:
            if not isinstance(task, Task):
                raise ConfigError(f"tasks must be Task instances, got {type(task).__name__}")
            if task.name in self.tasks:
                raise ConfigError(f"two tasks are named {task.name!r}")
            self.tasks[task.name] = task
        for contact in contacts:
            if not isinstance(contact, PointContact):
                raise ConfigError(f"contacts must be PointContact instances, got {type(contact).__name__}")
        for closure in closures:
            if not isinstance(closure, BilateralClosure):
                raise ConfigError(f"closures must be BilateralClosure instances, got {type(closure).__name__}")
        self.contacts: dict[str, PointContact | BilateralClosure] = {
            c.name: c for c in (*contacts, *closures)
        }
        self.layout = DecisionVector(model, (*contacts, *closures))

        limits: list[Constraint] = [TorqueLimits(torque_limits=torque_limits)]
        if joint_limits:
            limits.append(JointLimits(
                velocity_limit=velocity_limit, acceleration_limit=acceleration_limit,
                position_limits=position_limits, velocity_horizon=velocity_horizon,
                position_horizon=position_horizon, step=dt, prediction=position_prediction,
                recovery_acceleration=recovery_acceleration))
        self.torque_rate_limit: TorqueRateLimit | None = None
        if torque_rate_limit is not None:
            self.torque_rate_limit = TorqueRateLimit(rate_limit=torque_rate_limit, step=dt)
            limits.append(self.torque_rate_limit)
        self.formalism = make_formalism(formalism, self.layout)
        physical = [*contacts, *closures, *limits, *constraints]
        self.builder = ProblemBuilder(model, self.layout, physical, self.formalism)
        self._solved_builder = self.builder
        if eliminate_dynamics and self.formalism.name == "full":
            self._solved_builder = ProblemBuilder(model, self.layout, physical,
                                                  ReducedFormalism(self.layout))
        self.torque_limits: TorqueLimits = limits[0]  # bound by the builder
        for task in self.tasks.values():
            task.bind_layout(self.layout)
            task.bind(model)

        self.solution: ControlSolution | None = None
        self.status = "not run"
        self.failure_count = 0
        self.failure_streak = 0
        self.step_count = 0
        self._previous_torque: np.ndarray | None = None

    # --- names: tasks, contacts ------------------------------------------------------------

    def task(self, name: str) -> Task:
        try:
            return self.tasks[name]
        except KeyError:
            raise UnknownNameError("task", name, self.tasks) from None

    def contact(self, name: str) -> PointContact | BilateralClosure:
        try:
            return self.contacts[name]
        except KeyError:
            raise UnknownNameError("contact or closure", name, self.contacts) from None

    def add_task(self, task: Task) -> Task:
        """Add a task between steps."""
        if task.name in self.tasks:
            raise ConfigError(f"a task named {task.name!r} already exists")
        task.bind_layout(self.layout)
        task.bind(self.model)
        self.tasks[task.name] = task
        return task

    def activate_task(self, name: str) -> None:
        self.task(name).activate()

    def deactivate_task(self, name: str) -> None:
        self.task(name).deactivate()

    def set_task_weight(self, name: str, weight) -> None:
        """A new weight (float or WeightSchedule) for task ``name``."""
        self.task(name).weight = weight

    def open_contact(self, name: str) -> None:
        """Open contact or closure ``name``: no force, no kinematic constraint."""
        self.contact(name).open()

    def close_contact(self, name: str) -> None:
        """Close contact or closure ``name`` (Eq. 2.8 or 2.10)."""
        self.contact(name).close()

    # --- one step --------------------------------------------------------------------------

    @property
    def active_tasks(self) -> list[Task]:
        return [task for task in self.tasks.values() if task.active]

    def build_problem(self, t: float) -> LQPProblem:
        """The LQP of the model's current state at time ``t`` (the model must be updated)."""
        return self.builder.build(list(self.tasks.values()), t, self.strategy_name)

    def update(self, q: np.ndarray, v: np.ndarray, t: float) -> np.ndarray:
        """Torques τ [N·m] (na,), ``model.actuated_joint_names`` order, for state (q, v) at t."""
        clock = time.perf_counter
        start = clock()
        self.model.update(q, v)  # rejects a wrong size or NaN, naming q or v
        updated = clock()
        if self.torque_rate_limit is not None:
            self.torque_rate_limit.set_previous_torque(self._previous_torque)
        builder = self._solved_builder
        problem = builder.build(list(self.tasks.values()), t, self.strategy_name)
        built = clock()
        qp = self.strategy.solve(problem.levels, problem.constraints, self.settings)
        solved = clock()
        if builder is self.builder:
            sizes = dict(n_variables=problem.size, n_equalities=problem.constraints.n_eq,
                         n_inequalities=problem.constraints.n_ineq)
        else:  # the full formalism's QP, solved in the reduced one
            n_eq, n_in = builder.row_counts
            sizes = dict(n_variables=self.layout.size, n_equalities=self.model.nv + n_eq,
                         n_inequalities=n_in)
        times = dict(update_time=updated - start, build_time=built - updated,
                     solve_time=solved - built)
        self.step_count += 1
        x = problem.recover(qp.x) if qp.x is not None else None
        if x is not None and builder is not self.builder:
            qp = dataclasses.replace(qp, x=x)  # the point over X, as the full formalism's
        if not qp.success:
            x = None
        if x is not None and np.isfinite(x).all():
            acceleration, wrenches, torque = self.layout.split(x)
            applied = np.clip(torque, -self.torque_limits.tau_max, self.torque_limits.tau_max)
            self._record_measurements(x)
            if self.failure_streak:
                self.failure_streak = 0
            self.status = qp.status
            self.solution = ControlSolution(
                t=float(t), success=True, status=qp.status, torque=applied,
                acceleration=acceleration, wrenches=wrenches, qp=qp, **times, **sizes)
        else:
            reason = qp.status if x is None else "the solution is not finite"
            applied, fallback = self._fallback_torque()
            self.failure_count += 1
            self.failure_streak += 1
            self.status = f"failed: {reason}; applied {fallback}"
            if self.failure_streak == 1:
                warnings.warn(
                    f"{self.name}: the QP failed at t = {t:.4g} s ({reason}); applying the "
                    f"{fallback} until it succeeds again", RuntimeWarning, stacklevel=2)
            self.solution = ControlSolution(
                t=float(t), success=False, status=self.status, torque=applied,
                fallback=fallback, qp=qp, **times, **sizes)
        self._previous_torque = applied.copy()
        return applied.copy()

    def _fallback_torque(self) -> tuple[np.ndarray, str]:
        """The torque of the fallback policy (module docstring) and its name."""
        tau_max = self.torque_limits.tau_max
        if self._previous_torque is not None:
            return np.clip(self._previous_torque, -tau_max, tau_max), "previous torque"
        return np.clip(self.static_torque(), -tau_max, tau_max), "static equilibrium"

    def static_torque(self) -> np.ndarray:
        """τ [N·m] (na,) of the least-norm [w_c, τ] with J_cᵀ w_c + Sᵀ τ = n at q̈ = 0.

        Over the closed contacts and closures, at the model's last update (Eq. 2.1 with
        q̈ = 0; n = N q̇ − g). Least squares: no QP, no limit; zero if not finite.
        """
        layout = self.layout
        wrench_map = layout.wrench_map().copy()  # J_χᵀ = [J_cᵀ Sᵀ] [nv × n_action]
        for name in layout.wrench_names:
            if not self.contacts[name].closed:
                wrench_map[:, layout.action_wrench(name)] = 0.0
        action = np.linalg.lstsq(wrench_map, self.model.nonlinear_effects, rcond=None)[0]
        torque = action[layout.n_wrench:]
        return torque if np.all(np.isfinite(torque)) else np.zeros(layout.na)

    def _record_measurements(self, x: np.ndarray) -> None:
        for task in self.tasks.values():
            if isinstance(task, WrenchTask) and task.measurement == "command" and task.active:
                task.measure(x[task.columns(self.layout)])

    def reset(self) -> None:
        """Forget the previous step (warm start, previous torque, failure streak)."""
        self.strategy.reset()
        self._previous_torque = None
        self.failure_streak = 0
        self.solution = None
        self.status = "not run"

    def __repr__(self) -> str:
        return (f"LQPController({self.name!r}, {len(self.tasks)} tasks, {len(self.contacts)} "
                f"contacts/closures, {self.strategy_name}, {self.formalism.name}, "
                f"{self.settings.backend})")
