"""The simulated sensors' ROS messages and their wiring to a run (the ``sensors`` setting).

``imu/data_raw`` (sensor_msgs/Imu, REP-145's name for an IMU without orientation) in
``imu_link`` (with ``frame_prefix``): angular velocity [rad/s] and linear acceleration
(specific force, +g up at rest) [m/s^2] in the sensor frame; no orientation
(``orientation_covariance[0] = -1``, as REP-145 says for an IMU without one); the covariances
diagonal, each the variance of one reading's error about its bias (white noise density^2
imu_rate_hz plus resolution^2 / 12; the bias is not in them), or
:data:`~bicycle_sim.interface.topics.EXACT_VARIANCE` for an ideal sensor (an all-zero
covariance would say "unknown").  Both are published reliable (REP-2003: a driver offers the
system default; its consumers subscribe with the sensor-data profile, best effort).
``sensors/joint_states`` (sensor_msgs/JointState): rear_wheel_joint, steer_joint,
front_wheel_joint positions from the encoder counts and, with ``encoder_velocity``, the
estimated velocities; no efforts.  Both are stamped when the reading was taken and published
``*_latency`` later (:mod:`bicycle_sim.sensors.suite`).  The messages are packed into fixed
CDR templates (:mod:`bicycle_sim.ros.cdr`), bit for bit those of the message objects.
"""

from sensor_msgs.msg import Imu, JointState

from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface.robot import IMU_LINK
from bicycle_sim.interface.topics import ENCODER_TOPIC, EXACT_VARIANCE, IMU_TOPIC
from bicycle_sim.loop.clock import stamp_from_ns
from bicycle_sim.ros.cdr import CdrTemplate
from bicycle_sim.ros.runner import StartupError
from bicycle_sim.sensors.suite import SensorSuite

__all__ = ['SensorMessages', 'SensorOutput', 'imu_position']

_STAMP = [('header.stamp.sec', 0, 0), ('header.stamp.nanosec', 0, 1)]


def imu_position(settings):
    """The IMU position (x, y, z) [m] in base_link of the settings, or None without sensors."""
    if not settings.get('sensors'):
        return None
    return tuple(float(settings[f'imu_{axis}']) for axis in 'xyz')


class SensorMessages:
    """The two sensor messages of a :class:`SensorSuite`: :meth:`imu` and :meth:`encoders`
    give their CDR bytes, :meth:`imu_message` and :meth:`encoder_message` the objects."""

    def __init__(self, suite, frame_prefix=''):
        variances = suite.variances()
        self.imu_msg = Imu()
        self.imu_msg.header.frame_id = frame_prefix + IMU_LINK
        self.imu_msg.orientation_covariance[0] = -1.0
        for i in range(3):
            self.imu_msg.angular_velocity_covariance[4 * i] = variances['gyro'] or EXACT_VARIANCE
            self.imu_msg.linear_acceleration_covariance[4 * i] = (variances['accel']
                                                                  or EXACT_VARIANCE)
        self.velocity = suite.encoders.estimate_velocity
        self.joint_msg = JointState(name=list(rc.JOINT_NAMES), position=[0.0] * 3,
                                    velocity=[0.0] * 3 if self.velocity else [])
        self._imu = CdrTemplate(self.imu_msg, _STAMP + [
            (f'{field}.{axis}', 1, 3 * j + i)
            for j, field in enumerate(('angular_velocity', 'linear_acceleration'))
            for i, axis in enumerate('xyz')])
        fields = ('position', 'velocity') if self.velocity else ('position',)
        self._joints = CdrTemplate(self.joint_msg, _STAMP + [
            (f'{field}[{i}]', 1, 3 * j + i) for j, field in enumerate(fields) for i in range(3)])

    def imu(self, reading):
        """The CDR bytes of ``imu`` for an :class:`~bicycle_sim.sensors.devices.ImuSample`."""
        return self._imu.pack(stamp_from_ns(reading.stamp_ns),
                              (*reading.angular_velocity, *reading.linear_acceleration))

    def encoders(self, reading):
        """The CDR bytes of ``sensors/joint_states`` for an ``EncoderSample``."""
        values = tuple(reading.position)
        if self.velocity:
            values += tuple(reading.velocity)
        return self._joints.pack(stamp_from_ns(reading.stamp_ns), values)

    def imu_message(self, reading):
        """The ``imu`` message object of a reading (the same contents as :meth:`imu`)."""
        msg = self.imu_msg
        msg.header.stamp.sec, msg.header.stamp.nanosec = stamp_from_ns(reading.stamp_ns)
        for vector, values in ((msg.angular_velocity, reading.angular_velocity),
                               (msg.linear_acceleration, reading.linear_acceleration)):
            vector.x, vector.y, vector.z = map(float, values)
        return msg

    def encoder_message(self, reading):
        """The ``sensors/joint_states`` message object of a reading."""
        msg = self.joint_msg
        msg.header.stamp.sec, msg.header.stamp.nanosec = stamp_from_ns(reading.stamp_ns)
        msg.position = [float(v) for v in reading.position]
        if self.velocity:
            msg.velocity = [float(v) for v in reading.velocity]
        return msg

    def pack(self, kind, reading):
        """(topic, CDR bytes) of a reading of kind 'imu' or 'encoders'."""
        if kind == 'imu':
            return IMU_TOPIC, self.imu(reading)
        return ENCODER_TOPIC, self.encoders(reading)


class SensorOutput:
    """The sensors of a run wired to its outputs: every reading goes to
    ``send(topic, cdr bytes, clock_ns)`` when it is due (under the loop's lock, at the clock
    of its delivery; :meth:`bicycle_sim.ros.outputs.Outputs.send` records and publishes)."""

    def __init__(self, loop, settings, send):
        self.suite = SensorSuite(loop.sim, settings, loop.rate_hz)
        self.messages = SensorMessages(self.suite, settings['frame_prefix'])
        self.send = send
        self.loop = loop
        #: Called with each reading's stamp [ns] before it goes out (lockstep's ``sent``).
        self.on_reading = None
        loop.sensors = self.suite
        loop.on_sensors = self.deliver

    @classmethod
    def attach(cls, loop, settings, send):
        """The SensorOutput of ``loop`` if the ``sensors`` setting is on, else None;
        StartupError names a bad sensor setting."""
        if not settings.get('sensors'):
            return None
        try:
            return cls(loop, settings, send)
        except ValueError as exc:
            raise StartupError(f'sensors: {exc}') from None

    def deliver(self, readings):
        """Send the readings due now (the loop's ``on_sensors``)."""
        for kind, reading in readings:
            topic, data = self.messages.pack(kind, reading)
            if self.on_reading is not None:
                self.on_reading(reading.stamp_ns)
            self.send(topic, data, self.loop.clock_ns)
