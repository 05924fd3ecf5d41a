"""Action interests over time with the percepts that drive them (thesis Figs 4.5, 4.7, 4.9, 4.11).

Top: the interest δ* of every action (Eq. 4.1) in [0, 1]. Bottom: the fuzzy percepts
and action states in [0, 1] (the conditions of the rules); the raw distances (hands and
feet to the box or the handle, CoM and capture point to the support border) [m] and the
hands' approach rate [m/s] on a second axis. Events of the run as dashed vertical lines.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from wbc.plots.run_log import RunLog
from wbc.plots.style import mark_events, new_figure, save_figure, small_legend, step_values

DECISION_GROUP = "/decision"
PERCEPTS_GROUP = "/decision/percepts"
#: Raw percepts drawn on the lower panel's second axis: distances [m], a rate [m/s].
DISTANCES = ("dHandBox", "dHandBoxRate", "dFeetBox", "dFeetHandle", "dCoMinCH", "dCapture",
             "dGlutealChair", "boxHeight")
#: Raw percepts in other units (angles, positions, counts, ages), left out of the plot.
OTHER_RAW = ("dKnees", "feetX", "feetY", "stepsMade", "pushesMade", "repositionsMade",
             "stepAge")


def decision_figure(log: RunLog) -> Figure:
    actions = [a for a in log.children(DECISION_GROUP) if log.has(f"{DECISION_GROUP}/{a}/interest")]
    if not actions:
        raise log.missing(f"{DECISION_GROUP}/<action>/interest", "the decision plot")
    timeline = log.timeline
    figure = new_figure(log, "action interests and percepts", size=(10.0, 6.5))
    top, bottom = figure.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    for action in actions:
        top.plot(timeline, step_values(log.series(f"{DECISION_GROUP}/{action}/interest")),
                 drawstyle="steps-pre", lw=1.4, label=action)
    top.set_ylabel("interest δ* [-]")
    top.set_ylim(-0.02, 1.05)
    top.grid(alpha=0.3)
    small_legend(top, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0)
    percepts = log.children(PERCEPTS_GROUP) if log.has_group(PERCEPTS_GROUP) else []
    raw_axis = bottom.twinx()
    for name in percepts:
        values = step_values(log.series(f"{PERCEPTS_GROUP}/{name}"))
        if name in OTHER_RAW:
            continue
        if name in DISTANCES:
            finite = values[np.isfinite(values)]
            if finite.size and np.ptp(finite) > 0.0 and np.max(np.abs(finite)) < 5.0:
                unit = "m/s" if name.endswith("Rate") else "m"
                raw_axis.plot(timeline, values, ls="--", lw=1.0, label=f"{name} [{unit}]")
        elif np.nanmin(values[1:], initial=0.0) >= -1e-9 and np.nanmax(values[1:], initial=0.0) <= 1.0 + 1e-9:
            if np.nanmax(values[1:], initial=0.0) > 0.0:
                bottom.plot(timeline, values, lw=1.0, label=name)
    bottom.set_ylabel("fuzzy percepts [-]")
    raw_axis.set_ylabel("distances [m], rates [m/s]")
    bottom.set_xlabel("time [s]")
    bottom.set_xlim(timeline[0], timeline[-1])
    bottom.grid(alpha=0.3)
    lines, labels = bottom.get_legend_handles_labels()
    raw_lines, raw_labels = raw_axis.get_legend_handles_labels()
    if lines or raw_lines:
        bottom.legend(lines + raw_lines, labels + raw_labels, fontsize="x-small", loc="upper left",
                      bbox_to_anchor=(1.1, 1.0), borderaxespad=0.0)
    mark_events([top, bottom], log.events)
    return figure


def plot_decision(log: RunLog, path: str | Path) -> Path:
    """Write the decision plot (:func:`decision_figure`) to ``path``; returns it."""
    return save_figure(decision_figure(log), path)
