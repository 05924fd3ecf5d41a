"""Balance: the CoM and its floor projection, the ZMP, the support polygon's outline."""

from __future__ import annotations

import numpy as np
import trimesh
import viser

from wbc.viz.geometry import polygon_outline_segments
from wbc.viz.overlay import ACTIVE_GREEN, COM_BLUE, ZMP_RED, Overlay, finite_row

MARKER_RADIUS = 0.025  # [m]
DISC_RADIUS = 0.03  # [m]
DISC_THICKNESS = 0.004  # [m]


def floor_disc(
    server: viser.ViserServer, name: str, color: tuple[int, int, int]
) -> viser.MeshHandle:
    """A thin disc (axis z) to mark a point of the floor."""
    disc = trimesh.creation.cylinder(radius=DISC_RADIUS, height=DISC_THICKNESS, sections=32)
    return server.scene.add_mesh_simple(name, disc.vertices, disc.faces, color=color, visible=False)


class ComOverlay(Overlay):
    """The whole-body CoM (``/com``), a line down to the floor and a disc where it meets it."""

    key, label, needs = "com", "CoM", ("com",)

    def _build(self, server: viser.ViserServer) -> None:
        self._com = self.source.series["com"]
        self._height = self.source.floor_height
        self.marker = server.scene.add_icosphere(
            self.node("marker"), radius=MARKER_RADIUS, color=COM_BLUE, visible=False
        )
        self.projection = floor_disc(server, self.node("projection"), COM_BLUE)
        self.line = server.scene.add_line_segments(
            self.node("line"), np.zeros((1, 2, 3)), COM_BLUE, thickness=0.004, visible=False
        )

    def _show(self, row: int) -> None:
        com = finite_row(self._com, row)
        for handle in (self.marker, self.projection, self.line):
            handle.visible = com is not None
        if com is None:
            return
        ground = np.array([com[0], com[1], self._height + DISC_THICKNESS / 2])
        self.marker.position = com
        self.projection.position = ground
        self.line.points = np.array([[com, ground]])


class ZmpOverlay(Overlay):
    """The ZMP of the simulator's contact forces (``/zmp``), hidden when no contact is loaded."""

    key, label, needs = "zmp", "ZMP", ("zmp",)

    def _build(self, server: viser.ViserServer) -> None:
        self._zmp = self.source.series["zmp"]
        self.marker = floor_disc(server, self.node("marker"), ZMP_RED)
        self.marker.scale = (0.7, 0.7, 2.0)  # narrower than the CoM's disc, on top of it

    def _show(self, row: int) -> None:
        zmp = finite_row(self._zmp, row)
        self.marker.visible = zmp is not None
        if zmp is not None:
            self.marker.position = zmp + np.array([0.0, 0.0, DISC_THICKNESS])


class SupportPolygonOverlay(Overlay):
    """The outline of ``/support_polygon`` (NaN-padded vertices) on the floor."""

    key, label, needs = "support_polygon", "support polygon", ("support_polygon",)

    def _build(self, server: viser.ViserServer) -> None:
        self._vertices = self.source.series["support_polygon"]
        self._height = self.source.floor_height + 1e-3
        self.outline = server.scene.add_line_segments(
            self.node("outline"), np.zeros((1, 2, 3)), ACTIVE_GREEN, thickness=0.005, visible=False
        )

    def _show(self, row: int) -> None:
        segments = polygon_outline_segments(self._vertices[row], self._height)
        self.outline.visible = segments.shape[0] > 0
        if segments.shape[0]:
            self.outline.points = segments
