"""What the controller aims at: task goals (frame goals as axes, CoM goals) and footsteps."""

from __future__ import annotations

import json

import numpy as np
import viser

from wbc.viz.geometry import footprint_segments, split_pose
from wbc.viz.overlay import GOAL_MAGENTA, LEFT_BLUE, RIGHT_RED, Overlay, finite_row

GOAL_AXES_LENGTH = 0.08  # [m]
#: Sole outline drawn at each footstep [m]: the iCub's contact rectangle (wbc.model.icub).
FOOT_LENGTH, FOOT_WIDTH = 0.13, 0.054


class TargetsOverlay(Overlay):
    """Goal of every task that has one (``/control/tasks/<task>/goal``), while it is active.

    A goal of 7 columns is a frame goal pose (drawn as small axes), of 3 columns a CoM
    goal position (a wire sphere).
    """

    key, label, needs = "targets", "task targets", ("control/tasks",)

    def _build(self, server: viser.ViserServer) -> None:
        series = self.source.series
        self._goals: list[tuple[viser.SceneNodeHandle, np.ndarray, np.ndarray | None]] = []
        self.goal_nodes: dict[str, viser.SceneNodeHandle] = {}
        for task in self.source.children("control/tasks"):
            goal = series.get(f"control/tasks/{task}/goal")
            if goal is None or goal.ndim != 2 or goal.shape[1] not in (3, 7):
                continue
            if goal.shape[1] == 7:
                handle = server.scene.add_frame(
                    self.node(task), axes_length=GOAL_AXES_LENGTH, axes_radius=0.004, visible=False
                )
            else:
                handle = server.scene.add_icosphere(  # a wire sphere: the CoM marker shows inside
                    self.node(task), radius=0.035, color=GOAL_MAGENTA, subdivisions=2,
                    wireframe=True, visible=False,
                )
            self._goals.append((handle, goal, series.get(f"control/tasks/{task}/active")))
            self.goal_nodes[task] = handle
        if not self._goals:
            self.missing = ("control/tasks/<task>/goal",)

    def _show(self, row: int) -> None:
        for handle, goal, active in self._goals:
            value = finite_row(goal, row)
            shown = value is not None and (active is None or bool(active[row]))
            handle.visible = shown
            if not shown:
                continue
            if value.size == 7:
                handle.position, handle.wxyz = split_pose(value)
            else:
                handle.position = value


class FootstepsOverlay(Overlay):
    """Sole outlines at the planned footsteps (``/walking/footsteps``), left blue, right red.

    Without the dataset's ``feet`` attribute every outline is magenta.
    """

    key, label, needs = "footsteps", "footsteps", ("walking/footsteps",)

    def _build(self, server: viser.ViserServer) -> None:
        footsteps = np.asarray(self.source.series["walking/footsteps"], dtype=float)
        attrs = self.source.group_attrs.get("walking/footsteps", {})
        height = self.source.floor_height + 2e-3
        if "feet" not in attrs:  # which foot is not recorded: one colour for all
            self.notes.append("/walking/footsteps has no 'feet' attribute: left and right alike")
            groups = (("all", range(len(footsteps)), GOAL_MAGENTA),)
        else:
            feet = json.loads(attrs["feet"])
            groups = tuple(
                (side, [i for i, foot in enumerate(feet) if foot == side], color)
                for side, color in (("left", LEFT_BLUE), ("right", RIGHT_RED))
            )
        for side, rows, color in groups:
            if len(rows):
                steps = footsteps[list(rows)]
                segments = footprint_segments(steps, FOOT_LENGTH, FOOT_WIDTH, height)
                server.scene.add_line_segments(self.node(side), segments, color, thickness=0.004)

    def _show(self, row: int) -> None:
        """The plan is drawn once: it does not change during the run."""
