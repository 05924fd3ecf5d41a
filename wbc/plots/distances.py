"""Distances between shapes over time, with the contact line d = 0 (thesis Fig. 3.13).

Drawn: the signed distance of every simulator contact pair that is not a floor contact
(``/constraints/<c>/distance``: hand–obstacle, seat, box), and every series of the
``/distances`` group. A floor contact is recognised from the log's geometry
(:func:`is_floor_contact`); the log does not name the shapes of a pair.

A contact's distance in row i is measured when the step (t_{i-1}, t_i] begins, from the
state at t_{i-1}: it is drawn at t_{i-1}.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
from matplotlib.figure import Figure

from wbc.model.shapes import WORLD_FRAME
from wbc.plots.contact_forces import CONSTRAINTS_GROUP, soft_finger_contacts
from wbc.plots.run_log import RunLog
from wbc.plots.style import new_figure, save_figure, small_legend

DISTANCES_GROUP = "/distances"
SHAPES_GROUP = "/shapes"
#: Agreement [m] between a recorded distance and a point's height above a plane.
FLOOR_TOLERANCE = 1e-8


def _planes(log: RunLog) -> list[tuple[np.ndarray, np.ndarray]]:
    """[(unit normals (T, 3), offsets (T,))] of the log's planes in the world, per row."""
    rows = log.timeline.size
    planes = []
    for shape in log.children(SHAPES_GROUP):
        attrs = log.attrs(f"{SHAPES_GROUP}/{shape}")
        if attrs.get("kind") != "Plane":
            continue
        normal = np.asarray(attrs["normal"], dtype=float)
        offset = float(attrs["offset"])
        frame = str(attrs.get("frame", WORLD_FRAME))
        if frame == WORLD_FRAME or not log.has(f"/frames/{frame}"):
            planes.append((np.tile(normal, (rows, 1)), np.full(rows, offset)))
            continue
        poses = [pin.XYZQUATToSE3(pose) for pose in log.series(f"/frames/{frame}")]
        normals = np.array([pose.rotation @ normal for pose in poses])
        offsets = offset + np.einsum("ij,ij->i", normals, [pose.translation for pose in poses])
        planes.append((normals, offsets))
    return planes


def is_floor_contact(log: RunLog, contact: str) -> bool:
    """Whether soft-finger ``contact`` pairs a shape with one of the log's planes.

    At every row where the contact is active, its recorded point p (on shape a) and
    distance d satisfy nᵀp − o = d (p on the other shape, facing the plane nᵀx = o) or
    nᵀp − o = 0 (the plane is shape a), within :data:`FLOOR_TOLERANCE`; the plane's pose
    is that of the step's start (row i − 1). A contact never active is not recognised.
    """
    prefix = f"{CONSTRAINTS_GROUP}/{contact}"
    active = log.series(f"{prefix}/active").astype(bool) if log.has(f"{prefix}/active") else None
    if active is None or not active[1:].any():
        return False
    rows = np.flatnonzero(active)
    rows = rows[rows >= 1]
    points = log.series(f"{prefix}/point")[rows]
    distances = log.series(f"{prefix}/distance")[rows]
    for normals, offsets in _planes(log):
        heights = np.einsum("ij,ij->i", normals[rows - 1], points) - offsets[rows - 1]
        on_plane = (np.abs(heights - distances) <= FLOOR_TOLERANCE) | (
            np.abs(heights) <= FLOOR_TOLERANCE)
        if on_plane.all():
            return True
    return False


def distance_series(log: RunLog) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """{name: (times [s], distances [m])} of the non-floor contacts and ``/distances``."""
    timeline = log.timeline
    series = {}
    for contact in soft_finger_contacts(log):
        if not is_floor_contact(log, contact):
            distance = log.series(f"{CONSTRAINTS_GROUP}/{contact}/distance")
            series[contact] = (timeline[:-1], distance[1:])
    for name in log.children(DISTANCES_GROUP):
        if log.has(f"{DISTANCES_GROUP}/{name}"):
            series[name] = (timeline, log.series(f"{DISTANCES_GROUP}/{name}"))
    if not series:
        raise log.missing(
            f"{DISTANCES_GROUP}/<name> or a non-floor {CONSTRAINTS_GROUP}/<c>/distance",
            "the distance plot")
    return series


def distances_figure(log: RunLog) -> Figure:
    """The figure of every non-floor distance [m] vs time, with d = 0."""
    series = distance_series(log)
    timeline = log.timeline
    figure = new_figure(log, "distances between shapes")
    ax = figure.subplots()
    for name, (times, distance) in series.items():
        ax.plot(times, distance, lw=1.3, label=name)
    ax.axhline(0.0, color="k", lw=0.8, label="contact (d = 0)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("signed distance [m]")
    ax.set_xlim(timeline[0], timeline[-1])
    ax.grid(alpha=0.3)
    small_legend(ax, loc="best")
    return figure


def plot_distances(log: RunLog, path: str | Path) -> Path:
    """Write the distance plot (:func:`distances_figure`) to ``path``; returns it."""
    return save_figure(distances_figure(log), path)

