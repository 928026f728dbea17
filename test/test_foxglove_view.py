"""The Foxglove WebSocket view (bicycle_sim.ros.foxglove) at the protocol level.

A real WebSocket client (``websockets``) on loopback speaks the Foxglove WebSocket protocol
(``foxglove.sdk.v1``, the SDK's name for ``foxglove.websocket.v1``) to a :class:`FoxgloveView`:
the handshake, the advertised channels, subscribed payloads with their log times, latched
topics for late subscribers, parameters, client-published torque commands and the port's life.
Payloads are real CDR from ``rclpy.serialization.serialize_message``; the schemas are the
``ros2msg`` definitions the recorder writes.  Waits poll with generous deadlines.
"""

import contextlib
import json
import math
from pathlib import Path
import struct
import subprocess
import sys
import time

from conftest import wait_until
import pytest
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64, String
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import connect

from bicycle_sim.recording.definitions import message_definition
from bicycle_sim.ros.foxglove import decode_float64, FoxgloveView

REPO = Path(__file__).resolve().parents[1]
SUBPROTOCOL = 'foxglove.sdk.v1'
TIMEOUT = 30.0
URDF = '<?xml version="1.0"?>\n<robot name="bicycle"><link name="base_link"/></robot>\n'
TOPICS = (('/bicycle/joint_states', 'sensor_msgs/msg/JointState'),
          ('/bicycle/robot_description', 'std_msgs/msg/String'),
          ('/bicycle/fallen', 'std_msgs/msg/Bool'))
CHANNELS = [(topic, msgtype, message_definition(msgtype)) for topic, msgtype in TOPICS]
LATCHED = ('/bicycle/robot_description', '/bicycle/fallen')
COMMANDS = ('/bicycle/steer_torque', '/bicycle/roll_torque')
PARAMETERS = {'robot_description': URDF, 'rate_hz': 1000.0, 'frame_prefix': '', 'seed': 3,
              'paused': False}


def joint_state(t):
    # Serialise once per payload: rclpy leaves the CDR padding bytes uninitialised, so two
    # serialisations of one message may differ.
    return serialize_message(JointState(name=['steer_joint'], position=[0.1 * t],
                                        velocity=[0.5], effort=[-0.25]))


def float64(value):
    return serialize_message(Float64(data=value))


class Client:
    """A Foxglove WebSocket client: decoded messages, waited for by predicate."""

    def __init__(self, port, subprotocols=(SUBPROTOCOL,)):
        self._stack = contextlib.ExitStack()
        self.ws = self._stack.enter_context(connect(
            f'ws://127.0.0.1:{port}', subprotocols=list(subprotocols), max_size=None,
            open_timeout=TIMEOUT))
        self.backlog = []
        self.channels = {}

    def close(self):
        self._stack.close()

    def send(self, **msg):
        self.ws.send(json.dumps(msg))

    def publish(self, channel_id, payload):
        self.ws.send(b'\x01' + struct.pack('<I', channel_id) + payload)

    @staticmethod
    def decode(raw):
        if isinstance(raw, str):
            return json.loads(raw)
        if raw[0] == 0x01:
            sub_id, log_time = struct.unpack_from('<IQ', raw, 1)
            return ('data', sub_id, log_time, bytes(raw[13:]))
        if raw[0] == 0x02:
            return ('time', struct.unpack_from('<Q', raw, 1)[0])
        return ('binary', raw[0], bytes(raw[1:]))

    def next(self, predicate, what='a message', timeout=TIMEOUT):
        """The first message (backlog, then the socket) that satisfies ``predicate``."""
        for i, msg in enumerate(self.backlog):
            if predicate(msg):
                return self.backlog.pop(i)
        deadline = time.monotonic() + timeout
        while True:
            remaining = deadline - time.monotonic()
            try:
                if remaining <= 0:
                    raise TimeoutError
                msg = self.decode(self.ws.recv(timeout=remaining))
            except TimeoutError:
                raise AssertionError(f'timed out after {timeout} s waiting for {what}; '
                                     f'got {self.backlog!r}') from None
            if predicate(msg):
                return msg
            self.backlog.append(msg)

    def op(self, name, **fields):
        def match(msg):
            return (isinstance(msg, dict) and msg.get('op') == name
                    and all(msg.get(k) == v for k, v in fields.items()))
        return self.next(match, what=f'{name} {fields}')

    def data(self, sub_id):
        return self.next(lambda m: isinstance(m, tuple) and m[0] == 'data' and m[1] == sub_id,
                         what=f'data of subscription {sub_id}')

    def advertised(self, topics):
        """{topic: channel} once every topic in ``topics`` has been advertised."""
        while not set(topics) <= set(self.channels):
            msg = self.op('advertise')
            self.channels.update((c['topic'], c) for c in msg['channels'])
        return self.channels

    def subscribe(self, *topics, first_id=0):
        """Subscribe to topics (ids first_id, first_id + 1, ...); return {topic: id}."""
        channels = self.advertised(topics)
        ids = {topic: first_id + i for i, topic in enumerate(topics)}
        self.send(op='subscribe', subscriptions=[
            {'id': ids[topic], 'channelId': channels[topic]['id']} for topic in topics])
        return ids


@pytest.fixture
def served():
    """A view of the three topics, its commands and warnings, and a client factory."""
    commands, warnings, clients = [], [], []
    view = FoxgloveView(0, CHANNELS, on_command=lambda topic, value: commands.append(
        (topic, value)), parameters=PARAMETERS, command_topics=COMMANDS, latched=LATCHED,
        on_warning=warnings.append)

    def client(**kwargs):
        clients.append(Client(view.port, **kwargs))
        return clients[-1]
    yield view, client, commands, warnings
    for c in clients:
        c.close()
    view.close()


def test_handshake_names_the_subprotocol_and_the_capabilities(served):
    view, client, _, _ = served
    c = client()
    assert c.ws.subprotocol == SUBPROTOCOL
    info = c.op('serverInfo')
    assert info['name'] == 'bicycle_sim'
    assert {'clientPublish', 'parameters', 'time'} <= set(info['capabilities'])
    assert info['supportedEncodings'] == ['cdr']
    assert view.port > 0


def test_the_old_subprotocol_name_alone_is_refused(served):
    # The SDK speaks foxglove.websocket.v1 under the name foxglove.sdk.v1 only: a client that
    # offers just the old name (an old Foxglove Studio) is refused in the handshake.
    _, client, _, _ = served
    with pytest.raises(InvalidStatus, match='400'):
        client(subprotocols=('foxglove.websocket.v1',))


def test_the_advertised_channels_are_the_given_ones(served):
    _, client, _, _ = served
    channels = client().advertised([topic for topic, _, _ in CHANNELS])
    assert set(channels) == {topic for topic, _, _ in CHANNELS}
    for topic, msgtype, text in CHANNELS:
        channel = channels[topic]
        assert (channel['encoding'], channel['schemaName'], channel['schemaEncoding']) == (
            'cdr', msgtype, 'ros2msg')
        assert channel['schema'].encode() == text.encode()
    assert len({c['id'] for c in channels.values()}) == len(CHANNELS)


def test_a_subscriber_receives_the_published_payload_and_log_time(served):
    view, client, _, _ = served
    c = client()
    ids = c.subscribe('/bicycle/joint_states', first_id=7)
    wait_until(lambda: view.subscribed('/bicycle/joint_states'), TIMEOUT, 'the subscription')
    payload = joint_state(1)
    view.publish('/bicycle/joint_states', payload, 1_234_567_891)
    assert c.data(ids['/bicycle/joint_states']) == ('data', 7, 1_234_567_891, payload)
    # The simulation clock is the server's time (Time capability).
    c.next(lambda m: m == ('time', 1_234_567_891), what='the server time')


def test_a_late_subscriber_gets_the_last_latched_payload_only(served):
    view, client, _, _ = served
    description = serialize_message(String(data=URDF))
    not_fallen = serialize_message(Bool(data=False))
    view.publish('/bicycle/robot_description', description, 5)
    view.publish('/bicycle/fallen', serialize_message(Bool(data=True)), 10)
    view.publish('/bicycle/fallen', not_fallen, 20)
    view.publish('/bicycle/joint_states', joint_state(1), 20)     # not latched
    c = client()
    ids = c.subscribe('/bicycle/joint_states', '/bicycle/robot_description', '/bicycle/fallen')
    assert c.data(ids['/bicycle/robot_description'])[2:] == (5, description)
    assert c.data(ids['/bicycle/fallen'])[2:] == (20, not_fallen)
    # No stale copy of the non-latched topic: its first message is the next one published.
    payload = joint_state(2)
    view.publish('/bicycle/joint_states', payload, 30)
    assert c.data(ids['/bicycle/joint_states'])[2:] == (30, payload)


def test_get_parameters_serves_the_robot_description(served):
    _, client, _, _ = served
    c = client()
    c.send(op='getParameters', parameterNames=['robot_description'], id='q1')
    reply = c.op('parameterValues', id='q1')
    assert reply['parameters'] == [{'name': 'robot_description', 'value': URDF}]
    c.send(op='getParameters', parameterNames=[], id='all')
    values = {p['name']: p for p in c.op('parameterValues', id='all')['parameters']}
    assert {name: values[name]['value'] for name in PARAMETERS} == PARAMETERS
    assert values['rate_hz']['type'] == 'float64'


def test_set_parameters_is_refused_with_a_warning(served):
    _, client, _, warnings = served
    c = client()
    c.send(op='setParameters', parameters=[{'name': 'rate_hz', 'value': 5}], id='s1')
    reply = c.op('parameterValues', id='s1')
    assert reply['parameters'] == [{'name': 'rate_hz', 'value': 1000.0, 'type': 'float64'}]
    status = c.op('status', level=1)
    assert 'read-only' in status['message'] and 'rate_hz' in status['message']
    assert any('read-only' in w and 'rate_hz' in w for w in warnings)
    c.send(op='setParameters', parameters=[{'name': 'rate_hz', 'value': 6}], id='s2')
    c.op('parameterValues', id='s2')
    assert sum('read-only' in w for w in warnings) == 2     # every refusal is told


def test_changed_parameters_reach_their_subscribers(served):
    view, client, _, _ = served
    c = client()
    c.send(op='subscribeParameterUpdates', parameterNames=['rate_hz'])
    c.send(op='getParameters', parameterNames=['rate_hz'], id='sync')  # handled in order
    c.op('parameterValues', id='sync')
    view.set_parameters({'rate_hz': 500.0})
    update = c.op('parameterValues', parameters=[{'name': 'rate_hz', 'value': 500.0,
                                                  'type': 'float64'}])
    assert 'id' not in update


def advertise(c, channel_id, topic, encoding='cdr', schema_name='std_msgs/msg/Float64'):
    c.send(op='advertise', channels=[{'id': channel_id, 'topic': topic, 'encoding': encoding,
                                      'schemaName': schema_name,
                                      'schema': message_definition('std_msgs/msg/Float64')}])


def test_a_client_published_float64_reaches_on_command(served):
    _, client, commands, warnings = served
    c = client()
    advertise(c, 1, '/bicycle/steer_torque')
    advertise(c, 2, '/bicycle/roll_torque')
    c.publish(1, float64(0.123456789012345))
    c.publish(2, float64(-2.5e-3))
    wait_until(lambda: len(commands) == 2, TIMEOUT, 'two commands')
    assert commands == [('/bicycle/steer_torque', 0.123456789012345),
                        ('/bicycle/roll_torque', -2.5e-3)]
    assert warnings == []


def test_bad_client_messages_are_dropped_with_a_warning(served):
    _, client, commands, warnings = served
    c = client()
    advertise(c, 1, '/bicycle/other_torque')
    advertise(c, 2, '/bicycle/steer_torque')
    advertise(c, 3, '/bicycle/roll_torque', encoding='json')
    advertise(c, 4, '/bicycle/roll_torque', schema_name='std_msgs/msg/Float32')
    c.publish(1, float64(1.0))                  # not a command topic
    c.publish(2, float64(2.0)[:3])              # 3 bytes
    c.publish(2, float64(math.nan))             # not finite
    c.publish(3, b'{"data": 3.0}')              # wrong encoding
    c.publish(4, float64(4.0))                  # wrong schema
    c.publish(9, float64(5.0))                  # never advertised: the SDK drops it
    c.publish(2, float64(6.0))                  # the one good message, after the bad ones
    wait_until(lambda: commands, TIMEOUT, 'the good command')
    assert commands == [('/bicycle/steer_torque', 6.0)]
    expected = ['/bicycle/other_torque', 'not a command topic', '3 bytes', 'non-finite value nan',
                'encoding is not cdr', 'schema is not std_msgs/msg/Float64']
    for text in expected:
        assert any(text in w for w in warnings), (text, warnings)
    assert len(warnings) == len(expected) - 1
    assert all('\n' not in w for w in warnings)
    assert 'dropped' in c.op('status', level=1)['message']
    # A repeated fault of one kind on one channel warns again on the 10th, 100th, ... time.
    for _ in range(9):
        c.publish(2, float64(math.inf))
    c.publish(2, float64(7.0))
    wait_until(lambda: len(commands) == 2, TIMEOUT, 'the second good command')
    assert commands[1] == ('/bicycle/steer_torque', 7.0)
    assert len(warnings) == len(expected)
    assert warnings[-1].endswith('non-finite value inf (10 times)')


def test_an_on_command_that_raises_does_not_stop_the_commands():
    warnings, seen = [], []

    def on_command(topic, value):
        seen.append(value)
        if value < 0:
            raise RuntimeError('negative')
    with FoxgloveView(0, CHANNELS, on_command=on_command, command_topics=COMMANDS,
                      on_warning=warnings.append) as view:
        c = Client(view.port)
        advertise(c, 1, '/bicycle/steer_torque')
        c.publish(1, float64(-1.0))
        c.publish(1, float64(1.0))
        wait_until(lambda: seen == [-1.0, 1.0], TIMEOUT, 'both commands')
        wait_until(lambda: warnings, TIMEOUT, 'the warning')
        assert 'RuntimeError: negative' in warnings[0]
        c.close()


def test_two_clients_at_once(served):
    view, client, _, _ = served
    a, b = client(), client()
    ids_a = a.subscribe('/bicycle/joint_states', first_id=1)
    ids_b = b.subscribe('/bicycle/joint_states', first_id=2)
    wait_until(lambda: view.clients() == 2, TIMEOUT, 'two clients')
    payload = joint_state(3)
    view.publish('/bicycle/joint_states', payload, 42)
    assert a.data(ids_a['/bicycle/joint_states'])[2:] == (42, payload)
    assert b.data(ids_b['/bicycle/joint_states'])[2:] == (42, payload)
    a.close()
    wait_until(lambda: view.clients() == 1, TIMEOUT, 'one client left')
    payload = joint_state(4)
    view.publish('/bicycle/joint_states', payload, 43)
    assert b.data(ids_b['/bicycle/joint_states'])[2:] == (43, payload)


def test_close_frees_the_port_and_is_idempotent():
    view = FoxgloveView(0, CHANNELS)
    port = view.port
    c = Client(port)
    c.op('serverInfo')
    assert wait_until(lambda: view.clients() == 1, TIMEOUT, 'the client')
    view.close()
    view.close()
    assert view.clients() == 0
    view.publish('/bicycle/joint_states', joint_state(1), 1)    # a no-op once closed
    with pytest.raises(ConnectionClosed):
        c.next(lambda m: False, what='the end of the connection')
    with FoxgloveView(port, CHANNELS) as again:
        assert again.port == port
        again_client = Client(port)
        again_client.op('serverInfo')
        again_client.close()


@pytest.mark.parametrize('port', [-1, 65536, '8765', 1.5, True])
def test_a_port_out_of_range_is_a_value_error(port):
    with pytest.raises(ValueError, match=f'port {port!r} '):
        FoxgloveView(port, CHANNELS)


def test_a_port_in_use_is_a_value_error(served):
    view, _, _, _ = served
    with pytest.raises(ValueError, match=f':{view.port}: .*in use') as err:
        FoxgloveView(view.port, CHANNELS)
    assert '\n' not in str(err.value)


def test_a_repeated_or_unknown_topic_is_refused():
    with pytest.raises(ValueError, match='given twice'):
        FoxgloveView(0, CHANNELS + CHANNELS[:1])
    with pytest.raises(ValueError, match='latched topics not served: /nope'):
        FoxgloveView(0, CHANNELS, latched=('/nope',))
    with FoxgloveView(0, CHANNELS) as view, pytest.raises(KeyError, match='/nope'):
        view.publish('/nope', b'', 0)


def test_decode_float64_reads_little_and_big_endian_cdr():
    assert decode_float64(float64(-0.75)) == -0.75
    assert decode_float64(b'\x00\x00\x00\x00' + struct.pack('>d', 3.5)) == 3.5
    for bad, reason in [(float64(1.0) + b'\x00' * 4, '16 bytes'),
                        (b'\x01\x01\x00\x00' + bytes(8), 'encapsulation'),
                        (float64(-math.inf), 'non-finite')]:
        with pytest.raises(ValueError, match=reason):
            decode_float64(bad)


def test_the_module_imports_no_ros():
    code = ('import sys\n'
            'for name in ("rclpy", "std_msgs", "sensor_msgs", "rosidl_runtime_py"):\n'
            '    sys.modules[name] = None\n'
            'import bicycle_sim.ros.foxglove as f\n'
            'assert f.decode_float64(bytes([0, 1, 0, 0]) + bytes(8)) == 0.0\n'
            'print(sorted(m for m, module in sys.modules.items()\n'
            '             if module is not None and m.startswith(("rclpy", "rosidl"))))\n')
    res = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         cwd=REPO, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == '[]'
