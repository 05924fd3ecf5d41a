"""§3.1.3 and §3.4.1: a box grabbed from a table by closures, lifted, carried and put down.

The box is the config's free object; the table is the object that the box's simulator
contact points rest ``against``; the grasp is the simulator's ball-and-socket closures.
A frame named ``<box>_target`` (on the table, say) is where the box should end up.

Per step, at the state the step reached: the gap of every enabled closure (the
simulator's ball-and-socket violation), the chest's tilt from its initial orientation
and the root's height change; when closures switch on, the gaps they had just before.
At the end: the height of the box's lowest corner above the table's top face, the box's
rise, its distance to its target and its speed.
"""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError
from wbc.model.shapes import Box, shape_pose
from wbc.scenarios.metric_sets import register

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment

#: Signs of a box's eight corners, (8, 3).
CORNER_SIGNS = np.array(list(itertools.product((-1.0, 1.0), repeat=3)))


def box_corners(model, shape: Box) -> np.ndarray:
    """World positions [m] (8, 3) of the corners of ``shape`` at the model's last update."""
    pose = shape_pose(model, shape)
    local = CORNER_SIGNS * np.array(shape.half_extents)
    return local @ pose.rotation.T + pose.translation


def carried_object(run: Experiment) -> tuple[str, str]:
    """(box, table): the config's one free object and the object its contacts rest on."""
    objects = run.config.environment.objects
    free = [obj for obj in objects if obj.joint == "free"]
    if len(free) != 1:
        raise ConfigError(f"the grab metrics need exactly one free object (the box), the "
                          f"config has {[obj.name for obj in free] or 'none'}")
    box = free[0]
    supports = {group.against for group in run.config.simulation.contacts
                if set(group.frames) <= set(box.frames)}
    if len(supports) != 1:
        raise ConfigError(f"the grab metrics need the contact points of {box.name!r} against one "
                          f"object (the table), found {sorted(supports) or 'none'}")
    return box.name, supports.pop()


def tilt(rotation: np.ndarray, initial: np.ndarray) -> float:
    """Angle [rad] between the z axis of a frame now and at the start (world axes)."""
    axis = rotation @ initial.T[:, 2]
    return math.acos(float(np.clip(axis[2], -1.0, 1.0)))


@register
class GrabMetrics:
    """The box is lifted off the table, the closures hold, the robot stays upright."""

    name = "grab"
    names = ("box_lift", "box_rise", "box_target_error", "box_final_speed",
             "closure_violation", "closure_gap_at_grasp", "grasp_time", "chest_tilt",
             "root_height_change")
    upper_body = "chest"

    def __init__(self, run: Experiment) -> None:
        self.box, self.table = carried_object(run)
        for name, shape in ((self.box, run.scene.shapes[self.box]),
                            (self.table, run.scene.shapes[self.table])):
            if not isinstance(shape, Box):
                raise ConfigError(f"the grab metrics need {name!r} to be a box, got a "
                                  f"{type(shape).__name__.lower()}")
        model = run.model
        self.target = f"{self.box}_target"
        self.box_z0 = float(model.frame_position(self.box)[2])
        self.chest0 = model.frame_placement(self.upper_body).rotation.copy()
        self.root_z0 = float(run.q0[2])
        self.closures = run.scene.closures
        self.gaps = self._gaps(run)
        self.was_enabled = {name: c.is_enabled() for name, c in self.closures.items()}
        self.violation = self.gap_at_grasp = 0.0
        self.grasp_time = math.nan
        self.chest_tilt = self.root_change = 0.0

    def _gaps(self, run: Experiment) -> dict[str, float]:
        model = run.model
        return {name: float(np.linalg.norm(model.frame_position(c.frames[1])
                                           - model.frame_position(c.frames[0])))
                for name, c in self.closures.items()}

    def update(self, run: Experiment) -> None:
        gaps = self._gaps(run)
        for name, closure in self.closures.items():
            if not closure.is_enabled():
                continue
            self.violation = max(self.violation, gaps[name])
            if not self.was_enabled[name]:  # switched on at the step that just ran
                self.gap_at_grasp = max(self.gap_at_grasp, self.gaps[name])
                if math.isnan(self.grasp_time):
                    self.grasp_time = float(run.world.t - run.config.dt)
        self.gaps = gaps
        self.was_enabled = {name: c.is_enabled() for name, c in self.closures.items()}
        model = run.model
        self.chest_tilt = max(self.chest_tilt,
                              tilt(model.frame_placement(self.upper_body).rotation, self.chest0))
        if model.has_free_flyer:
            self.root_change = max(self.root_change, abs(float(run.world.q[2]) - self.root_z0))

    def result(self, run: Experiment) -> dict:
        model = run.model
        model.update(run.world.q, run.world.v)
        box, table = run.scene.shapes[self.box], run.scene.shapes[self.table]
        lift = float(box_corners(model, box)[:, 2].min() - box_corners(model, table)[:, 2].max())
        position = model.frame_position(self.box)
        target_error = (float(np.linalg.norm(position - model.frame_position(self.target)))
                        if model.has_frame(self.target) else math.nan)
        speed = float(np.linalg.norm(model.frame_velocity(self.box)[:3]))
        return {
            "box_lift": lift,
            "box_rise": float(position[2] - self.box_z0),
            "box_target_error": target_error,
            "box_final_speed": speed,
            "closure_violation": self.violation,
            "closure_gap_at_grasp": self.gap_at_grasp,
            "grasp_time": self.grasp_time,
            "chest_tilt": self.chest_tilt,
            "root_height_change": self.root_change,
        }
