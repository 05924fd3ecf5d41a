"""Controllers of the simulated world: a reactive force and an impedance each (§1.2.2).

A controller returns, every step, the reactive generalized force τ_c0 (nv,) and the
impedance Z_c (nv, nv) of its proactive part: the force it applies during the step is

    τ_c = τ_c0 + Z_c q̇(t + dt)                                        (§1.2.2.1)

and the world folds Z_c into its admittance (Eq. 1.43). Protocol (Arboris):
``init(world)`` once, then ``update(dt) -> (gforce, impedance)`` reading the state
from the world it was given.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from wbc.exceptions import ConfigError, DimensionError, NonFiniteError

if TYPE_CHECKING:
    from wbc.sim.world import World


@runtime_checkable
class Controller(Protocol):
    """What the world needs from a controller."""

    def init(self, world: World) -> None:
        """Keep the world (and check names against its model)."""

    def update(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Reactive force τ_c0 [N, N·m], shape (nv,), and impedance Z_c, shape (nv, nv)."""


class WeightController:
    """Gravity as a controller (as Arboris): τ_c0 = g(q), the generalized gravity force.

    The gravity vector is the model's (``RobotModel(gravity=...)``); Z_c = 0.
    """

    def __init__(self, name: str = "weight") -> None:
        self.name = name

    def init(self, world: World) -> None:
        self._model = world.model
        self._impedance = np.zeros((world.model.nv, world.model.nv))

    def update(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        return self._model.gravity_force, self._impedance


def _gain_matrix(label: str, gain, size: int) -> np.ndarray:
    """A gain given as a scalar, a diagonal (size,) or a matrix (size, size)."""
    array = np.asarray(gain, dtype=float)
    if array.ndim == 0:
        matrix = float(array) * np.eye(size)
    elif array.shape == (size,):
        matrix = np.diag(array)
    elif array.shape == (size, size):
        matrix = array.copy()
    else:
        raise DimensionError(f"{label} must be a scalar, ({size},) or ({size}, {size}), got {array.shape}")
    if not np.all(np.isfinite(matrix)):
        raise NonFiniteError(f"{label} has non-finite entries")
    return matrix


class JointPDController:
    """Joint PD with the anticipating impedance of Eq. 1.45-1.46, on named one-DoF joints.

        τ_c0 = K_p (q_des − q) + K_d q̇_des,    Z_c = −(dt K_p + K_d)      (Eq. 1.46)

    so that the applied force is K_p (q_des − q(t + dt)) + K_d (q̇_des − q̇(t + dt))
    with q(t + dt) = q + q̇(t + dt) dt (Eq. 1.45).

    Args:
        joints: names of one-DoF joints.
        kp, kd: stiffness [N·m/rad] and damping [N·m·s/rad]: scalar, per joint or matrix.
        q_des, v_des: targets by joint name or in the order of ``joints`` (default 0).
        name: controller name.
    """

    def __init__(
        self,
        joints: Sequence[str],
        kp,
        kd,
        q_des: Mapping[str, float] | Sequence[float] | None = None,
        v_des: Mapping[str, float] | Sequence[float] | None = None,
        *,
        name: str = "joint_pd",
    ) -> None:
        self.name = name
        self.joint_names = tuple(joints)
        if not self.joint_names:
            raise ConfigError(f"controller {name!r}: no joints given")
        n = len(self.joint_names)
        self.kp = _gain_matrix(f"controller {name!r}: kp", kp, n)
        self.kd = _gain_matrix(f"controller {name!r}: kd", kd, n)
        self.q_des = np.zeros(n)
        self.v_des = np.zeros(n)
        self.set_target(q_des, v_des)
        self._dt = None

    def _vector(self, label: str, values, current: np.ndarray) -> np.ndarray:
        if values is None:
            return current
        if isinstance(values, Mapping):
            unknown = sorted(set(values) - set(self.joint_names))
            if unknown:
                raise ConfigError(f"controller {self.name!r}: {label} for joints it does not drive: {unknown}")
            out = current.copy()
            for joint, value in values.items():
                out[self.joint_names.index(joint)] = float(value)
            values = out
        array = np.asarray(values, dtype=float)
        if array.shape != current.shape:
            raise DimensionError(f"controller {self.name!r}: {label} must have shape {current.shape}, got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise NonFiniteError(f"controller {self.name!r}: {label} has non-finite entries")
        return array.copy()

    def set_target(self, q_des=None, v_des=None) -> None:
        """New targets, by joint name or in the order of the joints."""
        self.q_des = self._vector("q_des", q_des, self.q_des)
        self.v_des = self._vector("v_des", v_des, self.v_des)

    def init(self, world: World) -> None:
        model = world.model
        for joint in self.joint_names:
            q_slice, v_slice = model.q_slice(joint), model.v_slice(joint)
            if q_slice.stop - q_slice.start != 1 or v_slice.stop - v_slice.start != 1:
                raise ConfigError(f"controller {self.name!r}: joint {joint!r} is not a one-DoF joint")
        self._world = world
        self._q_indices = np.array([model.q_slice(j).start for j in self.joint_names])
        self._v_indices = np.array([model.v_slice(j).start for j in self.joint_names])
        self._gforce = np.zeros(model.nv)
        self._impedance = np.zeros((model.nv, model.nv))
        self._block = np.ix_(self._v_indices, self._v_indices)
        self._dt = None

    def update(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        q = self._world.q[self._q_indices]
        self._gforce[self._v_indices] = self.kp @ (self.q_des - q) + self.kd @ self.v_des
        if dt != self._dt:
            self._impedance[self._block] = -(dt * self.kp + self.kd)
            self._dt = dt
        return self._gforce, self._impedance


class TorqueController:
    """Adapter: any ``update(q, v, t) -> τ`` controller as a world controller.

    τ (na,) is in the order of ``model.actuated_joint_names``; τ_c0 = Sᵀ τ, Z_c = 0.
    A τ of the wrong size or with NaN/inf raises (a robot must never receive NaN);
    the last applied torque is :attr:`tau`.
    """

    def __init__(self, controller, *, name: str | None = None) -> None:
        if not callable(getattr(controller, "update", None)):
            raise ConfigError(f"{controller!r} has no update(q, v, t) method")
        self.controller = controller
        self.name = name or getattr(controller, "name", None) or type(controller).__name__
        self.tau = np.zeros(0)

    def init(self, world: World) -> None:
        self._world = world
        model = world.model
        self._dofs = model.actuated_dofs
        self._gforce = np.zeros(model.nv)
        self._impedance = np.zeros((model.nv, model.nv))
        self.tau = np.zeros(model.na)

    def update(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        world = self._world
        tau = np.asarray(self.controller.update(world.q, world.v, world.t), dtype=float)
        if tau.shape != (self._dofs.size,):
            raise DimensionError(
                f"controller {self.name!r} returned a torque of shape {tau.shape}, "
                f"expected ({self._dofs.size},) (model.actuated_joint_names order)"
            )
        if not np.all(np.isfinite(tau)):
            bad = [self._world.model.actuated_joint_names[i] for i in np.flatnonzero(~np.isfinite(tau))]
            raise NonFiniteError(f"controller {self.name!r} returned a non-finite torque for joints {bad}")
        self.tau = tau.copy()
        self._gforce[self._dofs] = tau
        return self._gforce, self._impedance
