"""The node's live Foxglove view (``foxglove_port``), at the protocol level on loopback.

A WebSocket client speaking the Foxglove protocol connects to a running node: the node's
topics are advertised with the recorder's ros2msg schemas, subscribed messages decode (rclpy's
CDR) to the node's state, the robot description is served as a latched topic and a parameter,
the server time is the simulation clock, and a torque the client publishes takes effect with
the guards of the ROS topic (clamped to max_steer_torque).
"""

import socket

from conftest import NodeProcess, wait_until
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, String
from test_foxglove_view import Client

from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.interface.robot import RobotModel
from bicycle_sim.recording.definitions import message_definition

pytest.importorskip('tf2_msgs.msg', reason='tf2_msgs is not installed (make setup builds it)')

NS = '/fox'
TIMEOUT = 60.0


def _free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


@pytest.fixture(scope='module')
def live(tmp_path_factory):
    port = _free_port()
    node = NodeProcess(tmp_path_factory.mktemp('foxglove') / 'node.log',
                       ('foxglove_port', port), ('initial_roll_rate', 0.0),
                       ('command_timeout', 0.0), ('max_steer_torque', 2.0),
                       ros_args=('-r', f'__ns:={NS}'))
    clients = []

    def connect():
        try:
            clients.append(Client(port))
            return True
        except OSError:
            assert node.proc.poll() is None, node.log()
            return False
    try:
        wait_until(connect, TIMEOUT, 'the Foxglove server of the node', interval=0.2)
        yield clients, port
    finally:
        for client in clients:
            client.close()
        code, _ = node.stop()
        assert code == 0, node.log()


def test_the_node_advertises_its_topics_with_the_recorded_schemas(live):
    client = live[0][0]
    info = client.op('serverInfo')
    assert {'clientPublish', 'parameters', 'time'} <= set(info['capabilities'])
    expected = {f'{NS}/{t}': ty for t, ty in (
        ('joint_states', 'sensor_msgs/msg/JointState'), ('state', 'sensor_msgs/msg/JointState'),
        ('pose', 'geometry_msgs/msg/PoseStamped'), ('odom', 'nav_msgs/msg/Odometry'),
        ('markers', 'visualization_msgs/msg/MarkerArray'), ('fallen', 'std_msgs/msg/Bool'),
        ('events', 'std_msgs/msg/String'), ('robot_description', 'std_msgs/msg/String'))}
    expected.update({'/tf': 'tf2_msgs/msg/TFMessage', '/tf_static': 'tf2_msgs/msg/TFMessage',
                     '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray'})
    channels = client.advertised(expected)
    for topic, msgtype in expected.items():
        channel = channels[topic]
        assert (channel['schemaName'], channel['encoding'], channel['schemaEncoding']) == (
            msgtype, 'cdr', 'ros2msg')
        assert channel['schema'] == message_definition(msgtype)


def test_messages_decode_and_the_description_is_latched(live):
    clients, port = live
    clients.append(Client(port))   # a client of its own: it subscribes late
    client = clients[-1]
    ids = client.subscribe(f'{NS}/state', f'{NS}/robot_description', first_id=10)
    urdf = RobotModel.of(Simulator(), steer_effort=2.0).urdf()   # its max_steer_torque
    _, _, _, payload = client.data(ids[f'{NS}/robot_description'])
    assert deserialize_message(payload, String).data == urdf
    _, _, log_time, payload = client.data(ids[f'{NS}/state'])
    state = deserialize_message(payload, JointState)
    assert list(state.name)[:3] == ['x', 'y', 'yaw']
    t = state.header.stamp
    assert log_time == t.sec * 1_000_000_000 + t.nanosec   # log time = simulation clock
    client.send(op='getParameters', parameterNames=['robot_description'], id='d')
    assert client.op('parameterValues', id='d')['parameters'][0]['value'] == urdf


def test_a_torque_published_by_the_app_takes_effect_clamped(live):
    clients, port = live
    clients.append(Client(port))
    client = clients[-1]
    ids = client.subscribe(f'{NS}/state', first_id=20)
    client.send(op='advertise', channels=[{
        'id': 1, 'topic': f'{NS}/steer_torque', 'encoding': 'cdr',
        'schemaName': 'std_msgs/msg/Float64', 'schemaEncoding': 'ros2msg',
        'schema': message_definition('std_msgs/msg/Float64')}])
    client.publish(1, serialize_message(Float64(data=5.0)))   # beyond max_steer_torque 2

    def steered():
        _, _, _, payload = client.data(ids[f'{NS}/state'])
        return deserialize_message(payload, JointState).effort[6] == 2.0
    wait_until(steered, TIMEOUT, 'the clamped steer torque in the state', interval=0.0)
    client.publish(1, serialize_message(Float64(data=0.0)))
