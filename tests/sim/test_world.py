"""World loop: the thesis's worked example (§1.2.5), Eq. 1.43/1.48, free motion, errors."""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest

from wbc import ConfigError, DimensionError, NonFiniteError, UnknownNameError
from wbc.exceptions import SimulationDiverged
from wbc.model import FloatingBody, RobotModel
from wbc.sim import (
    EnergyMonitor,
    GaussSeidel,
    JointLimits,
    JointPDController,
    WeightController,
    World,
    simulate,
)


def assert_three_figures(actual, expected, zero_tolerance: float = 5e-4) -> None:
    """Each entry rounds to the printed 3-significant-figure value (zeros: |x| < tolerance)."""
    actual, expected = np.atleast_1d(np.asarray(actual, float)), np.atleast_1d(np.asarray(expected, float))
    assert actual.shape == expected.shape
    for a, e in zip(actual.ravel(), expected.ravel()):
        if e == 0.0:
            assert abs(a) < zero_tolerance, (a, e)
        else:
            half_unit = 0.5 * 10.0 ** (np.floor(np.log10(abs(e))) - 2)
            assert abs(a - e) <= half_unit * (1 + 1e-9), (a, e)


@pytest.fixture
def thesis_world(three_r_arm) -> World:
    """Table 1.1: q = (0, π/6, π/10), q̇ = π/16; gravity, PD (Kp 10, Kd 2) and joint limits."""
    q = np.array([0.0, np.pi / 6, np.pi / 10])
    world = World(three_r_arm, q, np.full(3, np.pi / 16), solver=GaussSeidel(tolerance=1e-6))
    world.add_controller(WeightController())
    world.add_controller(JointPDController(["j0", "j1", "j2"], kp=10.0, kd=2.0))
    world.add_constraint(JointLimits(["j0", "j1"], lower=[-1.57, -1.57], upper=[0.0, np.pi / 6]))
    return world


def test_thesis_example_dynamics(thesis_world):
    model = thesis_world.model
    model.update(thesis_world.q, thesis_world.v)
    assert_three_figures(model.mass_matrix, [[20.6, 10.6, 2.86], [10.6, 6.56, 2.03], [2.86, 2.03, 0.84]])
    assert_three_figures(
        model.coriolis_matrix, [[-0.809, -1.36, -0.775], [0.475, -0.0758, -0.228], [0.334, 0.152, 0.0]]
    )
    assert_three_figures(model.gravity_force, [203, 80.1, 16.4])


def test_thesis_example_step(thesis_world):
    thesis_world.step(0.01)
    assert_three_figures(thesis_world.controller_gforces["joint_pd"], [0.0, -5.24, -3.14])  # Eq. 1.55
    assert_three_figures(thesis_world.controller_gforces["weight"], [203, 80.1, 16.4])
    assert_three_figures(thesis_world.impedance, -2.1 * np.eye(3))
    assert_three_figures(
        thesis_world.admittance,  # Eq. 1.56
        [[0.00379, -0.0082, 0.00672], [-0.00821, 0.0233, -0.0276], [0.00673, -0.0277, 0.0544]],
    )
    solution = thesis_world.constraint_solution  # Eq. 1.57-1.58
    assert_three_figures(solution.jacobian, [[1, 0, 0], [0, 1, 0]])
    assert_three_figures(solution.admittance, [[0.00379, -0.0082], [-0.00821, 0.0233]])
    assert_three_figures(solution.free_velocity, [0.441, -0.0866])
    assert_three_figures(solution.forces, [-454, -156])
    assert_three_figures(thesis_world.constraint_gforce, [-454, -156, 0])
    assert solution.residual < 1e-6 and thesis_world.gs_iterations == solution.iterations > 1
    assert_three_figures(thesis_world.q, [0.0, 0.524, 0.329])  # Eq. 1.59
    assert_three_figures(thesis_world.v, [0.0, 0.0, 1.46], zero_tolerance=1e-5)
    assert thesis_world.t == pytest.approx(0.01)


def test_step_is_eq_1_48_with_the_solved_forces(thesis_world):
    """q̇⁺ = Y (M q̇/dt + Σ τ_c0 + J̄ᵀ w̄), q⁺ = q + q̇⁺ dt; the applied force adds Z_c q̇⁺."""
    q, v, dt = thesis_world.q, thesis_world.v, 0.01
    thesis_world.step(dt)
    model = thesis_world.model
    model.update(q, v)
    solution = thesis_world.constraint_solution
    rhs = model.mass_matrix @ v / dt + thesis_world.gforce + solution.jacobian.T @ solution.forces
    np.testing.assert_allclose(thesis_world.v, thesis_world.admittance @ rhs, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(thesis_world.q, q + thesis_world.v * dt, atol=1e-14)
    expected = thesis_world.gforce + thesis_world.impedance @ thesis_world.v
    np.testing.assert_allclose(thesis_world.applied_gforce, expected, atol=1e-12)


def test_warm_start_reuses_last_forces(three_r_arm):
    """Held on its limits, the arm's multipliers barely change: warm start converges in fewer sweeps."""
    counts = {}
    for warm in (True, False):
        world = World(three_r_arm, np.array([0.0, np.pi / 6, 0.0]), solver=GaussSeidel(warm_start=warm))
        world.add_controller(WeightController())
        world.add_constraint(JointLimits(["j0", "j1", "j2"], lower=[-1.57] * 3, upper=[0.0, np.pi / 6, 0.0]))
        iterations = []
        for _ in range(20):
            world.step(0.01)
            iterations.append(world.gs_iterations)
        counts[warm] = np.array(iterations[2:])  # once the arm rests on its limits
    assert counts[False].min() > 50  # cold: every step starts from zero
    assert np.median(counts[True]) <= 10 and counts[True].sum() < counts[False].sum() / 5


def test_viscosity_damps_a_free_joint(three_r_arm):
    world = World(three_r_arm, np.zeros(3), np.array([1.0, 0.0, 0.0]), viscosity=np.diag([5.0, 0.0, 0.0]))
    world.step(0.01)
    free = World(three_r_arm, np.zeros(3), np.array([1.0, 0.0, 0.0]))
    free.step(0.01)
    model = three_r_arm
    model.update(np.zeros(3), np.array([1.0, 0.0, 0.0]))
    z = model.mass_matrix / 0.01 + model.coriolis_matrix + np.diag([5.0, 0, 0])
    np.testing.assert_allclose(world.v, np.linalg.solve(z, model.mass_matrix @ [1.0, 0, 0] / 0.01), rtol=1e-10)
    assert abs(world.v[0]) < abs(free.v[0])


# --- free motion (acceptance 2) ----------------------------------------------------------


@pytest.fixture(scope="module")
def tumbling_body() -> RobotModel:
    inertia = pin.Inertia(2.0, np.zeros(3), np.diag([0.1, 0.2, 0.35]))  # unequal principal inertias
    return RobotModel(pin.Model(), objects=[FloatingBody("body", inertia=inertia)], gravity=(0, 0, 0))


def world_momentum(model: RobotModel, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Spatial momentum [p; L about the origin] in the world frame."""
    model.update(q, v)
    local = model.model.inertias[1] * pin.Motion(v)
    return model.data.oMi[1].act(local).vector


def momentum_drift(model: RobotModel, twist: np.ndarray, dt: float, duration: float = 10.0) -> float:
    world = World(model, model.neutral(), twist)
    start = world_momentum(model, world.q, world.v)
    for _ in range(int(round(duration / dt))):
        world.step(dt)
    return float(np.linalg.norm(world_momentum(model, world.q, world.v) - start) / np.linalg.norm(start))


TUMBLING_TWIST = np.array([0.3, -0.2, 0.5, 0.8, 1.5, -1.0])  # body frame [v; ω], |ω| = 1.97 rad/s


def test_tumbling_body_momentum_drift_is_small_and_first_order(tumbling_body):
    coarse = momentum_drift(tumbling_body, TUMBLING_TWIST, 1e-3)
    fine = momentum_drift(tumbling_body, TUMBLING_TWIST, 5e-4)
    assert coarse < 0.03
    assert coarse / fine == pytest.approx(2.0, rel=0.1)  # first order in dt


def test_translating_body_keeps_its_linear_momentum(tumbling_body):
    assert momentum_drift(tumbling_body, np.array([0.3, -0.2, 0.5, 0, 0, 0]), 1e-3) < 1e-9


def test_unactuated_pendulum_keeps_its_energy(pendulum):
    """Total energy within 2 % of the initial energy above the hanging rest state, over 10 s."""
    world = World(pendulum, np.array([1.2, -0.5, 0.8]))
    world.add_controller(WeightController())
    energy = EnergyMonitor()
    dt = 1e-3
    simulate(world, np.arange(0.0, 10.0 + dt / 2, dt), [energy])
    pendulum.update(np.zeros(3), np.zeros(3))
    rest = pendulum.potential_energy  # lowest energy of the pendulum
    excess = energy.total[0] - rest
    assert excess > 10.0  # a large swing
    assert np.abs(energy.total - energy.total[0]).max() < 0.02 * excess
    assert energy.time[-1] == pytest.approx(10.0)


# --- errors and settings -----------------------------------------------------------------


def test_bad_states_and_steps_raise(three_r_arm):
    with pytest.raises(DimensionError, match="q must have shape"):
        World(three_r_arm, np.zeros(4))
    with pytest.raises(NonFiniteError, match="v has non-finite"):
        World(three_r_arm, v=np.array([0.0, np.nan, 0.0]))
    world = World(three_r_arm)
    for dt in (0.0, -0.01, float("nan")):
        with pytest.raises(ConfigError, match="time step"):
            world.step(dt)
    with pytest.raises(DimensionError, match="viscosity"):
        World(three_r_arm, viscosity=np.ones(2))
    with pytest.raises(ConfigError, match="coriolis_scheme"):
        World(three_r_arm, coriolis_scheme="explicit")
    for bound in (0.0, -1.0, float("inf")):
        with pytest.raises(ConfigError, match="max_speed"):
            World(three_r_arm, max_speed=bound)
    with pytest.raises(ConfigError, match="tolerance"):
        GaussSeidel(tolerance=0.0)
    with pytest.raises(ConfigError, match="max_iterations"):
        GaussSeidel(max_iterations=0)


class BadController:
    def __init__(self, gforce, impedance, name="bad"):
        self.gforce, self.impedance, self.name = gforce, impedance, name

    def init(self, world):
        self.world = world

    def update(self, dt):
        return self.gforce, self.impedance


@pytest.mark.parametrize(
    ("gforce", "impedance", "error", "match"),
    [
        (np.zeros(2), np.zeros((3, 3)), DimensionError, "gforce must have shape"),
        (np.zeros(3), np.zeros((3, 2)), DimensionError, "impedance must have shape"),
        (np.array([0.0, np.nan, 0.0]), np.zeros((3, 3)), NonFiniteError, "non-finite"),
    ],
)
def test_a_bad_controller_output_names_the_controller(three_r_arm, gforce, impedance, error, match):
    world = World(three_r_arm)
    world.add_controller(BadController(gforce, impedance))
    with pytest.raises(error, match=match) as info:
        world.step(0.01)
    assert "'bad'" in str(info.value)


def test_names_are_unique_and_looked_up(three_r_arm):
    world = World(three_r_arm)
    world.add_controller(WeightController())
    with pytest.raises(ConfigError, match="already used"):
        world.add_controller(WeightController())
    with pytest.raises(ConfigError, match="protocol"):
        world.add_controller(object())
    limits = world.add_constraint(JointLimits(["j0"], lower=[-1.0], upper=[1.0]))
    assert world.get_constraint("joint_limits") is limits
    assert isinstance(world.get_controller("weight"), WeightController)
    with pytest.raises(UnknownNameError, match="joint_limit"):
        world.get_constraint("joint_limit")
    with pytest.raises(UnknownNameError, match="joint"):
        world.add_constraint(JointLimits(["elbow"], lower=[-1.0], upper=[1.0], name="other"))


def test_simulate_follows_the_timeline_and_checks_it(three_r_arm):
    world = World(three_r_arm)
    world.add_controller(WeightController())
    timeline = [0.5, 0.51, 0.53, 0.56]
    calls = []

    class Recorder:
        def init(self, world, times):
            calls.append(("init", world.t))

        def update(self, dt):
            calls.append(("update", round(dt, 12), round(world.t, 12)))

        def finish(self):
            calls.append(("finish",))

    simulate(world, timeline, [Recorder()])
    assert calls == [("init", 0.5), ("update", 0.01, 0.51), ("update", 0.02, 0.53),
                     ("update", 0.03, 0.56), ("finish",)]
    with pytest.raises(ConfigError, match="increasing"):
        simulate(world, [0.0, 0.1, 0.1])
    with pytest.raises(DimensionError, match="at least 2"):
        simulate(world, [0.0])


class StepController:
    """Adds a fixed generalized force from step ``start`` on (an unstable controller's kick)."""

    def __init__(self, gforce, start: int = 0, impedance=None, name="kick"):
        self.gforce, self.start, self.impedance, self.name = gforce, start, impedance, name
        self.calls = 0

    def init(self, world):
        self.nv = world.model.nv

    def update(self, dt):
        self.calls += 1
        on = self.calls > self.start
        return (self.gforce if on else np.zeros(self.nv)), (self.impedance if on else None)


def test_a_velocity_beyond_the_bound_stops_the_simulation_and_names_it(three_r_arm):
    """1e7 N·m on j1 from the fourth step: |q̇| > 1e4 rad/s; the state stays at t = 0.03 s."""
    world = World(three_r_arm, q=np.array([0.0, 0.3, 0.2]))
    world.add_controller(StepController(np.array([0.0, 1e7, 0.0]), start=3))
    for _ in range(3):
        world.step(0.01)
    q, v, t = world.q, world.v, world.t
    with pytest.raises(SimulationDiverged, match=r"at t = 0\.03 s .*beyond the bound "
                                                 r"max_speed = 10000 .*j1 = ") as info:
        world.step(0.01)
    assert str(info.value).endswith("; the state is left at t = 0.03 s")
    np.testing.assert_array_equal(world.q, q)
    np.testing.assert_array_equal(world.v, v)
    assert world.t == t
    # a looser bound lets the same kick through
    loose = World(three_r_arm, q=np.array([0.0, 0.3, 0.2]), max_speed=1e7)
    loose.add_controller(StepController(np.array([0.0, 1e7, 0.0])))
    loose.step(0.01)
    assert 1e4 < np.abs(loose.v).max() < 1e7


def test_a_non_finite_velocity_stops_the_simulation(three_r_arm):
    """An impedance cancelling M/dt + N makes the world impedance singular: q̇ is not finite."""
    world = World(three_r_arm, q=np.array([0.0, 0.3, 0.2]), v=np.full(3, 0.1))
    three_r_arm.update(world.q, world.v)
    cancelling = three_r_arm.mass_matrix / 0.01 + three_r_arm.coriolis_matrix
    world.add_controller(StepController(np.ones(3), impedance=cancelling))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the singular factorisation warns too
        with pytest.raises(SimulationDiverged, match=r"at t = 0 s .*non-finite for j0 = "):
            world.step(0.01)
    assert world.t == 0.0 and np.all(np.isfinite(world.q))
