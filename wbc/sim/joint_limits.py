"""Joint limits as a unilateral constraint solved by Gauss-Seidel (§1.2.3.1, Eq. 1.50-1.51).

For a bounded one-DoF joint with position q_k, velocity t_k = q̇_k and bounds
m ≤ q_k ≤ M, the local solve first predicts the next position without the
constraint's own force,

    q_k⁽ⁱ⁺¹⁾ = q_k(t) + (t_k⁽ⁱ⁾ − Ȳ[k, k] w_k⁽ⁱ⁾) dt                 (Eq. 1.51)

and returns Δw_k = −w_k⁽ⁱ⁾ if m ≤ q_k⁽ⁱ⁺¹⁾ ≤ M, otherwise the force that puts the
joint on the violated bound at t + dt: Δw_k = Ȳ[k, k]⁻¹ (bound − q_k⁽ⁱ⁺¹⁾)/dt − w_k⁽ⁱ⁾.
Each joint is one row; the rows of a :class:`JointLimits` are solved one after the
other inside its block, which is Gauss-Seidel over the joints. Only the joints near a
bound take part in a step (activity: distance to a bound below ``proximity`` plus the
distance the joint covers in two steps at its current speed).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from wbc.exceptions import ConfigError, DimensionError
from wbc.sim.constraint import Constraint


class JointLimits(Constraint):
    """Position bounds on named one-DoF joints.

    Args:
        joints: names of one-DoF joints; default: every actuated one-DoF joint whose
            model limits are finite.
        lower, upper: bounds [rad or m], by joint name or in the order of ``joints``;
            default: the model's (``q_min``/``q_max``).
        proximity: a joint within this distance of a bound [rad or m] is constrained.
        name: constraint name.

    ``force`` is the multiplier of every limited joint [N·m or N] (positive pushes
    the joint up, away from its lower bound), zero for the joints not at a bound.
    """

    def __init__(
        self,
        joints: Sequence[str] | None = None,
        lower: Mapping[str, float] | Sequence[float] | None = None,
        upper: Mapping[str, float] | Sequence[float] | None = None,
        *,
        proximity: float = 0.02,
        name: str = "joint_limits",
    ) -> None:
        super().__init__(name)
        if not proximity >= 0.0:
            raise ConfigError(f"joint limits {name!r}: proximity must be >= 0, got {proximity}")
        self.joint_names: tuple[str, ...] | None = tuple(joints) if joints is not None else None
        self._lower_arg, self._upper_arg = lower, upper
        self.proximity = float(proximity)
        self._force = np.zeros(0)

    def init(self, world) -> None:
        super().init(world)
        model = world.model
        if self.joint_names is None:
            self.joint_names = tuple(
                n
                for n in model.actuated_joint_names
                if model.q_slice(n).stop - model.q_slice(n).start == 1
                and np.isfinite(model.q_min[model.q_slice(n).start])
                and np.isfinite(model.q_max[model.q_slice(n).start])
            )
        for joint in self.joint_names:
            q_slice, v_slice = model.q_slice(joint), model.v_slice(joint)
            if q_slice.stop - q_slice.start != 1 or v_slice.stop - v_slice.start != 1:
                raise ConfigError(f"joint limits {self.name!r}: joint {joint!r} is not a one-DoF joint")
        self.q_indices = np.array([model.q_slice(n).start for n in self.joint_names], dtype=int)
        self.v_indices = np.array([model.v_slice(n).start for n in self.joint_names], dtype=int)
        self.lower = self._bounds("lower", self._lower_arg, model.q_min[self.q_indices])
        self.upper = self._bounds("upper", self._upper_arg, model.q_max[self.q_indices])
        bad = [n for n, lo, up in zip(self.joint_names, self.lower, self.upper) if not lo <= up]
        if bad:
            raise ConfigError(f"joint limits {self.name!r}: lower bound above upper bound for {bad}")
        self._force = np.zeros(len(self.joint_names))
        self._rows = np.zeros(0, dtype=int)

    def _bounds(self, kind: str, given, default: np.ndarray) -> np.ndarray:
        if given is None:
            return default.astype(float).copy()
        if isinstance(given, Mapping):
            unknown = sorted(set(given) - set(self.joint_names))
            if unknown:
                raise ConfigError(f"joint limits {self.name!r}: {kind} bounds for unlimited joints {unknown}")
            return np.array([float(given.get(n, d)) for n, d in zip(self.joint_names, default)])
        values = np.asarray(given, dtype=float)
        if values.shape != (len(self.joint_names),):
            raise DimensionError(
                f"joint limits {self.name!r}: {kind} must have shape ({len(self.joint_names)},), "
                f"got {values.shape}"
            )
        return values.copy()

    def update(self, dt: float) -> None:
        world = self.world
        q = world.q[self.q_indices]
        speed = np.abs(world.v[self.v_indices])
        margin = self.proximity + 2.0 * speed * dt
        near = (q - self.lower < margin) | (self.upper - q < margin)
        self._rows = np.flatnonzero(near)
        self._active = self._rows.size > 0
        if not self._active:
            self._force[:] = 0.0
            return
        self._q_now = q[self._rows]
        jacobian = np.zeros((self._rows.size, world.model.nv))
        jacobian[np.arange(self._rows.size), self.v_indices[self._rows]] = 1.0
        self.jacobian = jacobian

    def begin_solve(self, admittance: np.ndarray, dt: float, warm_start: bool = True) -> np.ndarray:
        self._w = self._force[self._rows].copy() if warm_start else np.zeros(self._rows.size)
        self._lower_rows, self._upper_rows = self.lower[self._rows], self.upper[self._rows]
        return self._w.copy()

    def solve(self, velocity: np.ndarray, admittance: np.ndarray, dt: float) -> np.ndarray:
        velocity = velocity.copy()
        delta = np.zeros_like(self._w)
        for row in range(self._w.size):  # few rows: only the joints at a bound
            diagonal = admittance[row, row]
            if diagonal <= 0.0:  # the joint cannot move: nothing to solve
                continue
            predicted = self._q_now[row] + (velocity[row] - diagonal * self._w[row]) * dt  # Eq. 1.51
            if predicted < self._lower_rows[row]:
                new_force = (self._lower_rows[row] - predicted) / (dt * diagonal)
            elif predicted > self._upper_rows[row]:
                new_force = (self._upper_rows[row] - predicted) / (dt * diagonal)
            else:
                new_force = 0.0
            change = new_force - self._w[row]
            if change != 0.0:
                self._w[row] = new_force
                delta[row] += change
                velocity += admittance[:, row] * change
        return delta

    def end_solve(self) -> None:
        self._force[:] = 0.0
        self._force[self._rows] = self._w

    def _clear_force(self) -> None:
        self._force[:] = 0.0

    @property
    def force(self) -> np.ndarray:
        """Multiplier of each limited joint [N·m or N], shape (n_joints,)."""
        return self._force.copy()
