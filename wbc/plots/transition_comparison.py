"""Runs of one sequence side by side through a change of their contact set (thesis §3.4.2).

One column per run (e.g. the stand-up with an abrupt seat removal, a soft one and a
torque-rate limit, Figs. 3.3, 3.19, 3.20), three rows sharing their y axes: the input
torque vector (one line per joint, coloured by limb), the seat's normal force — the
simulator's Σ f_z of the contacts that are not floor contacts (solid) and the norm of
the controller's forces on the same contacts (dashed) — and the per-step torque jump
max_j |τ_j(t_i) − τ_j(t_{i−1})| [N·m] with the bound τ̇_max dt of Eq. 2.49 where the run
had one. A dashed vertical line marks the first control step with those contacts open.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from wbc.exceptions import ConfigError, DimensionError
from wbc.plots.contact_forces import CONSTRAINTS_GROUP, CONTROL_CONTACTS_GROUP, soft_finger_contacts
from wbc.plots.distances import is_floor_contact
from wbc.plots.run_log import RunLog
from wbc.plots.style import DPI, EVENT_COLOUR, plot_logs, small_legend, step_values
from wbc.plots.torques import LIMB_COLOURS, limb_handles, limb_of

#: Width [in] of one run's column and height [in] of the figure.
COLUMN_WIDTH = 4.2
HEIGHT = 7.0


def seat_contacts(log: RunLog) -> list[str]:
    """The simulator contacts of ``log`` that are not floor contacts (seat, handles, …)."""
    return [name for name in soft_finger_contacts(log) if not is_floor_contact(log, name)]


def torque_jumps(log: RunLog) -> np.ndarray:
    """max_j |τ_j(t_i) − τ_j(t_{i−1})| [N·m] (T,) of the control steps; NaN in rows 0 and 1.

    Row 0 holds no command and row 1 the first one: neither has a previous torque.
    """
    tau = log.series("/control/tau")
    jumps = np.full(tau.shape[0], np.nan)
    if tau.shape[0] > 2:
        jumps[2:] = np.abs(np.diff(tau[1:], axis=0)).max(axis=1)
    return jumps


def release_time(log: RunLog, contacts: list[str]) -> float | None:
    """Start [s] of the first control step with every contact of ``contacts`` open in the
    controller (``/control/contacts/<c>/closed``), None if they stay closed or are absent."""
    flags = [log.series(f"{CONTROL_CONTACTS_GROUP}/{name}/closed") for name in contacts
             if log.has(f"{CONTROL_CONTACTS_GROUP}/{name}/closed")]
    if not flags:
        return None
    open_rows = np.flatnonzero(~np.any(np.array(flags, dtype=bool), axis=0)[1:]) + 1
    return float(log.timeline[open_rows[0] - 1]) if open_rows.size else None


def rate_bound(log: RunLog) -> float | None:
    """τ̇_max dt [N·m] of the run's config (attribute ``config``), None without a limit."""
    text = log.attrs().get("config")
    if not text:
        return None
    config = json.loads(text)
    rate = config.get("controller", {}).get("torque_rate_limit")
    return None if rate is None else float(rate) * float(config["dt"])


def _draw_run(axes, label: str, log: RunLog) -> None:
    timeline = log.timeline
    tau = step_values(log.series("/control/tau"))
    joints = log.actuated_joint_names
    if tau.shape != (timeline.size, len(joints)):
        raise DimensionError(f"run log {log.path.name!r}: /control/tau has shape {tau.shape}, "
                             f"expected ({timeline.size}, {len(joints)})")
    torques, forces, jumps = axes
    for column, joint in enumerate(joints):
        torques.plot(timeline, tau[:, column], drawstyle="steps-pre", lw=0.8,
                     color=LIMB_COLOURS[limb_of(joint)])
    torques.set_title(label, fontsize=9)
    seat = seat_contacts(log)
    if seat:
        simulated = sum(log.series(f"{CONSTRAINTS_GROUP}/{name}/force")[:, 2] for name in seat)
        forces.plot(timeline, step_values(simulated), drawstyle="steps-pre", lw=1.4, color="C0",
                    label="simulator Σ f_z")
        commanded = [np.linalg.norm(log.series(f"{CONTROL_CONTACTS_GROUP}/{name}/force"), axis=1)
                     for name in seat if log.has(f"{CONTROL_CONTACTS_GROUP}/{name}/force")]
        if commanded:
            forces.plot(timeline, step_values(sum(commanded)), drawstyle="steps-pre", lw=1.0,
                        ls="--", color="C1", label="controller Σ ‖f‖")
    jumps.plot(timeline, torque_jumps(log), drawstyle="steps-pre", lw=1.0, color="C3",
               label="max |Δτ| per step")
    bound = rate_bound(log)
    if bound is not None:
        jumps.axhline(bound, color="0.3", ls=":", lw=1.0, label="τ̇_max dt (Eq. 2.49)")
    released = release_time(log, seat)
    for ax in axes:
        ax.grid(alpha=0.3)
        if released is not None:
            ax.axvline(released, color=EVENT_COLOUR, ls="--", lw=0.8)
    jumps.set_xlabel("time [s]")
    jumps.set_xlim(timeline[0], timeline[-1])
    small_legend(forces, loc="upper right")
    small_legend(jumps, loc="upper right")


def transition_comparison_figure(logs: Mapping[str, RunLog]) -> Figure:
    """The figure of the runs ``logs`` ({column title: log}), in their order."""
    if not logs:
        raise ConfigError("transition comparison: give at least one run log")
    figure = Figure(figsize=(COLUMN_WIDTH * len(logs), HEIGHT), dpi=DPI)
    FigureCanvasAgg(figure)
    figure.suptitle("contact-set transition: torques, seat force, torque jumps", fontsize=11)
    grid = figure.subplots(3, len(logs), sharex="col", sharey="row", squeeze=False)
    for column, (label, log) in enumerate(logs.items()):
        _draw_run(grid[:, column], label, log)
    grid[0, 0].set_ylabel("torque [N·m]", fontsize=8)
    grid[1, 0].set_ylabel("seat force [N]", fontsize=8)
    grid[2, 0].set_ylabel("torque jump [N·m]", fontsize=8)
    joints = [joint for log in logs.values() for joint in log.actuated_joint_names]
    grid[0, -1].legend(handles=limb_handles(joints), fontsize=6, loc="upper right", framealpha=0.8)
    return figure


def plot_transition_comparison(logs: Mapping[str, str | Path], path: str | Path) -> Path:
    """Write the comparison of the run logs ``logs`` ({title: log.h5}) to ``path``."""
    return plot_logs(list(logs.values()), path,
                     lambda opened: transition_comparison_figure(dict(zip(logs, opened))))
