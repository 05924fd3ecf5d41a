"""Constraints: equalities, inequalities and bounds, validated and stackable."""

from __future__ import annotations

import numpy as np
import pytest

from wbc import DimensionError, NonFiniteError
from wbc.solvers import Constraints, QPError


def test_blocks_stack_rows_in_order_and_intersect_bounds(rng):
    n = 4
    first = Constraints(n, A=rng.normal(size=(2, n)), b=rng.normal(size=2),
                        lb=np.array([-1.0, -np.inf, 0.0, -2.0]), name="first")
    second = Constraints(n, G=rng.normal(size=(3, n)), h=rng.normal(size=3),
                         lb=np.array([-2.0, -5.0, 0.5, -np.inf]),
                         ub=np.array([1.0, np.inf, 2.0, 3.0]), name="second")
    third = Constraints(n, A=rng.normal(size=(1, n)), b=rng.normal(size=1),
                        G=rng.normal(size=(1, n)), h=rng.normal(size=1),
                        ub=np.array([0.5, 4.0, np.inf, 3.5]), name="third")
    stacked = Constraints.stack([first, second, third], name="all")
    np.testing.assert_array_equal(stacked.A, np.vstack([first.A, third.A]))
    np.testing.assert_array_equal(stacked.b, np.concatenate([first.b, third.b]))
    np.testing.assert_array_equal(stacked.G, np.vstack([second.G, third.G]))
    np.testing.assert_array_equal(stacked.h, np.concatenate([second.h, third.h]))
    np.testing.assert_array_equal(stacked.lb, [-1.0, -5.0, 0.5, -2.0])
    np.testing.assert_array_equal(stacked.ub, [0.5, 4.0, 2.0, 3.0])
    assert (stacked.n_eq, stacked.n_ineq, stacked.name) == (3, 4, "all")


def test_stack_of_nothing_needs_n():
    empty = Constraints.stack([], n=3)
    assert empty.n == 3 and empty.A is None and empty.G is None and empty.lb is None
    with pytest.raises(QPError, match="no blocks and no n"):
        Constraints.stack([])


def test_stack_rejects_blocks_of_another_size():
    with pytest.raises(DimensionError, match="constraint block 'small' has n = 2, expected 3"):
        Constraints.stack([Constraints(3), Constraints(2, name="small")])


def test_violation_is_the_largest_residual(rng):
    n = 3
    block = Constraints(n, A=np.array([[1.0, 1.0, 0.0]]), b=np.array([1.0]),
                        G=np.array([[0.0, 0.0, 1.0]]), h=np.array([0.5]),
                        lb=np.zeros(n), ub=np.ones(n))
    assert block.violation(np.array([0.5, 0.5, 0.5])) == 0.0
    assert block.violation(np.array([0.5, 0.8, 0.5])) == pytest.approx(0.3)   # equality
    assert block.violation(np.array([0.5, 0.5, 0.9])) == pytest.approx(0.4)   # inequality
    assert block.violation(np.array([1.7, -0.7, 0.0])) == pytest.approx(0.7)  # both bounds


def test_errors_name_the_block_and_the_field():
    with pytest.raises(DimensionError, match=r"constraint block 'contacts': G must have shape "
                                             r"\(m, 4\), got \(2, 3\)"):
        Constraints(4, G=np.zeros((2, 3)), h=np.zeros(2), name="contacts")
    with pytest.raises(DimensionError,
                       match=r"constraint block 'eom': b must have shape \(2,\), got \(3,\)"):
        Constraints(4, A=np.zeros((2, 4)), b=np.zeros(3), name="eom")
    with pytest.raises(QPError, match="constraint block 'eom': A is given without b"):
        Constraints(4, A=np.zeros((2, 4)), name="eom")
    with pytest.raises(QPError, match="h is given without G"):
        Constraints(4, h=np.zeros(2))
    with pytest.raises(QPError, match="n must be a positive integer"):
        Constraints(0)


def test_infinite_values_are_allowed_only_on_the_free_side_of_a_bound():
    n = 2
    Constraints(n, lb=[-np.inf, 0.0], ub=[np.inf, 1.0])
    with pytest.raises(NonFiniteError, match=r"'limits': lb has 1 non-finite entries \(at 1\)"):
        Constraints(n, lb=[0.0, np.inf], name="limits")
    with pytest.raises(NonFiniteError, match="ub has 1 non-finite entries"):
        Constraints(n, ub=[-np.inf, 1.0])
    with pytest.raises(NonFiniteError, match="lb has 1 non-finite"):
        Constraints(n, lb=[np.nan, 0.0])
    with pytest.raises(NonFiniteError, match="h has 1 non-finite"):
        Constraints(n, G=np.eye(n), h=[np.inf, 0.0])


def test_variables_with_equal_bounds_become_equalities():
    block = Constraints(3, A=np.array([[1.0, 1.0, 1.0]]), b=np.array([2.0]),
                        lb=np.array([0.0, 0.5, -1.0]), ub=np.array([1.0, 0.5, np.inf]),
                        name="open contact")
    fixed = block.with_fixed_variables_as_equalities()
    np.testing.assert_array_equal(fixed.A, [[1.0, 1.0, 1.0], [0.0, 1.0, 0.0]])
    np.testing.assert_array_equal(fixed.b, [2.0, 0.5])
    np.testing.assert_array_equal(fixed.lb, [0.0, -np.inf, -1.0])
    np.testing.assert_array_equal(fixed.ub, [1.0, np.inf, np.inf])
    assert fixed.name == "open contact"
    x = np.array([0.7, 0.5, 0.8])
    assert fixed.violation(x) == block.violation(x) == pytest.approx(0.0, abs=1e-15)
    free = Constraints(2, lb=np.zeros(2), ub=np.ones(2))
    assert free.with_fixed_variables_as_equalities() is free


def test_other_equalities_keep_the_rest_of_the_block_and_are_checked(rng):
    block = Constraints(3, A=np.eye(3)[:1], b=[1.0], G=np.ones((1, 3)), h=[2.0],
                        lb=np.full(3, -1.0), ub=np.full(3, 4.0), name="box")
    other = block.with_equalities(np.eye(3)[1:], np.array([0.5, 0.25]))
    assert other.n_eq == 2 and other.name == "box" and other.G is block.G
    np.testing.assert_array_equal(other.lb, block.lb)
    assert block.with_equalities(None, None).A is None
    with pytest.raises(DimensionError):
        block.with_equalities(np.eye(3)[1:], np.zeros(3))
    with pytest.raises(NonFiniteError):
        block.with_equalities(np.full((1, 3), np.nan), np.zeros(1))


def test_the_magnitude_of_eliminated_data_is_kept_and_sets_the_relative_scale():
    from wbc.solvers.two_stage import _data_magnitude

    block = Constraints(2, A=np.eye(2)[:1], b=[3.0], lb=[-1.0, -1.0], ub=[1.0, 1.0],
                        magnitude=278.0)
    assert block.with_equalities(None, None).magnitude == 278.0
    assert block.with_fixed_variables_as_equalities().magnitude == 278.0
    assert Constraints.stack([block, Constraints(2)]).magnitude == 278.0
    assert _data_magnitude(block) == 278.0 and _data_magnitude(Constraints(2, b=None)) == 1.0
    with pytest.raises(QPError, match="magnitude"):
        Constraints(2, magnitude=-1.0)


def test_loosened_rows_contain_the_point_and_only_near_rows_move():
    G = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    block = Constraints(2, A=np.array([[1.0, -1.0]]), b=np.array([0.5]), G=G,
                        h=np.array([1.0, 5.0, 1.0]), lb=np.array([0.0, -1.0]),
                        ub=np.array([2.0, 1.0]), name="limits")
    x = np.array([1.0 + 1e-10, 0.5])  # violates row 0 by 1e-10, on row 2's far side
    loosened = block.loosened_to(x, margin=1e-9)
    np.testing.assert_array_equal(loosened.h[1], 5.0)  # far from x: unchanged
    assert loosened.h[0] == pytest.approx(1.0 + 1e-10 + 1e-9, abs=1e-15)
    assert loosened.h[2] == pytest.approx(1.5 + 1e-10 + 1e-9, abs=1e-15)
    np.testing.assert_array_equal(loosened.lb, block.lb)
    np.testing.assert_array_equal(loosened.ub, block.ub)
    assert np.all(loosened.G @ x < loosened.h)  # x is strictly inside
    np.testing.assert_array_equal(loosened.A, block.A)  # equalities are kept
    np.testing.assert_array_equal(loosened.b, block.b)
    at_bound = block.loosened_to(np.array([2.0, -1.0]), margin=1e-9)
    assert at_bound.ub[0] == 2.0 + 1e-9 and at_bound.lb[1] == -1.0 - 1e-9
    assert at_bound.name == "limits"


def test_loosened_to_checks_the_point():
    block = Constraints(2, G=np.eye(2), h=np.ones(2), name="limits")
    with pytest.raises(DimensionError, match="limits"):
        block.loosened_to(np.zeros(3))
    with pytest.raises(NonFiniteError, match="limits"):
        block.loosened_to(np.array([np.nan, 0.0]))
