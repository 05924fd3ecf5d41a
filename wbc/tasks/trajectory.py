"""Goals of the task servo laws: a set-point or a trajectory sampled in time.

A trajectory is any callable ``t -> TrajectoryPoint`` giving the goal position,
velocity and acceleration at time t (the feed-forward of Eq. 2.41). Positions are
vectors, or ``pin.SE3`` poses for frame tasks; velocities and accelerations are
vectors (for a pose: [linear; angular] in the world-aligned frame of the task frame).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.exceptions import ConfigError, DimensionError


@dataclass(frozen=True)
class TrajectoryPoint:
    """Goal of a task at one instant: position, velocity and acceleration."""

    position: np.ndarray | pin.SE3
    velocity: np.ndarray
    acceleration: np.ndarray


Trajectory = Callable[[float], TrajectoryPoint]


class Setpoint:
    """A constant goal (reaching task: zero goal velocity and acceleration)."""

    def __init__(self, position: np.ndarray | pin.SE3, tangent_size: int | None = None) -> None:
        if isinstance(position, pin.SE3):
            self.position: np.ndarray | pin.SE3 = pin.SE3(position)
            size = 6
        else:
            self.position = np.array(position, dtype=float).reshape(-1)
            if not np.all(np.isfinite(self.position)):
                raise ConfigError(f"set-point must be finite, got {self.position}")
            size = self.position.size
        size = size if tangent_size is None else tangent_size
        self._point = TrajectoryPoint(self.position, np.zeros(size), np.zeros(size))

    def __call__(self, t: float) -> TrajectoryPoint:
        return self._point


class MinimumJerkTrajectory:
    """Fifth-order polynomial from ``start`` to ``goal`` in ``duration`` [s] from ``t_start``.

    Zero velocity and acceleration at both ends; constant ``goal`` afterwards.
    """

    def __init__(self, start, goal, duration: float, t_start: float = 0.0) -> None:
        self.start = np.array(start, dtype=float).reshape(-1)
        self.goal = np.array(goal, dtype=float).reshape(-1)
        if self.start.shape != self.goal.shape:
            raise DimensionError(f"start {self.start.shape} and goal {self.goal.shape} differ in shape")
        if not duration > 0.0:
            raise ConfigError(f"trajectory duration must be positive, got {duration} s")
        self.duration = float(duration)
        self.t_start = float(t_start)

    def __call__(self, t: float) -> TrajectoryPoint:
        s = min(max((t - self.t_start) / self.duration, 0.0), 1.0)
        shape = 10 * s**3 - 15 * s**4 + 6 * s**5
        rate = (30 * s**2 - 60 * s**3 + 30 * s**4) / self.duration
        curvature = (60 * s - 180 * s**2 + 120 * s**3) / self.duration**2
        delta = self.goal - self.start
        return TrajectoryPoint(self.start + shape * delta, rate * delta, curvature * delta)


class MinimumJerkPose:
    """A pose moving from ``start`` to ``goal`` (``pin.SE3``) in ``duration`` [s] from ``t_start``.

    Position along the fifth-order polynomial s(t) of :class:`MinimumJerkTrajectory`,
    rotation along the geodesic R(s) = R₀ exp(s φ), φ = log₃(R₀ᵀ R₁); the goal twist is
    [ṡ Δp; ṡ R₀ φ] and its derivative [s̈ Δp; s̈ R₀ φ] (world axes; φ commutes with
    exp(s φ)). Constant ``goal`` afterwards.
    """

    def __init__(self, start: pin.SE3, goal: pin.SE3, duration: float, t_start: float = 0.0) -> None:
        if not duration > 0.0:
            raise ConfigError(f"trajectory duration must be positive, got {duration} s")
        self.start, self.goal = pin.SE3(start), pin.SE3(goal)
        self.duration, self.t_start = float(duration), float(t_start)
        self._delta = goal.translation - start.translation
        self._axis = pin.log3(start.rotation.T @ goal.rotation)
        self._world_axis = start.rotation @ self._axis

    def __call__(self, t: float) -> TrajectoryPoint:
        s = min(max((t - self.t_start) / self.duration, 0.0), 1.0)
        shape = 10 * s**3 - 15 * s**4 + 6 * s**5
        rate = (30 * s**2 - 60 * s**3 + 30 * s**4) / self.duration
        curvature = (60 * s - 180 * s**2 + 120 * s**3) / self.duration**2
        pose = pin.SE3(self.start.rotation @ pin.exp3(shape * self._axis),
                       self.start.translation + shape * self._delta)
        velocity = np.concatenate([rate * self._delta, rate * self._world_axis])
        acceleration = np.concatenate([curvature * self._delta, curvature * self._world_axis])
        return TrajectoryPoint(pose, velocity, acceleration)


class SampledTrajectory:
    """Positions sampled at ``times`` [s], interpolated linearly, held outside the samples.

    Velocities and accelerations are interpolated from the given samples, or taken
    from finite differences of the positions when not given.
    """

    def __init__(self, times, positions, velocities=None, accelerations=None) -> None:
        self.times = np.asarray(times, dtype=float).reshape(-1)
        self.positions = np.atleast_2d(np.asarray(positions, dtype=float))
        if self.positions.shape[0] != self.times.size:
            raise DimensionError(
                f"positions must have one row per time: {self.times.size} times, "
                f"{self.positions.shape[0]} rows"
            )
        if self.times.size < 2 or np.any(np.diff(self.times) <= 0.0):
            raise ConfigError("a sampled trajectory needs at least two strictly increasing times")
        self.velocities = (
            np.gradient(self.positions, self.times, axis=0)
            if velocities is None
            else self._samples("velocities", velocities)
        )
        self.accelerations = (
            np.gradient(self.velocities, self.times, axis=0)
            if accelerations is None
            else self._samples("accelerations", accelerations)
        )

    def _samples(self, name: str, values) -> np.ndarray:
        array = np.atleast_2d(np.asarray(values, dtype=float))
        if array.shape != self.positions.shape:
            raise DimensionError(f"{name} must have shape {self.positions.shape}, got {array.shape}")
        return array

    def _interpolate(self, samples: np.ndarray, t: float) -> np.ndarray:
        return np.array([np.interp(t, self.times, column) for column in samples.T])

    def __call__(self, t: float) -> TrajectoryPoint:
        inside = self.times[0] <= t <= self.times[-1]
        velocity = self._interpolate(self.velocities, t) if inside else np.zeros(self.positions.shape[1])
        acceleration = (
            self._interpolate(self.accelerations, t) if inside else np.zeros(self.positions.shape[1])
        )
        return TrajectoryPoint(self._interpolate(self.positions, t), velocity, acceleration)
