"""ZMP preview control of the centre of mass on the linear inverted pendulum (§2.3.4.2).

Per horizontal axis, the LIPM state C = (c, ċ, c̈) [m, m/s, m/s²] is driven by the CoM
jerk u [m/s³], held constant over a sampling period dt, and its ZMP is (Eq. 2.43)

    z = c − (h / g) c̈.

Over the N = H / dt future samples, Z_H = P_x C_0 + P_u C⃛_H (after Wieber 2006), with

    P_x[i]    = [1, (i+1) dt, (i+1)² dt² / 2 − h/g]
    P_u[i, j] = (1 + 3k + 3k²) dt³ / 6 − dt h/g,  k = i − j ≥ 0 (0 above the diagonal).

Minimising ‖Z_H − Z_ref‖² + R ‖C⃛_H‖² gives (Eq. 2.44)

    C⃛_H = −(P_uᵀ P_u + R I)⁻¹ P_uᵀ (P_x C_0 − Z_ref),

and the CoM task asks for ẗ_des = c̈_p + c⃛_0 dt, c̈_p the previous desired acceleration.
P_x, P_u and the gain depend only on (dt, h, H, R): they are computed once.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from scipy.linalg import cho_factor, cho_solve

from wbc.exceptions import ConfigError, DimensionError, NonFiniteError
from wbc.tasks.com_task import CoMTask

if TYPE_CHECKING:
    from wbc.model import RobotModel

HORIZONTAL_AXES: tuple[str, ...] = ("x", "y")


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not np.isfinite(value) or value <= 0.0:
        raise ConfigError(f"{name} must be finite and positive, got {value}")
    return value


@runtime_checkable
class ZMPReference(Protocol):
    """A ZMP reference trajectory on the floor (world x, y) [m]."""

    def window(self, t: float, n: int, dt: float) -> np.ndarray:
        """The reference at t + dt, t + 2 dt, …, t + n dt [m], shape (n, 2).

        Constant beyond the reference's end.
        """


class ConstantZMP:
    """A fixed ZMP reference ``point`` [m], shape (2,) (standing still)."""

    def __init__(self, point) -> None:
        self.point = np.array(point, dtype=float).reshape(-1)
        if self.point.shape != (2,) or not np.all(np.isfinite(self.point)):
            raise ConfigError(f"ZMP point must be 2 finite numbers, got {point}")

    def window(self, t: float, n: int, dt: float) -> np.ndarray:
        return np.broadcast_to(self.point, (n, 2)).copy()


class SinusoidalZMP:
    """z(t) = center + amplitude · sin(2π (t − start) / period) along ``axis`` (B.2.2).

    The reference stays at ``center`` before ``start``.

    Args:
        amplitude: [m].
        period: [s].
        axis: ``"x"`` or ``"y"`` (world frame; the iCub's lateral axis is y).
        center: [m], shape (2,).
        start: [s].
    """

    def __init__(self, amplitude: float, period: float, axis: str = "y", *, center=(0.0, 0.0),
                 start: float = 0.0) -> None:
        self.amplitude = float(amplitude)
        if not np.isfinite(self.amplitude):
            raise ConfigError(f"amplitude must be finite, got {amplitude}")
        self.period = _positive("period", period)
        if axis not in HORIZONTAL_AXES:
            raise ConfigError(f"axis must be one of {HORIZONTAL_AXES}, got {axis!r}")
        self.axis = axis
        self.center = ConstantZMP(center).point
        self.start = float(start)
        self._direction = np.eye(2)[HORIZONTAL_AXES.index(axis)]

    def at(self, times) -> np.ndarray:
        """The reference at ``times`` [s], shape (n, 2) (or (2,) for one time)."""
        times = np.asarray(times, dtype=float)
        phase = 2.0 * np.pi * np.maximum(times - self.start, 0.0) / self.period
        offset = self.amplitude * np.sin(phase)
        return self.center + offset[..., None] * self._direction

    def window(self, t: float, n: int, dt: float) -> np.ndarray:
        return self.at(t + dt * np.arange(1, n + 1))


@dataclass(frozen=True)
class PreviewPrediction:
    """The LIPM over the horizon under the optimal jerks; every array (n_preview, 2)."""

    jerk: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    zmp: np.ndarray


class ZMPPreviewController:
    """Unconstrained ZMP preview control of the LIPM on both horizontal axes (Eq. 2.44).

    Args:
        dt: sampling period [s] (the control period of the task using it).
        com_height: constant CoM height h above the ZMP plane [m].
        horizon: preview horizon H [s]; n_preview = round(H / dt) samples.
        jerk_weight: R [-] ("QonR" in the thesis's code): jerk against ZMP tracking.
        gravity: g [m/s²].
    """

    def __init__(self, dt: float, com_height: float, horizon: float = 1.7,
                 jerk_weight: float = 1e-6, gravity: float = 9.81) -> None:
        self.dt = _positive("dt", dt)
        self.com_height = _positive("com_height", com_height)
        self.horizon = _positive("horizon", horizon)
        self.jerk_weight = _positive("jerk_weight", jerk_weight)
        self.gravity = _positive("gravity", gravity)
        self.n_preview = int(round(self.horizon / self.dt))
        if self.n_preview < 2:
            raise ConfigError(
                f"horizon {horizon} s must span at least 2 periods of dt = {dt} s"
            )
        dt, ratio, n = self.dt, self.com_height / self.gravity, self.n_preview
        self.state_matrix = np.array([[1.0, dt, dt**2 / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
        self.input_vector = np.array([dt**3 / 6, dt**2 / 2, dt])
        self.zmp_row = np.array([1.0, 0.0, -ratio])
        steps = np.arange(1, n + 1, dtype=float)
        self.state_to_zmp = np.column_stack(
            [np.ones(n), steps * dt, steps**2 * dt**2 / 2 - ratio]
        )  # P_x (n, 3)
        lag = np.subtract.outer(np.arange(n), np.arange(n)).astype(float)
        self.jerk_to_zmp = np.where(
            lag >= 0.0, (1 + 3 * lag + 3 * lag**2) * dt**3 / 6 - dt * ratio, 0.0
        )  # P_u (n, n)
        normal = self.jerk_to_zmp.T @ self.jerk_to_zmp + self.jerk_weight * np.eye(n)
        # (P_uᵀ P_u + R I)⁻¹ P_uᵀ, (n, n)
        self.gain = cho_solve(cho_factor(normal), self.jerk_to_zmp.T)
        self._first_gain = self.gain[0].copy()  # (n,)
        self._first_state_gain = self._first_gain @ self.state_to_zmp  # (3,)

    # --- inputs --------------------------------------------------------------------------

    def _state(self, state) -> np.ndarray:
        state = np.asarray(state, dtype=float)
        if state.shape != (3, 2):
            raise DimensionError(
                f"state must be (c, ċ, c̈) per axis, shape (3, 2), got {state.shape}"
            )
        if not np.all(np.isfinite(state)):
            raise NonFiniteError("preview state has non-finite entries")
        return state

    def _reference(self, zmp_reference) -> np.ndarray:
        reference = np.asarray(zmp_reference, dtype=float)
        if reference.shape != (self.n_preview, 2):
            raise DimensionError(
                f"zmp_reference must have shape ({self.n_preview}, 2), got {reference.shape}"
            )
        if not np.all(np.isfinite(reference)):
            raise NonFiniteError("zmp_reference has non-finite entries")
        return reference

    # --- control -------------------------------------------------------------------------

    def jerks(self, state, zmp_reference) -> np.ndarray:
        """Optimal jerks C⃛_H over the horizon [m/s³], shape (n_preview, 2) (Eq. 2.44)."""
        state, reference = self._state(state), self._reference(zmp_reference)
        return -self.gain @ (self.state_to_zmp @ state - reference)

    def first_jerk(self, state, zmp_reference) -> np.ndarray:
        """c⃛_0, the first row of Eq. 2.44 [m/s³], shape (2,), in O(n_preview)."""
        state, reference = self._state(state), self._reference(zmp_reference)
        return self._first_gain @ reference - self._first_state_gain @ state

    def next_acceleration(self, state, zmp_reference) -> np.ndarray:
        """ẗ_des = c̈_p + c⃛_0 dt [m/s²], shape (2,), with c̈_p = state[2]."""
        state = self._state(state)
        return state[2] + self.dt * self.first_jerk(state, zmp_reference)

    def step(self, state, jerk) -> np.ndarray:
        """The LIPM state one period later under a constant ``jerk`` (2,), shape (3, 2)."""
        state = self._state(state)
        return self.state_matrix @ state + np.outer(self.input_vector, jerk)

    def zmp(self, state) -> np.ndarray:
        """z = c − (h/g) c̈ of a state [m], shape (2,) (Eq. 2.43)."""
        return self.zmp_row @ self._state(state)

    def predict(self, state, zmp_reference) -> PreviewPrediction:
        """The CoM and ZMP over the horizon under the optimal jerks (for plots and checks)."""
        state = self._state(state)
        jerk = self.jerks(state, zmp_reference)
        states = np.empty((self.n_preview, 3, 2))
        current = state
        for i in range(self.n_preview):
            current = self.state_matrix @ current + np.outer(self.input_vector, jerk[i])
            states[i] = current
        return PreviewPrediction(
            jerk=jerk,
            com=states[:, 0],
            com_velocity=states[:, 1],
            com_acceleration=states[:, 2],
            zmp=self.state_to_zmp @ state + self.jerk_to_zmp @ jerk,
        )

    def __repr__(self) -> str:
        return (
            f"ZMPPreviewController(dt={self.dt}, com_height={self.com_height}, "
            f"horizon={self.horizon}, jerk_weight={self.jerk_weight}, n_preview={self.n_preview})"
        )


TRACKING_MODES: tuple[str, ...] = ("measured", "model")


class ZMPPreviewTask(CoMTask):
    """CoM (x, y) acceleration task driven by ZMP preview control (§2.3.4.2).

    ``tracking="measured"`` (the thesis): C_0 = (c, ċ, c̈_p) with the measured CoM
    position and velocity and the previous desired acceleration c̈_p; ẗ_des = c̈_p + c⃛_0 dt.
    The preview gain is then a state feedback on the measured CoM: no PD is used
    (``kp`` must stay 0).

    ``tracking="model"``: the preview runs on its own LIPM state, started at the
    measured CoM, and the task follows it with a PD (Eq. 2.41, ``kp`` > 0):
    ẗ_des = c̈_m + Kp (c_m − c) + Kd (ċ_m − ċ).

    The task advances once per new time t (the period is the controller's dt); a
    second evaluation at the same t returns the same acceleration.

    Args:
        name: task name.
        controller: the preview controller (its dt is the control period).
        reference: the ZMP reference; may be given later with :meth:`set_reference`.
        tracking: ``"measured"`` or ``"model"``.
        kp, kd: PD gains of the ``"model"`` tracking [s⁻², s⁻¹].
        **task_options: weight, level, active, homogenization, normalization.
    """

    def __init__(self, name: str, controller: ZMPPreviewController,
                 reference: ZMPReference | None = None, *, tracking: str = "measured",
                 kp: float = 0.0, kd: float | None = None, **task_options) -> None:
        if not isinstance(controller, ZMPPreviewController):
            raise ConfigError(f"task {name!r}: controller must be a ZMPPreviewController")
        if tracking not in TRACKING_MODES:
            raise ConfigError(
                f"task {name!r}: tracking must be one of {TRACKING_MODES}, got {tracking!r}"
            )
        if tracking == "measured" and (kp != 0.0 or kd not in (None, 0.0)):
            raise ConfigError(f"task {name!r}: measured tracking uses no PD; got kp={kp}, kd={kd}")
        if tracking == "model" and not kp > 0.0:
            raise ConfigError(f"task {name!r}: model tracking needs kp > 0, got {kp}")
        super().__init__(name, components=HORIZONTAL_AXES, kp=kp, kd=kd, **task_options)
        self.controller = controller
        self.tracking = tracking
        self.reference: ZMPReference | None = None
        if reference is not None:
            self.set_reference(reference)
        self.reset()

    def set_reference(self, reference: ZMPReference) -> None:
        """Follow ``reference`` from now on (the preview state is kept: no jump)."""
        if not isinstance(reference, ZMPReference):
            raise ConfigError(f"task {self.name!r}: reference needs a window(t, n, dt) method")
        self.reference = reference

    def set_target(self, target) -> None:
        raise ConfigError(f"task {self.name!r} follows a ZMP reference: use set_reference")

    def set_trajectory(self, trajectory) -> None:
        raise ConfigError(f"task {self.name!r} follows a ZMP reference: use set_reference")

    def reset(self) -> None:
        """Forget c̈_p and the preview state (the next evaluation restarts from the CoM).

        Call it when the task is (re)activated after a pause: a stale c̈_p would jerk.
        """
        # (3, 2): "measured", the C_0 of the last step; "model", the LIPM one period ahead
        self.preview_state: np.ndarray | None = None
        self.desired: np.ndarray = np.zeros(2)  # last ẗ_des [m/s²]
        self._time: float | None = None

    def reference_zmp(self, t: float) -> np.ndarray:
        """The reference one period ahead, z_ref(t + dt) [m], shape (2,)."""
        return self._window(t)[0]

    def _window(self, t: float) -> np.ndarray:
        if self.reference is None:
            raise ConfigError(f"task {self.name!r} has no ZMP reference: call set_reference")
        control = self.controller
        return self.reference.window(t, control.n_preview, control.dt)

    def desired_acceleration(self, model: RobotModel, t: float) -> np.ndarray:
        """ẗ_des [m/s²], shape (2,), advancing the preview once per new t."""
        if self._time is not None and t == self._time:
            return self.desired
        self.bind(model)
        com = model.com()[:2]
        com_velocity = model.com_velocity()[:2]
        window = self._window(t)
        control = self.controller
        if self.tracking == "measured":
            previous = self.desired if self._time is not None else np.zeros(2)
            state = np.vstack([com, com_velocity, previous])
            self.desired = control.next_acceleration(state, window)
            self.preview_state = state
        else:
            if self.preview_state is None:
                self.preview_state = np.vstack([com, com_velocity, np.zeros(2)])
            model_com, model_velocity = self.preview_state[0], self.preview_state[1]
            self.preview_state = control.step(
                self.preview_state, control.first_jerk(self.preview_state, window)
            )
            self.desired = self.servo.desired_acceleration(
                model_com - com, model_velocity - com_velocity, self.preview_state[2]
            )
        self._time = t
        return self.desired
