"""The simulated devices (ROS-free): their configuration, the IMU and the joint encoders.

:class:`SensorConfig` holds every number of the sensors under the node's setting names
(:mod:`bicycle_sim.interface.settings` declares them with these defaults).  Default noise:
a consumer MEMS IMU of the class of TDK's ICM-42688-P and Bosch's BMI088 datasheets (gyro
noise density 0.005 deg/s/sqrt(Hz) = 8.7e-5 rad/s/sqrt(Hz) (ICM-42688-P: 0.0028, BMI088:
0.014); accelerometer 100 ug/sqrt(Hz) = 9.8e-4 m/s^2/sqrt(Hz) (ICM-42688-P: 70, BMI088:
175); 16-bit outputs at +/- 500 deg/s (2.7e-4 rad/s a count) and +/- 8 g (2.4e-3 m/s^2); a
residual bias after calibration of 1e-3 rad/s and 0.02 m/s^2 (2 mg); bias random walks
2e-5 rad/s^2/sqrt(Hz) and 2e-4 m/s^3/sqrt(Hz), the values of Kalibr's IMU noise model
example for a MEMS IMU), 200 Hz with 2 ms latency; encoders of 4096 counts a revolution
(12-bit) read at 100 Hz with 1 ms latency.

The encoders report the three joints of ``joint_states`` (rear_wheel_joint, steer_joint,
front_wheel_joint) in the same REP-103 signs (-q6, -q7, -q8, see
:mod:`bicycle_sim.interface.conventions`): the position is the count, floor(angle counts /
2 pi), times 2 pi / counts; the velocity, with ``encoder_velocity``, the difference of two
successive positions over the sample period (a backward difference, half a period late).
With 0 counts a revolution an encoder is ideal: exact position and velocity.
"""

import math
from typing import NamedTuple

import numpy as np

from bicycle_sim.dynamics.imu import ImuModel
from bicycle_sim.dynamics.names import FRONT_WHEEL, REAR_WHEEL, STEER
from bicycle_sim.sensors.noise import NoiseModel

__all__ = ['Encoders', 'EncoderSample', 'Imu', 'ImuSample', 'SensorConfig', 'ZERO_NOISE']

_TWO_PI = 2.0 * math.pi
_JOINTS = (REAR_WHEEL, STEER, FRONT_WHEEL)   # Moore index of each joint; ROS sign -1


class SensorConfig(NamedTuple):
    """Every number of the simulated sensors (units in the names' settings descriptions)."""

    sensor_seed: int = 0
    imu_rate_hz: float = 200.0
    imu_latency: float = 0.002
    imu_x: float = 0.3
    imu_y: float = 0.0
    imu_z: float = 0.5
    imu_gyro_noise_density: float = 8.7e-5
    imu_gyro_bias: float = 1e-3
    imu_gyro_bias_random_walk: float = 2e-5
    imu_gyro_resolution: float = 2.7e-4
    imu_accel_noise_density: float = 9.8e-4
    imu_accel_bias: float = 0.02
    imu_accel_bias_random_walk: float = 2e-4
    imu_accel_resolution: float = 2.4e-3
    encoder_rate_hz: float = 100.0
    encoder_latency: float = 0.001
    encoder_wheel_counts: int = 4096
    encoder_steer_counts: int = 4096
    encoder_velocity: bool = True

    @classmethod
    def from_settings(cls, settings):
        """The configuration of the sensor entries of a settings dict (others ignored)."""
        return cls(**{name: settings[name] for name in cls._fields if name in settings})


#: Noise, bias, quantisation and latency all zero: the sensors give the exact values.
ZERO_NOISE = {name: 0 * value for name, value in SensorConfig()._asdict().items()
              if name.startswith(('imu_gyro', 'imu_accel', 'encoder_wheel', 'encoder_steer'))
              or name.endswith('latency')}


class ImuSample(NamedTuple):
    """One IMU reading: stamp [ns] (when it was taken), angular velocity [rad/s] and specific
    force [m/s^2] in the sensor frame, and the exact values they were made from."""

    stamp_ns: int
    angular_velocity: np.ndarray
    linear_acceleration: np.ndarray
    exact_angular_velocity: np.ndarray
    exact_linear_acceleration: np.ndarray


class EncoderSample(NamedTuple):
    """One reading of the three joint encoders: stamp [ns], positions [rad], velocities
    [rad/s] (None without velocity estimation), REP-103 signs."""

    stamp_ns: int
    position: np.ndarray
    velocity: object


class Imu:
    """The IMU of a simulator with its gyro and accelerometer noise models."""

    def __init__(self, sim, config, rng):
        c = config
        self.model = ImuModel(sim, (c.imu_x, c.imu_y, c.imu_z))
        self.gyro = NoiseModel(c.imu_rate_hz, rng, c.imu_gyro_noise_density, c.imu_gyro_bias,
                               c.imu_gyro_bias_random_walk, c.imu_gyro_resolution,
                               name='imu_gyro')
        self.accel = NoiseModel(c.imu_rate_hz, rng, c.imu_accel_noise_density,
                                c.imu_accel_bias, c.imu_accel_bias_random_walk,
                                c.imu_accel_resolution, name='imu_accel')

    def reset(self):
        self.gyro.reset()
        self.accel.reset()

    def sample(self, stamp_ns):
        """Read the IMU at the simulator's current state."""
        omega, force = self.model.measure()
        return ImuSample(stamp_ns, self.gyro.apply(omega), self.accel.apply(force), omega, force)


def _counts(name, value):
    if isinstance(value, bool) or int(value) != value or not 0 <= value <= 2 ** 31:
        raise ValueError(f'{name} must be an integer in [0, 2^31] counts a revolution '
                         f'(0: ideal), got {value!r}')
    return int(value)


class Encoders:
    """The rear wheel, steer and front wheel encoders of a simulator."""

    def __init__(self, sim, config):
        self.sim = sim
        wheel = _counts('encoder_wheel_counts', config.encoder_wheel_counts)
        steer = _counts('encoder_steer_counts', config.encoder_steer_counts)
        self.counts = np.array([wheel, steer, wheel], dtype=float)
        self.period = 1.0 / float(config.encoder_rate_hz)
        self.estimate_velocity = bool(config.encoder_velocity)
        self.reset()

    def reset(self):
        """At a reset (step 0, one sample period before the first sample): the positions now
        are the previous ones of the first velocity estimate."""
        self._previous = self.positions(self.sim._q)

    def positions(self, q):
        """Measured positions [rad] (REP-103 signs) of Moore coordinates q."""
        angles = np.array([-q[i] for i in _JOINTS])
        out = angles.copy()
        quantised = self.counts > 0
        c = self.counts[quantised]
        out[quantised] = np.floor(angles[quantised] * c / _TWO_PI) * _TWO_PI / c + 0.0
        return out

    def sample(self, stamp_ns):
        """Read the encoders at the simulator's current state."""
        sim = self.sim
        position = self.positions(sim._q)
        velocity = None
        if self.estimate_velocity:
            exact = np.array([-sim._u[i] for i in _JOINTS])
            velocity = exact
            if np.any(self.counts > 0):
                difference = (position - self._previous) / self.period
                velocity = np.where(self.counts > 0, difference, exact)
        self._previous = position
        return EncoderSample(stamp_ns, position, velocity)
