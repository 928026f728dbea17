"""The balance controller on the simulated sensors alone (bicycle_sim.control.estimator).

In process: the benchmark bicycle at 3 m/s from a roll rate of 0.5 rad/s, the controller fed
by the complementary-filter estimate of the default (consumer MEMS) IMU and 4096-count
encoders, against the same controller fed the true state; the criteria of the truth-fed
controller's test (test_control.py): |roll| < 5 deg after 5 s, speed within 0.1 m/s of the
target after 10 s.  The figures the README states are printed by
benchmarks/bench_sensor_control.py.
"""

import math

import numpy as np
import pytest

from bicycle_sim import Simulator
from bicycle_sim.control import controller_for, simulate_closed_loop
from bicycle_sim.control.estimator import SensorEstimator, simulate_sensor_loop
from bicycle_sim.sensors.devices import SensorConfig, ZERO_NOISE
from bicycle_sim.sensors.suite import SensorSuite

SPEED, DURATION = 3.0, 20.0


@pytest.fixture(scope='module')
def setup():
    sim = Simulator()
    return sim, controller_for(sim=sim, target_speed=SPEED)


def _sensor_run(sim, controller, config):
    controller.reset()
    sim.reset(speed=SPEED, roll_rate=0.5)
    suite = SensorSuite(sim, config)
    return simulate_sensor_loop(sim, controller, suite, SensorEstimator(sim.parameters['rr']),
                                DURATION)


def test_the_sensor_fed_controller_rides_at_3_m_s_with_the_default_noise(setup):
    sim, controller = setup
    run = _sensor_run(sim, controller, SensorConfig())
    assert not run['fell']
    late = run['time'] >= 5.0
    assert np.abs(run['roll'][late]).max() < math.radians(5.0)
    assert np.abs(run['speed'][run['time'] >= 10.0] - SPEED).max() < 0.1
    # The estimate follows the truth: roll within 1 deg, speed within 0.1 m/s.
    assert np.abs(run['roll_estimate'] - run['roll'])[late].max() < math.radians(1.0)
    assert np.abs(run['speed_estimate'] - run['speed'])[late].max() < 0.1
    # Worse than the truth-fed controller, which settles to nothing.
    controller.reset()
    sim.reset(speed=SPEED, roll_rate=0.5)
    truth = simulate_closed_loop(sim, controller, DURATION)
    assert not truth['fell']
    rms = {name: math.sqrt(np.mean(r['roll'][late] ** 2))
           for name, r in (('sensors', run), ('truth', truth))}
    assert rms['truth'] < 1e-6 < rms['sensors'] < math.radians(1.0)


def test_with_exact_sensors_the_estimate_is_close_to_the_truth(setup):
    sim, controller = setup
    run = _sensor_run(sim, controller, SensorConfig(**ZERO_NOISE))
    assert not run['fell']
    late = run['time'] >= 5.0
    # The start (the lever arm of the IMU reads the roll acceleration as lean) has decayed
    # with the filter's time constant (1 s) from about 2 deg; then it follows to 1e-10 rad.
    assert np.abs(run['roll_estimate'] - run['roll'])[late].max() < math.radians(0.1)
    assert np.abs(run['roll_estimate'] - run['roll'])[run['time'] >= 15.0].max() < 1e-8
    assert np.abs(run['speed_estimate'] - run['speed'])[late].max() < 1e-3


def test_bad_estimator_arguments_are_refused_by_name():
    with pytest.raises(ValueError, match='tau must be a finite number > 0'):
        SensorEstimator(0.3, tau=0.0)
