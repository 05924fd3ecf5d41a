"""CoM and ZMP trajectories, in the floor plane and over time, with the supports (Figs 3.5, 3.7).

Left, a top view of the floor: the CoM's ground projection, the ZMP measured from the
simulator's contact forces (``/zmp``), the support polygon (convex hull of the loaded
contact points) at a few instants and the planned footsteps (``/walking/footsteps``) as
sole rectangles of :data:`SOLE_LENGTH` × :data:`SOLE_WIDTH` turned by their yaw. The
iCub faces −x and its left foot is at −y, so both axes are reversed: forward points to
the right and the robot's left up, a true top view. Right, x and y over time: CoM, ZMP,
the extent of the support polygon along the axis (shaded) and any CoM goal of a task.

The ZMP and the polygon of row i come from the forces of the step (t_{i-1}, t_i] and are
held over it; the CoM of row i is the state at t_i.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from wbc.plots.run_log import RunLog
from wbc.plots.style import new_figure, note_missing, save_figure, small_legend, step_values

#: Sole rectangle of the iCub [m]: length along the foot's heading, width across it.
SOLE_LENGTH, SOLE_WIDTH = 0.13, 0.054
#: Number of instants at which the support polygon is outlined.
POLYGON_INSTANTS = 4
SIZE = (10.0, 5.0)
COM_COLOUR, ZMP_COLOUR, SUPPORT_COLOUR = "C0", "C1", "0.5"
FOOT_COLOURS = {"left": "C2", "right": "C3"}
TASKS_GROUP = "/control/tasks"


def sole_outline(x: float, y: float, yaw: float) -> np.ndarray:
    """Corners [m] (4, 2), counter-clockwise, of a sole centred at (x, y) heading ``yaw`` [rad]."""
    heading = np.array([np.cos(yaw), np.sin(yaw)])
    across = np.array([-heading[1], heading[0]])
    half_length, half_width = SOLE_LENGTH / 2.0, SOLE_WIDTH / 2.0
    signs = ((1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0))
    return np.array([[x, y] + a * half_length * heading + b * half_width * across
                     for a, b in signs])


def polygon_rows(support_polygon: np.ndarray, count: int = POLYGON_INSTANTS) -> list[int]:
    """Up to ``count`` rows, evenly spread, among those with a support polygon (≥ 1 vertex)."""
    valid = np.flatnonzero(np.any(np.isfinite(support_polygon[..., 0]), axis=1))
    if valid.size == 0:
        return []
    picks = np.linspace(0, valid.size - 1, min(count, valid.size)).round().astype(int)
    return [int(valid[i]) for i in dict.fromkeys(picks)]


def support_extent(support_polygon: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """Per-row (min, max) [m] (T,) of the polygon's vertices along ``axis``; NaN without one."""
    coordinates = support_polygon[..., axis]
    finite = np.isfinite(coordinates)
    has_support = finite.any(axis=1)
    low = np.where(finite, coordinates, np.inf).min(axis=1)
    high = np.where(finite, coordinates, -np.inf).max(axis=1)
    return np.where(has_support, low, np.nan), np.where(has_support, high, np.nan)


def com_goals(log: RunLog) -> dict[str, np.ndarray]:
    """{task: goal CoM position (T, 3)} of the tasks whose goal is a CoM position."""
    goals = {}
    for task in log.children(TASKS_GROUP):
        dataset = f"{TASKS_GROUP}/{task}/goal"
        if log.has(dataset):
            goal = log.series(dataset)
            if goal.ndim == 2 and goal.shape[1] == 3:
                goals[task] = goal
    return goals


def footsteps(log: RunLog) -> list[tuple[str, np.ndarray]]:
    """[(foot, (x, y, yaw, touch-down time))] of ``/walking/footsteps`` ([] if not walking).

    The feet (JSON list of ``"left"``/``"right"``) are the attribute ``feet`` of the dataset
    or of the ``/walking`` group.
    """
    if not log.has("/walking/footsteps"):
        return []
    steps = log.series("/walking/footsteps")
    feet = log.attrs("/walking/footsteps").get("feet") or log.attrs("/walking").get("feet")
    feet = json.loads(feet) if feet else [""] * len(steps)
    return list(zip(feet, steps))


def _floor_plane(ax, log: RunLog, timeline, com, zmp, support_polygon) -> None:
    rows = polygon_rows(support_polygon) if support_polygon is not None else []
    for number, row in enumerate(rows):
        vertices = support_polygon[row][np.all(np.isfinite(support_polygon[row]), axis=1)]
        shade = 0.75 - 0.45 * number / max(1, len(rows) - 1)  # light (early) to dark (late)
        times = ", ".join(f"{timeline[r]:.2f}" for r in rows)
        label = f"support polygon, t = {times} s" if number == len(rows) - 1 else None
        ax.add_patch(Polygon(vertices, closed=True, fill=False, lw=1.0,
                             edgecolor=str(round(shade, 3)), label=label))
    drawn = set()
    for foot, (x, y, yaw, touch_down) in footsteps(log):
        label = None if foot in drawn else f"{foot or 'planned'} footsteps (touch-down time)"
        drawn.add(foot)
        colour = FOOT_COLOURS.get(foot, "C4")
        ax.add_patch(Polygon(sole_outline(x, y, yaw), closed=True, fill=False, lw=1.0, ls="--",
                             edgecolor=colour, label=label))
        ax.annotate(f"{touch_down:.2f} s", (x, y), fontsize=6, color=colour, ha="center",
                    va="center")
    ax.plot(com[:, 0], com[:, 1], color=COM_COLOUR, lw=1.5, label="CoM (ground projection)")
    ax.plot(com[0, 0], com[0, 1], "o", color=COM_COLOUR, ms=4, label="CoM at start")
    if zmp is not None:
        ax.plot(zmp[1:, 0], zmp[1:, 1], color=ZMP_COLOUR, lw=0.8, marker=".", ms=2, label="ZMP")
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.invert_xaxis()
    ax.invert_yaxis()
    ax.set_xlabel("x [m]  (forward: −x →)")
    ax.set_ylabel("y [m]  (left: −y ↑)")
    ax.set_title("top view", fontsize=9)
    ax.grid(alpha=0.3)
    small_legend(ax, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2)


def _over_time(ax, axis: int, timeline, com, zmp, support_polygon, goals) -> None:
    name = "xy"[axis]
    if support_polygon is not None:
        low, high = support_extent(support_polygon, axis)
        ax.fill_between(timeline, step_values(low), step_values(high), step="pre",
                        color=SUPPORT_COLOUR, alpha=0.2, lw=0, label="support polygon")
    ax.plot(timeline, com[:, axis], color=COM_COLOUR, lw=1.5, label="CoM")
    if zmp is not None:
        ax.plot(timeline, step_values(zmp[:, axis]), drawstyle="steps-pre", color=ZMP_COLOUR,
                lw=0.9, label="ZMP")
    for task, goal in goals.items():
        ax.plot(timeline, goal[:, axis], ls=":", lw=1.2, label=f"CoM goal ({task})")
    ax.set_ylabel(f"{name} [m]")
    ax.grid(alpha=0.3)
    if axis == 0:  # the same lines on both axes: one legend
        small_legend(ax, loc="best")


def com_zmp_figure(log: RunLog) -> Figure:
    """The figure of the CoM and ZMP [m] on the floor and vs time (module docstring)."""
    com = log.series("/com")
    timeline = log.timeline
    missing = []
    zmp = log.series("/zmp") if log.has("/zmp") else None
    support_polygon = log.series("/support_polygon") if log.has("/support_polygon") else None
    for dataset, value in (("/zmp", zmp), ("/support_polygon", support_polygon)):
        if value is None:
            missing.append(dataset)
    goals = com_goals(log)

    figure = new_figure(log, "CoM and ZMP trajectories", SIZE)
    grid = figure.add_gridspec(2, 2, width_ratios=(1.0, 1.1))
    plane = figure.add_subplot(grid[:, 0])
    along_x = figure.add_subplot(grid[0, 1])
    along_y = figure.add_subplot(grid[1, 1], sharex=along_x)
    _floor_plane(plane, log, timeline, com, zmp, support_polygon)
    for axis, ax in enumerate((along_x, along_y)):
        _over_time(ax, axis, timeline, com, zmp, support_polygon, goals)
    along_y.set_xlabel("time [s]")
    along_x.set_xlim(timeline[0], timeline[-1])
    note_missing(figure, missing)
    return figure


def plot_com_zmp(log: RunLog, path: str | Path) -> Path:
    """Write the CoM/ZMP plot (:func:`com_zmp_figure`) to ``path``; returns it."""
    return save_figure(com_zmp_figure(log), path)

