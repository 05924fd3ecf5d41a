"""PNG plots of a run log, in the manner of the thesis's figures (chapter 3)."""

from wbc.plots.run_log import RunLog
from wbc.plots.style import DPI, FIGURE_SIZE
from wbc.plots.torques import limb_of, plot_torques, torques_figure
from wbc.plots.weights import plot_weights, weight_scale, weights_figure

__all__ = [
    "DPI",
    "FIGURE_SIZE",
    "RunLog",
    "limb_of",
    "plot_torques",
    "plot_weights",
    "torques_figure",
    "weight_scale",
    "weights_figure",
]
