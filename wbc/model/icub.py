"""Named frames of the project's iCub (``robots/icub.urdf``) and its standing pose."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

#: Four contact points per foot, corners of a 0.13 m × 0.054 m rectangle on the sole.
FOOT_CONTACTS: dict[str, tuple[str, ...]] = {
    "l_sole": ("lf1", "lf2", "lf3", "lf4"),
    "r_sole": ("rf1", "rf2", "rf3", "rf4"),
}
#: Contact frames under the buttocks (z: outward normal), for sitting on a seat.
SEAT_CONTACTS: tuple[str, ...] = ("l_gluteal", "r_gluteal")
#: Grasp frame in each palm (z: outward palm normal).
PALMS: tuple[str, ...] = ("l_hand_palm", "r_hand_palm")
#: Two handle points per hand, 3 cm apart along the fingers.
HAND_HANDLES: dict[str, tuple[str, ...]] = {
    "l_hand": ("l_hand_handle1", "l_hand_handle2"),
    "r_hand": ("r_hand_handle1", "r_hand_handle2"),
}
#: Height of the root above the soles in the neutral pose (legs straight) [m].
SOLE_DEPTH = 0.5975

EXTRA_FRAMES: tuple[str, ...] = (
    *FOOT_CONTACTS["l_sole"],
    *FOOT_CONTACTS["r_sole"],
    *SEAT_CONTACTS,
    *PALMS,
    *HAND_HANDLES["l_hand"],
    *HAND_HANDLES["r_hand"],
)


def root_on_floor(height: float = SOLE_DEPTH) -> pin.SE3:
    """Root placement with the soles of the neutral pose on z = 0 (robot facing −x)."""
    return pin.SE3(np.eye(3), np.array([0.0, 0.0, height]))
