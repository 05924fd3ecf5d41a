"""Formalisms X and χ (§3.5.1, Fig. 3.21) and the task-space representation (§3.5.2, Fig. 3.22).

The thesis's sequences — the stand-up with transitional tasks, the walk with the root
task, the grab — with cvxopt at 1e-10: the torques of χ, computed on the states of the
X run, differ from X's by less than 1 % on average over the run (Fig. 3.21 right plots
the average torque error). Measured: walk ≤ 1.6e-9 at every step; stand-up 4e-4 on
average, 1.1 % at one step (t = 0.93 s, as the seat-force tasks start to rise: both
formalisms minimise their own regularisation ‖X‖² or ‖χ‖², which decides the
directions the tiny transition weights leave free — daqp gives the same 1.1 %, so it is
not the solver's tolerance). The four cases
(K_H, K_N) ∈ {(I, I), (Λ, √Λ⁻¹)} × {X, χ} each run the whole experiment and meet its
criteria. The timing figures come from ``benchmarks/formalisms.py`` and
``benchmarks/task_space.py`` (timing is not a test).
"""

from __future__ import annotations

import pytest

from tests.scenarios.conftest import CONFIGS
from wbc.scenarios.comparison import relative_torque_difference, run_in_lockstep, variant

SEQUENCES = [name for name in ("standup_soft", "walking_pelvis_spine", "grab") if name in CONFIGS]


@pytest.mark.parametrize("name", SEQUENCES)
def test_the_formalisms_agree_within_one_percent_at_1e_10(name):
    options = dict(backend="cvxopt", tolerance=1e-10, duration=1.5)
    full = variant(CONFIGS[name], formalism="full", **options)
    action = variant(CONFIGS[name], formalism="action", **options)
    records = run_in_lockstep(full, {"action": action})
    assert records["reference"].failures == 0 and records["action"].failures == 0
    difference = relative_torque_difference(records["action"].torques, records["reference"].torques)
    assert difference.mean() < 0.01
    assert difference.max() < 0.02


@pytest.mark.parametrize("formalism", ["full", "action"])
@pytest.mark.parametrize("task_space", [False, True], ids=["identity", "task-space"])
@pytest.mark.parametrize("name", SEQUENCES)
def test_each_representation_and_formalism_completes_the_sequence(name, task_space, formalism):
    experiment = variant(CONFIGS[name], formalism=formalism, task_space=task_space)
    result = experiment.run(None)
    assert result.error is None and result.metrics["qp_failures"] == 0
    failed = {k: c for k, c in result.checks.items() if not c["passed"]}
    assert not failed
