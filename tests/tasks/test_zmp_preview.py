"""ZMP preview control (Eq. 2.44) on the linear inverted pendulum, its references and task."""

from __future__ import annotations

import numpy as np
import pytest

import wbc.tasks.zmp_preview as zmp_preview
from wbc.exceptions import ConfigError, DimensionError, NonFiniteError
from wbc.tasks import ConstantZMP, SinusoidalZMP, ZMPPreviewController, ZMPPreviewTask
from tests.tasks.conftest import PointLayout
from wbc.model.icub import root_on_floor

HEIGHT = 0.5  # [m], close to the iCub's CoM height
PERIODS = (0.01, 0.005)


class StepZMP:
    """x jumps from 0 to ``size`` [m] at ``at`` [s]."""

    def __init__(self, size: float, at: float) -> None:
        self.size, self.at = size, at

    def window(self, t, n, dt):
        times = t + dt * np.arange(1, n + 1)
        return np.column_stack([np.where(times >= self.at, self.size, 0.0), np.zeros(n)])


def run_lipm(controller, reference, duration):
    """The LIPM driven by the controller from rest: times, CoM x/y, ZMP x/y after each step."""
    state = np.zeros((3, 2))
    steps = int(round(duration / controller.dt))
    times, com, zmp = np.empty(steps), np.empty((steps, 2)), np.empty((steps, 2))
    for k in range(steps):
        t = k * controller.dt
        window = reference.window(t, controller.n_preview, controller.dt)
        state = controller.step(state, controller.first_jerk(state, window))
        times[k], com[k], zmp[k] = t + controller.dt, state[0], controller.zmp(state)
    return times, com, zmp


@pytest.mark.parametrize("dt", PERIODS)
def test_matrices_predict_the_zmp_of_the_discrete_lipm(dt, rng):
    controller = ZMPPreviewController(dt, HEIGHT, horizon=0.3)
    state = rng.normal(size=(3, 2))
    jerk = rng.normal(scale=5.0, size=(controller.n_preview, 2))
    rolled, zmp = state, np.empty((controller.n_preview, 2))
    for i in range(controller.n_preview):
        rolled = controller.step(rolled, jerk[i])
        zmp[i] = rolled[0] - HEIGHT / 9.81 * rolled[2]  # Eq. 2.43
    predicted = controller.state_to_zmp @ state + controller.jerk_to_zmp @ jerk
    assert np.allclose(predicted, zmp, atol=1e-12)
    prediction = controller.predict(state, zmp)
    lipm_zmp = prediction.com - HEIGHT / 9.81 * prediction.com_acceleration
    assert np.allclose(prediction.zmp, lipm_zmp, atol=1e-12)


def test_jerks_solve_the_regularised_least_squares_of_eq_2_44(rng):
    controller = ZMPPreviewController(0.01, HEIGHT)
    state, reference = rng.normal(size=(3, 2)), rng.normal(scale=0.05, size=(170, 2))
    jerks = controller.jerks(state, reference)
    pu, px = controller.jerk_to_zmp, controller.state_to_zmp
    gradient = pu.T @ (px @ state + pu @ jerks - reference) + controller.jerk_weight * jerks
    assert np.abs(gradient).max() < 1e-9 * np.abs(pu.T @ reference).max()
    assert np.allclose(controller.first_jerk(state, reference), jerks[0], rtol=1e-9, atol=1e-9)
    assert np.allclose(
        controller.next_acceleration(state, reference), state[2] + 0.01 * jerks[0], atol=1e-12
    )


@pytest.mark.parametrize("dt", PERIODS)
def test_a_step_of_the_reference_is_previewed(dt):
    controller = ZMPPreviewController(dt, HEIGHT)
    times, com, zmp = run_lipm(controller, StepZMP(0.05, at=2.5), duration=4.5)
    in_view = times + controller.horizon >= 2.5  # the step is inside the preview window
    assert np.abs(com[~in_view, 0]).max() == 0.0
    started = times[np.abs(com[:, 0]) > 1e-4][0]
    assert 2.5 - controller.horizon < started < 2.5 - 0.5  # the CoM leaves long before the step
    # the ZMP first moves back (the non-minimum phase of the LIPM), then follows the step
    assert zmp[times < 2.5, 0].min() < -1e-4  # measured −0.16 mm
    assert np.abs(zmp[times > 3.5, 0] - 0.05).max() < 1e-3
    assert abs(com[-1, 0] - 0.05) < 1e-3
    assert zmp[:, 0].max() < 0.05 * 1.01  # no overshoot beyond 1 %
    assert np.abs(com[:, 1]).max() == 0.0  # axes are independent


@pytest.mark.parametrize("dt", PERIODS)
def test_the_zmp_of_the_lipm_tracks_a_sinusoid(dt):
    controller = ZMPPreviewController(dt, HEIGHT)
    reference = SinusoidalZMP(0.02, 1.0, "y")
    times, com, zmp = run_lipm(controller, reference, duration=5.0)
    error = (zmp - reference.at(times))[times > 1.0]
    assert np.sqrt(np.mean(error[:, 1] ** 2)) < 3e-4  # measured 0.15 mm
    assert np.abs(error[:, 0]).max() == 0.0
    # the CoM swings in phase with a smaller amplitude: 0.02 / (1 + ω² h / g)
    expected = 0.02 / (1 + (2 * np.pi) ** 2 * HEIGHT / 9.81)
    assert np.abs(com[times > 1.0, 1]).max() == pytest.approx(expected, rel=0.03)


def test_constant_matrices_are_computed_once(monkeypatch):
    controller = ZMPPreviewController(0.01, HEIGHT)
    gain = controller.gain

    def refuse(*args, **kwargs):
        raise AssertionError("the gain was factorised again")

    monkeypatch.setattr(zmp_preview, "cho_factor", refuse)
    monkeypatch.setattr(zmp_preview, "cho_solve", refuse)
    run_lipm(controller, SinusoidalZMP(0.02, 1.0, "y"), duration=0.5)
    controller.jerks(np.zeros((3, 2)), np.zeros((170, 2)))
    assert controller.gain is gain


@pytest.mark.parametrize(
    "options, field",
    [
        ({"dt": 0.0}, "dt"),
        ({"dt": -0.01}, "dt"),
        ({"com_height": 0.0}, "com_height"),
        ({"com_height": np.nan}, "com_height"),
        ({"horizon": 0.01}, "horizon"),
        ({"horizon": -1.0}, "horizon"),
        ({"jerk_weight": 0.0}, "jerk_weight"),
        ({"gravity": -9.81}, "gravity"),
    ],
)
def test_bad_parameters_are_rejected(options, field):
    arguments = {"dt": 0.01, "com_height": HEIGHT} | options
    with pytest.raises(ConfigError, match=field):
        ZMPPreviewController(**arguments)


def test_bad_states_and_references_are_rejected():
    controller = ZMPPreviewController(0.01, HEIGHT)
    with pytest.raises(DimensionError, match=r"zmp_reference must have shape \(170, 2\)"):
        controller.jerks(np.zeros((3, 2)), np.zeros((169, 2)))
    with pytest.raises(DimensionError, match="state"):
        controller.next_acceleration(np.zeros(3), np.zeros((170, 2)))
    with pytest.raises(NonFiniteError, match="zmp_reference"):
        controller.first_jerk(np.zeros((3, 2)), np.full((170, 2), np.nan))


def test_references_sample_the_future_and_hold_their_values():
    sine = SinusoidalZMP(0.02, 1.0, "x", center=(0.1, -0.2), start=0.5)
    window = sine.window(0.5, 4, 0.25)  # t = 0.75, 1.0, 1.25, 1.5
    assert np.allclose(window, [[0.12, -0.2], [0.1, -0.2], [0.08, -0.2], [0.1, -0.2]], atol=1e-12)
    assert np.allclose(sine.window(0.0, 2, 0.1), [[0.1, -0.2]] * 2)
    assert np.allclose(ConstantZMP([0.3, 0.1]).window(7.0, 3, 0.01), [[0.3, 0.1]] * 3)
    with pytest.raises(ConfigError, match="axis"):
        SinusoidalZMP(0.02, 1.0, "z")
    with pytest.raises(ConfigError, match="period"):
        SinusoidalZMP(0.02, 0.0)
    with pytest.raises(ConfigError, match="ZMP point"):
        ConstantZMP([0.0, 0.0, 0.0])


# --- the task ----------------------------------------------------------------------------


class PointMass:
    """The CoM alone, realising a fraction ``efficacy`` of the commanded acceleration."""

    def __init__(self, efficacy: float = 1.0) -> None:
        self.position, self.velocity = np.array([0.0, 0.0, HEIGHT]), np.zeros(3)
        self.efficacy = efficacy

    def com(self):
        return self.position

    def com_velocity(self):
        return self.velocity

    def apply(self, acceleration, dt):
        acceleration = np.r_[self.efficacy * acceleration, 0.0]
        self.position = self.position + dt * self.velocity + 0.5 * dt**2 * acceleration
        self.velocity = self.velocity + dt * acceleration


def lipm_zmp_error(task, body, reference, dt, duration=5.0):
    """RMS of (c − h/g c̈) − z_ref after the first second, the CoM driven by ``task``."""
    errors = []
    for k in range(int(round(duration / dt))):
        t = k * dt
        acceleration = task.desired_acceleration(body, t)
        assert np.array_equal(task.desired_acceleration(body, t), acceleration)  # once per t
        zmp = body.com()[:2] - HEIGHT / 9.81 * body.efficacy * acceleration
        if t > 1.0:
            errors.append(zmp - reference.at(t))
        body.apply(acceleration, dt)
    return np.sqrt(np.mean(np.square(errors), axis=0))


@pytest.mark.parametrize("efficacy", [1.0, 0.8])
@pytest.mark.parametrize("tracking, gains", [("measured", {}), ("model", {"kp": 20.0})])
def test_the_task_swings_a_point_mass_in_closed_loop(tracking, gains, efficacy):
    reference = SinusoidalZMP(0.02, 1.0, "y")
    controller = ZMPPreviewController(0.01, HEIGHT)
    task = ZMPPreviewTask("zmp", controller, reference, tracking=tracking, **gains)
    rms = lipm_zmp_error(task, PointMass(efficacy), reference, 0.01)
    # exact acceleration: a few tenths of a mm; 20 % of it lost: still within 5 mm
    assert rms[1] < (1e-3 if efficacy == 1.0 else 5e-3)
    assert rms[0] < 1e-9


def test_the_task_builds_the_com_rows_of_the_qp(icub):
    icub.update(icub.configuration(root=root_on_floor()), np.zeros(icub.nv))
    controller = ZMPPreviewController(0.01, float(icub.com()[2]))
    task = ZMPPreviewTask("zmp", controller, ConstantZMP(icub.com()[:2] + [0.0, 0.01]))
    layout = PointLayout(icub)
    matrix, goal, jacobian = task.task_matrix(icub, layout, 0.0)
    state = np.vstack([icub.com()[:2], icub.com_velocity()[:2], np.zeros(2)])
    window = task.reference.window(0.0, controller.n_preview, controller.dt)
    expected = controller.next_acceleration(state, window)
    assert np.allclose(jacobian, icub.com_jacobian()[:2])
    assert np.allclose(goal, expected - icub.com_drift()[:2], atol=1e-12)
    assert expected[1] > 0.0 and abs(expected[0]) < 1e-9  # towards the reference
    assert np.allclose(task.desired, expected)
    assert np.allclose(task.reference_zmp(0.0), icub.com()[:2] + [0.0, 0.01])


def test_task_options_are_checked():
    controller = ZMPPreviewController(0.01, HEIGHT)
    with pytest.raises(ConfigError, match="no PD"):
        ZMPPreviewTask("zmp", controller, kp=10.0)
    with pytest.raises(ConfigError, match="kp > 0"):
        ZMPPreviewTask("zmp", controller, tracking="model")
    with pytest.raises(ConfigError, match="tracking"):
        ZMPPreviewTask("zmp", controller, tracking="open")
    with pytest.raises(ConfigError, match="ZMPPreviewController"):
        ZMPPreviewTask("zmp", object())
    task = ZMPPreviewTask("zmp", controller)
    with pytest.raises(ConfigError, match="set_reference"):
        task.desired_acceleration(PointMass(), 0.0)
    with pytest.raises(ConfigError, match="set_reference"):
        task.set_target([0.0, 0.0])
    with pytest.raises(ConfigError, match="window"):
        task.set_reference([0.0, 0.0])
