"""The one place that converts between the model's conventions and ROS REP-103 (ROS-free).

The model (:mod:`bicycle_sim.dynamics.names`, Moore 2012) works in the Newtonian frame N with n1
forward, n2 to the *right* and n3 *down*.  Everything ROS-facing (REP-103) works in the
``odom`` frame with x forward, y to the *left* and z *up*.  Both are right-handed and share the
first axis, so the change of frame is the rotation by pi about x::

    S = diag(1, -1, -1)        p_ros = S p_moore        R_ros = S R_moore S

(S is its own inverse, so the same maps go back).  Free vectors (velocities, angular
velocities, torques) transform like positions; S is a proper rotation, so axial vectors need
no extra sign.

Mapping table (q = Moore coordinates q1..q8, u = speeds u1..u8, T = Moore torques)

===================  ===========================  ===========================================
quantity             model (Moore, N z-down)      ROS (REP-103, odom z-up)
===================  ===========================  ===========================================
position             (q1, q2, z)                  x = q1, y = -q2, z = -z_moore
rotation matrix      R (columns: body axes in N)  S R S
base_link pose       rear frame C at the rear     R_ros = S (R_C Ry(-pitch0)) S at the rear
                     contact point                contact: identity when upright and steered
                                                  straight ahead (pitch0 = q5 there, about
                                                  the steer axis tilt)
yaw                  q3 about n3 (down)           -q3 about z (up): positive turns left
roll                 q4 about a1 (forward)        +q4 about x (forward): positive leans RIGHT
                                                  in both (same axis, same rotation)
pitch                q5 about b2 (right)          -q5 about y (left)
x, y                 q1, q2                       q1, -q2
rear_wheel_joint     q6 about c2 (right)          -q6 about the axle pointing left; forward
                                                  rolling is positive
steer_joint          q7 about c3 (steer axis,     -q7 about the steer axis pointing up;
                     down)                        positive steers LEFT
front_wheel_joint    q8 about e2 (right)          -q8 about the axle pointing left
joint velocities     u6, u7, u8                   -u6, -u7, -u8
joint efforts        T6, T7, (none)               -T6, -T7, 0 (same sign as the joint)
roll_torque cmd      T4 about a1 (forward)        T4 = +cmd: the same axis (x forward), so a
                                                  positive command leans the bicycle RIGHT
rear_wheel_torque    T6 about c2 (positive        T6 = -cmd: a positive command drives
cmd                  brakes forward motion)       forward
steer_torque cmd     T7 about c3 (positive        T7 = -cmd: a positive command steers left
                     steers right)
===================  ===========================  ===========================================

The ``state`` topic carries the eight coordinates and their rates by their model names with
the ROS signs of this table (:data:`STATE_SIGNS`): x, y, yaw, roll, pitch, rear_wheel, steer,
front_wheel.  Note that with these signs the rear frame orientation is
``Rz(yaw) Rx(roll) Ry(pitch)`` in ROS (yaw, then roll, then pitch: not tf's roll-pitch-yaw).

Quaternions are (x, y, z, w) as in ``geometry_msgs/Quaternion``, with w >= 0.
"""

import math

import numpy as np

from bicycle_sim.dynamics import names

__all__ = [
    'JOINT_COMMANDS', 'JOINT_NAMES', 'S', 'SIGN_NAMES', 'SIGNS', 'STATE_NAMES', 'STATE_SIGNS',
    'TORQUE_NAMES', 'base_rotation', 'base_twist', 'check_signs', 'commands_from_torques',
    'cylinder_between', 'initial_conditions_to_moore', 'joint_command_values', 'joint_efforts',
    'joint_positions', 'joint_velocities', 'position_to_ros', 'quaternion_from_rotation',
    'rear_frame_angular_velocity',
    'rot_x', 'rot_y', 'rot_z', 'rotation_from_quaternion', 'rotation_to_ros',
    'signed_state', 'signed_torques', 'state_efforts', 'state_names', 'state_to_ros',
    'torques_from_commands', 'wheel_marker_rotation', 'yaw_roll_pitch',
]

#: The change of frame between Moore's N (z down) and the ROS odom frame (z up).
S = np.diag([1.0, -1.0, -1.0])
_SV = np.array([1.0, -1.0, -1.0])

#: Joints of ``joint_states``, in order.
JOINT_NAMES = ('rear_wheel_joint', 'steer_joint', 'front_wheel_joint')
#: The joints a stamped joint command (``joint_command``) drives, and the command topic whose
#: value its effort is (the effort signs of ``joint_states`` are those of the commands).
JOINT_COMMANDS = {'rear_wheel_joint': 'rear_wheel_torque', 'steer_joint': 'steer_torque'}
# Moore index (0-based into q, u) of each joint and its ROS sign.
_JOINT_INDEX = (names.REAR_WHEEL, names.STEER, names.FRONT_WHEEL)
_JOINT_SIGN = (-1.0, -1.0, -1.0)

#: Names of the ``state`` topic entries (Moore's coordinates, see bicycle_sim.dynamics.names).
STATE_NAMES = ('x', 'y', 'yaw', 'roll', 'pitch', 'rear_wheel', 'steer', 'front_wheel')
#: ROS sign of each coordinate (and its rate): ROS value = sign * model value.
STATE_SIGNS = {'x': 1.0, 'y': -1.0, 'yaw': -1.0, 'roll': 1.0, 'pitch': -1.0,
               'rear_wheel': -1.0, 'steer': -1.0, 'front_wheel': -1.0}
_STATE_SIGN_VECTOR = np.array([STATE_SIGNS[name] for name in STATE_NAMES])


# ------------------------------------------------------------------------------------------
# elementary rotations (right-handed, active: columns are the rotated axes)

def rot_x(angle):
    """Rotation matrix about the first axis by ``angle`` [rad]."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(angle):
    """Rotation matrix about the second axis by ``angle`` [rad]."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle):
    """Rotation matrix about the third axis by ``angle`` [rad]."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# ------------------------------------------------------------------------------------------
# positions, vectors, rotations

def position_to_ros(p):
    """Convert positions or free vectors ``(..., 3)`` between Moore N and ROS odom (x, -y, -z).

    The map is its own inverse, so it converts ROS to Moore as well.
    """
    return np.asarray(p, dtype=float) * _SV


def rotation_to_ros(R):
    """Convert a rotation matrix (columns: body axes in N) to ROS odom: ``S R S``.

    Its own inverse.  A Moore body frame with axes (forward, right, down) becomes a ROS body
    frame with axes (forward, left, up).
    """
    return S @ np.asarray(R, dtype=float) @ S


def quaternion_from_rotation(R):
    """Return the unit quaternion (x, y, z, w), w >= 0, of a rotation matrix."""
    R = np.asarray(R, dtype=float)
    trace = R[0, 0] + R[1, 1] + R[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = np.array([(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s,
                      (R[1, 0] - R[0, 1]) / s, 0.25 * s])
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = np.array([0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s,
                      (R[2, 1] - R[1, 2]) / s])
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = np.array([(R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s,
                      (R[0, 2] - R[2, 0]) / s])
    else:
        s = 2.0 * math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = np.array([(R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s,
                      (R[1, 0] - R[0, 1]) / s])
    q /= np.linalg.norm(q)
    return -q if q[3] < 0.0 else q


def rotation_from_quaternion(q):
    """Return the rotation matrix of a quaternion (x, y, z, w) (normalised first)."""
    x, y, z, w = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def yaw_roll_pitch(R):
    """Angles (yaw, roll, pitch) [rad] with ``R = Rz(yaw) Rx(roll) Ry(pitch)`` (|roll| < pi/2).

    In Moore's N this inverts the model's own sequence (q3, q4, q5); applied to a ROS rotation
    it gives the ROS-signed angles of the ``state`` topic.
    """
    R = np.asarray(R, dtype=float)
    roll = math.asin(max(-1.0, min(1.0, R[2, 1])))
    yaw = math.atan2(-R[0, 1], R[1, 1])
    pitch = math.atan2(-R[2, 0], R[2, 2])
    return yaw, roll, pitch


def base_rotation(rear_frame_rotation, nominal_pitch):
    """ROS rotation of ``base_link``: the rear frame's, offset by the nominal pitch.

    ``rear_frame_rotation`` is the Moore rotation of the rear frame C (columns c1, c2, c3 in
    N, from ``Simulator.body_poses()['rear_frame'][1]``), ``nominal_pitch`` the pitch q5 [rad]
    of the upright bicycle steered straight ahead.  The result is ``S R_C Ry(-pitch0) S``:
    the identity in that nominal configuration (x forward along the ground, z up).
    """
    return rotation_to_ros(np.asarray(rear_frame_rotation, dtype=float)
                           @ rot_y(-nominal_pitch))


def rear_frame_angular_velocity(yaw, roll, yaw_rate, roll_rate, pitch_rate):
    """Angular velocity [rad/s] of the rear frame C in N, Moore components.

    ``w_C = u3 n3 + u4 a1 + u5 b2`` with the yaw frame axis a1 = (cos q3, sin q3, 0) and the
    roll frame axis b2 = (-sin q3 cos q4, cos q3 cos q4, sin q4).  Convert with
    :func:`position_to_ros`.
    """
    cy, sy = math.cos(yaw), math.sin(yaw)
    cr, sr = math.cos(roll), math.sin(roll)
    return (yaw_rate * np.array([0.0, 0.0, 1.0])
            + roll_rate * np.array([cy, sy, 0.0])
            + pitch_rate * np.array([-sy * cr, cy * cr, sr]))


def base_twist(base_rotation_ros, velocity_ros, angular_velocity_ros):
    """Express a velocity and an angular velocity (ROS odom components) in ``base_link``.

    nav_msgs/Odometry gives the twist in the child frame: ``R^T v`` and ``R^T w``.
    """
    Rt = np.asarray(base_rotation_ros, dtype=float).T
    return (Rt @ np.asarray(velocity_ros, dtype=float),
            Rt @ np.asarray(angular_velocity_ros, dtype=float))


# ------------------------------------------------------------------------------------------
# joints, state, torques

def joint_positions(q):
    """ROS positions [rad] of :data:`JOINT_NAMES` from Moore's q1..q8: (-q6, -q7, -q8)."""
    return np.array([sign * q[i] for i, sign in zip(_JOINT_INDEX, _JOINT_SIGN)])


def joint_velocities(u):
    """ROS velocities [rad/s] of :data:`JOINT_NAMES` from Moore's u1..u8: (-u6, -u7, -u8)."""
    return np.array([sign * u[i] for i, sign in zip(_JOINT_INDEX, _JOINT_SIGN)])


def joint_efforts(rear_wheel_torque, steer_torque):
    """ROS efforts [N m] of :data:`JOINT_NAMES` from Moore's T6, T7: (-T6, -T7, 0).

    The front wheel has no actuator, so its effort is 0.
    """
    return np.array([-float(rear_wheel_torque), -float(steer_torque), 0.0])


def joint_command_values(names, efforts):
    """{command topic: value} of a joint command's joint names and efforts [N m].

    ValueError (one line) when the names and efforts do not pair up, or a name is not one of
    :data:`JOINT_COMMANDS` or comes twice.  Values are checked where they are applied.
    """
    names, efforts = list(names), list(efforts)
    allowed = ', '.join(JOINT_COMMANDS)
    if not names or len(efforts) != len(names):
        raise ValueError(f'{len(names)} joint names and {len(efforts)} efforts: a joint '
                         f'command gives one effort for each of some of {allowed}')
    for name in names:
        if name not in JOINT_COMMANDS:
            raise ValueError(f'no actuated joint {name!r}; the joints are {allowed}')
    if len(set(names)) < len(names):
        raise ValueError(f'a joint is named twice in {names}')
    return {JOINT_COMMANDS[name]: float(value) for name, value in zip(names, efforts)}


def torques_from_commands(roll_torque, rear_wheel_torque, steer_torque):
    """Moore torques (T4, T6, T7) [N m] from the ROS command topics' values.

    ``roll_torque`` is about x forward (= a1): T4 = +cmd; ``rear_wheel_torque`` positive
    drives forward: T6 = -cmd; ``steer_torque`` positive steers left: T7 = -cmd.
    """
    return float(roll_torque), -float(rear_wheel_torque), -float(steer_torque)


def commands_from_torques(roll_torque, rear_wheel_torque, steer_torque):
    """Inverse of :func:`torques_from_commands`: ROS command values from (T4, T6, T7)."""
    return float(roll_torque), -float(rear_wheel_torque), -float(steer_torque)


def state_to_ros(q, u):
    """Return (positions, velocities) of :data:`STATE_NAMES` with ROS signs (8 each)."""
    return (np.asarray(q, dtype=float) * _STATE_SIGN_VECTOR,
            np.asarray(u, dtype=float) * _STATE_SIGN_VECTOR)


def state_efforts(roll_torque, rear_wheel_torque, steer_torque):
    """Applied torque [N m] on each :data:`STATE_NAMES` coordinate, ROS signs, from T4, T6, T7.

    The roll torque acts on roll, the rear wheel torque on rear_wheel, the steer torque on
    steer; the other coordinates have no actuator (0).  Signs as the coordinates' (so the
    rear wheel and steer entries equal the joint_states efforts).
    """
    moore = dict.fromkeys(STATE_NAMES, 0.0)
    moore['roll'], moore['rear_wheel'], moore['steer'] = (
        float(roll_torque), float(rear_wheel_torque), float(steer_torque))
    return np.array([STATE_SIGNS[name] * moore[name] for name in STATE_NAMES])


def initial_conditions_to_moore(speed, roll, steer, roll_rate, steer_rate, yaw, x, y):
    """Keyword arguments of ``Simulator.reset`` from ROS-signed initial conditions.

    speed [m/s] is the forward speed (sign-free); roll and roll_rate keep their sign; steer,
    steer_rate, yaw and y change sign (see the mapping table).
    """
    return {'speed': float(speed), 'roll': float(roll), 'steer': -float(steer),
            'roll_rate': float(roll_rate), 'steer_rate': -float(steer_rate),
            'yaw': -float(yaw), 'x': float(x), 'y': -float(y)}


# ------------------------------------------------------------------------------------------
# marker geometry (ROS frame)

def cylinder_between(start, end):
    """Pose of a cylinder marker from ``start`` to ``end`` (ROS points).

    Returns (centre (3,), quaternion (x, y, z, w), length): the marker's local z axis (its
    axis of symmetry) is rotated onto ``end - start`` by the shortest rotation.
    """
    start = np.asarray(start, dtype=float)
    end = np.asarray(end, dtype=float)
    d = end - start
    length = float(np.linalg.norm(d))
    centre = 0.5 * (start + end)
    if length == 0.0:
        return centre, np.array([0.0, 0.0, 0.0, 1.0]), 0.0
    d = d / length
    # Shortest rotation from z = (0, 0, 1) to d: axis z x d, half-angle quaternion.
    w = 1.0 + d[2]
    if w < 1e-12:  # d = -z: half turn about x
        return centre, np.array([1.0, 0.0, 0.0, 0.0]), length
    q = np.array([-d[1], d[0], 0.0, w])
    return centre, q / np.linalg.norm(q), length


def wheel_marker_rotation(wheel_rotation_ros):
    """Rotation of a wheel's cylinder marker: the marker's z axis along the wheel's axle.

    ``wheel_rotation_ros`` is the ROS rotation of the wheel frame (its second column is the
    axle); the result is ``R Rx(-pi/2)``, so the marker's local z is that column and the
    marker's local x stays the wheel's x (the cylinder turns with the wheel).
    """
    return np.asarray(wheel_rotation_ros, dtype=float) @ rot_x(-math.pi / 2.0)


# ------------------------------------------------------------------------------------------
# the sign convention of the user surface (summaries, analysis, DataFrames, figures)

#: The sign conventions a user may ask for: ``'rep103'`` (the package's, every topic's and
#: every CLI input's: y left, yaw, steer and their rates positive to the left, forward
#: wheel rolling positive, the command topics' torque signs) and ``'model'`` (Moore 2012,
#: z down: y right, yaw and steer positive to the right, T6 positive brakes).
SIGNS = ('rep103', 'model')
#: How each convention is named in text, labels and JSON.
SIGN_NAMES = {'rep103': 'REP-103', 'model': 'model (Moore 2012)'}
#: The torques (T4, T6, T7) as columns: REP-103 uses the command topics' names and signs.
TORQUE_NAMES = {'rep103': ('roll_torque', 'rear_wheel_torque', 'steer_torque'),
                'model': ('T4', 'T6', 'T7')}
_TORQUE_SIGN_VECTOR = np.array([1.0, -1.0, -1.0])


def check_signs(signs):
    """Return ``signs`` if it is one of :data:`SIGNS`; else ValueError saying what is allowed."""
    if signs not in SIGNS:
        raise ValueError(f"signs must be 'rep103' (REP-103, the default: y, yaw and steer "
                         f"positive to the left) or 'model' (Moore 2012: positive to the "
                         f'right), got {signs!r}')
    return signs


def state_names(signs):
    """The 16 names of the coordinates and speeds in a convention: REP-103 the ``state``
    topic's (``x`` .. ``front_wheel``, ``x_rate`` .. ``front_wheel_rate``), model Moore's own
    symbols (``q1`` .. ``q8``, ``u1`` .. ``u8``), so that a column or a key says which."""
    if check_signs(signs) == 'model':
        return tuple(f'q{i}' for i in range(1, 9)) + tuple(f'u{i}' for i in range(1, 9))
    return STATE_NAMES + tuple(f'{name}_rate' for name in STATE_NAMES)


def signed_state(q, u, signs):
    """{name: value} of the coordinates q1..q8 and speeds u1..u8 (Moore, arrays ``(..., 8)``;
    floats for one state) in ``signs`` (names of :func:`state_names`; REP-103 values are
    ``STATE_SIGNS`` times the model's, as on the ``state`` topic)."""
    q, u = np.asarray(q, dtype=float), np.asarray(u, dtype=float)
    if check_signs(signs) == 'rep103':
        q, u = q * _STATE_SIGN_VECTOR, u * _STATE_SIGN_VECTOR
    values = [q[..., i] for i in range(8)] + [u[..., i] for i in range(8)]
    if q.ndim == 1:   # one state: floats
        values = [float(v) for v in values]
    return dict(zip(state_names(signs), values))


def signed_torques(torques, signs):
    """{name: value} of the torques (T4, T6, T7) [N m] (Moore, an array ``(..., 3)``) in
    ``signs`` (:data:`TORQUE_NAMES`; REP-103 the command topics' signs: T4, -T6, -T7)."""
    torques = np.asarray(torques, dtype=float)
    if check_signs(signs) == 'rep103':
        torques = torques * _TORQUE_SIGN_VECTOR
    values = [torques[..., i] for i in range(3)]
    if torques.ndim == 1:
        values = [float(v) for v in values]
    return dict(zip(TORQUE_NAMES[signs], values))
