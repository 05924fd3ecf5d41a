"""Pure geometry of the overlays: pose conversion, force arrows, outlines on the floor.

The log stores poses as Pinocchio does, ``[x y z qx qy qz qw]`` (quaternion xyzw);
viser takes a position and a quaternion ``wxyz``.
"""

from __future__ import annotations

import numpy as np

from wbc.exceptions import DimensionError


def wxyz_from_xyzw(quaternion: np.ndarray) -> np.ndarray:
    """Reorder quaternions ``[qx qy qz qw]`` → ``[qw qx qy qz]``, shape (..., 4)."""
    quaternion = np.asarray(quaternion, dtype=float)
    if quaternion.shape[-1] != 4:
        raise DimensionError(
            f"quaternions must have 4 entries on the last axis, got {quaternion.shape}"
        )
    return np.roll(quaternion, 1, axis=-1)


def split_pose(pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A logged pose ``[x y z qx qy qz qw]`` as (position [m] (3,), quaternion wxyz (4,))."""
    pose = np.asarray(pose, dtype=float)
    if pose.shape != (7,):
        raise DimensionError(
            f"a pose must have shape (7,) (xyz + quaternion xyzw), got {pose.shape}"
        )
    return pose[:3].copy(), wxyz_from_xyzw(pose[3:])


def force_arrow_segments(
    points: np.ndarray, forces: np.ndarray, metres_per_newton: float, min_force: float = 1e-3
) -> tuple[np.ndarray, np.ndarray]:
    """Arrows from each contact point along its force, of length ``metres_per_newton`` ‖f‖.

    Args:
        points: application points p_k [m], shape (k, 3).
        forces: forces f_k [N], shape (k, 3).
        metres_per_newton: arrow length per unit force [m/N], positive.
        min_force: forces of smaller norm [N] (or not finite) get no arrow.

    Returns:
        (segments (n, 2, 3) [p_k, p_k + s f_k], indices (n,) of the contacts drawn).
    """
    points, forces = np.asarray(points, dtype=float), np.asarray(forces, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3 or forces.shape != points.shape:
        raise DimensionError(
            f"points and forces must both have shape (k, 3), got {points.shape} and {forces.shape}"
        )
    if not metres_per_newton > 0.0:
        raise ValueError(f"metres_per_newton must be positive, got {metres_per_newton}")
    with np.errstate(invalid="ignore"):
        magnitude = np.linalg.norm(forces, axis=1)
        shown = np.flatnonzero(np.isfinite(magnitude) & (magnitude >= min_force)
                               & np.all(np.isfinite(points), axis=1))
    segments = np.empty((shown.size, 2, 3))
    segments[:, 0] = points[shown]
    segments[:, 1] = points[shown] + metres_per_newton * forces[shown]
    return segments, shown


def polygon_outline_segments(vertices: np.ndarray, height: float) -> np.ndarray:
    """Closed outline of a NaN-padded polygon at z = ``height`` [m], shape (n, 2, 3).

    ``vertices`` (K, 2) in order; rows with NaN are padding. Two vertices give one
    segment, one or none give no segment.
    """
    vertices = np.asarray(vertices, dtype=float)
    if vertices.ndim != 2 or vertices.shape[1] != 2:
        raise DimensionError(f"polygon vertices must have shape (K, 2), got {vertices.shape}")
    finite = vertices[np.all(np.isfinite(vertices), axis=1)]
    if finite.shape[0] < 2:
        return np.zeros((0, 2, 3))
    start = np.column_stack([finite, np.full(finite.shape[0], height)])
    end = np.roll(start, -1, axis=0)
    if finite.shape[0] == 2:
        start, end = start[:1], end[:1]
    return np.stack([start, end], axis=1)


def footprint_segments(
    footsteps: np.ndarray, length: float, width: float, height: float
) -> np.ndarray:
    """Outlines of ``length`` × ``width`` [m] rectangles at footsteps (x, y, yaw, ...).

    Args:
        footsteps: rows x [m], y [m], yaw [rad] (further columns ignored), shape (N, ≥3).
        length: extent along the foot's heading [m]; width: across it [m].
        height: z of the outlines [m].

    Returns:
        Segments (4 N, 2, 3), the four sides of footstep i at rows 4 i .. 4 i + 3.
    """
    footsteps = np.asarray(footsteps, dtype=float)
    if footsteps.ndim != 2 or footsteps.shape[1] < 3:
        raise DimensionError(
            f"footsteps must have shape (N, 3+) (x, y, yaw), got {footsteps.shape}"
        )
    corners = 0.5 * np.array(
        [[length, width], [-length, width], [-length, -width], [length, -width]]
    )
    cos, sin = np.cos(footsteps[:, 2]), np.sin(footsteps[:, 2])
    rotation = np.stack([np.stack([cos, -sin], -1), np.stack([sin, cos], -1)], -2)  # (N, 2, 2)
    planar = footsteps[:, None, :2] + np.einsum("nij,cj->nci", rotation, corners)  # (N, 4, 2)
    points = np.concatenate([planar, np.full((*planar.shape[:2], 1), height)], axis=-1)
    return np.stack([points, np.roll(points, -1, axis=1)], axis=2).reshape(-1, 2, 3)
