"""The sensors of one run: sample rates, latencies and the queue of readings (ROS-free).

:class:`SensorSuite` samples the IMU every ``rate_hz / imu_rate_hz`` steps and the encoders
every ``rate_hz / encoder_rate_hz`` steps (both must be integers; counted from the last reset,
at steps k > 0), and hands a reading taken at step k out at step k + latency (``imu_latency``,
``encoder_latency`` [s], whole steps), stamped with the clock at step k (when it was taken).
The stepping loop asks :meth:`SensorSuite.steps_until_event` how far it may step before the
next sample or delivery and calls :meth:`SensorSuite.update` after every chunk of steps.  One
generator (``numpy.random.default_rng(sensor_seed)``) makes the noise: the same seed and the
same run give the same readings.
"""

from collections import deque
import math

import numpy as np

from bicycle_sim.sensors.devices import Encoders, Imu, SensorConfig

__all__ = ['SensorSuite', 'steps_of']


def steps_of(name, seconds, rate_hz):
    """Whole steps of a latency [s] at rate_hz; ValueError unless it is >= 0 and whole."""
    seconds = float(seconds)
    steps = seconds * rate_hz
    if not (math.isfinite(seconds) and seconds >= 0.0) or abs(steps - round(steps)) > 1e-9 * max(
            1.0, steps):
        raise ValueError(f'{name} must be >= 0 s and a whole number of steps of 1 / rate_hz '
                         f'= {1.0 / rate_hz:g} s, got {seconds!r}')
    return int(round(steps))


def _period(name, rate, rate_hz):
    rate = float(rate)
    ratio = rate_hz / rate if math.isfinite(rate) and rate > 0.0 else math.nan
    if not (1.0 <= ratio and abs(ratio - round(ratio)) <= 1e-9 * ratio):
        raise ValueError(f'{name} must be in (0, rate_hz = {rate_hz:g}] Hz with rate_hz / '
                         f'{name} an integer, got {rate!r}')
    return int(round(ratio))


class SensorSuite:
    """The IMU and the encoders of ``sim`` stepped at ``rate_hz`` (see the module docstring).

    ``config``: a :class:`SensorConfig` or a settings dict with its names.
    """

    def __init__(self, sim, config=SensorConfig(), rate_hz=None):
        if not isinstance(config, SensorConfig):
            config = SensorConfig.from_settings(config)
        rate_hz = float(1.0 / sim.dt if rate_hz is None else rate_hz)
        self.config = config
        self.sim = sim
        self.rate_hz = rate_hz
        seed = config.sensor_seed
        if isinstance(seed, bool) or int(seed) != seed or seed < 0:
            raise ValueError(f'sensor_seed must be an integer >= 0, got {seed!r}')
        self.rng = np.random.default_rng(int(seed))
        self.imu = Imu(sim, config, self.rng)
        self.encoders = Encoders(sim, config)
        #: Steps between samples and of latency, per sensor ('imu', 'encoders').
        self.period = {'imu': _period('imu_rate_hz', config.imu_rate_hz, rate_hz),
                       'encoders': _period('encoder_rate_hz', config.encoder_rate_hz, rate_hz)}
        self.latency = {'imu': steps_of('imu_latency', config.imu_latency, rate_hz),
                        'encoders': steps_of('encoder_latency', config.encoder_latency,
                                             rate_hz)}
        self._devices = {'imu': self.imu, 'encoders': self.encoders}
        self._queue = deque()   # (due step, kind, reading), in due order
        self._sampled = -1

    def reset(self):
        """After a reset of the simulator: pending readings dropped, biases back to their
        turn-on values, the encoders' velocity estimate restarted (the generator goes on)."""
        self._queue.clear()
        self._sampled = -1
        self.imu.reset()
        self.encoders.reset()

    def steps_until_event(self):
        """Steps (>= 1) from the simulator's step count to the next sample or delivery."""
        steps = self.sim.steps
        n = min(p - steps % p for p in self.period.values())
        if self._queue:
            n = min(n, max(1, self._queue[0][0] - steps))
        return n

    def update(self, clock_ns):
        """Sample what is due at the simulator's step count (the clock ``clock_ns``); return
        the readings due now as [(kind, reading)], kind 'imu' or 'encoders'."""
        steps = self.sim.steps
        if steps != self._sampled and steps > 0:
            self._sampled = steps
            for kind, period in self.period.items():
                if steps % period == 0:
                    self._push(steps + self.latency[kind], kind,
                               self._devices[kind].sample(clock_ns))
        out = []
        queue = self._queue
        while queue and queue[0][0] <= steps:
            _, kind, reading = queue.popleft()
            out.append((kind, reading))
        return out

    def _push(self, due, kind, reading):
        queue = self._queue
        if not queue or queue[-1][0] <= due:
            queue.append((due, kind, reading))
            return
        index = len(queue)
        while index > 0 and queue[index - 1][0] > due:
            index -= 1
        queue.insert(index, (due, kind, reading))

    def variances(self):
        """{'gyro': variance, 'accel': variance} of one reading's error (covariance fields)."""
        return {'gyro': self.imu.gyro.variance, 'accel': self.imu.accel.variance}
