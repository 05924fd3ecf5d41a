"""PNG plots of a run log, in the manner of the thesis's figures (chapter 3).

One module per kind of figure (torques, task weights, CoM and ZMP, contact forces,
distances); each gives ``<kind>_figure(log) -> Figure`` and ``plot_<kind>(log, path) ->
path``; :func:`make_plots` draws them all from a ``log.h5``.
"""

from wbc.plots.com_zmp import com_zmp_figure, plot_com_zmp, sole_outline
from wbc.plots.contact_forces import contact_forces_figure, contact_group, plot_contact_forces
from wbc.plots.distances import distances_figure, is_floor_contact, plot_distances
from wbc.plots.report import PLOTS, make_plots
from wbc.plots.run_log import RunLog
from wbc.plots.style import DPI, FIGURE_SIZE
from wbc.plots.torques import limb_of, plot_torques, torques_figure
from wbc.plots.weights import plot_weights, weight_scale, weights_figure

__all__ = [
    "DPI",
    "FIGURE_SIZE",
    "PLOTS",
    "RunLog",
    "com_zmp_figure",
    "contact_forces_figure",
    "contact_group",
    "distances_figure",
    "is_floor_contact",
    "limb_of",
    "make_plots",
    "plot_com_zmp",
    "plot_contact_forces",
    "plot_distances",
    "plot_torques",
    "plot_weights",
    "sole_outline",
    "torques_figure",
    "weight_scale",
    "weights_figure",
]
