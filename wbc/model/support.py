"""Zero moment point of a set of point contact forces, and the support polygon.

The ZMP (§2.3.4.2, after Vukobratović) on the horizontal plane z = h is the point
about which the contact forces have no horizontal moment. With the total force
f = Σ f_k and moment m = Σ p_k × f_k about the world origin:

    z_x = (h f_x − m_y) / f_z,      z_y = (h f_y + m_x) / f_z

It exists only while the total normal force f_z is positive. For coplanar contacts
on that plane it is the centre of pressure and lies in the convex hull of the
points carrying load: the support polygon.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from wbc.exceptions import DimensionError, NoSupportError, NonFiniteError


def _points_array(name: str, values, columns: tuple[int, ...]) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.ndim != 2 or array.shape[1] not in columns or array.shape[0] == 0:
        expected = " or ".join(f"(k, {c})" for c in columns)
        raise DimensionError(f"{name} must have shape {expected} with k ≥ 1, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise NonFiniteError(f"{name} has non-finite entries")
    return array


def zmp_from_point_forces(points, forces, height: float = 0.0) -> np.ndarray:
    """ZMP [m] on the plane z = ``height`` of point forces, shape (2,).

    Args:
        points: application points p_k in the world [m], shape (k, 3).
        forces: forces f_k applied at them in the world [N], shape (k, 3).
        height: height h of the horizontal plane [m].

    Raises:
        NoSupportError: if the total normal force Σ f_z is not positive.
    """
    points = _points_array("points", points, (3,))
    forces = _points_array("forces", forces, (3,))
    if points.shape != forces.shape:
        raise DimensionError(f"points {points.shape} and forces {forces.shape} must match")
    total = forces.sum(axis=0)
    if not total[2] > 0.0:
        raise NoSupportError(f"total normal force must be positive for a ZMP, got {total[2]:.6g} N")
    moment = np.cross(points, forces).sum(axis=0)
    return np.array(
        [(height * total[0] - moment[1]) / total[2], (height * total[1] + moment[0]) / total[2]]
    )


class SupportPolygon:
    """Convex hull of the contact points on the floor, in the horizontal plane.

    Vertices are counter-clockwise. A degenerate support (one point, or collinear
    points: a foot's edge) has no interior: its signed distance is never positive.

    Args:
        vertices: the hull's vertices [m], shape (n, 2), counter-clockwise.
    """

    def __init__(self, vertices: np.ndarray) -> None:
        self.vertices = _points_array("vertices", vertices, (2,))
        following = np.roll(self.vertices, -1, axis=0)
        self._edge_start = self.vertices
        self._edge = following - self.vertices
        lengths = np.linalg.norm(self._edge, axis=1)
        self._degenerate = self.vertices.shape[0] < 3
        if not self._degenerate:
            # inward unit normals of a counter-clockwise polygon: edge rotated by +90°
            self._inward = np.column_stack([-self._edge[:, 1], self._edge[:, 0]]) / lengths[:, None]

    @classmethod
    def from_points(cls, points) -> SupportPolygon:
        """Convex hull of ``points`` [m], shape (k, 2) or (k, 3) (z is dropped)."""
        planar = _points_array("points", points, (2, 3))[:, :2]
        unique = np.unique(planar.round(12), axis=0)
        if unique.shape[0] >= 3:
            try:
                hull = ConvexHull(unique)
            except QhullError:  # collinear points: fall through to a segment
                pass
            else:
                return cls(unique[hull.vertices])
        if unique.shape[0] == 1:
            return cls(unique)
        centred = unique - unique.mean(axis=0)
        direction = np.linalg.svd(centred, full_matrices=False)[2][0]
        along = centred @ direction
        return cls(unique[[int(np.argmin(along)), int(np.argmax(along))]])

    @property
    def centroid(self) -> np.ndarray:
        """Area centroid [m], shape (2,) (mean of the vertices for a degenerate support)."""
        if self._degenerate:
            return self.vertices.mean(axis=0)
        x, y = self.vertices.T
        x_next, y_next = np.roll(x, -1), np.roll(y, -1)
        cross = x * y_next - x_next * y
        area = 0.5 * cross.sum()
        return np.array([((x + x_next) * cross).sum(), ((y + y_next) * cross).sum()]) / (6.0 * area)

    @property
    def area(self) -> float:
        """Area [m²] (0 for a degenerate support)."""
        if self._degenerate:
            return 0.0
        x, y = self.vertices.T
        return float(0.5 * (x * np.roll(y, -1) - np.roll(x, -1) * y).sum())

    def _boundary_distance(self, planar: np.ndarray) -> np.ndarray:
        """Euclidean distance [m] from points (n, 2) to the polygon's boundary, shape (n,)."""
        relative = planar[:, None, :] - self._edge_start[None, :, :]
        squared = np.einsum("ij,ij->i", self._edge, self._edge)
        with np.errstate(invalid="ignore", divide="ignore"):
            along = np.einsum("nij,ij->ni", relative, self._edge)
            ratio = np.where(squared > 0.0, along / squared, 0.0)
        ratio = np.clip(ratio, 0.0, 1.0)
        gap = relative - ratio[:, :, None] * self._edge[None, :, :]
        return np.sqrt(np.einsum("nij,nij->ni", gap, gap)).min(axis=1)

    def signed_distance(self, p) -> float | np.ndarray:
        """Distance [m] from ``p`` to the polygon's boundary, positive inside.

        ``p`` is one point, shape (2,) or (3,), or several, shape (n, 2) or (n, 3).
        """
        array = np.asarray(p, dtype=float)
        single = array.ndim == 1
        planar = _points_array("p", array[None, :] if single else array, (2, 3))[:, :2]
        distance = self._boundary_distance(planar)
        if not self._degenerate:
            relative = planar[:, None, :] - self._edge_start[None]
            offsets = np.einsum("nij,ij->ni", relative, self._inward)
            inside = np.all(offsets >= 0.0, axis=1)
            distance = np.where(inside, offsets.min(axis=1), -distance)
        else:
            distance = -distance
        return float(distance[0]) if single else distance

    def contains(self, p, margin: float = 0.0) -> bool | np.ndarray:
        """Whether ``p`` is inside the polygon shrunk by ``margin`` [m] (grown if negative)."""
        distance = self.signed_distance(p)
        return distance >= margin if isinstance(distance, np.ndarray) else bool(distance >= margin)

    def __repr__(self) -> str:
        return f"SupportPolygon({self.vertices.shape[0]} vertices, area={self.area:.4g} m²)"
