"""The ROS messages of the simulator, built from a :class:`bicycle_sim.Simulator` snapshot.

Shared by the node (which publishes them) and ``bicycle_sim simulate --output`` (which records
them without a ROS graph), so both produce the same topics and contents.  Needs the ROS message
packages, not an rclpy node.  Frame conversions come from
:mod:`bicycle_sim.interface.conventions`, topic names, types and QoS from
:mod:`bicycle_sim.interface.topics`.
"""

import importlib

from builtin_interfaces.msg import Time
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from visualization_msgs.msg import Marker, MarkerArray

from bicycle_sim.dynamics import names
from bicycle_sim.errors import RecordingError
from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface.topics import STATE_TOPICS
from bicycle_sim.loop.clock import stamp_from_ns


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


class Snapshot:
    """What the messages need from the simulator at one instant."""

    __slots__ = ('clock_ns', 'q', 'u', 'torques', 'points', 'bodies')

    def __init__(self, sim, clock_ns):
        self.clock_ns = clock_ns
        self.q, self.u, self.torques = sim.q, sim.u, sim.torques
        self.points, self.bodies = sim.points(), sim.body_poses()


class BicycleMessages:
    """Pre-built messages (structure fixed at construction), filled by :meth:`update`."""

    def __init__(self, sim, frame_id='odom', base_frame_id='base_link'):
        """``sim`` must be upright and steered straight: its pitch is the base_link offset."""
        p = sim.parameters
        self.nominal_pitch = float(sim.q[names.PITCH])
        self._d2 = p['d2']
        self.joints = JointState(name=list(rc.JOINT_NAMES))
        self.state = JointState(name=list(rc.STATE_NAMES))
        self.pose = PoseStamped()
        self.pose.header.frame_id = frame_id
        self.odom = Odometry(child_frame_id=base_frame_id)
        self.odom.header.frame_id = frame_id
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
        self.clock = Clock()

    def update(self, snap):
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

        position = rc.position_to_ros(points['rear_contact'])
        rotation = rc.base_rotation(bodies['rear_frame'][1], self.nominal_pitch)
        quaternion = rc.quaternion_from_rotation(rotation)
        self.pose.header.stamp = t
        _set_pose(self.pose.pose, position, quaternion)
        odom = self.odom
        odom.header.stamp = t
        _set_pose(odom.pose.pose, position, quaternion)
        velocity = rc.position_to_ros([u[0], u[1], 0.0])
        omega = rc.position_to_ros(rc.rear_frame_angular_velocity(
            q[names.YAW], q[names.ROLL], u[names.YAW_RATE], u[names.ROLL_RATE],
            u[names.PITCH_RATE]))
        linear, angular = rc.base_twist(rotation, velocity, omega)
        _set_vector(odom.twist.twist.linear, linear)
        _set_vector(odom.twist.twist.angular, angular)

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
        self.clock.clock = t
        return dict(zip(STATE_TOPICS, (joints, state, self.pose, odom, self.markers)))


def _set_pose(pose, position, quaternion):
    pose.position.x, pose.position.y, pose.position.z = map(float, position)
    if quaternion is not None:
        o = pose.orientation
        o.x, o.y, o.z, o.w = map(float, quaternion)


def _set_vector(vector, values):
    vector.x, vector.y, vector.z = map(float, values)
