"""The exact IMU values (bicycle_sim.dynamics.imu) against independent references.

References: gravity alone at rest (hand-built rotation Ry(pitch)); a steady turn found
numerically here (roll, steer, steer torque such that the independent accelerations vanish),
where the rear frame turns rigidly about a vertical axis, so the angular velocity is the yaw
rate about the vertical and the acceleration the centripetal one towards the turn centre
(from the contact velocity, by hand); along a general run, the second derivative of the
sensor point's position (the Simulator's geometry: rear wheel centre and rear frame rotation,
plus the offset) by an eighth-order central difference.  Tolerances as the issue asks: 1e-9
(rest, steady turn), 1e-6 m/s^2 (the difference, whose rounding is about 1e-9).
"""

import math

import numpy as np
import pytest

from bicycle_sim import Simulator
from bicycle_sim.dynamics.imu import DEFAULT_POSITION, ImuModel, sensor_rotation
from bicycle_sim.interface.conventions import rear_frame_angular_velocity, rot_x, rot_y, rot_z

G = 9.81


@pytest.fixture(scope='module')
def sim():
    return Simulator()


def _rear_rotation(q):
    return rot_z(q[2]) @ rot_x(q[3]) @ rot_y(q[4])


@pytest.mark.parametrize('position', [DEFAULT_POSITION, (-0.2, 0.15, 0.9), (0.0, 0.0, 0.0)])
def test_at_rest_the_specific_force_is_g_up(sim, position):
    sim.reset()
    imu = ImuModel(sim, position)
    omega, force = imu.measure()
    assert np.abs(omega).max() == 0.0
    # In the sensor frame (base_link axes, level when upright and straight): +g up.
    assert np.abs(force - [0.0, 0.0, G]).max() < 1e-9
    # In the rear frame C (Moore, z down, pitched by q5): g (sin q5, 0, -cos q5).
    _, f_c, ud = imu.rear_frame_values(sim.q, sim.u, (0.0, 0.0, 0.0))
    q5 = sim.q[4]
    assert np.abs(f_c - G * np.array([math.sin(q5), 0.0, -math.cos(q5)])).max() < 1e-9
    assert np.abs(ud).max() < 1e-12


def test_the_sensor_frame_is_the_rear_frame_turned_by_the_nominal_pitch(sim):
    p0 = sim.q[4]
    R = sensor_rotation(p0)
    assert np.abs(R @ R.T - np.eye(3)).max() < 1e-15 and abs(np.linalg.det(R) - 1) < 1e-15
    # c1 (forward, pitched down by p0 about c2) is (cos p0, 0, sin p0) in the sensor frame.
    assert np.abs(R @ [1.0, 0.0, 0.0] - [math.cos(p0), 0.0, math.sin(p0)]).max() < 1e-15


def _steady_turn(sim, roll, speed):
    """(steer, steer torque) of the steady turn at this roll and speed (Newton, numeric
    Jacobian): roll and steer accelerations zero with zero roll and steer rates."""
    x = np.array([-0.02 * np.sign(roll), 0.0])

    def residual(x):
        sim.reset(speed=speed, roll=roll, steer=x[0])
        ud = sim.accelerations(steer_torque=x[1])
        return np.array([ud[3], ud[6]])

    for _ in range(30):
        r = residual(x)
        if np.abs(r).max() < 1e-13:
            break
        J = np.empty((2, 2))
        for j, h in enumerate((1e-7, 1e-5)):
            dx = np.zeros(2)
            dx[j] = h
            J[:, j] = (residual(x + dx) - residual(x - dx)) / (2 * h)
        x = x - np.linalg.solve(J, r)
    sim.reset(speed=speed, roll=roll, steer=x[0])
    assert np.abs(residual(x)).max() < 1e-12
    return x


@pytest.mark.parametrize('roll, speed', [(0.05, 4.0), (-0.2, 6.0)])
def test_in_a_steady_turn_the_imu_reads_the_yaw_rate_and_centripetal_force(sim, roll, speed):
    steer, torque = _steady_turn(sim, roll, speed)
    imu = ImuModel(sim)
    omega, force = imu.measure(torques=(0.0, 0.0, torque))
    q, u = sim.q, sim.u
    ud = sim.accelerations(steer_torque=torque)
    assert np.abs(ud[[2, 3, 4, 5, 6]]).max() < 1e-11   # yaw, roll, pitch, wheel, steer
    yaw_rate = u[2]
    assert abs(yaw_rate) > 0.05 and abs(u[4]) < 1e-12
    to_sensor = imu.rotation @ _rear_rotation(q).T          # N components -> sensor
    w_n = np.array([0.0, 0.0, yaw_rate])
    assert np.abs(omega - to_sensor @ w_n).max() < 1e-9
    # The turn centre: the contact moves on a circle, v = W k x (r - c).
    k = np.array([0.0, 0.0, 1.0])
    contact = np.array([q[0], q[1], 0.0])
    v = np.array([u[0], u[1], 0.0])
    centre = contact + np.cross(k, v) / yaw_rate
    b3 = rot_z(q[2]) @ rot_x(q[3]) @ k
    point = contact - sim.parameters['rr'] * b3 + _rear_rotation(q) @ imu.offset
    d = point - centre
    d[2] = 0.0
    a = -yaw_rate ** 2 * d
    assert np.abs(force - to_sensor @ (a - G * k)).max() < 1e-9


def _point(sim, imu):
    P, R = sim.geometry()
    return P[1] + R[0] @ imu.offset


#: Eighth-order central second difference (offsets -4..4, times 1/h^2).
_D2 = np.array([-1 / 560, 8 / 315, -1 / 5, 8 / 5, -205 / 72, 8 / 5, -1 / 5, 8 / 315, -1 / 560])


@pytest.mark.parametrize('backend', ['compiled', 'numpy'])
def test_along_a_run_the_acceleration_is_the_second_derivative_of_the_position(backend):
    sim = Simulator(backend=backend)
    sim.reset(speed=4.0, roll=0.05, roll_rate=0.6, steer=-0.1, steer_rate=0.4, yaw=0.3)
    torques = dict(steer_torque=0.8, rear_wheel_torque=-2.0, roll_torque=1.5)
    moore = (1.5, -2.0, 0.8)
    imu = ImuModel(sim, (0.25, -0.1, 0.6))
    k = 2   # steps between samples: h = 2 ms
    h = k * sim.dt
    worst_a = worst_w = 0.0
    centres = (60, 180) if backend == 'compiled' else (40,)
    sim.step(centres[0] - 4 * k, **torques)
    for index, centre in enumerate(centres):
        if index:
            sim.step(centre - 4 * k - sim.steps, **torques)
        positions, values = [], None
        for j in range(9):
            if j:
                sim.step(k, **torques)
            positions.append(_point(sim, imu))
            if j == 4:
                q, u = sim.q, sim.u
                values = imu.measure(torques=moore)
        a = _D2 @ np.array(positions) / h ** 2
        to_sensor = imu.rotation @ _rear_rotation(q).T
        expected_force = to_sensor @ (a - [0.0, 0.0, G])
        w = rear_frame_angular_velocity(q[2], q[3], u[2], u[3], u[4])
        worst_a = max(worst_a, np.abs(values[1] - expected_force).max())
        worst_w = max(worst_w, np.abs(values[0] - to_sensor @ w).max())
        assert np.abs(a).max() > 0.2   # the point does accelerate
    assert worst_a < 1e-6, worst_a
    assert worst_w < 1e-12, worst_w


def test_both_backends_give_the_same_values():
    a, b = Simulator(), Simulator(backend='numpy')
    a.reset(speed=5.0, roll=0.1, roll_rate=-0.3, steer=0.2, steer_rate=1.0)
    b.set_state(a.q, a.u)
    for position in (DEFAULT_POSITION, (0.4, 0.2, -0.1)):
        va = ImuModel(a, position).measure(torques=(1.0, 2.0, 3.0))
        vb = ImuModel(b, position).measure(torques=(1.0, 2.0, 3.0))
        assert np.abs(np.concatenate(va) - np.concatenate(vb)).max() < 1e-11


def test_a_bad_position_is_refused_by_name(sim):
    with pytest.raises(ValueError, match='position must be 3 finite numbers'):
        ImuModel(sim, (0.0, math.nan, 0.0))
    with pytest.raises(ValueError, match='position must be 3 numbers'):
        ImuModel(sim, (0.0, 1.0))
