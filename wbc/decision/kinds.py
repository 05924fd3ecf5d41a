"""Action kinds by name: what ``kind:`` of a rules file's action builds (Table 4.3)."""

from __future__ import annotations

from wbc.decision.actions import Action, Balance, GetUp, MakeStep, Reposition, Walk
from wbc.decision.manipulation import Carry, Grab, Lift, Release
from wbc.decision.pushing import Push

KINDS: dict[str, type[Action]] = {
    "balance": Balance, "stand": Action, "sit": Action, "walk": Walk, "get_up": GetUp,
    "grab": Grab, "lift": Lift, "carry": Carry, "make_step": MakeStep, "release": Release,
    "push": Push, "reposition": Reposition,
}
