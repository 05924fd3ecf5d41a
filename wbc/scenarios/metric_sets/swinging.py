"""Appendix B.2.2: the measured ZMP follows a preview task's reference."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from wbc.scenarios.metric_sets import register
from wbc.tasks import ZMPPreviewTask

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment


@register
class SwingingMetrics:
    """Appendix B.2.2: the measured ZMP follows a preview task's reference after 1 s."""

    name = "swinging"
    names = ("zmp_rms_x", "zmp_rms_y", "zmp_max_x", "zmp_max_y", "com_swing", "lipm_com_swing",
             "com_height")
    settle = 1.0

    def __init__(self, run: Experiment) -> None:
        tasks = [t for t in run.controller.tasks.values() if isinstance(t, ZMPPreviewTask)]
        self.task = tasks[0] if tasks else None
        self.errors: list[np.ndarray] = []
        self.lateral: list[float] = []
        self.com_height = float(run.model.com()[2])

    def update(self, run: Experiment) -> None:
        t = run.world.t
        if self.task is None or t <= self.settle or run.measurements.support is None:
            return
        reference = self.task.reference.window(t - run.config.dt, 1, run.config.dt)[0]  # at t
        self.errors.append(run.measurements.zmp[:2] - reference)
        self.lateral.append(float(run.measurements.com[1]))

    def result(self, run: Experiment) -> dict:
        errors = np.array(self.errors).reshape(-1, 2)
        rms = np.sqrt(np.mean(errors**2, axis=0)) if len(errors) else np.full(2, np.inf)
        peak = np.abs(errors).max(axis=0) if len(errors) else np.full(2, np.inf)
        reference = getattr(self.task, "reference", None)
        amplitude, period = getattr(reference, "amplitude", 0.0), getattr(reference, "period", 1.0)
        g = float(np.linalg.norm(run.model.model.gravity.linear))
        return {
            "zmp_rms_x": float(rms[0]), "zmp_rms_y": float(rms[1]),
            "zmp_max_x": float(peak[0]), "zmp_max_y": float(peak[1]),
            "com_swing": float(np.ptp(self.lateral) / 2) if self.lateral else 0.0,
            "lipm_com_swing": float(amplitude / (1 + (2 * np.pi / period) ** 2 * self.com_height / g)),
            "com_height": self.com_height,
        }
