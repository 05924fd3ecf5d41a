"""The environment: the floor and the objects of ``/scene/objects`` at their frames' poses."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import trimesh
import viser

from wbc.exceptions import ConfigError
from wbc.viz.geometry import split_pose
from wbc.viz.overlay import Overlay

FLOOR_SIZE = 6.0  # [m]
OBJECT_GREY = (0.6, 0.55, 0.5, 1.0)


class FloorOverlay(Overlay):
    """A grid on the floor plane, at the height of ``/scene/floor`` (z = 0 without it)."""

    key, label, needs = "floor", "floor", ()

    def _build(self, server: viser.ViserServer) -> None:
        server.scene.add_grid(
            self.node("grid"), FLOOR_SIZE, FLOOR_SIZE, cell_size=0.1, section_size=1.0,
            plane_color=(235, 235, 230), plane_opacity=1.0, shadow_opacity=0.2,
            position=(0.0, 0.0, self.source.floor_height - 1e-3),
        )

    def _show(self, row: int) -> None:
        """The floor does not move."""


def object_mesh(name: str, attrs: Mapping[str, Any]) -> trimesh.Trimesh:
    """Mesh of an environment object in its frame from its ``/scene/objects`` attrs.

    ``geometry`` is ``box`` (``size``: full extents [m], centred), ``cylinder``
    (``radius``, ``length`` [m], axis z, centred) or ``sphere`` (``radius`` [m]).
    """
    geometry = attrs.get("geometry")
    try:
        if geometry == "box":
            return trimesh.creation.box(extents=np.asarray(attrs["size"], dtype=float))
        if geometry == "cylinder":
            radius, length = float(attrs["radius"]), float(attrs["length"])
            return trimesh.creation.cylinder(radius=radius, height=length)
        if geometry == "sphere":
            return trimesh.creation.icosphere(subdivisions=3, radius=float(attrs["radius"]))
    except KeyError as exc:
        raise ConfigError(f"scene object {name!r} ({geometry}) has no attribute {exc}") from exc
    raise ConfigError(
        f"scene object {name!r}: geometry must be 'box', 'cylinder' or 'sphere', got {geometry!r}"
    )


class ObjectsOverlay(Overlay):
    """Every object of ``/scene/objects`` drawn at the pose of its ``/frames/<frame>``.

    An object whose frame was not recorded stays at the world origin (and is noted).
    """

    key, label, needs = "objects", "objects", ("scene/objects",)

    def _build(self, server: viser.ViserServer) -> None:
        self._objects: list[tuple[viser.MeshHandle, np.ndarray]] = []
        self.nodes: dict[str, viser.MeshHandle] = {}
        for name in self.source.children("scene/objects"):
            attrs = self.source.group_attrs.get(f"scene/objects/{name}", {})
            rgba = np.asarray(attrs.get("rgba", OBJECT_GREY), dtype=float)
            mesh = object_mesh(name, attrs)
            handle = server.scene.add_mesh_simple(
                self.node(name), mesh.vertices, mesh.faces, color=tuple(rgba[:3]),
                opacity=float(rgba[3]) if rgba[3] < 1.0 else None,
            )
            self.nodes[name] = handle
            frame = attrs.get("frame", name)
            poses = self.source.series.get(f"frames/{frame}")
            if poses is None:
                self.notes.append(f"object {name!r}: no /frames/{frame}, drawn at the origin")
            else:
                self._objects.append((handle, poses))

    def _show(self, row: int) -> None:
        for handle, poses in self._objects:
            handle.position, handle.wxyz = split_pose(poses[row])
