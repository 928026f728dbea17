"""The simulated sensors (bicycle_sim.sensors): noise statistics, quantisation, rates,
latencies, reproducibility, and exact values with zero noise.

Statistical tolerances: a sample mean of N independent errors of standard deviation sigma is
within 5 sigma / sqrt(N) of the bias, a sample standard deviation within 5 / sqrt(2 N) of
sigma relatively (five standard errors: a false failure about once in 3 million runs; the
seeds are fixed, so a run is deterministic anyway).
"""

import math

import numpy as np
import pytest

from bicycle_sim import Simulator
from bicycle_sim.dynamics.imu import ImuModel
from bicycle_sim.interface import conventions as rc
from bicycle_sim.sensors.devices import SensorConfig, ZERO_NOISE
from bicycle_sim.sensors.noise import NoiseModel
from bicycle_sim.sensors.suite import SensorSuite


def _run(suite, steps, **torques):
    """Step suite.sim as the loop does; return [(delivery step, kind, reading)]."""
    sim, out = suite.sim, []
    while sim.steps < steps:
        sim.step(min(suite.steps_until_event(), steps - sim.steps), **torques)
        out += [(sim.steps, kind, r) for kind, r in suite.update(round(sim.time * 1e9))]
    return out


def test_white_noise_and_bias_statistics():
    rate, n = 500.0, 200_000
    model = NoiseModel(rate, np.random.default_rng(3), density=2e-3, bias=0.05, axes=3)
    errors = np.array([model.apply([1.0, -2.0, 0.5]) for _ in range(n)]) - [1.0, -2.0, 0.5]
    sigma = 2e-3 * math.sqrt(rate)
    assert model.sigma == sigma and model.variance == sigma ** 2
    assert np.abs(errors.mean(axis=0) - 0.05).max() < 5 * sigma / math.sqrt(n)
    assert np.abs(errors.std(axis=0, ddof=1) / sigma - 1).max() < 5 / math.sqrt(2 * n)


def test_bias_random_walk_statistics():
    rate, n, walk = 100.0, 100_000, 0.01
    model = NoiseModel(rate, np.random.default_rng(4), random_walk=walk, axes=2)
    errors = np.array([model.apply([0.0, 0.0]) for _ in range(n)])
    steps = np.diff(errors, axis=0)   # the bias's increments: walk sqrt(dt) each
    expected = walk * math.sqrt(1.0 / rate)
    assert np.abs(steps.mean(axis=0)).max() < 5 * expected / math.sqrt(n)
    assert np.abs(steps.std(axis=0, ddof=1) / expected - 1).max() < 5 / math.sqrt(2 * n)
    model.reset()
    assert np.array_equal(model.current_bias, [0.0, 0.0])


def test_quantisation():
    model = NoiseModel(100.0, np.random.default_rng(0), resolution=0.01, axes=3)
    x = np.array([0.123456, -0.004999, 2.0])
    y = model.apply(x)
    assert np.allclose(y, [0.12, -0.0, 2.0], atol=1e-15)
    assert np.abs(y - x).max() <= 0.005
    assert model.variance == pytest.approx(0.01 ** 2 / 12, rel=1e-15)


def test_zero_noise_gives_the_exact_values_bit_for_bit():
    sim = Simulator()
    sim.reset(speed=4.0, roll_rate=0.5, steer_rate=-0.3)
    suite = SensorSuite(sim, SensorConfig(**ZERO_NOISE, imu_rate_hz=1000.0))
    check = ImuModel(sim)
    seen = {'imu': 0, 'encoders': 0}
    while sim.steps < 300:
        sim.step(suite.steps_until_event(), steer_torque=0.3)
        for kind, r in suite.update(round(sim.time * 1e9)):
            seen[kind] += 1
            if kind == 'imu':
                omega, force = check.measure()
                assert np.array_equal(r.angular_velocity, omega)
                assert np.array_equal(r.linear_acceleration, force)
            else:
                assert np.array_equal(r.position, rc.joint_positions(sim.q))
                assert np.array_equal(r.velocity, rc.joint_velocities(sim.u))
    assert seen == {'imu': 300, 'encoders': 30}


def test_imu_noise_statistics_at_rest_match_the_configuration():
    """At rest upright the exact values are (0, 0, 0) and (0, 0, g): over 40 000 readings the
    errors' mean is the bias and their deviation sqrt(density^2 rate + resolution^2 / 12)."""
    sim = Simulator()
    config = SensorConfig(imu_rate_hz=1000.0, imu_latency=0.0, imu_gyro_bias_random_walk=0.0,
                          imu_accel_bias_random_walk=0.0, sensor_seed=11)
    suite = SensorSuite(sim, config)
    n = 40_000
    readings = [r for _, kind, r in _run(suite, n) if kind == 'imu']
    assert len(readings) == n
    for field, exact, bias, var in (
            ('angular_velocity', [0.0, 0.0, 0.0], config.imu_gyro_bias,
             suite.variances()['gyro']),
            ('linear_acceleration', [0.0, 0.0, 9.81], config.imu_accel_bias,
             suite.variances()['accel'])):
        errors = np.array([getattr(r, field) for r in readings]) - exact
        sigma = math.sqrt(var)
        assert np.abs(errors.mean(axis=0) - bias).max() < 5 * sigma / math.sqrt(n), field
        assert np.abs(errors.std(axis=0, ddof=1) / sigma - 1).max() < 5 / math.sqrt(2 * n)
    gyro_sigma = config.imu_gyro_noise_density * math.sqrt(1000.0)
    assert suite.variances()['gyro'] == pytest.approx(
        gyro_sigma ** 2 + config.imu_gyro_resolution ** 2 / 12, rel=1e-14)


def test_rates_and_latencies_are_as_configured():
    sim = Simulator()
    sim.reset(speed=3.0)
    suite = SensorSuite(sim, SensorConfig(imu_rate_hz=250.0, imu_latency=0.003,
                                          encoder_rate_hz=50.0, encoder_latency=0.007))
    out = _run(suite, 1000)
    for kind, period, latency in (('imu', 4, 3), ('encoders', 20, 7)):
        got = [(step, r.stamp_ns) for step, k, r in out if k == kind]
        taken = [round(stamp * 1e-6) for _, stamp in got]       # ms = steps at 1 kHz
        assert taken == list(range(period, 1000 - latency + 1, period)), kind
        assert all(step - t == latency for (step, _), t in zip(got, taken)), kind


def test_encoders_count_and_estimate_velocity():
    sim = Simulator()
    sim.reset(speed=4.0, steer_rate=0.5, roll_rate=0.2)
    suite = SensorSuite(sim, SensorConfig(encoder_latency=0.0, encoder_wheel_counts=1000,
                                          encoder_steer_counts=512))
    out = [r for _, kind, r in _run(suite, 300) if kind == 'encoders']
    assert len(out) == 30
    previous = None
    for r in out:
        q = None
        counts = np.array([1000, 512, 1000])
        ticks = r.position * counts / (2 * math.pi)
        assert np.abs(ticks - np.round(ticks)).max() < 1e-9   # whole counts
        if previous is not None:
            assert np.allclose(r.velocity, (r.position - previous) / 0.01, rtol=0, atol=1e-12)
        previous = r.position
        del q
    # The last reading is the floor of the true angle: within one count below it.
    truth = rc.joint_positions(sim.q)
    step = 2 * math.pi / np.array([1000, 512, 1000])
    assert np.all(out[-1].position <= truth + 1e-12)
    assert np.all(truth - out[-1].position < step)


def test_the_seed_makes_the_noise_reproducible():
    def readings(seed):
        sim = Simulator()
        sim.reset(speed=3.0, roll_rate=0.3)
        suite = SensorSuite(sim, SensorConfig(sensor_seed=seed))
        return np.array([r.angular_velocity for _, kind, r in _run(suite, 200)
                         if kind == 'imu'])
    a, b, c = readings(5), readings(5), readings(6)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


@pytest.mark.parametrize('change, message', [
    ({'imu_rate_hz': 300.0}, 'imu_rate_hz must be in'),
    ({'encoder_rate_hz': 2000.0}, 'encoder_rate_hz must be in'),
    ({'imu_latency': 0.0005}, 'imu_latency must be >= 0 s and a whole number of steps'),
    ({'imu_gyro_noise_density': -1.0}, 'imu_gyro noise density must be a finite number >= 0'),
    ({'encoder_steer_counts': 1.5}, 'encoder_steer_counts must be an integer'),
    ({'sensor_seed': -1}, 'sensor_seed must be an integer >= 0'),
])
def test_bad_configurations_are_refused_by_name(change, message):
    with pytest.raises(ValueError, match=message):
        SensorSuite(Simulator(), SensorConfig(**change))


def _loop(sensors):
    from bicycle_sim.interface import settings as st
    from bicycle_sim.loop.simulation import SimulationLoop
    settings = dict(st.defaults(), initial_speed=3.0)
    sim = Simulator()
    loop = SimulationLoop(sim, settings)
    got = []
    if sensors:
        loop.sensors = SensorSuite(sim, SensorConfig(encoder_rate_hz=50.0))
        loop.on_sensors = lambda readings: got.extend(
            (loop.sim.steps, loop.clock_ns, kind, r) for kind, r in readings)
    return loop, got


def test_the_loop_delivers_the_readings_and_sensors_do_not_change_the_trajectory():
    plain, _ = _loop(False)
    loop, got = _loop(True)
    for each in (plain, loop):
        each.tick(600)
    # The chunks end at every sample and delivery: the steps are the same, bit for bit.
    assert np.array_equal(plain.sim.q, loop.sim.q) and np.array_equal(plain.sim.u, loop.sim.u)
    imu = [(steps, clock, r.stamp_ns) for steps, clock, kind, r in got if kind == 'imu']
    assert [s for s, _, _ in imu] == list(range(7, 601, 5))   # taken at 5, 10, ... + 2 ms
    assert all(clock - stamp == 2_000_000 for _, clock, stamp in imu)
    encoders = [s for s, _, kind, _ in got if kind == 'encoders']
    assert encoders == list(range(21, 601, 20))
    # A reset drops what is pending and starts the sampling again from step 0.
    loop.tick(4)   # a reading taken at step 605 is pending (due at 607)
    got.clear()
    loop.reset()
    loop.tick(7)
    assert [(s, kind) for s, _, kind, _ in got] == [(7, 'imu')]
    assert got[0][3].stamp_ns == loop.clock.at(5)


def test_the_urdf_has_the_imu_link_where_the_imu_is():
    yourdfpy = pytest.importorskip('yourdfpy')
    import io
    from bicycle_sim.interface.robot import RobotModel
    sim = Simulator()
    position = (0.31, -0.02, 0.47)
    model = RobotModel.of(sim, imu_position=position)
    urdf = yourdfpy.URDF.load(io.StringIO(model.urdf()))
    assert urdf.validate()
    assert 'imu_link' in urdf.link_map and urdf.joint_map['imu_joint'].type == 'fixed'
    T = urdf.get_transform(frame_to='imu_link', frame_from='base_link')
    assert np.array_equal(T[:3, 3], position) and np.array_equal(T[:3, :3], np.eye(3))
    # The ROS-free IMU model's point is that link: rear wheel centre + R_C offset, in odom.
    imu = ImuModel(sim, position)
    P, R = sim.geometry()
    point = P[1] + R[0] @ imu.offset
    base = rc.base_rotation(R[0], sim.q[4])
    assert np.abs(rc.position_to_ros(point) - (rc.position_to_ros(P[1]) + base @ position)
                  ).max() < 1e-15
    assert 'imu_link' not in RobotModel.of(sim).urdf()
