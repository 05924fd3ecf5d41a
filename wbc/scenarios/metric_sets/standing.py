"""Appendix B.2.1: the robot stands still on its eight foot points."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from wbc.scenarios.metric_sets import register

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment


@register
class StandingMetrics:
    """Appendix B.2.1: the robot stands still on its eight foot points."""

    name = "standing"
    names = ("pelvis_displacement", "com_displacement", "weight_error", "foot_slide")

    def __init__(self, run: Experiment) -> None:
        model = run.model
        self.root0 = run.q0[:3].copy()
        self.com0 = model.com().copy()
        self.contacts = run.floor_contacts
        self.frames = [c.shapes[0].frame for c in self.contacts]
        self.points0 = np.array([model.frame_position(f) for f in self.frames])
        self.weight = model.total_mass * float(np.linalg.norm(model.model.gravity.linear))
        self.pelvis = self.com = self.weight_error = self.slide = 0.0

    def update(self, run: Experiment) -> None:
        model = run.model
        self.pelvis = max(self.pelvis, float(np.linalg.norm(run.world.q[:3] - self.root0)))
        self.com = max(self.com, float(np.linalg.norm(run.measurements.com - self.com0)))
        vertical = sum(c.force[2] for c in self.contacts)
        self.weight_error = max(self.weight_error, abs(vertical / self.weight - 1.0))
        points = np.array([model.frame_position(f) for f in self.frames])
        self.slide = max(self.slide, float(np.max(np.linalg.norm((points - self.points0)[:, :2], axis=1))))

    def result(self, run: Experiment) -> dict:
        return {"pelvis_displacement": self.pelvis, "com_displacement": self.com,
                "weight_error": self.weight_error, "foot_slide": self.slide}
