"""The rules file of the decision engine: fuzzy percepts, goals, actions (thesis §4.1.4).

Rules and thresholds are data, not code::

    percepts:                  # fuzzy percepts (Table 4.2), rules over raw ones (Table 4.1)
      isSitting: "LIN(1.2, dKnees, 2.4)"
      isNear: "LIN(0.45, dHandBox, 0.30)"
    goals:                     # Table 4.4: desire = adequacy · opportunity
      - {name: to_grab, action: grab, adequacy: "GetBox AND NOT hasGrabbed", opportunity: isNear}
    actions:                   # Table 4.3: kind, children tasks with β, options of the kind
      grab: {kind: grab, tasks: {l_hand: 0.1, r_hand: 0.1}, options: {...}}

An experiment file points at it (``decision.rules``) and gives the mission (constant
fuzzy values such as ``GetBox: 1``) and the names of the scene's box and chair.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from wbc.exceptions import ConfigError

Name = Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_.\-]+$")]


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


class GoalConfig(_Section):
    name: Name
    action: Name
    adequacy: str | float = 1.0
    opportunity: str | float = 1.0
    parameters: dict[str, Any] = {}


class ActionConfig(_Section):
    """``kind``: the behaviour (what it does with its goal's parameters); ``tasks``: {task: β}."""

    kind: Literal["balance", "stand", "sit", "walk", "get_up", "grab", "lift", "carry",
                  "make_step", "release", "push", "reposition"]
    tasks: dict[Name, Annotated[float, Field(ge=0.0)]] = {}
    options: dict[str, Any] = {}


class RulesConfig(_Section):
    percepts: dict[Name, str | float] = {}
    goals: Annotated[list[GoalConfig], Field(min_length=1)]
    actions: dict[Name, ActionConfig]
    #: an action acts (e.g. starts a walk) only when its interest exceeds this
    threshold: Annotated[float, Field(gt=0.0, lt=1.0)] = 0.5


def load_rules(path: str | Path) -> RulesConfig:
    """Read and validate a rules file (errors name the file and the key path)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as error:
        raise ConfigError(f"{path}: cannot read the rules file ({error.strerror})") from None
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: not valid YAML: {error}") from None
    try:
        return RulesConfig.model_validate(data)
    except ValidationError as error:
        lines = []
        for item in error.errors(include_url=False)[:8]:
            key = ".".join(str(p) for p in item["loc"])
            lines.append(f"{path}: {key}: {item['msg']}")
        raise ConfigError("invalid rules file:\n  " + "\n  ".join(lines)) from None
