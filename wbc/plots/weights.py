"""Task importances ω(t) over time, one line per task (thesis Figs 3.17-3.19).

The thesis draws importances on a linear scale in [0, 1]. When the positive weights of a
run span :data:`LINEAR_SPAN` or more (ω_max / ω_min > 1e3, e.g. a posture at 1e-5 beside a
CoM at 1), a linear scale flattens the small ones onto zero, so the axis becomes
symmetric-logarithmic: logarithmic above the smallest positive weight, linear below it,
where the inactive tasks' zeros sit. The events of the run are dashed vertical lines.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from wbc.plots.run_log import RunLog
from wbc.plots.style import (
    mark_events,
    new_figure,
    note_missing,
    save_figure,
    small_legend,
    step_values,
)

#: Ratio ω_max / ω_min (positive weights) from which the axis is logarithmic.
LINEAR_SPAN = 1e3
TASKS_GROUP = "/control/tasks"


def weight_scale(weights: np.ndarray) -> tuple[str, float | None]:
    """("linear", None) or ("symlog", linear threshold) for weights of any shape.

    Linear when the positive weights span less than :data:`LINEAR_SPAN` (or there are
    none); otherwise symlog with its linear range below the smallest positive weight.
    """
    values = np.asarray(weights, dtype=float)
    positive = values[np.isfinite(values) & (values > 0.0)]
    if positive.size == 0 or positive.max() / positive.min() < LINEAR_SPAN:
        return "linear", None
    return "symlog", float(positive.min())


def task_weights(log: RunLog) -> dict[str, np.ndarray]:
    """{task: ω (T,)} of every task of ``/control/tasks`` that records a weight."""
    weights = {task: log.series(f"{TASKS_GROUP}/{task}/weight")
               for task in log.children(TASKS_GROUP) if log.has(f"{TASKS_GROUP}/{task}/weight")}
    if not weights:
        raise log.missing(f"{TASKS_GROUP}/<task>/weight", "the task weight plot")
    return weights


def weights_figure(log: RunLog) -> Figure:
    """The figure of every task's ω [-] vs time, with the run's events."""
    weights = task_weights(log)
    timeline = log.timeline
    figure = new_figure(log, "task importances")
    ax = figure.subplots()
    for task, weight in weights.items():
        ax.plot(timeline, step_values(weight), drawstyle="steps-pre", lw=1.2, label=task)
    # row 0 belongs to no step
    scale, threshold = weight_scale(np.array([weight[1:] for weight in weights.values()]))
    if scale == "symlog":
        ax.set_yscale("symlog", linthresh=threshold, linscale=0.5)
        ax.set_ylabel("importance ω [-] (symmetric log scale)")
    else:
        ax.set_ylabel("importance ω [-]")
        ax.set_ylim(bottom=0.0)
    ax.set_xlabel("time [s]")
    ax.set_xlim(timeline[0], timeline[-1])
    ax.grid(alpha=0.3)
    mark_events([ax], log.events)
    small_legend(ax, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0)
    note_missing(figure, [] if log.has_group("/events") else ["/events"])
    return figure


def plot_weights(log: RunLog, path: str | Path) -> Path:
    """Write the task weight plot (:func:`weights_figure`) to ``path``; returns it."""
    return save_figure(weights_figure(log), path)

