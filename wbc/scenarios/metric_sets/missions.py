"""Chapter 4: what the decision engine's missions achieved (§4.2): the box, the door, balance."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError
from wbc.scenarios.metric_sets import register

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment


@register
class MissionMetrics:
    """``box_rise``: the box's highest rise above its first height [m]; ``box_final``: its
    final position [m]; ``box_target_error``: its final distance to the carry's target [m]
    (None without a carry); ``com_margin_min``, ``capture_margin_min``: the smallest
    signed distances of the CoM of the robot and its load, and of its capture point, to
    the feet's polygon over the run (percepts dCoMinCH, dCapture) [m]; ``object_angles``:
    each hinged object's final angle [rad]; ``push_angles``: the pushed object's angle at
    the end of each push [rad]; ``steps_made``: corrective steps."""

    name = "mission"
    names = ("box_rise", "box_final", "box_target_error", "com_margin_min",
             "capture_margin_min", "object_angles", "push_angles", "steps_made")

    def __init__(self, run: Experiment) -> None:
        if run.decision is None:
            raise ConfigError("outputs.metrics: 'mission' needs a 'decision' section")
        self.box = run.config.decision.box
        model = run.model
        self.box_start = model.frame_position(self.box).copy() if self.box else None
        self.box_rise = 0.0
        self.margins = [math.inf, math.inf]
        self.hinges = {obj.name: model.q_slice(f"{obj.name}_joint").start
                       for obj in run.config.environment.objects if obj.joint == "revolute"}
        self.pushes = [a for a in run.decision.actions.values() if a.kind == "push"]
        self.pushed = {}  # push action: the hinged object of its handle
        for action in self.pushes:
            owner = [obj.name for obj in run.config.environment.objects
                     if action.handle in obj.frames and obj.name in self.hinges]
            if owner:
                self.pushed[action.name] = owner[0]
        self.push_angles: list[float] = []
        self._counts = {name: 0 for name in self.pushed}

    def update(self, run: Experiment) -> None:
        percepts = run.decision.percepts
        if self.box:
            self.box_rise = max(self.box_rise, float(percepts["boxHeight"]))
        self.margins = [min(self.margins[0], float(percepts["dCoMinCH"])),
                        min(self.margins[1], float(percepts["dCapture"]))]
        q = run.world.q
        for action in self.pushes:
            if action.name in self.pushed and action.pushes > self._counts[action.name]:
                self._counts[action.name] = action.pushes
                self.push_angles.append(float(q[self.hinges[self.pushed[action.name]]]))

    def result(self, run: Experiment) -> dict:
        model, q = run.model, run.world.q
        model.update(q, run.world.v)
        final = model.frame_position(self.box) if self.box else None
        carries = [a for a in run.decision.actions.values() if a.kind == "carry"]
        error = None
        if final is not None and carries and carries[0].target is not None:
            error = float(np.linalg.norm(final - carries[0].target))
        steps = sum(a.completed for a in run.decision.actions.values() if a.kind == "make_step")
        return {
            "box_rise": self.box_rise if self.box else None,
            "box_final": final.tolist() if final is not None else None,
            "box_target_error": error,
            "com_margin_min": self.margins[0],
            "capture_margin_min": self.margins[1],
            "object_angles": {name: float(q[index]) for name, index in self.hinges.items()},
            "push_angles": self.push_angles,
            "steps_made": steps,
        }
