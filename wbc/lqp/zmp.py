"""The ZMP the controller plans: from the contact forces of its last solution.

The forces of the closed point contacts in :attr:`LQPController.solution`, applied
at their frames' positions in the model's current state, give the planned ZMP on
the floor plane and the support polygon of the closed contacts (§2.3.4.2).
"""

from __future__ import annotations

import numpy as np

from wbc.exceptions import ConfigError
from wbc.lqp.contacts import PointContact
from wbc.lqp.controller import LQPController
from wbc.model.support import SupportPolygon, zmp_from_point_forces


def _closed_point_contacts(controller: LQPController) -> list[PointContact]:
    return [c for c in controller.contacts.values() if isinstance(c, PointContact) and c.closed]


def planned_zmp(controller: LQPController, height: float = 0.0) -> np.ndarray:
    """ZMP [m] (2,) of the point-contact forces of the controller's last solution.

    The contact points are read from ``controller.model`` as last updated (the
    controller's own update, unless the model was updated since).

    Raises:
        ConfigError: before a successful step (no solution forces).
        NoSupportError: if the planned forces do not push on the floor.
    """
    solution = controller.solution
    if solution is None or not solution.success:
        raise ConfigError(f"controller {controller.name!r} has no solved contact forces yet")
    contacts = [c for c in _closed_point_contacts(controller) if c.name in solution.wrenches]
    if not contacts:
        raise ConfigError(f"controller {controller.name!r} has no closed point contact")
    model = controller.model
    points = np.array([model.frame_position(c.frame) for c in contacts])
    forces = np.array([solution.wrenches[c.name] for c in contacts])
    return zmp_from_point_forces(points, forces, height)


def planned_support_polygon(controller: LQPController) -> SupportPolygon:
    """Convex hull of the controller's closed point contacts, at the model's last update."""
    contacts = _closed_point_contacts(controller)
    if not contacts:
        raise ConfigError(f"controller {controller.name!r} has no closed point contact")
    model = controller.model
    return SupportPolygon.from_points(np.array([model.frame_position(c.frame) for c in contacts]))
