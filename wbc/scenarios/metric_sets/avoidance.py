"""§3.3: obstacle avoidance, fixed (Figs. 3.12-3.14) or moving (Figs. 3.15-3.16).

The pairs are the config's ``controller.avoidance`` pairs (measured also when
``avoid_obstacles`` is false), their signed distance taken with
:func:`~wbc.model.shapes.model_shape_distance` on the world's state after every step and
at the start. The hands are the frame tasks on the pairs' frames; the obstacle contacts,
the simulator's contacts against an avoided object (none but the moving board's).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError
from wbc.model.shapes import model_shape_distance
from wbc.scenarios.control import avoided_pairs
from wbc.scenarios.metric_sets import register
from wbc.scenarios.metric_sets.board import hand_errors, hand_tasks

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment


@register
class AvoidanceMetrics:
    """§3.3 (module docstring). Lengths [m], speeds [m/s], forces [N], times [s].

    ``min_distances``: {pair: smallest distance}; ``min_distance`` (and its time) over
    every pair; ``margin_violation``: the largest margin − distance (≤ 0: the margin held);
    ``final_hand_error``/``hand_min_error``: the largest hand distance to its goal at the
    end / its smallest over the run; ``final_hand_speed``: the fastest hand at the end (a
    stuck hand is far from its goal and still); ``obstacle_contact_force``/``_distance``:
    the largest normal force and smallest distance of the obstacle contacts (0 and +inf
    without such contacts).
    """

    name = "avoidance"
    names = ("min_distances", "min_distance", "min_distance_time", "margin_violation",
             "final_hand_error", "hand_min_error", "final_hand_speed", "obstacle_contact_force",
             "obstacle_contact_distance")

    def __init__(self, run: Experiment) -> None:
        config = run.config
        if not config.controller.avoidance:
            raise ConfigError("the avoidance metrics need 'controller.avoidance' pairs (to run "
                              "without the constraint, keep them and set "
                              "'controller.avoid_obstacles: false')")
        self.pairs = avoided_pairs(config, run.scene.shapes)
        self.margins = {a.name: a.margin for a in config.controller.avoidance}
        frames = tuple(dict.fromkeys(a.frame for a in config.controller.avoidance))
        self.tasks = hand_tasks(run, frames)
        obstacles = {a.obstacle for a in config.controller.avoidance}
        self.contacts = [run.scene.contacts[n] for g in config.simulation.contacts
                         if g.against in obstacles for n in g.contact_names()]
        self.minimum = dict.fromkeys(self.pairs, math.inf)
        self.closest, self.closest_time = math.inf, float(run.world.t)
        self.violation = -math.inf
        self.hand_min_error = math.inf
        self.contact_force, self.contact_distance = 0.0, math.inf
        self._measure(run)

    def _measure(self, run: Experiment) -> None:
        for name, (shape_a, shape_b) in self.pairs.items():
            distance = model_shape_distance(run.model, shape_a, shape_b).distance
            self.minimum[name] = min(self.minimum[name], distance)
            self.violation = max(self.violation, self.margins[name] - distance)
            if distance < self.closest:
                self.closest, self.closest_time = distance, float(run.world.t)
        self.errors = hand_errors(run, self.tasks)
        self.hand_min_error = min(self.hand_min_error, max(self.errors))

    def update(self, run: Experiment) -> None:
        self._measure(run)
        for contact in self.contacts:
            self.contact_force = max(self.contact_force, contact.normal_force)
            self.contact_distance = min(self.contact_distance, contact.distance)

    def result(self, run: Experiment) -> dict:
        model = run.model
        speeds = [float(np.linalg.norm(model.frame_velocity(task.frame, "local_world_aligned")[:3]))
                  for task in self.tasks.values()]
        return {
            "min_distances": dict(self.minimum),
            "min_distance": self.closest,
            "min_distance_time": self.closest_time,
            "margin_violation": self.violation,
            "final_hand_error": max(self.errors),
            "hand_min_error": self.hand_min_error,
            "final_hand_speed": max(speeds),
            "obstacle_contact_force": self.contact_force,
            "obstacle_contact_distance": self.contact_distance,
        }
