"""Benchmark: how much worse the balance controller rides on the simulated sensors.

The benchmark bicycle at 3 m/s from a roll rate of 0.5 rad/s for ``--duration`` s (default
30), in process: the balance controller fed the true state (``simulate_closed_loop``) and the
same controller fed the sensor estimate (``simulate_sensor_loop``: the complementary filter
of bicycle_sim.control.estimator on the default consumer MEMS IMU at 200 Hz and 4096-count
encoders at 100 Hz), for ``--seeds`` noise seeds.  Prints, after the first 5 s, the RMS and
largest roll and steer, the RMS steer torque, the RMS speed error and the estimate's RMS roll
error, for the truth and for each seed (and their mean over the seeds).

Usage: ``python benchmarks/bench_sensor_control.py [--duration 30] [--seeds 5]``.
"""

import argparse
import math

import numpy as np

from bicycle_sim import Simulator
from bicycle_sim.control import controller_for, simulate_closed_loop
from bicycle_sim.control.estimator import SensorEstimator, simulate_sensor_loop
from bicycle_sim.sensors.devices import SensorConfig
from bicycle_sim.sensors.suite import SensorSuite

SPEED, SETTLE = 3.0, 5.0


def figures(run, estimate=True):
    late = run['time'] >= SETTLE

    def rms(x):
        return math.sqrt(float(np.mean(np.asarray(x)[late] ** 2)))
    out = {'rms_roll_deg': math.degrees(rms(run['roll'])),
           'max_roll_deg': math.degrees(float(np.abs(run['roll'][late]).max())),
           'rms_steer_deg': math.degrees(rms(run['steer'])),
           'max_steer_deg': math.degrees(float(np.abs(run['steer'][late]).max())),
           'rms_steer_torque_Nm': rms(run['steer_torque']),
           'rms_speed_error_m_s': rms(run['speed'] - SPEED)}
    if estimate:
        out['rms_roll_estimate_error_deg'] = math.degrees(rms(run['roll_estimate']
                                                              - run['roll']))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--duration', type=float, default=30.0)
    parser.add_argument('--seeds', type=int, default=5)
    args = parser.parse_args()
    sim = Simulator()
    controller = controller_for(sim=sim, target_speed=SPEED)
    controller.reset()
    sim.reset(speed=SPEED, roll_rate=0.5)
    truth = simulate_closed_loop(sim, controller, args.duration)
    rows = [('truth', figures(truth, estimate=False), truth['fell'])]
    for seed in range(args.seeds):
        controller.reset()
        sim.reset(speed=SPEED, roll_rate=0.5)
        suite = SensorSuite(sim, SensorConfig(sensor_seed=seed))
        run = simulate_sensor_loop(sim, controller, suite,
                                   SensorEstimator(sim.parameters['rr']), args.duration)
        rows.append((f'sensors, seed {seed}', figures(run), run['fell']))
    keys = list(rows[1][1])
    print(f'{args.duration:g} s at {SPEED:g} m/s from roll rate 0.5 rad/s; figures after '
          f'{SETTLE:g} s')
    print(f'{"run":18s} fell ' + ' '.join(f'{k:>14s}' for k in keys))
    for name, values, fell in rows:
        print(f'{name:18s} {str(fell):5s}'
              + ' '.join(f'{values.get(k, math.nan):14.3g}' for k in keys))
    mean = {k: float(np.mean([v[k] for _, v, _ in rows[1:]])) for k in keys}
    print(f'{"sensors, mean":18s} {"":5s}' + ' '.join(f'{mean[k]:14.3g}' for k in keys))


if __name__ == '__main__':
    main()
