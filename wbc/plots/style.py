"""The look shared by every plot: size, resolution, titles, step series, events, notes.

Figures are built with :class:`matplotlib.figure.Figure` and the Agg canvas, never through
``pyplot``: nothing is registered in a global figure manager, no window opens, and a
figure is freed as soon as the caller drops it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from contextlib import ExitStack
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from wbc.exceptions import ConfigError
from wbc.plots.run_log import RunLog

#: Figure size [in] and resolution [dots per inch] of every plot: 960 × 600 pixels.
FIGURE_SIZE: tuple[float, float] = (8.0, 5.0)
DPI = 120
#: Colour of the marks of failed QP steps.
FAILURE_COLOUR = "tab:red"
EVENT_COLOUR = "0.35"


def new_figure(log: RunLog, what: str, size: tuple[float, float] = FIGURE_SIZE) -> Figure:
    """An empty figure (Agg canvas) titled ``"<experiment>: <what>"``."""
    figure = Figure(figsize=size, dpi=DPI)
    FigureCanvasAgg(figure)
    figure.suptitle(f"{log.experiment}: {what}", fontsize=11)
    return figure


def save_figure(figure: Figure, path: str | Path) -> Path:
    """Write ``figure`` as a PNG at :data:`DPI` (tight layout) and release its artists."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.tight_layout()
    figure.savefig(path, dpi=DPI, format="png")
    figure.clear()
    return path


def column_labels(logs: Sequence[RunLog], labels: Sequence[str] | None,
                  figure_name: str) -> list[str]:
    """One title per log of a side-by-side figure: ``labels`` checked against ``logs``,
    or the logs' experiments; ``figure_name`` names the figure in the errors."""
    if not logs:
        raise ConfigError(f"{figure_name} needs at least one run log")
    labels = list(labels) if labels is not None else [log.experiment for log in logs]
    if len(labels) != len(logs):
        raise ConfigError(f"{figure_name} needs one label per log ({len(logs)}), "
                          f"got {len(labels)}")
    return labels


def plot_logs(paths: Sequence[str | Path], path: str | Path,
              draw: Callable[[list[RunLog]], Figure]) -> Path:
    """Open the run logs ``paths``, write the figure ``draw`` makes of them to ``path``
    (:func:`save_figure`) and close them; returns the written path."""
    with ExitStack() as stack:
        logs = [stack.enter_context(RunLog(log)) for log in paths]
        return save_figure(draw(logs), path)


def step_values(values: np.ndarray) -> np.ndarray:
    """A per-step series ready for ``drawstyle="steps-pre"`` against the timeline.

    Row i (i ≥ 1) holds the value over the step (t_{i-1}, t_i]; row 0 belongs to no step
    (zeros, NaN or False by the log's convention), so it takes row 1's value: the first
    step is drawn flat from t_0 instead of jumping from a placeholder.
    """
    held = np.array(values, dtype=float)
    if held.shape[0] > 1:
        held[0] = held[1]
    return held


def failed_intervals(timeline: np.ndarray, success: np.ndarray) -> list[tuple[float, float]]:
    """Time intervals [s] covered by failed QP steps (row i ≥ 1 false: (t_{i-1}, t_i]), merged."""
    failed = ~np.asarray(success, dtype=bool)
    failed[0] = False  # row 0 is no step
    intervals: list[tuple[float, float]] = []
    for row in np.flatnonzero(failed):
        start, end = float(timeline[row - 1]), float(timeline[row])
        if intervals and intervals[-1][1] == start:
            intervals[-1] = (intervals[-1][0], end)
        else:
            intervals.append((start, end))
    return intervals


def mark_failures(axes: Sequence[Axes], intervals: Sequence[tuple[float, float]]) -> None:
    """Shade the failed QP intervals on every axes (one legend entry, on the first)."""
    for index, ax in enumerate(axes):
        for number, (start, end) in enumerate(intervals):
            label = "failed QP (fallback torque)" if index == 0 and number == 0 else None
            ax.axvspan(start, end, color=FAILURE_COLOUR, alpha=0.25, lw=0, label=label)


def mark_events(axes: Sequence[Axes], events: Sequence[dict]) -> None:
    """Dashed vertical lines at the events' times, their names written on the first axes."""
    for index, ax in enumerate(axes):
        for event in events:
            t = float(event["t"])
            ax.axvline(t, color=EVENT_COLOUR, ls="--", lw=0.8)
            if index == 0:
                ax.annotate(str(event["event"]), xy=(t, 1.0), xycoords=("data", "axes fraction"),
                            xytext=(2, -2), textcoords="offset points", rotation=90,
                            va="top", ha="left", fontsize=7, color=EVENT_COLOUR)


def note_missing(figure: Figure, missing: Sequence[str]) -> None:
    """Say, at the bottom of the figure, which optional datasets the log lacks."""
    if missing:
        figure.text(0.005, 0.005, "not in the log: " + ", ".join(missing), fontsize=6,
                    color="0.4", ha="left", va="bottom")


def small_legend(ax: Axes, **options) -> None:
    """A legend in small print (many lines per axes)."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6, framealpha=0.8, **options)
