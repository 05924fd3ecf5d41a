"""§3.1.2 and B.2.3: the walk reaches its goal without falling, sliding or losing its ZMP."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from wbc.scenarios.metric_sets import register
from wbc.tasks.walking_pattern import mean_heading, yaw_of

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment


@register
class WalkingMetrics:
    """§3.1.2 and B.2.3: the walk reaches its goal without falling, sliding or losing its ZMP.

    Per step: the root's drop, the slide of each sole while it stands, each swing's apex,
    the largest |τ|/τ_max of the QP's own torque (before clipping), the chest's pitch about
    the heading (relative to the start), and the largest torque jump at contact switches
    and elsewhere.
    """

    name = "walking"
    names = ("goal_error", "heading_error", "pelvis_drop", "stance_slide", "apexes",
             "apex_error", "footsteps", "qp_torque_ratio", "pitch_rms", "pitch_range",
             "switch_torque_jump", "other_torque_jump", "walk_start", "walk_goal")
    upper_body = "chest"

    def __init__(self, run: Experiment) -> None:
        self.walking = run.walking
        model = run.model
        self.root_z0 = float(run.q0[2])
        self.chest0 = model.frame_placement(self.upper_body).rotation.copy()
        poses = self.walking.sole_poses()
        self.start = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
        self.start_heading = mean_heading(poses.values())
        self.stance_origin: dict[str, np.ndarray] = {}
        self.apex = dict.fromkeys(self.walking.soles, 0.0)
        self.apexes: list[float] = []
        self.pelvis_drop = self.stance_slide = self.qp_torque_ratio = 0.0
        self.switch_jump = self.other_jump = 0.0
        self.pitches: list[float] = []
        self.previous_torque: np.ndarray | None = None

    def update(self, run: Experiment) -> None:
        walking, model = self.walking, run.model
        self.pelvis_drop = max(self.pelvis_drop, self.root_z0 - float(run.world.q[2]))
        for foot, sole in walking.soles.items():
            position = model.frame_position(sole)
            if walking.on_ground[foot]:
                origin = self.stance_origin.setdefault(foot, position[:2].copy())
                self.stance_slide = max(self.stance_slide, float(np.linalg.norm(position[:2] - origin)))
                if self.apex[foot] > 0.0:
                    self.apexes.append(self.apex[foot])
                    self.apex[foot] = 0.0
            else:
                self.stance_origin.pop(foot, None)
                self.apex[foot] = max(self.apex[foot], float(position[2]))
        solution = run.controller.solution
        if solution.success:
            raw = (run.controller.layout.split(solution.qp.x)[2]
                   if run.controller.formalism.name == "full" else solution.torque)
            self.qp_torque_ratio = max(self.qp_torque_ratio, float(np.max(np.abs(raw) / model.tau_max)))
        if self.previous_torque is not None:
            jump = float(np.max(np.abs(solution.torque - self.previous_torque)))
            if walking.events and abs(walking.events[-1].time - solution.t) < 1e-9:
                self.switch_jump = max(self.switch_jump, jump)
            else:
                self.other_jump = max(self.other_jump, jump)
        self.previous_torque = solution.torque.copy()
        tilt = model.frame_placement(self.upper_body).rotation @ self.chest0.T @ np.array([0.0, 0.0, 1.0])
        heading = mean_heading(walking.sole_poses().values())
        forward = tilt[0] * math.cos(heading) + tilt[1] * math.sin(heading)
        self.pitches.append(math.atan2(forward, tilt[2]))

    def result(self, run: Experiment) -> dict:
        walking = self.walking
        poses = walking.sole_poses()
        final = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
        goal, heading = run.walk_goal if run.walk_goal is not None else (final, mean_heading(poses.values()))
        height = walking.pattern.parameters.height if walking.pattern else walking.parameters.height
        pitch = np.array(self.pitches) if self.pitches else np.zeros(1)
        return {
            "goal_error": float(np.linalg.norm(final - goal)),
            "heading_error": max(abs(math.remainder(yaw_of(p.rotation) - heading, 2 * math.pi))
                                 for p in poses.values()),
            "pelvis_drop": self.pelvis_drop,
            "stance_slide": self.stance_slide,
            "apexes": self.apexes,
            "apex_error": max((abs(a - height) for a in self.apexes), default=float("nan")),
            "footsteps": len(walking.pattern.footsteps) if walking.pattern else 0,
            "qp_torque_ratio": self.qp_torque_ratio,
            "pitch_rms": float(np.sqrt(np.mean((pitch - pitch.mean()) ** 2))),
            "pitch_range": float(np.ptp(pitch)),
            "switch_torque_jump": self.switch_jump,
            "other_torque_jump": self.other_jump,
            "walk_start": [*self.start.tolist(), self.start_heading],
            "walk_goal": [*np.asarray(goal).tolist(), float(heading)],
        }
