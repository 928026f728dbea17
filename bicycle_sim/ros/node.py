"""The ROS 2 node ``bicycle_sim``: a real-time Carvallo-Whipple bicycle driven by torques.

A thin layer over :class:`bicycle_sim.Simulator`: all physics comes from the simulator, all
frame conversions from :mod:`bicycle_sim.ros_conventions` (its docstring has the sign table),
and the fixed-rate scheduling from :mod:`bicycle_sim.realtime`.  All names are relative, so a
namespace holds one bicycle (``/clock`` excepted).

Subscriptions (``std_msgs/msg/Float64``, N m, REP-103 signs)
    ``steer_torque``       about the steer axis pointing up: positive steers left.
    ``rear_wheel_torque``  on the rear wheel from the rear frame: positive drives forward.
    ``roll_torque``        a disturbance from the ground on the rear frame about the forward
                           axis: positive leans the bicycle to the right (REP-103: x forward,
                           y left, z up, right-hand rule about x).

    A command holds until a new one arrives, for at most ``command_timeout`` seconds of
    simulation time (then it counts as zero).  Non-finite values are dropped (the previous
    value stays) and values beyond ``max_*_torque`` are clamped, each with a throttled warning.

Publications (every ``rate_hz / publish_rate_hz`` steps, stamped with simulation time)
    ``joint_states`` (sensor_msgs/JointState)  rear_wheel_joint, steer_joint,
        front_wheel_joint: position [rad], velocity [rad/s], effort [N m] = the torque applied
        during the last step (front wheel: 0).
    ``pose`` (geometry_msgs/PoseStamped), ``odom`` (nav_msgs/Odometry)  ``base_link``: the rear
        frame at the rear contact point in ``odom``, the identity orientation when upright and
        steered straight; the odometry twist is in ``base_link`` (linear velocity of the rear
        contact point, angular velocity of the rear frame).
    ``state`` (sensor_msgs/JointState)  the eight coordinates by name (x, y, yaw, roll, pitch,
        rear_wheel, steer, front_wheel) as position [m or rad] and their rates as velocity
        [m/s or rad/s], with the ROS signs of ros_conventions.STATE_SIGNS; effort [N m] the
        torque applied during the last step on each coordinate (roll, rear_wheel, steer; 0 on
        the others).
    ``markers`` (visualization_msgs/MarkerArray)  in ``odom``: namespaces ``wheels``
        (cylinders, id 0 rear, 1 front), ``spokes`` (a box across each wheel that turns with
        it), ``frame`` (id 0 rear frame: rear wheel centre to the steer axis point; 1 steer
        tube: d2 along the steer axis; 2 fork offset: d3 to the front wheel centre) and
        ``mass_centres`` (spheres: 0 rear frame, 1 front frame, 2 rear wheel, 3 front wheel).
    ``fallen`` (std_msgs/Bool, reliable, transient local)  true after a fall, false after a
        reset.
    ``/clock`` (rosgraph_msgs/Clock)  when ``publish_clock`` is true.
    ``diagnostics`` (diagnostic_msgs/DiagnosticArray, 1 Hz wall clock)  the loop statistics:
        sim_time, wall_time, real_time_factor (target and measured), steps, missed_deadlines,
        resynchronisations, dropped_steps, lateness_p50/p99/max/mean_us, lag_us (how far the
        simulation clock trails the wall clock), cpu_percent (of one core, since the last
        report), state (running, paused, fallen, diverged).  The same summary is logged at
        shutdown.

Services
    ``reset`` (std_srvs/Trigger)  back to the initial conditions in the current parameters; the
        simulation clock continues (stamps never go backwards), commands are cleared, ``fallen``
        becomes false; the paused state is kept.
    ``pause`` (std_srvs/SetBool)  true pauses, false resumes.  While paused (or stopped after a
        fall or a failed integration) messages keep coming at ``publish_rate_hz`` with the frozen
        stamp, and commands received then start their timeout at the frozen time.

Parameters: see :data:`PARAMETERS` (also ``config/bicycle_sim.yaml``).  ``duration`` [s] stops
the node after that much wall-clock time (0: run until SIGINT/SIGTERM), for ``DURATION=N make
run``.
"""

import math
import pathlib
import sys
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                ParameterType, SetParametersResult)
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from rclpy.task import Future
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64
from std_srvs.srv import SetBool, Trigger
from visualization_msgs.msg import MarkerArray

from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.errors import IntegrationError, ParameterError
from bicycle_sim.interface import conventions as rc
from bicycle_sim.loop.commands import NAMES as COMMAND_NAMES, StepClock, TorqueCommands
from bicycle_sim.recording import McapRecorder, qos_profile, RecordingError
from bicycle_sim.ros.messages import (BicycleMessages, COMMAND_TYPE, Snapshot, STATE_TOPICS,
                                      stamp)
from bicycle_sim.recording.runs import run_metadata
from bicycle_sim.loop.realtime import FixedRateScheduler, reduce_timer_slack, sleep_until
from bicycle_sim.interface.settings import (INITIAL as _INITIAL, ON_FALL_CHOICES, PARAMETERS,
                                  SPECS as _SPECS, publish_ratio, resolve_bicycle)

NODE_NAME = 'bicycle_sim'
#: Busy-wait this long [s] before each deadline after sleeping (trades CPU for lateness).
SPIN_WAIT = 50e-6
#: Fall this far behind the wall clock [s] and the loop resynchronises instead of catching up.
MAX_LAG = 0.5
#: GIL switch interval [s] of the node's process: bounds how long the executor thread can keep
#: the stepping thread waiting (Python's default is 5 ms).
SWITCH_INTERVAL = 200e-6
_THROTTLE = 1.0  # s between repeated warnings


def parameter_descriptor(spec):
    """Return the ParameterDescriptor of a :class:`ParameterSpec`."""
    kinds = {bool: ParameterType.PARAMETER_BOOL, int: ParameterType.PARAMETER_INTEGER,
             float: ParameterType.PARAMETER_DOUBLE, str: ParameterType.PARAMETER_STRING}
    descriptor = ParameterDescriptor(name=spec.name, type=kinds[type(spec.default)],
                                     description=spec.description, read_only=spec.read_only)
    if spec.range is not None:
        if isinstance(spec.default, int):
            descriptor.integer_range = [IntegerRange(
                from_value=spec.range[0], to_value=spec.range[1], step=0)]
        else:
            descriptor.floating_point_range = [FloatingPointRange(
                from_value=float(spec.range[0]), to_value=float(spec.range[1]), step=0.0)]
    return descriptor


class StartupError(Exception):
    """The node cannot start (bad parameters or bicycle file); the message says why."""


def declare_parameters(node, specs):
    """Declare every :class:`ParameterSpec` on node; return their values, name -> value."""
    for spec in specs:
        try:
            node.declare_parameter(spec.name, spec.default, parameter_descriptor(spec))
        except ParameterException as exc:
            raise StartupError(f'parameter {spec.name}: {exc}') from None
    return {spec.name: node.get_parameter(spec.name).value for spec in specs}


class BicycleSimNode(Node):
    """The bicycle_sim node (see the module docstring for its interface)."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        p = declare_parameters(self, PARAMETERS)
        self._rate_hz = int(p['rate_hz'])
        try:
            self._ratio = publish_ratio(self._rate_hz, p['publish_rate_hz'])
            if p['on_fall'] not in ON_FALL_CHOICES:
                raise ValueError(f'on_fall must be one of {ON_FALL_CHOICES}, '
                                 f'got {p["on_fall"]!r}')
            for name in ('frame_id', 'base_frame_id'):
                if not p[name].strip():
                    raise ValueError(f'{name} must not be empty')
            self._bicycle_path = resolve_bicycle(p['bicycle'])
            self._sim = Simulator(self._bicycle_path, dt=1.0 / self._rate_hz)
        except ParameterError as exc:
            raise StartupError(f'invalid bicycle file {p["bicycle"]!r}: {exc}') from None
        except (ValueError, OSError) as exc:
            raise StartupError(str(exc)) from None
        self._settings = p
        # Built while the bicycle is upright and straight (as the Simulator constructor leaves
        # it): its pitch is the offset that makes base_link's nominal orientation the identity.
        self._messages = BicycleMessages(self._sim, p['frame_id'], p['base_frame_id'])

        self._lock = threading.RLock()
        self._commands = TorqueCommands({n: p['max_' + n] for n in COMMAND_NAMES},
                                        _timeout_ns(p['command_timeout']))
        self._paused = False
        self._fallen = False
        self._diverged = False
        self._falls = 0
        self._step_clock = StepClock(self._rate_hz)   # its offset: the clock at the reset
        self._clock_ns = 0            # simulation clock now [ns], never decreases
        try:
            self._reset_simulator()
        except ValueError as exc:
            raise StartupError(f'initial conditions: {exc}') from None

        self._pending_rtf = None
        self._scheduler = FixedRateScheduler(1.0 / self._rate_hz, p['real_time_factor'],
                                             max_lag=MAX_LAG)

        # Interfaces.
        qos = QoSProfile(depth=10)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        types = {'joint_states': JointState, 'state': JointState, 'pose': PoseStamped,
                 'odom': Odometry, 'markers': MarkerArray}
        self._state_publishers = {topic: self.create_publisher(types[topic], topic, qos)
                            for topic in STATE_TOPICS}
        self._pub_fallen = self.create_publisher(Bool, 'fallen', latched)
        self._pub_diagnostics = self.create_publisher(DiagnosticArray, 'diagnostics', qos)
        self._pub_clock = (self.create_publisher(ClockMsg, '/clock', qos)
                           if p['publish_clock'] else None)
        for name in COMMAND_NAMES:
            self.create_subscription(Float64, name,
                                     lambda msg, name=name: self._on_command(name, msg), qos)
        self.create_service(Trigger, 'reset', self._on_reset)
        self.create_service(SetBool, 'pause', self._on_pause)
        self.add_on_set_parameters_callback(self._validate_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._diag_last = (time.monotonic(), time.process_time(), self._clock_ns)
        self._wall_start = time.monotonic()
        self.create_timer(1.0, self._publish_diagnostics, clock=steady)
        #: Done when the node should stop (``duration`` elapsed, or the stepping thread
        #: failed: then ``failure`` is the exception); main() spins until then.
        self.finished = Future()
        self.failure = None
        if p['duration'] > 0.0:
            self._duration_timer = self.create_timer(p['duration'], self._on_duration,
                                                     clock=steady)
        self._recorder = None
        if p['record']:
            self._start_recording(p['record'], qos, latched)
        self._publish_fallen()

        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name='bicycle_sim_step', daemon=True)
        self.get_logger().info(
            f'bicycle {self._bicycle_path} ({self._sim.backend} backend): '
            f'{self._rate_hz} Hz steps, publishing at {self._rate_hz / self._ratio:g} Hz, '
            f'real_time_factor {p["real_time_factor"]:g}'
            + (', /clock' if self._pub_clock else '')
            + (f', stopping after {p["duration"]:g} s' if p['duration'] > 0.0 else ''))
        self._thread.start()

    def _start_recording(self, target, qos, latched):
        path = pathlib.Path(target).expanduser()
        if path.suffix != '.mcap':
            path = path / time.strftime('%Y%m%d-%H%M%S.mcap')
        if not path.parent.is_dir():
            raise StartupError(f'record: directory does not exist: {path.parent}')
        topics = {t: (STATE_TOPICS[t], qos) for t in STATE_TOPICS}
        topics |= {'fallen': ('std_msgs/msg/Bool', latched),
                   'diagnostics': ('diagnostic_msgs/msg/DiagnosticArray', qos)}
        topics |= {name: (COMMAND_TYPE, qos) for name in COMMAND_NAMES}
        if self._pub_clock is not None:
            topics['/clock'] = ('rosgraph_msgs/msg/Clock', qos)
        self._record_names = {t: self.resolve_topic_name(t) for t in topics}
        settings = {k: v for k, v in self._settings.items() if k != 'record'}
        try:
            recorder = McapRecorder(path, run_metadata(self._sim, settings, 'node',
                                                       self._clock_ns))
            for topic, (msgtype, profile) in topics.items():
                recorder.add_topic(self._record_names[topic], msgtype, _rosbag2_qos(profile))
        except RecordingError as exc:
            raise StartupError(f'record: {exc}') from None
        self._recorder = recorder
        self.get_logger().info(f'recording to {path}')

    # --------------------------------------------------------------------------------------
    # life cycle

    def destroy_node(self):
        """Stop the stepping thread, log the loop statistics, then destroy the node."""
        stop = getattr(self, '_stop', None)
        summary = None
        logger_name = self.get_logger().name
        if stop is not None and not stop.is_set():
            stop.set()
            self._thread.join(timeout=2.0)
            summary = 'loop statistics: ' + ', '.join(
                f'{key}={value}' for key, value in self.statistics().items())
        recorder, self._recorder = getattr(self, '_recorder', None), None
        if recorder is not None:
            recorder.close()
            summary = (summary or '') + f'; recording closed: {recorder.path}'
        result = super().destroy_node()
        if summary is not None:
            # Not the node's logger: after SIGINT its /rosout publisher is gone.
            rclpy.logging.get_logger(logger_name).info(summary)
        return result

    def _on_duration(self):
        self._duration_timer.cancel()
        self.get_logger().info(f'duration {self._settings["duration"]:g} s elapsed, stopping')
        if not self.finished.done():
            self.finished.set_result(True)

    # --------------------------------------------------------------------------------------
    # simulation state (callers hold self._lock except in __init__)

    def _initial_conditions(self):
        s = self._settings
        return rc.initial_conditions_to_moore(**{name: s['initial_' + name]
                                                 for name in _INITIAL})

    def _reset_simulator(self):
        """Reset to the initial conditions; ValueError leaves everything unchanged."""
        self._sim.reset(**self._initial_conditions())
        self._step_clock = StepClock(self._rate_hz, self._clock_ns)
        self._commands.clear()
        self._fallen = False
        self._diverged = False

    def _running(self):
        return not (self._paused or self._fallen or self._diverged)

    def _active_torques(self):
        """Return the ROS command values in force now and how many steps they stay so."""
        values, change = self._commands.active(self._clock_ns)
        if change is None:
            return values, None
        return values, max(1, self._step_clock.steps_at(change) - self._sim.steps)

    def _advance(self, n):
        """Run ``n`` steps if the bicycle is running (under the lock)."""
        with self._lock:
            while n > 0 and self._running():
                values, limit = self._active_torques()
                m = n if limit is None else min(n, limit)
                t4, t6, t7 = rc.torques_from_commands(*values)
                try:
                    self._sim.step(m, roll_torque=t4, rear_wheel_torque=t6, steer_torque=t7)
                except IntegrationError as exc:
                    self._clock_ns = self._step_clock.at(self._sim.steps)
                    self._diverged = True
                    self.get_logger().error(f'{exc}; the bicycle is stopped until reset')
                    return
                n -= m
                self._clock_ns = self._step_clock.at(self._sim.steps)
                roll = self._sim.q[3]
                if abs(roll) > self._settings['fall_angle']:
                    self._on_fall(roll)

    def _on_fall(self, roll):
        self._falls += 1
        action = self._settings['on_fall']
        self.get_logger().warn(
            f'the bicycle fell at t = {self._sim.time:.3f} s after reset (clock '
            f'{self._clock_ns * 1e-9:.3f} s): roll = {roll:.4f} rad, beyond fall_angle '
            f'{self._settings["fall_angle"]:.4f} rad; on_fall={action}'
            + (': stopped until reset' if action == 'stop' else ': resetting'))
        self._fallen = True
        self._publish_fallen()
        if action == 'reset':
            try:
                self._reset_simulator()
            except ValueError as exc:
                self.get_logger().error(f'reset after the fall failed: {exc}')
                return
            self._publish_fallen()

    # --------------------------------------------------------------------------------------
    # stepping thread

    def _loop(self):
        reduce_timer_slack()
        scheduler = self._scheduler
        scheduler.start(time.monotonic())
        phase = 0   # steps since the last publication
        try:
            while not self._stop.is_set():
                if self._pending_rtf is not None:
                    rtf, self._pending_rtf = self._pending_rtf, None
                    scheduler.set_real_time_factor(rtf, time.monotonic())
                ratio = self._ratio
                if phase >= ratio:
                    phase = 0
                if scheduler.real_time_factor > 0.0:
                    if not sleep_until(scheduler.next_deadline(), spin=SPIN_WAIT,
                                       max_sleep=0.05):
                        continue
                    n = scheduler.poll(time.monotonic())
                elif self._running():
                    n = ratio - phase
                else:  # as fast as possible, but nothing to step: publish at the wall rate
                    self._stop.wait(ratio / self._rate_hz)
                    phase = 0
                    self._publish()
                    continue
                while n > 0 and not self._stop.is_set():
                    chunk = min(n, ratio - phase)
                    self._advance(chunk)
                    scheduler.advance(chunk)
                    n -= chunk
                    phase += chunk
                    if phase >= ratio:
                        phase = 0
                        self._publish()
        except Exception as exc:  # noqa: B902 - report, never die silently
            self.get_logger().fatal(f'stepping thread failed: {exc!r}; stopping the node')
            self.failure = exc
            if not self.finished.done():
                self.finished.set_result(False)

    # --------------------------------------------------------------------------------------
    # publishing

    def _snapshot(self):
        with self._lock:
            return Snapshot(self._sim, self._clock_ns)

    def _publish(self):
        """Publish (and record) the current state on every topic (the stepping thread)."""
        snap = self._snapshot()
        for topic, msg in self._messages.update(snap).items():
            self._send(self._state_publishers[topic], topic, msg, snap.clock_ns)
        if self._pub_clock is not None:
            self._send(self._pub_clock, '/clock', self._messages.clock, snap.clock_ns)

    def _send(self, publisher, topic, msg, clock_ns):
        """Publish msg; when recording, serialise it once and publish and record the bytes."""
        if self._recorder is None:
            publisher.publish(msg)
            return
        data = serialize_message(msg)
        publisher.publish(data)
        self._recorder.write(self._record_names[topic], data, clock_ns)

    def _record(self, topic, msg, clock_ns):
        """Add a received message to the recording (if any) at the simulation clock."""
        if self._recorder is not None:
            self._recorder.write(self._record_names[topic], serialize_message(msg), clock_ns)

    def _publish_fallen(self):
        self._send(self._pub_fallen, 'fallen', Bool(data=self._fallen), self._clock_ns)

    def statistics(self):
        """Loop statistics (the diagnostics values) as a dict."""
        s = self._scheduler.statistics.summary()
        now = time.monotonic()
        with self._lock:
            clock_ns = self._clock_ns
            status = ('diverged' if self._diverged else 'fallen' if self._fallen
                      else 'paused' if self._paused else 'running')
        return {
            'state': status,
            'sim_time': f'{clock_ns * 1e-9:.6f}',
            'wall_time': f'{now - self._wall_start:.6f}',
            'real_time_factor_target': f'{self._scheduler.real_time_factor:g}',
            'steps': s['ticks'],
            'missed_deadlines': s['missed_deadlines'],
            'resynchronisations': s['resynchronisations'],
            'dropped_steps': s['dropped_ticks'],
            'lateness_mean_us': f'{s["lateness_mean"] * 1e6:.1f}',
            'lateness_p50_us': f'{s["lateness_p50"] * 1e6:.1f}',
            'lateness_p99_us': f'{s["lateness_p99"] * 1e6:.1f}',
            'lateness_max_us': f'{s["lateness_max"] * 1e6:.1f}',
            'lag_us': f'{self._scheduler.lag() * 1e6:.1f}',
            'falls': self._falls,
        }

    def _publish_diagnostics(self):
        values = self.statistics()
        now, cpu = time.monotonic(), time.process_time()
        last_wall, last_cpu, last_clock = self._diag_last
        with self._lock:
            clock_ns = self._clock_ns
        self._diag_last = (now, cpu, clock_ns)
        wall = max(now - last_wall, 1e-9)
        values['real_time_factor'] = f'{(clock_ns - last_clock) * 1e-9 / wall:.4f}'
        values['cpu_percent'] = f'{100.0 * (cpu - last_cpu) / wall:.1f}'
        status = DiagnosticStatus(name=f'{self.get_name()}: simulation loop',
                                  hardware_id=self.get_fully_qualified_name())
        if values['state'] == 'diverged':
            status.level, status.message = DiagnosticStatus.ERROR, 'integration failed'
        elif values['state'] == 'fallen':
            status.level, status.message = DiagnosticStatus.WARN, 'fallen'
        else:
            status.level, status.message = DiagnosticStatus.OK, values['state']
        status.values = [KeyValue(key=key, value=str(value)) for key, value in values.items()]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = stamp(clock_ns)
        self._send(self._pub_diagnostics, 'diagnostics', msg, clock_ns)

    # --------------------------------------------------------------------------------------
    # callbacks (executor thread)

    def _on_command(self, name, msg):
        with self._lock:
            clock_ns = self._clock_ns
            warning = self._commands.receive(name, msg.data, clock_ns)
            self._record(name, msg, clock_ns)   # as received, at the clock it took effect
        # One call site per kind: rclpy throttles per call site.
        if warning is None:
            return
        kind, text = warning
        if kind == 'dropped':
            self.get_logger().warn(text, throttle_duration_sec=_THROTTLE)
        else:
            self.get_logger().warn(text, throttle_duration_sec=_THROTTLE)

    def _on_reset(self, request, response):
        with self._lock:
            try:
                self._reset_simulator()
            except ValueError as exc:
                response.success, response.message = False, f'reset failed: {exc}'
                return response
            self._publish_fallen()
            clock = self._clock_ns
        response.success = True
        response.message = f'reset to the initial conditions at clock {clock * 1e-9:.6f} s'
        self.get_logger().info(response.message)
        return response

    def _on_pause(self, request, response):
        with self._lock:
            self._paused = bool(request.data)
            clock = self._clock_ns
        response.success = True
        response.message = f'{"paused" if request.data else "running"} at clock ' \
                           f'{clock * 1e-9:.6f} s'
        self.get_logger().info(response.message)
        return response

    def _validate_parameters(self, parameters):
        """Refuse a live update that is invalid (types and ranges are checked by rclpy)."""
        problems = []
        for param in parameters:
            value = param.value
            spec = _SPECS.get(param.name)
            if spec is None:
                continue
            if isinstance(value, float) and not math.isfinite(value):
                problems.append(f'{param.name} must be finite, got {value!r}')
            elif param.name == 'publish_rate_hz':
                try:
                    publish_ratio(self._rate_hz, value)
                except ValueError as exc:
                    problems.append(str(exc))
            elif param.name == 'on_fall' and value not in ON_FALL_CHOICES:
                problems.append(f'on_fall must be one of {", ".join(ON_FALL_CHOICES)}, '
                                f'got {value!r}')
        if problems:
            return SetParametersResult(successful=False, reason='; '.join(problems))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, parameters):
        settings = dict(self._settings)
        for param in parameters:
            if param.name in settings:
                settings[param.name] = param.value
        self._settings = settings
        with self._lock:
            self._commands.limits = {n: settings['max_' + n] for n in COMMAND_NAMES}
            self._commands.timeout_ns = _timeout_ns(settings['command_timeout'])
        for param in parameters:
            if param.name == 'publish_rate_hz':
                self._ratio = publish_ratio(self._rate_hz, param.value)
            elif param.name == 'real_time_factor':
                self._pending_rtf = float(param.value)


def _timeout_ns(seconds):
    return int(round(float(seconds) * 1e9))


def _rosbag2_qos(profile):
    """rosbag2's dict form of an rclpy QoSProfile (depth, reliability, durability)."""
    return qos_profile(depth=profile.depth, reliability=profile.reliability.name.lower(),
                       durability=profile.durability.name.lower(),
                       history=profile.history.name.lower())


def run(make_node, name, args=None):
    """Run a node until SIGINT, SIGTERM or its ``finished`` future; return the exit status.

    Jazzy pattern: rclpy.init(); spin; KeyboardInterrupt and ExternalShutdownException end the
    spin quietly; finally destroy the node and try_shutdown.  rclpy's own signal handlers
    (SignalHandlerOptions.ALL, the default of rclpy.init) cover SIGTERM as well as SIGINT: they
    shut the context down, so the spin ends with ExternalShutdownException on the same path.
    Exit status 1 when the node cannot start (a StartupError: the message says why) or it
    reports a ``failure``.
    """
    rclpy.init(args=args)
    node = None
    status = 0
    try:
        node = make_node()
        rclpy.spin_until_future_complete(node, node.finished)
        if getattr(node, 'failure', None) is not None:
            status = 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except StartupError as exc:
        rclpy.logging.get_logger(name).fatal(str(exc))
        status = 1
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return status


def main(args=None):
    """The ``bicycle_sim_node`` executable (see :func:`run`)."""
    sys.setswitchinterval(SWITCH_INTERVAL)
    return run(BicycleSimNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
