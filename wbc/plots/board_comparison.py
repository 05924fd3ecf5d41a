"""Runs of the moving board side by side (thesis Fig. 3.11: soft | stiff hands; Fig. 3.16:
two anticipation horizons h3).

One column per run log, each drawn as :mod:`wbc.plots.board` draws one (heights on top,
forces below), rows sharing their axes' ranges so that the runs compare at a glance.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from wbc.plots.board import draw_board
from wbc.plots.run_log import RunLog
from wbc.plots.style import DPI, FIGURE_SIZE, column_labels, plot_logs, small_legend


def board_comparison_figure(logs: Sequence[RunLog], labels: Sequence[str] | None = None,
                            title: str = "moving board") -> Figure:
    """The figure of ``logs`` side by side, column titles ``labels`` (default: experiments)."""
    labels = column_labels(logs, labels, "a board comparison")
    width, height = FIGURE_SIZE
    figure = Figure(figsize=(width * (0.35 + 0.55 * len(logs)), height), dpi=DPI)
    FigureCanvasAgg(figure)
    figure.suptitle(title, fontsize=11)
    axes = figure.subplots(2, len(logs), sharex=True, sharey="row", height_ratios=(2, 1),
                           squeeze=False)
    for column, (log, label) in enumerate(zip(logs, labels)):
        top, bottom = axes[0, column], axes[1, column]
        draw_board(top, bottom, log, legend=False)
        top.set_title(label, fontsize=10)
        if column:
            top.set_ylabel("")
            bottom.set_ylabel("")
    for ax in axes[:, -1]:
        small_legend(ax, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0)
    return figure


def plot_board_comparison(logs: Sequence[str | Path], path: str | Path,
                          labels: Sequence[str] | None = None, title: str = "moving board") -> Path:
    """Write :func:`board_comparison_figure` of the log files ``logs`` to ``path``; returns it."""
    return plot_logs(logs, path, lambda opened: board_comparison_figure(opened, labels, title))
