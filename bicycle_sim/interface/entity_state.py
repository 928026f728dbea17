"""The bicycle as a simulation_interfaces entity, ROS-free: base_link's twist and acceleration
observed in the fixed frame, and the state of a requested pose and twist.

``base_link`` is the rear frame at the rear wheel centre (:mod:`bicycle_sim.interface.robot`).
Its twist in the fixed frame (ROS odom components, as simulation_interfaces' EntityState
wants it) is the velocity of the rear wheel centre ``(u1, u2, 0) + w_B x (-rr b3)`` and the
rear frame's angular velocity ``u3 n3 + u4 a1 + u5 b2`` (Moore, converted by S); the
acceleration is their time derivative along q' = u, u' = the accelerations, computed by a
complex step (exact to rounding): :func:`base_twist` is written in NumPy so that it takes
complex q and u.

:func:`solve_state` inverts it: x, y, yaw and roll from the pose, the forward speed and roll
rate from the twist; the steer angle, steer rate and wheel angles are kept, the pitch, the
height and the dependent speeds solved from the constraints.  Yaw and roll are those of
base_link's y axis (the rear axle), which the pitch (a rotation about that axis) leaves
alone, so they are exact whatever pitch is given.  The pose's z and pitch, which nobody can
know without solving the constraints, are replaced by the solved ones when they are within
:data:`HEIGHT_TOLERANCE` and :data:`PITCH_TOLERANCE` of them (a pose further off is not one of
the bicycle on its wheels: ValueError).  The twist's entries the constraints fix (the yaw and
pitch rates, the axle's sideways and vertical velocity) must be given as they follow, within
:data:`TOLERANCE`; otherwise ValueError names it.
"""

import math

import numpy as np

from bicycle_sim.dynamics import names as n
from bicycle_sim.interface import conventions as rc

#: What solve_state compares with what the constraints give: m/s, rad/s of the twist, and the
#: quaternion's norm from 1.
TOLERANCE = 1e-6
#: How far [m] the pose's z may be from the solved rear axle height rr cos(roll).
HEIGHT_TOLERANCE = 0.1
#: How far [rad] the pose's pitch (about base_link's y) may be from the solved one: above the
#: largest base_link pitch within the default fall limits (0.14 rad at roll 0.785, steer 1.4),
#: so a pose built from yaw and roll alone (pitch 0) is always taken, and below the rear frame
#: pitch of ``state`` (0.314 upright), a frame mistaken for base_link's.
PITCH_TOLERANCE = 0.25
_SV = np.array([1.0, -1.0, -1.0])   # Moore N <-> ROS odom (conventions.S)


def _frames(yaw, roll):
    """Moore N components of a1 (heading), b2 (roll frame right), b3 (roll frame down)."""
    cy, sy, cr, sr = np.cos(yaw), np.sin(yaw), np.cos(roll), np.sin(roll)
    return (np.array([cy, sy, 0.0 * cy]), np.array([-sy * cr, cy * cr, sr]),
            np.array([sy * sr, -cy * sr, cr]))


def base_twist(q, u, rr):
    """(linear, angular): ROS odom components of the velocity of the rear wheel centre and the
    angular velocity of the rear frame, from Moore q, u (complex-safe, for complex steps)."""
    a1, b2, b3 = _frames(q[n.YAW], q[n.ROLL])
    w_roll = u[n.YAW_RATE] * np.array([0.0, 0.0, 1.0]) + u[n.ROLL_RATE] * a1
    linear = np.array([u[n.X_RATE], u[n.Y_RATE], 0.0 * u[n.X_RATE]]) + np.cross(
        w_roll, -rr * b3)
    return linear * _SV, (w_roll + u[n.PITCH_RATE] * b2) * _SV


def base_acceleration(q, u, ud, rr, h=1e-30):
    """(linear, angular) accelerations of :func:`base_twist` along q' = u, u' = ud: complex step
    (exact to rounding)."""
    linear, angular = base_twist(q + 1j * h * u, u + 1j * h * np.asarray(ud), rr)
    return linear.imag / h, angular.imag / h


def solve_state(scratch, q, u, position, quaternion, linear, angular, rr, nominal_pitch):
    """Moore (q, u) with base_link at ``position``, ``quaternion`` moving with ``linear``,
    ``angular`` (ROS odom), steer, steer rate and wheel angles from (q, u); the constraints
    solved on the Simulator ``scratch``.  ValueError says what cannot be honoured."""
    given = np.concatenate([position, quaternion, linear, angular])
    if not np.all(np.isfinite(given)):
        raise ValueError(f'the pose and twist must be finite, got {given.tolist()}')
    norm = float(np.linalg.norm(quaternion))
    if abs(norm - 1.0) > TOLERANCE:
        raise ValueError(f'pose.orientation has norm {norm:.9g}: give a unit quaternion '
                         f'(norm within {TOLERANCE:g} of 1)')
    yaw, roll, pitch = rc.yaw_roll_pitch(rc.rotation_from_quaternion(quaternion))
    if not abs(roll) < math.pi / 2.0:
        raise ValueError(f'the roll {roll:.9g} rad of pose.orientation must be in (-pi/2, pi/2)')
    height = rr * math.cos(roll)
    if abs(position[2] - height) > HEIGHT_TOLERANCE:
        raise ValueError(f'pose.position.z = {position[2]:.9g} m, but the rear axle of a wheel on '
                         f'the ground at roll {roll:.9g} rad is at rr cos(roll) = {height:.9g} m '
                         f'(z is solved: give it within {HEIGHT_TOLERANCE:g} m of that)')
    q, u = np.array(q, dtype=float), np.array(u, dtype=float)
    q[n.YAW] += math.remainder(-yaw - q[n.YAW], 2.0 * math.pi)   # the nearest turn
    q[n.ROLL] = roll
    a1, b2, b3 = _frames(q[n.YAW], roll)
    contact = np.asarray(position, dtype=float) * _SV + rr * b3
    q[n.X], q[n.Y] = contact[0], contact[1]
    # The rear frame's angular velocity is u3 n3 + u4 a1 + u5 b2 (Moore).
    rates = np.linalg.solve(np.column_stack([[0.0, 0.0, 1.0], a1, b2]),
                            np.asarray(angular, dtype=float) * _SV)
    u[n.ROLL_RATE] = rates[1]
    heading = a1 * _SV

    def trial(wheel_rate):   # the dependent entries are linear in the rear wheel rate
        u[n.REAR_WHEEL_RATE] = wheel_rate
        scratch.set_state(q, u)
        return scratch.q, scratch.u, base_twist(scratch.q, scratch.u, rr)[0] @ heading

    f0, f1 = trial(0.0)[2], trial(1.0)[2]
    if f1 == f0:
        raise ValueError('the forward speed cannot be set in this configuration')
    qs, us, _ = trial((np.dot(linear, heading) - f0) / (f1 - f0))
    expected = nominal_pitch - qs[n.PITCH]
    if abs(math.remainder(pitch - expected, 2.0 * math.pi)) > PITCH_TOLERANCE:
        raise ValueError(f'the pitch {pitch:.9g} rad of pose.orientation (about base_link y) is '
                         f'far from the one of the wheels on the ground at roll {roll:.9g} rad '
                         f'and steer {-qs[n.STEER]:.9g} rad: {expected:.9g} rad (the pitch is '
                         f'solved: give it within {PITCH_TOLERANCE:g} rad of that)')
    moving = base_twist(qs, us, rr)[0]
    if np.max(np.abs(moving - linear)) > TOLERANCE:
        raise ValueError(f'twist.linear {np.round(linear, 9).tolist()} m/s has a sideways or '
                         f'vertical velocity the rolling rear wheel cannot have: at that forward '
                         f'speed and roll rate the axle moves at {np.round(moving, 9).tolist()} '
                         f'm/s (give that within {TOLERANCE:g} m/s)')
    for index, speed, what in ((0, n.YAW_RATE, 'yaw rate (about z)'),
                               (2, n.PITCH_RATE, 'pitch rate (about base_link y)')):
        asked, follows = -rates[index], -us[speed]   # ROS signs
        if abs(asked - follows) > TOLERANCE:
            raise ValueError(f'twist.angular has the {what} {asked:.9g} rad/s, but the rolling '
                             f'constraints give {follows:.9g} rad/s with that forward speed, roll '
                             f'rate and steer rate (give that within {TOLERANCE:g} rad/s)')
    return qs, us
