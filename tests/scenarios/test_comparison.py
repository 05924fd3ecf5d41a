"""Variants of an experiment at identical states (wbc.scenarios.comparison)."""

from __future__ import annotations

import numpy as np

from tests.scenarios.conftest import CONFIGS
from wbc.scenarios.comparison import relative_torque_difference, run_in_lockstep, variant


def test_variants_change_what_they_say():
    config = variant(CONFIGS["walking_pelvis_spine"], formalism="action", backend="quadprog",
                     tolerance=1e-9, task_space=True, duration=0.1).config
    assert (config.controller.formalism, config.controller.backend) == ("action", "quadprog")
    assert config.controller.tolerance == 1e-9 and config.duration == 0.1
    assert all((t.homogenization, t.normalization) == ("inertia", "inverse_inertia")
               for t in config.tasks)
    assert (config.walking.homogenization, config.walking.normalization) == (
        "inertia", "inverse_inertia")


def test_lockstep_variants_compute_on_the_reference_states():
    reference = variant(CONFIGS["standing"], duration=0.2)
    same = variant(CONFIGS["standing"], duration=0.2)
    other = variant(CONFIGS["standing"], formalism="action", duration=0.2)
    records = run_in_lockstep(reference, {"same": same, "action": other})
    assert len(records["reference"].torque) == 20
    np.testing.assert_array_equal(same.world.q, reference.world.q)
    # the same controller on the same states gives the same torques, bit for bit
    np.testing.assert_array_equal(records["same"].torques, records["reference"].torques)
    difference = relative_torque_difference(records["action"].torques, records["reference"].torques)
    assert difference.max() < 1e-6 and records["action"].failures == 0
