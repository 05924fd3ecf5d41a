"""Contact force task: servo the wrench of a named contact or closure (Eq. 2.29, Cartesian space).

A point contact's force is a world-frame 3-vector at the point; a closure's wrench
has 3 (position closure) or 6 (pose closure) components. ``components`` picks
some of them by index.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError, DimensionError
from wbc.tasks.layout import DecisionLayout
from wbc.tasks.wrench_task import WrenchTask

if TYPE_CHECKING:
    from wbc.model import RobotModel


class ContactForceTask(WrenchTask):
    """Ask contact (or closure) ``contact`` for the wrench ``target`` [N, N·m].

    Args:
        name: task name.
        contact: name of a contact or closure of the controller.
        components: indices of the wrench entries to servo; None for all of them.
        target: goal for those entries (zero if None).
        **options: servo, measurement and the :class:`Task` options (see :class:`WrenchTask`).

    The task is bound to a controller's decision vector on first use; its
    Jacobian J_w is the contact's (rows of ``components``).
    """

    def __init__(
        self,
        name: str,
        contact: str,
        *,
        components: Sequence[int] | None = None,
        target: np.ndarray | None = None,
        **options,
    ) -> None:
        if not isinstance(contact, str) or not contact:
            raise ConfigError(f"task {name!r}: contact must be a contact or closure name")
        self.contact = contact
        self._components = None if components is None else np.array(components, dtype=int)
        if self._components is not None and (
            self._components.size == 0 or len(set(self._components.tolist())) != self._components.size
        ):
            raise ConfigError(f"task {name!r}: components must be distinct indices, got {components}")
        self._size: int | None = None if self._components is None else int(self._components.size)
        super().__init__(name, target=target, **options)
        self._layout: DecisionLayout | None = None

    def bind_layout(self, layout: DecisionLayout) -> None:
        """Check the contact exists in ``layout`` (raises naming the valid ones) and size the task."""
        if self._layout is layout:
            return
        columns = layout.wrench(self.contact)
        width = columns.stop - columns.start
        if self._components is None:
            self._components = np.arange(width)
        elif np.any(self._components < 0) or np.any(self._components >= width):
            raise DimensionError(
                f"task {self.name!r}: contact {self.contact!r} has {width} wrench entries, "
                f"components {self._components.tolist()} are out of range"
            )
        self._size = int(self._components.size)
        self._layout = layout

    @property
    def dimension(self) -> int:
        if self._size is None:
            raise ConfigError(f"task {self.name!r}: dimension is known once bound to a controller")
        return self._size

    def columns(self, layout: DecisionLayout) -> np.ndarray:
        return layout.wrench(self.contact).start + self._components

    def wrench_jacobian(self, model: RobotModel, layout: DecisionLayout) -> np.ndarray:
        return layout.wrench_jacobian(self.contact)[self._components]
