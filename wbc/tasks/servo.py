"""Task servo laws: what a task asks for at this instant (§2.3.4).

- :class:`PDServo`, Eq. 2.41: ẗ_des = ẗ_goal + Kp ε + Kd ε̇, with Kd = 2√Kp by default
  (critical damping of the virtual spring-damper);
- :class:`ForcePIServo`, Eq. 2.42: w_des = w_goal + K_fp ε_w + K_fi ∫ ε_w dt.
"""

from __future__ import annotations

import numpy as np

from wbc.exceptions import ConfigError


def _gain(name: str, value) -> np.ndarray | float:
    array = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(array)) or np.any(array < 0.0):
        raise ConfigError(f"{name} must be finite and non-negative, got {value}")
    return float(array) if array.ndim == 0 else array


class PDServo:
    """Proportional-derivative servo of an acceleration task (Eq. 2.41).

    Args:
        kp: stiffness Kp [s⁻²], scalar or one per task component.
        kd: damping Kd [s⁻¹]; default 2√Kp (critically damped).
    """

    def __init__(self, kp=10.0, kd=None) -> None:
        self.kp = _gain("kp", kp)
        self.kd = 2.0 * np.sqrt(self.kp) if kd is None else _gain("kd", kd)

    def desired_acceleration(
        self, error: np.ndarray, velocity_error: np.ndarray, goal_acceleration: np.ndarray
    ) -> np.ndarray:
        """ẗ_des = ẗ_goal + Kp ε + Kd ε̇ [task units / s²]."""
        return goal_acceleration + self.kp * error + self.kd * velocity_error

    def __repr__(self) -> str:
        return f"PDServo(kp={self.kp}, kd={self.kd})"


class ForcePIServo:
    """Proportional-integral servo of a wrench task (Eq. 2.42).

    ε_w = w_goal − w_measured, and w_des = w_goal + K_fp ε_w + K_fi ∫ ε_w dt, the
    integral taken with the time elapsed between successive calls.

    Args:
        kp: proportional gain K_fp [-], scalar or one per component.
        ki: integral gain K_fi [s⁻¹], scalar or one per component.
    """

    def __init__(self, kp=0.0, ki=0.0) -> None:
        self.kp = _gain("kp", kp)
        self.ki = _gain("ki", ki)
        self.integral: np.ndarray | None = None
        self._last_time: float | None = None

    def reset(self) -> None:
        """Forget the integral (e.g. when the task is re-activated)."""
        self.integral = None
        self._last_time = None

    def desired_wrench(self, goal: np.ndarray, measured: np.ndarray, t: float) -> np.ndarray:
        """w_des [N or N·m] from the goal and the measured wrench at time ``t`` [s]."""
        error = goal - measured
        if self.integral is None:
            self.integral = np.zeros_like(error)
        elif self._last_time is not None and t > self._last_time:
            self.integral = self.integral + (t - self._last_time) * error
        self._last_time = t
        return goal + self.kp * error + self.ki * self.integral

    def __repr__(self) -> str:
        return f"ForcePIServo(kp={self.kp}, ki={self.ki})"
