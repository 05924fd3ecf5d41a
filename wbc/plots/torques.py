"""The input torque vector over time, one line per joint, grouped by limb (thesis Figs 3.3, 3.9).

Each limb gets its own axes; the two sides of a limb share colours per joint, the left
side solid and the right side dashed. The torque of row i is held over the control step
(t_{i-1}, t_i] that applied it; the steps whose QP failed (``/control/success`` false,
the controller's fallback torque applied) are shaded.
"""

from __future__ import annotations

import re
from pathlib import Path

from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from wbc.exceptions import DimensionError
from wbc.plots.run_log import RunLog
from wbc.plots.style import (
    failed_intervals,
    mark_failures,
    new_figure,
    note_missing,
    save_figure,
    small_legend,
    step_values,
)

#: Limbs in drawing order, with the joint-name pattern of each (iCub naming).
LIMB_PATTERNS: dict[str, re.Pattern[str]] = {
    "legs": re.compile(r"^[lr]_(hip|knee|ankle)"),
    "torso": re.compile(r"^torso_"),
    "arms": re.compile(r"^[lr]_(shoulder|elbow|wrist)"),
    "head": re.compile(r"^neck_"),
}
#: Limb of the joints no pattern matches.
OTHER_LIMB = "other"
#: One colour per limb, for figures that draw every joint's torque on one axes.
LIMB_COLOURS: dict[str, str] = {
    limb: f"C{index}" for index, limb in enumerate((*LIMB_PATTERNS, OTHER_LIMB))}
SIZE = (10.0, 6.0)


def limb_of(joint: str) -> str:
    """The limb of ``joint`` (a key of :data:`LIMB_PATTERNS`, or :data:`OTHER_LIMB`)."""
    return next((limb for limb, pattern in LIMB_PATTERNS.items() if pattern.match(joint)),
                OTHER_LIMB)


def limb_handles(joints) -> list[Line2D]:
    """Legend entries of :data:`LIMB_COLOURS` for the limbs that ``joints`` contain."""
    present = {limb_of(joint) for joint in joints}
    return [Line2D([], [], color=colour, lw=1.2, label=limb)
            for limb, colour in LIMB_COLOURS.items() if limb in present]


def joints_by_limb(joints: tuple[str, ...]) -> dict[str, list[str]]:
    """{limb: its joints in the log's order}, limbs in drawing order, empty limbs left out."""
    limbs: dict[str, list[str]] = {limb: [] for limb in (*LIMB_PATTERNS, OTHER_LIMB)}
    for joint in joints:
        limbs[limb_of(joint)].append(joint)
    return {limb: members for limb, members in limbs.items() if members}


def _side_and_part(joint: str) -> tuple[str, str]:
    """("left" | "right" | "", the joint's name without its side prefix)."""
    if joint.startswith(("l_", "r_")):
        return ("left" if joint[0] == "l" else "right"), joint[2:]
    return "", joint


def torques_figure(log: RunLog) -> Figure:
    """The figure of ``/control/tau`` [N·m] vs time, one axes per limb."""
    tau = log.series("/control/tau")
    timeline = log.timeline
    joints = log.actuated_joint_names
    if tau.shape != (timeline.size, len(joints)):
        raise DimensionError(f"run log {log.path.name!r}: /control/tau has shape {tau.shape}, "
                             f"expected ({timeline.size}, {len(joints)}) (rows, actuated joints)")
    column = {joint: index for index, joint in enumerate(joints)}
    limbs = joints_by_limb(joints)
    missing = []
    intervals: list[tuple[float, float]] = []
    if log.has("/control/success"):
        intervals = failed_intervals(timeline, log.series("/control/success"))
    else:
        missing.append("/control/success")

    figure = new_figure(log, "input torque vector", SIZE)
    axes = figure.subplots(len(limbs), 1, sharex=True, squeeze=False).ravel()
    held = step_values(tau)
    for ax, (limb, members) in zip(axes, limbs.items()):
        parts = list(dict.fromkeys(_side_and_part(joint)[1] for joint in members))
        for joint in members:
            side, part = _side_and_part(joint)
            ax.plot(timeline, held[:, column[joint]], drawstyle="steps-pre", lw=1.0,
                    color=f"C{parts.index(part) % 10}", ls="--" if side == "right" else "-",
                    label=joint)
        ax.set_ylabel(f"{limb}\ntorque [N·m]", fontsize=8)
        ax.grid(alpha=0.3)
    mark_failures(axes, intervals)
    for ax in axes:
        small_legend(ax, ncol=2 if len(ax.get_lines()) > 4 else 1, loc="upper left",
                     bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0)
    axes[-1].set_xlabel("time [s]")
    axes[-1].set_xlim(timeline[0], timeline[-1])
    note_missing(figure, missing)
    return figure


def plot_torques(log: RunLog, path: str | Path) -> Path:
    """Write the torque plot (:func:`torques_figure`) to ``path``; returns it."""
    return save_figure(torques_figure(log), path)

