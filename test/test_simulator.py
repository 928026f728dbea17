"""Physics of the Simulator core against published numbers, conservation laws and kinematics.

Tolerances (stated once here, used below):
- eigenvalues vs Meijaard et al. 2007 Table 2: 1e-9 absolute (1e-11 is met except at the
  7 m/s castering entry, see reference_values.py);
- weave and capsize speeds: 1e-8 m/s;
- seed state derivative: 5e-9 relative (the seed prints 9 significant digits);
- constraint residuals: below 1e-12 (m, m/s) after every step;
- energy, torque-free, 20 s at 4.6 m/s, dt = 1 ms: relative drift below 1e-11;
- rear contact position vs the integral of the rolling contact velocity: 1e-9 m;
- small-amplitude nonlinear response vs the benchmark's canonical linear model: 1e-7 of the
  current amplitude (the nonlinearity at amplitudes of 1e-5..1e-4 is 1e-10..4e-9 of it).
"""

import math

import numpy as np
import pytest

from bicycle_sim import Simulator
from bicycle_sim.dynamics.linearisation import critical_speeds
import reference_values as ref
from reference_values import (CAPSIZE_SPEED, SEED_DERIVATIVE, SEED_STATE_ORDER,
                              TABLE2_EIGENVALUES, WEAVE_SPEED)

X, Y, YAW, ROLL, PITCH, REAR, STEER, FRONT = range(8)


@pytest.fixture(scope='module')
def sim():
    return Simulator()


def _sorted(values):
    return np.array(sorted(values, key=lambda z: (z.real, z.imag)))


@pytest.mark.parametrize('speed', sorted(TABLE2_EIGENVALUES))
def test_eigenvalues_match_meijaard_table2(sim, speed):
    expected = _sorted(np.array(TABLE2_EIGENVALUES[speed], dtype=complex))
    got = sim.eigenvalues(float(speed))
    assert np.max(np.abs(got - expected)) < 1e-9


def test_weave_and_capsize_speeds(sim):
    speeds = critical_speeds(sim.eigenvalues, np.linspace(0.0, 10.0, 201))
    assert abs(speeds['weave_speed'] - WEAVE_SPEED) < 1e-8
    assert abs(speeds['capsize_speed'] - CAPSIZE_SPEED) < 1e-8


@pytest.mark.parametrize('speed', [2.0, 4.6, 8.0])
def test_small_motions_follow_the_benchmark_linear_model(speed):
    """The nonlinear simulation against exp(A t) of Meijaard's M, C1, K0, K2 matrices."""
    from scipy.linalg import expm
    M, C1, K0, K2 = (np.array(m) for m in (ref.M, ref.C1, ref.K0, ref.K2))
    g = 9.81
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-Minv @ (g * K0 + speed**2 * K2), -Minv @ (speed * C1)]])
    eps = 1e-5
    x0 = np.array([0.0, 0.0, eps, -0.5 * eps])
    sim = Simulator()
    sim.reset(speed=speed, roll_rate=x0[2], steer_rate=x0[3])
    for t in (0.25, 0.5, 1.0, 1.5):
        sim.step(int(round(t / sim.dt)) - sim.steps)
        linear = expm(A * t) @ x0
        ours = np.array([sim.q[ROLL], sim.q[STEER], sim.u[3], sim.u[6]])
        assert np.max(np.abs(ours - linear)) < 1e-7 * np.max(np.abs(linear)), t
        assert np.max(np.abs(linear)) > 0.05 * eps   # the motion is not trivially small


def test_state_derivative_matches_seed(sim):
    sim.reset(speed=4.6, roll_rate=0.5)
    q, u, ud = sim.q, sim.u, sim.accelerations()
    ours = {f'q{i + 1}': u[i] for i in range(8)} | {f'u{i + 1}': ud[i] for i in range(8)}
    seed = dict(zip(SEED_STATE_ORDER, SEED_DERIVATIVE))
    # The physical entries: the seed's q1', u1', u2' carry its contact-point defect.
    for name in ('q2', 'q3', 'q4', 'q7', 'q5', 'u4', 'u6', 'u7', 'u3', 'u5', 'u8'):
        assert ours[name] == pytest.approx(seed[name], rel=5e-9, abs=1e-13), name
    # Our u1 is the real contact velocity: 4.6 m/s forward, the seed's initial u1.
    assert u[X] == pytest.approx(4.6, rel=1e-15)
    assert q[PITCH] == pytest.approx(math.pi / 10, rel=1e-14)   # the steer axis tilt


def test_energy_conserved_and_constraints_hold_torque_free(sim):
    sim.reset(speed=4.6, roll_rate=0.5)
    e0 = sim.energy()
    worst_hol = worst_nh = 0.0
    for _ in range(2000):   # 20 s, checked every 10 steps
        sim.step(10)
        hol, nh = sim.constraint_residuals()
        worst_hol, worst_nh = max(worst_hol, hol), max(worst_nh, nh)
    assert sim.time == pytest.approx(20.0, abs=1e-12)
    assert abs(sim.energy() - e0) / e0 < 1e-11
    assert worst_hol < 1e-12 and worst_nh < 1e-12
    # The run is not trivial: the bicycle turned and leaned.
    assert abs(sim.q[YAW]) > 0.2


def test_constraints_hold_after_every_step_of_a_manoeuvre():
    sim = Simulator()
    sim.reset(speed=3.0, roll=0.05, steer=-0.1, roll_rate=0.3, steer_rate=0.5)
    for k in range(1500):
        sim.step(1, steer_torque=2.0 * math.sin(k / 100.0), rear_wheel_torque=-3.0,
                 roll_torque=1.0)
        hol, nh = sim.constraint_residuals()
        assert hol < 1e-12 and nh < 1e-12, k


def _simpson(values, dt):
    values = np.asarray(values)
    assert (len(values) - 1) % 2 == 0
    return dt / 3 * (values[0] + values[-1] + 4 * values[1:-1:2].sum()
                     + 2 * values[2:-1:2].sum(axis=0))


def test_rear_contact_follows_the_rolling_wheel():
    """q1, q2 equal the integral of the rolling velocity -rr (u5 + u6) (cos q3, sin q3).

    The rear wheel torque first drives, then brakes: a contact point moving at the initial
    speed (the seed's defect) would be metres away.
    """
    sim = Simulator()
    rr = sim.parameters['rr']
    sim.reset(speed=4.6, roll_rate=0.5)
    dt = sim.dt
    vx, vy, qs = [], [], []

    def sample():
        q, u = sim.q, sim.u
        rolling = -rr * (u[PITCH] + u[REAR])
        vx.append(rolling * math.cos(q[YAW]))
        vy.append(rolling * math.sin(q[YAW]))
        qs.append(q[:2])

    sample()
    for k in range(4000):
        # Moore's sign: negative T6 drives forward (the wheel turns negatively about c2).
        sim.step(1, rear_wheel_torque=-5.0 if k < 1000 else 8.0)
        sample()
    x_int, y_int = _simpson(vx, dt), _simpson(vy, dt)
    assert abs(sim.q[X] - x_int) < 1e-9 and abs(sim.q[Y] - y_int) < 1e-9
    speeds = np.hypot(vx, vy)
    assert speeds.max() > 4.7 and speeds[-1] < 4.0   # it really sped up and braked
    travelled = np.hypot(*np.diff(np.array(qs), axis=0).T).sum()
    assert abs(travelled - 4.6 * sim.time) > 0.5


def test_pitch_rate_is_the_derivative_of_the_solved_pitch():
    sim = Simulator()
    sim.reset(speed=2.0, roll=0.2, steer=0.3, roll_rate=0.4, steer_rate=-0.6)
    dt = sim.dt
    pitches, rates = [], []
    for _ in range(201):
        pitches.append(sim.q[PITCH])
        rates.append(sim.u[PITCH])
        sim.step(1)
    central = (np.array(pitches[2:]) - np.array(pitches[:-2])) / (2 * dt)
    # Central differences are exact to O(dt^2 * q5''') ~ 1e-7 here.
    assert np.max(np.abs(central - np.array(rates[1:-1]))) < 1e-6
    assert np.max(np.abs(rates)) > 1e-3   # pitch really moved


@pytest.mark.parametrize('roll, steer', [(0.0, 0.0), (0.0, 1e-300), (0.3, 0.0), (-0.2, 0.7),
                                         (0.1, -1.2)])
def test_reset_solves_a_consistent_state(roll, steer):
    sim = Simulator()
    sim.reset(speed=3.0, roll=roll, steer=steer, roll_rate=0.1, steer_rate=-0.2)
    q, u = sim.q, sim.u
    assert q[ROLL] == roll and q[STEER] == steer
    assert u[3] == 0.1 and u[6] == -0.2
    hol, nh = sim.constraint_residuals()
    assert hol < 1e-14 and nh < 1e-13
    # speed is the rear contact's ground speed
    assert sim.speed == pytest.approx(3.0, rel=1e-13)
    assert np.all(np.isfinite(sim.accelerations()))


def test_reset_with_rear_wheel_rate_and_at_rest():
    sim = Simulator()
    sim.reset(rear_wheel_rate=-10.0)
    assert sim.u[REAR] == -10.0
    assert sim.speed == pytest.approx(10.0 * sim.parameters['rr'], rel=1e-14)
    assert sim.u[FRONT] == pytest.approx(-10.0 * 0.3 / 0.35, rel=1e-13)
    sim.reset()
    assert np.all(sim.u == 0.0) and sim.time == 0.0
    sim.step(100)   # upright at rest: an (unstable) equilibrium
    assert np.max(np.abs(sim.u)) < 1e-12


def test_step_time_counts_steps_exactly():
    sim = Simulator(dt=0.002)
    sim.reset(speed=5.0)
    sim.step(7)
    sim.step(3)
    assert sim.steps == 10 and sim.time == 10 * 0.002


@pytest.mark.parametrize('kwargs, name', [
    ({'speed': float('nan')}, 'speed'),
    ({'roll': float('inf')}, 'roll'),
    ({'steer_rate': 'fast'}, 'steer_rate'),
    ({'speed': 1.0, 'rear_wheel_rate': -3.0}, 'rear_wheel_rate'),
])
def test_reset_rejects_bad_arguments_and_keeps_state(kwargs, name):
    sim = Simulator()
    sim.reset(speed=4.0, roll_rate=0.2)
    sim.step(5)
    q, u, t = sim.q, sim.u, sim.time
    with pytest.raises(ValueError, match=name):
        sim.reset(**kwargs)
    assert np.array_equal(sim.q, q) and np.array_equal(sim.u, u) and sim.time == t


@pytest.mark.parametrize('kwargs, name', [
    ({'n': 0}, 'n'), ({'n': 1.5}, 'n'), ({'n': True}, 'n'),
    ({'steer_torque': float('nan')}, 'steer_torque'),
    ({'roll_torque': float('-inf')}, 'roll_torque'),
    ({'rear_wheel_torque': None}, 'rear_wheel_torque'),
])
def test_step_rejects_bad_arguments_and_keeps_state(kwargs, name):
    sim = Simulator()
    sim.reset(speed=4.0, roll_rate=0.2)
    q, u = sim.q, sim.u
    with pytest.raises(ValueError, match=name):
        sim.step(**kwargs)
    assert np.array_equal(sim.q, q) and np.array_equal(sim.u, u) and sim.steps == 0


@pytest.mark.parametrize('dt', [0.0, -1e-3, float('nan'), 1.0])
def test_constructor_rejects_bad_dt(dt):
    with pytest.raises(ValueError, match='dt'):
        Simulator(dt=dt)


def test_accelerations_reject_bad_torque(sim):
    with pytest.raises(ValueError, match='steer_torque'):
        sim.accelerations(steer_torque=float('nan'))


def test_fallen_bicycle_raises_and_keeps_last_good_state():
    from bicycle_sim import IntegrationError
    sim = Simulator()
    sim.reset(speed=0.5, roll=0.3)
    with pytest.raises(IntegrationError):
        sim.step(20000)   # falls flat long before 20 s
    q = sim.q
    assert np.all(np.isfinite(q)) and 0 < sim.time < 20.0
    assert sim.constraint_residuals()[0] < 1e-12


def test_torque_signs_follow_the_documented_conventions():
    sim = Simulator()
    sim.reset(speed=4.6)
    base = sim.accelerations()
    # positive steer torque accelerates the steer angle positively (steer right)
    assert sim.accelerations(steer_torque=1.0)[STEER] > base[STEER]
    # positive roll torque about a1 rolls right (positive roll)
    assert sim.accelerations(roll_torque=1.0)[ROLL] > base[ROLL]
    # positive T6 is a positive torque on the wheel about c2: it brakes forward motion
    ud = sim.accelerations(rear_wheel_torque=1.0)
    assert ud[REAR] > 0 and ud[X] < 0


def test_points_and_body_poses_in_the_nominal_configuration(sim):
    sim.reset(speed=0.0)
    p = sim.points()
    par = sim.parameters
    assert p['rear_contact'] == pytest.approx([0, 0, 0], abs=1e-15)
    assert p['rear_wheel_centre'] == pytest.approx([0, 0, -par['rr']], abs=1e-15)
    assert p['front_wheel_centre'] == pytest.approx([1.02, 0, -par['rf']], abs=1e-14)
    assert p['front_contact'] == pytest.approx([1.02, 0, 0], abs=1e-14)   # wheelbase w
    # Meijaard 2007 Table 1: rear body mass centre (0.3, 0, -0.9), front (0.9, 0, -0.7).
    assert p['rear_frame_mass_centre'] == pytest.approx([0.3, 0, -0.9], abs=1e-14)
    assert p['front_frame_mass_centre'] == pytest.approx([0.9, 0, -0.7], abs=1e-14)
    poses = sim.body_poses()
    for body, (pos, rot) in poses.items():
        assert rot @ rot.T == pytest.approx(np.eye(3), abs=1e-14), body
        assert np.linalg.det(rot) == pytest.approx(1.0, abs=1e-14)
    # c3 is the steer axis, tilted back by pi/10 from the downward vertical
    c3 = poses['rear_frame'][1][:, 2]
    assert c3 == pytest.approx([math.sin(math.pi / 10), 0, math.cos(math.pi / 10)], abs=1e-14)
