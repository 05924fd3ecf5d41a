"""Base of the scene overlays: what each needs from the log, a toggle, drawing a row."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
import viser

from wbc.viz.log_source import LogSource

#: Colours [0-255] shared by the overlays.
ACTIVE_GREEN = (40, 180, 90)
INACTIVE_GREY = (150, 150, 150)
FORCE_ORANGE = (240, 110, 20)
COM_BLUE = (30, 90, 220)
ZMP_RED = (220, 30, 40)
GOAL_MAGENTA = (200, 40, 200)
LEFT_BLUE = (40, 120, 230)
RIGHT_RED = (230, 60, 60)


def finite_row(array: np.ndarray, row: int) -> np.ndarray | None:
    """Row ``row`` of ``array`` if it holds no NaN, else None (nothing to draw)."""
    value = array[row]
    return value if np.all(np.isfinite(value)) else None


class Overlay(ABC):
    """Something drawn over the robot from some datasets of the log.

    A subclass names its ``key`` (scene node ``/overlays/<key>``), its GUI ``label``
    and the datasets or groups it ``needs``; it is built only when the log has all of
    them (``available``), otherwise ``missing`` lists the absent ones; ``notes`` says
    what it could only partly draw. Its root node's
    visibility is the user's toggle; :meth:`show` draws a row when visible.
    """

    key: ClassVar[str]
    label: ClassVar[str]
    needs: ClassVar[tuple[str, ...]]

    def __init__(self, server: viser.ViserServer, source: LogSource) -> None:
        self.source = source
        self.missing: tuple[str, ...] = tuple(path for path in self.needs if not source.has(path))
        #: What the overlay could only partly draw, for the GUI.
        self.notes: list[str] = []
        self.root = server.scene.add_frame(f"/overlays/{self.key}", show_axes=False)
        if self.available:
            self._build(server)

    @property
    def available(self) -> bool:
        return not self.missing

    @property
    def visible(self) -> bool:
        return self.root.visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self.root.visible = bool(value)

    def show(self, row: int) -> None:
        """Draw row ``row`` of the log (nothing when unavailable or hidden)."""
        if self.available and self.root.visible:
            self._show(row)

    def node(self, name: str) -> str:
        """Scene node name of a child ``name`` of this overlay."""
        return f"/overlays/{self.key}/{name}"

    @abstractmethod
    def _build(self, server: viser.ViserServer) -> None:
        """Add the overlay's scene nodes (called once, when available)."""

    @abstractmethod
    def _show(self, row: int) -> None:
        """Update the scene nodes for row ``row``."""
