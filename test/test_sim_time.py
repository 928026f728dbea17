"""Simulation time by the ROS conventions, over DDS: /clock, stamps, the state after a fall, QoS.

* /clock is published by default, before every message stamped later: every stamp a topic
  carries is at or before the latest /clock published before it (ordered by the DDS source
  timestamps of the node's writes, which do not depend on how the receiver schedules its
  callbacks), at least at the rate of the fastest topic (the IMU), and a second node with
  ``use_sim_time`` follows it: its clock is the simulation clock.
* No stamp is published twice: paused, stepped, reset with the clock kept, fallen; across a
  reset of the clock to 0 /clock jumps back first and the stamps start again (a new epoch,
  with /tf_static again).
* A fallen bicycle is reported PAUSED with the reason; pause, set_simulation_state and
  step_simulation answer accordingly (RESULT_INCORRECT_STATE for the steps).
* QoS: best-effort and reliable command publishers both take effect; sensor-data (best
  effort) and reliable subscribers both receive every sensor topic.

Waits bound how long a test waits; the checks that nothing arrives wait 1 s of wall time,
100 publication periods.
"""

import struct
import threading
import time

from conftest import call_idempotent, NodeProcess, RosContext, wait_until
import pytest

rclpy = pytest.importorskip('rclpy')
pytest.importorskip('tf2_msgs.msg', reason='tf2_msgs is not installed (make setup builds it)')

from bicycle_sim.interface import topics  # noqa: E402, I100

TIMEOUT = 60.0
QUIET = 1.0     # s of wall time in which nothing may arrive (100 publication periods)


def _ns(t):
    return t.sec * 1_000_000_000 + t.nanosec


def stamps_of(topic, msg):
    """[(key, stamp [ns])] of a message (a :class:`Raw`): one per transform of /tf and
    /tf_static (keyed by the child frame), one per marker, else the header's (a Clock: its
    clock, the first field as a header's stamp is)."""
    if topic in ('/tf', '/tf_static'):
        return [(t.child_frame_id, _ns(t.header.stamp)) for t in msg.decoded.transforms]
    if topic.endswith('markers'):
        return [((m.ns, m.id), _ns(m.header.stamp)) for m in msg.decoded.markers]
    return [(None, msg.first_stamp)]


class Raw:
    """A message as received (CDR bytes, so that the observer keeps up with 1300 messages a
    second; a slow reader of /clock, a bounded type that Fast DDS delivers by data sharing
    from the writer's 10-deep history, would lose some), decoded when asked."""

    def __init__(self, kind, data):
        self.kind, self.data, self._decoded = kind, data, None
        sec, nanosec = struct.unpack_from('<iI', data, 4)   # after the CDR encapsulation
        self.first_stamp = sec * 1_000_000_000 + nanosec

    @property
    def decoded(self):
        if self._decoded is None:
            from rclpy.serialization import deserialize_message
            self._decoded = deserialize_message(self.data, self.kind)
        return self._decoded

    def __getattr__(self, name):
        return getattr(self.decoded, name)


class Observer(RosContext):
    """Subscribes to a node's stamped topics and records (source timestamp [ns], topic, msg)
    of every message, with ``use_sim_time`` optionally (its clock is then /clock)."""

    def __init__(self, ns, sim_time=False, sensors=False, qos=None):
        super().__init__('observer')
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PoseStamped
        from nav_msgs.msg import Odometry
        from rclpy.parameter import Parameter
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import Imu, JointState
        from std_msgs.msg import Bool
        from tf2_msgs.msg import TFMessage
        from visualization_msgs.msg import MarkerArray

        if sim_time:
            self.node.set_parameters([Parameter('use_sim_time', value=True)])
        self.ns, self.lock, self.got, self.now = ns, threading.Lock(), [], []
        latched = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        kinds = {'/clock': Clock, '/tf': TFMessage, '/tf_static': TFMessage,
                 'joint_states': JointState, 'state': JointState, 'pose': PoseStamped,
                 'odom': Odometry, 'markers': MarkerArray, '/diagnostics': DiagnosticArray}
        if sensors:
            kinds |= {topics.IMU_TOPIC: Imu, topics.ENCODER_TOPIC: JointState}
        for topic, kind in kinds.items():
            profile = (latched if topic in ('state', '/tf_static')
                       else qos if qos is not None and topic in topics.SENSOR_TOPICS
                       else QoSProfile(depth=1000))
            self.node.create_subscription(kind, self.name(topic), lambda msg, info, t=topic,
                                          k=kind: self._record(t, Raw(k, msg), info), profile,
                                          raw=True)
        self.fallen = []
        self.node.create_subscription(Bool, self.name('fallen'),
                                      lambda m: self.fallen.append(m.data), latched)

    def name(self, topic):
        return topic if topic.startswith('/') else f'{self.ns}/{topic}'

    def _record(self, topic, msg, info):
        now = self.node.get_clock().now().nanoseconds
        with self.lock:
            self.got.append((info['source_timestamp'], topic, msg))
            self.now.append((topic, msg, now))

    def messages(self, topic=None, since=0):
        """[(source timestamp, topic, msg)] in the order the node wrote them."""
        with self.lock:
            got = sorted(self.got[since:], key=lambda g: g[0])
        return [g for g in got if topic is None or g[1] == topic]

    def mark(self):
        with self.lock:
            return len(self.got)

    def quiet(self, since):
        """The messages (but /diagnostics, the heartbeat) received since ``since``."""
        return [g for g in self.messages(since=since) if g[1] != '/diagnostics']

    def diagnostics(self):
        """The node's latest diagnostic status values (its own, by its full name)."""
        name = f'{self.ns}/bicycle_sim: simulation loop'
        for _, _, msg in reversed(self.messages('/diagnostics')):
            for status in msg.status:
                if status.name == name:
                    return {kv.key: kv.value for kv in status.values}
        return None


class Services(RosContext):
    """The node's pause service and simulation_interfaces services."""

    def __init__(self, ns):
        super().__init__('services')
        from simulation_interfaces import srv
        from std_srvs.srv import SetBool, Trigger
        self.ns, self.srv = ns, srv
        self.clients = {'pause': self.node.create_client(SetBool, f'{ns}/pause'),
                        'reset': self.node.create_client(Trigger, f'{ns}/reset')}

    def call(self, name, **fields):
        from std_srvs.srv import SetBool, Trigger
        kind = {'pause': SetBool, 'reset': Trigger}.get(name) or getattr(
            self.srv, ''.join(part.title() for part in name.split('_')))
        if name not in self.clients:
            self.clients[name] = self.node.create_client(kind, f'{self.ns}/{name}')
        assert self.clients[name].wait_for_service(timeout_sec=TIMEOUT), name
        if name in ('pause', 'reset', 'get_simulation_state'):   # a second call does no harm
            return call_idempotent(self.clients[name], kind.Request(**fields))
        future = self.clients[name].call_async(kind.Request(**fields))
        wait_until(future.done, TIMEOUT, f'the answer of {name}')
        return future.result()

    def sim_state(self, value):
        from simulation_interfaces.msg import SimulationState
        return self.call('set_simulation_state', state=SimulationState(state=value)).result


def repeated(messages):
    """Stamps published twice within an epoch: [(topic, key, stamp)]; the epochs are split
    where /clock goes back (a reset of the clock to 0)."""
    seen, problems, last_clock = set(), [], None
    for _, topic, msg in messages:
        for key, value in stamps_of(topic, msg):
            if topic == '/clock':
                if last_clock is not None and value < last_clock:
                    seen = set()   # a new epoch
                last_clock = value
            if topic in ('/diagnostics', '/tf_static'):
                continue   # the heartbeat; the latched static transforms
            if (topic, key, value) in seen:
                problems.append((topic, key, value))
            seen.add((topic, key, value))
    return problems


def clock_of(answer):
    """The simulation clock [ns] a pause answer names ('paused at clock 1.234000 s')."""
    import re
    return round(float(re.search(r'clock ([0-9.]+) s', answer.message).group(1)) * 1e9)


def settle(observer, clock_ns):
    """Wait for the state stamped ``clock_ns`` (the frozen one) and QUIET s more; return what
    the node wrote after that publication (but the /diagnostics heartbeat): nothing, when it
    stands still."""
    frozen = wait_until(lambda: next((g for g in observer.messages('state')
                                      if _ns(g[2].header.stamp) == clock_ns), None),
                        TIMEOUT, f'the state at {clock_ns} ns')
    time.sleep(QUIET)
    rest = set(topics.STATE_TOPICS[topics.STATE_TOPICS.index('state') + 1:])
    after = []
    for g in observer.quiet(0):
        if g[0] <= frozen[0]:
            continue
        if g[1] in rest and stamps_of(g[1], g[2])[0][1] == clock_ns:
            rest.discard(g[1])   # the rest of the frozen state's publication, once
        else:
            after.append(g)
    return after


# ------------------------------------------------------------------------------------------
# /clock

def test_clock_comes_before_every_stamp_and_a_sim_time_node_follows_it(tmp_path):
    ns = '/simtime'
    node = NodeProcess(tmp_path / 'node.log', ('sensors', 'true'), ros_args=('-r', f'__ns:={ns}'))
    watcher = Observer(ns, sim_time=True, sensors=True)
    services = Services(ns)
    try:
        wait_until(lambda: len(watcher.messages('/clock')) > 200
                   and watcher.messages(topics.IMU_TOPIC), TIMEOUT, 'the clock and the IMU')
        start = watcher.mark()
        wait_until(lambda: len(watcher.messages('/clock', start)) > 600, TIMEOUT, '3 s of it')
        frozen_ns = clock_of(services.call('pause', data=True))
        after = settle(watcher, frozen_ns)
        now = watcher.node.get_clock().now().nanoseconds
        got = watcher.messages()   # all: checked from the first /clock on
        with watcher.lock:
            received = list(watcher.now)
    finally:
        services.close()
        watcher.close()
        code, _ = node.stop()
    assert code == 0, node.log()
    assert ', /clock' in node.log()   # by default
    assert not after, [(t, stamps_of(t, m)) for _, t, m in after[:5]]
    clocks = [stamps_of('/clock', m)[0][1] for _, t, m in got if t == '/clock']
    assert all(b > a for a, b in zip(clocks, clocks[1:])), 'a /clock went back or repeated'
    # Every stamp is at or before the /clock written last before it (by the node's writes).
    latest, late, counted = None, [], {}
    for _, topic, msg in got:
        for _, value in stamps_of(topic, msg):
            if topic == '/clock':
                latest = value
            elif latest is not None:
                counted[topic] = counted.get(topic, 0) + 1
                if value > latest:
                    late.append((topic, value, latest))
    assert not late, late[:5]
    assert set(counted) >= {'joint_states', 'state', 'pose', 'odom', 'markers', '/tf',
                            topics.IMU_TOPIC, topics.ENCODER_TOPIC, '/diagnostics'}, counted
    # At least the rate of the fastest topic (the IMU at 200 Hz), in simulated time.
    span = (clocks[-1] - clocks[0]) * 1e-9
    imu = [m for _, t, m in got if t == topics.IMU_TOPIC]
    assert len(clocks) >= len(imu) >= 190.0 * span, (len(clocks), len(imu), span)
    print(f'/clock {len(clocks) / span:.0f} Hz of simulated time, IMU {len(imu) / span:.0f} Hz')
    # The node on simulation time: its clock is the simulation clock, never going back, and
    # once the node stands still exactly the frozen state's stamp (the last /clock).
    nows = [t for _, _, t in received if t > 0]
    assert nows and all(b >= a for a, b in zip(nows, nows[1:]))
    assert now == clocks[-1] == frozen_ns
    ahead = sum(1 for t, m, t_now in received if t == topics.IMU_TOPIC
                and _ns(m.header.stamp) > t_now)
    print(f"IMU messages stamped ahead of the receiver's now(): {ahead} of {len(imu)}")


# ------------------------------------------------------------------------------------------
# no stamp twice; the state after a fall

NS = '/stamps'
FALL = {'initial_speed': 0.0, 'initial_roll': 0.05, 'initial_roll_rate': 0.0}   # falls at 1.08 s
PLAYING, PAUSED = 1, 2


@pytest.fixture(scope='module')
def bike(tmp_path_factory):
    """A node started paused that falls 1.08 s after it runs (on_fall: stop); an observer of
    its stamped topics; its services.  Each test ends checking every stamp the observer
    received: none twice within an epoch (:func:`no_stamp_twice`)."""
    node = NodeProcess(tmp_path_factory.mktemp('stamps') / 'node.log', ('start_paused', 'true'),
                       *FALL.items(), ros_args=('-r', f'__ns:={NS}'))
    observer, services = Observer(NS), Services(NS)
    try:
        services.call('get_simulator_features')
        yield observer, services
    finally:
        services.close()
        observer.close()
        code, _ = node.stop()
        assert code == 0, node.log()


def no_stamp_twice(observer):
    """No stamp published twice for a topic (and a transform, a marker) in an epoch, over all
    that the observer received (the module's node alone is up during these tests)."""
    problems = repeated(observer.messages())
    assert not problems, problems[:5]


def restart(services):
    """Paused at the initial conditions with the clock at 0 (a new epoch)."""
    assert services.sim_state(PAUSED).result in (1, 101)
    assert services.call('reset_simulation').result.result == 1


def clock(services):
    return _ns(services.call('get_entity_state', entity='bicycle').state.header.stamp)


def test_paused_stepped_and_reset_the_node_publishes_no_stamp_twice(bike):
    observer, services = bike
    restart(services)
    assert not settle(observer, 0)   # the state at clock 0, once, then nothing
    start = observer.mark()
    assert services.call('step_simulation', steps=25).result.result == 1
    assert not settle(observer, 25_000_000)   # publications at 10, 20 and 25 ms, then nothing
    mark = observer.mark()
    assert services.call('reset').success   # the clock kept: that stamp was sent
    time.sleep(QUIET)
    assert not observer.quiet(mark)
    assert services.call('step_simulation', steps=5).result.result == 1
    assert not settle(observer, 30_000_000)   # the reset state, 5 steps on
    got = observer.messages(since=start)
    expected = [10_000_000, 20_000_000, 25_000_000, 30_000_000]
    assert [_ns(m.header.stamp) for _, t, m in got if t == 'state'] == expected
    assert [_ns(m.clock) for _, t, m in got if t == '/clock'] == expected
    state = [m for _, t, m in got if t == 'state'][-1]
    roll = dict(zip(state.name, state.position))['roll']
    # 5 steps after the reset (6e-6 rad on), not 30 (2.2e-4 rad on)
    assert abs(roll - FALL['initial_roll']) < 2e-5, roll
    no_stamp_twice(observer)


def test_a_fallen_bicycle_is_paused_with_the_reason_until_a_reset(bike):
    observer, services = bike
    restart(services)
    start = observer.mark()
    assert services.call('pause', data=False).success
    wait_until(lambda: services.call('get_simulation_state').result.error_message, TIMEOUT,
               'the fall', interval=0.1)
    fell_at = clock(services)
    assert not settle(observer, fell_at)   # the state at the fall, once, then nothing
    states = [m for _, t, m in observer.messages('state', start)]
    assert _ns(states[-1].header.stamp) == fell_at and 1.0 < fell_at * 1e-9 < 1.2
    answer = services.call('get_simulation_state')
    assert answer.state.state == PAUSED and answer.result.result == 1
    assert 'has fallen' in answer.result.error_message
    assert 'fall_angle' in answer.result.error_message, answer.result
    refused = services.call('pause', data=False)
    assert not refused.success and 'cannot resume' in refused.message, refused
    result = services.call('step_simulation', steps=1).result
    assert result.result == 3 and 'fallen' in result.error_message, result   # INCORRECT_STATE
    result = services.sim_state(PLAYING)
    assert result.result == 102 and 'reset it first' in result.error_message, result
    assert services.sim_state(PAUSED).result == 1        # now paused for good
    assert services.sim_state(PAUSED).result == 101      # already
    assert services.call('reset').success
    answer = services.call('get_simulation_state')
    assert (answer.state.state, answer.result.error_message) == (PAUSED, '')   # kept paused
    assert services.sim_state(PLAYING).result == 1
    wait_until(lambda: services.call('get_simulation_state').result.error_message, TIMEOUT,
               'the second fall', interval=0.1)
    assert services.call('reset').success   # a fall that paused nothing: it plays again
    assert services.call('get_simulation_state').state.state == PLAYING
    assert clock(services) > fell_at
    no_stamp_twice(observer)


def test_a_reset_of_the_clock_starts_a_new_epoch_after_clock_jumps_back(bike):
    observer, services = bike
    restart(services)
    assert services.call('pause', data=False).success
    wait_until(lambda: services.call('get_simulation_state').result.error_message, TIMEOUT,
               'the fall', interval=0.1)
    before = clock(services)
    mark = observer.mark()
    assert services.call('reset_simulation').result.result == 1   # clock 0; it plays
    wait_until(lambda: [g for g in observer.messages('state', mark)
                        if _ns(g[2].header.stamp) >= 100_000_000], TIMEOUT, '0.1 s more')
    got = observer.messages(since=mark)
    stamped = [(t, s) for _, t, m in got if t not in ('/diagnostics', '/tf_static')
               for _, s in stamps_of(t, m)]
    assert stamped[0][0] == '/clock', stamped[:3]     # the jump back comes first
    assert all(s < before for _, s in stamped)        # then the new epoch's stamps
    states = [_ns(m.header.stamp) for _, t, m in got if t == 'state']
    assert states[0] == stamped[0][1] <= 10_000_000 and states[1] == states[0] + 10_000_000
    # /tf_static again with the epoch's first two publications, for the buffers the jump
    # cleared (the first could be taken before the receiver has seen the jump)
    static = [_ns(m.transforms[0].header.stamp) for _, t, m in got if t == '/tf_static']
    assert static == states[:2]
    assert services.sim_state(PAUSED).result == 1
    no_stamp_twice(observer)


# ------------------------------------------------------------------------------------------
# QoS (REP-2003)

def test_commands_of_both_reliabilities_act_and_sensor_data_subscribers_get_the_sensors(
        tmp_path):
    """Best-effort and reliable command publishers take effect (the subscriptions are best
    effort); sensor-data (best effort) and reliable subscribers both receive every sensor
    topic (the sensors are published reliable, REP-2003's SystemDefaultsQoS)."""
    from rclpy.qos import (DurabilityPolicy, qos_profile_sensor_data, QoSProfile,
                           ReliabilityPolicy)
    from sensor_msgs.msg import Imu, JointState
    from std_msgs.msg import Float64
    ns = '/qos'
    node = NodeProcess(tmp_path / 'node.log', ('sensors', 'true'), ('command_timeout', 0.0),
                       ros_args=('-r', f'__ns:={ns}'))
    ros = RosContext('qos')
    best_effort = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
    got = {}
    try:
        for topic, kind in ((topics.IMU_TOPIC, Imu), (topics.ENCODER_TOPIC, JointState)):
            for label, profile in (('sensor data', qos_profile_sensor_data),
                                   ('reliable', QoSProfile(depth=10))):
                got[topic, label] = []
                ros.node.create_subscription(kind, f'{ns}/{topic}', got[topic, label].append,
                                             profile)
        efforts = []
        ros.node.create_subscription(JointState, f'{ns}/joint_states',
                                     lambda m: efforts.append(tuple(m.effort[:2])), 10)
        steer = ros.node.create_publisher(Float64, f'{ns}/steer_torque', best_effort)
        rear = ros.node.create_publisher(Float64, f'{ns}/rear_wheel_torque', 10)   # reliable
        joint = ros.node.create_publisher(JointState, f'{ns}/joint_command', best_effort)
        for publisher in (steer, rear, joint):
            wait_until(lambda p=publisher: p.get_subscription_count() > 0, TIMEOUT,
                       f'{publisher.topic_name} matched')

        def acts(publisher, msg, wanted):   # best effort: sent again until it shows
            publisher.publish(msg)
            return efforts and efforts[-1] == wanted
        wait_until(lambda: acts(steer, Float64(data=0.75), (0.0, 0.75)), 10.0,
                   'the best-effort steer_torque', interval=0.05)
        wait_until(lambda: acts(rear, Float64(data=0.125), (0.125, 0.75)), 10.0,
                   'the reliable rear_wheel_torque', interval=0.05)
        command = JointState(name=['rear_wheel_joint', 'steer_joint'], effort=[0.5, 0.25])
        wait_until(lambda: acts(joint, command, (0.5, 0.25)), 10.0,
                   'the best-effort joint_command', interval=0.05)
        wait_until(lambda: all(len(v) >= 20 for v in got.values()), TIMEOUT,
                   'sensor messages on both profiles')
        offered = {topic: ros.node.get_publishers_info_by_topic(f'{ns}/{topic}')[0].qos_profile
                   for topic in (*topics.SENSOR_TOPICS, 'state')}
        taken = [info.qos_profile for info in
                 ros.node.get_subscriptions_info_by_topic(f'{ns}/steer_torque')
                 if info.node_name == 'bicycle_sim']
    finally:
        ros.close()
        code, _ = node.stop()
    assert code == 0, node.log()
    for topic in topics.SENSOR_TOPICS:
        assert offered[topic].reliability == ReliabilityPolicy.RELIABLE, topic
    assert offered['state'].durability == DurabilityPolicy.TRANSIENT_LOCAL   # latched
    assert [q.reliability for q in taken] == [ReliabilityPolicy.BEST_EFFORT]


# ------------------------------------------------------------------------------------------
# the demo's start handshake, with no repeated stamps

def _resume_when_controlled(namespace, timeout):
    """bicycle_sim.ros.starter's node in ``namespace`` (a context of its own); its result."""
    import os
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions

    from bicycle_sim.ros import starter
    from conftest import ros_domain_id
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


@pytest.mark.parametrize('missed', [False, True], ids=['answered', 'answer missed'])
def test_the_start_handshake_resumes_once_the_node_holds_the_answer(tmp_path, missed):
    """A paused node publishes its state once (latched); a controller answers it (here a test
    node answering every state with a stamped joint_command); resume_when_controlled resumes
    once it has seen the answer and the node's diagnostics report holding it.  When the answer
    to the frozen state is lost (``missed``: the controller ignores the first state, as when
    it answered before anybody heard it), it asks for one step and the answer to that state
    resumes it: the run starts one step on."""
    from sensor_msgs.msg import JointState

    from bicycle_sim.ros.messages import qos_profile
    ns = f'/handshake_{int(missed)}'
    node = NodeProcess(tmp_path / 'node.log', ('start_paused', 'true'),
                       ros_args=('-r', f'__ns:={ns}'))
    controller = RosContext('fake_controller')
    seen, pending = [], []
    answer = controller.node.create_publisher(JointState, f'{ns}/joint_command', 10)

    def on_state(msg):
        seen.append(_ns(msg.header.stamp))
        if not (missed and len(seen) == 1):
            pending.append(msg.header)

    def answer_pending():   # once the node and the starter both listen: nothing is lost
        while pending and answer.get_subscription_count() >= 2:
            answer.publish(JointState(header=pending.pop(0), name=['steer_joint'],
                                      effort=[0.25]))
    controller.node.create_subscription(JointState, f'{ns}/state', on_state,
                                        qos_profile(topics.topic('state').qos))
    controller.node.create_timer(0.01, answer_pending)
    services = Services(ns)
    try:
        assert _resume_when_controlled(ns, TIMEOUT)
        assert services.call('get_simulation_state').state.state == PLAYING
    finally:
        services.close()
        controller.close()
        code, _ = node.stop()
    assert code == 0, node.log()
    # resumed where it stood: at 0, or one step on after the nudge (its state seen at 1 ms)
    assert f'running at clock 0.00{int(missed)}000 s' in node.log(), node.log()
    assert (seen[1] == 1_000_000) == missed, seen[:3]
