"""The bicycle's robot description (URDF) and the transforms of its links (ROS-free).

``base_link`` is the rear frame with its origin at the rear wheel centre (the rear axle) and
the rear frame's axes turned back by the nominal pitch p0 (the pitch q5 of the upright
bicycle steered straight ahead): its ROS rotation is ``S R_C Ry(-p0) S``
(:func:`bicycle_sim.interface.conventions.base_rotation`), the identity, at height rr, when
the bicycle is upright and straight.  The rear axle is fixed in the rear frame (the rear
contact point is not: it moves round the wheel as the frame pitches), so every other link is
a fixed offset and one named joint from its parent and no pitch joint is needed::

    base_link --rear_wheel_joint (continuous, -q6 about y)--> rear_wheel
    base_link --steer_joint (revolute, -q7 about z = the steer axis, up)--> front_frame
    front_frame --front_wheel_joint (continuous, -q8 about y)--> front_wheel
    base_link --fixed--> rear_frame_mass_centre      (the rear frame C at co)
    front_frame --fixed--> front_frame_mass_centre   (the front frame E at eo)

At joint position 0 each link frame is the ROS-converted Moore body frame (``S R S``): D and
C for the rear wheel and the rear frame mass centre, E for the front frame and its mass
centre, F for the front wheel.  A vector with rear frame (C) components v has base_link
components ``S Ry(p0) v``; one with front frame (E) components v has front_frame components
``S v``.  ``base_link`` carries no inertia (KDL, which robot_state_publisher uses, ignores the
root link's inertia and warns about it): the rear frame's mass and inertia are on
``rear_frame_mass_centre``, in the C axes at co, so every ``ixx..izz`` is a parameter (or its
negative: ``ixz = -ic31``).  Numbers are written with ``repr`` (shortest exact round trip).

``steer_joint`` is revolute with the limits the simulation applies: position +/- the
``steer_limit`` setting (beyond it a run ends as a fall), effort the ``max_steer_torque``
setting (commands are clamped to it); URDF requires a velocity limit as well, and the model
has none: it is :data:`STEER_RATE_LIMIT`, the bound of the ``initial_steer_rate`` setting, which
robot_state_publisher, RViz and Foxglove do not use.
"""

import math
from typing import NamedTuple
from xml.sax.saxutils import quoteattr

import numpy as np

from bicycle_sim.dynamics import names
from bicycle_sim.dynamics.tables import MOORE_PARAMETERS
from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface.settings import SPECS

ROBOT_NAME = 'bicycle'
#: The root link's default name (the node's base_frame_id setting may rename it).
BASE_LINK = 'base_link'
REAR_WHEEL, FRONT_FRAME, FRONT_WHEEL = 'rear_wheel', 'front_frame', 'front_wheel'
REAR_FRAME_MASS_CENTRE = 'rear_frame_mass_centre'
FRONT_FRAME_MASS_CENTRE = 'front_frame_mass_centre'
#: Every link; the first is the root, named by the ``base_link`` argument.
LINKS = (BASE_LINK, REAR_WHEEL, FRONT_FRAME, FRONT_WHEEL, REAR_FRAME_MASS_CENTRE,
         FRONT_FRAME_MASS_CENTRE)
#: The moving joints, in ``joint_states`` order (= conventions.JOINT_NAMES).
MOVING_JOINTS = rc.JOINT_NAMES
#: The fixed joints (published once, on /tf_static, by robot_state_publisher).
FIXED_JOINTS = ('rear_frame_mass_centre_joint', 'front_frame_mass_centre_joint')
JOINTS = MOVING_JOINTS + FIXED_JOINTS
#: The IMU's link and fixed joint, with ``imu_position`` only (the ``sensors`` setting): the
#: sensor frame of ``imu`` (base_link's axes at the IMU, bicycle_sim.dynamics.imu).
IMU_LINK, IMU_JOINT = 'imu_link', 'imu_joint'
#: The link that carries each body's mass (the keys are ``Simulator.body_poses()`` names);
#: its inertial frame is the body's frame at the body's mass centre.
BODY_LINKS = {'rear_frame': REAR_FRAME_MASS_CENTRE, 'rear_wheel': REAR_WHEEL,
              'front_frame': FRONT_FRAME, 'front_wheel': FRONT_WHEEL}
#: Colours (r, g, b, a) of the visuals, as the markers of bicycle_sim.ros.messages.
MATERIALS = {
    'tyre': (0.15, 0.15, 0.15, 0.9), 'spoke': (0.9, 0.9, 0.9, 1.0),
    'rear_frame': (0.8, 0.1, 0.1, 1.0), 'front_frame': (0.1, 0.3, 0.8, 1.0),
    'rear_frame_mass': (0.8, 0.1, 0.1, 0.8), 'front_frame_mass': (0.1, 0.3, 0.8, 0.8),
    'wheel_mass': (0.9, 0.6, 0.1, 0.8), 'imu': (0.1, 0.7, 0.2, 1.0),
}
#: Wheel width, frame tube diameter [m] (as the markers); shortest drawn tube [m].
WHEEL_WIDTH, TUBE_DIAMETER, MIN_LENGTH = 0.04, 0.03, 1e-3
_AXES = {'x': (1.0, 0.0, 0.0), 'y': (0.0, 1.0, 0.0), 'z': (0.0, 0.0, 1.0)}
#: The steer joint's URDF velocity limit [rad/s] (URDF requires one; the model has none): the
#: largest initial steer rate the settings accept.
STEER_RATE_LIMIT = float(SPECS['initial_steer_rate'].range[1])


class Joint(NamedTuple):
    """A URDF joint: the child's frame is ``origin(xyz, rpy) * rotation(axis, position)``."""

    name: str
    kind: str                           # 'continuous', 'revolute' or 'fixed'
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float] | None
    limit: tuple[float, float, float, float] | None = None   # lower, upper, effort, velocity


class Inertial(NamedTuple):
    """A link's mass [kg], its inertial frame (xyz, rpy) and inertia [kg m^2] in that frame."""

    mass: float
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    inertia: np.ndarray


class Visual(NamedTuple):
    """A primitive shape: 'cylinder' (radius, length), 'box' (x, y, z) or 'sphere' (r,)."""

    shape: str
    size: tuple[float, ...]
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    material: str


def rpy_matrix(rpy):
    """URDF's rotation of (roll, pitch, yaw): ``Rz(yaw) Ry(pitch) Rx(roll)``."""
    roll, pitch, yaw = rpy
    return rc.rot_z(yaw) @ rc.rot_y(pitch) @ rc.rot_x(roll)


def axis_rotation(axis, angle):
    """Rotation by ``angle`` [rad] about the unit vector ``axis`` (Rodrigues)."""
    k = np.asarray(axis, dtype=float)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K)


def _num(x):
    return repr(float(x) + 0.0)   # + 0.0: no '-0.0'


def _vec(values):
    return ' '.join(_num(x) for x in values)


def _tuple(v):
    return tuple(float(x) + 0.0 for x in v)


class RobotModel:
    """The URDF of a bicycle and the transforms robot_state_publisher computes from it.

    ``parameters`` are Moore parameters (``Simulator.parameters``), ``nominal_pitch`` [rad]
    the pitch of the upright bicycle steered straight (``Simulator().q[PITCH]``), and
    ``base_link`` the root link's name: every method uses that one name.  ``imu_position``
    (x, y, z) [m] in base_link: the IMU's fixed link ``imu_link`` there (None: no IMU).
    ``steer_limit`` [rad] and ``steer_effort`` [N m]: the steer joint's limits (the settings
    ``steer_limit`` and ``max_steer_torque``; their defaults if None).
    """

    def __init__(self, parameters, nominal_pitch, base_link=BASE_LINK, imu_position=None,
                 steer_limit=None, steer_effort=None):
        missing = [name for name in MOORE_PARAMETERS if name not in parameters]
        if missing:
            raise ValueError(f'parameters lack {", ".join(missing)}')
        if not isinstance(base_link, str) or not base_link.strip() \
                or base_link in LINKS[1:]:
            raise ValueError(f'base_link must be a non-empty name other than '
                             f'{", ".join(LINKS[1:])}, got {base_link!r}')
        self.parameters = {name: float(parameters[name]) for name in MOORE_PARAMETERS}
        self.nominal_pitch = float(nominal_pitch)
        if not math.isfinite(self.nominal_pitch):
            raise ValueError(f'nominal_pitch must be finite, got {nominal_pitch!r}')
        self.base_link = base_link
        limit = float(SPECS['steer_limit'].default if steer_limit is None else steer_limit)
        effort = float(SPECS['max_steer_torque'].default if steer_effort is None
                       else steer_effort)
        if not (0.0 < limit <= math.pi and 0.0 <= effort < math.inf):
            raise ValueError(f'steer_limit must be in (0, pi] rad and steer_effort finite and '
                             f'>= 0 N m, got {steer_limit!r}, {steer_effort!r}')
        p, p0 = self.parameters, self.nominal_pitch
        #: Base_link components of a vector with rear frame (C) components: S Ry(p0).
        self.rear_to_base = rc.S @ rc.rot_y(p0)
        rear_axes = (0.0, -p0, 0.0)          # the C axes in base_link
        ce = self.rear_to_base @ [p['d1'], 0.0, 0.0]
        co = self.rear_to_base @ [p['l1'], 0.0, p['l2']]
        fo = rc.S @ [p['d3'], 0.0, p['d2']]
        eo = rc.S @ [p['d3'] + p['l3'], 0.0, p['d2'] + p['l4']]
        zero = (0.0, 0.0, 0.0)
        self.joints = (
            Joint(MOVING_JOINTS[0], 'continuous', base_link, REAR_WHEEL, zero, rear_axes,
                  _AXES['y']),
            Joint(MOVING_JOINTS[1], 'revolute', base_link, FRONT_FRAME, _tuple(ce),
                  rear_axes, _AXES['z'], (-limit, limit, effort, STEER_RATE_LIMIT)),
            Joint(MOVING_JOINTS[2], 'continuous', FRONT_FRAME, FRONT_WHEEL, _tuple(fo), zero,
                  _AXES['y']),
            Joint(FIXED_JOINTS[0], 'fixed', base_link, REAR_FRAME_MASS_CENTRE, _tuple(co),
                  rear_axes, None),
            Joint(FIXED_JOINTS[1], 'fixed', FRONT_FRAME, FRONT_FRAME_MASS_CENTRE, _tuple(eo),
                  zero, None),
        )
        self.imu_position = None if imu_position is None else _tuple(imu_position)
        if self.imu_position is not None:
            self.joints += (Joint(IMU_JOINT, 'fixed', base_link, IMU_LINK, self.imu_position,
                                  zero, None),)
        self.inertials = self._inertials()
        self.visuals = self._visuals(ce)
        if self.imu_position is not None:
            self.visuals[IMU_LINK] = [Visual('box', (0.03, 0.02, 0.01), zero, zero, 'imu')]

    @classmethod
    def of(cls, sim, base_link=BASE_LINK, imu_position=None, steer_limit=None,
           steer_effort=None):
        """The model of a Simulator that is upright and steered straight (as constructed)."""
        q = sim.q
        if q[names.ROLL] != 0.0 or q[names.STEER] != 0.0:
            raise ValueError('RobotModel.of needs the simulator upright and steered straight '
                             f'(roll {q[names.ROLL]!r}, steer {q[names.STEER]!r} rad): its '
                             'pitch is the nominal pitch')
        return cls(sim.parameters, q[names.PITCH], base_link, imu_position, steer_limit,
                   steer_effort)

    def with_steer_limits(self, steer_limit, steer_effort):
        """The same model with other steer joint limits (a live change of the settings)."""
        return RobotModel(self.parameters, self.nominal_pitch, self.base_link,
                          self.imu_position, steer_limit, steer_effort)

    @property
    def links(self):
        """The link names, the root (``base_link``) first."""
        return (self.base_link,) + LINKS[1:] + ((IMU_LINK,) if self.imu_position else ())

    def _inertials(self):
        """{link: Inertial}: each body's mass at its mass centre, in its frame's axes."""
        p, S, zero = self.parameters, rc.S, (0.0, 0.0, 0.0)

        def frame(i11, i22, i33, i31):   # a Moore tensor (body axes) in ROS link axes
            return S @ np.array([[i11, 0.0, i31], [0.0, i22, 0.0], [i31, 0.0, i33]]) @ S

        return {
            REAR_FRAME_MASS_CENTRE: Inertial(p['mc'], zero, zero, frame(
                p['ic11'], p['ic22'], p['ic33'], p['ic31'])),
            REAR_WHEEL: Inertial(p['md'], zero, zero, frame(
                p['id11'], p['id22'], p['id11'], 0.0)),
            FRONT_FRAME: Inertial(p['me'], self.joints[4].xyz, zero, frame(
                p['ie11'], p['ie22'], p['ie33'], p['ie31'])),
            FRONT_WHEEL: Inertial(p['mf'], zero, zero, frame(
                p['if11'], p['if22'], p['if11'], 0.0)),
        }

    def _visuals(self, ce):
        """{link: [Visual]}: the members the markers of bicycle_sim.ros.messages draw."""
        p, p0, zero = self.parameters, self.nominal_pitch, (0.0, 0.0, 0.0)
        tube, half = TUBE_DIAMETER / 2.0, math.pi / 2.0
        d2, d3 = p['d2'], p['d3']

        def wheel(radius):   # the tyre (axis along the link's y) and a spoke across it
            return [Visual('cylinder', (radius, WHEEL_WIDTH), zero, (half, 0.0, 0.0), 'tyre'),
                    Visual('box', (1.9 * radius, WHEEL_WIDTH + 0.01, 0.02), zero, zero,
                           'spoke'),
                    Visual('sphere', (0.025,), zero, zero, 'wheel_mass')]

        return {
            # The rear frame: the rear axle to the steer axis point, along c1.
            self.base_link: [Visual('cylinder', (tube, max(abs(p['d1']), MIN_LENGTH)),
                                    _tuple(ce / 2.0), (0.0, half - p0, 0.0), 'rear_frame')],
            REAR_WHEEL: wheel(p['rr']),
            # The head tube and fork along the steer axis (d2 along e3, down in Moore), then
            # the fork offset d3 along e1 to the front wheel centre.
            FRONT_FRAME: [Visual('cylinder', (tube, max(abs(d2), MIN_LENGTH)),
                                 (0.0, 0.0, -d2 / 2.0), zero, 'front_frame'),
                          Visual('cylinder', (tube, max(abs(d3), MIN_LENGTH)),
                                 (d3 / 2.0, 0.0, -d2), (0.0, half, 0.0), 'front_frame')],
            FRONT_WHEEL: wheel(p['rf']),
            REAR_FRAME_MASS_CENTRE: [Visual('sphere', (0.06,), zero, zero, 'rear_frame_mass')],
            FRONT_FRAME_MASS_CENTRE: [Visual('sphere', (0.035,), zero, zero,
                                             'front_frame_mass')],
        }

    # ----------------------------------------------------------------------------------
    # the URDF

    def urdf(self):
        """The URDF XML text (robot ``bicycle``, the root link named ``base_link``)."""
        lines = ['<?xml version="1.0"?>',
                 '<!-- Carvallo-Whipple bicycle (bicycle_sim). The root link is the rear frame '
                 'at the rear wheel centre,',
                 f'     pitched back by the nominal pitch {_num(self.nominal_pitch)} rad; '
                 'axes x forward, y left, z up. -->',
                 f'<robot name="{ROBOT_NAME}">']
        for name, rgba in MATERIALS.items():
            lines += [f'  <material name="{name}">', f'    <color rgba="{_vec(rgba)}"/>',
                      '  </material>']
        for link in self.links:
            lines += self._link_xml(link)
        for joint in self.joints:
            lines += _joint_xml(joint)
        lines.append('</robot>')
        return '\n'.join(lines) + '\n'

    def _link_xml(self, link):
        lines = [f'  <link name={quoteattr(link)}>']
        inertial = self.inertials.get(link)
        if inertial is not None:
            J = inertial.inertia
            lines += ['    <inertial>', f'      {_origin(inertial.xyz, inertial.rpy)}',
                      f'      <mass value="{_num(inertial.mass)}"/>',
                      f'      <inertia ixx="{_num(J[0, 0])}" ixy="{_num(J[0, 1])}" '
                      f'ixz="{_num(J[0, 2])}" iyy="{_num(J[1, 1])}" iyz="{_num(J[1, 2])}" '
                      f'izz="{_num(J[2, 2])}"/>',
                      '    </inertial>']
        for visual in self.visuals.get(link, ()):
            lines += ['    <visual>', f'      {_origin(visual.xyz, visual.rpy)}',
                      f'      <geometry>{_geometry(visual)}</geometry>',
                      f'      <material name="{visual.material}"/>', '    </visual>']
        lines.append('  </link>')
        return lines

    # ----------------------------------------------------------------------------------
    # transforms (ROS: translation (3,), quaternion (x, y, z, w))

    def base_pose(self, points, bodies):
        """Odom -> base_link from ``Simulator.points()`` and ``Simulator.body_poses()``."""
        rotation = rc.base_rotation(bodies['rear_frame'][1], self.nominal_pitch)
        return (rc.position_to_ros(points['rear_wheel_centre']),
                rc.quaternion_from_rotation(rotation))

    def base_rotation(self, q):
        """ROS rotation of base_link in odom from Moore's q: ``S Rz(q3) Rx(q4) Ry(q5 - p0) S``."""
        rear = rc.rot_z(q[names.YAW]) @ rc.rot_x(q[names.ROLL]) @ rc.rot_y(q[names.PITCH])
        return rc.base_rotation(rear, self.nominal_pitch)

    def base_velocity(self, q, u):
        """The twist of base_link in odom, in base_link axes (as nav_msgs/Odometry's).

        Returns (linear, angular): the velocity [m/s] of the rear wheel centre do,
        ``(u1, u2, 0) + w_B x (-rr b3)`` with ``w_B = u3 n3 + u4 a1`` (Moore), and the rear
        frame's angular velocity [rad/s], both converted to ROS and expressed in base_link.
        """
        yaw, roll = q[names.YAW], q[names.ROLL]
        roll_frame = rc.rot_z(yaw) @ rc.rot_x(roll)
        w_roll = rc.rear_frame_angular_velocity(yaw, roll, u[names.YAW_RATE],
                                                u[names.ROLL_RATE], 0.0)
        w_rear = rc.rear_frame_angular_velocity(yaw, roll, u[names.YAW_RATE],
                                                u[names.ROLL_RATE], u[names.PITCH_RATE])
        velocity = (np.array([u[names.X_RATE], u[names.Y_RATE], 0.0])
                    + np.cross(w_roll, -self.parameters['rr'] * roll_frame[:, 2]))
        return rc.base_twist(self.base_rotation(q), rc.position_to_ros(velocity),
                             rc.position_to_ros(w_rear))

    def joint_transforms(self, joint_positions):
        """[(parent, child, translation, quaternion)] of the moving joints.

        ``joint_positions`` are the ROS positions [rad] in ``joint_states`` order
        (:data:`MOVING_JOINTS`, from ``conventions.joint_positions(q)``); each transform is
        ``origin * rotation(axis, position)``, as robot_state_publisher computes it.
        """
        positions = [float(x) for x in joint_positions]
        if len(positions) != len(MOVING_JOINTS):
            raise ValueError(f'{len(MOVING_JOINTS)} joint positions expected '
                             f'({", ".join(MOVING_JOINTS)}), got {len(positions)}')
        return [_transform(joint, angle) for joint, angle in zip(self.joints, positions)]

    def static_transforms(self):
        """[(parent, child, translation, quaternion)] of the fixed joints (/tf_static)."""
        return [_transform(joint, 0.0) for joint in self.joints if joint.kind == 'fixed']


def _transform(joint, angle):
    rotation = rpy_matrix(joint.rpy)
    if joint.axis is not None:
        rotation = rotation @ axis_rotation(joint.axis, angle)
    return (joint.parent, joint.child, np.array(joint.xyz),
            rc.quaternion_from_rotation(rotation))


def _origin(xyz, rpy):
    return f'<origin xyz="{_vec(xyz)}" rpy="{_vec(rpy)}"/>'


def _geometry(visual):
    size = visual.size
    if visual.shape == 'cylinder':
        return f'<cylinder radius="{_num(size[0])}" length="{_num(size[1])}"/>'
    if visual.shape == 'box':
        return f'<box size="{_vec(size)}"/>'
    return f'<sphere radius="{_num(size[0])}"/>'


def _joint_xml(joint):
    lines = [f'  <joint name="{joint.name}" type="{joint.kind}">',
             f'    <parent link={quoteattr(joint.parent)}/>',
             f'    <child link={quoteattr(joint.child)}/>',
             f'    {_origin(joint.xyz, joint.rpy)}']
    if joint.axis is not None:
        lines.append(f'    <axis xyz="{_vec(joint.axis)}"/>')
    if joint.limit is not None:
        lower, upper, effort, velocity = joint.limit
        lines.append(f'    <limit lower="{_num(lower)}" upper="{_num(upper)}" '
                     f'effort="{_num(effort)}" velocity="{_num(velocity)}"/>')
    lines.append('  </joint>')
    return lines
