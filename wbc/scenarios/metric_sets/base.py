"""Figures of every run: QP failures, step times, torque jumps, root drop, ZMP margin."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from wbc.scenarios.metric_sets import register

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment

#: ZMP margin counted as inside the support polygon [m] (the contact points are the
#: polygon's corners; a ZMP on an edge measures a few µm out).
ZMP_SLACK = 5e-3


def _percentile(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


@register
class BaseMetrics:
    """Figures of every run (module docstring)."""

    name = "base"
    names = ("steps", "duration", "wall_time", "real_time_factor", "qp_failures",
             "first_failure_time", "control_step_mean", "control_step_median",
             "control_step_p99", "solve_time_median", "max_torque_jump",
             "max_torque_jump_time", "max_torque_jump_joint", "torque_ratio", "root_drop",
             "root_rise", "final_com", "final_com_margin", "zmp_inside", "zmp_worst_margin",
             "events")

    def __init__(self, run: Experiment) -> None:
        self.q0 = run.q0.copy()
        self.step_times: list[float] = []
        self.solve_times: list[float] = []
        self.previous_torque: np.ndarray | None = None
        self.max_jump, self.max_jump_time, self.max_jump_joint = 0.0, float("nan"), ""
        self.torque_ratio = 0.0
        self.root_drop = self.root_rise = 0.0
        self.first_failure = float("nan")
        self.inside: list[bool] = []
        self.worst_margin = math.inf

    def update(self, run: Experiment) -> None:
        solution, model, q = run.controller.solution, run.model, run.world.q
        self.step_times.append(solution.step_time)
        self.solve_times.append(solution.solve_time)
        torque = solution.torque
        if self.previous_torque is not None:
            jumps = np.abs(torque - self.previous_torque)
            index = int(np.argmax(jumps))
            if jumps[index] > self.max_jump:
                self.max_jump, self.max_jump_time = float(jumps[index]), float(solution.t)
                self.max_jump_joint = model.actuated_joint_names[index]
        self.previous_torque = torque.copy()
        self.torque_ratio = max(self.torque_ratio, float(np.max(np.abs(torque) / model.tau_max)))
        if model.has_free_flyer:
            self.root_drop = max(self.root_drop, float(self.q0[2] - q[2]))
            self.root_rise = max(self.root_rise, float(q[2] - self.q0[2]))
        if not solution.success and math.isnan(self.first_failure):
            self.first_failure = float(solution.t)
        measurements = run.measurements
        if measurements.support is not None:
            margin = measurements.zmp_margin()
            self.inside.append(margin >= -ZMP_SLACK)
            self.worst_margin = min(self.worst_margin, margin)

    def result(self, run: Experiment) -> dict:
        measurements = run.measurements
        margin = (float(measurements.support.signed_distance(measurements.com[:2]))
                  if measurements.support is not None else float("nan"))
        return {
            "steps": len(self.step_times),
            "duration": len(self.step_times) * run.config.dt,
            "wall_time": run.wall_time,
            "real_time_factor": float(run.world.t / run.wall_time) if run.wall_time else float("nan"),
            "qp_failures": run.controller.failure_count,
            "first_failure_time": self.first_failure,
            "control_step_mean": float(np.mean(self.step_times)) if self.step_times else float("nan"),
            "control_step_median": _percentile(self.step_times, 50),
            "control_step_p99": _percentile(self.step_times, 99),
            "solve_time_median": _percentile(self.solve_times, 50),
            "max_torque_jump": self.max_jump,
            "max_torque_jump_time": self.max_jump_time,
            "max_torque_jump_joint": self.max_jump_joint,
            "torque_ratio": self.torque_ratio,
            "root_drop": self.root_drop,
            "root_rise": self.root_rise,
            "final_com": measurements.com.tolist(),
            "final_com_margin": margin,
            "zmp_inside": float(np.mean(self.inside)) if self.inside else float("nan"),
            "zmp_worst_margin": self.worst_margin if self.inside else float("nan"),
            "events": [e.as_dict() for e in run.events.log],
        }
