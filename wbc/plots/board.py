"""A moving board and the hands it meets or avoids (thesis Figs. 3.11 and 3.16).

Top: heights [m] over time of the board's top face and its drive's reference (the
reference moved by the same offset as the board's joint coordinate,
``/drives/<object>/{position, reference}``, with the board's recorded pose
``/frames/<object>``), and of every frame task's frame the log records (the hands) with
its goal (``/control/tasks/<task>/goal``). Bottom: the force [N] on the hands, ‖f‖ summed
per group of non-floor simulator contacts (:func:`~wbc.plots.contact_group`: ``board_l1``…
``board_l4`` → ``board_l``), held over each step; zero throughout when the board is avoided.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from wbc.plots.contact_forces import CONSTRAINTS_GROUP, contact_group, soft_finger_contacts
from wbc.plots.distances import is_floor_contact
from wbc.plots.run_log import RunLog
from wbc.plots.style import new_figure, save_figure, small_legend, step_values

DRIVES_GROUP = "/drives"
TASKS_GROUP = "/control/tasks"
FRAMES_GROUP = "/frames"


def board_heights(log: RunLog) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """{object: (top face height (T,), its reference (T,))} [m] of the driven objects.

    The top face is the recorded frame's height plus half the box's height (the frame's
    height for other shapes); the reference is shifted by the same offset.
    """
    heights = {}
    for name in log.children(DRIVES_GROUP):
        position = log.series(f"{DRIVES_GROUP}/{name}/position")
        reference = log.series(f"{DRIVES_GROUP}/{name}/reference")
        if not log.has(f"{FRAMES_GROUP}/{name}"):
            raise log.missing(f"{FRAMES_GROUP}/{name}", "the board plot")
        attrs = log.attrs(f"/scene/objects/{name}")
        half = 0.5 * float(np.asarray(attrs["size"])[2]) if attrs.get("geometry") == "box" else 0.0
        top = log.series(f"{FRAMES_GROUP}/{name}")[:, 2] + half
        heights[name] = (top, top - position + reference)
    if not heights:
        raise log.missing(f"{DRIVES_GROUP}/<object>/position", "the board plot")
    return heights


def frame_task_heights(log: RunLog) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """{task: (its frame's height (T,), its goal's height (T,))} [m] of the frame tasks
    whose frame the log records (``/frames/<frame>``)."""
    heights = {}
    for task in log.children(TASKS_GROUP):
        attrs = log.attrs(f"{TASKS_GROUP}/{task}")
        frame = str(attrs.get("frame", ""))
        if (attrs.get("type") != "FrameTask" or not log.has(f"{FRAMES_GROUP}/{frame}")
                or not log.has(f"{TASKS_GROUP}/{task}/goal")):
            continue
        heights[task] = (log.series(f"{FRAMES_GROUP}/{frame}")[:, 2],
                         log.series(f"{TASKS_GROUP}/{task}/goal")[:, 2])
    return heights


def hand_forces(log: RunLog) -> dict[str, np.ndarray]:
    """{contact group: Σ ‖f‖ [N] (T,)} of the non-floor soft-finger contacts (the log
    records each contact's force, not its normal: the norm counts the friction too)."""
    groups: dict[str, np.ndarray] = {}
    for name in soft_finger_contacts(log):
        if is_floor_contact(log, name):
            continue
        norm = np.linalg.norm(log.series(f"{CONSTRAINTS_GROUP}/{name}/force"), axis=1)
        groups[contact_group(name)] = groups.get(contact_group(name), 0.0) + norm
    return groups


def draw_board(top: Axes, bottom: Axes, log: RunLog, legend: bool = True) -> None:
    """The heights on ``top`` and the hands' forces on ``bottom`` (module docstring)."""
    timeline = log.timeline
    for index, (name, (face, reference)) in enumerate(board_heights(log).items()):
        colour = f"C{index}"
        top.plot(timeline, face, color=colour, lw=1.8, label=f"{name} top")
        top.plot(timeline, reference, color=colour, lw=1.0, ls=":", label=f"{name} reference")
    for index, (task, (height, goal)) in enumerate(frame_task_heights(log).items(), start=2):
        colour = f"C{index}"
        top.plot(timeline, height, color=colour, lw=1.4, label=task)
        top.plot(timeline, goal, color=colour, lw=1.0, ls="--", label=f"{task} goal")
    top.set_ylabel("height [m]")
    forces = hand_forces(log)
    for index, (group, force) in enumerate(forces.items(), start=2):
        bottom.plot(timeline, step_values(force), drawstyle="steps-pre", lw=1.2,
                    color=f"C{index}", label=f"{group}* Σ‖f‖")
    if not forces:
        bottom.text(0.5, 0.5, "no non-floor contact", transform=bottom.transAxes, ha="center",
                    va="center", color="0.4")
    bottom.set_ylabel("contact force [N]")
    bottom.set_xlabel("time [s]")
    for ax in (top, bottom):
        ax.set_xlim(timeline[0], timeline[-1])
        ax.grid(alpha=0.3)
        if legend:
            small_legend(ax, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0)


def board_figure(log: RunLog) -> Figure:
    """The figure of the board, the hands, their goals and the contact forces."""
    figure = new_figure(log, "board, hands and contact forces")
    top, bottom = figure.subplots(2, 1, sharex=True, height_ratios=(2, 1))
    draw_board(top, bottom, log)
    return figure


def plot_board(log: RunLog, path: str | Path) -> Path:
    """Write the board plot (:func:`board_figure`) to ``path``; returns it."""
    return save_figure(board_figure(log), path)
