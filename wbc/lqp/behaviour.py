"""Controllers with behaviours: a behaviour acts on the controller before each step.

A behaviour (e.g. :class:`wbc.tasks.walking.Walking`) has ``update(t, controller)``
and may open or close the controller's contacts (the walking's contact schedule).
:class:`BehaviourController` has the ``update(q, v, t) -> τ`` protocol of a controller.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import numpy as np

from wbc.exceptions import ConfigError
from wbc.lqp.controller import LQPController


@runtime_checkable
class Behaviour(Protocol):
    def update(self, t: float, controller: LQPController) -> object: ...


class BehaviourController:
    """An :class:`LQPController` whose behaviours run before each of its steps.

    Args:
        controller: the LQP controller (its tasks must include the behaviours' tasks).
        behaviours: updated in order at each step, with the step's time.
    """

    def __init__(self, controller: LQPController, behaviours: Sequence[Behaviour]) -> None:
        if not isinstance(controller, LQPController):
            raise ConfigError(
                f"controller must be an LQPController, got {type(controller).__name__}")
        for behaviour in behaviours:
            if not isinstance(behaviour, Behaviour):
                raise ConfigError(
                    f"a behaviour needs update(t, controller), got {type(behaviour).__name__}")
        self.controller = controller
        self.behaviours = tuple(behaviours)
        self.name = controller.name

    def update(self, q: np.ndarray, v: np.ndarray, t: float) -> np.ndarray:
        """τ [N·m] (na,): the behaviours act at ``t``, then the controller steps."""
        for behaviour in self.behaviours:
            behaviour.update(t, self.controller)
        return self.controller.update(q, v, t)
