"""What an experiment measures on the world after each step, once, for logs and metrics."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from wbc.model import RobotModel
from wbc.model.support import SupportPolygon
from wbc.sim import SoftFingerContact, World
from wbc.sim.zmp_monitor import measured_zmp


class Measurements:
    """CoM, ZMP of the floor contacts' forces and their support polygon, at the world's state.

    Attributes (after :meth:`update`): ``t`` [s], ``com`` [m] (3,), ``zmp`` [m] (3,)
    (NaN when no floor contact pushes), ``support`` (:class:`SupportPolygon` or None),
    ``normal_forces`` {contact: normal force [N]}.
    """

    def __init__(self, world: World, floor_contacts: Sequence[SoftFingerContact],
                 floor_height: float = 0.0) -> None:
        self.world = world
        self.model: RobotModel = world.model
        self.floor_contacts = tuple(floor_contacts)
        self.floor_height = float(floor_height)
        self.t = 0.0
        self.com = np.zeros(3)
        self.zmp = np.full(3, np.nan)
        self.support: SupportPolygon | None = None

    def update(self) -> None:
        world, model = self.world, self.model
        model.update(world.q, world.v)
        self.t = world.t
        self.com = model.com().copy()
        measure = measured_zmp(self.floor_contacts, self.floor_height) if self.floor_contacts else None
        if measure is None:
            self.zmp = np.full(3, np.nan)
            self.support = None
        else:
            zmp, self.support = measure
            self.zmp = np.array([zmp[0], zmp[1], self.floor_height])

    def support_vertices(self, count: int) -> np.ndarray:
        """The support polygon's vertices (count, 2), NaN-padded."""
        out = np.full((count, 2), np.nan)
        if self.support is not None:
            vertices = self.support.vertices[:count]
            out[: len(vertices)] = vertices
        return out

    def zmp_margin(self) -> float:
        """Signed distance of the ZMP to the support polygon [m] (−inf if nothing supports)."""
        if self.support is None:
            return -np.inf
        return float(self.support.signed_distance(self.zmp[:2]))
