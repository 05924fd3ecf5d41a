"""Contact forces over time: the simulator's, summed per group, and the controller's.

Solid lines: the vertical (world z) component of the simulator's soft-finger contact
forces ``/constraints/<c>/force``, summed over each group of contacts sharing a name
prefix (``lf1``…``lf4`` → ``lf``, ``seat_1`` → ``seat``; :func:`contact_group`): on a
horizontal floor, the normal force each foot or support carries. Dashed: the norm of
each contact force ``/control/contacts/<c>/force`` the LQP computed, in its group's colour.
A force of row i is the one of the step (t_{i-1}, t_i] and is held over it.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from wbc.plots.run_log import RunLog
from wbc.plots.style import new_figure, note_missing, save_figure, small_legend, step_values

CONSTRAINTS_GROUP = "/constraints"
CONTROL_CONTACTS_GROUP = "/control/contacts"
#: Datasets of a soft-finger contact in the simulator's log.
SOFT_FINGER_DATASETS = ("force", "point", "distance")
_GROUP_SUFFIX = re.compile(r"[_\-.]?\d+$")


def contact_group(name: str) -> str:
    """The group of contact ``name``: the name without its trailing number (``lf3`` → ``lf``)."""
    return _GROUP_SUFFIX.sub("", name) or name


def soft_finger_contacts(log: RunLog) -> list[str]:
    """Names of the simulator's soft-finger contacts (constraints with force, point, distance)."""
    return [name for name in log.children(CONSTRAINTS_GROUP)
            if all(log.has(f"{CONSTRAINTS_GROUP}/{name}/{d}") for d in SOFT_FINGER_DATASETS)]


def grouped_normal_forces(log: RunLog) -> dict[str, tuple[list[str], np.ndarray]]:
    """{group: (its contacts, Σ f_z [N] (T,))} of the simulator's soft-finger contacts."""
    groups: dict[str, tuple[list[str], np.ndarray]] = {}
    for name in soft_finger_contacts(log):
        vertical = log.series(f"{CONSTRAINTS_GROUP}/{name}/force")[:, 2]
        members, total = groups.get(contact_group(name), ([], 0.0))
        groups[contact_group(name)] = ([*members, name], total + vertical)
    return groups


def controller_force_norms(log: RunLog) -> dict[str, np.ndarray]:
    """{contact: ‖f‖ [N] (T,)} of the LQP's contact forces."""
    return {name: np.linalg.norm(log.series(f"{CONTROL_CONTACTS_GROUP}/{name}/force"), axis=1)
            for name in log.children(CONTROL_CONTACTS_GROUP)
            if log.has(f"{CONTROL_CONTACTS_GROUP}/{name}/force")}


def contact_forces_figure(log: RunLog) -> Figure:
    """The figure of the grouped simulator normal forces and the controller's force norms [N]."""
    simulated = grouped_normal_forces(log)
    commanded = controller_force_norms(log)
    if not simulated and not commanded:
        raise log.missing(f"{CONSTRAINTS_GROUP}/<contact>/force", "the contact force plot")
    timeline = log.timeline
    missing = []
    if not simulated:
        missing.append(f"{CONSTRAINTS_GROUP}/<contact>/force")
    if not commanded:
        missing.append(f"{CONTROL_CONTACTS_GROUP}/<contact>/force")

    figure = new_figure(log, "contact forces")
    ax = figure.subplots()
    colours = {group: f"C{index % 10}" for index, group in enumerate(
        dict.fromkeys([*simulated, *map(contact_group, commanded)]))}
    for group, (members, force) in simulated.items():
        what = f"{members[0]}: f_z" if members == [group] else f"{group}* ({len(members)}): Σ f_z"
        ax.plot(timeline, step_values(force), drawstyle="steps-pre", lw=1.6, color=colours[group],
                label=f"{what} (simulator)")
    for name, norm in commanded.items():
        ax.plot(timeline, step_values(norm), drawstyle="steps-pre", lw=0.9, ls="--",
                color=colours[contact_group(name)], label=f"{name}: ‖f‖ (controller)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("force [N]")
    ax.set_xlim(timeline[0], timeline[-1])
    ax.grid(alpha=0.3)
    small_legend(ax, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0)
    note_missing(figure, missing)
    return figure


def plot_contact_forces(log: RunLog, path: str | Path) -> Path:
    """Write the contact force plot (:func:`contact_forces_figure`) to ``path``; returns it."""
    return save_figure(contact_forces_figure(log), path)

