"""Tests of the bicycle_sim node: the installed executable, started as a separate process.

A test node in this process (a ``Probe`` of conftest.py: its own rclpy context on this run's
domain, discovery limited to localhost) talks to it over DDS.  One node process serves most tests
(module fixture ``bike``); each test that changes a parameter restores it.  Tests that need a
known state pause the bicycle, reset it, and compare what the node publishes with the
``Simulator`` core run here on the same input: the node's stamps are its simulation clock, so
the step count of every sample is known exactly and the comparison can be tight.

Tolerances: rates within 5 % of publish_rate_hz (the issue's bound); the node and the core
run the same compiled model with the same step, so states agree to 1e-9 (rounding only).

Tests wait for what they check (messages, the simulation clock, a log line), never a fixed
time; the ones that bound wall-clock time (rates, shutdown latency) are marked ``timing``.
"""

import math
from pathlib import Path
import re
import signal
import subprocess
import time

from conftest import node_executable, NodeProcess, Probe, ros_environment, stamp, wait_until
import numpy as np
import pytest
import yaml

rclpy = pytest.importorskip('rclpy')

from rcl_interfaces.msg import ParameterType  # noqa: E402, I100
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402
from std_msgs.msg import Bool  # noqa: E402
from visualization_msgs.msg import Marker  # noqa: E402

from bicycle_sim import Simulator  # noqa: E402
from bicycle_sim.dynamics.parameters import bicycle_file  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
RATE = 1000
PUBLISH = 100.0
STATE_NAMES = ['x', 'y', 'yaw', 'roll', 'pitch', 'rear_wheel', 'steer', 'front_wheel']
JOINTS = ['rear_wheel_joint', 'steer_joint', 'front_wheel_joint']


DEFAULTS = dict(initial_speed=4.6, initial_roll=0.0, initial_roll_rate=0.5, initial_steer=0.0,
                initial_steer_rate=0.0, initial_yaw=0.0, initial_x=0.0, initial_y=0.0,
                command_timeout=0.5, max_roll_torque=200.0, max_rear_wheel_torque=100.0,
                max_steer_torque=20.0, fall_angle=math.pi / 4, steer_limit=1.4, on_fall='stop',
                real_time_factor=1.0, publish_rate_hz=100.0)


# ------------------------------------------------------------------------------------------
# fixtures

@pytest.fixture(scope='module')
def core():
    """A core Simulator of the same bicycle (also builds the model cache before the node)."""
    return Simulator(bicycle_file('benchmark'), dt=1.0 / RATE)


@pytest.fixture(scope='module')
def bike(core, tmp_path_factory):
    """One node process (defaults from config/bicycle_sim.yaml, plus /clock) and a probe."""
    log = tmp_path_factory.mktemp('node') / 'node.log'
    node = NodeProcess(log, ('publish_clock', 'true'),
                       args=())
    probe = Probe()
    try:
        probe.wait_ready()
    except AssertionError:
        code, _ = node.stop()
        probe.close()
        pytest.fail(f'the node did not come up (exit {code}):\n{node.log()}')
    probe.process = node
    yield probe
    probe.close()
    code, elapsed = node.stop(signal.SIGINT)
    assert code == 0, node.log()


@pytest.fixture
def restore(bike):
    """Put every live parameter back to its default and resume after the test."""
    yield bike
    bike.set_ok(**DEFAULTS)
    bike.reset()
    bike.pause(False)


def predict(core, steps, every=1, steer_torque_cmd=0.0, pulse_steps=0, **initial):
    """Run the core from ROS-signed initial conditions; return {step: ROS state (8, 8)}.

    The ROS -> Moore signs are written out here independently of bicycle_sim.ros_conventions:
    yaw, steer (and their rates) and y change sign, roll does not; a ROS steer command c is
    the Moore steer torque T7 = -c.
    """
    s = {k[len('initial_'):]: v for k, v in {**DEFAULTS, **initial}.items()
         if k.startswith('initial_')}
    core.reset(speed=s['speed'], roll=s['roll'], roll_rate=s['roll_rate'], steer=-s['steer'],
               steer_rate=-s['steer_rate'], yaw=-s['yaw'], x=s['x'], y=-s['y'])
    signs = np.array([1, -1, -1, 1, -1, -1, -1, -1], dtype=float)
    out = {0: (core.q * signs, core.u * signs)}
    for k in range(1, steps + 1):
        t7 = -steer_torque_cmd if k <= pulse_steps else 0.0
        core.step(1, steer_torque=t7)
        if k % every == 0:
            out[k] = (core.q * signs, core.u * signs)
    return out


def arrival_rate(samples):
    """Publication rate [Hz] seen by the probe, robust to its own delivery bursts.

    The probe's executor can fall behind and then take several queued messages at once, which
    compresses their arrival times.  Messages that arrive with the least delay after their
    stamp (within 5 ms of the minimum: arrival - stamp is constant for messages delivered at
    once, the clocks running at the same rate) carry their publication time, so the rate is
    taken between the first and the last of those.
    """
    delay = np.array([t - stamp(m) for t, m in samples])
    on_time = np.nonzero(delay <= delay.min() + 0.005)[0]
    first, last = on_time[0], on_time[-1]
    assert last - first >= len(samples) // 2, 'too few messages arrived on time'
    return (last - first) / (samples[last][0] - samples[first][0])


def episode_samples(probe, t_start, topic='state', t_clock0=0.0):
    """(step since the episode start, msg) of samples received since t_start."""
    out = []
    for _, msg in probe.since(topic, t_start):
        k = round((stamp(msg) - t_clock0) * RATE)
        out.append((k, msg))
    return out


def wait_for_steps(probe, t_start, t_clock0, steps, topics=('state', 'joint_states'),
                   timeout=15.0):
    """Wait until every topic has a sample at least ``steps`` into the episode.

    Waits on the simulation clock, not the wall clock, so a loaded machine only makes the
    test slower.
    """
    for topic in topics:
        probe.wait_for(lambda topic=topic: any(
            k >= steps for k, _ in episode_samples(probe, t_start, topic, t_clock0)),
            timeout, f'{topic} {steps} steps into the episode')


# ------------------------------------------------------------------------------------------
# tests that need no running node

def test_config_file_holds_every_default():
    from bicycle_sim.interface.settings import SETTINGS as PARAMETERS
    data = yaml.safe_load((REPO / 'config' / 'bicycle_sim.yaml').read_text())
    (key, section), = data.items()
    assert key.endswith('bicycle_sim')
    values = section['ros__parameters']
    assert set(values) == {spec.name for spec in PARAMETERS}
    for spec in PARAMETERS:
        assert type(values[spec.name]) is type(spec.default), spec.name
        assert values[spec.name] == pytest.approx(spec.default), spec.name
        assert len(spec.description) > 20, spec.name
        if type(spec.default) in (int, float):
            assert re.search(r'\[[^\]]+\]', spec.description), f'{spec.name}: no unit'


def test_invalid_bicycle_file_exits_non_zero_with_the_message(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('parameterisation: benchmark\nparameters:\n  w: -1.0\n')
    res = subprocess.run([node_executable(), '--ros-args', '-p', f'bicycle:={bad}'],
                         capture_output=True, text=True, timeout=60, env=ros_environment())
    out = res.stdout + res.stderr
    assert res.returncode != 0
    assert 'Traceback' not in out
    assert 'must be > 0' in out and 'missing benchmark parameters' in out and str(bad) in out


@pytest.mark.parametrize('param, words', [
    ('publish_rate_hz:=30.0', 'must be an integer'),
    ('real_time_factor:=-1.0', 'out of range'),
    ('on_fall:=explode', 'on_fall must be one of'),
])
def test_invalid_startup_parameters_exit_non_zero(param, words):
    res = subprocess.run([node_executable(), '--ros-args', '-p', param], capture_output=True,
                         text=True, timeout=60, env=ros_environment())
    assert res.returncode != 0
    assert words in res.stdout + res.stderr
    assert 'Traceback' not in res.stdout + res.stderr


# ------------------------------------------------------------------------------------------
# the running node

@pytest.mark.timing
def test_publication_rates_within_5_percent(bike):
    t0 = time.monotonic()
    for topic in ('joint_states', 'state', 'pose', 'odom', 'markers', '/clock'):
        bike.wait_past(topic, t0 + 3.0)
    for topic in ('joint_states', 'state', 'pose', 'odom', 'markers', '/clock'):
        samples = bike.since(topic, t0 + 0.5)
        assert arrival_rate(samples) == pytest.approx(PUBLISH, rel=0.05), topic
        stamps = [stamp(m) for _, m in samples]
        # Simulation time advances exactly one publication period per message.
        assert np.allclose(np.diff(stamps), 1.0 / PUBLISH, atol=1e-9), topic
    # The stamps follow the wall clock (real_time_factor 1) within 5 %.
    samples = bike.since('state', t0 + 0.5)
    wall = samples[-1][0] - samples[0][0]
    sim = stamp(samples[-1][1]) - stamp(samples[0][1])
    assert sim / wall == pytest.approx(1.0, rel=0.05)


def test_joint_names_units_and_signs(bike, core):
    msg = bike.fresh_state()
    js = bike.latest('joint_states')
    assert list(js.name) == JOINTS
    assert len(js.position) == len(js.velocity) == len(js.effort) == 3
    rr, rf = core.parameters['rr'], core.parameters['rf']
    # rad/s: forward rolling at about 4.6 m/s is +v/r on both wheels (REP-103 signs).
    assert js.velocity[0] == pytest.approx(4.6 / rr, rel=0.05)
    assert js.velocity[2] == pytest.approx(4.6 / rf, rel=0.05)
    # Positions in rad: their change over 0.1 s matches the velocity.
    samples = [m for _, m in bike.wait_for_messages('joint_states', 11)]
    a, b = samples[0], samples[10]
    dt = stamp(b) - stamp(a)
    assert dt == pytest.approx(0.1, abs=1e-9)
    for i in (0, 2):
        rate = (b.position[i] - a.position[i]) / dt
        assert rate == pytest.approx(0.5 * (a.velocity[i] + b.velocity[i]), rel=0.02)
    assert list(msg.name) == STATE_NAMES
    assert len(msg.position) == len(msg.velocity) == len(msg.effort) == 8
    # no torque acts: every entry of the applied efforts is zero
    assert list(msg.effort) == [0.0] * 8


def test_pose_advances_at_the_initial_speed_as_the_core_predicts(bike, core, restore):
    t_clock0 = bike.restart(initial_roll_rate=0.0, initial_yaw=0.3, initial_x=1.0,
                            initial_y=-2.0)
    t_start = time.monotonic()
    bike.pause(False)
    wait_for_steps(bike, t_start, t_clock0, 1000, topics=('pose', 'odom'))
    samples = [(k, m) for k, m in episode_samples(bike, t_start, 'pose', t_clock0) if k > 0]
    odoms = [(k, m) for k, m in episode_samples(bike, t_start, 'odom', t_clock0) if k > 0]
    assert len(samples) > 50
    (k0, p0), (k1, p1) = samples[0], samples[-1]
    dist = math.hypot(p1.pose.position.x - p0.pose.position.x,
                      p1.pose.position.y - p0.pose.position.y)
    assert dist / ((k1 - k0) / RATE) == pytest.approx(4.6, rel=1e-6)
    # Heading 0.3 rad to the left: x and y both grow; exact positions from the core.
    pred = predict(core, k1, initial_roll_rate=0.0, initial_yaw=0.3, initial_x=1.0,
                   initial_y=-2.0)
    for k, m in samples:
        assert m.header.frame_id == 'odom'
        q, _ = pred[k]
        assert m.pose.position.x == pytest.approx(q[0], abs=1e-9)
        assert m.pose.position.y == pytest.approx(q[1], abs=1e-9)
        # base_link is the rear wheel centre: rr above the contact point while upright.
        assert m.pose.position.z == pytest.approx(core.parameters['rr'], abs=1e-9)
        o = m.pose.orientation
        assert (o.x, o.y, o.z, o.w) == pytest.approx((0.0, 0.0, math.sin(0.15),
                                                      math.cos(0.15)), abs=1e-9)
    assert p1.pose.position.x > p0.pose.position.x and p1.pose.position.y > p0.pose.position.y
    k, odom = odoms[-1]
    assert odom.child_frame_id == 'base_link' and odom.header.frame_id == 'odom'
    v = odom.twist.twist.linear
    assert (v.x, v.y, v.z) == pytest.approx((4.6, 0.0, 0.0), abs=1e-9)


def test_steer_torque_pulse_response_matches_the_core(bike, core, restore):
    """A 2 N m steer-left pulse of 0.1 s: command_timeout shapes it exactly.

    The command arrives while paused, so its timeout starts at the episode start; it acts for
    exactly command_timeout of simulation time.
    """
    cmd, pulse = 2.0, 0.1
    t_clock0 = bike.restart(initial_roll_rate=0.0, command_timeout=pulse)
    bike.publish_taken('steer_torque', cmd)   # received before the bicycle runs
    t_start = time.monotonic()
    bike.pause(False)
    wait_for_steps(bike, t_start, t_clock0, 1200)
    states = [(k, m) for k, m in episode_samples(bike, t_start, 'state', t_clock0) if k > 0]
    efforts = [(k, m.effort[1]) for k, m in episode_samples(bike, t_start, 'joint_states',
                                                            t_clock0) if k > 0]
    n = max(k for k, _ in states)
    assert n >= 1000
    pred = predict(core, n, steer_torque_cmd=cmd, pulse_steps=round(pulse * RATE),
                   initial_roll_rate=0.0)
    # The effort is the applied torque: +2 N m exactly during the pulse, then 0.
    for k, effort in efforts:
        assert effort == (cmd if k <= pulse * RATE else 0.0), k
    roll_i, steer_i = STATE_NAMES.index('roll'), STATE_NAMES.index('steer')
    for k, m in states:
        q, u = pred[k]
        assert m.position[roll_i] == pytest.approx(q[roll_i], abs=1e-9), k
        assert m.position[steer_i] == pytest.approx(q[steer_i], abs=1e-9), k
        assert m.velocity[roll_i] == pytest.approx(u[roll_i], abs=1e-8), k
    # Sign and size: steering left (positive steer joint) makes the bicycle lean right
    # (positive roll); the response is clearly above rounding.
    k_end, at_end = min(states, key=lambda s: abs(s[0] - 100))
    assert at_end.position[steer_i] > 0.01
    assert max(m.position[roll_i] for _, m in states) > 0.01


def test_command_timeout_and_rear_wheel_drive(bike, core, restore):
    t_clock0 = bike.restart(initial_roll_rate=0.0, command_timeout=0.2)
    t_start = time.monotonic()
    bike.pause(False)
    wait_for_steps(bike, t_start, t_clock0, 200, topics=('joint_states',))
    bike.publish('rear_wheel_torque', 5.0)
    # until the command has come and gone: 0.2 s of timeout after it arrived
    bike.wait_for(lambda: any(m.effort[0] != 0.0 for _, m in
                              episode_samples(bike, t_start, 'joint_states', t_clock0)),
                  10.0, 'the command to act')
    on_at = min(k for k, m in episode_samples(bike, t_start, 'joint_states', t_clock0)
                if m.effort[0] != 0.0)
    wait_for_steps(bike, t_start, t_clock0, on_at + 400, topics=('joint_states',))
    samples = episode_samples(bike, t_start, 'joint_states', t_clock0)
    on = [k for k, m in samples if m.effort[0] != 0.0]
    assert on, 'the command never acted'
    assert all(m.effort[0] == 5.0 for k, m in samples if k in on)
    # Active for 0.2 s of simulation time (to a publication period), then zero.
    duration = (max(on) - min(on)) / RATE + 1.0 / PUBLISH
    assert duration == pytest.approx(0.2, abs=1.01 / PUBLISH)
    assert samples[-1][1].effort[0] == 0.0
    # A positive rear wheel torque drives forward: the wheel speeds up, by the core's amount.
    before = [m for k, m in samples if k < min(on)][-1]
    after = samples[-1][1]
    gain = after.velocity[0] - before.velocity[0]
    core.reset(speed=4.6)
    w0 = -core.u[5]
    core.step(200, rear_wheel_torque=-5.0)
    assert gain == pytest.approx(-core.u[5] - w0, rel=0.01)
    assert gain > 0.0


def test_nan_and_infinite_torques_are_dropped(bike, restore):
    bike.set_ok(command_timeout=0.0)          # commands hold until replaced
    bike.publish('steer_torque', 1.5)
    bike.wait_for(lambda: bike.latest('joint_states').effort[1] == 1.5, 5.0, 'effort 1.5')
    for bad in (math.nan, math.inf, -math.inf):
        bike.publish('steer_torque', bad)
    bike.wait_for(lambda: 'non-finite steer_torque' in bike.process.log(), 5.0,
                  'the non-finite commands in the log')
    samples = bike.wait_for_messages('joint_states', 20)
    assert samples and all(m.effort[1] == 1.5 for _, m in samples)
    assert all(math.isfinite(v) for _, m in samples for v in m.position)
    assert 'non-finite steer_torque' in bike.process.log()
    bike.publish('steer_torque', 0.0)


def test_torque_commands_are_clamped(bike, restore):
    bike.set_ok(max_steer_torque=2.0, max_roll_torque=1.0, command_timeout=0.0)
    bike.publish('steer_torque', 5.0)
    bike.wait_for(lambda: bike.latest('joint_states').effort[1] == 2.0, 5.0, 'effort 2')
    bike.publish('steer_torque', -7.0)
    bike.wait_for(lambda: bike.latest('joint_states').effort[1] == -2.0, 5.0, 'effort -2')
    assert re.search(r'steer_torque command -?\d+ N m clamped to \+/- 2 N m',
                     bike.process.log())
    bike.publish('steer_torque', 0.0)


def test_joint_command_sets_the_torques_and_bad_ones_are_refused(bike, restore):
    from sensor_msgs.msg import JointState
    bike.set_ok(command_timeout=0.0)
    publisher = bike.node.create_publisher(JointState, bike._name('joint_command'), 10)
    try:
        wait_until(lambda: publisher.get_subscription_count() > 0, 10.0, 'the subscription')
        publisher.publish(JointState(name=['steer_joint', 'rear_wheel_joint'],
                                     effort=[0.0625, 0.75]))
        bike.wait_for(lambda: tuple(bike.latest('joint_states').effort[:2]) == (0.75, 0.0625),
                      5.0, 'the efforts of the joint command')
        for names, efforts, text in (
                (['front_wheel_joint'], [3.0], "no actuated joint 'front_wheel_joint'; the "
                 'joints are rear_wheel_joint, steer_joint'),
                (['steer_joint'], [3.0, 1.0], '1 joint names and 2 efforts'),
                (['steer_joint', 'steer_joint'], [3.0, 1.0], 'a joint is named twice')):
            publisher.publish(JointState(name=names, effort=efforts))
            bike.wait_for(lambda: f'joint_command ignored: {text}' in bike.process.log(), 5.0,
                          f'the refusal: {text}')
            time.sleep(1.1)   # the warning is throttled to one a second
        samples = bike.wait_for_messages('joint_states', 10)
        assert all(tuple(m.effort[:2]) == (0.75, 0.0625) for _, m in samples)
        publisher.publish(JointState(name=['steer_joint', 'rear_wheel_joint'],
                                     effort=[0.0, 0.0]))
        bike.wait_for(lambda: tuple(bike.latest('joint_states').effort[:2]) == (0.0, 0.0),
                      5.0, 'zero efforts')
    finally:
        bike.node.destroy_publisher(publisher)


def test_reset_and_pause_services(bike, restore):
    bike.set_ok(initial_x=3.0, initial_y=1.0, initial_yaw=-0.5)
    bike.reset()
    msg = bike.fresh_state()
    clock0 = stamp(msg)
    # Reset while paused: back to the initial conditions (ROS signs), the clock does not go
    # back.  The state at that clock was sent already: the reset state comes with the next
    # step (no stamp twice), here one publication period after resuming.
    frozen = bike.pause(True)
    t_reset = time.monotonic()
    bike.reset()
    bike.pause(False)
    m = bike.wait_for(lambda: next((s for _, s in bike.since('state', t_reset)
                                    if stamp(s) > frozen + 1e-9), None),
                      5.0, 'the state after resuming')
    dt = stamp(m) - frozen   # to the next publication tick: at most a period
    assert 0.0 < dt <= 1.0 / PUBLISH + 1e-6 and stamp(m) > clock0
    named = dict(zip(m.name, m.position))
    # dt on at 4.6 m/s, heading -0.5 rad: from the initial conditions, not the old state
    assert (named['x'], named['y'], named['yaw']) == pytest.approx(
        (3.0 + 4.6 * dt * math.cos(-0.5), 1.0 + 4.6 * dt * math.sin(-0.5), -0.5), abs=2e-3)
    assert not [s for _, s in bike.since('state', t_reset) if stamp(s) == frozen]
    # Resumed: it moves on from there.
    later = bike.wait_for(
        lambda: (lambda s: s if stamp(s) > stamp(m) + 0.2 else None)(bike.latest('state')),
        5.0, 'the clock to move on after resuming')
    assert dict(zip(later.name, later.position))['x'] > 3.0


def test_a_paused_node_sends_its_heartbeat_but_no_stamp_again(bike, restore):
    """Paused, the state topics and /clock stay silent (their stamps were sent: the frozen
    state is published once, test_sim_time.py); /diagnostics, the heartbeat, goes on at 1 Hz
    of wall time saying 'paused', stamped with the frozen clock."""
    frozen = bike.pause(True)
    bike.wait_for(lambda: any(stamp(m) == pytest.approx(frozen, abs=1e-6) for _, m in
                              bike.since('state', time.monotonic() - 5.0)), 5.0,
                  'the frozen state')
    t0 = time.monotonic()
    bike.wait_for_messages('diagnostics', 3, t0, timeout=10.0)
    for topic in ('joint_states', 'state', 'pose', 'odom', 'markers', '/clock'):
        assert not [m for t, m in bike.since(topic, t0) if t > t0 + 0.5], topic
    beats = bike.since('diagnostics', t0)
    assert all({kv.key: kv.value for kv in m.status[0].values}['state'] == 'paused'
               for _, m in beats)
    assert all(stamp(m) == pytest.approx(frozen, abs=1e-6) for _, m in beats)


def test_parameters_are_described_and_bad_updates_refused(bike):
    from bicycle_sim.interface.settings import SETTINGS as PARAMETERS
    names = [spec.name for spec in PARAMETERS]
    descriptors = bike.result(bike.params.describe_parameters(names)).descriptors
    for spec, d in zip(PARAMETERS, descriptors):
        assert d.name == spec.name and d.description, spec.name
        assert d.read_only == spec.read_only, spec.name
        if spec.range is not None:
            assert d.floating_point_range or d.integer_range, spec.name
        assert d.additional_constraints == spec.constraints, spec.name
    constraints = {d.name: d.additional_constraints for d in descriptors}
    assert constraints['on_fall'] == 'one of: stop, reset'
    kinds = {d.name: d.type for d in descriptors}
    assert kinds['rate_hz'] == ParameterType.PARAMETER_INTEGER
    assert kinds['bicycle'] == ParameterType.PARAMETER_STRING
    read_only = {d.name for d in descriptors if d.read_only}
    assert {'rate_hz', 'bicycle', 'frame_id', 'base_frame_id', 'publish_clock',
            'duration'} <= read_only
    refused = {
        'publish_rate_hz': (30.0, 'integer'),
        'real_time_factor': (-1.0, 'out of range'),
        'rate_hz': (500, 'read-only'),
        'on_fall': ('explode', 'on_fall must be one of'),
        'max_steer_torque': (math.nan, 'range'),
        'initial_speed': ('fast', 'type'),
        'fall_angle': (3.0, 'out of range'),
    }
    for name, (value, words) in refused.items():
        (result,) = bike.set_parameters(**{name: value})
        assert not result.successful, name
        assert words in result.reason, (name, result.reason)


@pytest.mark.timing
def test_a_valid_publish_rate_update_is_taken_live(bike):
    """A valid publish_rate_hz update is taken live: 50 Hz publications."""
    t0 = time.monotonic()
    bike.set_ok(publish_rate_hz=50.0)
    try:
        bike.wait_past('state', t0 + 2.0)
        assert arrival_rate(bike.since('state', t0 + 0.5)) == pytest.approx(50, rel=0.05)
    finally:
        bike.set_ok(publish_rate_hz=100.0)


def settled_state(probe, timeout=10.0):
    """Wait until the bicycle stands still (its diagnostics say fallen or diverged) and no
    state has come for 0.5 s; return the last state: the one it stands at, published once."""
    probe.wait_for(lambda: probe.latest('diagnostics') and {
        kv.key: kv.value for kv in probe.latest('diagnostics').status[0].values}['state']
        in ('fallen', 'diverged'), timeout, 'the bicycle to stop')

    def quiet():
        with probe.lock:
            last = probe.messages['state'][-1]
        return last[1] if time.monotonic() - last[0] > 0.5 else None
    return probe.wait_for(quiet, timeout, 'the states to stop')


def assert_silent(probe, seconds=1.0):
    """No state arrives for ``seconds``: nothing moves, and no stamp is sent twice."""
    t0 = time.monotonic()
    time.sleep(seconds)
    assert not probe.since('state', t0)


def test_fall_with_on_fall_stop(bike, restore):
    bike.restart(initial_speed=0.0, initial_roll=0.3, initial_roll_rate=0.0, on_fall='stop')
    with bike.lock:
        bike.fallen.clear()
    bike.pause(False)
    bike.wait_for(lambda: True in bike.fallen, 5.0, 'fallen = true')
    frozen = settled_state(bike)
    roll = dict(zip(frozen.name, frozen.position))['roll']
    assert math.pi / 4 < roll < math.pi / 4 + 0.05
    assert_silent(bike)
    log = bike.process.log()
    match = re.search(r'fell at t = [0-9.]+ s .*roll = ([0-9.]+) rad.*on_fall=stop', log)
    assert match and math.pi / 4 < float(match.group(1)) < math.pi / 4 + 0.05, log
    # A late subscriber still gets the latched value.
    late = []
    sub = bike.node.create_subscription(
        Bool, 'fallen', lambda m: late.append(m.data),
        QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                   durability=DurabilityPolicy.TRANSIENT_LOCAL))
    try:
        bike.wait_for(lambda: late, 5.0, 'the latched fallen')
        assert late[-1] is True
    finally:
        bike.node.destroy_subscription(sub)
    bike.reset()
    bike.wait_for(lambda: bike.fallen[-1] is False, 5.0, 'fallen = false after reset')


def test_fall_with_on_fall_reset(bike, restore):
    bike.restart(initial_speed=0.0, initial_roll=0.3, initial_roll_rate=0.0, on_fall='reset')
    with bike.lock:
        bike.fallen.clear()
    bike.pause(False)
    bike.wait_for(lambda: bike.fallen[-2:] == [True, False], 5.0, 'fallen true then false')
    m = bike.fresh_state()
    assert abs(dict(zip(m.name, m.position))['roll']) < math.pi / 4


def test_roll_torque_sign_and_a_failed_integration_stops_until_reset(bike, restore):
    """+200 N m roll torque (about x forward: leans right) until the model cannot go on."""
    t_clock0 = bike.restart(initial_speed=0.0, initial_roll=0.3, initial_roll_rate=0.0,
                            fall_angle=1.55, steer_limit=math.pi, command_timeout=0.0)
    bike.publish_taken('roll_torque', 200.0)
    t0 = time.monotonic()
    bike.pause(False)
    bike.wait_for(lambda: 'integration failed' in bike.process.log(), 10.0,
                  'the integration failure')

    def running_rolls():   # since the bicycle runs again (it stops after 0.43 s)
        r = [dict(zip(m.name, m.position))['roll'] for _, m in bike.since('state', t0)
             if stamp(m) > t_clock0 + 1e-9]
        return r if len(r) > 30 else None
    rolls = bike.wait_for(running_rolls, 10.0, 'the states of the run')
    frozen = settled_state(bike)
    assert rolls[5] > 0.3               # leans right first
    assert_silent(bike)                 # stopped
    assert all(math.isfinite(v) for v in frozen.position)
    bike.wait_for(lambda: {kv.key: kv.value for kv in bike.latest('diagnostics').status[0]
                           .values}['state'] == 'diverged', 3.0, 'diagnostics: diverged')
    bike.reset()
    bike.wait_for(lambda: stamp(bike.fresh_state()) > stamp(frozen), 3.0, 'running again')


@pytest.mark.timing
def test_as_fast_as_possible(bike, restore):
    bike.set_ok(real_time_factor=0.0)
    t0 = time.monotonic()
    bike.wait_past('/clock', t0 + 1.5)
    clocks = bike.since('/clock', t0 + 0.3)
    (ta, a), (tb, b) = clocks[0], clocks[-1]
    sim = (b.clock.sec - a.clock.sec) + 1e-9 * (b.clock.nanosec - a.clock.nanosec)
    assert sim / (tb - ta) > 2.0
    stamps = [c.clock.sec + 1e-9 * c.clock.nanosec for _, c in clocks]
    assert np.all(np.diff(stamps) > 0)


def test_markers(bike, core):
    msg = bike.latest('markers')
    keys = [(m.ns, m.id) for m in msg.markers]
    assert len(set(keys)) == len(keys)
    assert set(keys) >= {('wheels', 0), ('wheels', 1), ('frame', 0), ('frame', 1), ('frame', 2),
                         ('mass_centres', 0), ('mass_centres', 1)}
    markers = {(m.ns, m.id): m for m in msg.markers}
    for m in msg.markers:
        assert m.header.frame_id == 'odom' and m.action == Marker.ADD
        assert m.color.a > 0 and m.scale.x > 0 and m.scale.y > 0 and m.scale.z > 0
    rr = core.parameters['rr']
    wheel = markers[('wheels', 0)]
    assert wheel.type == Marker.CYLINDER
    assert wheel.scale.x == pytest.approx(2 * rr)
    assert wheel.pose.position.z == pytest.approx(rr, abs=0.05)   # above the ground
    # The rear frame member starts at the rear wheel centre.
    frame = markers[('frame', 0)]
    half = frame.scale.z / 2
    from bicycle_sim.interface.conventions import rotation_from_quaternion
    o = frame.pose.orientation
    axis = rotation_from_quaternion([o.x, o.y, o.z, o.w])[:, 2]
    start = np.array([frame.pose.position.x, frame.pose.position.y,
                      frame.pose.position.z]) - half * axis
    centre = np.array([wheel.pose.position.x, wheel.pose.position.y, wheel.pose.position.z])
    assert np.allclose(start, centre, atol=1e-9)
    assert frame.scale.z == pytest.approx(core.parameters['d1'], rel=1e-9)


def test_diagnostics_report_the_loop_statistics(bike):
    msg = bike.wait_for(lambda: bike.latest('diagnostics'), 5.0, 'diagnostics')
    values = {kv.key: kv.value for kv in msg.status[0].values}
    for key in ('sim_time', 'steps', 'missed_deadlines', 'lateness_p50_us', 'lateness_p99_us',
                'lateness_max_us', 'cpu_percent', 'real_time_factor', 'lag_us', 'state'):
        assert key in values
    assert int(values['steps']) > 0


@pytest.fixture(scope='module', params=[signal.SIGINT, signal.SIGTERM],
                ids=['SIGINT', 'SIGTERM'])
def shutdown(request, tmp_path_factory, core):
    """A node (in a namespace of its own) stopped by the signal: (exit code, seconds, log)."""
    sig = request.param
    namespace = f'/shutdown_{sig.name.lower()}'
    log = tmp_path_factory.mktemp('shutdown') / 'node.log'
    node = NodeProcess(log, ('duration', '30.0'), ros_args=('-r', f'__ns:={namespace}'))
    probe = Probe(namespace)
    try:
        # Spinning: it answers a parameter request.
        assert probe.params.wait_for_services(timeout_sec=60.0), node.log()
        probe.result(probe.params.get_parameters(['duration']), timeout=30.0)
        assert node.proc.poll() is None, node.log()
    finally:
        probe.close()
        code, elapsed = node.stop(sig)
    return code, elapsed, node.log()


def test_clean_shutdown_on_signal(shutdown):
    code, _, log = shutdown
    assert code == 0, log
    assert 'Traceback' not in log
    assert 'loop statistics' in log


@pytest.mark.timing
def test_shutdown_on_signal_within_a_second(shutdown):
    code, elapsed, log = shutdown
    assert elapsed < 1.0, log
