"""RobotModel: the iCub description, cached kinematics and dynamics against finite differences."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from tests.conftest import random_configuration
from wbc import DimensionError, NonFiniteError, UnknownNameError
from wbc.model import RobotModel, example_robot_data_share
from wbc.model.icub import EXTRA_FRAMES, FOOT_CONTACTS, root_on_floor

N_CONFIGURATIONS = 20
FD_STEP = 1e-6
CHECKED_FRAMES = ("l_sole", "r_hand_palm", "head", "rf3", "l_gluteal")


def test_icub_dimensions_and_mass_match_the_packaged_model(icub):
    packaged = example_robot_data_share() / "example-robot-data/robots/icub_description/robots/icub.urdf"
    reference = pin.buildModelFromUrdf(str(packaged), pin.JointModelFreeFlyer())
    assert icub.nq == 39 and icub.nv == 38
    assert icub.na == 32
    assert icub.total_mass == pytest.approx(pin.computeTotalMass(reference), rel=0.01)
    groups = {"leg": 12, "arm": 14, "torso": 3, "neck": 3}
    counted = {
        "leg": sum(n[2:5] in ("hip", "kne", "ank") for n in icub.actuated_joint_names),
        "arm": sum(n[2:] .startswith(("shoulder", "elbow", "wrist")) for n in icub.actuated_joint_names),
        "torso": sum(n.startswith("torso") for n in icub.actuated_joint_names),
        "neck": sum(n.startswith("neck") for n in icub.actuated_joint_names),
    }
    assert counted == groups


def test_icub_limits_come_from_the_description(icub):
    knee = icub.q_slice("l_knee").start
    assert icub.q_min[knee] == pytest.approx(-2.18166)
    assert icub.q_max[knee] == pytest.approx(0.401426)
    assert icub.tau_max[icub.actuated_index("l_wrist_prosup")] == pytest.approx(0.45)
    assert np.all(np.isinf(icub.v_max[:6])) and np.all(icub.v_max[6:] == 100.0)
    assert np.all(np.isinf(icub.q_min[:7]))


def test_selection_matrix_picks_the_actuated_joints(icub):
    s = icub.selection
    assert s.shape == (32, 38)
    assert np.all(s[:, :6] == 0.0)
    assert np.array_equal(s[:, 6:], np.eye(32))


def test_every_extra_frame_exists(icub):
    for name in EXTRA_FRAMES:
        assert icub.has_frame(name), name


def _fd_jacobian_local(robot: RobotModel, q: np.ndarray, frame: str) -> np.ndarray:
    """Central differences of the frame placement through log6 of the relative motion."""
    data = robot.model.createData()
    fid = robot.frame_id(frame)

    def placement(qq):
        pin.framesForwardKinematics(robot.model, data, qq)
        return pin.SE3(data.oMf[fid])

    reference = placement(q)
    columns = []
    for i in range(robot.nv):
        dv = np.zeros(robot.nv)
        dv[i] = FD_STEP
        plus = reference.actInv(placement(pin.integrate(robot.model, q, dv)))
        minus = reference.actInv(placement(pin.integrate(robot.model, q, -dv)))
        columns.append((pin.log6(plus).vector - pin.log6(minus).vector) / (2 * FD_STEP))
    return np.column_stack(columns)


def test_frame_jacobians_equal_finite_differences(icub, rng):
    for _ in range(N_CONFIGURATIONS):
        q = random_configuration(icub, rng)
        icub.update(q, np.zeros(icub.nv))
        for frame in CHECKED_FRAMES[:2]:
            local = _fd_jacobian_local(icub, q, frame)
            np.testing.assert_allclose(icub.frame_jacobian(frame, "local"), local, atol=1e-6)
            rotation = icub.frame_placement(frame).rotation
            aligned = np.vstack([rotation @ local[:3], rotation @ local[3:]])
            np.testing.assert_allclose(icub.frame_jacobian(frame), aligned, atol=1e-6)


def _along_velocity(robot: RobotModel, q: np.ndarray, v: np.ndarray, h: float, quantity):
    """Central difference in time of ``quantity(model)`` along q(t) = q ⊕ t v, v constant."""
    values = []
    for t in (h, -h):
        robot.update(pin.integrate(robot.model, q, t * v), v)
        values.append(quantity(robot))
    robot.update(q, v)
    return (values[0] - values[1]) / (2 * h)


def test_drifts_equal_the_time_derivative_of_jacobian_times_velocity(icub, rng):
    for _ in range(N_CONFIGURATIONS):
        q = random_configuration(icub, rng)
        v = rng.normal(size=icub.nv)
        icub.update(q, v)
        for frame in CHECKED_FRAMES:
            expected = _along_velocity(icub, q, v, 1e-5, lambda r: r.frame_jacobian(frame) @ v)
            np.testing.assert_allclose(icub.frame_drift(frame), expected, atol=1e-5 * (1 + np.abs(expected).max()))
        expected = _along_velocity(icub, q, v, 1e-5, lambda r: r.com_jacobian() @ v)
        np.testing.assert_allclose(icub.com_drift(), expected, atol=1e-6 * (1 + np.abs(expected).max()))


def test_spatial_drift_is_the_classical_one_less_omega_cross_v(icub, rng):
    """J̇ q̇ of the spatial velocity: classical drift − ω × v, checked by finite differences."""
    for _ in range(N_CONFIGURATIONS):
        q = random_configuration(icub, rng)
        v = rng.normal(size=icub.nv)
        icub.update(q, v)
        for frame in CHECKED_FRAMES:
            linear, angular = icub.frame_velocity(frame)[:3], icub.frame_velocity(frame)[3:]
            classical = icub.frame_drift(frame)
            spatial = icub.frame_spatial_drift(frame)
            np.testing.assert_allclose(spatial[:3], classical[:3] - np.cross(angular, linear),
                                       atol=1e-10 * (1 + np.abs(classical).max()))
            np.testing.assert_allclose(spatial[3:], classical[3:], atol=1e-12)


def test_mass_matrix_inverse_is_the_inverse_of_the_mass_matrix(icub, rng):
    for _ in range(N_CONFIGURATIONS):
        icub.update(random_configuration(icub, rng), rng.normal(size=icub.nv))
        inverse = icub.mass_matrix_inverse
        np.testing.assert_array_equal(inverse, inverse.T)
        np.testing.assert_allclose(inverse, np.linalg.inv(icub.mass_matrix), rtol=0,
                                   atol=1e-10 * np.abs(inverse).max())


def test_com_jacobian_equals_finite_differences(icub, rng):
    for _ in range(N_CONFIGURATIONS):
        q = random_configuration(icub, rng)
        icub.update(q, np.zeros(icub.nv))
        jacobian = icub.com_jacobian().copy()
        columns = []
        for i in range(icub.nv):
            dv = np.zeros(icub.nv)
            dv[i] = FD_STEP
            ends = []
            for sign in (1, -1):
                icub.update(pin.integrate(icub.model, q, sign * dv), np.zeros(icub.nv))
                ends.append(icub.com())
            columns.append((ends[0] - ends[1]) / (2 * FD_STEP))
        np.testing.assert_allclose(jacobian, np.column_stack(columns), atol=1e-6)


def test_mass_matrix_is_symmetric_positive_definite(icub, rng):
    smallest = []
    for _ in range(N_CONFIGURATIONS):
        icub.update(random_configuration(icub, rng), np.zeros(icub.nv))
        m = icub.mass_matrix
        np.testing.assert_array_equal(m, m.T)
        smallest.append(np.linalg.eigvalsh(m).min())
        np.testing.assert_allclose(icub.mass_matrix_inverse @ m, np.eye(icub.nv), atol=1e-8)
    assert min(smallest) > 1e-6


def test_equation_of_motion_matches_rnea(icub, rng):
    data = icub.model.createData()
    for _ in range(N_CONFIGURATIONS):
        q = random_configuration(icub, rng)
        v, a = rng.normal(size=icub.nv), rng.normal(size=icub.nv)
        icub.update(q, v)
        rnea = pin.rnea(icub.model, data, q, v, a)
        np.testing.assert_allclose(icub.mass_matrix @ a + icub.nonlinear_effects, rnea, atol=1e-9)
        # n = N q̇ − g with g the generalized gravity force (right-hand side, Eq. 1.39)
        np.testing.assert_allclose(
            icub.coriolis_matrix @ v - icub.gravity_force, icub.nonlinear_effects, atol=1e-9
        )
        np.testing.assert_allclose(
            icub.gravity_force, -pin.computeGeneralizedGravity(icub.model, data, q), atol=1e-12
        )


def test_task_inertia_of_the_root_is_the_inverse_mobility(icub, rng):
    icub.update(random_configuration(icub, rng), np.zeros(icub.nv))
    jacobian = icub.frame_jacobian("l_hand_palm")[:3]
    expected = np.linalg.inv(jacobian @ np.linalg.inv(icub.mass_matrix) @ jacobian.T)
    np.testing.assert_allclose(icub.task_inertia(jacobian), expected, rtol=1e-8)


def test_foot_contact_points_on_the_floor_form_the_thesis_rectangles(icub):
    icub.update(icub.configuration(root=root_on_floor()), np.zeros(icub.nv))
    for sole, points in FOOT_CONTACTS.items():
        corners = np.array([icub.frame_position(p) for p in points])
        np.testing.assert_allclose(corners[:, 2], 0.0, atol=1e-4)
        edges = np.roll(corners, -1, axis=0) - corners
        lengths = np.linalg.norm(edges, axis=1)
        np.testing.assert_allclose(sorted(lengths), [0.054, 0.054, 0.13, 0.13], atol=1e-6)
        for k in range(4):  # right angles
            assert abs(edges[k] @ edges[(k + 1) % 4]) < 1e-9
        centre = corners.mean(axis=0)
        np.testing.assert_allclose(centre, icub.frame_position(sole), atol=1e-9)
        long_axis = corners[0] - corners[3]  # front minus back: the robot faces −x
        assert long_axis[0] < -0.129


def test_neutral_pose_soles_are_under_the_root(icub):
    icub.update(icub.neutral(), np.zeros(icub.nv))
    for sole in FOOT_CONTACTS:
        assert icub.frame_position(sole)[2] == pytest.approx(-0.5975, abs=1e-4)
    assert icub.frame_position("l_sole")[1] < 0.0 < icub.frame_position("r_sole")[1]


def test_unknown_names_are_reported_with_suggestions(icub):
    with pytest.raises(UnknownNameError, match=r"unknown frame 'l_sol'.*'l_sole'"):
        icub.frame_id("l_sol")
    with pytest.raises(UnknownNameError, match=r"unknown joint 'l_kne'.*'l_knee'"):
        icub.v_slice("l_kne")
    with pytest.raises(UnknownNameError, match="actuated joint 'root_joint'"):
        icub.actuated_index("root_joint")
    with pytest.raises(UnknownNameError, match="'l_knees'"):
        icub.configuration({"l_knees": 0.1})
    with pytest.raises(UnknownNameError, match="unknown joint 'elbow'"):
        RobotModel(icub.model, actuated_joints=["elbow"])


def test_malformed_states_are_rejected_naming_the_vector(icub):
    with pytest.raises(DimensionError, match=r"q must have shape \(39,\), got \(38,\)"):
        icub.update(np.zeros(38), np.zeros(38))
    with pytest.raises(DimensionError, match=r"v must have shape \(38,\)"):
        icub.update(icub.neutral(), np.zeros(39))
    v = np.zeros(38)
    v[7] = np.nan
    with pytest.raises(NonFiniteError, match=r"v has non-finite entries at indices \[7\]"):
        icub.update(icub.neutral(), v)
    with pytest.raises(DimensionError, match=r"jacobian must have shape \(m, 38\)"):
        icub.update(icub.neutral(), np.zeros(38))
        icub.task_inertia(np.zeros((3, 7)))


def test_queries_before_update_fail_clearly():
    robot = RobotModel.icub()
    with pytest.raises(RuntimeError, match="update"):
        robot.com()


def test_update_with_the_same_state_keeps_the_cache(icub, rng):
    q, v = random_configuration(icub, rng), rng.normal(size=icub.nv)
    icub.update(q, v)
    jacobian = icub.frame_jacobian("l_sole")
    icub.update(q.copy(), v.copy())
    assert icub.frame_jacobian("l_sole") is jacobian
    v[0] += 1e-3
    icub.update(q, v)
    assert icub.frame_jacobian("l_sole") is not jacobian


def test_gravity_sets_the_generalized_gravity_force(icub):
    weightless = RobotModel(icub.model, gravity=(0.0, 0.0, 0.0))
    weightless.update(weightless.neutral(), np.zeros(weightless.nv))
    np.testing.assert_allclose(weightless.gravity_force, 0.0, atol=1e-12)
    icub.update(icub.neutral(), np.zeros(icub.nv))
    # on the free flyer, the gravity force is the weight along −z of the world
    assert icub.gravity_force[2] == pytest.approx(-9.81 * icub.total_mass)
