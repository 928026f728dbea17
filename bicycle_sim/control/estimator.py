"""The balance controller's state from the simulated sensors alone (ROS-free).

:class:`SensorEstimator` gives the control law's inputs (roll, steer, their rates, the forward
speed; Moore signs) from the IMU (``imu``: sensor frame = base_link's axes, REP-103) and the
joint encoders (``sensors/joint_states``, REP-103 signs):

* roll rate: the gyro's x (forward) component;
* roll: a complementary filter, ``roll <- a (roll + rate dt) + (1 - a) roll_g`` with
  ``a = tau / (tau + dt)``: the gyro integrated at high frequencies, the direction of gravity
  at low ones.  ``roll_g`` is the lean of the measured specific force, ``atan2(f_y, f_z)``,
  less the lean the centripetal acceleration ``v r`` of the turn adds, ``atan2(v r, g)``
  (r the yaw rate ``w_y sin(roll) + w_z cos(roll)``, v the rear encoder's speed): in a steady
  turn the specific force is along the bicycle's plane, and without the correction the filter
  would read the turn's lean as upright;
* steer, steer rate: the steer encoder (-position, -velocity: Moore signs), the rate through a
  first-order low-pass filter of time constant ``steer_rate_tau`` (the difference of counts
  is coarse: 2 pi / 4096 rad in 10 ms is 0.15 rad/s);
* speed: the rear wheel encoder's velocity times the rear wheel radius.

:func:`simulate_sensor_loop` runs a :class:`~bicycle_sim.control.law.BalanceController` on the
estimate in process, the sensors sampled and delivered as in the node
(:class:`bicycle_sim.sensors.suite.SensorSuite`).
"""

import math

import numpy as np

from bicycle_sim.dynamics.names import ROLL, STEER, X_RATE, Y_RATE, YAW
from bicycle_sim.errors import IntegrationError

__all__ = ['SensorEstimator', 'simulate_sensor_loop']


class SensorEstimator:
    """Roll, steer, their rates and the speed from IMU and encoder readings (see the module
    docstring); ``rear_radius`` [m], ``g`` [m/s^2], time constants ``tau`` [s] (roll) and
    ``steer_rate_tau`` [s]."""

    def __init__(self, rear_radius, g=9.81, tau=1.0, steer_rate_tau=0.02):
        for name, value in (('rear_radius', rear_radius), ('g', g), ('tau', tau),
                            ('steer_rate_tau', steer_rate_tau)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f'{name} must be a finite number > 0, got {value!r}')
        self.rear_radius, self.g = float(rear_radius), float(g)
        self.tau, self.steer_rate_tau = float(tau), float(steer_rate_tau)
        self.reset()

    def reset(self):
        """Forget the readings: the estimate starts again from the next ones."""
        self.roll = self.roll_rate = self.steer = self.steer_rate = self.speed = 0.0
        self._imu_stamp = self._encoder_stamp = None

    def imu(self, stamp_ns, angular_velocity, specific_force):
        """Take an IMU reading (sensor frame: x forward, y left, z up; rad/s, m/s^2)."""
        wx, wy, wz = (float(v) for v in angular_velocity)
        fx, fy, fz = (float(v) for v in specific_force)
        yaw_rate = wy * math.sin(self.roll) + wz * math.cos(self.roll)
        roll_g = math.atan2(fy, fz) - math.atan2(self.speed * yaw_rate, self.g)
        if self._imu_stamp is None:
            self.roll = roll_g
        else:
            dt = max(0.0, (stamp_ns - self._imu_stamp) * 1e-9)
            a = self.tau / (self.tau + dt)
            self.roll = a * (self.roll + wx * dt) + (1.0 - a) * roll_g
        self._imu_stamp = stamp_ns
        self.roll_rate = wx

    def encoders(self, stamp_ns, position, velocity):
        """Take an encoder reading: rear_wheel_joint, steer_joint, front_wheel_joint positions
        [rad] and velocities [rad/s] (REP-103 signs)."""
        self.steer = -float(position[1])
        self.speed = float(velocity[0]) * self.rear_radius
        rate = -float(velocity[1])
        if self._encoder_stamp is None:
            self.steer_rate = rate
        else:
            dt = max(0.0, (stamp_ns - self._encoder_stamp) * 1e-9)
            b = dt / (self.steer_rate_tau + dt)
            self.steer_rate += b * (rate - self.steer_rate)
        self._encoder_stamp = stamp_ns

    def take(self, kind, reading):
        """Take a reading of a SensorSuite ('imu' or 'encoders')."""
        if kind == 'imu':
            self.imu(reading.stamp_ns, reading.angular_velocity, reading.linear_acceleration)
        else:
            self.encoders(reading.stamp_ns, reading.position, reading.velocity)

    def state(self):
        """(roll, steer, roll_rate, steer_rate, speed), Moore signs, as the control law takes."""
        return self.roll, self.steer, self.roll_rate, self.steer_rate, self.speed


def simulate_sensor_loop(sim, controller, suite, estimator, duration, control_period=0.01,
                         fall_angle=math.pi / 4):
    """Run ``controller`` on ``estimator``'s state, fed by ``suite`` (a SensorSuite of
    ``sim``), from sim's current state for ``duration`` [s]; the torques are computed every
    ``control_period`` [s] (a multiple of sim.dt) from the readings delivered so far and held.

    Returns a dict of arrays at the control instants: ``time``, the true ``roll``, ``steer``
    [rad] and ``speed`` [m/s], the estimates ``roll_estimate``, ``steer_estimate``,
    ``speed_estimate``, the torques; ``fell`` and ``fall_time`` as simulate_closed_loop's.
    """
    from bicycle_sim.control.closed_loop import steps_per_period
    from bicycle_sim.control.law import forward_speed
    n = steps_per_period(sim, control_period)
    total = int(round(duration / sim.dt))
    keys = ('time', 'roll', 'steer', 'speed', 'roll_estimate', 'steer_estimate',
            'speed_estimate', 'steer_torque', 'rear_wheel_torque')
    log = {key: [] for key in keys}
    t7 = t6 = 0.0
    fall_time, start = None, sim.steps
    while sim.steps - start < total:
        done = sim.steps - start
        if done % n == 0:
            roll, steer, roll_rate, steer_rate, speed = estimator.state()
            t7, t6 = controller.update(roll, steer, roll_rate, steer_rate, speed,
                                       control_period if done else 0.0)
            q, u = sim.q, sim.u
            true = (q[ROLL], q[STEER], forward_speed(u[X_RATE], u[Y_RATE], q[YAW]))
            for key, value in zip(keys, (sim.time, *true, roll, steer, speed, t7, t6)):
                log[key].append(value)
        m = min(n - done % n, suite.steps_until_event(), total - done)
        try:
            sim.step(m, steer_torque=t7, rear_wheel_torque=t6)
        except IntegrationError:
            fall_time = sim.time
            break
        for kind, reading in suite.update(round(sim.time * 1e9)):
            estimator.take(kind, reading)
        if abs(sim.q[ROLL]) > fall_angle:
            fall_time = sim.time
            break
    result = {key: np.array(values) for key, values in log.items()}
    result['fell'] = fall_time is not None
    result['fall_time'] = fall_time
    return result
