"""The ROS messages of the simulator, built from a :class:`bicycle_sim.Simulator` snapshot.

Shared by the node (which publishes them) and ``bicycle_sim simulate --output`` (which records
them without a ROS graph), so both produce the same topics and contents.  Needs the ROS message
packages, not an rclpy node.  Frame conversions come from
:mod:`bicycle_sim.interface.conventions`, the links, joints and URDF from
:mod:`bicycle_sim.interface.robot`, topic names, types and QoS from
:mod:`bicycle_sim.interface.topics`.  Every frame id carries the ``frame_prefix``.
"""

import importlib

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped, TransformStamped
from nav_msgs.msg import Odometry
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from bicycle_sim.dynamics.simulator import body_poses_of, points_of
from bicycle_sim.errors import RecordingError
from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface.robot import RobotModel
from bicycle_sim.interface.state_values import StateValues
from bicycle_sim.interface.topics import EXACT_VARIANCE, STATE_TOPICS, STATIC_TOPICS
from bicycle_sim.loop.clock import stamp_from_ns
from bicycle_sim.ros.cdr import CdrTemplate


def stamp(clock_ns):
    """builtin_interfaces/Time of a clock in integer nanoseconds."""
    sec, nanosec = stamp_from_ns(clock_ns)
    return Time(sec=sec, nanosec=nanosec)


def message_class(msgtype):
    """The Python class of a ROS message type name ('pkg/msg/Type')."""
    try:
        pkg, kind, name = msgtype.split('/')
        return getattr(importlib.import_module(f'{pkg}.{kind}'), name)
    except (ValueError, ImportError, AttributeError):
        raise RecordingError(f'message type {msgtype} is not installed') from None


def qos_profile(qos):
    """The rclpy QoSProfile of a :class:`bicycle_sim.interface.topics.Qos`."""
    return QoSProfile(depth=qos.depth,
                      reliability=ReliabilityPolicy[qos.reliability.upper()],
                      durability=DurabilityPolicy[qos.durability.upper()],
                      history=HistoryPolicy[qos.history.upper()])


def diagnostic_array(name, hardware_id, values, clock_ns, recording_error=None):
    """The /diagnostics message of the loop statistics ``values`` (key -> value).

    Level ERROR when the integration diverged or the recording failed, WARN when fallen.
    """
    status = DiagnosticStatus(name=name, hardware_id=hardware_id)
    level, message = {'diverged': (DiagnosticStatus.ERROR, 'integration failed'),
                      'fallen': (DiagnosticStatus.WARN, 'fallen')}.get(
        values['state'], (DiagnosticStatus.OK, values['state']))
    if recording_error is not None:
        level, message = DiagnosticStatus.ERROR, f'recording failed: {recording_error}'
    status.level, status.message = level, message
    status.values = [KeyValue(key=key, value=str(value)) for key, value in values.items()]
    msg = DiagnosticArray(status=[status])
    msg.header.stamp = stamp(clock_ns)
    return msg


class Snapshot:
    """What the messages need from the simulator at one instant (one geometry evaluation)."""

    __slots__ = ('clock_ns', 'q', 'u', 'torques', '_sim', '_geometry')

    def __init__(self, sim, clock_ns):
        self.clock_ns = clock_ns
        self.q, self.u, self.torques = sim.q, sim.u, sim.torques
        self._sim, self._geometry = sim, None

    @property
    def geometry(self):
        """``Simulator.geometry()`` at the snapshot (evaluated on first use, which must be
        before the simulator steps on): the points (7, 3) and the body rotations (4, 3, 3)."""
        if self._geometry is None:
            self._geometry = self._sim.geometry()
        return self._geometry

    @property
    def points(self):
        """``Simulator.points()`` at the snapshot."""
        return points_of(self.geometry[0])

    @property
    def bodies(self):
        """``Simulator.body_poses()`` at the snapshot."""
        return body_poses_of(*self.geometry)


#: The state topics whose numbers need no geometry evaluation.
_WITHOUT_GEOMETRY = frozenset({'joint_states', 'state'})


class BicycleMessages:
    """The state messages of a bicycle: :meth:`update` gives their CDR bytes (filled into
    templates, :mod:`bicycle_sim.ros.cdr`, with the numbers of
    :class:`bicycle_sim.interface.state_values.StateValues`), :meth:`update_messages` the
    message objects (pre-built, structure fixed at construction) with the same contents."""

    def __init__(self, sim, frame_id='odom', base_frame_id='base_link', frame_prefix='',
                 imu_position=None, steer_limits=(None, None)):
        """``sim`` must be upright and steered straight: its pitch is the base_link offset.
        ``imu_position``: the IMU's imu_link (robot description, /tf_static), or None;
        ``steer_limits``: (steer_limit [rad], max_steer_torque [N m]) of the steer joint in the
        robot description (None: the settings' defaults)."""
        p = sim.parameters
        self.robot = RobotModel.of(sim, base_frame_id, imu_position, *steer_limits)
        frame_id = frame_prefix + frame_id
        self._d2 = p['d2']
        self.joints = JointState(name=list(rc.JOINT_NAMES))
        self.state = JointState(name=list(rc.STATE_NAMES))
        self.pose = PoseStamped()
        self.pose.header.frame_id = frame_id
        self.odom = Odometry(child_frame_id=frame_prefix + base_frame_id)
        self.odom.header.frame_id = frame_id
        for covariance in (self.odom.pose.covariance, self.odom.twist.covariance):
            covariance[::7] = EXACT_VARIANCE   # exact ground truth (all zeros: unknown)
        self.tf = TFMessage(transforms=[
            _transform(frame_id, frame_prefix + base_frame_id)] + [
            _transform(frame_prefix + parent, frame_prefix + child)
            for parent, child, _, _ in self.robot.joint_transforms([0.0] * 3)])
        self.tf_static = TFMessage(transforms=[
            _transform(frame_prefix + parent, frame_prefix + child, translation, quaternion)
            for parent, child, translation, quaternion in self.robot.static_transforms()])
        self.robot_description = String(data=self.robot.urdf())
        self.markers = MarkerArray()
        rr, rf = p['rr'], p['rf']
        width = 0.04
        specs = [  # namespace, id, type, scale, rgba
            ('wheels', 0, Marker.CYLINDER, (2 * rr, 2 * rr, width), (0.15, 0.15, 0.15, 0.9)),
            ('wheels', 1, Marker.CYLINDER, (2 * rf, 2 * rf, width), (0.15, 0.15, 0.15, 0.9)),
            ('spokes', 0, Marker.CUBE, (1.9 * rr, width + 0.01, 0.02), (0.9, 0.9, 0.9, 1.0)),
            ('spokes', 1, Marker.CUBE, (1.9 * rf, width + 0.01, 0.02), (0.9, 0.9, 0.9, 1.0)),
            ('frame', 0, Marker.CYLINDER, (0.03, 0.03, 1.0), (0.8, 0.1, 0.1, 1.0)),
            ('frame', 1, Marker.CYLINDER, (0.03, 0.03, 1.0), (0.1, 0.3, 0.8, 1.0)),
            ('frame', 2, Marker.CYLINDER, (0.03, 0.03, 1.0), (0.1, 0.3, 0.8, 1.0)),
            ('mass_centres', 0, Marker.SPHERE, (0.12, 0.12, 0.12), (0.8, 0.1, 0.1, 0.8)),
            ('mass_centres', 1, Marker.SPHERE, (0.07, 0.07, 0.07), (0.1, 0.3, 0.8, 0.8)),
            ('mass_centres', 2, Marker.SPHERE, (0.05, 0.05, 0.05), (0.9, 0.6, 0.1, 0.8)),
            ('mass_centres', 3, Marker.SPHERE, (0.05, 0.05, 0.05), (0.9, 0.6, 0.1, 0.8)),
        ]
        for ns, marker_id, kind, scale, rgba in specs:
            m = Marker()
            m.header.frame_id = frame_id
            m.ns, m.id, m.type, m.action = ns, marker_id, kind, Marker.ADD
            m.scale.x, m.scale.y, m.scale.z = map(float, scale)
            m.color.r, m.color.g, m.color.b, m.color.a = rgba
            m.pose.orientation.w = 1.0
            self.markers.markers.append(m)
        #: The /clock payload of the last update: bytes after :meth:`update`, the message
        #: after :meth:`update_messages`.
        self.clock = self._clock = Clock()
        self._values = StateValues(self.robot, self._d2)
        self._templates = _templates(self.update_messages(Snapshot(sim, 0)), self._clock)

    @classmethod
    def of_settings(cls, sim, settings):
        """The messages of a run with these settings (frames, the IMU, the steer limits)."""
        from bicycle_sim.ros.sensors import imu_position
        return cls(sim, settings['frame_id'], settings['base_frame_id'],
                   settings['frame_prefix'], imu_position(settings),
                   (settings['steer_limit'], settings['max_steer_torque']))

    def static(self, clock_ns):
        """The latched messages ({topic: message}: robot_description, /tf_static) at clock_ns."""
        t = stamp(clock_ns)
        for transform in self.tf_static.transforms:
            transform.header.stamp = t
        return dict(zip(STATIC_TOPICS, (self.robot_description, self.tf_static)))

    def update(self, snap, topics=None):
        """The state topics' CDR bytes at a :class:`Snapshot`: {relative topic: bytes}, the
        bytes of the messages :meth:`update_messages` fills (and :attr:`clock`'s).  With
        ``topics`` only within joint_states and state, only those (no geometry is needed)."""
        stamp = stamp_from_ns(snap.clock_ns)
        t = self._templates
        self.clock = t['/clock'].pack(stamp)
        if topics is not None and set(topics) <= _WITHOUT_GEOMETRY:
            joints, state = self._values.joints_state(snap.q, snap.u, snap.torques)
            return {name: t[name].pack(stamp, values)
                    for name, values in (('joint_states', joints), ('state', state))
                    if name in topics}
        joints, state, base, twist, markers, lengths, transforms = self._values.compute(
            snap.q, snap.u, snap.torques, *snap.geometry)
        return {'joint_states': t['joint_states'].pack(stamp, joints),
                'state': t['state'].pack(stamp, state),
                'pose': t['pose'].pack(stamp, base),
                'odom': t['odom'].pack(stamp, base, twist),
                'markers': t['markers'].pack(stamp, markers, lengths),
                '/tf': t['/tf'].pack(stamp, base, transforms)}

    def clock_at(self, clock_ns):
        """Only :attr:`clock` (its CDR bytes) at ``clock_ns``: when no state topic is wanted."""
        self.clock = self._templates['/clock'].pack(stamp_from_ns(clock_ns))
        return self.clock

    def update_messages(self, snap):
        """Fill the messages from a :class:`Snapshot`; return {relative topic: message}."""
        q, u, torques, points, bodies = snap.q, snap.u, snap.torques, snap.points, snap.bodies
        t = stamp(snap.clock_ns)

        joints = self.joints
        joints.header.stamp = t
        joints.position = rc.joint_positions(q).tolist()
        joints.velocity = rc.joint_velocities(u).tolist()
        joints.effort = rc.joint_efforts(torques['rear_wheel_torque'],
                                         torques['steer_torque']).tolist()
        state = self.state
        state.header.stamp = t
        positions, velocities = rc.state_to_ros(q, u)
        state.position = positions.tolist()
        state.velocity = velocities.tolist()
        state.effort = rc.state_efforts(torques['roll_torque'], torques['rear_wheel_torque'],
                                        torques['steer_torque']).tolist()

        position, quaternion = self.robot.base_pose(points, bodies)
        self.pose.header.stamp = t
        _set_pose(self.pose.pose, position, quaternion)
        odom = self.odom
        odom.header.stamp = t
        _set_pose(odom.pose.pose, position, quaternion)
        linear, angular = self.robot.base_velocity(q, u)
        _set_vector(odom.twist.twist.linear, linear)
        _set_vector(odom.twist.twist.angular, angular)
        transforms = self.tf.transforms
        _set_transform(transforms[0], t, position, quaternion)
        for transform, (_, _, translation, rotation) in zip(
                transforms[1:], self.robot.joint_transforms(joints.position)):
            _set_transform(transform, t, translation, rotation)

        markers = self.markers.markers
        for marker in markers:
            marker.header.stamp = t
        for index, body in ((0, 'rear_wheel'), (1, 'front_wheel')):
            centre, rot = bodies[body]
            centre = rc.position_to_ros(centre)
            rot = rc.rotation_to_ros(rot)
            _set_pose(markers[index].pose, centre,
                      rc.quaternion_from_rotation(rc.wheel_marker_rotation(rot)))
            _set_pose(markers[2 + index].pose, centre, rc.quaternion_from_rotation(rot))
        steer_axis = points['steer_axis_point']
        fork_top = steer_axis + self._d2 * bodies['front_frame'][1][:, 2]
        for index, (a, b) in enumerate(((points['rear_wheel_centre'], steer_axis),
                                        (steer_axis, fork_top),
                                        (fork_top, points['front_wheel_centre']))):
            centre, quat, length = rc.cylinder_between(rc.position_to_ros(a),
                                                       rc.position_to_ros(b))
            marker = markers[4 + index]
            _set_pose(marker.pose, centre, quat)
            marker.scale.z = max(length, 1e-3)
        for index, body in enumerate(('rear_frame', 'front_frame', 'rear_wheel', 'front_wheel')):
            _set_pose(markers[7 + index].pose, rc.position_to_ros(bodies[body][0]), None)
        self._clock.clock = t
        self.clock = self._clock
        return dict(zip(STATE_TOPICS, (joints, state, self.pose, odom, self.markers, self.tf)))


_STAMP = (('header.stamp.sec', 0, 0), ('header.stamp.nanosec', 0, 1))
_POSE = ('position.x', 'position.y', 'position.z', 'orientation.x', 'orientation.y',
         'orientation.z', 'orientation.w')
_TRANSFORM = ('translation.x', 'translation.y', 'translation.z', 'rotation.x', 'rotation.y',
              'rotation.z', 'rotation.w')


def _stamped(prefix, group, start, fields):
    """Slots: the header stamp at ``prefix``, then ``fields`` from ``group[start:]``."""
    return ([(prefix + path, g, i) for path, g, i in _STAMP]
            + [(prefix + field, group, start + i) for i, field in enumerate(fields)])


def _templates(messages, clock):
    """{topic: CdrTemplate} of the state topics and /clock, from filled messages (the
    groups of StateValues.compute)."""
    def joint_state(n):
        return _stamped('', 1, 0, [f'{name}[{i}]' for name in ('position', 'velocity', 'effort')
                                   for i in range(n)])

    markers = []   # the poses (7 numbers; the mass centres': 3) and the frame members' length
    for i in range(len(messages['markers'].markers)):
        start = 7 * i if i < 7 else 49 + 3 * (i - 7)
        markers += _stamped(f'markers[{i}].', 1, start,
                            [f'pose.{f}' for f in (_POSE if i < 7 else _POSE[:3])])
        if 4 <= i < 7:
            markers.append((f'markers[{i}].scale.z', 2, i - 4))
    tf = _stamped('transforms[0].', 1, 0, [f'transform.{f}' for f in _TRANSFORM]) + [
        slot for i in range(1, len(messages['/tf'].transforms))
        for slot in _stamped(f'transforms[{i}].', 2, 4 * (i - 1),   # the joints: rotations
                             [f'transform.{f}' for f in _TRANSFORM[3:]])]
    slots = {
        'joint_states': joint_state(len(rc.JOINT_NAMES)),
        'state': joint_state(len(rc.STATE_NAMES)),
        'pose': _stamped('', 1, 0, [f'pose.{f}' for f in _POSE]),
        'odom': _stamped('', 1, 0, [f'pose.pose.{f}' for f in _POSE]) + [
            (f'twist.twist.{f}.{axis}', 2, 3 * j + i) for j, f in enumerate(('linear', 'angular'))
            for i, axis in enumerate('xyz')],
        'markers': markers,
        '/tf': tf,
    }
    templates = {topic: CdrTemplate(messages[topic], slots[topic]) for topic in STATE_TOPICS}
    templates['/clock'] = CdrTemplate(clock, [('clock.sec', 0, 0), ('clock.nanosec', 0, 1)])
    return templates


def _transform(parent, child, translation=(0.0, 0.0, 0.0), quaternion=(0.0, 0.0, 0.0, 1.0)):
    transform = TransformStamped(child_frame_id=child)
    transform.header.frame_id = parent
    _set_transform(transform, transform.header.stamp, translation, quaternion)
    return transform


def _set_transform(transform, t, translation, quaternion):
    transform.header.stamp = t
    _set_vector(transform.transform.translation, translation)
    r = transform.transform.rotation
    r.x, r.y, r.z, r.w = map(float, quaternion)


def _set_pose(pose, position, quaternion):
    pose.position.x, pose.position.y, pose.position.z = map(float, position)
    if quaternion is not None:
        o = pose.orientation
        o.x, o.y, o.z, o.w = map(float, quaternion)


def _set_vector(vector, values):
    vector.x, vector.y, vector.z = map(float, values)
