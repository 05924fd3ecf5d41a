"""Runs of one task sequence side by side: importances over the torques (thesis Fig. 3.18).

One column per run log. On top, each task's importance: its weight ω under the weighted
strategy (a symmetric-log axis when the weights span three decades, as in
:mod:`wbc.plots.weights`), its priority level under the hierarchical one (level 0, the
highest, at the top; nothing drawn while the task is inactive). Below, the input torque
vector, one line per joint coloured by limb, the columns sharing their torque range. A
task keeps its colour in every column; the runs' events are dashed lines, their failed QP
steps shaded.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from wbc.exceptions import DimensionError
from wbc.plots.run_log import RunLog
from wbc.plots.style import (
    DPI,
    failed_intervals,
    mark_events,
    column_labels,
    mark_failures,
    plot_logs,
    step_values,
)
from wbc.plots.torques import LIMB_COLOURS, limb_handles, limb_of
from wbc.plots.weights import TASKS_GROUP, task_weights, weight_scale

#: Width [in] of one run's column and height [in] of the figure.
COLUMN_WIDTH = 5.0
HEIGHT = 6.5


def strategy_of(log: RunLog) -> str:
    """``"weighted"`` or ``"hierarchical"``: the controller strategy of the run's config."""
    text = log.attrs().get("config")
    if not text:
        raise log.missing("attribute config of /", "the task transition figure")
    return str(json.loads(text).get("controller", {}).get("strategy", "weighted"))


def task_levels(log: RunLog) -> dict[str, np.ndarray]:
    """{task: its priority level per row (T,), NaN while inactive} of ``/control/tasks``."""
    levels = {}
    for task in log.children(TASKS_GROUP):
        level = f"{TASKS_GROUP}/{task}/level"
        if not log.has(level):
            raise log.missing(level, "the task level plot")
        values = log.series(level).astype(float)
        active = f"{TASKS_GROUP}/{task}/active"
        if log.has(active):
            values[~log.series(active).astype(bool)] = np.nan
        levels[task] = values
    if not levels:
        raise log.missing(f"{TASKS_GROUP}/<task>/level", "the task level plot")
    return levels


def _draw_importances(ax: Axes, log: RunLog, colours: dict[str, str]) -> None:
    timeline = log.timeline
    if strategy_of(log) == "hierarchical":
        levels = task_levels(log)
        for task, level in levels.items():
            ax.plot(timeline, step_values(level), drawstyle="steps-pre", lw=1.6,
                    color=colours[task], label=task)
        deepest = max((np.nanmax(v) for v in levels.values() if np.any(np.isfinite(v))),
                      default=0.0)
        ax.set_ylim(deepest + 0.5, -0.5)  # the highest priority on top
        ax.set_yticks(range(int(deepest) + 1))
        ax.set_ylabel("priority level [-]", fontsize=8)
        return
    weights = task_weights(log)
    for task, weight in weights.items():
        ax.plot(timeline, step_values(weight), drawstyle="steps-pre", lw=1.4,
                color=colours[task], label=task)
    scale, threshold = weight_scale(np.array([w[1:] for w in weights.values()]))
    if scale == "symlog":
        ax.set_yscale("symlog", linthresh=threshold, linscale=0.5)
        ax.set_ylabel("importance ω [-] (symlog)", fontsize=8)
    else:
        ax.set_ylim(bottom=0.0)
        ax.set_ylabel("importance ω [-]", fontsize=8)


def _draw_torques(ax: Axes, log: RunLog) -> None:
    timeline = log.timeline
    tau = log.series("/control/tau")
    joints = log.actuated_joint_names
    if tau.shape != (timeline.size, len(joints)):
        raise DimensionError(f"run log {log.path.name!r}: /control/tau has shape {tau.shape}, "
                             f"expected ({timeline.size}, {len(joints)}) (rows, actuated joints)")
    held = step_values(tau)
    for column, joint in enumerate(joints):
        ax.plot(timeline, held[:, column], drawstyle="steps-pre", lw=0.8,
                color=LIMB_COLOURS[limb_of(joint)])
    ax.set_ylabel("torque [N·m]", fontsize=8)
    ax.set_xlabel("time [s]")


def task_transitions_figure(logs: Sequence[RunLog], labels: Sequence[str] | None = None,
                            title: str = "transitions in the task set") -> Figure:
    """The figure of ``logs`` side by side, column titles ``labels`` (default: experiments)."""
    labels = column_labels(logs, labels, "a task transition figure")
    tasks = sorted({task for log in logs for task in log.children(TASKS_GROUP)})
    colours = {task: f"C{index % 10}" for index, task in enumerate(tasks)}
    figure = Figure(figsize=(COLUMN_WIDTH * len(logs) + 1.2, HEIGHT), dpi=DPI)
    FigureCanvasAgg(figure)
    figure.suptitle(title, fontsize=11)
    grid = figure.subplots(2, len(logs), sharex="col", squeeze=False, height_ratios=(1, 1.3))
    for column, (log, label) in enumerate(zip(logs, labels)):
        importances, torques = grid[:, column]
        _draw_importances(importances, log, colours)
        _draw_torques(torques, log)
        strategy = strategy_of(log)
        importances.set_title(label if strategy in label else f"{label} ({strategy} strategy)",
                              fontsize=9)
        intervals = (failed_intervals(log.timeline, log.series("/control/success"))
                     if log.has("/control/success") else [])
        mark_failures([importances, torques], intervals)
        mark_events([importances, torques], log.events)
        for ax in (importances, torques):
            ax.grid(alpha=0.3)
            ax.set_xlim(log.timeline[0], log.timeline[-1])
    low = min(ax.get_ylim()[0] for ax in grid[1])
    high = max(ax.get_ylim()[1] for ax in grid[1])
    for ax in grid[1]:
        ax.set_ylim(low, high)
    handles = [Line2D([], [], color=colours[task], lw=1.4, label=task) for task in tasks]
    grid[0, -1].legend(handles=handles, fontsize=6, loc="upper left", bbox_to_anchor=(1.005, 1.0),
                       borderaxespad=0.0, framealpha=0.8)
    joints = [joint for log in logs for joint in log.actuated_joint_names]
    grid[1, -1].legend(handles=limb_handles(joints), fontsize=6, loc="upper left", bbox_to_anchor=(1.005, 1.0),
                       borderaxespad=0.0, framealpha=0.8)
    return figure


def plot_task_transitions(logs: Sequence[str | Path], path: str | Path,
                          labels: Sequence[str] | None = None,
                          title: str = "transitions in the task set") -> Path:
    """Write :func:`task_transitions_figure` of the log files ``logs`` to ``path``; returns it."""
    return plot_logs(logs, path, lambda opened: task_transitions_figure(opened, labels, title))
