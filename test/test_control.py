"""The balance controller's design and law (ROS-free), closed in-process on the nonlinear model.

Tolerances: the linear model against bicycleparameters' independent Meijaard2007Model to 1e-10
(both are exact to rounding); the closed-loop runs use the issue's bounds (|roll| < 5 deg after
5 s of a 30 s run, speed within 0.1 m/s of the target after 10 s).
"""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from bicycle_sim import control, IntegrationError, Simulator
from bicycle_sim.dynamics.parameters import default_parameter_file

SPEEDS = (2.0, 3.0, 8.0)        # weave-unstable, weave-unstable, capsize-unstable
CONTROL_PERIOD = 0.01           # s: the simulator node's default state rate, 100 Hz
ROLL_BOUND = math.radians(5.0)


@pytest.fixture(scope='module')
def sim():
    return Simulator()


@pytest.fixture(scope='module')
def controller(sim):
    return control.controller_for(sim=sim, target_speed=SPEEDS[0])


def _meijaard_model():
    import yaml
    from bicycleparameters.models import Meijaard2007Model
    from bicycleparameters.parameter_sets import Meijaard2007ParameterSet
    with open(default_parameter_file()) as f:
        values = yaml.safe_load(f)['parameters']
    values['v'] = 1.0
    return Meijaard2007Model(Meijaard2007ParameterSet(values, True))


def test_linear_model_matches_bicycleparameters(sim):
    model = _meijaard_model()
    for v in (0.5, 2.0, 5.0, 8.0):
        A, B = control.linear_model(sim, v)
        A_ref, B_ref = model.form_state_space_matrices(v=v)
        np.testing.assert_allclose(A, A_ref, rtol=0, atol=1e-10)
        np.testing.assert_allclose(B, B_ref, rtol=0, atol=1e-12)


def test_speed_input_gain_is_the_inverse_effective_mass(sim):
    # Upright and straight, rear_wheel_torque T6 accelerates the whole bicycle through the
    # rear wheel: speed' = -T6 / (rr m_eff) with m_eff = m + IRyy / rr^2 + IFyy / rf^2.
    p = sim.parameters
    mass = p['mc'] + p['md'] + p['me'] + p['mf']
    m_eff = mass + p['id22'] / p['rr'] ** 2 + p['if22'] / p['rf'] ** 2
    for v in (1.0, 6.0):
        assert control.speed_input_gain(sim, v) == pytest.approx(-1.0 / (p['rr'] * m_eff),
                                                                 rel=1e-12)


def test_closed_loop_eigenvalues_are_in_the_left_half_plane(controller):
    schedule = controller.schedule
    assert len(schedule.speeds) == len(control.DEFAULT_SCHEDULE_SPEEDS)
    eig = schedule.closed_loop_eigenvalues()
    assert np.all(eig.real < -0.5), eig.real.max()


def test_interpolated_gains_are_stable_on_the_exact_model(sim, controller):
    # Between the design speeds (midpoints and the self-stability limits).
    speeds = controller.schedule.speeds
    for v in list(0.5 * (speeds[1:] + speeds[:-1])) + [4.29, 6.02]:
        A, B = control.linear_model(sim, v)
        K = controller.schedule.gain(v)
        assert np.linalg.eigvals(control.closed_loop_matrix(A, B[:, 1], K)).real.max() < -0.5


def test_sampled_loop_with_one_period_delay_is_stable(controller):
    # The node's situation: zero-order hold at 100 Hz, the torque computed from a state that
    # is up to one period old.  Discrete state (x_k, u_{k-1}).
    schedule = controller.schedule
    for A, B, K in zip(schedule.A, schedule.B, schedule.gains):
        M = expm(np.block([[A, B[:, 1:]], [np.zeros((1, 5))]]) * CONTROL_PERIOD)
        Ad, Bd = M[:4, :4], M[:4, 4:]
        F = np.block([[Ad, Bd], [-K[None, :], np.zeros((1, 1))]])
        assert np.abs(np.linalg.eigvals(F)).max() < 0.99


def test_steers_into_the_lean(controller):
    # Leaning right (positive roll, Moore) must steer right (positive T7): the gain is < 0.
    for v in SPEEDS:
        controller.reset()
        t7, _ = controller.update(0.01, 0.0, 0.0, 0.0, v, 0.0)
        assert t7 > 0


@pytest.mark.parametrize('speed', SPEEDS)
def test_uncontrolled_bicycle_falls(sim, speed):
    sim.reset(speed=speed, roll_rate=0.5)
    fell = False
    try:
        while sim.time < 30.0:
            sim.step(100)
            if abs(sim.q[3]) > math.radians(30):
                fell = True
                break
    except IntegrationError:
        fell = True
    assert fell, f'the uncontrolled bicycle did not fall in 30 s at {speed} m/s'


@pytest.mark.parametrize('delay_steps', [0, 20])
@pytest.mark.parametrize('speed', SPEEDS)
def test_controller_keeps_the_bicycle_upright(sim, controller, speed, delay_steps):
    # 100 Hz zero-order hold on the real nonlinear model; 20 steps = 20 ms of transport delay.
    controller.configure(target_speed=speed)
    controller.reset()
    sim.reset(speed=speed, roll_rate=0.5)
    run = control.simulate_closed_loop(sim, controller, 30.0, control_period=CONTROL_PERIOD,
                                       delay=delay_steps)
    t = run['time']
    assert not run['fell'] and t[-1] == pytest.approx(30.0 - CONTROL_PERIOD)
    assert sim.time == pytest.approx(30.0)
    assert np.abs(run['roll'][t >= 5.0]).max() < ROLL_BOUND
    assert np.abs(run['speed'][t >= 10.0] - speed).max() < 0.1
    assert np.abs(run['steer_torque']).max() <= controller.max_steer_torque
    assert np.abs(run['rear_wheel_torque']).max() <= controller.max_rear_wheel_torque
    # It does more than stay within the bounds: the disturbance has died out.
    assert abs(run['roll'][-1]) < 1e-4 and abs(run['speed'][-1] - speed) < 1e-3


def test_torque_limits_and_anti_windup(controller):
    controller.configure(max_steer_torque=2.0, max_rear_wheel_torque=5.0, target_speed=5.0)
    try:
        controller.reset()
        t7, t6 = controller.update(0.5, 0.0, 2.0, 0.0, 5.0, 0.0)
        assert abs(t7) == 2.0 and controller.saturated[0]
        # 10 s far below the target: the drive saturates (T6 = -5 drives forward) and the
        # integral stops growing at once.
        for _ in range(1000):
            t7, t6 = controller.update(0.0, 0.0, 0.0, 0.0, 1.0, 0.01)
        assert t6 == -5.0 and controller.saturated[1]
        assert controller.speed_integral < 0.02
        # Back at the target the drive leaves saturation immediately.
        _, t6 = controller.update(0.0, 0.0, 0.0, 0.0, 5.0, 0.01)
        assert abs(t6) < 5.0
    finally:
        controller.configure(max_steer_torque=15.0, max_rear_wheel_torque=30.0)
        controller.reset()


def test_bad_settings_are_rejected_with_their_values(controller):
    for kwargs, text in (({'max_steer_torque': -1.0}, 'max_steer_torque'),
                         ({'max_rear_wheel_torque': float('nan')}, 'max_rear_wheel_torque'),
                         ({'target_speed': 'fast'}, "'fast'")):
        with pytest.raises(ValueError, match=text):
            controller.configure(**kwargs)
    assert controller.max_steer_torque == 15.0
    with pytest.raises(ValueError, match='roll=0'):
        control.BrysonWeights(roll=0.0).matrices()
    with pytest.raises(ValueError, match='strictly increasing'):
        control.design_schedule(speeds=[2.0, 1.0])
    with pytest.raises(ValueError, match='non-zero'):
        control.design_speed_loop(0.0)


def test_schedule_interpolation(controller):
    s = controller.schedule
    np.testing.assert_array_equal(s.gain(0.0), s.gains[0])
    np.testing.assert_array_equal(s.gain(100.0), s.gains[-1])
    np.testing.assert_allclose(s.gain(0.5 * (s.speeds[3] + s.speeds[4])),
                               0.5 * (s.gains[3] + s.gains[4]), rtol=1e-14)


def test_forward_speed_is_frame_invariant():
    yaw, vx, vy = 0.7, 3.0 * math.cos(0.7), 3.0 * math.sin(0.7)
    assert control.forward_speed(vx, vy, yaw) == pytest.approx(3.0)
    assert control.forward_speed(vx, -vy, -yaw) == pytest.approx(3.0)   # ROS signs
