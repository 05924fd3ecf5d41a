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
                   (c: the CoM of the robot and of what it carries; see :meth:`loaded_com`)
dFeetBox           horizontal distance of the mid-feet point to the box (10 if no box): the
                   distance robot/box (Table 4.2), which reaching does not change
boxHeight          height of the box above its initial height
rootX, rootY       pelvis position on the floor; feetX, feetY: mid-feet point; boxX, boxY;
                   comX, comY: the CoM of the robot and its load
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
from wbc.model.support import SupportPolygon

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment

FAR = 10.0
RAW_PERCEPTS: tuple[str, ...] = (
    "dGlutealChair", "dKnees", "dHandBox", "dHandBoxRate", "dCoMinCH", "dCapture", "dFeetBox",
    "boxHeight",
    "rootX", "rootY", "feetX", "feetY", "boxX", "boxY", "comX", "comY", "time",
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
        # moving objects: (frame of their centre of mass, mass [kg], the simulator's closures
        # that may hold it and contacts that may support it, if free)
        self.objects: list[tuple[str, float, list[str], list[str]]] = []
        for obj in run.config.environment.objects:
            if obj.joint == "fixed":
                continue
            frames = {obj.name, *obj.frames}
            free = obj.joint == "free"
            holds = [c.name for c in run.config.simulation.closures
                     if free and (c.frame in frames or c.other_frame in frames)]
            supports = [name for group in run.config.simulation.contacts if free
                        for frame, name in zip(group.frames, group.contact_names())
                        if frame in frames]
            self.objects.append((obj.geometry.frame or obj.name, float(obj.mass), holds,
                                 supports))

    def carried_share(self, mass: float, holds: list[str], supports: list[str]) -> float:
        """The share of a free object's weight the robot carries [-]: none unless one of its
        closures holds it, else what its own contacts (on a table) do not bear."""
        scene = self.run.scene
        if not any(scene.closures[c].is_enabled() for c in holds):
            return 0.0
        borne = sum(scene.contacts[c].normal_force for c in supports)
        return min(max(1.0 - borne / (mass * self.gravity), 0.0), 1.0)

    def loaded_com(self) -> tuple[np.ndarray, np.ndarray]:
        """CoM [m] (3,) and its velocity [m/s] (3,) of the robot and of what it carries.

        The model's CoM is that of every body: a box resting on a table, or a door on its
        hinge, weighs on the table or the hinge, not on the robot's feet. Each moving object
        counts by the share of its weight the robot carries (:meth:`carried_share`).
        """
        model = self.run.model
        mass = model.total_mass
        moment, momentum = mass * model.com(), mass * model.com_velocity()
        for name, object_mass, holds, supports in self.objects:
            left_out = object_mass * (1.0 - self.carried_share(object_mass, holds, supports))
            moment -= left_out * model.frame_position(name)
            momentum -= left_out * model.frame_velocity(name)[:3]
            mass -= left_out
        return moment / mass, momentum / mass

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
        polygon = SupportPolygon.from_points(corners)
        com, velocity = self.loaded_com()
        percepts["dCoMinCH"] = float(polygon.signed_distance(com[:2]))
        percepts["comX"], percepts["comY"] = float(com[0]), float(com[1])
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
            percepts["dFeetBox"] = float(np.hypot(box[0] - middle[0], box[1] - middle[1]))
        else:
            percepts["boxX"] = percepts["boxY"] = FAR
            percepts["boxHeight"] = 0.0
            percepts["dFeetBox"] = FAR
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
