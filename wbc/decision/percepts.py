"""Raw percepts of the world (thesis Table 4.1), measured each step from a run.

Distances [m], angles [rad]. The names are those the rules files use:

=================  ==========================================================================
dGlutealChair      smallest distance of the buttock points to the chair's geometry (10 if none)
dKnees             |l_knee| + |r_knee|: 0 with straight legs, ≈ 2.8 seated
dHandBox           smallest distance of the grasp points to their box points (10 if no box)
dHandBoxRate       its time derivative [m/s] (negative while the hands approach)
dCoMinCH           signed distance of the CoM's floor projection to the support polygon
dCapture           signed distance of the capture point c + ċ/ω₀ (LIPM, ω₀ = √(g/h)) to the
                   support polygon: the CoM can be stopped with the ZMP inside when ≥ 0 (§4.2.3)
boxHeight          height of the box above its initial height
rootX, rootY       pelvis position on the floor; feetX, feetY: mid-feet point; boxX, boxY
time               the run's time [s]
=================  ==========================================================================

The actions add their own states (isWalking, isStepping, hasGrabbed, hasArrived,
stepCompletion, ProblemGrab, …) and the mission its constants (GetBox, …).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from wbc.model.shapes import Point, shape_distance

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment

FAR = 10.0
RAW_PERCEPTS: tuple[str, ...] = (
    "dGlutealChair", "dKnees", "dHandBox", "dHandBoxRate", "dCoMinCH", "dCapture", "boxHeight",
    "rootX", "rootY", "feetX", "feetY", "boxX", "boxY", "time",
)


class RawPercepts:
    """Measures :data:`RAW_PERCEPTS` on ``run`` (an :class:`~wbc.scenarios.Experiment`).

    Args:
        run: the experiment (model updated at the current state when :meth:`measure` runs).
        chair, box: object names (None: absent).
        seat_points: buttock frames; grasp: {hand frame: box frame} pairs for dHandBox.
        feet: frames of the feet's support points (polygon of dCoMinCH, dCapture, mid-feet).
    """

    def __init__(self, run: Experiment, *, chair: str | None = None, box: str | None = None,
                 seat_points: Sequence[str] = ("l_gluteal", "r_gluteal"),
                 grasp: dict[str, str] | None = None,
                 feet: Sequence[str] = ("lf1", "lf2", "lf3", "lf4", "rf1", "rf2", "rf3", "rf4"),
                 knees: Sequence[str] = ("l_knee", "r_knee")) -> None:
        self.run, self.chair, self.box = run, chair, box
        self.seat_points = tuple(seat_points)
        self.grasp = dict(grasp or {})
        self.feet = tuple(feet)
        model = run.model
        self.knees = [model.q_slice(k).start for k in knees]
        self.box_height0 = float(model.frame_position(box)[2]) if box else 0.0
        self._previous: tuple[float, float] | None = None
        self.gravity = float(np.linalg.norm(model.model.gravity.linear))

    def measure(self) -> dict[str, float]:
        run, model = self.run, self.run.model
        q = run.world.q
        percepts = {"time": float(run.world.t),
                    "dKnees": float(sum(abs(q[i]) for i in self.knees))}
        percepts["dGlutealChair"] = self._seat_distance()
        distance = self._hand_box_distance()
        percepts["dHandBox"] = distance
        t = percepts["time"]
        rate = 0.0
        if self._previous is not None and t > self._previous[0]:
            rate = (distance - self._previous[1]) / (t - self._previous[0])
        self._previous = (t, distance)
        percepts["dHandBoxRate"] = rate
        corners = np.array([model.frame_position(f) for f in self.feet])
        from wbc.model.support import SupportPolygon

        polygon = SupportPolygon.from_points(corners)
        com, velocity = model.com(), model.com_velocity()
        percepts["dCoMinCH"] = float(polygon.signed_distance(com[:2]))
        height = max(float(com[2] - corners[:, 2].mean()), 1e-3)
        capture = com[:2] + velocity[:2] / math.sqrt(self.gravity / height)
        percepts["dCapture"] = float(polygon.signed_distance(capture))
        middle = corners[:, :2].mean(axis=0)
        percepts["feetX"], percepts["feetY"] = float(middle[0]), float(middle[1])
        percepts["rootX"], percepts["rootY"] = float(q[0]), float(q[1])
        if self.box:
            box = model.frame_position(self.box)
            percepts["boxX"], percepts["boxY"] = float(box[0]), float(box[1])
            percepts["boxHeight"] = float(box[2]) - self.box_height0
        else:
            percepts["boxX"] = percepts["boxY"] = FAR
            percepts["boxHeight"] = 0.0
        return percepts

    def _seat_distance(self) -> float:
        if not self.chair:
            return FAR
        shape = self.run.scene.shapes[self.chair]
        model = self.run.model
        pose = model.frame_placement(shape.frame)
        return min(shape_distance(Point(f, f), model.frame_placement(f), shape, pose).distance
                   for f in self.seat_points)

    def _hand_box_distance(self) -> float:
        if not self.grasp:
            return FAR
        model = self.run.model
        return min(float(np.linalg.norm(model.frame_position(h) - model.frame_position(b)))
                   for h, b in self.grasp.items())
