"""Two bicycles on one ROS graph: two nodes in two namespaces with two frame prefixes.

Their topics and services stay in their namespaces, their TF trees stay apart (one global
/tf and /tf_static, as tf2 expects, with prefixed frames), their diagnostics too (one global
/diagnostics, as aggregators expect, with statuses named after each node's full name), a
command or a pause reaches one bicycle only, and each tree's ``odom -> base_link`` equals its
own ``pose`` exactly.
"""

import time

from conftest import call_idempotent, NodeProcess, RosContext, stamp, wait_until
import pytest

pytest.importorskip('tf2_msgs.msg', reason='tf2_msgs is not installed (make setup builds it)')

BIKES = {'/a': ('a/', 0.0), '/b': ('b/', 5.0)}   # namespace: (frame_prefix, initial_y)


class Listener(RosContext):
    """Subscribes to /tf, /tf_static and each namespace's pose and robot_description."""

    def __init__(self):
        super().__init__('two_bicycles')
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PoseStamped
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64, String
        from std_srvs.srv import SetBool
        from tf2_msgs.msg import TFMessage

        latched = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.got = {'/tf': [], '/tf_static': [], '/diagnostics': []}
        self.node.create_subscription(DiagnosticArray, '/diagnostics',
                                      self.got['/diagnostics'].append, 100)
        self.node.create_subscription(TFMessage, '/tf', self.got['/tf'].append, 1000)
        self.node.create_subscription(TFMessage, '/tf_static', self.got['/tf_static'].append,
                                      latched)
        self.steer, self.pause = {}, {}
        for ns in BIKES:
            for topic, kind, qos in (('pose', PoseStamped, 1000), ('state', JointState, 1000),
                                     ('robot_description', String, latched)):
                name = f'{ns}/{topic}'
                self.got[name] = []
                self.node.create_subscription(kind, name, self.got[name].append, qos)
            self.steer[ns] = self.node.create_publisher(Float64, f'{ns}/steer_torque', 10)
            self.pause[ns] = self.node.create_client(SetBool, f'{ns}/pause')

    def status(self, ns, after=0):
        """The latest diagnostic status of the bicycle in ``ns`` among the messages received
        from index ``after`` on (None if none)."""
        for msg in reversed(list(self.got['/diagnostics'])[after:]):
            for status in msg.status:
                if status.name == f'{ns}/bicycle_sim: simulation loop':
                    return status
        return None

    def call_pause(self, ns, on):
        from std_srvs.srv import SetBool
        assert call_idempotent(self.pause[ns], SetBool.Request(data=on)).success


@pytest.fixture(scope='module')
def bikes(tmp_path_factory):
    logs = tmp_path_factory.mktemp('two_bicycles')
    nodes = [NodeProcess(logs / f'{ns[1:]}.log', ('frame_prefix', prefix),
                         ('initial_y', y), ('initial_roll_rate', 0.0),
                         ('command_timeout', 0.0), ros_args=('-r', f'__ns:={ns}'))
             for ns, (prefix, y) in BIKES.items()]
    listener = Listener()
    try:
        wait_until(lambda: all(listener.got[f'{ns}/pose'] and
                               listener.got[f'{ns}/robot_description'] for ns in BIKES)
                   and len(listener.got['/tf_static']) >= 2, 60.0, 'both bicycles')
        for ns in BIKES:
            assert listener.pause[ns].wait_for_service(timeout_sec=30.0)
            wait_until(lambda ns=ns: listener.steer[ns].get_subscription_count() > 0, 30.0,
                       f'{ns}/steer_torque subscribed')
        yield listener, nodes
    finally:
        listener.close()
        for node in nodes:
            node.stop()


def test_topics_and_services_stay_in_their_namespaces(bikes):
    listener, _ = bikes
    topics = dict(listener.node.get_topic_names_and_types())
    services = dict(listener.node.get_service_names_and_types())
    for ns in BIKES:
        for name in ('pose', 'odom', 'joint_states', 'state', 'markers', 'robot_description',
                     'fallen', 'events', 'steer_torque'):
            assert f'{ns}/{name}' in topics, name
        for name in ('reset', 'pause'):
            assert f'{ns}/{name}' in services
    assert '/pose' not in topics and '/reset' not in services
    assert topics['/tf'] == topics['/tf_static'] == ['tf2_msgs/msg/TFMessage']


def test_the_tf_trees_do_not_mix(bikes):
    listener, _ = bikes
    for name in ('/tf', '/tf_static'):
        for msg in list(listener.got[name]):
            frames = {f for tr in msg.transforms for f in (tr.header.frame_id,
                                                           tr.child_frame_id)}
            prefixes = {f.split('/', 1)[0] for f in frames}
            assert len(prefixes) == 1 and prefixes <= {'a', 'b'}, frames   # one tree each
    statics = {msg.transforms[0].header.frame_id.split('/')[0]
               for msg in listener.got['/tf_static']}
    assert statics == {'a', 'b'}   # both latched trees reach a late subscriber
    descriptions = [listener.got[f'{ns}/robot_description'][0].data for ns in BIKES]
    assert descriptions[0] == descriptions[1] and '<robot name="bicycle"' in descriptions[0]


def test_each_odom_to_base_link_equals_its_own_pose(bikes):
    listener, _ = bikes
    wait_until(lambda: all(len(listener.got[f'{ns}/pose']) > 20 for ns in BIKES), 30.0,
               'poses')
    for ns, (prefix, y0) in BIKES.items():
        poses = {stamp(p): p.pose for p in list(listener.got[f'{ns}/pose'])}
        matched = 0
        for msg in list(listener.got['/tf']):
            first = msg.transforms[0]
            if first.child_frame_id != prefix + 'base_link':
                continue
            assert first.header.frame_id == prefix + 'odom'
            pose = poses.get(stamp(first))
            if pose is None:
                continue
            t, r = first.transform.translation, first.transform.rotation
            p, o = pose.position, pose.orientation
            assert (t.x, t.y, t.z, r.x, r.y, r.z, r.w) == (p.x, p.y, p.z, o.x, o.y, o.z, o.w)
            assert t.y == pytest.approx(y0, abs=1e-6)   # straight ahead from its initial y
            matched += 1
        assert matched > 10, ns


def test_a_command_and_a_pause_reach_one_bicycle_only(bikes):
    listener, _ = bikes
    listener.call_pause('/a', True)
    try:
        t0 = time.monotonic()
        listener.steer['/b'].publish(_float(1.5))
        wait_until(lambda: any(s.effort[6] == 1.5 for s in listener.got['/b/state'][-5:]),
                   10.0, 'the steer torque on b')
        assert all(s.effort[6] == 0.0 for s in listener.got['/a/state'][-50:])
        frozen = stamp(listener.got['/a/pose'][-1])
        running = stamp(listener.got['/b/pose'][-1])
        wait_until(lambda: time.monotonic() > t0 + 0.5, 5.0, 'half a second')
        assert stamp(listener.got['/a/pose'][-1]) == frozen       # a stands still
        assert stamp(listener.got['/b/pose'][-1]) > running + 0.2   # b runs on
    finally:
        listener.steer['/b'].publish(_float(0.0))
        listener.call_pause('/a', False)


def test_the_diagnostics_of_the_two_bicycles_stay_apart(bikes):
    listener, _ = bikes
    statuses = wait_until(lambda: (lambda s: s if all(s) else None)(
        [listener.status(ns) for ns in BIKES]), 10.0, 'the diagnostics of both bicycles')
    for ns, status in zip(BIKES, statuses):
        assert status.hardware_id == f'{ns}/bicycle_sim'
    names = {s.name for msg in list(listener.got['/diagnostics']) for s in msg.status}
    assert names == {f'{ns}/bicycle_sim: simulation loop' for ns in BIKES}

    def state(ns, after):
        status = listener.status(ns, after)
        return status and {kv.key: kv.value for kv in status.values}['state']
    listener.call_pause('/a', True)
    try:
        after = len(listener.got['/diagnostics'])
        wait_until(lambda: (state('/a', after), state('/b', after)) == ('paused', 'running'),
                   10.0, 'a paused and b running in their own statuses')
    finally:
        listener.call_pause('/a', False)


def _float(value):
    from std_msgs.msg import Float64
    return Float64(data=value)
