"""The numbers of the state topics, fast and bit for bit as the message objects get them
(ROS-free).

:meth:`bicycle_sim.ros.messages.BicycleMessages.update_messages` fills the state messages with
the functions of :mod:`bicycle_sim.interface.conventions` and
:mod:`bicycle_sim.interface.robot`, one small NumPy array at a time (hundreds of NumPy calls).
:class:`StateValues` computes the same numbers with about twenty NumPy calls and Python
floats:

* what those functions compute element by element (sign changes, sums, products, quotients,
  square roots, ``math.sin``/``math.cos``) is done on Python floats, the same IEEE operations
  in the same order, so the results are the same;
* what goes through BLAS (the general 3x3 matrix products, ``np.linalg.norm``'s dot products,
  the twist's matrix-vector products) stays NumPy, on arrays of the same shape and layout:
  the products of all the matrices at once (``np.matmul`` of stacks runs the 2-D kernel on
  each), the norms at once (``np.vecdot`` runs the dot kernel on each row), the twist's two
  products as they were;
* matrix products whose every element has at most one nonzero term (``S R S``, the product
  of two elementary rotations) are exact; BLAS sums them from 0.0, so an element that is
  zero comes out +0.0: here ``x + 0.0`` does the same.

``test/test_fast_messages.py`` checks the equality (every field, exactly) on general states.
"""

import math
import operator

import numpy as np

from bicycle_sim.dynamics import names
from bicycle_sim.interface import conventions as rc
from bicycle_sim.interface.robot import rpy_matrix

# Rows of Simulator.geometry(): points and body frames.
_REAR_CENTRE, _REAR_MASS, _STEER_POINT, _FRONT_CENTRE, _FRONT_MASS = 1, 2, 3, 4, 5
_REAR_FRAME, _REAR_WHEEL, _FRONT_FRAME, _FRONT_WHEEL = 0, 1, 2, 3
_RXM = rc.rot_x(-math.pi / 2.0).ravel().tolist()    # conventions.wheel_marker_rotation
_IDENTITY = np.eye(3).ravel().tolist()
#: The signs of the state topic, in STATE_NAMES order.
_STATE_SIGNS = [rc.STATE_SIGNS[name] for name in rc.STATE_NAMES]


def _to_ros(m):
    """``S m S`` of a flat 3x3 matrix (conventions.rotation_to_ros), zeros +0.0."""
    a, b, c, d, e, f, g, h, i = m
    return [a + 0.0, -b + 0.0, -c + 0.0, -d + 0.0, e + 0.0, f + 0.0, -g + 0.0, h + 0.0,
            i + 0.0]


def _unnormalised(m):
    """conventions.quaternion_from_rotation of a flat 3x3 matrix before the normalisation."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    trace = r00 + r11 + r22
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        return [(r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s, 0.25 * s]
    if r00 > r11 and r00 > r22:
        s = 2.0 * math.sqrt(1.0 + r00 - r11 - r22)
        return [0.25 * s, (r01 + r10) / s, (r02 + r20) / s, (r21 - r12) / s]
    if r11 > r22:
        s = 2.0 * math.sqrt(1.0 + r11 - r00 - r22)
        return [(r01 + r10) / s, 0.25 * s, (r12 + r21) / s, (r02 - r20) / s]
    s = 2.0 * math.sqrt(1.0 + r22 - r00 - r11)
    return [(r02 + r20) / s, (r12 + r21) / s, 0.25 * s, (r10 - r01) / s]


def _ros(p, i):
    """conventions.position_to_ros of the point at ``p[i:i + 3]``."""
    return [p[i], -p[i + 1], -p[i + 2]]


class StateValues:
    """The numbers of the state topics of one bicycle (see the module docstring).

    ``robot`` is the :class:`bicycle_sim.interface.robot.RobotModel`, ``d2`` the length of
    the steer tube marker.
    """

    def __init__(self, robot, d2):
        self.robot = robot
        self._d2 = float(d2)
        self._minus_rr = -robot.parameters['rr']
        self._ry0 = rc.rot_y(-robot.nominal_pitch)
        self._ry0_flat = self._ry0.ravel().tolist()
        moving = robot.joints[:len(rc.JOINT_NAMES)]
        self._rpy = [x for joint in moving for x in rpy_matrix(joint.rpy).ravel().tolist()]
        self._axes = []
        for joint in moving:   # robot.axis_rotation's I, K and K @ K, element by element
            k = np.asarray(joint.axis, dtype=float)
            K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
            self._axes.append(list(zip(_IDENTITY, K.ravel().tolist(),
                                       (K @ K).ravel().tolist())))
        self._signs = _STATE_SIGNS * 2
        #: conventions.state_efforts: sign * 0.0 where nothing acts; the actuated entries.
        self._efforts = [s * 0.0 for s in _STATE_SIGNS]
        self._actuated = [(rc.STATE_NAMES.index(name), rc.STATE_SIGNS[name])
                          for name in ('roll', 'rear_wheel', 'steer')]
        self._sign_flip = np.array([[1.0, -1.0, -1.0], [-1.0, 1.0, 1.0], [-1.0, 1.0, 1.0]])

    def compute(self, q, u, torques, P, R):
        """The numbers of the state topics at coordinates ``q``, speeds ``u``, torques (by
        name), points ``P`` (7, 3) and rotations ``R`` (4, 3, 3) (``Simulator.geometry()``).

        Returns lists: joint_states (positions, velocities, efforts: 9), state (24), the
        base_link pose (position, quaternion: 7), the odometry twist (linear, angular: 6),
        the markers (positions and orientations of the wheels, spokes and frame members,
        7 x 7, then the positions of the mass centres, 4 x 3: 61), the frame members' lengths
        (their scale z: 3) and the moving joints' rotations (3 x 4: their translations are
        fixed).
        """
        q, u, P, R = q.tolist(), u.tolist(), P.ravel().tolist(), R.ravel().tolist()
        joints, state = self._joints_state(q, u, torques)
        angles = joints[:3]

        # Every general 3x3 product at once: the base rotation, the moving joints, the wheel
        # markers, and the first product of RobotModel.base_rotation(q).
        rot_rear = _to_ros(R[9 * _REAR_WHEEL:9 * _REAR_WHEEL + 9])
        rot_front = _to_ros(R[9 * _FRONT_WHEEL:9 * _FRONT_WHEEL + 9])
        roll_frame = self._roll_frame(q)
        c, s = math.cos(q[names.PITCH]), math.sin(q[names.PITCH])
        axes = []
        for elements, angle in zip(self._axes, angles):   # robot.axis_rotation
            sa, ca = math.sin(angle), 1.0 - math.cos(angle)
            axes += [(i + sa * k) + ca * kk for i, k, kk in elements]
        products = np.matmul(
            np.array(R[:9] + self._rpy + rot_rear + rot_front + roll_frame).reshape(7, 3, 3),
            np.array(self._ry0_flat + axes + _RXM + _RXM
                     + [c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c]).reshape(7, 3, 3))
        flat = products[:6].ravel().tolist()
        twist = self._twist(q, u, products[6], roll_frame)

        ends, centres, quats, lengths = self._tubes(P, R)
        quats = self._normalise([_unnormalised(_to_ros(flat[:9]))] + [
            _unnormalised(flat[i:i + 9]) for i in range(9, 54, 9)] + [
            _unnormalised(rot_rear), _unnormalised(rot_front)] + quats)
        base = ends[0] + quats[0]
        return (joints, state, base, twist, self._markers(ends, centres, quats, P),
                [max(length, 1e-3) for length in lengths], quats[1] + quats[2] + quats[3])

    def joints_state(self, q, u, torques):
        """Only the numbers of joint_states (9) and state (24), as :meth:`compute` gives
        them (without the geometry)."""
        return self._joints_state(q.tolist(), u.tolist(), torques)

    def _joints_state(self, q, u, torques):
        t4, t6, t7 = (float(torques['roll_torque']), float(torques['rear_wheel_torque']),
                      float(torques['steer_torque']))
        # conventions.joint_positions / joint_velocities (q's indices for both) / efforts
        joints = [-1.0 * q[names.REAR_WHEEL], -1.0 * q[names.STEER], -1.0 * q[names.FRONT_WHEEL],
                  -1.0 * u[names.REAR_WHEEL], -1.0 * u[names.STEER], -1.0 * u[names.FRONT_WHEEL],
                  -t6, -t7, 0.0]
        efforts = self._efforts[:]
        for (index, sign), torque in zip(self._actuated, (t4, t6, t7)):
            efforts[index] = sign * torque
        return joints, list(map(operator.mul, q + u, self._signs)) + efforts

    @staticmethod
    def _roll_frame(q):
        """``rot_z(yaw) @ rot_x(roll)`` (every element one product: exact), flat."""
        cz, sz = math.cos(q[names.YAW]), math.sin(q[names.YAW])
        cx, sx = math.cos(q[names.ROLL]), math.sin(q[names.ROLL])
        return [cz + 0.0, -sz * cx + 0.0, -sz * -sx + 0.0, sz + 0.0, cz * cx + 0.0,
                cz * -sx + 0.0, 0.0, sx + 0.0, cx + 0.0]

    def _twist(self, q, u, rear, roll_frame):
        """RobotModel.base_velocity(q, u) (flat, 6) from ``rear`` = rot_z rot_x rot_y(q5)."""
        yaw, roll = q[names.YAW], q[names.ROLL]
        wz, wx, wp = u[names.YAW_RATE], u[names.ROLL_RATE], u[names.PITCH_RATE]
        cy, sy, cr, sr = math.cos(yaw), math.sin(yaw), math.cos(roll), math.sin(roll)
        b0, b1 = -sy * cr, cy * cr
        # conventions.rear_frame_angular_velocity: wz (0, 0, 1) + wx (cy, sy, 0) + w b, with
        # w 0 (the roll frame) and the pitch rate (the rear frame)
        a0, a1, a2 = ((wz * 0.0 + wx * cy) + 0.0 * b0, (wz * 0.0 + wx * sy) + 0.0 * b1,
                      (wz * 1.0 + wx * 0.0) + 0.0 * sr)
        w_rear = [(wz * 0.0 + wx * cy) + wp * b0, -((wz * 0.0 + wx * sy) + wp * b1),
                  -((wz * 1.0 + wx * 0.0) + wp * sr)]
        rr = self._minus_rr
        c0, c1, c2 = rr * roll_frame[2], rr * roll_frame[5], rr * roll_frame[8]
        velocity = [u[names.X_RATE] + (a1 * c2 - a2 * c1),
                    -(u[names.Y_RATE] + (a2 * c0 - a0 * c2)), -(0.0 + (a0 * c1 - a1 * c0))]
        rotation = np.add(np.multiply(rear @ self._ry0, self._sign_flip), 0.0)
        linear, angular = rc.base_twist(rotation, np.array(velocity), np.array(w_rear))
        return linear.tolist() + angular.tolist()

    def _tubes(self, P, R):
        """The marker points (rear wheel centre, steer axis point, fork top, front wheel
        centre: ROS), and conventions.cylinder_between's centres, quaternions (before the
        normalisation) and lengths of the three frame members."""
        d2 = self._d2
        i = 3 * _STEER_POINT
        e = 9 * _FRONT_FRAME
        fork_top = [P[i] + d2 * R[e + 2], P[i + 1] + d2 * R[e + 5], P[i + 2] + d2 * R[e + 8]]
        ends = [_ros(P, 3 * _REAR_CENTRE), _ros(P, i), _ros(fork_top, 0),
                _ros(P, 3 * _FRONT_CENTRE)]
        centres, directions = [], []
        for start, end in zip(ends, ends[1:]):
            directions += [end[0] - start[0], end[1] - start[1], end[2] - start[2]]
            centres.append([0.5 * (start[0] + end[0]), 0.5 * (start[1] + end[1]),
                            0.5 * (start[2] + end[2])])
        d = np.array(directions).reshape(3, 3)
        lengths = np.sqrt(np.vecdot(d, d)).tolist()
        quats = []
        for index, length in enumerate(lengths):
            if length == 0.0:
                quats.append(None)
                continue
            x, y, z = (directions[3 * index] / length, directions[3 * index + 1] / length,
                       directions[3 * index + 2] / length)
            w = 1.0 + z
            quats.append([-y, x, 0.0, w] if w >= 1e-12 else False)
        return ends, centres, quats, lengths

    @staticmethod
    def _normalise(quats):
        """Each quaternion divided by its norm, the first eight with w >= 0
        (quaternion_from_rotation), the three frame members' as they come (None: the
        zero-length member's identity, False: the half turn about x)."""
        flat = []
        for quat in quats:
            if quat:
                flat += quat
        given = np.array(flat).reshape(len(flat) // 4, 4)
        norms = np.sqrt(np.vecdot(given, given)).tolist()
        out, k = [], 0
        for index, quat in enumerate(quats):
            if not quat:
                out.append([0.0, 0.0, 0.0, 1.0] if quat is None else [1.0, 0.0, 0.0, 0.0])
                continue
            norm = norms[k]
            k += 1
            x, y, z, w = quat[0] / norm, quat[1] / norm, quat[2] / norm, quat[3] / norm
            out.append([-x, -y, -z, -w] if index < 8 and w < 0.0 else [x, y, z, w])
        return out

    @staticmethod
    def _markers(ends, centres, quats, P):
        """The markers' poses (the mass centres' orientation is fixed), flat."""
        rear, front = ends[0], ends[3]
        out = (rear + quats[4] + front + quats[5] + rear + quats[6] + front + quats[7]
               + centres[0] + quats[8] + centres[1] + quats[9] + centres[2] + quats[10])
        for row in (_REAR_MASS, _FRONT_MASS, _REAR_CENTRE, _FRONT_CENTRE):
            out += _ros(P, 3 * row)
        return out
