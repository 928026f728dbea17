"""The ROS 2 node ``bicycle_sim``: a real-time Carvallo-Whipple bicycle driven by torques.

ROS wiring over :class:`bicycle_sim.loop.simulation.SimulationLoop`, which owns the run (the
simulator, commands, clock, pause, falls); frame conversions come from
:mod:`bicycle_sim.interface.conventions` (its docstring has the sign table), the topics from
:mod:`bicycle_sim.interface.topics`, the fixed-rate scheduling from
:mod:`bicycle_sim.loop.realtime`.  All names are relative, so a namespace holds one bicycle
(``/clock``, ``/diagnostics``, ``/tf`` and ``/tf_static`` excepted: ``frame_prefix`` keeps the
TF trees of several bicycles apart).

Subscriptions (``std_msgs/msg/Float64``, N m, REP-103 signs)
    ``steer_torque``       about the steer axis pointing up: positive steers left.
    ``rear_wheel_torque``  on the rear wheel from the rear frame: positive drives forward.
    ``roll_torque``        a disturbance from the ground on the rear frame about the forward
                           axis: positive leans the bicycle to the right (REP-103: x forward,
                           y left, z up, right-hand rule about x).

    ``joint_command`` (sensor_msgs/msg/JointState)  the same rear wheel and steer torques as
                           efforts of ``rear_wheel_joint``/``steer_joint`` in one message,
                           stamped with the state they answer (lockstep matches the stamp):
                           :mod:`bicycle_sim.ros.command_inputs`.

    A command holds until a new one arrives, for at most ``command_timeout`` seconds of
    simulation time (then it counts as zero).  Non-finite values are dropped (the previous
    value stays) and values beyond ``max_*_torque`` are clamped, each with a throttled warning.

Publications (every ``rate_hz / publish_rate_hz`` steps, stamped with simulation time, each
stamp once: :mod:`bicycle_sim.ros.publication`)
    ``joint_states`` (sensor_msgs/JointState)  rear_wheel_joint, steer_joint,
        front_wheel_joint: position [rad], velocity [rad/s], effort [N m] = the torque applied
        during the last step (front wheel: 0).
    ``pose`` (geometry_msgs/PoseStamped), ``odom`` (nav_msgs/Odometry)  ``base_link``: the rear
        frame at the rear wheel centre in ``odom``, the identity orientation when upright and
        steered straight; the odometry twist is in ``base_link`` (linear velocity of the rear
        wheel centre, angular velocity of the rear frame).
    ``/tf`` (tf2_msgs/TFMessage)  ``odom -> base_link`` (equal to ``pose``) and the moving
        links of :mod:`bicycle_sim.interface.robot`: ``base_link -> rear_wheel``,
        ``base_link -> front_frame``, ``front_frame -> front_wheel``.
    ``/tf_static`` (transient local), ``robot_description`` (std_msgs/String, transient local)
        published once at start: the fixed frames (the mass centres) and the URDF.
    ``state`` (sensor_msgs/JointState, latched)  the eight coordinates by name (x, y [m]:
        the rear contact point; yaw, roll, pitch [rad]: the rear frame's, pitch = -q5, about
        -0.314 rad upright, where base_link's is 0; rear_wheel, steer, front_wheel [rad]) as
        position and their rates as velocity [m/s or rad/s], with the ROS signs of
        conventions.STATE_SIGNS; effort [N m] the torque applied during the last step on each
        coordinate (roll, rear_wheel, steer; 0 on the others).
    ``markers`` (visualization_msgs/MarkerArray)  in ``odom``: namespaces ``wheels``
        (cylinders, id 0 rear, 1 front), ``spokes`` (a box across each wheel that turns with
        it), ``frame`` (id 0 rear frame: rear wheel centre to the steer axis point; 1 steer
        tube: d2 along the steer axis; 2 fork offset: d3 to the front wheel centre) and
        ``mass_centres`` (spheres: 0 rear frame, 1 front frame, 2 rear wheel, 3 front wheel).
    ``fallen`` (std_msgs/Bool, reliable, transient local)  true after a fall, false after a
        reset.
    ``events`` (std_msgs/String)  a JSON object for each reset, pause, resume and live
        parameter change (recorded: analysis and replay go through them).
    ``/clock`` (rosgraph_msgs/Clock)  unless ``publish_clock`` is false: before every
        message stamped later (publications and sensor readings).
    Every frame id is prefixed by ``frame_prefix``.  With ``foxglove_port`` the same topics
    (and the torque commands, with the same guards) are served on a Foxglove WebSocket server
    (:mod:`bicycle_sim.ros.foxglove`).
    ``/diagnostics`` (diagnostic_msgs/DiagnosticArray, 1 Hz wall clock, also while paused;
        status ``<fully qualified node name>: simulation loop``)  the loop statistics:
        sim_time, wall_time, real_time_factor (target and measured), steps (integrated: none
        while paused, fallen or diverged; ``sim_time * rate_hz`` unless a reset restarted the
        clock), ticks (of the fixed-rate loop, also while nothing moves), missed_deadlines,
        resynchronisations, dropped_steps, lateness_p50/p99/max/mean_us, lag_us (how far the
        simulation clock trails the wall clock), cpu_percent (of one core, since the last
        report), state (running, paused, fallen, diverged), joint_command_stamp_ns (of the
        last joint_command taken).  The same summary is logged at shutdown.

Services
    ``reset`` (std_srvs/Trigger)  back to the initial conditions in the current parameters; the
        simulation clock continues (stamps never go backwards), commands are cleared, ``fallen``
        becomes false; the paused state is kept.
    ``pause`` (std_srvs/SetBool)  true pauses, false resumes (refused while the bicycle is
        stopped by a fall or a failed integration: reset it first).  While nothing moves no
        stamped message is published (the latched ``state`` holds the frozen state), and
        commands received then start their timeout at the frozen time.
    simulation_interfaces (step_simulation, simulate_steps, reset_simulation, entity state...):
        :mod:`bicycle_sim.ros.sim_control`.

The end of a run: with ``duration`` > 0 the node exits (status 0, the recording closed) once
that much simulated time has elapsed (paused time does not count), or at once when the bicycle
stops for good before: a fall with ``on_fall: stop`` (or a fall whose reset failed) or a failed
integration, as headless ``bicycle_sim simulate`` ends; no reset is waited for, and the
recording ends with the state at the fall and ``fallen`` true (``bicycle_sim analyze``: fell at
that time).  With ``duration`` 0 it runs until SIGINT/SIGTERM, and a fall with ``on_fall:
stop`` stops the bicycle until ``reset``.

Parameters: :data:`bicycle_sim.interface.settings.SETTINGS` (``config/bicycle_sim.yaml``);
stepping (real time, as fast as possible, lockstep, ``duration``): :mod:`bicycle_sim.loop.driver`.
"""

import json
import sys
import threading
import time

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.task import Future
from std_msgs.msg import Bool, Float64, String
from std_srvs.srv import SetBool, Trigger

from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.errors import ParameterError, RecordingError
from bicycle_sim.interface import settings as st, topics
from bicycle_sim.interface.settings import SETTINGS
from bicycle_sim.loop.clock import ns_from_s, s_from_ns
from bicycle_sim.loop.driver import Driver
from bicycle_sim.loop.realtime import FixedRateScheduler
from bicycle_sim.loop.simulation import SimulationLoop
from bicycle_sim.ros.command_inputs import CommandInputs, THROTTLE as _THROTTLE
from bicycle_sim.ros.messages import BicycleMessages, diagnostic_array
from bicycle_sim.ros.outputs import Outputs
from bicycle_sim.ros.publication import Publication
from bicycle_sim.ros.runner import run, StartupError
from bicycle_sim.ros.sensors import SensorOutput
from bicycle_sim.ros.settings import declare_settings, validation_result
from bicycle_sim.ros.sim_control import SimulationControl

NODE_NAME = 'bicycle_sim'
#: Busy-wait this long [s] before each deadline after sleeping (trades CPU for lateness).
SPIN_WAIT = 50e-6
#: Fall this far behind the wall clock [s] and the loop resynchronises instead of catching up.
MAX_LAG = 0.5
#: GIL switch interval [s] of the node's process: bounds how long the executor thread can keep
#: the stepping thread waiting (Python's default is 5 ms).
SWITCH_INTERVAL = 200e-6


def make_loop(settings):
    """The node's SimulationLoop and messages for its settings; StartupError says what is
    wrong."""
    try:
        st.check(settings)
        path = st.resolve_bicycle(settings['bicycle'])
        sim = Simulator(path, dt=1.0 / int(settings['rate_hz']))
    except ParameterError as exc:
        raise StartupError(f'invalid bicycle file {settings["bicycle"]!r}: {exc}') from None
    except (ValueError, OSError) as exc:
        raise StartupError(str(exc)) from None
    # Built while the bicycle is upright and straight (as the Simulator constructor leaves
    # it): its pitch is the offset that makes base_link's nominal orientation the identity.
    messages = BicycleMessages.of_settings(sim, settings)
    loop = SimulationLoop(sim, settings, reset=False)
    try:
        loop.reset()
    except ValueError as exc:
        raise StartupError(f'initial conditions: {exc}') from None
    return loop, messages, path


class BicycleSimNode(Node):
    """The bicycle_sim node (see the module docstring for its interface)."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        settings = declare_settings(self, SETTINGS)
        self._loop, self._messages, self._bicycle_path = make_loop(settings)
        sensors = SensorOutput.attach(self._loop, settings,
                                      lambda *args: self._publication.send_reading(*args))
        self._rate_hz = self._loop.rate_hz
        self._scheduler = FixedRateScheduler(1.0 / self._rate_hz, settings['real_time_factor'],
                                             max_lag=MAX_LAG)
        self._create_interfaces(settings)
        if sensors is not None and self._lockstep is not None:
            sensors.on_reading = self._lockstep.sent   # a controller may answer the readings
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._diag_last = (time.monotonic(), time.process_time(), self._loop.clock_ns)
        self._wall_start = time.monotonic()
        self.create_timer(1.0, self._publish_diagnostics, clock=steady)
        #: Done when the node should stop (the run with a ``duration`` is over: that much
        #: simulated time elapsed, or the bicycle stopped for good before; QUITTING; or the
        #: stepping thread failed: then ``failure`` is the exception); main() spins until then.
        self.finished = Future()
        self.failure = None
        end_ns = (self._loop.clock_ns + ns_from_s(settings['duration'])
                  if settings['duration'] > 0.0 else None)
        self._driver = Driver(self._loop, self._scheduler, SPIN_WAIT, self._lockstep, end_ns,
                              on_end=self._on_end)
        self._commands.submit = self._driver.submit
        #: ``writing PATH failed after N messages: REASON`` once the recording failed.
        self.recording_error = None
        self._start_outputs(settings)
        self._connect_loop()
        if settings['start_paused']:
            self._loop.pause(True)
        for topic, msg in self._messages.static(self._loop.clock_ns).items():
            self._out.send(topic, msg, self._loop.clock_ns)
        self._publish_fallen()

        self._thread = threading.Thread(target=self._step_loop, name='bicycle_sim_step',
                                        daemon=True)
        self.get_logger().info(
            f'bicycle {self._bicycle_path} ({self._loop.sim.backend} backend): '
            f'{self._rate_hz} Hz steps, publishing at '
            f'{self._rate_hz / self._loop.publish_ratio:g} Hz, '
            f'real_time_factor {settings["real_time_factor"]:g}'
            + (', /clock' if settings['publish_clock'] else '')
            + (', lockstep' if settings['lockstep'] else '')
            + (f', stopping after {settings["duration"]:g} s of simulated time'
               if settings['duration'] > 0.0 else ''))
        self._thread.start()

    def _create_interfaces(self, settings):
        """Publishers and subscriptions from the topic table; the services."""
        specs = topics.enabled(settings)
        self._out = Outputs(self, specs)
        self._commands = CommandInputs(self, self._loop, specs, settings)
        self._lockstep = self._commands.lockstep
        self._publication = Publication(self._out, self._messages, self._loop, self._lockstep)
        self.create_service(Trigger, 'reset', self._on_reset)
        self.create_service(SetBool, 'pause', self._on_pause)
        self._control = SimulationControl(self, self._loop, self._messages.robot,
                                          settings['frame_prefix'] + settings['frame_id'],
                                          self.quit)
        self._loop.on_steps_done = self._control.steps_done
        self.add_on_set_parameters_callback(self._validate_settings)
        self.add_post_set_parameters_callback(self._apply_settings)

    def _start_outputs(self, settings):
        """The recording and the Foxglove view, when the settings ask for them."""
        if settings['record']:
            path = self._out.start_recording(settings['record'], self._loop.sim, settings,
                                             self._loop.clock_ns, topics.recorded(settings),
                                             self._on_record_error)
            self.get_logger().info(f'recording to {path}')
        if settings['foxglove_port']:
            port = self._out.start_view(
                settings['foxglove_port'], settings['foxglove_address'], self._commands.receive,
                dict(settings, robot_description=self._messages.robot_description.data),
                lambda text: self.get_logger().warn(text, throttle_duration_sec=_THROTTLE))
            self.get_logger().info(f'Foxglove WebSocket server on ws://'
                                   f'{settings["foxglove_address"]}:{port}')

    def _on_record_error(self, exc):
        """Writing the recording failed (once): log, diagnostics ERROR, exit status 1."""
        recorder = self._out.recorder
        self.recording_error = recorder.error_text() if recorder else str(exc)
        self.get_logger().error(f'{self.recording_error}; the simulation goes on unrecorded')

    def _connect_loop(self):
        loop = self._loop
        loop.on_publish = self._publication.publish_state
        loop.on_command = self._record_command
        loop.on_fall = self._on_fall
        loop.on_reset = self._publish_fallen
        loop.on_event = self._send_event
        loop.on_diverge = lambda exc: self.get_logger().error(
            f'{exc}; ' + ('the run ends' if self._driver.end_ns is not None
                          else 'the bicycle is stopped until reset'))
        loop.on_reset_failed = lambda exc: self.get_logger().error(
            f'reset after the fall failed: {exc}')

    # --------------------------------------------------------------------------------------
    # life cycle

    def destroy_node(self):
        """Stop the stepping thread, log the loop statistics, then destroy the node."""
        driver = getattr(self, '_driver', None)
        stop = driver.stop if driver is not None else None
        summary = None
        logger_name = self.get_logger().name
        if stop is not None and not stop.is_set():
            stop.set()
            self._thread.join(timeout=2.0)
            summary = 'loop statistics: ' + ', '.join(
                f'{key}={value}' for key, value in self.statistics().items())
        failed = None
        try:
            out = getattr(self, '_out', None)
            recorder = out.close() if out is not None else None
            if recorder is not None:
                summary = (summary or '') + f'; recording closed: {recorder.path}'
        except RecordingError as exc:   # logged as one line; main() exits with status 1
            failed = self.recording_error = f'recording failed: {exc} (those are readable)'
        result = super().destroy_node()
        # Not the node's logger: after SIGINT its /rosout publisher is gone.
        for log, text in ((rclpy.logging.get_logger(logger_name).info, summary),
                          (rclpy.logging.get_logger(logger_name).error, failed)):
            if text is not None:
                log(text)
        return result

    def _on_end(self):
        """The run with a ``duration`` is over (stepping thread): that much simulated time
        elapsed, or the bicycle fell (``on_fall: stop``) or diverged before."""
        loop = self._loop
        duration = f'duration {loop.settings["duration"]:g} s'
        if loop.stopped:
            what = 'diverged' if loop.diverged else 'fell'
            text = (f'the bicycle {what} at clock {s_from_ns(loop.clock_ns):.3f} s ({duration} '
                    'of simulated time): stopping')
        else:
            text = f'{duration} of simulated time elapsed, stopping'
        self.get_logger().info(text)
        self.quit()

    def quit(self):
        """Stop the node cleanly (main() returns 0), from any thread."""
        if not self.finished.done():
            self.finished.set_result(True)

    def _on_fall(self, roll):
        loop = self._loop
        action = loop.settings['on_fall']
        then = ('resetting' if action == 'reset'
                else 'stopped until reset' if self._driver.end_ns is None
                else 'the run ends')   # a run with a duration ends at a fall (Driver)
        self.get_logger().warn(   # throttled: with on_fall=reset falls can follow at once
            f'the bicycle fell at t = {loop.sim.time:.3f} s after reset (clock '
            f'{s_from_ns(loop.clock_ns):.3f} s, fall {loop.falls}): {loop.fall_text(roll)}; '
            f'on_fall={action}: {then}', throttle_duration_sec=_THROTTLE)
        self._publish_fallen()

    # --------------------------------------------------------------------------------------
    # stepping thread

    def _step_loop(self):
        try:
            self._driver.run()
        except Exception as exc:  # noqa: B902 - report, never die silently
            if self._driver.stop.is_set() or not self.context.ok():
                # Stopping, or the context was shut down under the thread (not by run(),
                # which stops the thread first): a publish failed because of that, the end.
                return
            self.get_logger().fatal(f'stepping thread failed: {exc!r}; stopping the node')
            self.failure = exc
            if not self.finished.done():
                self.finished.set_result(False)

    # --------------------------------------------------------------------------------------
    # publishing

    def _send_event(self, kind, info):
        """Publish (and record) a loop event as JSON on ``events`` (under the loop's lock)."""
        if 'time_reset_from_ns' in info:   # the clock went back to 0: a new epoch of stamps
            self._publication.time_reset()
            if self._out.recorder is not None:
                self._out.recorder.restart_time(info['time_reset_from_ns'])
        self._out.send(topics.EVENTS_TOPIC, String(data=json.dumps({'event': kind, **info})),
                       info['clock_ns'])

    def _record_command(self, name, value, clock_ns):
        """Add a command to the recording (if any), as received, at the clock it took effect."""
        self._out.record(name, Float64(data=value), clock_ns)

    def _publish_fallen(self):
        self._out.send('fallen', Bool(data=self._loop.fallen), self._loop.clock_ns)

    def statistics(self):
        """Loop statistics (the diagnostics values) as a dict."""
        return self._driver.statistics(self._wall_start)

    def _publish_diagnostics(self):
        """The 1 Hz heartbeat (also while nothing moves), stamped with the latest simulation
        time published; its status is named after the node's fully qualified name, so that the
        bicycles of several namespaces stay apart in a diagnostic aggregator."""
        if self._lockstep is not None and not self._loop.running:
            self._lockstep.refresh()   # lockstep_publishers: who answers once it resumes
        values = self.statistics()
        now, cpu = time.monotonic(), time.process_time()
        last_wall, last_cpu, last_clock = self._diag_last
        with self._loop.lock:
            clock_ns = self._loop.clock_ns
        self._diag_last = (now, cpu, clock_ns)
        wall = max(now - last_wall, 1e-9)
        values['real_time_factor'] = f'{s_from_ns(clock_ns - last_clock) / wall:.4f}'
        values['cpu_percent'] = f'{100.0 * (cpu - last_cpu) / wall:.1f}'
        values['joint_command_stamp_ns'] = self._commands.last_stamp_ns   # None: none yet
        name = self.get_fully_qualified_name()
        stamp_ns = self._publication.stamp_ns()
        msg = diagnostic_array(f'{name}: simulation loop', name, values, stamp_ns,
                               self.recording_error)
        self._out.send('/diagnostics', msg, stamp_ns)

    # --------------------------------------------------------------------------------------
    # callbacks (executor thread)

    def _on_reset(self, request, response):
        try:
            self._loop.reset()
        except ValueError as exc:
            response.success, response.message = False, f'reset failed: {exc}'
            return response
        response.success = True
        response.message = ('reset to the initial conditions at clock '
                            f'{s_from_ns(self._loop.clock_ns):.6f} s')
        self.get_logger().info(response.message)
        return response

    def _on_pause(self, request, response):
        loop = self._loop
        with loop.lock:
            why = loop.stop_reason   # stopped until a reset: it cannot run
            response.success = request.data or why is None
            if response.success:
                loop.pause(request.data)
        response.message = (
            f'{"paused" if request.data else "running"} at clock '
            f'{s_from_ns(loop.clock_ns):.6f} s' + (f'; {why}' if why else '')
            if response.success else f'cannot resume: {why}; reset it first (reset, '
            'reset_simulation or set_entity_state)')
        self.get_logger().info(response.message)
        return response

    def _validate_settings(self, parameters):
        """Refuse a live update that is invalid (types and ranges are checked by rclpy)."""
        changes = {p.name: p.value for p in parameters if p.name in st.SPECS}
        return validation_result(parameters, st.SPECS, lambda name, value: st.check_change(
            self._loop.settings, changes, name))

    def _apply_settings(self, parameters):
        changes = {p.name: p.value for p in parameters if p.name in st.SPECS}
        with self._loop.lock:
            self._loop.configure(changes)
        if self._out.view is not None:
            self._out.view.set_parameters(changes)
        if 'real_time_factor' in changes:
            self._driver.set_real_time_factor(changes['real_time_factor'])
        if 'lockstep_timeout' in changes and self._lockstep is not None:
            self._lockstep.timeout = float(changes['lockstep_timeout'])
        if {'steer_limit', 'max_steer_torque'} & set(changes):   # the steer joint's limits
            settings = self._loop.settings
            text = self._publication.steer_limits(settings['steer_limit'],
                                                  settings['max_steer_torque'])
            if self._out.view is not None:
                self._out.view.set_parameters({'robot_description': text})


def main(args=None):
    """The ``bicycle_sim_node`` executable (see :func:`bicycle_sim.ros.runner.run`)."""
    sys.setswitchinterval(SWITCH_INTERVAL)
    nodes = []
    status = run(lambda: nodes.append(BicycleSimNode()) or nodes[-1], NODE_NAME, args)
    failed = status == 0 and nodes and nodes[0].recording_error is not None
    return 1 if failed else status   # a failed recording: one error line, status 1


if __name__ == '__main__':
    sys.exit(main())
