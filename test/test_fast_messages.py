"""The fast state messages: CDR templates filled with StateValues' numbers.

Reference: :meth:`BicycleMessages.update_messages`, the message objects filled one NumPy array
at a time (the path every earlier test checks against the dynamics), serialised by rclpy.  The
fast path (:meth:`BicycleMessages.update`) must give the same messages, every field exactly
(also the sign of zeros: the bytes are compared where they are not padding), for general
states; a headless recording must hold the same messages as one made through the reference
path; the writer's fast MCAP path must write the same file as mcap's ``add_message``.
"""

import struct

import numpy as np
import pytest

pytest.importorskip('tf2_msgs.msg', reason='tf2_msgs is not installed (make setup builds it)')

from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from bicycle_sim import recording  # noqa: E402
from bicycle_sim.dynamics.simulator import Simulator  # noqa: E402
from bicycle_sim.errors import IntegrationError  # noqa: E402
from bicycle_sim.interface import topics  # noqa: E402
from bicycle_sim.recording import chunk_messages, writer as writer_module  # noqa: E402
from bicycle_sim.ros import headless, messages as messages_module  # noqa: E402
from bicycle_sim.ros.cdr import CdrTemplate, encode  # noqa: E402
from bicycle_sim.ros.messages import BicycleMessages, message_class, Snapshot  # noqa: E402
from bicycle_sim.ros.outputs import Outputs  # noqa: E402

TYPES = {name: message_class(topics.topic(name).type)
         for name in topics.STATE_TOPICS + ('/clock',)}


def _states():
    """(name, reset kwargs, steps, torques): upright, rolled, steered, yawed, moving, far."""
    rng = np.random.default_rng(20240611)
    cases = [('upright at rest', {'speed': 0.0}, 0, (0.0, 0.0, 0.0)),
             ('upright rolling', {'speed': 4.6}, 0, (0.0, 0.0, 0.0)),
             ('rolled and steered', {'speed': 4.6, 'roll': 0.2, 'steer': -0.3}, 0,
              (0.0, 0.0, 0.0)),
             ('moving, yawed, torques', {'speed': 4.6, 'roll': 0.1, 'steer': -0.15,
                                         'roll_rate': 0.4, 'steer_rate': 0.3, 'yaw': 0.7,
                                         'x': 1.5, 'y': -2.0}, 300, (2.0, 1.5, -0.7)),
             ('backwards yaw, far away', {'speed': 2.0, 'roll': -0.05, 'yaw': -3.0,
                                          'x': -1e4, 'y': 3e5}, 150, (0.0, -3.0, 0.4))]
    sim = Simulator()
    while len(cases) < 17:   # general states the integration reaches (none that fall flat)
        case = (f'random {len(cases) - 5}', {
            'speed': rng.uniform(0.0, 8.0), 'roll': rng.uniform(-0.4, 0.4),
            'steer': rng.uniform(-0.6, 0.6), 'roll_rate': rng.uniform(-1.0, 1.0),
            'steer_rate': rng.uniform(-1.0, 1.0), 'yaw': rng.uniform(-6.0, 6.0),
            'x': rng.uniform(-100.0, 100.0), 'y': rng.uniform(-100.0, 100.0)},
            int(rng.integers(1, 500)), tuple(rng.uniform(-1.0, 1.0, 3)))
        sim.reset(**case[1])
        try:
            sim.step(case[2], *case[3])
        except IntegrationError:
            continue
        if abs(sim.q[3]) < 1.2:
            cases.append(case)
    return cases


STATES = _states()


@pytest.fixture(scope='module', params=[('odom', 'base_link', ''), ('world', 'chassis', 'b2/')],
                ids=['default frames', 'renamed, prefixed'])
def bicycle(request):
    sim = Simulator()
    return sim, BicycleMessages(sim, *request.param)


def _both(messages, snap):
    """({topic: fast bytes}, {topic: reference message}), /clock included."""
    fast = dict(messages.update(snap))
    fast['/clock'] = messages.clock
    reference = dict(messages.update_messages(snap))
    reference['/clock'] = messages.clock
    return fast, reference


def _assert_same(fast, reference, where):
    assert set(fast) == set(reference) == set(TYPES), where
    for topic, data in fast.items():
        assert isinstance(data, bytes), (where, topic)
        expected = serialize_message(reference[topic])
        # Every field exactly as rclpy's own bytes decode (float32 colours rounded in both).
        assert deserialize_message(data, TYPES[topic]) == deserialize_message(
            expected, TYPES[topic]), (where, topic)
        # Byte for byte but the padding (which rclpy leaves as it finds it): the signs of
        # zeros too, and the same length.
        assert len(data) == len(expected), (where, topic)
        padding = set(encode(reference[topic]).padding)
        assert [i for i in range(len(data)) if i not in padding and data[i] != expected[i]] \
            == [], (where, topic)
        assert all(data[i] == 0 for i in padding), (where, topic)


@pytest.mark.parametrize('name, reset, steps, torques', STATES, ids=[s[0] for s in STATES])
def test_the_fast_bytes_are_the_messages_of_the_object_path(bicycle, name, reset, steps,
                                                            torques):
    sim, messages = bicycle
    sim.reset(**reset)
    if steps:
        sim.step(steps, *torques)
    for clock_ns in (0, 123_456_789, 86_400 * 10**9 + 999_999_999):
        fast, reference = _both(messages, Snapshot(sim, clock_ns))
        _assert_same(fast, reference, f'{name} at {clock_ns}')
        stamp = deserialize_message(fast['pose'], TYPES['pose']).header.stamp
        assert (stamp.sec, stamp.nanosec) == divmod(clock_ns, 10**9)


def test_the_numbers_are_those_of_the_object_path_bit_for_bit(bicycle):
    """The float64 fields compared as bits (== alone would take -0.0 for 0.0)."""
    sim, messages = bicycle
    sim.reset(speed=3.0, roll=0.0, steer=0.0)   # exact zeros in the rotations
    for steps in (0, 1, 50):
        if steps:
            sim.step(steps, 0.0, 0.0, 0.5)
        fast, reference = _both(messages, Snapshot(sim, 10**9))
        for topic in ('joint_states', 'state'):
            got = deserialize_message(fast[topic], JointState)
            want = reference[topic]
            for field in ('position', 'velocity', 'effort'):
                values = list(getattr(got, field)), list(getattr(want, field))
                assert struct.pack('<%dd' % len(values[0]), *values[0]) == struct.pack(
                    '<%dd' % len(values[1]), *values[1]), (topic, field)


def test_a_snapshot_makes_one_geometry_evaluation_with_the_simulators_values():
    sim = Simulator()
    sim.reset(speed=4.0, roll=0.1, steer=0.2)
    sim.step(20)
    snap = Snapshot(sim, 5)
    for name, point in sim.points().items():
        assert np.array_equal(snap.points[name], point), name
    for body, (centre, rotation) in sim.body_poses().items():
        assert np.array_equal(snap.bodies[body][0], centre), body
        assert np.array_equal(snap.bodies[body][1], rotation), body


def test_a_template_refuses_unknown_and_unordered_fields():
    msg = JointState(name=['a'], position=[1.0])
    with pytest.raises(ValueError, match='no primitive field velocity'):
        CdrTemplate(msg, [('velocity[0]', 0, 0)])
    with pytest.raises(ValueError, match='out of order'):
        CdrTemplate(msg, [('position[0]', 0, 0), ('header.stamp.sec', 0, 1)])
    template = CdrTemplate(msg, [('header.stamp.sec', 0, 0), ('position[0]', 1, 0)])
    data = template.pack((7,), (2.5,))
    back = deserialize_message(data, JointState)
    assert (back.header.stamp.sec, list(back.position), back.name) == (7, [2.5], ['a'])


def _record(path, monkeypatch, reference):
    if reference:   # the object path, serialised by rclpy (as before the templates)
        def update(self, snap):
            objects = self.update_messages(snap)
            return {topic: serialize_message(msg) for topic, msg in objects.items()}
        monkeypatch.setattr(messages_module.BicycleMessages, 'update', update)
    headless.simulate_to_mcap(path, 1.5, {'initial_roll_rate': 0.8, 'on_fall': 'reset',
                                          'fall_angle': 0.3}, progress=False)
    monkeypatch.undo()
    return recording.read_mcap(path, decode=False).messages


def test_a_headless_recording_holds_the_messages_of_the_object_path(tmp_path, monkeypatch):
    fast = _record(tmp_path / 'fast.mcap', monkeypatch, reference=False)
    reference = _record(tmp_path / 'reference.mcap', monkeypatch, reference=True)
    assert len(fast) == len(reference) > 6 * 150
    states = {topics.absolute(name) for name in topics.STATE_TOPICS}
    checked = 0
    for a, b in zip(fast, reference):
        assert (a.topic, a.msgtype, a.log_time, a.publish_time) == (
            b.topic, b.msgtype, b.log_time, b.publish_time)
        kind = message_class(a.msgtype)
        assert deserialize_message(a.message, kind) == deserialize_message(b.message, kind), (
            a.topic, a.log_time)
        checked += a.topic in states
    assert checked > 6 * 150


def _write(path, adder):
    rec = recording.McapRecorder(path, metadata={'run': {'k': 'v'}}, flush_period=1e9,
                                 flush_every_ns=10**8)
    if adder is None:   # mcap's private state is what message_adder expects
        assert rec._add_messages.__name__ == 'add_fast'
    else:
        rec._add_messages = adder(rec._writer)
        assert rec._add_messages.__name__ == 'add_each'
    for name in ('/a', '/b'):
        rec.add_topic(name, 'std_msgs/msg/String')
    for i in range(3000):
        rec.write('/a' if i % 3 else '/b', bytes([i % 251]) * (i % 97), i * 10**6,
                  i * 10**6 + 5)
    rec.close()
    return path.read_bytes()


class _Plain:
    """A Writer seen without its private state: message_adder falls back to add_message."""

    def __init__(self, writer):
        self.add_message = writer.add_message


def test_the_fast_mcap_path_writes_the_file_mcap_writes(tmp_path):
    (tmp_path / 'fast').mkdir()
    (tmp_path / 'plain').mkdir()
    fast = _write(tmp_path / 'fast' / 'run.mcap', None)
    plain = _write(tmp_path / 'plain' / 'run.mcap',
                   lambda writer: chunk_messages.message_adder(_Plain(writer)))
    assert plain == fast   # (the file name is in the rosbag2 metadata: the same one)
    contents = recording.read_mcap(tmp_path / 'fast' / 'run.mcap', decode=False)
    assert contents.complete and len(contents.messages) == 3000
    assert [m.log_time for m in contents.messages] == [i * 10**6 for i in range(3000)]


def test_the_writer_takes_what_is_queued_in_batches(tmp_path, monkeypatch):
    monkeypatch.setattr(writer_module, 'BATCH', 7)
    sizes = []
    rec = recording.McapRecorder(tmp_path / 'run.mcap')
    original = rec._add_all
    rec._add_all = lambda items: sizes.append(len(items)) or original(items)
    rec.add_topic('/a', 'std_msgs/msg/String')
    for i in range(500):
        rec.write('/a', b'x' * 8, i)
    rec.close()
    assert sum(sizes) == 500 and max(sizes) <= 7
    assert [m.log_time for m in recording.read_mcap(tmp_path / 'run.mcap',
                                                    decode=False).messages] == list(range(500))


class _Publisher:
    def __init__(self):
        self.count, self.asked, self.sent = 0, 0, []

    def get_subscription_count(self):
        self.asked += 1
        return self.count

    def publish(self, payload):
        self.sent.append(payload)


class _Node:
    def create_publisher(self, kind, name, qos):
        return _Publisher()

    def resolve_topic_name(self, name):
        return topics.absolute(name)


def test_a_topic_without_subscribers_is_not_published_but_a_latched_one_is():
    out = Outputs(_Node(), topics.enabled({}))
    pose, fallen = out.publishers['pose'], out.publishers['fallen']
    out.deliver('pose', b'1', 0)
    out.deliver('fallen', b'f', 0)
    assert (pose.sent, pose.asked, fallen.sent, fallen.asked) == ([], 1, [b'f'], 0)
    pose.count = 1                      # a subscription matched: published from then on
    out.deliver('pose', b'2', 0)
    pose.count = 0
    out.deliver('pose', b'3', 0)
    assert pose.sent == [b'2'] and pose.asked == 3


@pytest.mark.parametrize('topics', [['state'], ['joint_states', 'state'], ['state', 'pose']])
def test_only_the_wanted_topics_are_built_with_the_same_bytes(bicycle, topics):
    sim, messages = bicycle
    sim.reset(roll=0.1, roll_rate=0.5, speed=4.0)
    sim.step(37, steer_torque=0.3)
    full = messages.update(Snapshot(sim, 123_456_789))
    part = messages.update(Snapshot(sim, 123_456_789), topics)
    assert set(part) == (set(topics) if set(topics) <= {'joint_states', 'state'} else set(full))
    assert all(part[topic] == full[topic] for topic in part)
