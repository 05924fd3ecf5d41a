"""Shared fixtures: robots and random states."""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before Pinocchio's OpenMP runtime starts

import numpy as np
import pinocchio as pin
import pytest

from wbc.model import RobotModel


@pytest.fixture(scope="session")
def icub() -> RobotModel:
    return RobotModel.icub()


def random_configuration(robot: RobotModel, rng: np.random.Generator) -> np.ndarray:
    """Random q within the joint limits, root anywhere near the origin with any orientation."""
    q = robot.neutral()
    lower, upper = robot.q_min.copy(), robot.q_max.copy()
    finite = np.isfinite(lower) & np.isfinite(upper)
    q[finite] = rng.uniform(lower[finite], upper[finite])
    if robot.has_free_flyer:
        quat = rng.normal(size=4)
        q[:7] = np.r_[rng.uniform(-1, 1, 3), quat / np.linalg.norm(quat)]
    free = ~finite
    if robot.has_free_flyer:
        free[:7] = False
    q[free] = rng.uniform(-1, 1, free.sum())
    return q


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20121210)


def log6(placement: pin.SE3) -> np.ndarray:
    return pin.log6(placement).vector
