"""The simulated world and its time-stepping loop (§1.2.1-1.2.4, Arboris semantics).

One step of length dt, in this order:

1. ``model.update(q, q̇)``: M, N (Coriolis matrix), g, frames and Jacobians;
2. every controller c returns (τ_c0, Z_c);
3. world impedance Z = M/dt + N + B − Σ_c Z_c, factorised once (its inverse is the
   admittance Y, Eq. 1.43); q̇_free = Y (M q̇/dt + Σ_c τ_c0);
4. constraint forces w̄ of the active constraints by Gauss-Seidel (Algorithm 1),
   with J̄ and Ȳ = J̄ Y J̄ᵀ built once;
5. q̇(t + dt) = Y (M q̇/dt + Σ_c τ_c0 + J̄ᵀ w̄) = q̇_free + (Y J̄ᵀ) w̄     (Eq. 1.48);
6. q(t + dt) = q ⊕ q̇(t + dt) dt on the configuration Lie group (semi-implicit Euler,
   Eq. 1.54; exponential map for a free flyer); t ← t + dt.

Observers run after the step (:func:`simulate`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from wbc.exceptions import (
    ConfigError,
    DimensionError,
    NonFiniteError,
    SimulationDiverged,
    UnknownNameError,
)
from wbc.model import RobotModel
from wbc.model.robot_model import check_vector
from wbc.model.shapes import Shape, check_frame, check_pair
from wbc.sim.constraint import Constraint
from wbc.sim.controllers import Controller
from wbc.sim.gauss_seidel import ConstraintSolution, GaussSeidel, solve_constraints
from wbc.sim.soft_finger_contact import SoftFingerContact

#: Parts of a step timed in :attr:`World.timings` [s].
STEP_PARTS = ("model_update", "controllers", "constraints", "integration")
#: Time discretisation of the Coriolis term N q̇: at t + dt (Eq. 1.42) or trapezoidal.
CORIOLIS_SCHEMES = ("implicit", "trapezoidal")
#: Default bound on every generalized speed |q̇_i| [rad/s or m/s]: far above what a
#: mechanism reaches (a humanoid's joints: tens of rad/s), while a diverging integration,
#: which grows geometrically from step to step, crosses it within a few steps.
DEFAULT_MAX_SPEED = 1e4


def _viscosity_matrix(viscosity, nv: int) -> np.ndarray:
    if viscosity is None:
        return np.zeros((nv, nv))
    array = np.asarray(viscosity, dtype=float)
    if array.ndim == 0:
        matrix = float(array) * np.eye(nv)
    elif array.shape == (nv,):
        matrix = np.diag(array)
    elif array.shape == (nv, nv):
        matrix = array.copy()
    else:
        raise DimensionError(f"viscosity must be a scalar, ({nv},) or ({nv}, {nv}), got {array.shape}")
    if not np.all(np.isfinite(matrix)):
        raise NonFiniteError("viscosity has non-finite entries")
    return matrix


class World:
    """A robot model with its state, controllers, constraints and shapes.

    Args:
        model: the robot and its scene objects; gravity is the model's.
        q: initial configuration (nq,), default the neutral one.
        v: initial velocity (nv,), default zero.
        viscosity: generalized viscosity B [N·m·s/rad]: None (zero), scalar, (nv,) or (nv, nv).
        solver: Gauss-Seidel settings (tolerance, iteration cap, warm start).
        coriolis_scheme: ``"implicit"`` (Eq. 1.42) or ``"trapezoidal"``.
        max_speed: bound on every |q̇_i| [rad/s, m/s]; a step whose new velocity is
            non-finite or beyond it raises :class:`~wbc.exceptions.SimulationDiverged`
            and leaves the state as it was.
    """

    def __init__(
        self,
        model: RobotModel,
        q: np.ndarray | None = None,
        v: np.ndarray | None = None,
        viscosity=None,
        *,
        solver: GaussSeidel | None = None,
        coriolis_scheme: str = "implicit",
        max_speed: float = DEFAULT_MAX_SPEED,
    ) -> None:
        self.model = model
        self._q = model.neutral() if q is None else check_vector("q", q, model.nq).copy()
        self._v = np.zeros(model.nv) if v is None else check_vector("v", v, model.nv).copy()
        self.t = 0.0
        self.viscosity = _viscosity_matrix(viscosity, model.nv)
        self.solver = solver or GaussSeidel()
        if coriolis_scheme not in CORIOLIS_SCHEMES:
            raise ConfigError(f"coriolis_scheme must be one of {CORIOLIS_SCHEMES}, got {coriolis_scheme!r}")
        self.coriolis_scheme = coriolis_scheme
        max_speed = float(max_speed)
        if not (math.isfinite(max_speed) and max_speed > 0.0):
            raise ConfigError(f"max_speed must be positive and finite, got {max_speed}")
        self.max_speed = max_speed
        self._dof_names = tuple(
            name if model.v_slice(name).stop - model.v_slice(name).start == 1 else f"{name}[{i}]"
            for name in model.joint_names
            for i in range(model.v_slice(name).stop - model.v_slice(name).start))
        self.controllers: list[Controller] = []
        self._controller_names: list[str] = []
        self.constraints: list[Constraint] = []
        self.shapes: dict[str, Shape] = {}
        self._names: set[str] = set()
        nv = model.nv
        self._gforce = np.zeros(nv)
        self._impedance = np.zeros((nv, nv))
        #: τ_c0 returned by each controller in the last step, by controller name.
        self.controller_gforces: dict[str, np.ndarray] = {}
        #: Σ_c (τ_c0 + Z_c q̇(t + dt)): generalized force the controllers applied in the last step.
        self.applied_gforce = np.zeros(nv)
        #: J̄ᵀ w̄: generalized force of the constraints in the last step.
        self.constraint_gforce = np.zeros(nv)
        #: q̇_free = Y (M q̇/dt + Σ τ_c0) of the last step.
        self.free_velocity = np.zeros(nv)
        self.constraint_solution: ConstraintSolution | None = None
        self.gs_iterations = 0
        self.gs_residual = 0.0
        self.timings: dict[str, float] = dict.fromkeys(STEP_PARTS, 0.0)
        self._factor = None

    # --- state ------------------------------------------------------------------------

    @property
    def q(self) -> np.ndarray:
        """Configuration (nq,) (a copy)."""
        return self._q.copy()

    @q.setter
    def q(self, value: np.ndarray) -> None:
        self._q = check_vector("q", value, self.model.nq).copy()

    @property
    def v(self) -> np.ndarray:
        """Generalized velocity (nv,) (a copy)."""
        return self._v.copy()

    @v.setter
    def v(self, value: np.ndarray) -> None:
        self._v = check_vector("v", value, self.model.nv).copy()

    # --- building ---------------------------------------------------------------------

    def _claim(self, kind: str, name: str) -> None:
        if name in self._names:
            raise ConfigError(f"{kind} name {name!r} is already used in this world")
        self._names.add(name)

    def add_controller(self, controller: Controller) -> Controller:
        """Register a controller (it gets ``init(world)`` now)."""
        if not isinstance(controller, Controller):
            raise ConfigError(f"{controller!r} lacks the controller protocol init(world), update(dt)")
        name = getattr(controller, "name", None) or f"{type(controller).__name__}{len(self.controllers)}"
        self._claim("controller", name)
        controller.init(self)
        self.controllers.append(controller)
        self._controller_names.append(name)
        self.controller_gforces[name] = np.zeros(self.model.nv)
        return controller

    def add_constraint(self, constraint: Constraint) -> Constraint:
        """Register a constraint (names are checked against the model now)."""
        if not isinstance(constraint, Constraint):
            raise ConfigError(f"{constraint!r} is not a Constraint")
        self._claim("constraint", constraint.name)
        constraint.init(self)
        self.constraints.append(constraint)
        return constraint

    def add_shape(self, shape: Shape) -> Shape:
        """Register a shape on a model frame (raises on an unknown frame)."""
        if self.shapes.get(shape.name) is shape:
            return shape
        if shape.name in self.shapes:
            raise ConfigError(f"shape name {shape.name!r} is already used in this world")
        check_frame(self.model, shape)
        self.shapes[shape.name] = shape
        return shape

    def add_contact(
        self,
        shape_a: Shape,
        shape_b: Shape,
        mu: float,
        *,
        name: str | None = None,
        torsion_radius: float = 0.01,
        proximity: float = 0.02,
    ) -> SoftFingerContact:
        """A :class:`SoftFingerContact` between two shapes (registered if needed).

        An unsupported pair raises :class:`~wbc.exceptions.UnsupportedPairError`.
        ``force`` is then the force of ``shape_b`` on ``shape_a``.
        """
        check_pair(shape_a, shape_b)
        self.add_shape(shape_a)
        self.add_shape(shape_b)
        contact = SoftFingerContact(
            shape_a, shape_b, mu, torsion_radius=torsion_radius, proximity=proximity, name=name
        )
        self.add_constraint(contact)
        return contact

    def get_constraint(self, name: str) -> Constraint:
        """The constraint (or contact) named ``name``."""
        for constraint in self.constraints:
            if constraint.name == name:
                return constraint
        raise UnknownNameError("constraint", name, [c.name for c in self.constraints])

    def get_controller(self, name: str) -> Controller:
        """The controller named ``name``."""
        if name not in self._controller_names:
            raise UnknownNameError("controller", name, self._controller_names)
        return self.controllers[self._controller_names.index(name)]

    # --- one step ---------------------------------------------------------------------

    def step(self, dt: float) -> None:
        """Advance the world by ``dt`` [s] (the six stages of the module docstring)."""
        dt = float(dt)
        if not (math.isfinite(dt) and dt > 0.0):
            raise ConfigError(f"time step must be positive and finite, got {dt}")
        clock = time.perf_counter
        start = clock()
        model = self.model
        model.update(self._q, self._v)
        mass = model.mass_matrix
        coriolis = model.coriolis_matrix
        after_update = clock()

        self._gforce[:] = 0.0
        self._impedance[:] = 0.0
        for controller, name in zip(self.controllers, self._controller_names):
            gforce, impedance = controller.update(dt)
            self._check_controller_output(name, gforce, impedance)
            self._gforce += gforce
            self.controller_gforces[name][:] = gforce
            if impedance is not None:
                self._impedance += impedance
        after_controllers = clock()

        if self.coriolis_scheme == "implicit":
            impedance = mass / dt + coriolis + self.viscosity - self._impedance  # Eq. 1.43
            momentum = mass @ self._v / dt + self._gforce
        else:  # trapezoidal: N (q̇ + q̇(t + dt))/2
            impedance = mass / dt + 0.5 * coriolis + self.viscosity - self._impedance
            momentum = (mass / dt - 0.5 * coriolis) @ self._v + self._gforce
        self._factor = lu_factor(impedance, check_finite=False)
        free_velocity = lu_solve(self._factor, momentum, check_finite=False)
        self.free_velocity = free_velocity
        active = []
        for constraint in self.constraints:
            if constraint.is_enabled():
                constraint.update(dt)
                if constraint.is_active() and constraint.jacobian.shape[0] > 0:
                    active.append(constraint)
        if active:
            jacobian = np.vstack([c.jacobian for c in active])
            admittance_jacobian_t = lu_solve(self._factor, jacobian.T, check_finite=False)
            solution = solve_constraints(
                active, jacobian, admittance_jacobian_t, free_velocity, dt, self.solver
            )
            velocity = free_velocity + admittance_jacobian_t @ solution.forces  # Eq. 1.48
            self.constraint_gforce = jacobian.T @ solution.forces
            self.gs_iterations, self.gs_residual = solution.iterations, solution.residual
        else:
            solution = None
            velocity = free_velocity
            self.constraint_gforce = np.zeros(model.nv)
            self.gs_iterations, self.gs_residual = 0, 0.0
        self.constraint_solution = solution
        after_constraints = clock()

        self._check_divergence(velocity, dt)
        self._q = model.integrate(self._q, velocity * dt)  # Eq. 1.54 / exponential map
        self._v = velocity
        self.t += dt
        self.applied_gforce = self._gforce + self._impedance @ velocity
        end = clock()
        self.timings = {
            "model_update": after_update - start,
            "controllers": after_controllers - after_update,
            "constraints": after_constraints - after_controllers,
            "integration": end - after_constraints,
        }

    def _check_divergence(self, velocity: np.ndarray, dt: float) -> None:
        """Raise SimulationDiverged if q̇(t + dt) is non-finite or some |q̇_i| > max_speed."""
        speed = np.abs(velocity)
        if np.all(speed <= self.max_speed):  # False for NaN as well
            return
        bad = np.flatnonzero(~(speed <= self.max_speed))
        names = ", ".join(f"{self._dof_names[i]} = {velocity[i]:.3g}" for i in bad[:5])
        more = f" and {bad.size - 5} more" if bad.size > 5 else ""
        if np.all(np.isfinite(velocity)):
            what = f"beyond the bound max_speed = {self.max_speed:g} [rad/s, m/s]"
        else:
            what = "non-finite"
        raise SimulationDiverged(
            f"the simulation diverged at t = {self.t:.6g} s (dt = {dt:g} s): the new velocity "
            f"is {what} for {names}{more}; the state is left at t = {self.t:.6g} s")

    def _check_controller_output(self, name: str, gforce: np.ndarray, impedance) -> None:
        nv = self.model.nv
        if np.shape(gforce) != (nv,):
            raise DimensionError(f"controller {name!r}: gforce must have shape ({nv},), got {np.shape(gforce)}")
        if impedance is not None and np.shape(impedance) != (nv, nv):
            raise DimensionError(
                f"controller {name!r}: impedance must have shape ({nv}, {nv}), got {np.shape(impedance)}"
            )
        if not np.all(np.isfinite(gforce)) or (impedance is not None and not np.all(np.isfinite(impedance))):
            raise NonFiniteError(f"controller {name!r} returned a non-finite gforce or impedance")

    @property
    def admittance(self) -> np.ndarray:
        """Y = (M/dt + N + B − Σ Z_c)⁻¹ of the last step (Eq. 1.43), formed on request."""
        if self._factor is None:
            raise ConfigError("the admittance exists once the world has made a step")
        return lu_solve(self._factor, np.eye(self.model.nv))

    @property
    def impedance(self) -> np.ndarray:
        """Σ_c Z_c of the last step, shape (nv, nv)."""
        return self._impedance.copy()

    @property
    def gforce(self) -> np.ndarray:
        """Σ_c τ_c0 of the last step, shape (nv,)."""
        return self._gforce.copy()


def simulate(world: World, timeline: Sequence[float] | np.ndarray, observers: Iterable = ()) -> None:
    """Run ``world`` over ``timeline`` (increasing times [s]; dt = successive differences).

    The world's time is set to ``timeline[0]``; every observer gets ``init(world,
    timeline)``, ``update(dt)`` after each step and ``finish()`` at the end (also when a
    step raises, so that logs keep what was simulated).
    """
    times = np.asarray(timeline, dtype=float)
    if times.ndim != 1 or times.size < 2:
        raise DimensionError(f"timeline must be a 1-D sequence of at least 2 times, got shape {times.shape}")
    if not np.all(np.isfinite(times)) or not np.all(np.diff(times) > 0.0):
        raise ConfigError("timeline must be finite and strictly increasing")
    observers = list(observers)
    world.t = float(times[0])
    for observer in observers:
        observer.init(world, times)
    try:
        for next_time in times[1:]:
            dt = next_time - world.t
            world.step(dt)
            world.t = float(next_time)  # no drift of the clock from summing dt
            for observer in observers:
                observer.update(dt)
    finally:
        for observer in observers:
            observer.finish()
