"""SoftFingerContact: local solves, and a ball and a box on planes (acceptance 3)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from tests.sim.conftest import BALL_RADIUS, BOX_CORNERS, BOX_HALF
from wbc import ConfigError, UnknownNameError, UnsupportedPairError
from wbc.sim import Box, GaussSeidel, Plane, Point, SoftFingerContact, Sphere, WeightController, World
from wbc.sim.soft_finger_contact import SEPARATING, SLIDING, STICKING, tangential_friction

G = 9.81

# --- local solves ------------------------------------------------------------------------


def local_contact(mu: float, distance: float, torsion_radius: float = 0.0) -> SoftFingerContact:
    contact = SoftFingerContact(Point("p", "p"), Plane("floor", "universe"), mu, torsion_radius=torsion_radius)
    contact.distance = distance
    return contact


def spd(rng: np.random.Generator, size: int) -> np.ndarray:
    factor = rng.normal(size=(size, size))
    return factor @ factor.T + 0.5 * np.eye(size)


@pytest.mark.parametrize("torsion_radius", [0.0, 0.02])
def test_local_solve_cases(torsion_radius, rng):
    rows = 4 if torsion_radius else 3
    dt = 0.01
    for _ in range(50):
        admittance = spd(rng, rows) * 0.01
        free = rng.normal(size=rows)
        contact = local_contact(0.5, distance=rng.uniform(-1e-3, 1e-3), torsion_radius=torsion_radius)
        contact.begin_solve(admittance, dt, warm_start=False)
        contact.solve(free.copy(), admittance, dt)
        force = contact._w
        velocity = free + admittance @ force
        gap_rate = -contact.distance / dt
        if contact.status == SEPARATING:
            assert np.all(force == 0.0) and free[2] >= gap_rate
            continue
        fn = force[2]
        assert fn > 0.0
        assert velocity[2] == pytest.approx(gap_rate, abs=1e-9)  # the gap closes exactly at t + dt
        assert np.hypot(force[0], force[1]) <= 0.5 * fn * (1 + 1e-9)
        if rows == 4:
            assert abs(force[3]) <= 0.5 * torsion_radius * fn * (1 + 1e-9)
        if contact.status == STICKING:
            np.testing.assert_allclose(velocity[[0, 1]], 0.0, atol=1e-9)
        else:
            assert contact.status == SLIDING
            slip = velocity[:2]
            if np.hypot(*slip) > 1e-6 and np.hypot(force[0], force[1]) == pytest.approx(0.5 * fn, rel=1e-6):
                # maximal dissipation: the friction force is opposite to the slip (within the
                # 2.6° left by the capped inner iterations; the outer sweeps refine it)
                cosine = -(slip @ force[:2]) / (np.hypot(*slip) * np.hypot(force[0], force[1]))
                assert cosine == pytest.approx(1.0, abs=1e-3)


def test_tangential_friction_is_the_sticking_force_or_opposes_the_slip(rng):
    for _ in range(100):
        admittance = spd(rng, 2)
        velocity = rng.normal(size=2)
        bound = rng.uniform(0.01, 2.0)
        force = np.array(tangential_friction(admittance, velocity, bound))
        stick = -np.linalg.solve(admittance, velocity)
        if np.linalg.norm(stick) <= bound:
            np.testing.assert_allclose(force, stick, atol=1e-12)
        else:
            assert np.linalg.norm(force) == pytest.approx(bound, rel=1e-10)
            slip = velocity + admittance @ force
            np.testing.assert_allclose(force / bound, -slip / np.linalg.norm(slip), atol=1e-8)


def test_bad_contacts_raise_at_build_time(ball):
    with pytest.raises(UnsupportedPairError, match="Plane 'floor'"):
        SoftFingerContact(Plane("floor", "universe"), Box("seat", "ball"), 0.5)
    world = World(ball)
    with pytest.raises(UnsupportedPairError):
        world.add_contact(Box("crate", "ball"), Plane("floor", "universe"), mu=0.5)
    assert not world.constraints and not world.shapes  # nothing half-built
    with pytest.raises(UnknownNameError, match="bal"):
        world.add_contact(Sphere("s", "bal", radius=0.1), Plane("floor", "universe"), mu=0.5)
    with pytest.raises(ConfigError, match="mu"):
        SoftFingerContact(Point("p", "ball"), Plane("floor", "universe"), -0.1)


# --- a ball on the floor -------------------------------------------------------------------


def ball_world(model, height: float, speed: float, mu: float, scheme: str = "implicit"):
    q = model.neutral()
    q[2] = height
    world = World(model, q, np.array([speed, 0, 0, 0, 0, 0]), coriolis_scheme=scheme)
    world.add_controller(WeightController())
    contact = world.add_contact(Sphere("ball", "ball", radius=BALL_RADIUS), Plane("floor", "universe"), mu=mu)
    return world, contact


def test_dropped_ball_comes_to_rest_on_the_floor(ball):
    world, contact = ball_world(ball, height=0.3, speed=0.0, mu=0.5)
    lowest = np.inf
    for _ in range(1000):  # 1 s, the ball lands after 0.2 s
        world.step(1e-3)
        lowest = min(lowest, world.q[2])
    assert lowest > BALL_RADIUS - 1e-3  # penetration < 1 mm
    assert world.q[2] == pytest.approx(BALL_RADIUS, abs=1e-3)
    assert np.abs(world.v).max() < 1e-6  # at rest, no bounce (zero restitution)
    assert contact.normal_force == pytest.approx(BALL_MASS_WEIGHT, rel=1e-6)
    np.testing.assert_allclose(contact.normal, [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(contact.point, [0, 0, world.q[2] - BALL_RADIUS], atol=1e-9)


BALL_MASS_WEIGHT = 1.0 * G


def launch(model, scheme: str, dt: float, duration: float):
    world, contact = ball_world(model, height=BALL_RADIUS, speed=2.0, mu=0.3, scheme=scheme)
    times, speeds, slips, ratios = [], [], [], []
    for _ in range(int(round(duration / dt))):
        world.step(dt)
        model.update(world.q, world.v)
        twist = model.frame_velocity("ball")  # world-aligned [v; ω] of the centre
        times.append(world.t)
        speeds.append(twist[0])
        slips.append(twist[0] - BALL_RADIUS * twist[4])  # contact-point velocity along x
        ratios.append(np.linalg.norm(contact.tangential_force) / contact.normal_force)
    return np.array(times), np.array(speeds), np.array(slips), np.array(ratios)


def test_launched_ball_slides_then_rolls(ball):
    """v0 = 2 m/s, no spin, μ = 0.3: f_t/f_n = μ while sliding, rolling at 2v0/(7μg), then 5/7 v0."""
    times, speeds, slips, ratios = launch(ball, "implicit", 1e-3, 0.5)
    rolling = np.flatnonzero(np.abs(slips) < 1e-6)
    onset = times[rolling[0]]
    assert onset == pytest.approx(2 * 2.0 / (7 * 0.3 * G), abs=0.01)  # 0.194 s
    assert np.all(np.abs(slips[rolling[0]:]) < 1e-6)  # it keeps rolling
    sliding = times < onset - 1e-3
    assert sliding.sum() > 150
    assert ratios[sliding].min() >= 0.295 and ratios[sliding].max() <= 0.305
    final = 5.0 / 7.0 * 2.0
    assert speeds[rolling[0]] == pytest.approx(final, rel=0.02)  # the rolling speed reached
    settled = (times > onset) & (times < onset + 0.1)
    assert np.all(np.abs(speeds[settled] / final - 1.0) < 0.02)


def test_rolling_speed_decay_of_the_implicit_scheme_is_first_order(ball):
    """With N at t + dt (Eq. 1.42) a rolling ball slows down, at a rate ∝ dt; trapezoidal keeps it."""
    losses = {}
    for dt in (1e-3, 5e-4):
        times, speeds, _, _ = launch(ball, "implicit", dt, 0.6)
        after = times > 0.3
        losses[dt] = (speeds[after][0] - speeds[after][-1]) / speeds[after][0]
    assert 0.0 < losses[1e-3] < 0.05
    assert losses[1e-3] / losses[5e-4] == pytest.approx(2.0, rel=0.15)
    times, speeds, _, _ = launch(ball, "trapezoidal", 1e-3, 1.0)
    assert speeds[-1] == pytest.approx(5.0 / 7.0 * 2.0, rel=0.002)


# --- a box on a slope ----------------------------------------------------------------------

SLOPE = np.deg2rad(20.0)


def box_on_slope(model, mu: float, torsion_radius: float):
    rotation = pin.exp3(np.array([0.0, -SLOPE, 0.0]))
    q = model.neutral()
    q[:7] = pin.SE3ToXYZQUAT(pin.SE3(rotation, rotation @ np.array([0.0, 0.0, BOX_HALF[2]])))
    world = World(model, q, solver=GaussSeidel(tolerance=1e-8))
    world.add_controller(WeightController())
    slope = Plane("slope", "universe", normal=tuple(rotation[:, 2]))
    contacts = [
        world.add_contact(Point(corner, corner), slope, mu=mu, torsion_radius=torsion_radius)
        for corner in BOX_CORNERS
    ]
    return world, contacts, rotation


def box_centre(model, world) -> np.ndarray:
    model.update(world.q, world.v)
    return model.frame_position("box")


@pytest.mark.parametrize("torsion_radius", [0.0, 0.01])
def test_box_stays_still_on_a_slope_inside_its_friction_cone(box, torsion_radius):
    world, contacts, _ = box_on_slope(box, mu=0.5, torsion_radius=torsion_radius)  # tan 20° = 0.36
    start = box_centre(box, world)
    for _ in range(2000):  # 2 s
        world.step(1e-3)
    assert np.linalg.norm(box_centre(box, world) - start) < 1e-3
    assert sum(c.normal_force for c in contacts) == pytest.approx(2.0 * G * np.cos(SLOPE), rel=1e-3)


@pytest.mark.parametrize("torsion_radius", [0.0, 0.01])
def test_box_slides_down_with_the_coulomb_acceleration(box, torsion_radius):
    world, contacts, rotation = box_on_slope(box, mu=0.2, torsion_radius=torsion_radius)
    downhill = -rotation[:, 0] if rotation[2, 0] > 0 else rotation[:, 0]
    start = box_centre(box, world)
    duration = 1.0
    for _ in range(int(duration / 1e-3)):
        world.step(1e-3)
    travelled = (box_centre(box, world) - start) @ downhill
    acceleration = 2.0 * travelled / duration**2
    assert acceleration == pytest.approx(G * (np.sin(SLOPE) - 0.2 * np.cos(SLOPE)), rel=0.05)
    for contact in contacts:
        assert contact.status == SLIDING
        ratio = np.linalg.norm(contact.tangential_force) / contact.normal_force
        assert ratio == pytest.approx(0.2, rel=1e-6)
