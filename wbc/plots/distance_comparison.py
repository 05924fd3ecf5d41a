"""The smallest distance to the obstacles over time in several runs (thesis Fig. 3.13:
with and without the avoidance constraint).

For each run log, the minimum over its ``/distances/<pair>`` series at each row (the
state at ``/timeline``), against the contact line d = 0 and the avoidance margin.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from wbc.plots.distances import DISTANCES_GROUP
from wbc.plots.run_log import RunLog
from wbc.plots.style import DPI, FIGURE_SIZE, column_labels, plot_logs, small_legend


def minimal_distance(log: RunLog) -> np.ndarray:
    """min over the pairs of ``/distances`` at each row [m] (T,)."""
    pairs = [name for name in log.children(DISTANCES_GROUP)
             if log.has(f"{DISTANCES_GROUP}/{name}")]
    if not pairs:
        raise log.missing(f"{DISTANCES_GROUP}/<pair>", "the minimal distance plot")
    return np.min([log.series(f"{DISTANCES_GROUP}/{name}") for name in pairs], axis=0)


def minimal_distance_figure(logs: Sequence[RunLog], labels: Sequence[str],
                            margin: float | None = None,
                            title: str = "smallest distance to the obstacles") -> Figure:
    """The figure of :func:`minimal_distance` [m] of each log vs time, labelled ``labels``."""
    labels = column_labels(logs, labels, "a distance comparison")
    figure = Figure(figsize=FIGURE_SIZE, dpi=DPI)
    FigureCanvasAgg(figure)
    figure.suptitle(title, fontsize=11)
    ax = figure.subplots()
    for log, label in zip(logs, labels):
        ax.plot(log.timeline, minimal_distance(log), lw=1.5, label=label)
    ax.axhline(0.0, color="k", lw=0.8, label="contact (d = 0)")
    if margin is not None:
        ax.axhline(margin, color="0.4", lw=0.8, ls="--", label=f"margin ({1e3 * margin:g} mm)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("smallest signed distance [m]")
    ax.set_xlim(min(log.timeline[0] for log in logs), max(log.timeline[-1] for log in logs))
    ax.grid(alpha=0.3)
    small_legend(ax, loc="best")
    return figure


def plot_minimal_distances(logs: Sequence[str | Path], path: str | Path, labels: Sequence[str],
                           margin: float | None = None,
                           title: str = "smallest distance to the obstacles") -> Path:
    """Write :func:`minimal_distance_figure` of the log files ``logs`` to ``path``; returns it."""
    return plot_logs(logs, path,
                     lambda opened: minimal_distance_figure(opened, labels, margin, title))
