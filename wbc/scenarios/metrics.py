"""The figures an experiment reports in ``metrics.json``.

``base`` figures are measured in every run (QP failures, control-step times, the
largest per-step torque jump and when it occurs, torque ratio, root drop, ZMP margin);
the sets ``standing`` (appendix B.2.1), ``swinging`` (B.2.2) and ``walking`` (§3.1.2,
B.2.3) add the acceptance figures of those experiments. A set measures after every
step (:meth:`MetricSet.update`) and summarises at the end (:meth:`MetricSet.result`).
Lengths [m], angles [rad], forces [N], torques [N·m], times [s].
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Protocol

import numpy as np

from wbc.tasks import ZMPPreviewTask
from wbc.tasks.walking_pattern import yaw_of

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment

#: ZMP margin counted as inside the support polygon [m] (the contact points are the
#: polygon's corners; a ZMP on an edge measures a few µm out).
ZMP_SLACK = 5e-3

METRIC_NAMES: dict[str, tuple[str, ...]] = {
    "base": ("steps", "duration", "wall_time", "real_time_factor", "qp_failures",
             "first_failure_time", "control_step_mean", "control_step_median", "control_step_p99",
             "solve_time_median", "max_torque_jump", "max_torque_jump_time",
             "max_torque_jump_joint", "torque_ratio", "root_drop", "root_rise", "final_com",
             "final_com_margin", "zmp_inside", "zmp_worst_margin", "events"),
    "standing": ("pelvis_displacement", "com_displacement", "weight_error", "foot_slide"),
    "swinging": ("zmp_rms_x", "zmp_rms_y", "zmp_max_x", "zmp_max_y", "com_swing",
                 "lipm_com_swing", "com_height"),
    "walking": ("goal_error", "heading_error", "pelvis_drop", "stance_slide", "apexes",
                "apex_error", "footsteps", "qp_torque_ratio", "pitch_rms", "pitch_range",
                "switch_torque_jump", "other_torque_jump", "walk_start", "walk_goal"),
}


class MetricSet(Protocol):
    name: str

    def update(self, run: Experiment) -> None: ...

    def result(self, run: Experiment) -> dict: ...


def _percentile(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


class BaseMetrics:
    """Figures of every run (module docstring)."""

    name = "base"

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


class StandingMetrics:
    """Appendix B.2.1: the robot stands still on its eight foot points."""

    name = "standing"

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


class SwingingMetrics:
    """Appendix B.2.2: the measured ZMP follows a preview task's reference after 1 s."""

    name = "swinging"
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


def _mean_heading(poses) -> float:
    yaws = [yaw_of(pose.rotation) for pose in poses]
    return math.atan2(sum(map(math.sin, yaws)), sum(map(math.cos, yaws)))


class WalkingMetrics:
    """§3.1.2 and B.2.3: the walk reaches its goal without falling, sliding or losing its ZMP.

    Per step: the root's drop, the slide of each sole while it stands, each swing's apex,
    the largest |τ|/τ_max of the QP's own torque (before clipping), the chest's pitch about
    the heading (relative to the start), and the largest torque jump at contact switches
    and elsewhere.
    """

    name = "walking"
    upper_body = "chest"

    def __init__(self, run: Experiment) -> None:
        self.walking = run.walking
        model = run.model
        self.root_z0 = float(run.q0[2])
        self.chest0 = model.frame_placement(self.upper_body).rotation.copy()
        poses = self.walking.sole_poses()
        self.start = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
        self.start_heading = _mean_heading(poses.values())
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
        heading = _mean_heading(walking.sole_poses().values())
        forward = tilt[0] * math.cos(heading) + tilt[1] * math.sin(heading)
        self.pitches.append(math.atan2(forward, tilt[2]))

    def result(self, run: Experiment) -> dict:
        walking = self.walking
        poses = walking.sole_poses()
        final = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
        goal, heading = run.walk_goal if run.walk_goal is not None else (final, _mean_heading(poses.values()))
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


METRIC_SETS = {"standing": StandingMetrics, "swinging": SwingingMetrics, "walking": WalkingMetrics}


def check_expectations(metrics: dict, expect: dict) -> dict[str, dict]:
    """{metric: {value, min, max, passed}} of the config's ``expect`` bounds."""
    verdict = {}
    for name, bound in expect.items():
        value = metrics.get(name)
        numeric = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
        passed = numeric and (bound.min is None or value >= bound.min) and (
            bound.max is None or value <= bound.max)
        verdict[name] = {"value": value, "min": bound.min, "max": bound.max, "passed": bool(passed)}
    return verdict
