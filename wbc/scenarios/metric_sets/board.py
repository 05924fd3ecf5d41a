"""§3.2: the hands' impedance against a moving board (Figs. 3.10-3.11).

The board is the config's driven object; its contacts are the simulator's contacts
against it; the hands are the frame tasks on the palms. Per step: the total normal force
the board exerts on the hands, the board's joint coordinate and its drive's reference,
and each hand's distance to its goal.

A collision is a one-step impulse in the simulator's rigid contacts (its force is the
momentum exchanged over dt, set by the arm's inertia and the board's speed, not by the
hand stiffness): ``peak_contact_force`` is the largest force the contact bears once that
impulse is filtered out (running median over :attr:`BoardMetrics.median_window` steps),
``impact_force`` the raw largest force.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError
from wbc.model.icub import PALMS
from wbc.scenarios.metric_sets import register
from wbc.tasks import FrameTask

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment


def running_median(values: np.ndarray, window: int) -> np.ndarray:
    """Median of each ``window`` consecutive values centred on each one (edges: shorter windows)."""
    values = np.asarray(values, dtype=float)
    half = window // 2
    padded = np.pad(values, half, mode="edge")
    return np.median(np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1), axis=1)


def first_phase(mask: np.ndarray) -> tuple[int, int] | None:
    """(first, last) index of the first run of True in ``mask``, or None."""
    on = np.flatnonzero(mask)
    if on.size == 0:
        return None
    gaps = np.flatnonzero(np.diff(on) > 1)
    return int(on[0]), int(on[gaps[0]] if gaps.size else on[-1])


def hand_tasks(run: Experiment, frames: tuple[str, ...] = PALMS) -> dict[str, FrameTask]:
    """{task name: task} of the frame tasks on ``frames`` (the palms)."""
    tasks = {name: task for name, task in run.controller.tasks.items()
             if isinstance(task, FrameTask) and task.frame in frames}
    if not tasks:
        raise ConfigError(f"the hand metrics need frame tasks on {list(frames)}; the tasks are "
                          f"{sorted(run.controller.tasks)}")
    return tasks


def hand_errors(run: Experiment, tasks: dict[str, FrameTask]) -> list[float]:
    """Distance [m] of each hand task's frame to its goal position (model at the world's state)."""
    model, t = run.model, run.world.t
    return [float(np.linalg.norm(model.frame_position(task.frame)
                                 - task.goal(model, t).position.translation))
            for task in tasks.values()]


def driven_object(run: Experiment) -> str:
    """Name of the first environment object with a drive."""
    if not run.scene.drives:
        raise ConfigError("the board metrics need an environment object with a 'drive'")
    return next(iter(run.scene.drives))


@register
class BoardMetrics:
    """§3.2 (module docstring). Forces [N], lengths [m], times [s].

    ``contact_start``/``contact_end``: the first contact phase (total normal force above
    :attr:`contact_threshold`); ``hand_return_time``: from its end until every hand stays
    within :attr:`return_tolerance` of its goal (NaN if none does before the run ends or
    the next contact); ``board_tracking_error``/``_rms``: largest and RMS |board − reference|
    over the run, ``board_contact_tracking_error`` the largest during the first contact phase,
    ``board_peak`` the board's highest joint coordinate; ``hand_error_at_board_low``: the
    hands' largest error when the board is lowest (farthest from them).
    """

    name = "board"
    names = ("peak_contact_force", "impact_force", "contact_impulse", "contact_start",
             "contact_end", "contact_steps", "board_tracking_error", "board_tracking_rms",
             "board_contact_tracking_error", "board_peak", "hand_peak_error", "hand_return_time",
             "hand_error_at_board_low", "final_hand_error")
    contact_threshold = 1e-3
    return_tolerance = 2e-3
    median_window = 5

    def __init__(self, run: Experiment) -> None:
        self.board = driven_object(run)
        self.drive = run.scene.drives[self.board]
        self.joint = run.model.q_slice(self.drive.joint_names[0]).start
        groups = [g for g in run.config.simulation.contacts if g.against == self.board]
        self.contacts = [run.scene.contacts[n] for g in groups for n in g.contact_names()]
        if not self.contacts:
            raise ConfigError(f"the board metrics need simulator contacts against {self.board!r}")
        self.tasks = hand_tasks(run)
        self.times: list[float] = []
        self.forces: list[float] = []
        self.tracking: list[float] = []
        self.positions: list[float] = []
        self.errors: list[list[float]] = []

    def update(self, run: Experiment) -> None:
        t = run.world.t
        self.times.append(t)
        self.forces.append(sum(max(c.normal_force, 0.0) for c in self.contacts))
        position = float(run.world.q[self.joint])
        self.positions.append(position)
        self.tracking.append(position - self.drive.goal(t)[0])
        self.errors.append(hand_errors(run, self.tasks))

    def result(self, run: Experiment) -> dict:
        times, forces = np.array(self.times), np.array(self.forces)
        errors = np.array(self.errors).reshape(len(times), len(self.tasks)).max(axis=1)
        tracking = np.abs(np.array(self.tracking))
        phase = first_phase(forces > self.contact_threshold)
        nan = float("nan")
        start = end = return_time = contact_tracking = nan
        if phase is not None:
            start, end = float(times[phase[0]]), float(times[phase[1]])
            return_time = self._return_time(times, forces, errors, phase[1])
            contact_tracking = float(tracking[phase[0]:phase[1] + 1].max())
        dt = run.config.dt
        return {
            "peak_contact_force": (float(running_median(forces, self.median_window).max())
                                   if forces.size else nan),
            "impact_force": float(forces.max()) if forces.size else nan,
            "contact_impulse": float(forces.sum() * dt),
            "contact_start": start,
            "contact_end": end,
            "contact_steps": int(np.count_nonzero(forces > self.contact_threshold)),
            "board_tracking_error": float(tracking.max()) if tracking.size else nan,
            "board_tracking_rms": float(np.sqrt(np.mean(tracking**2))) if tracking.size else nan,
            "board_contact_tracking_error": contact_tracking,
            "board_peak": float(max(self.positions)) if self.positions else nan,
            "hand_peak_error": float(errors.max()) if errors.size else nan,
            "hand_return_time": return_time,
            "hand_error_at_board_low": (float(errors[int(np.argmin(self.positions))])
                                        if errors.size else nan),
            "final_hand_error": float(errors[-1]) if errors.size else nan,
        }

    def _return_time(self, times, forces, errors, end: int) -> float:
        """Time [s] from the step ``end`` until the hands stay within tolerance (NaN if never)."""
        later = np.flatnonzero(forces[end + 1:] > self.contact_threshold)
        stop = end + 1 + int(later[0]) if later.size else len(times)
        outside = np.flatnonzero(errors[end:stop] >= self.return_tolerance)
        settled = end + (int(outside[-1]) + 1 if outside.size else 0)
        if settled >= stop:
            return math.nan
        return float(times[settled] - times[end])
