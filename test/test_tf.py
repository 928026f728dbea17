"""/tf, /tf_static and robot_description as the node and the headless run build them.

References: the Simulator's own body poses (``body_poses()``, ``points()``: the generated
kinematics) converted to REP-103; the tf chain composed here from the published transforms
only.  Tolerances: 1e-12 m and 1e-12 for rotation entries (rounding of a few products of
numbers of order 1); ``odom -> base_link`` equals ``pose`` exactly (the same numbers).
"""

import math

import numpy as np
import pytest

pytest.importorskip('tf2_msgs.msg', reason='tf2_msgs is not installed (make setup builds it)')

from rclpy.serialization import deserialize_message  # noqa: E402

from bicycle_sim.dynamics.simulator import Simulator  # noqa: E402
from bicycle_sim.interface import conventions as rc, topics  # noqa: E402
from bicycle_sim.interface.robot import RobotModel  # noqa: E402
from bicycle_sim.recording import read_mcap  # noqa: E402
from bicycle_sim.ros.headless import simulate_to_mcap  # noqa: E402
from bicycle_sim.ros.messages import BicycleMessages, message_class, Snapshot  # noqa: E402

TOL = 1e-12
PREFIX = 'bike1/'


def published(messages, snap):
    """The state messages as the node publishes them: update()'s bytes, deserialised."""
    return {topic: deserialize_message(data, message_class(topics.topic(topic).type))
            for topic, data in messages.update(snap).items()}


@pytest.fixture(scope='module')
def moving():
    """A general state (rolled, steered, yawed, pitched off nominal) and its messages."""
    sim = Simulator()
    messages = BicycleMessages(sim, 'odom', 'base_link', PREFIX)
    pitch0 = float(sim.q[4])
    sim.reset(speed=4.6, roll=0.1, steer=-0.15, roll_rate=0.4, steer_rate=0.3, yaw=0.7,
              x=1.5, y=-2.0)
    sim.step(300)
    assert abs(sim.q[4] - pitch0) > 1e-3 and abs(sim.q[6]) > 0.05   # pitched, steered
    return sim, pitch0, published(messages, Snapshot(sim, 123_456_789)), messages


def _matrix(transform):
    t, r = transform.transform.translation, transform.transform.rotation
    T = np.eye(4)
    T[:3, :3] = rc.rotation_from_quaternion([r.x, r.y, r.z, r.w])
    T[:3, 3] = [t.x, t.y, t.z]
    return T


def _tree(*messages):
    """{child: (parent, 4x4)} of the transforms of TFMessages."""
    return {tr.child_frame_id: (tr.header.frame_id, _matrix(tr))
            for msg in messages for tr in msg.transforms}


def _in_odom(tree, frame, root=PREFIX + 'odom'):
    T = np.eye(4)
    while frame != root:
        parent, local = tree[frame]
        T = local @ T
        frame = parent
    return T


def test_odom_to_base_link_equals_pose(moving):
    _, _, out, _ = moving
    first = out['/tf'].transforms[0]
    assert (first.header.frame_id, first.child_frame_id) == (PREFIX + 'odom',
                                                             PREFIX + 'base_link')
    p, o = out['pose'].pose.position, out['pose'].pose.orientation
    t, r = first.transform.translation, first.transform.rotation
    assert (t.x, t.y, t.z, r.x, r.y, r.z, r.w) == (p.x, p.y, p.z, o.x, o.y, o.z, o.w)
    assert first.header.stamp == out['pose'].header.stamp
    assert (first.header.stamp.sec, first.header.stamp.nanosec) == (0, 123_456_789)
    assert out['odom'].pose.pose == out['pose'].pose


def test_the_tf_chain_puts_every_link_where_the_simulator_has_its_body(moving):
    sim, pitch0, out, messages = moving
    tree = _tree(out['/tf'], messages.static(0)['/tf_static'])
    bodies, points = sim.body_poses(), sim.points()
    expected = {   # frame: (origin, rotation) from the Simulator, REP-103
        'base_link': (points['rear_wheel_centre'],
                      rc.base_rotation(bodies['rear_frame'][1], pitch0)),
        'rear_wheel': (points['rear_wheel_centre'], rc.rotation_to_ros(bodies['rear_wheel'][1])),
        'front_frame': (points['steer_axis_point'],
                        rc.rotation_to_ros(bodies['front_frame'][1])),
        'front_wheel': (points['front_wheel_centre'],
                        rc.rotation_to_ros(bodies['front_wheel'][1])),
        'rear_frame_mass_centre': (bodies['rear_frame'][0], None),
        'front_frame_mass_centre': (bodies['front_frame'][0], None),
    }
    for frame, (origin, rotation) in expected.items():
        T = _in_odom(tree, PREFIX + frame)
        assert np.max(np.abs(T[:3, 3] - rc.position_to_ros(origin))) < TOL, frame
        if rotation is not None:
            assert np.max(np.abs(T[:3, :3] - rotation)) < TOL, frame
    # The base_link origin is the rear axle: rr above the rear contact point along the lean.
    lean_up = rc.position_to_ros(points['rear_wheel_centre'] - points['rear_contact'])
    assert np.linalg.norm(lean_up) == pytest.approx(sim.parameters['rr'], abs=TOL)
    assert lean_up[2] == pytest.approx(sim.parameters['rr'] * math.cos(sim.q[3]), abs=TOL)


def test_every_frame_carries_the_prefix(moving):
    _, _, out, messages = moving
    frames = [f for msg in (out['/tf'], messages.static(0)['/tf_static'])
              for tr in msg.transforms for f in (tr.header.frame_id, tr.child_frame_id)]
    frames += [out['pose'].header.frame_id, out['odom'].header.frame_id,
               out['odom'].child_frame_id] + [m.header.frame_id for m in out['markers'].markers]
    assert frames and all(f.startswith(PREFIX) for f in frames)
    assert out['odom'].child_frame_id == PREFIX + 'base_link'
    # The URDF keeps plain link names (robot_state_publisher applies frame_prefix itself).
    assert '<link name="base_link"' in messages.robot_description.data
    assert PREFIX not in messages.robot_description.data


def test_static_transforms_and_description_are_stamped_and_fixed(moving):
    sim, _, _, messages = moving
    static = messages.static(5_000_000_000)
    assert list(static) == ['robot_description', '/tf_static']
    assert all((tr.header.stamp.sec, tr.header.stamp.nanosec) == (5, 0)
               for tr in static['/tf_static'].transforms)
    assert {tr.child_frame_id for tr in static['/tf_static'].transforms} == {
        PREFIX + 'rear_frame_mass_centre', PREFIX + 'front_frame_mass_centre'}
    assert static['robot_description'].data == RobotModel.of(Simulator()).urdf()


def test_base_frame_id_renames_the_root_link():
    sim = Simulator()
    messages = BicycleMessages(sim, 'world', 'rear_frame')
    out = published(messages, Snapshot(sim, 0))
    frames = {(tr.header.frame_id, tr.child_frame_id) for tr in out['/tf'].transforms}
    assert ('world', 'rear_frame') in frames and ('rear_frame', 'rear_wheel') in frames
    assert '<link name="rear_frame"' in messages.robot_description.data
    assert 'base_link' not in messages.robot_description.data


def test_a_headless_recording_carries_tf_static_and_the_description(tmp_path):
    path = tmp_path / 'run.mcap'
    simulate_to_mcap(path, 0.2, progress=False)
    contents = read_mcap(path)
    assert contents.topics['/tf'] == contents.topics['/tf_static'] == 'tf2_msgs/msg/TFMessage'
    assert contents.topics['/robot_description'] == 'std_msgs/msg/String'
    by_topic = {}
    for m in contents.messages:
        by_topic.setdefault(m.topic, []).append(m)
    assert len(by_topic['/tf']) == len(by_topic['/pose']) == 21   # 0 .. 0.2 s at 100 Hz
    assert len(by_topic['/tf_static']) == len(by_topic['/robot_description']) == 1
    assert by_topic['/tf_static'][0].log_time == 0
    for tf, pose in zip(by_topic['/tf'], by_topic['/pose']):
        t = tf.message.transforms[0].transform.translation
        assert (t.x, t.y, t.z) == (pose.message.pose.position.x, pose.message.pose.position.y,
                                   pose.message.pose.position.z)
    assert 'transient_local' in contents.qos['/tf_static']
