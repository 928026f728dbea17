"""End to end: the simulator node and the balance controller as separate processes over DDS.

Each scenario runs in its own namespace on this test run's ROS domain (conftest.py), with
discovery limited to localhost.  The simulator runs at ``REAL_TIME_FACTOR`` times real time
(the control law needs no clock: it reacts to every ``state`` message and integrates with
their stamps; its watchdog runs on the simulator's clock, ``use_sim_time``, remapped to the
scenario's ``<namespace>/clock`` as bicycle_sim.launch.py does).  Controlled runs: start the
simulator paused and the controller, resume the simulator the demo's way
(:mod:`bicycle_sim.ros.starter`: once the controller answers the frozen state, published once
and latched) and record ``state`` for 30 s of simulation time from the initial conditions at
clock 0.  Uncontrolled runs: the simulator alone, as fast as possible, until ``fallen``.

Bounds (issue 5): |roll| < 5 deg for t >= 5 s and |speed - target| < 0.1 m/s for t >= 10 s of
the 30 s run; without the controller the bicycle falls (|roll| > fall_angle = 45 deg) in 30 s.
"""

import math
import os
import signal
import subprocess
import sys
import threading
import time

from conftest import call_idempotent, ros_domain_id, ros_environment
import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Bool  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402

pytestmark = pytest.mark.slow

SPEEDS = (2.0, 3.0, 8.0)
REAL_TIME_FACTOR = 3.0
RUN = 30.0                       # s of simulation time
ROLL_BOUND = math.radians(5.0)
STARTUP_TIMEOUT = 30.0           # s (wall) for a node to come up


class Recorder:
    """Subscriptions of one scenario's namespace: state samples, fallen, torque commands."""

    def __init__(self, node, namespace):
        self.node = node
        self.lock = threading.Lock()
        self.samples = []        # (stamp [s], roll [rad], forward speed [m/s], roll_rate,
        #                           steer [rad])
        self.fallen = None
        self.steer_commands = []
        self.rear_commands = []
        self.command_stamps = []   # [ns], of the state each joint_command answers
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.subscriptions = [
            node.create_subscription(JointState, f'{namespace}/state', self._on_state,
                                     QoSProfile(depth=100, durability=latched.durability)),
            node.create_subscription(Bool, f'{namespace}/fallen', self._on_fallen, latched),
            node.create_subscription(JointState, f'{namespace}/joint_command',
                                     self._on_command, 100),
        ]
        self.pause = node.create_client(SetBool, f'{namespace}/pause')
        self.reset = node.create_client(Trigger, f'{namespace}/reset')

    def _on_state(self, msg):
        i = {name: k for k, name in enumerate(msg.name)}
        yaw = msg.position[i['yaw']]
        speed = (msg.velocity[i['x']] * math.cos(yaw) + msg.velocity[i['y']] * math.sin(yaw))
        stamp = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        with self.lock:
            self.samples.append((stamp, msg.position[i['roll']], speed,
                                 msg.velocity[i['roll']], msg.position[i['steer']]))

    def _on_fallen(self, msg):
        with self.lock:
            self.fallen = msg.data

    def _on_command(self, msg):
        effort = dict(zip(msg.name, msg.effort))
        with self.lock:
            self.steer_commands.append(effort['steer_joint'])
            self.rear_commands.append(effort['rear_wheel_joint'])
            self.command_stamps.append(msg.header.stamp.sec * 1_000_000_000
                                       + msg.header.stamp.nanosec)

    def call(self, client, request):
        if not client.wait_for_service(timeout_sec=STARTUP_TIMEOUT):
            raise TimeoutError(f'service {client.srv_name} not available')
        return call_idempotent(client, request)

    def wait_for(self, predicate, timeout, what):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                if predicate():
                    return
            time.sleep(0.02)
        raise TimeoutError(f'timed out waiting for {what}')

    def close(self):
        for sub in self.subscriptions:
            self.node.destroy_subscription(sub)
        self.node.destroy_client(self.pause)
        self.node.destroy_client(self.reset)


class Processes:
    """Child processes of one scenario, their output in files; stopped with SIGINT."""

    def __init__(self, directory):
        self.directory = directory
        self.children = []

    def start(self, name, module, namespace, **parameters):
        args = [sys.executable, '-m', module, '--ros-args', '-r', f'__ns:={namespace}',
                '-r', f'/clock:={namespace}/clock']   # a clock per simulator
        for key, value in parameters.items():
            args += ['-p', f'{key}:={value}']
        env = ros_environment()
        log = open(self.directory / f'{name}.log', 'w')
        self.children.append((name, subprocess.Popen(args, env=env, stdout=log,
                                                     stderr=subprocess.STDOUT), log))

    def stop(self):
        for _, child, _ in self.children:
            if child.poll() is None:
                child.send_signal(signal.SIGINT)
        for _, child, log in self.children:
            try:
                child.wait(timeout=10.0)
            except subprocess.TimeoutExpired:
                child.kill()
                child.wait()
            log.close()

    def logs(self):
        return '\n'.join(f'--- {name} (exit {child.returncode}) ---\n'
                         + (self.directory / f'{name}.log').read_text()
                         for name, child, _ in self.children)


def poll(condition, timeout, lock):
    """Wait until ``condition()`` (called holding ``lock``) is true: True, or False at the
    timeout (a fail-safe: the assertions that follow say what is missing)."""
    deadline = time.monotonic() + timeout
    while True:
        with lock:
            if condition():
                return True
        if time.monotonic() >= deadline:
            return False
        time.sleep(0.02)


def resume_when_controlled(namespace, timeout=STARTUP_TIMEOUT):
    """Run the demo's resume_when_controlled in ``namespace`` (its own context); True once it
    resumed the simulator."""
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions

    from bicycle_sim.ros import starter
    context = Context()
    saved = os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE')
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    try:
        rclpy.init(context=context, domain_id=ros_domain_id(),
                   signal_handler_options=SignalHandlerOptions.NO,
                   args=['--ros-args', '-r', f'__ns:={namespace}', '-p', f'timeout:={timeout!r}'])
    finally:
        if saved is None:
            os.environ.pop('ROS_AUTOMATIC_DISCOVERY_RANGE', None)
        else:
            os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = saved
    try:
        return starter.resume_when_controlled(context)
    finally:
        rclpy.try_shutdown(context=context)


def _namespace(kind, speed):
    return f'/e2e_{os.getpid()}_{kind}_{int(round(10 * speed))}'


@pytest.mark.parametrize('speed', SPEEDS)
def test_controller_keeps_the_bicycle_upright_over_dds(ros_node, tmp_path, speed):
    namespace = _namespace('controlled', speed)
    recorder = Recorder(ros_node, namespace)
    processes = Processes(tmp_path)
    try:
        processes.start('bicycle_sim', 'bicycle_sim.ros.node', namespace, initial_speed=speed,
                        initial_roll_rate=0.5, real_time_factor=REAL_TIME_FACTOR,
                        start_paused='true')
        processes.start('balance_controller', 'bicycle_sim.ros.controller_node', namespace,
                        target_speed=speed, use_sim_time='true')
        start, t0 = 0, 0.0   # the initial conditions at clock 0
        assert resume_when_controlled(namespace), processes.logs()
        recorder.wait_for(lambda: recorder.samples and recorder.samples[-1][0] >= t0 + RUN
                          or recorder.fallen, RUN / REAL_TIME_FACTOR * 3 + 10,
                          f'{RUN} s of simulation')
        with recorder.lock:
            samples = [s for s in recorder.samples[start:] if s[0] >= t0]
            fallen = recorder.fallen
    finally:
        processes.stop()
        recorder.close()
    logs = processes.logs()
    assert not fallen, logs
    t = [s[0] - t0 for s in samples]
    assert t[-1] >= RUN - 0.02
    assert len(samples) > 0.9 * RUN * 100, f'only {len(samples)} state messages'
    late_roll = max(abs(s[1]) for s, ts in zip(samples, t) if ts >= 5.0)
    late_speed = max(abs(s[2] - speed) for s, ts in zip(samples, t) if ts >= 10.0)
    assert late_roll < ROLL_BOUND, (math.degrees(late_roll), logs)
    assert late_speed < 0.1, (late_speed, logs)
    # The controller acted: the initial roll rate was removed within the first 5 s.
    assert max(abs(s[3]) for s, ts in zip(samples, t) if ts >= 5.0) < 0.05


@pytest.mark.parametrize('speed', SPEEDS)
def test_without_the_controller_the_bicycle_falls(ros_node, tmp_path, speed):
    namespace = _namespace('uncontrolled', speed)
    recorder = Recorder(ros_node, namespace)
    processes = Processes(tmp_path)
    try:
        processes.start('bicycle_sim', 'bicycle_sim.ros.node', namespace, initial_speed=speed,
                        initial_roll_rate=0.5, real_time_factor=0.0)
        recorder.wait_for(lambda: recorder.fallen, STARTUP_TIMEOUT + RUN, 'fallen = true')
        # After the fall the simulator stops; the state at the fall is its last (messages from
        # before the fall may still be queued here: wait until none has come for 0.5 s).
        seen = []
        recorder.wait_for(lambda: seen.append((time.monotonic(), len(recorder.samples)))
                          or (len(seen) > 25 and seen[-25][1] == seen[-1][1]), 10.0,
                          'the states to stop')
        with recorder.lock:
            stamp, roll, _, _, steer = recorder.samples[-1]
            assert len({s[0] for s in recorder.samples}) == len(recorder.samples)   # once each
    finally:
        processes.stop()
        recorder.close()
    # The clock starts at 0 with the initial conditions: the stamp is the time of the fall, by
    # roll (beyond fall_angle) or by steer (beyond steer_limit, short of the singularity).
    assert abs(roll) > math.pi / 4 or abs(steer) > 1.4, processes.logs()
    assert stamp < RUN, processes.logs()


def _state_message(names_values):
    msg = JointState()
    msg.name = [name for name, _, _ in names_values]
    msg.position = [float(p) for _, p, _ in names_values]
    msg.velocity = [float(v) for _, _, v in names_values]
    return msg


def test_controller_publishes_zero_torques_when_the_state_stops(ros_node, tmp_path):
    namespace = _namespace('timeout', 0.0)
    recorder = Recorder(ros_node, namespace)
    rear = recorder.rear_commands
    # The state's QoS (latched: the controller subscribes transient local, to get the frozen
    # state of a paused simulator, and a volatile publisher would not match it).
    from bicycle_sim.interface import topics
    from bicycle_sim.ros.messages import qos_profile
    publisher = ros_node.create_publisher(JointState, f'{namespace}/state',
                                          qos_profile(topics.topic('state').qos))
    processes = Processes(tmp_path)
    try:
        processes.start('balance_controller', 'bicycle_sim.ros.controller_node', namespace,
                        target_speed=3.0, state_timeout=0.2)
        # No state yet: zero torques at state_timeout / 5 intervals.
        recorder.wait_for(lambda: len(recorder.steer_commands) >= 5, STARTUP_TIMEOUT,
                          'zero torques before any state')
        with recorder.lock:
            assert set(recorder.steer_commands) == {0.0}
        # Leaning right (ROS roll > 0) at 3 m/s in a straight line, 0.3 s of messages.
        msg = _state_message([('x', 0.0, 3.0), ('y', 0.0, 0.0), ('yaw', 0.0, 0.0),
                              ('roll', 0.05, 0.0), ('pitch', -0.31, 0.0),
                              ('rear_wheel', 0.0, 10.0), ('steer', 0.0, 0.0),
                              ('front_wheel', 0.0, 8.5)])
        with recorder.lock:
            before = len(recorder.steer_commands)
        for k in range(30):
            msg.header.stamp.sec, msg.header.stamp.nanosec = 7, 10_000_000 * k
            publisher.publish(msg)
            time.sleep(0.01)
        # The answers to the last messages may still be on their way (fail-safe deadline).
        poll(lambda: any(v != 0.0 for v in recorder.steer_commands[before:]), 5.0,
             recorder.lock)
        with recorder.lock:
            answers = [v for v in recorder.steer_commands[before:] if v != 0.0]
        assert answers, processes.logs()
        # Steer into the lean: right, which is negative in ROS (positive steers left).
        assert all(v < 0.0 for v in answers)
        # Each answer is stamped with the state it answers.
        with recorder.lock:
            stamps = [t for t, v in zip(recorder.command_stamps[before:],
                                        recorder.steer_commands[before:]) if v != 0.0]
        assert set(stamps) <= {7_000_000_000 + 10_000_000 * k for k in range(30)}
        assert stamps == sorted(stamps)
        # The states stopped: after state_timeout, zero torques (fail-safe deadline).
        poll(lambda: recorder.steer_commands[-3:] == [0.0, 0.0, 0.0]
             and rear[-3:] == [0.0, 0.0, 0.0], 5.0, recorder.lock)
        with recorder.lock:
            tail = recorder.steer_commands[-3:]
        assert tail == [0.0, 0.0, 0.0]
        assert rear[-3:] == [0.0, 0.0, 0.0]
        # ... stamped with the last state answered (a simulator in lockstep drops them).
        assert recorder.command_stamps[-1] == 7_000_000_000 + 10_000_000 * 29
    finally:
        processes.stop()
        ros_node.destroy_publisher(publisher)
        recorder.close()
    logs = processes.logs()
    assert logs.count('waiting for state messages; publishing zero torques') == 1
    assert 'state messages are arriving' in logs
    assert 'no state message for 0.' in logs and '(state_timeout 0.2 s): publishing zero ' \
        'torques' in logs


def test_parameters_have_descriptors_ranges_and_validation(ros_node):
    from rcl_interfaces.msg import ParameterType
    from rclpy.parameter import Parameter

    from bicycle_sim.ros import controller_node
    node = controller_node.BalanceControllerNode(context=ros_node.context)
    try:
        for spec in controller_node.SETTINGS:
            descriptor = node.describe_parameter(spec.name)
            assert descriptor.description == spec.description and '[' in spec.description \
                or spec.name == 'bicycle'
            assert descriptor.read_only == spec.read_only
            if descriptor.type == ParameterType.PARAMETER_DOUBLE:
                assert len(descriptor.floating_point_range) == 1, spec.name
        ok = node.set_parameters([Parameter('target_speed', value=6.5)])[0]
        assert ok.successful and node._controller.target_speed == 6.5
        for name, value in (('target_speed', -1.0), ('max_steer_torque', float('nan')),
                            ('max_steer_torque', 1e9), ('speed_bandwidth', 2.0)):
            result = node.set_parameters([Parameter(name, value=value)])[0]
            assert not result.successful, (name, value)
        assert node._controller.max_steer_torque == 15.0
        ok = node.set_parameters([Parameter('max_steer_torque', value=9.0)])[0]
        assert ok.successful and node._controller.max_steer_torque == 9.0
    finally:
        node.destroy_node()
