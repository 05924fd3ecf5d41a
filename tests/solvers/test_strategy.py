"""What both strategies check before solving: levels, sizes, parameters."""

from __future__ import annotations

import numpy as np
import pytest

from wbc import DimensionError
from wbc.solvers import (
    Constraints,
    HierarchicalStrategy,
    Objective,
    QPError,
    SolverSettings,
    WeightedStrategy,
)

STRATEGIES = [WeightedStrategy, HierarchicalStrategy]
SETTINGS = SolverSettings("daqp")


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_levels_must_be_sequences_of_objectives(strategy):
    task = Objective(np.eye(3), np.zeros(3), name="task")
    with pytest.raises(QPError, match=r"wrap it as \[\[objective\]\]"):
        strategy().solve(task, None, SETTINGS)
    with pytest.raises(QPError, match="level 1 must be a sequence of Objectives"):
        strategy().solve([[task], task], None, SETTINGS)
    with pytest.raises(QPError, match="level 0 holds a ndarray, expected Objective"):
        strategy().solve([[np.eye(3)]], None, SETTINGS)
    with pytest.raises(QPError, match="constraints must be a Constraints block or None"):
        strategy().solve([[task]], {"A": np.eye(3)}, SETTINGS)
    with pytest.raises(QPError, match="number of variables is unknown"):
        strategy().solve([[]], None, SETTINGS)


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_sizes_must_agree_and_name_the_level_and_objective(strategy):
    wide = Objective(np.eye(4), np.zeros(4), name="wide")
    with pytest.raises(DimensionError, match="level 1, objective 'wide': A has 4 columns, "
                                             "expected n = 3"):
        strategy().solve([[Objective(np.eye(3), np.zeros(3))], [wide]], Constraints(3), SETTINGS)


@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("keyword, value", [("regularization", -1.0),
                                            ("regularization", "small"),
                                            ("rank_tolerance", 0.0), ("rank_tolerance", 1.5),
                                            ("rank_tolerance", "tiny")])
def test_bad_parameters_are_refused(strategy, keyword, value):
    with pytest.raises(QPError, match=keyword if keyword == "rank_tolerance" else "regularization"):
        strategy(**{keyword: value})
