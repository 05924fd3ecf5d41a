"""Swing-foot trajectories of the walking pattern (§3.1.2): 6-D, smooth, apex = step height.

A swing from the lift-off pose (p₀, R₀) to the touch-down pose (p₁, R₁) in a time T
follows, with τ = (t − t₀)/T ∈ [0, 1] and the quintic s(τ) = 10τ³ − 15τ⁴ + 6τ⁵,

    p(t) = p₀ + s(τ) (p₁ − p₀) + h b(τ) e_z,      b(τ) = 64 τ³ (1 − τ)³
    R(t) = R₀ exp(s(τ) φ),                          φ = log₃(R₀ᵀ R₁)

b(½) = 1 is the apex and s, b have zero first and second derivatives at both ends:
velocity and acceleration vanish at lift-off and touch-down. The axis φ is constant,
so the world angular velocity is ω = ṡ R₀ φ and the angular acceleration ω̇ = s̈ R₀ φ.
Points are :class:`~wbc.tasks.trajectory.TrajectoryPoint` (pose, [v; ω], [a; ω̇] in
world axes): a :class:`~wbc.tasks.FrameTask` tracks them with its PD and feed-forward.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from wbc.exceptions import ConfigError
from wbc.tasks.trajectory import TrajectoryPoint

_VERTICAL = np.array([0.0, 0.0, 1.0])
#: Times within this of a lift-off or touch-down count as that instant [s] (control
#: times accumulate rounding errors: 100 steps of 0.01 s are not exactly 1 s).
TIME_TOLERANCE = 1e-9


def _quintic(tau: float) -> tuple[float, float, float]:
    """s, ds/dτ, d²s/dτ² of the minimum-jerk profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵."""
    return (10 * tau**3 - 15 * tau**4 + 6 * tau**5,
            30 * tau**2 - 60 * tau**3 + 30 * tau**4,
            60 * tau - 180 * tau**2 + 120 * tau**3)


def _bump(tau: float) -> tuple[float, float, float]:
    """b, db/dτ, d²b/dτ² of the lift profile b(τ) = 64 τ³ (1 − τ)³ (b(½) = 1)."""
    u = 1.0 - tau
    return (64 * tau**3 * u**3,
            192 * (tau**2 * u**3 - tau**3 * u**2),
            384 * (tau * u**3 - 3 * tau**2 * u**2 + tau**3 * u))


class SwingFootTrajectory:
    """One swing of a sole from ``lift_off`` to ``touch_down`` (poses in the world).

    Args:
        lift_off, touch_down: world poses of the sole frame at both ends.
        t_start: lift-off time [s].
        duration: swing time T [s] (the single-support time).
        height: apex height h above the straight path [m].

    Before ``t_start`` the lift-off pose is held, after ``t_start + duration`` the
    touch-down pose (zero velocity and acceleration).
    """

    def __init__(self, lift_off: pin.SE3, touch_down: pin.SE3, t_start: float, duration: float,
                 height: float) -> None:
        if not (np.isfinite(duration) and duration > 0.0):
            raise ConfigError(f"swing duration must be positive, got {duration} s")
        if not (np.isfinite(height) and height >= 0.0):
            raise ConfigError(f"swing height must be finite and non-negative, got {height} m")
        self.lift_off = pin.SE3(lift_off)
        self.touch_down = pin.SE3(touch_down)
        self.t_start = float(t_start)
        self.duration = float(duration)
        self.height = float(height)
        self._translation = self.touch_down.translation - self.lift_off.translation
        self._axis_local = pin.log3(self.lift_off.rotation.T @ self.touch_down.rotation)
        self._axis_world = self.lift_off.rotation @ self._axis_local

    @property
    def t_end(self) -> float:
        """Touch-down time [s]."""
        return self.t_start + self.duration

    def __call__(self, t: float) -> TrajectoryPoint:
        tau = min(max((t - self.t_start) / self.duration, 0.0), 1.0)
        s, ds, dds = _quintic(tau)
        b, db, ddb = _bump(tau)
        rate, curvature = 1.0 / self.duration, 1.0 / self.duration**2
        position = self.lift_off.translation + s * self._translation + self.height * b * _VERTICAL
        rotation = self.lift_off.rotation @ pin.exp3(s * self._axis_local)
        velocity = np.concatenate((
            rate * (ds * self._translation + self.height * db * _VERTICAL),
            rate * ds * self._axis_world,
        ))
        acceleration = np.concatenate((
            curvature * (dds * self._translation + self.height * ddb * _VERTICAL),
            curvature * dds * self._axis_world,
        ))
        return TrajectoryPoint(pin.SE3(rotation, position), velocity, acceleration)


class FootPath:
    """The whole walk of one sole: held poses between its swings (a ``Trajectory``).

    Args:
        initial: the sole's world pose before its first swing.
        swings: its :class:`SwingFootTrajectory` segments, in time order, each starting
            where the previous one ended.
    """

    def __init__(self, initial: pin.SE3, swings: Sequence[SwingFootTrajectory] = ()) -> None:
        self.initial = pin.SE3(initial)
        self.swings = tuple(swings)
        for before, after in zip(self.swings, self.swings[1:]):
            if after.t_start < before.t_end:
                raise ConfigError(
                    f"swings overlap: one ends at {before.t_end:.4g} s, the next starts at "
                    f"{after.t_start:.4g} s")
        self._starts = np.array([swing.t_start for swing in self.swings])
        self._zero = np.zeros(6)

    def swing_at(self, t: float) -> SwingFootTrajectory | None:
        """The swing under way at ``t`` [s] (lift-off included, touch-down excluded), or None."""
        index = int(np.searchsorted(self._starts, t + TIME_TOLERANCE, side="right")) - 1
        if index >= 0 and t < self.swings[index].t_end - TIME_TOLERANCE:
            return self.swings[index]
        return None

    def __call__(self, t: float) -> TrajectoryPoint:
        index = int(np.searchsorted(self._starts, t, side="right")) - 1
        if index < 0:
            return TrajectoryPoint(self.initial, self._zero, self._zero)
        return self.swings[index](t)
