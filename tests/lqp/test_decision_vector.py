"""DecisionVector: the layout of X = [q̈, w_c, τ] and the generalized force map J_χᵀ."""

from __future__ import annotations

import numpy as np
import pytest

from tests.lqp.conftest import FOOT_POINTS, foot_contacts, standing_configuration
from wbc import ConfigError, DimensionError, UnknownNameError
from wbc.lqp import BilateralClosure, DecisionVector, PointContact


def test_slices_cover_x_once_in_order(icub):
    closure = BilateralClosure("hand", "r_hand_palm", kind="pose")
    layout = DecisionVector(icub, [*foot_contacts(), closure])
    assert layout.size == icub.nv + 8 * 3 + 6 + icub.na
    assert layout.acceleration == slice(0, icub.nv)
    assert layout.wrench("lf1") == slice(icub.nv, icub.nv + 3)
    assert layout.wrench("hand") == slice(icub.nv + 24, icub.nv + 30)
    assert layout.torque == slice(icub.nv + 30, layout.size)
    assert layout.action == slice(icub.nv, layout.size)
    assert layout.wrench_names == (*FOOT_POINTS, "hand")


def test_wrench_map_is_the_transposed_contact_jacobians_and_selection(icub):
    icub.update(standing_configuration(icub), np.zeros(icub.nv))
    layout = DecisionVector(icub, foot_contacts())
    wrench_map = layout.wrench_map()
    for name in FOOT_POINTS:
        columns = layout.wrench(name)
        np.testing.assert_array_equal(
            wrench_map[:, columns.start - icub.nv:columns.stop - icub.nv],
            icub.frame_jacobian(name)[:3].T)
    np.testing.assert_array_equal(wrench_map[:, 24:], icub.selection.T)


def test_split_returns_named_parts(icub):
    layout = DecisionVector(icub, foot_contacts())
    x = np.arange(layout.size, dtype=float)
    acceleration, wrenches, torque = layout.split(x)
    np.testing.assert_array_equal(acceleration, x[:icub.nv])
    np.testing.assert_array_equal(wrenches["rf2"], x[layout.wrench("rf2")])
    np.testing.assert_array_equal(torque, x[-icub.na:])
    with pytest.raises(DimensionError):
        layout.split(x[:-1])


def test_names_are_checked(icub):
    layout = DecisionVector(icub, foot_contacts())
    with pytest.raises(UnknownNameError, match="lf5"):
        layout.wrench("lf5")
    with pytest.raises(ConfigError, match="lf1"):
        DecisionVector(icub, [PointContact("lf1", "lf1"), PointContact("lf1", "lf2")])
