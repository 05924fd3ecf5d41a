"""Metric sets of the chapter-3 experiments (wbc.scenarios.metric_sets): board, avoidance."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.scenarios.metric_sets.board import BoardMetrics, first_phase, running_median


def test_a_running_median_removes_a_one_step_impulse_and_keeps_a_plateau():
    force = np.array([0.0, 0.0, 3.0, 0.4, 0.4, 0.4, 0.4, 0.0, 0.0])
    filtered = running_median(force, 5)
    assert filtered.shape == force.shape
    assert filtered.max() == pytest.approx(0.4)
    np.testing.assert_allclose(filtered[3:6], 0.4)


def test_the_first_phase_of_a_mask_ends_at_its_first_gap():
    mask = np.array([False, True, True, True, False, False, True, True])
    assert first_phase(mask) == (1, 3)
    assert first_phase(np.zeros(4, dtype=bool)) is None
    assert first_phase(np.array([True, True])) == (0, 1)


def test_the_return_time_runs_from_the_contact_end_to_the_last_exit_from_tolerance():
    metrics = BoardMetrics.__new__(BoardMetrics)  # the helper needs no run
    times = np.arange(10) * 0.1
    forces = np.array([0, 1, 1, 0, 0, 0, 0, 0, 0, 0], dtype=float)
    errors = np.array([0, 0.01, 0.02, 0.01, 0.004, 0.001, 0.003, 0.001, 0.0, 0.0])
    # contact ends at row 2; the error last exceeds 2 mm at row 6, so it settles at row 7
    assert metrics._return_time(times, forces, errors, 2) == pytest.approx(0.5)
    # a new contact at row 5, before the hands settle: no return
    again = forces.copy()
    again[5] = 1.0
    assert np.isnan(metrics._return_time(times, again, errors, 2))


def test_the_avoidance_metrics_without_pairs_say_how_to_run_without_the_constraint():
    from tests.scenarios.conftest import standing_document
    from wbc.config import parse_config
    from wbc.exceptions import ConfigError
    from wbc.scenarios import Experiment

    document = standing_document(duration=0.02, outputs={"metrics": ["avoidance"]}, expect={})
    experiment = Experiment(parse_config(document, "no_pairs.yaml"))
    with pytest.raises(ConfigError, match="avoid_obstacles: false"):
        experiment.run(plots=False)
