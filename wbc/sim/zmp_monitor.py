"""The ZMP measured from the simulator's contact forces, and the support polygon, over time.

At each step, the contacts that push (normal force above a threshold) give the
measured ZMP on the floor plane (:func:`wbc.model.support.zmp_from_point_forces`)
and the support polygon, the convex hull of their points; the monitor keeps the
ZMP and its signed distance to the polygon (positive inside).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError
from wbc.model.support import SupportPolygon, zmp_from_point_forces
from wbc.sim.soft_finger_contact import SoftFingerContact

if TYPE_CHECKING:
    from wbc.sim.world import World


def measured_zmp(
    contacts: Sequence[SoftFingerContact], height: float = 0.0, min_normal_force: float = 1e-6
) -> tuple[np.ndarray, SupportPolygon] | None:
    """(ZMP [m] (2,), support polygon) of the loaded ``contacts``; None if none pushes.

    Args:
        contacts: the floor contacts (their last solved forces and points).
        height: height of the floor plane [m].
        min_normal_force: a contact supports when its normal force exceeds it [N].
    """
    loaded = [c for c in contacts if c.normal_force > min_normal_force]
    if not loaded:
        return None
    points = np.array([c.point for c in loaded])
    forces = np.array([c.force for c in loaded])
    return zmp_from_point_forces(points, forces, height), SupportPolygon.from_points(points)


class ZMPMonitor:
    """Observer of the measured ZMP and of its margin in the support polygon.

    After each step: ``times`` [s], ``zmp`` [m] (n, 2) (NaN when nothing supports),
    ``margin`` [m] (signed distance of the ZMP to the support polygon, −inf when
    nothing supports) and ``supports`` (number of loaded contacts).

    Args:
        contacts: the world's floor contacts.
        height: height of the floor plane [m].
        min_normal_force: a contact supports when its normal force exceeds it [N].
        name: observer name.
    """

    def __init__(self, contacts: Sequence[SoftFingerContact], height: float = 0.0,
                 min_normal_force: float = 1e-6, name: str = "zmp") -> None:
        self.contacts = tuple(contacts)
        if not self.contacts or not all(isinstance(c, SoftFingerContact) for c in self.contacts):
            raise ConfigError("ZMPMonitor needs one or more SoftFingerContact constraints")
        if not (np.isfinite(min_normal_force) and min_normal_force >= 0.0):
            raise ConfigError(f"min_normal_force must be finite and ≥ 0, got {min_normal_force}")
        self.height = float(height)
        self.min_normal_force = float(min_normal_force)
        self.name = name
        self._reset()

    def _reset(self) -> None:
        self._times: list[float] = []
        self._zmp: list[np.ndarray] = []
        self._margin: list[float] = []
        self._supports: list[int] = []

    def init(self, world: World, timeline: np.ndarray) -> None:
        self._world = world
        self._reset()

    def record(self, t: float) -> None:
        """Measure now (the contacts' last forces) and keep it at time ``t`` [s]."""
        measure = measured_zmp(self.contacts, self.height, self.min_normal_force)
        self._times.append(float(t))
        if measure is None:
            self._zmp.append(np.full(2, np.nan))
            self._margin.append(-np.inf)
            self._supports.append(0)
            return
        zmp, polygon = measure
        self._zmp.append(zmp)
        self._margin.append(float(polygon.signed_distance(zmp)))
        loaded = sum(c.normal_force > self.min_normal_force for c in self.contacts)
        self._supports.append(int(loaded))

    def update(self, dt: float) -> None:
        self.record(self._world.t)

    def finish(self) -> None:
        """Nothing to close: the arrays are read from the properties."""

    @property
    def times(self) -> np.ndarray:
        return np.asarray(self._times)

    @property
    def zmp(self) -> np.ndarray:
        return np.asarray(self._zmp).reshape(-1, 2)

    @property
    def margin(self) -> np.ndarray:
        return np.asarray(self._margin)

    @property
    def supports(self) -> np.ndarray:
        return np.asarray(self._supports, dtype=int)
