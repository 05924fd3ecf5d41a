"""Bilateral closures between two frames (Eq. 2.8).

A closure holds frame a on frame b (or on the world): no relative translation
(``kind="position"``, a ball-and-socket joint, 3 wrench entries) or no relative
motion at all (``kind="pose"``, a weld, 6 entries [force; moment]). With
LOCAL_WORLD_ALIGNED Jacobians J_a, J_b (the rows of the kind) the closure reads

    (J_a − J_b) q̈ + (J̇_a − J̇_b) q̇ = 0,

and its wrench w acts on a (−w on b): generalized force (J_a − J_b)ᵀ w. An open
closure transmits nothing (w = 0) and constrains nothing.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError
from wbc.lqp.constraint import Interaction
from wbc.model.shapes import WORLD_FRAME

if TYPE_CHECKING:
    from wbc.lqp.decision_vector import DecisionVector
    from wbc.model import RobotModel

CLOSURE_KINDS = {"position": 3, "pose": 6}


class BilateralClosure(Interaction):
    """Frame ``frame`` held on ``other_frame`` (default: the world).

    Args:
        name: closure name (its wrench is reported under it).
        frame: model frame a (on the robot or an object).
        other_frame: model frame b, or ``"universe"`` for the world.
        kind: ``"position"`` (3 rows) or ``"pose"`` (6 rows).
        closed: initial state.
    """

    def __init__(
        self,
        name: str,
        frame: str,
        other_frame: str = WORLD_FRAME,
        *,
        kind: str = "position",
        closed: bool = True,
    ) -> None:
        super().__init__(name, closed)
        if kind not in CLOSURE_KINDS:
            raise ConfigError(f"closure {name!r}: kind must be one of {tuple(CLOSURE_KINDS)}, got {kind!r}")
        if frame == WORLD_FRAME:
            raise ConfigError(f"closure {name!r}: frame must be a model frame; the world goes in other_frame")
        if frame == other_frame:
            raise ConfigError(f"closure {name!r}: frame and other_frame are both {frame!r}")
        self.frame = frame
        self.other_frame = other_frame
        self.kind = kind

    @property
    def wrench_size(self) -> int:
        return CLOSURE_KINDS[self.kind]

    def bind(self, model: RobotModel, layout: DecisionVector) -> None:
        for frame in (self.frame, self.other_frame):
            if frame != WORLD_FRAME:
                model.frame_id(frame)

    def _rows(self, model: RobotModel, frame: str, kind: str) -> np.ndarray | None:
        if frame == WORLD_FRAME:
            return None
        if kind == "J":
            return model.frame_jacobian(frame, "local_world_aligned")[: self.wrench_size]
        return model.frame_drift(frame, "local_world_aligned")[: self.wrench_size]

    def jacobian(self, model: RobotModel) -> np.ndarray:
        """J_a − J_b [k × nv]."""
        own = self._rows(model, self.frame, "J")
        other = self._rows(model, self.other_frame, "J")
        return own if other is None else own - other

    def drift(self, model: RobotModel) -> np.ndarray:
        """(J̇_a − J̇_b) q̇ [k]."""
        own = self._rows(model, self.frame, "drift")
        other = self._rows(model, self.other_frame, "drift")
        return own if other is None else own - other

    def equality_count(self) -> int:
        return self.wrench_size if self.closed else 0

    def write_equalities(self, model, layout, matrix, vector) -> None:
        """[J_a − J_b 0] X = −(J̇_a − J̇_b) q̇."""
        matrix[:, layout.acceleration] = self.jacobian(model)
        np.negative(self.drift(model), out=vector)

    def __repr__(self) -> str:
        state = "closed" if self.closed else "open"
        return f"BilateralClosure({self.name!r}, {self.frame!r} on {self.other_frame!r}, {self.kind}, {state})"
