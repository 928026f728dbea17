"""Tests of bicycle_sim.ros_conventions: the Moore (z down) <-> ROS REP-103 (z up) mapping.

Physical checks use the Simulator: each sign is tied to something visible (which way the
bicycle leans, where the front wheel points, which way it accelerates), not to the formula.
"""

import math

import numpy as np
import pytest

from bicycle_sim import Simulator
from bicycle_sim.dynamics.names import COORDINATE_NAMES
from bicycle_sim.interface import conventions as rc

UP = np.array([0.0, 0.0, 1.0])


@pytest.fixture(scope='module')
def sim():
    return Simulator()


def random_rotations(n, seed=1):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        q = rng.normal(size=4)
        out.append(rc.rotation_from_quaternion(q))
    return out


# ------------------------------------------------------------------------------------------
# frames

def test_position_conversion_flips_y_and_z_and_is_its_own_inverse():
    p = np.array([1.0, 2.0, -3.0])
    assert rc.position_to_ros(p).tolist() == [1.0, -2.0, 3.0]
    assert np.array_equal(rc.position_to_ros(rc.position_to_ros(p)), p)
    points = np.arange(12.0).reshape(4, 3)
    assert rc.position_to_ros(points).shape == (4, 3)


def test_rotation_conversion_is_a_similarity_by_a_half_turn_about_x():
    assert np.linalg.det(rc.S) == pytest.approx(1.0)     # a proper rotation
    for R in random_rotations(20):
        Rr = rc.rotation_to_ros(R)
        assert np.allclose(Rr @ Rr.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(Rr) == pytest.approx(1.0)
        assert np.allclose(rc.rotation_to_ros(Rr), R, atol=1e-15)
        # Rotating a vector then converting == converting then rotating.
        v = np.array([0.3, -1.2, 0.7])
        assert np.allclose(rc.position_to_ros(R @ v), Rr @ rc.position_to_ros(v), atol=1e-12)


def test_a_pure_yaw_left_in_ros_is_a_negative_moore_yaw():
    a = 0.4
    ros = rc.rotation_to_ros(rc.rot_z(-a))      # Moore yaw -a about n3 (down)
    assert np.allclose(ros, rc.rot_z(a), atol=1e-15)
    heading = ros @ np.array([1.0, 0.0, 0.0])
    assert heading[1] > 0.0                       # points to the left (ROS +y)


def test_moore_roll_right_is_a_positive_ros_roll():
    # Both frames share the forward axis, so a roll is the same rotation in both: positive
    # roll leans the bicycle to the right in Moore (towards +n2) AND in ROS (towards -y).
    phi = 0.2
    moore_up = rc.rot_x(phi) @ np.array([0.0, 0.0, -1.0])
    assert moore_up[1] > 0.0                      # towards n2 = right
    ros = rc.rotation_to_ros(rc.rot_x(phi))
    assert np.allclose(ros, rc.rot_x(phi), atol=1e-15)
    assert (ros @ UP)[1] < 0.0                    # towards -y = right


def test_pitch_changes_sign():
    assert np.allclose(rc.rotation_to_ros(rc.rot_y(0.3)), rc.rot_y(-0.3), atol=1e-15)


def test_quaternions_round_trip_and_match_known_values():
    for R in random_rotations(50, seed=2) + [rc.rot_x(math.pi), rc.rot_y(math.pi),
                                             rc.rot_z(math.pi), np.eye(3)]:
        q = rc.quaternion_from_rotation(R)
        assert q[3] >= 0.0
        assert np.linalg.norm(q) == pytest.approx(1.0)
        assert np.allclose(rc.rotation_from_quaternion(q), R, atol=1e-12)
    a = 0.7
    assert np.allclose(rc.quaternion_from_rotation(rc.rot_z(a)),
                       [0.0, 0.0, math.sin(a / 2), math.cos(a / 2)], atol=1e-15)
    assert np.allclose(rc.quaternion_from_rotation(rc.rot_x(a)),
                       [math.sin(a / 2), 0.0, 0.0, math.cos(a / 2)], atol=1e-15)


def test_yaw_roll_pitch_inverts_the_model_sequence():
    for yaw, roll, pitch in [(0.3, -0.2, 0.35), (-2.5, 0.9, -0.4), (3.0, 0.0, 1.2)]:
        R = rc.rot_z(yaw) @ rc.rot_x(roll) @ rc.rot_y(pitch)
        assert np.allclose(rc.yaw_roll_pitch(R), (yaw, roll, pitch), atol=1e-12)


# ------------------------------------------------------------------------------------------
# base_link pose from the simulator

def test_upright_nominal_bicycle_has_the_identity_pose(sim):
    sim.reset(speed=4.6)
    pitch0 = sim.q[4]
    assert pitch0 == pytest.approx(math.pi / 10, abs=1e-3)   # the steer axis tilt
    R = rc.base_rotation(sim.body_poses()['rear_frame'][1], pitch0)
    assert np.allclose(R, np.eye(3), atol=1e-12)
    assert np.allclose(rc.quaternion_from_rotation(R), [0, 0, 0, 1], atol=1e-12)
    assert np.allclose(rc.position_to_ros(sim.points()['rear_contact']), 0.0, atol=1e-12)
    # The wheel centres are above the ground (+z) in ROS, the front one ahead (+x).
    points = {k: rc.position_to_ros(v) for k, v in sim.points().items()}
    assert points['rear_wheel_centre'][2] == pytest.approx(sim.parameters['rr'])
    assert points['front_wheel_centre'][2] == pytest.approx(sim.parameters['rf'])
    assert points['front_contact'][0] > 1.0


def test_model_rear_frame_rotation_is_yaw_roll_pitch(sim):
    sim.reset(speed=3.0, roll=0.25, steer=0.2, yaw=0.6)
    q = sim.q
    R = sim.body_poses()['rear_frame'][1]
    assert np.allclose(R, rc.rot_z(q[2]) @ rc.rot_x(q[3]) @ rc.rot_y(q[4]), atol=1e-12)


def test_initial_conditions_in_ros_signs_give_the_same_ros_pose(sim):
    pitch0 = Simulator().q[4]
    kwargs = rc.initial_conditions_to_moore(speed=2.0, roll=0.1, steer=0.05, roll_rate=0.0,
                                            steer_rate=0.0, yaw=0.3, x=1.0, y=2.0)
    assert kwargs['yaw'] == -0.3 and kwargs['y'] == -2.0 and kwargs['steer'] == -0.05
    assert kwargs['roll'] == 0.1
    sim.reset(**kwargs)
    R = rc.base_rotation(sim.body_poses()['rear_frame'][1], pitch0)
    yaw, roll, pitch = rc.yaw_roll_pitch(R)
    assert yaw == pytest.approx(0.3, abs=1e-12)
    assert roll == pytest.approx(0.1, abs=1e-12)
    assert pitch == pytest.approx(-(sim.q[4] - pitch0), abs=1e-12)
    lean = R.T @ rc.rotation_to_ros(np.eye(3)) @ UP   # world up in the body frame
    assert lean[1] > 0.0       # world up is to the body's left: the bicycle leans right
    assert np.allclose(rc.position_to_ros(sim.points()['rear_contact'])[:2], [1.0, 2.0])


def test_state_signs_match_the_ros_pose(sim):
    sim.reset(speed=4.0, roll=0.15, steer=-0.1, yaw=-0.5, roll_rate=0.3)
    sim.step(200)
    positions, velocities = rc.state_to_ros(sim.q, sim.u)
    named = dict(zip(rc.STATE_NAMES, positions))
    assert rc.STATE_NAMES == COORDINATE_NAMES
    pitch0 = Simulator().q[4]
    R = rc.rotation_to_ros(sim.body_poses()['rear_frame'][1])
    yaw, roll, pitch = rc.yaw_roll_pitch(R)
    assert (named['yaw'], named['roll'], named['pitch']) == pytest.approx((yaw, roll, pitch))
    p = rc.position_to_ros(sim.points()['rear_contact'])
    assert (named['x'], named['y']) == pytest.approx((p[0], p[1]))
    joints = rc.joint_positions(sim.q)
    assert (named['rear_wheel'], named['steer'], named['front_wheel']) == tuple(joints)
    assert velocities[5] == pytest.approx(rc.joint_velocities(sim.u)[0])
    assert pitch0 > 0.0


def test_rear_frame_angular_velocity_matches_the_rotation_rate(sim):
    sim.reset(speed=4.0, roll=0.2, steer=0.1, roll_rate=0.8, steer_rate=-0.5, yaw=1.0)
    sim.step(300)
    R, states = [], []
    for _ in range(3):
        R.append(sim.body_poses()['rear_frame'][1])
        states.append((sim.q, sim.u))
        sim.step(1)
    # Central difference around the middle sample: W = R' R^T is skew(omega).
    W = (R[2] - R[0]) / (2 * sim.dt) @ R[1].T
    omega_fd = np.array([W[2, 1], W[0, 2], W[1, 0]])
    q, u = states[1]
    omega = rc.rear_frame_angular_velocity(q[2], q[3], u[2], u[3], u[4])
    assert np.linalg.norm(omega) > 0.5
    assert np.allclose(omega, omega_fd, atol=1e-5)
    # In ROS components it is the same vector converted (S is a proper rotation).
    Rb = rc.rotation_to_ros(R[1])
    lin, ang = rc.base_twist(Rb, [1.0, 0.0, 0.0], rc.position_to_ros(omega))
    assert np.allclose(Rb @ ang, rc.position_to_ros(omega))
    assert np.allclose(Rb @ lin, [1.0, 0.0, 0.0])


def test_odometry_twist_of_the_straight_running_bicycle(sim):
    sim.reset(speed=4.6)
    q, u = sim.q, sim.u
    pitch0 = q[4]
    R = rc.base_rotation(sim.body_poses()['rear_frame'][1], pitch0)
    v = rc.position_to_ros([u[0], u[1], 0.0])
    w = rc.position_to_ros(rc.rear_frame_angular_velocity(q[2], q[3], u[2], u[3], u[4]))
    lin, ang = rc.base_twist(R, v, w)
    assert np.allclose(lin, [4.6, 0.0, 0.0], atol=1e-9)
    assert np.allclose(ang, 0.0, atol=1e-9)


# ------------------------------------------------------------------------------------------
# joints and torques

def test_forward_rolling_has_positive_ros_wheel_velocities(sim):
    sim.reset(speed=4.6)
    p = sim.parameters
    v = rc.joint_velocities(sim.u)
    assert v[0] == pytest.approx(4.6 / p['rr'], rel=1e-9)
    assert v[2] == pytest.approx(4.6 / p['rf'], rel=1e-9)
    assert v[1] == 0.0
    sim.step(100)
    assert rc.joint_positions(sim.q)[0] == pytest.approx(0.1 * 4.6 / p['rr'], rel=1e-6)
    assert rc.JOINT_NAMES == ('rear_wheel_joint', 'steer_joint', 'front_wheel_joint')


def test_a_positive_steer_joint_points_the_front_wheel_left(sim):
    kwargs = rc.initial_conditions_to_moore(speed=0.0, roll=0.0, steer=0.2, roll_rate=0.0,
                                            steer_rate=0.0, yaw=0.0, x=0.0, y=0.0)
    sim.reset(**kwargs)
    assert rc.joint_positions(sim.q)[1] == pytest.approx(0.2)
    front = rc.rotation_to_ros(sim.body_poses()['front_wheel'][1])
    heading = front @ np.array([1.0, 0.0, 0.0])
    assert heading[1] > 0.05          # to the left
    contact = rc.position_to_ros(sim.points()['front_contact'])
    centre = rc.position_to_ros(sim.points()['front_wheel_centre'])
    assert contact[2] == pytest.approx(0.0, abs=1e-9) and centre[2] > 0.0


def test_command_signs_accelerate_the_bicycle_the_ros_way(sim):
    # Steer command +1 N m (left) at rest upright: the steer joint accelerates positively.
    sim.reset(speed=0.0)
    t4, t6, t7 = rc.torques_from_commands(0.0, 0.0, 1.0)
    assert (t4, t6, t7) == (0.0, -0.0, -1.0)
    ud = sim.accelerations(roll_torque=t4, rear_wheel_torque=t6, steer_torque=t7)
    assert rc.joint_velocities(ud)[1] > 0.0
    # Rear wheel command +10 N m: drives forward (wheel and contact speed accelerate forward).
    t4, t6, t7 = rc.torques_from_commands(0.0, 10.0, 0.0)
    ud = sim.accelerations(roll_torque=t4, rear_wheel_torque=t6, steer_torque=t7)
    assert rc.joint_velocities(ud)[0] > 0.0
    # Roll command +5 N m (about x forward): leans the bicycle right = positive ROS roll.
    t4, t6, t7 = rc.torques_from_commands(5.0, 0.0, 0.0)
    ud = sim.accelerations(roll_torque=t4, rear_wheel_torque=t6, steer_torque=t7)
    assert ud[3] > 0.0
    sim.step(50, roll_torque=t4)
    R = rc.rotation_to_ros(sim.body_poses()['rear_frame'][1])
    assert (R @ UP)[1] < 0.0          # the frame's up axis tilts to -y: right


def test_efforts_have_the_sign_of_the_joints_and_round_trip_the_commands():
    for cmd in [(1.0, 2.0, 3.0), (-0.5, -4.0, 0.25)]:
        t4, t6, t7 = rc.torques_from_commands(*cmd)
        assert rc.commands_from_torques(t4, t6, t7) == cmd
        assert rc.joint_efforts(t6, t7).tolist() == [cmd[1], cmd[2], 0.0]


# ------------------------------------------------------------------------------------------
# markers

def test_cylinder_between_points_its_axis_along_the_segment():
    for a, b in [([0, 0, 0], [1, 2, 3]), ([1, 1, 1], [1, 1, 0]), ([0, 0, 0], [0, 0, 2]),
                 ([0.3, -0.2, 0.1], [-1.0, 0.5, 0.2])]:
        centre, q, length = rc.cylinder_between(a, b)
        d = np.subtract(b, a)
        assert length == pytest.approx(np.linalg.norm(d))
        assert np.allclose(centre, np.add(a, b) / 2)
        assert np.allclose(rc.rotation_from_quaternion(q) @ UP, d / length, atol=1e-12)
    centre, q, length = rc.cylinder_between([0, 0, 0], [0, 0, 0])
    assert length == 0.0 and q.tolist() == [0, 0, 0, 1]


def test_wheel_marker_axis_is_the_axle(sim):
    sim.reset(speed=4.0, roll=0.3, steer=0.2, yaw=0.5)
    for body in ('rear_wheel', 'front_wheel'):
        R = rc.rotation_to_ros(sim.body_poses()[body][1])
        M = rc.wheel_marker_rotation(R)
        assert np.allclose(M @ UP, R[:, 1], atol=1e-12)
        assert np.allclose(M[:, 0], R[:, 0], atol=1e-12)


def test_the_mapping_table_documents_every_joint_and_command():
    doc = rc.__doc__
    for word in ('rear_wheel_joint', 'steer_joint', 'front_wheel_joint', 'roll_torque',
                 'rear_wheel_torque', 'steer_torque', 'yaw', 'roll', 'pitch', 'S R S'):
        assert word in doc


def test_state_efforts_use_the_coordinates_signs():
    efforts = rc.state_efforts(1.0, 2.0, 3.0)   # Moore T4, T6, T7
    named = dict(zip(rc.STATE_NAMES, efforts))
    assert named['roll'] == 1.0                  # roll keeps its sign
    assert named['rear_wheel'] == -2.0 and named['steer'] == -3.0   # as joint_states
    assert [named[n] for n in ('x', 'y', 'yaw', 'pitch', 'front_wheel')] == [0.0] * 5
    np.testing.assert_array_equal(efforts[[5, 6]], rc.joint_efforts(2.0, 3.0)[:2])
