"""§3.1.1 and §3.4.2: the robot stands up from a seat it then leaves.

The seat contacts are the simulator's contacts against an environment object (not the
floor); the release is the first step after which all of them are disabled. The
standing height is the root height [m] of the ``standing_posture`` task's joint angles
with the ``robot.on_floor`` frames on the floor, the robot upright: with the legs of
the bundled ``standing`` experiment, its initial root height.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from wbc.config import JointTaskConfig
from wbc.exceptions import ConfigError
from wbc.model.shapes import model_shape_distance
from wbc.scenarios.metric_sets import register

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment

#: Name of the joint task whose target is the standing posture.
STANDING_POSTURE = "standing_posture"
#: Distance of the root to the standing height counted as standing [m] (§3.1.1 criterion).
STANDING_TOLERANCE = 0.02


def standing_height(run: Experiment) -> float:
    """Root height [m] of the standing posture, upright, ``on_floor`` frames on the floor.

    Computed on a data object of its own: the run's model cache is left at the state.
    """
    config = run.config
    task = next((t for t in config.tasks if t.name == STANDING_POSTURE), None)
    if not isinstance(task, JointTaskConfig):
        raise ConfigError(f"metric set 'standup' needs a joint task named {STANDING_POSTURE!r}")
    if not config.robot.on_floor or not run.model.has_free_flyer:
        raise ConfigError("metric set 'standup' needs a floating robot with robot.on_floor frames")
    model = run.model
    q = model.configuration(joints={**run.posture, **task.target}, root=pin.SE3.Identity())
    data = model.model.createData()
    pin.framesForwardKinematics(model.model, data, q)
    feet = np.mean([data.oMf[model.frame_id(f)].translation[2] for f in config.robot.on_floor])
    floor = config.environment.floor.height if config.environment.floor is not None else 0.0
    return float(floor - feet)


@register
class StandUpMetrics:
    """Sitting to standing (module docstring).

    ``standing_height`` [m]; ``pelvis_height_error``: |final root height − standing height|;
    ``time_to_stand``: the time from which the root stays within :data:`STANDING_TOLERANCE`
    of the standing height to the end (NaN if it does not); ``release_time``: start of the
    first step without seat contacts; ``seat_force_at_release``: Σ normal force [N] the
    seat bore in the step before; ``seat_force_after_release``: the largest Σ after it;
    ``seat_clearance``: the smallest signed distance of the seat contacts' points to the
    seat after the release [m] (negative: the buttocks sank into the opened seat).
    """

    name = "standup"
    names = ("standing_height", "pelvis_height", "pelvis_height_error", "time_to_stand",
             "release_time", "seat_force_at_release", "seat_force_after_release",
             "seat_clearance")

    def __init__(self, run: Experiment) -> None:
        floor_groups = [g for g in run.config.simulation.contacts if g.against == "floor"]
        floor_names = {n for g in floor_groups for n in g.contact_names()}
        self.seat = [c for name, c in run.scene.contacts.items() if name not in floor_names]
        if not self.seat:
            raise ConfigError("metric set 'standup' needs simulator contacts against a seat")
        self.height = standing_height(run)
        self.stand_time: float | None = None
        self.release_time = math.nan
        self.force_before = math.nan
        self.force_after = 0.0
        self.clearance = math.inf

    def _seat_force(self) -> float:
        return float(sum(contact.normal_force for contact in self.seat))

    def update(self, run: Experiment) -> None:
        t = run.world.t
        released = not any(contact.is_enabled() for contact in self.seat)
        if not released:
            self.force_before = self._seat_force()
        else:
            if math.isnan(self.release_time):
                self.release_time = float(run.controller.solution.t)
            self.force_after = max(self.force_after, self._seat_force())
            for contact in self.seat:
                point, seat = contact.shapes
                self.clearance = min(self.clearance,
                                     model_shape_distance(run.model, point, seat).distance)
        if abs(float(run.world.q[2]) - self.height) < STANDING_TOLERANCE:
            if self.stand_time is None:
                self.stand_time = float(t)
        else:
            self.stand_time = None

    def result(self, run: Experiment) -> dict:
        pelvis = float(run.world.q[2])
        released = not math.isnan(self.release_time)
        return {
            "standing_height": self.height,
            "pelvis_height": pelvis,
            "pelvis_height_error": abs(pelvis - self.height),
            "time_to_stand": self.stand_time if self.stand_time is not None else math.nan,
            "release_time": self.release_time,
            "seat_force_at_release": self.force_before if released else math.nan,
            "seat_force_after_release": self.force_after if released else math.nan,
            "seat_clearance": self.clearance if released else math.nan,
        }
