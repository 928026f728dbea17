"""Adaptive headless integration (Simulator.integrate, Simulator.trajectory, DOP853).

References: fixed-step RK4 through Simulator.step (1 ms, and 0.25 ms as the tight one), energy
conservation, the constraints, and scipy's own DOP853 on the same derivative (an independent
implementation of the same algorithm).
"""

import math

import numpy as np
import pytest

from bicycle_sim import IntegrationError, Simulator
from bicycle_sim.cli import main
from bicycle_sim.cli.simulate import simulate_summary
from bicycle_sim.dynamics import adaptive
from bicycle_sim.dynamics.names import ROLL, STEER

SEED = dict(speed=4.6, roll_rate=0.5)
#: Torques of the driven cases [N m]: a steer torque that turns the bicycle, a roll
#: disturbance and a rear wheel torque (positive brakes).
TORQUES = dict(roll_torque=0.3, rear_wheel_torque=0.2, steer_torque=-0.05)
#: States of the seed scenario over 10 s, adaptive at its default rtol 1e-10 against RK4 at
#: 0.25 ms: |difference| <= STATE_TOL (1 + |reference|) at the ends of integrate (measured
#: 1.8e-11 on x of about 45 m), DENSE_TOL at the dense outputs between steps (measured 1.2e-9,
#: the steer rate: the 7th-order interpolant is less accurate than the steps).
STATE_TOL, DENSE_TOL = 2e-10, 3e-9
#: Constraint residuals at every returned state (measured below 4e-15).
RESIDUAL_TOL = 1e-13


def _close(a, b, tol=DENSE_TOL):
    """max |a - b| / (1 + |b|) <= tol."""
    return np.max(np.abs(a - b) / (1.0 + np.abs(b))) <= tol


def _rk4(dt, duration, sample_every, **torques):
    """(times, q, u) of Simulator.step at dt, sampled every ``sample_every`` steps."""
    sim = Simulator(dt=dt)
    sim.reset(**SEED)
    times, q, u = [0.0], [sim.q], [sim.u]
    for _ in range(int(round(duration / dt)) // sample_every):
        sim.step(sample_every, **torques)
        times.append(sim.time)
        q.append(sim.q)
        u.append(sim.u)
    return np.array(times), np.array(q), np.array(u)


@pytest.fixture(scope='module')
def sim():
    return Simulator()


@pytest.fixture(scope='module')
def reference():
    """RK4 at 0.25 ms and at 1 ms, sampled at 10 Hz over 10 s, torque-free and driven."""
    return {name: (_rk4(0.00025, 10.0, 400, **torques), _rk4(0.001, 10.0, 100, **torques))
            for name, torques in (('free', {}), ('driven', TORQUES))}


@pytest.mark.parametrize('case', ['free', 'driven'])
def test_integrate_equals_fixed_steps_over_10_s(sim, reference, case):
    (t, q_tight, u_tight), (_, q_1ms, u_1ms) = reference[case]
    torques = TORQUES if case == 'driven' else {}
    # The 1 ms run itself is within the tolerance of the tight one.
    assert _close(q_1ms, q_tight, STATE_TOL) and _close(u_1ms, u_tight, STATE_TOL)
    sim.reset(**SEED)
    result = sim.integrate(10.0, **torques)
    assert sim.time == 10.0 and sim.steps == 0 and result.error == 0
    assert 50 < result.steps < 500 and result.evaluations > 12 * result.steps
    assert _close(sim.q, q_tight[-1], STATE_TOL) and _close(sim.u, u_tight[-1], STATE_TOL)
    assert _close(sim.q, q_1ms[-1], STATE_TOL) and _close(sim.u, u_1ms[-1], STATE_TOL)
    assert sim.torques == pytest.approx(dict(zip(('roll_torque', 'rear_wheel_torque',
                                                  'steer_torque'), torques.values()))
                                        if torques else {k: 0.0 for k in sim.torques})


@pytest.mark.parametrize('case', ['free', 'driven'])
def test_trajectory_equals_fixed_steps_at_every_sample(sim, reference, case):
    (t, q_tight, u_tight), _ = reference[case]
    torques = TORQUES if case == 'driven' else {}
    sim.reset(**SEED)
    q, u = sim.trajectory(t, **torques)
    assert q.shape == u.shape == (len(t), 8) and sim.time == t[-1]
    assert _close(q, q_tight) and _close(u, u_tight)
    # The simulator's state is the last output (to the pitch's Newton tolerance, 1e-20 rad
    # after quadratic convergence from another warm start).
    assert np.allclose(q[-1], sim.q, rtol=0, atol=1e-14)
    assert np.allclose(u[-1], sim.u, rtol=0, atol=1e-14)
    for qk, uk in zip(q, u):
        hol, nh = sim.constraint_residuals(qk, uk)
        assert hol < RESIDUAL_TOL and nh < RESIDUAL_TOL


def test_dense_output_between_steps_equals_fixed_steps(sim):
    """1 kHz samples over 2 s, most of them between the adaptive steps (about 70 ms)."""
    t, q_ref, u_ref = _rk4(0.00025, 2.0, 4)
    sim.reset(**SEED)
    q, u = sim.trajectory(t)
    assert _close(q, q_ref) and _close(u, u_ref)


def test_energy_is_conserved_torque_free(sim):
    sim.reset(**SEED)
    e0 = sim.energy()
    q, u = sim.trajectory(np.linspace(0.0, 20.0, 201))
    change = max(abs(sim.energy(a, b) - e0) / abs(e0) for a, b in zip(q, u))
    assert change < 1e-11   # measured about 5e-15


def test_error_scales_with_rtol(sim):
    sim.reset(**SEED)
    exact = sim.trajectory([5.0], rtol=1e-13, atol=1e-15)[0][0]
    errors = []
    for rtol in (1e-6, 1e-8, 1e-10):
        sim.reset(**SEED)
        sim.integrate(5.0, rtol=rtol, atol=rtol * 1e-2)
        errors.append(np.max(np.abs(sim.q - exact)))
    # Each 100 times smaller rtol gives an error at least 20 times smaller, and the error
    # stays within 100 rtol of the largest state (x, about 23 m).
    assert errors[1] < errors[0] / 20 and errors[2] < errors[1] / 20
    for rtol, error in zip((1e-6, 1e-8, 1e-10), errors):
        assert error < 100 * rtol * 23.0


def test_the_c_integrator_equals_scipy_dop853_on_the_same_derivative(sim):
    """adaptive.c against scipy.integrate.DOP853 over the compiled model's derivative."""
    times = np.linspace(0.0, 2.0, 41)
    sim.reset(**SEED)
    q_c, u_c = sim.trajectory(times, rtol=1e-10, atol=1e-12)
    sim.reset(**SEED)
    c = sim.integrate(2.0, rtol=1e-10, atol=1e-12)
    sim.reset(**SEED)
    q_out, u_out, st = np.zeros((41, 8)), np.zeros((41, 8)), np.zeros(7)
    s = adaptive._run_scipy(sim._backend, sim._y, sim._q5, sim._T, 2.0, 1e-10, 1e-12, times,
                            q_out, u_out, st)
    assert (s.steps, s.rejected) == (c.steps, c.rejected)   # the same step sequence
    assert np.max(np.abs(q_out - q_c)) < 1e-12 and np.max(np.abs(u_out - u_c)) < 1e-12


def test_numpy_backend(sim):
    times = np.linspace(0.0, 1.0, 11)
    sim.reset(**SEED)
    q_c, u_c = sim.trajectory(times, **TORQUES)
    numpy_sim = Simulator(backend='numpy')
    numpy_sim.reset(**SEED)
    q, u = numpy_sim.trajectory(times, **TORQUES)
    assert np.max(np.abs(q - q_c)) < 1e-11 and np.max(np.abs(u - u_c)) < 1e-11
    result = numpy_sim.integrate(0.5)
    assert numpy_sim.time == 1.5 and result.steps > 0 and result.evaluations > 0
    numpy_sim.reset(speed=2.0, roll_rate=0.5)   # the steer singularity, as below
    with pytest.raises(IntegrationError) as info:
        numpy_sim.integrate(1.0)
    assert info.value.code == 5 and 0.9 < numpy_sim.time < 0.93


def test_time_and_steps_after_integrate(sim):
    sim.reset(**SEED)
    sim.step(250)
    sim.integrate(0.5)
    assert sim.steps == 250 and sim.time == 0.75
    sim.step(100)
    assert sim.steps == 350 and sim.time == pytest.approx(0.85, abs=1e-15)
    before = sim.q
    q, _ = sim.trajectory([0.85, 0.9, 1.0])
    assert sim.time == 1.0 and sim.steps == 350 and np.allclose(q[0], before, rtol=0, atol=1e-14)
    sim.reset()
    assert sim.time == 0.0 and sim.steps == 0
    sim.step(10)
    assert sim.time == pytest.approx(0.01, abs=1e-16)


def test_trajectory_at_the_current_time_only(sim):
    sim.reset(**SEED)
    q, u = sim.trajectory([0.0, 0.0])
    assert np.array_equal(q[1], sim.q) and np.array_equal(u[0], sim.u) and sim.time == 0.0


@pytest.mark.parametrize('call, message', [
    (lambda s: s.integrate(0.0), 'duration must be in (0, 1e+09] s'),
    (lambda s: s.integrate(-1.0), 'duration must be in'),
    (lambda s: s.integrate(float('nan')), 'duration must be in'),
    (lambda s: s.integrate('long'), 'duration must be a real number'),
    (lambda s: s.integrate(1.0, rtol=0.0), 'rtol must be in [1e-13, 0.01]'),
    (lambda s: s.integrate(1.0, rtol=1e-20), 'rtol must be in'),
    (lambda s: s.integrate(1.0, rtol=0.5), 'rtol must be in'),
    (lambda s: s.integrate(1.0, atol=0.0), 'atol must be in (0, 1]'),
    (lambda s: s.integrate(1.0, atol=float('inf')), 'atol must be in'),
    (lambda s: s.integrate(1.0, steer_torque=float('nan')), 'steer_torque must be finite'),
    (lambda s: s.trajectory([]), 'times must be a non-empty 1-D sequence'),
    (lambda s: s.trajectory([[1.0, 2.0]]), 'times must be a non-empty 1-D sequence'),
    (lambda s: s.trajectory([1.0, 0.5]), 'times must be non-decreasing'),
    (lambda s: s.trajectory([1.0, float('nan')]), 'times must be finite'),
    (lambda s: s.trajectory(['a']), 'times must be a sequence of real numbers'),
    (lambda s: s.trajectory([-0.1, 1.0]), 'times must lie in [0.0, 0.0 + 1e+09] s'),
    (lambda s: s.trajectory([2e9]), 'times must lie in'),
])
def test_bad_arguments_change_nothing(sim, call, message):
    sim.reset(**SEED)
    before = (sim.q, sim.u, sim.time, sim.torques)
    with pytest.raises(ValueError) as info:
        call(sim)
    assert message in str(info.value) and '\n' not in str(info.value)
    assert np.array_equal(before[0], sim.q) and np.array_equal(before[1], sim.u)
    assert (before[2], before[3]) == (sim.time, sim.torques)


def test_a_fall_flat_raises_with_the_last_good_state(sim):
    sim.reset(**SEED)
    with pytest.raises(IntegrationError) as info:
        sim.integrate(5.0, roll_torque=3000.0)
    assert info.value.code in (1, 2, 3, 4, adaptive.STEP_TOO_SMALL)
    assert 0.0 < sim.time < 1.0 and info.value.time == sim.time
    assert abs(sim.q[ROLL]) > 1.0 and np.all(np.isfinite(sim.q)) and np.all(np.isfinite(sim.u))


def test_a_step_across_the_steer_singularity_is_refused(sim):
    """2 m/s torque-free: the bicycle steers into |steer| ~ pi/2 at 0.93 s (test_singularity).
    Up to there the error control keeps the energy (measured 3e-11 at 10 ms samples to 0.92 s
    and at 0.3 ms samples to 0.9292 s, steer 1.602 rad); the step across is refused."""
    sim.reset(speed=2.0, roll_rate=0.5)
    e0 = sim.energy()
    times = np.concatenate([np.linspace(0.0, 0.92, 93), np.linspace(0.9203, 0.9292, 30)])
    q, u = sim.trajectory(times)
    assert abs(q[-1, STEER]) > math.pi / 2   # rolled, the singularity lies beyond pi/2
    assert max(abs(sim.energy(a, b) - e0) / abs(e0) for a, b in zip(q, u)) < 1e-9
    with pytest.raises(IntegrationError) as info:
        sim.integrate(1.0)
    assert info.value.code == 5 and 'near-singular' in str(info.value)
    assert 0.9292 < sim.time < 0.93 and abs(sim.energy() - e0) / abs(e0) < 1e-6


def test_simulate_summary_adaptive_equals_fixed():
    fixed = simulate_summary(duration=5.0)
    adapt = simulate_summary(duration=5.0, integrator='adaptive')
    assert adapt['integrator'] == 'adaptive' and adapt['duration_s'] == 5.0
    assert adapt['final'] == pytest.approx(fixed['final'], rel=STATE_TOL, abs=STATE_TOL)
    assert adapt['error'] is None and adapt['fall_reason'] is None
    assert adapt['max_abs_roll_rad'] == pytest.approx(fixed['max_abs_roll_rad'], abs=1e-9)
    assert adapt['distance_m'] == pytest.approx(fixed['distance_m'], abs=1e-9)
    assert adapt['max_holonomic_residual_m'] < RESIDUAL_TOL and not adapt['fell']
    with pytest.raises(ValueError, match='integrator must be one of fixed, adaptive'):
        simulate_summary(duration=1.0, integrator='euler')


def test_simulate_summary_adaptive_reports_the_steer_fall():
    s = simulate_summary(duration=3.0, speed=2.0, roll_rate=0.5, integrator='adaptive')
    assert s['fell'] and s['fall_reason'] == 'steer' and s['fall_time_s'] == pytest.approx(
        0.92, abs=0.011)   # the first 10 ms sample beyond 1.4 rad
    assert abs(s['energy_relative_change']) < 1e-9 and s['error'] is None


def test_simulate_cli_integrator_option(capsys):
    assert main(['simulate', '--integrator', 'adaptive', '--duration', '2']) == 0
    out = capsys.readouterr().out
    assert 'adaptive steps' in out and 'fell: no' in out
    for argv, message in ((['--integrator', 'rk45'], "invalid choice: 'rk45'"),
                          (['--integrator', 'adaptive', '--rtol', '0'],
                           "'0' is not in [1e-13, 0.01]")):
        with pytest.raises(SystemExit) as exc:
            main(['simulate'] + argv)
        assert exc.value.code == 2 and message in capsys.readouterr().err


def test_simulate_output_adaptive_equals_the_fixed_recording(tmp_path, capsys):
    from bicycle_sim import load_run
    fixed, adapt = tmp_path / 'fixed.mcap', tmp_path / 'adaptive.mcap'
    assert main(['simulate', '--quiet', '--duration', '2', '--output', str(fixed)]) == 0
    assert main(['simulate', '--quiet', '--duration', '2', '--output', str(adapt),
                 '--integrator', 'adaptive']) == 0
    assert 'wrote' in capsys.readouterr().out
    a, f = load_run(adapt), load_run(fixed)
    assert a.complete and np.array_equal(a.time_ns, f.time_ns) and len(a.time) == 201
    # The run says which integrator made it.
    assert (a.info['source'], f.info['source']) == ('simulate (adaptive, rtol 1e-12)', 'simulate')
    # The fixed recording is RK4 at 1 ms; the adaptive one at rtol 1e-12 (the CLI default).
    assert _close(a.q, f.q, STATE_TOL) and _close(a.u, f.u, STATE_TOL)
    assert main(['replay', str(adapt)]) == 0
    assert 'largest deviation' in capsys.readouterr().out


def test_simulate_output_adaptive_records_a_fall_and_refuses_torques(tmp_path, capsys):
    from bicycle_sim import load_run
    path = tmp_path / 'fall.mcap'
    assert main(['simulate', '--quiet', '--duration', '3', '--speed', '2', '--output',
                 str(path), '--integrator', 'adaptive']) == 0
    assert 'fell at 0.920 s (steer)' in capsys.readouterr().out
    run = load_run(path)
    assert run.fallen == [pytest.approx(0.92)] and run.time[-1] == pytest.approx(0.92)
    torques = tmp_path / 'torques.csv'
    torques.write_text('time,roll_torque,rear_wheel_torque,steer_torque\n0.5,1.0,,\n')
    assert main(['simulate', '--quiet', '--duration', '1', '--output', str(tmp_path / 'x.mcap'),
                 '--torques', str(torques), '--integrator', 'adaptive']) == 2
    err = capsys.readouterr().err
    assert err.startswith('bicycle_sim simulate: error: --integrator adaptive integrates')
    assert not (tmp_path / 'x.mcap').exists()


@pytest.mark.parametrize('overrides, why', [({'on_fall': 'reset'}, 'on_fall: reset'),
                                            ({'sensors': True}, 'simulated sensors')])
def test_adaptive_recording_refuses_what_needs_the_loop(tmp_path, overrides, why):
    from bicycle_sim.ros import headless
    with pytest.raises(ValueError, match=why):
        headless.simulate_to_mcap(tmp_path / 'x.mcap', 1.0, overrides, progress=False,
                                  integrator='adaptive')
    assert not (tmp_path / 'x.mcap').exists()
