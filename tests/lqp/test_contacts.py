"""Contacts and closures: the inscribed linearised cone (Eq. 2.10) and their rows over X (Eq. 2.8)."""

from __future__ import annotations

import numpy as np
import pytest

from tests.lqp.conftest import standing_configuration
from wbc import ConfigError, UnknownNameError
from wbc.lqp import (
    BilateralClosure,
    DecisionVector,
    PointContact,
    friction_cone_facets,
    friction_cone_generators,
)


def _in_true_cone(force, normal, mu, slack=1e-12):
    normal_part = force @ normal
    tangential = np.linalg.norm(force - normal_part * normal)
    return tangential <= mu * normal_part + slack


@pytest.mark.parametrize("npan", [3, 4, 8, 16])
@pytest.mark.parametrize("normal", [(0, 0, 1), (0.3, -0.2, 0.9)])
def test_linearised_cone_is_inscribed(npan, normal, rng):
    mu = 1.5
    normal = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
    facets = friction_cone_facets(mu, normal, npan)
    generators = friction_cone_generators(mu, normal, npan)
    assert facets.shape == (npan, 3)
    # every generator lies on the true cone and satisfies every facet
    for generator in generators:
        tangential = np.linalg.norm(generator - (generator @ normal) * normal)
        assert tangential == pytest.approx(mu * (generator @ normal), rel=1e-12)
        assert np.all(facets @ generator <= 1e-12)
    # each generator is on two facets (an edge of the polyhedral cone)
    assert np.all(np.sum(np.abs(facets @ generators.T) < 1e-12, axis=0) == 2)
    # any force the facets admit is in the true cone (inscribed)
    forces = rng.normal(size=(2000, 3)) * [1.0, 1.0, 1.0] + 2.0 * normal
    admitted = forces[np.all(forces @ facets.T <= 0.0, axis=1)]
    assert len(admitted) > 100
    assert all(_in_true_cone(f, normal, mu) for f in admitted)
    # and the cone is not much smaller: facet midpoints are at μ cos(π/npan) of the axis
    midpoint = (generators[0] + generators[1]) / 2
    ratio = np.linalg.norm(midpoint - (midpoint @ normal) * normal) / (midpoint @ normal)
    assert ratio == pytest.approx(mu * np.cos(np.pi / npan), rel=1e-12)


def test_closed_contact_rows_follow_eq_2_10(icub):
    icub.update(standing_configuration(icub), np.random.default_rng(3).normal(size=icub.nv))
    contact = PointContact("lf1", "lf1", mu=0.8)
    layout = DecisionVector(icub, [contact])
    contact.bind(icub, layout)
    assert (contact.equality_count(), contact.inequality_count()) == (3, 8)
    A, b = np.zeros((3, layout.size)), np.zeros(3)
    contact.write_equalities(icub, layout, A, b)
    np.testing.assert_array_equal(A[:, :icub.nv], icub.frame_jacobian("lf1")[:3])
    assert np.all(A[:, icub.nv:] == 0.0)
    velocity = icub.frame_velocity("lf1")
    np.testing.assert_allclose(b, -(icub.frame_drift("lf1")[:3] - np.cross(velocity[3:], velocity[:3])))
    G, h = np.zeros((8, layout.size)), np.zeros(8)
    contact.write_inequalities(icub, layout, G, h)
    np.testing.assert_array_equal(G[:, layout.wrench("lf1")], friction_cone_facets(0.8, np.array([0, 0, 1.0])))
    assert np.all(h == 0.0)


def test_contact_rows_of_a_rotating_foot_stay_consistent(icub):
    """The four points of a spinning foot: spatial drifts are one rigid field (rank 6)."""
    q = standing_configuration(icub)
    v = np.zeros(icub.nv)
    v[3:6] = [0.3, -0.2, 0.5]  # the whole robot (feet included) spins
    icub.update(q, v)
    contacts = [PointContact(n, n) for n in ("lf1", "lf2", "lf3", "lf4")]
    layout = DecisionVector(icub, contacts)
    A, b = np.zeros((12, layout.size)), np.zeros(12)
    for i, contact in enumerate(contacts):
        contact.write_equalities(icub, layout, A[3 * i:3 * i + 3], b[3 * i:3 * i + 3])
    jacobian = A[:, :icub.nv]
    solution = np.linalg.lstsq(jacobian, b, rcond=None)[0]
    assert np.linalg.matrix_rank(jacobian, tol=1e-9) == 6
    assert np.max(np.abs(jacobian @ solution - b)) < 1e-12  # consistent
    classical = -np.concatenate([icub.frame_drift(c.frame)[:3] for c in contacts])
    residual = jacobian @ np.linalg.lstsq(jacobian, classical, rcond=None)[0] - classical
    assert np.max(np.abs(residual)) > 1e-4  # what the classical drift would ask


def test_open_contact_keeps_its_columns_with_zero_force(icub):
    contact = PointContact("lf1", "lf1", closed=False)
    layout = DecisionVector(icub, [contact])
    assert (contact.equality_count(), contact.inequality_count()) == (0, 0)
    lower, upper = np.full(layout.size, -np.inf), np.full(layout.size, np.inf)
    contact.tighten_bounds(icub, layout, lower, upper)
    assert np.all(lower[layout.wrench("lf1")] == 0.0) and np.all(upper[layout.wrench("lf1")] == 0.0)
    contact.close()
    assert contact.equality_count() == 3


@pytest.mark.parametrize("kind, rows", [("position", 3), ("pose", 6)])
def test_closure_rows_are_the_relative_jacobian_and_drift(icub, kind, rows):
    icub.update(standing_configuration(icub), np.random.default_rng(4).normal(size=icub.nv))
    closure = BilateralClosure("hands", "l_hand_palm", "r_hand_palm", kind=kind)
    layout = DecisionVector(icub, [closure])
    closure.bind(icub, layout)
    A, b = np.zeros((rows, layout.size)), np.zeros(rows)
    closure.write_equalities(icub, layout, A, b)
    relative = icub.frame_jacobian("l_hand_palm")[:rows] - icub.frame_jacobian("r_hand_palm")[:rows]
    np.testing.assert_allclose(A[:, :icub.nv], relative)
    drift = icub.frame_drift("l_hand_palm")[:rows] - icub.frame_drift("r_hand_palm")[:rows]
    np.testing.assert_allclose(b, -drift)
    assert layout.wrench("hands").stop - layout.wrench("hands").start == rows


def test_bad_contact_definitions_fail_early(icub):
    with pytest.raises(ConfigError, match="npan"):
        PointContact("c", "lf1", npan=2)
    with pytest.raises(ConfigError, match="mu"):
        PointContact("c", "lf1", mu=-1.0)
    with pytest.raises(ConfigError, match="normal"):
        PointContact("c", "lf1", normal=(0, 0, 0))
    with pytest.raises(ConfigError, match="kind"):
        BilateralClosure("c", "lf1", kind="hinge")
    contact = PointContact("c", "lf9")
    with pytest.raises(UnknownNameError, match="lf9"):
        contact.bind(icub, DecisionVector(icub, [contact]))
