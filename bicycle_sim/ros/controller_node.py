"""The ROS 2 node ``balance_controller``: keeps the simulated bicycle upright at a target speed.

A thin layer over :mod:`bicycle_sim.control` (the gain design and the control law, ROS-free);
sign conversions come from :mod:`bicycle_sim.interface.conventions`.  All names are relative,
so it runs in the namespace of the bicycle it controls.

Subscription
    ``state`` (sensor_msgs/JointState, latched: started while the simulator is paused, it
        answers the state the simulator stands at)  the simulator's coordinates and rates by
        name, ROS signs (``bicycle_sim.ros.node``).  The control law runs once per message
        (the simulator's ``publish_rate_hz``, 100 Hz by default: keep it at 50 Hz or more)
        and publishes at once; the speed loop's integral advances by the difference of the
        message stamps (simulation time), so the controller follows any ``real_time_factor``
        without ``/clock``; only its watchdog (below) counts the node's clock.

    With ``input: sensors`` it reads the simulated sensors instead: ``imu/data_raw``
    (sensor_msgs/Imu) and ``sensors/joint_states`` (the encoders; the simulator with
    ``sensors:=true``), both subscribed with the sensor-data QoS (best effort, REP-2003),
    through
    the complementary filter of :mod:`bicycle_sim.control.estimator`; the law runs once per
    encoder message, the state timeout counts those.

Publication
    ``joint_command`` (sensor_msgs/JointState)  one message per state message, stamped with
        that message's stamp: the efforts [N m, REP-103 signs] of ``steer_joint`` (positive
        steers left: the scheduled LQR steer law) and ``rear_wheel_joint`` (positive drives
        forward: the PI speed loop on ``target_speed``).  The stamp lets a simulator in
        lockstep pair each answer with its state whatever the timing of the two processes.

    If no ``state`` message arrives for ``state_timeout`` seconds of the node's clock the node
    publishes zero torques every ``state_timeout / 5`` seconds (stamped with the last state
    answered, or 0: a simulator in lockstep, which waits for a later one, drops them), clears
    the speed integral and warns (throttled) until messages come back; before the first
    message it does the same but only logs once that it is waiting.  Run it with
    ``use_sim_time:=true`` (the launch files do): the clock is then the simulator's /clock, which
    stands while the simulation is paused, when no state comes either (the simulator publishes
    no stamp twice), so a pause is no silence; the watchdog fires only when states stop while
    simulated time goes on.  On wall time (``use_sim_time`` false) a pause longer than
    ``state_timeout`` clears the controller's integral (a run differs from one without the
    pause), and in lockstep so does a simulator that stalls that long.

Parameters: :data:`SETTINGS` (``ros2 param describe`` gives units and ranges).  The gains
are designed at start-up on the exact linearisation of the ``bicycle`` parameter file, which
must be the one the simulator runs.
"""

import math
import sys
import time

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.task import Future
from sensor_msgs.msg import Imu, JointState

from bicycle_sim import control
from bicycle_sim.control.estimator import SensorEstimator
from bicycle_sim.dynamics.parameters import load_parameters
from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.errors import ParameterError
from bicycle_sim.interface import conventions as rc, topics
from bicycle_sim.interface.settings import resolve_bicycle, SettingSpec
from bicycle_sim.loop.clock import ns_from_stamp, s_from_ns
from bicycle_sim.ros.messages import qos_profile, stamp
from bicycle_sim.ros.runner import run, StartupError
from bicycle_sim.ros.settings import declare_settings, validation_result

NODE_NAME = 'balance_controller'
_THROTTLE = 2.0   # s between repeated warnings
#: A stamp gap longer than this [s] (a pause, a reset) does not advance the speed integral.
MAX_INTEGRATION_STEP = 0.1
_W = control.DEFAULT_WEIGHTS

#: Every parameter of the node.
SETTINGS = (
    SettingSpec('target_speed', 4.6, 'Forward speed [m/s] the rear wheel torque holds.',
                (0.0, 30.0)),
    SettingSpec('max_steer_torque', 15.0, 'steer_torque commands are limited to +/- this '
                '[N m].', (0.01, 1000.0)),
    SettingSpec('max_rear_wheel_torque', 30.0, 'rear_wheel_torque commands are limited to '
                '+/- this [N m].', (0.01, 1000.0)),
    SettingSpec('speed_bandwidth', 1.0, 'Both poles of the PI speed loop are placed at '
                "-speed_bandwidth [rad/s] (gains from the model's d(speed')/d(torque)).",
                (0.01, 20.0), read_only=True),
    SettingSpec('state_timeout', 0.5, 'No state message for this long [s of the node clock: '
                'simulation time with use_sim_time, else wall time]: '
                'publish zero torques and warn.', (0.01, 60.0)),
    SettingSpec('bicycle', 'benchmark', 'Bicycle parameter file the gains are designed for '
                '(a path, or a name shipped in share/bicycle_sim/config/bicycles); must be '
                "the simulator's.", read_only=True),
    SettingSpec('schedule_min_speed', 0.5, 'Lowest LQR design speed [m/s]; below it the '
                'gains of this speed are used.', (0.05, 50.0), read_only=True),
    SettingSpec('schedule_max_speed', 12.0, 'Highest LQR design speed [m/s]; above it the '
                'gains of this speed are used.', (0.1, 50.0), read_only=True),
    SettingSpec('schedule_step', 0.25, 'Spacing of the LQR design speeds [m/s]; gains are '
                'interpolated linearly in between.', (0.01, 10.0), read_only=True),
    SettingSpec('bryson_roll', _W.roll, 'LQR weight (Bryson): acceptable roll [rad].',
                (1e-4, 10.0), read_only=True),
    SettingSpec('bryson_steer', _W.steer, 'LQR weight (Bryson): acceptable steer [rad].',
                (1e-4, 10.0), read_only=True),
    SettingSpec('bryson_roll_rate', _W.roll_rate, 'LQR weight (Bryson): acceptable roll '
                'rate [rad/s].', (1e-4, 100.0), read_only=True),
    SettingSpec('bryson_steer_rate', _W.steer_rate, 'LQR weight (Bryson): acceptable steer '
                'rate [rad/s].', (1e-4, 100.0), read_only=True),
    SettingSpec('bryson_steer_torque', _W.steer_torque, 'LQR weight (Bryson): acceptable '
                'steer torque [N m].', (1e-4, 1000.0), read_only=True),
    SettingSpec('duration', 0.0, 'Stop the node after this much wall-clock time [s]; '
                '0 = run until SIGINT/SIGTERM.', (0.0, 1e9), read_only=True),
    SettingSpec('input', 'state', 'What the control law reads [-]: "state" (the true state) or '
                '"sensors" (imu/data_raw and sensors/joint_states through the complementary '
                'filter of bicycle_sim.control.estimator; run the simulator with sensors:=true).',
                read_only=True, constraints='one of: state, sensors'),
    SettingSpec('roll_filter_time_constant', 1.0, 'With input "sensors": time constant [s] '
                'of the roll complementary filter (gyro above, gravity below).', (0.01, 100.0),
                read_only=True),
)
INPUTS = ('state', 'sensors')
_SPECS = {spec.name: spec for spec in SETTINGS}
#: State entries the control law reads.
_NEEDED = ('x', 'y', 'yaw', 'roll', 'steer')


def schedule_speeds(lowest, highest, step):
    """Design speeds [m/s] from ``lowest`` to ``highest`` (included) in steps of ``step``."""
    if not highest > lowest:
        raise ValueError(f'schedule_max_speed ({highest!r}) must exceed schedule_min_speed '
                         f'({lowest!r})')
    n = int(math.floor((highest - lowest) / step + 1e-9))
    speeds = [lowest + i * step for i in range(n + 1)]
    if highest - speeds[-1] > 1e-9:
        speeds.append(highest)
    return speeds


def design_controller(p):
    """The controller the node runs with settings ``p`` (name -> value, all of them).

    ParameterError for a bad bicycle file, ValueError for bad settings.
    """
    weights = control.BrysonWeights(
        roll=p['bryson_roll'], steer=p['bryson_steer'], roll_rate=p['bryson_roll_rate'],
        steer_rate=p['bryson_steer_rate'], steer_torque=p['bryson_steer_torque'])
    speeds = schedule_speeds(p['schedule_min_speed'], p['schedule_max_speed'],
                             p['schedule_step'])
    return control.controller_for(
        sim=Simulator(resolve_bicycle(p['bicycle'])), target_speed=p['target_speed'],
        weights=weights, speeds=speeds, speed_bandwidth=p['speed_bandwidth'],
        max_steer_torque=p['max_steer_torque'],
        max_rear_wheel_torque=p['max_rear_wheel_torque'])


class BalanceControllerNode(Node):
    """The balance_controller node (see the module docstring for its interface)."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        p = declare_settings(self, SETTINGS)
        try:
            start = time.perf_counter()
            self._controller = design_controller(p)
            design_time = time.perf_counter() - start
        except ParameterError as exc:
            raise StartupError(f'invalid bicycle file {p["bicycle"]!r}: {exc}') from None
        except (ValueError, OSError) as exc:
            raise StartupError(str(exc)) from None
        if p['input'] not in INPUTS:
            raise StartupError(f'input must be one of {", ".join(INPUTS)}, got {p["input"]!r}')
        self._state_timeout = p['state_timeout']
        self._estimator = None
        self._index = None          # name -> index in the state message, cached
        self._names = None
        self._last_stamp_ns = None  # of the previous state message (simulation time)
        self._last_arrival = self.get_clock().now()
        self._stale = False
        self._received = 0

        def qos(name):
            return qos_profile(topics.topic(name).qos)
        # Offered reliable (the simulator's command subscriptions are best effort, which takes
        # reliable and best-effort publishers alike); state with the table's QoS (latched: the
        # frozen state of a paused simulator), the sensors as REP-2003's consumers (best effort).
        self._pub = self.create_publisher(JointState, topics.JOINT_COMMAND_TOPIC,
                                          qos_profile(topics.DEFAULT_QOS))
        self._command = JointState(name=['steer_joint', 'rear_wheel_joint'])
        self._answered_ns = 0   # the stamp of the last state answered
        if p['input'] == 'state':
            self.create_subscription(JointState, 'state', self._on_state, qos('state'))
        else:
            self._subscribe_sensors(p)
        self.add_on_set_parameters_callback(self._validate_settings)
        self.add_post_set_parameters_callback(self._apply_settings)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._watchdog = self.create_timer(max(0.01, self._state_timeout / 5.0),
                                           self._check_state)   # the node's clock
        #: Done when the node should stop (``duration`` elapsed); main() spins until then.
        self.finished = Future()
        if p['duration'] > 0.0:
            self._duration_timer = self.create_timer(p['duration'], self._on_duration,
                                                     clock=steady)
        schedule = self._controller.schedule
        gains = self._controller.speed_gains
        self.get_logger().info(
            f'bicycle {resolve_bicycle(p["bicycle"])}: LQR steer gains at '
            f'{len(schedule.speeds)} speeds '
            f'{schedule.speeds[0]:g}..{schedule.speeds[-1]:g} m/s (designed in '
            f'{design_time:.2f} s), speed loop kp = {gains.kp:.3g} N m/(m/s), '
            f'ki = {gains.ki:.3g} N m/m; target_speed {p["target_speed"]:g} m/s')

    # --------------------------------------------------------------------------------------
    # callbacks

    def _lookup(self, names):
        index = {name: i for i, name in enumerate(names)}
        missing = [name for name in _NEEDED if name not in index]
        if missing:
            raise ValueError(f'state message lacks {", ".join(missing)}')
        return index

    def _subscribe_sensors(self, p):
        """Input 'sensors': the estimator, fed by imu; the law runs at each encoder reading."""
        rr = load_parameters(resolve_bicycle(p['bicycle']))['rr']
        self._estimator = SensorEstimator(rr, tau=p['roll_filter_time_constant'])
        sensor_data = qos_profile(topics.SENSOR_DATA_QOS)
        self.create_subscription(Imu, topics.IMU_TOPIC, self._on_imu, sensor_data)
        self.create_subscription(JointState, topics.ENCODER_TOPIC, self._on_encoders,
                                 sensor_data)

    def _on_imu(self, msg):
        w, f = msg.angular_velocity, msg.linear_acceleration
        values = (w.x, w.y, w.z, f.x, f.y, f.z)
        if all(math.isfinite(v) for v in values):
            self._estimator.imu(ns_from_stamp(msg.header.stamp), values[:3], values[3:])

    def _on_encoders(self, msg):
        if len(msg.position) < 3 or len(msg.velocity) < 3 or not all(
                math.isfinite(v) for v in list(msg.position) + list(msg.velocity)):
            self.get_logger().warn('sensors/joint_states without 3 finite positions and '
                                   'velocities (encoder_velocity must be true); ignored',
                                   throttle_duration_sec=_THROTTLE)
            return
        stamp_ns = ns_from_stamp(msg.header.stamp)
        self._estimator.encoders(stamp_ns, msg.position, msg.velocity)
        self._run_law(stamp_ns, *self._estimator.state())

    def _on_state(self, msg):
        if msg.name != self._names:
            try:
                self._index = self._lookup(msg.name)
            except ValueError as exc:
                self.get_logger().warn(f'{exc}; ignored', throttle_duration_sec=_THROTTLE)
                return
            self._names = list(msg.name)
        i = self._index
        try:
            pos = [msg.position[i[name]] for name in _NEEDED]
            vel = [msg.velocity[i[name]] for name in _NEEDED]
        except IndexError:
            self.get_logger().warn('state message with too few positions or velocities; '
                                   'ignored', throttle_duration_sec=_THROTTLE)
            return
        values = pos + vel
        if not all(math.isfinite(v) for v in values):
            self.get_logger().warn('non-finite state message ignored',
                                   throttle_duration_sec=_THROTTLE)
            return
        x, y, yaw, roll, steer = pos
        x_rate, y_rate, _, roll_rate, steer_rate = vel
        sign = rc.STATE_SIGNS   # ROS value = sign * model value (and back)
        self._run_law(ns_from_stamp(msg.header.stamp), sign['roll'] * roll,
                      sign['steer'] * steer, sign['roll'] * roll_rate,
                      sign['steer'] * steer_rate, control.forward_speed(x_rate, y_rate, yaw))

    def _run_law(self, stamp_ns, roll, steer, roll_rate, steer_rate, speed):
        """The control law on a state (Moore signs) stamped stamp_ns; publish the torques."""
        dt = 0.0
        if self._last_stamp_ns is not None:
            dt = s_from_ns(stamp_ns - self._last_stamp_ns)
            if not 0.0 < dt <= MAX_INTEGRATION_STEP:
                dt = 0.0
        self._last_stamp_ns = stamp_ns
        self._last_arrival = self.get_clock().now()
        self._received += 1
        if self._stale:
            self._stale = False
            self.get_logger().info('state messages are arriving again' if self._received > 1
                                   else 'state messages are arriving')

        t7, t6 = self._controller.update(roll, steer, roll_rate, steer_rate, speed, dt)
        _, rear_cmd, steer_cmd = rc.commands_from_torques(0.0, t6, t7)
        self._answered_ns = stamp_ns
        self._publish(steer_cmd, rear_cmd)

    def _publish(self, steer_cmd, rear_cmd):
        """Publish the torques as the answer to the state stamped ``_answered_ns``."""
        msg = self._command
        msg.header.stamp = stamp(self._answered_ns)
        msg.effort = [float(steer_cmd), float(rear_cmd)]
        self._pub.publish(msg)

    def _check_state(self):
        now = self.get_clock().now()
        silent = (now - self._last_arrival).nanoseconds * 1e-9
        if silent < 0.0:   # the simulation clock was reset to 0: count from now
            self._last_arrival = now
        if silent <= self._state_timeout:
            return
        if not self._stale:
            self._stale = True
            self._controller.reset()
            if self._estimator is not None:
                self._estimator.reset()
            self._last_stamp_ns = None
        self._publish(0.0, 0.0)
        # Two call sites: rclpy throttles each separately.
        if self._received == 0:   # waiting for the simulator is normal: say so once
            self.get_logger().info('waiting for state messages; publishing zero torques',
                                   once=True)
        else:
            self.get_logger().warn(f'no state message for {silent:.1f} s (state_timeout '
                                   f'{self._state_timeout:g} s): publishing zero torques',
                                   throttle_duration_sec=_THROTTLE)

    def _on_duration(self):
        self._duration_timer.cancel()
        self.get_logger().info('duration elapsed, stopping')
        if not self.finished.done():
            self.finished.set_result(True)

    def _validate_settings(self, parameters):
        """Refuse a live update the control law rejects (types, ranges: checked by rclpy)."""
        return validation_result(parameters, _SPECS)

    def _apply_settings(self, parameters):
        for param in parameters:
            if param.name in ('target_speed', 'max_steer_torque', 'max_rear_wheel_torque'):
                self._controller.configure(**{param.name: param.value})
            elif param.name == 'state_timeout':
                self._state_timeout = float(param.value)


def main(args=None):
    """The ``balance_controller`` executable (see :func:`bicycle_sim.ros.runner.run`)."""
    return run(BalanceControllerNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
