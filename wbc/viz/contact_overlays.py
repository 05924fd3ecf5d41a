"""The simulator's contacts: their points coloured by activity, their forces as arrows.

Every constraint of ``/constraints`` that records a ``point`` (T, 3) is a contact; its
``active`` (T,) says whether it acted in the step, its ``force`` (T, 3) is the world force
it applied to the robot's side [N] (row i: during the step that ended at row i).
"""

from __future__ import annotations

import numpy as np
import viser

from wbc.viz.geometry import force_arrow_segments
from wbc.viz.overlay import ACTIVE_GREEN, FORCE_ORANGE, INACTIVE_GREY, Overlay

#: Default arrow length per unit of force [m/N]: 0.2 m for the 40 N a foot corner of the
#: standing iCub carries (an eighth of its 33 kg weight), clear of the foot and the shin.
METRES_PER_NEWTON = 0.005


def contact_names(source, quantity: str) -> tuple[str, ...]:
    """Constraints of ``source`` recording ``point`` and ``quantity``, sorted."""
    series = source.series
    return tuple(
        name for name in source.children("constraints")
        if f"constraints/{name}/point" in series and f"constraints/{name}/{quantity}" in series
    )


def rows_at(series: list[np.ndarray], row: int) -> np.ndarray:
    """Row ``row`` of each array, stacked (k, ...); the arrays may still be filling (live run)."""
    return np.array([values[row] for values in series])


class ContactPointsOverlay(Overlay):
    """Contact points, green while active, grey otherwise."""

    key, label, needs = "contacts", "contact points", ("constraints",)

    def _build(self, server: viser.ViserServer) -> None:
        names = contact_names(self.source, "active")
        self.missing = () if names else ("constraints/<contact>/point",)
        if not names:
            return
        series = self.source.series
        self._points = [series[f"constraints/{n}/point"] for n in names]
        self._active = [series[f"constraints/{n}/active"] for n in names]
        self.cloud = server.scene.add_point_cloud(
            self.node("points"), rows_at(self._points, 0), np.array(INACTIVE_GREY, np.uint8),
            point_size=0.02, point_shape="circle", precision="float32", point_shading="flat",
        )
        self._colors = np.empty((len(names), 3), dtype=np.uint8)

    def _show(self, row: int) -> None:
        active = rows_at(self._active, row).astype(bool)
        self._colors[:] = np.where(active[:, None], ACTIVE_GREEN, INACTIVE_GREY)
        self.cloud.points = rows_at(self._points, row)
        self.cloud.colors = self._colors


class ContactForcesOverlay(Overlay):
    """An arrow per contact along its force, ``metres_per_newton`` long per newton."""

    key, label, needs = "forces", "contact forces", ("constraints",)

    def _build(self, server: viser.ViserServer) -> None:
        names = contact_names(self.source, "force")
        self.missing = () if names else ("constraints/<contact>/force",)
        if not names:
            return
        series = self.source.series
        self.metres_per_newton = METRES_PER_NEWTON
        self._points = [series[f"constraints/{n}/point"] for n in names]
        self._forces = [series[f"constraints/{n}/force"] for n in names]
        self.arrows = server.scene.add_arrows(
            self.node("arrows"), np.zeros((1, 2, 3)), np.array(FORCE_ORANGE, np.uint8),
            shaft_radius=0.006, head_radius=0.014, head_length=0.03, visible=False,
        )

    def _show(self, row: int) -> None:
        segments, _ = force_arrow_segments(
            rows_at(self._points, row), rows_at(self._forces, row), self.metres_per_newton
        )
        if segments.shape[0] == 0:
            self.arrows.visible = False
            return
        self.arrows.points = segments
        self.arrows.visible = True
