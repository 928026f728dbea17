"""Edges of the dynamics layer: hostile parameter files, steep steer axes, API argument ranges.

Issue 9 items 4 (YAML bombs), 6 (steep steer axes) and 11 (API edges).  Tolerances: the
upright pitch of a benchmark bicycle equals lam to 1e-12 rad; constraint residuals below
1e-12 (m, m/s); the finite-difference check of the linear model's roll column to 1e-5 of its
largest entry.  Wall-clock bounds are marked ``timing``: a YAML bomb is refused in under 1 s
and Ctrl-C ends a long ``step`` within 0.1 s.
"""

import math
import resource
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest
import yaml

from bicycle_sim import ParameterError, Simulator
from bicycle_sim.dynamics.parameters import (
    default_parameter_file, load_parameters, MAX_FILE_BYTES, MAX_QUOTED)
from bicycle_sim.dynamics.tables import upright_pitch

PITCH, ROLL_RATE, STEER_RATE = 4, 3, 6
BOMB = textwrap.dedent("""\
    a: &a [x, x, x, x, x, x, x, x, x]
    b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]
    c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]
    d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]
    e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]
    f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]
    g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]
    h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g]
    i: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h]
    parameterisation: benchmark
    parameters: *i
    """)


def benchmark(**changes):
    """The benchmark bicycle's file content with some parameters changed."""
    content = yaml.safe_load(default_parameter_file().read_text())
    content['parameters'].update(changes)
    return content


def moore(**changes):
    """The benchmark bicycle's Moore parameters with some changed."""
    return {**load_parameters(), **changes}


# ---------------------------------------------------------------------------------------------
# item 4: YAML bombs


def test_small_alias_bomb_is_refused_with_a_short_message(tmp_path):
    path = tmp_path / 'bomb.yaml'
    lines = BOMB.splitlines()[:3] + ['parameterisation: benchmark', 'parameters: {w: *c}']
    path.write_text('\n'.join(lines) + '\n')
    with pytest.raises(ParameterError) as info:
        load_parameters(path)
    message = str(info.value)
    assert f'{path}:1:' in message
    assert 'anchors (&name) and aliases (*name) are not allowed' in message
    assert len(message) < 400


@pytest.mark.timing
def test_billion_laughs_is_refused_in_well_under_a_second(tmp_path):
    """The 11-line bomb in a child process limited to 400 MB (it expands to 646 MB)."""
    path = tmp_path / 'bomb.yaml'
    path.write_text(BOMB)
    code = ('import sys, time\n'
            'from bicycle_sim.dynamics.parameters import load_parameters\n'
            't = time.perf_counter()\n'
            'try:\n    load_parameters(sys.argv[1])\n'
            'except Exception as e:\n    print(type(e).__name__, time.perf_counter() - t)\n'
            '    print(e)\n')

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (400 << 20, 400 << 20))

    run = subprocess.run([sys.executable, '-c', code, str(path)], capture_output=True,
                         text=True, timeout=30, preexec_fn=limit)
    first, _, message = run.stdout.partition('\n')
    assert first.split()[0] == 'ParameterError', run.stdout + run.stderr
    assert float(first.split()[1]) < 1.0
    assert 'anchors (&name) and aliases (*name) are not allowed' in message


def test_deep_nesting_is_refused_without_recursion_error(tmp_path):
    path = tmp_path / 'deep.yaml'
    path.write_text('parameterisation: benchmark\nparameters: ' + '[' * 20000 + ']' * 20000
                    + '\n')
    with pytest.raises(ParameterError) as info:
        load_parameters(path)
    assert f'{path}:2:' in str(info.value)
    assert 'nested deeper than 4 levels' in str(info.value)


def test_big_file_is_refused(tmp_path):
    path = tmp_path / 'big.yaml'
    text = default_parameter_file().read_text()
    path.write_text(text + '#' * (MAX_FILE_BYTES - len(text) + 1) + '\n')
    with pytest.raises(ParameterError, match=f'larger than {MAX_FILE_BYTES} bytes'):
        load_parameters(path)
    # The limit is on the file: a long comment below it is fine.
    path.write_text(text + '#' * (MAX_FILE_BYTES // 2) + '\n')
    assert load_parameters(path) == load_parameters()


def test_quoted_values_are_cut_at_60_characters(tmp_path):
    path = tmp_path / 'long.yaml'
    content = benchmark(w='x' * 5000, c=list(range(2000)))
    content['parameterisation'] = 'y' * 5000
    path.write_text(yaml.safe_dump(content))
    with pytest.raises(ParameterError) as info:
        load_parameters(path)
    for problem in info.value.problems:
        assert 'x' * MAX_QUOTED not in problem and 'y' * MAX_QUOTED not in problem
        assert len(problem) < 600, problem
    message = str(info.value)
    assert "parameters.w = '" + 'x' * (MAX_QUOTED - 4) + '...' in message
    assert 'parameters.c = [0, 1, 2, 3, ...]' in message


def test_big_value_in_a_mapping_is_not_quoted_in_full():
    values = benchmark()['parameters']
    values['w'] = [list(range(10**5))] * 10   # a repr of 6 MB
    with pytest.raises(ParameterError) as info:
        load_parameters(values)
    assert max(map(len, info.value.problems)) < 300
    assert 'w = [[0, 1, 2, 3, ...], [0, 1, 2, 3, ...], [0, 1, 2, 3, ...],...' in str(info.value)


# ---------------------------------------------------------------------------------------------
# item 6: steep steer axes


@pytest.mark.parametrize('lam', [0.3141592653589793, 1.2, 1.5, -0.3])
def test_steep_steer_axis_gets_the_upright_branch(lam):
    sim = Simulator(benchmark(lam=lam))
    assert abs(sim.q[PITCH] - lam) < 1e-12
    assert abs(upright_pitch(sim.parameters) - lam) < 1e-12
    points = sim.points()
    assert points['front_contact'][0] > points['rear_contact'][0] + 1.0   # w = 1.02 m ahead
    for name in ('rear_wheel_centre', 'rear_frame_mass_centre', 'front_wheel_centre',
                 'front_frame_mass_centre'):
        assert points[name][2] < 0.0, name   # z is down
    assert sim.constraint_residuals()[0] < 1e-12


def test_linear_model_of_a_steep_steer_axis_is_at_the_upright_branch():
    """The roll column of A against central differences of the nonlinear model."""
    sim = Simulator(benchmark(lam=1.2))
    speed, h = 5.0, 1e-6
    A, _ = sim.linear_model(speed)
    wheel_rate = -speed / sim.parameters['rr']
    column = []
    for roll in (h, -h):
        sim.reset(roll=roll, rear_wheel_rate=wheel_rate)
        column.append(sim.accelerations()[[ROLL_RATE, STEER_RATE]])
    column = (column[0] - column[1]) / (2.0 * h)
    assert np.max(np.abs(column - A[2:, 0])) < 1e-5 * np.max(np.abs(A[2:, 0]))


def test_geometry_without_an_upright_configuration_is_refused():
    # The front wheel centre behind the steer axis foot: its upright pitch would be 2.92 rad.
    bad = moore(d1=-1.0)
    with pytest.raises(ParameterError) as info:
        load_parameters(bad)
    assert 'd1 = -1.0' in str(info.value) and 'd2 = ' in str(info.value)
    assert 'no valid upright configuration' in str(info.value)
    assert 'outside (-pi/2, pi/2)' in str(info.value)
    with pytest.raises(ParameterError):
        Simulator(bad)


@pytest.mark.parametrize('changes, named', [
    ({'zB': 0.1}, 'parameters.zB = 0.1'),
    ({'zH': 0.0}, 'parameters.zH = 0.0'),
])
def test_mass_centre_below_the_ground_is_refused(changes, named):
    with pytest.raises(ParameterError) as info:
        load_parameters(benchmark(**changes))
    assert named in str(info.value) and 'above the ground' in str(info.value)


def test_moore_mass_centre_below_the_ground_is_refused():
    with pytest.raises(ParameterError) as info:
        load_parameters(moore(l2=0.5))
    assert 'l2 = 0.5' in str(info.value)
    assert 'rear frame mass centre is' in str(info.value) and 'below the' in str(info.value)


# ---------------------------------------------------------------------------------------------
# item 11: API edges


@pytest.fixture(scope='module')
def sim():
    return Simulator()


@pytest.mark.parametrize('arguments, named', [
    ({'speed': 1e308}, 'speed must be in [-1000, 1000] m/s'),
    ({'speed': -1001.0}, 'speed must be in [-1000, 1000] m/s'),
    ({'rear_wheel_rate': -1e6}, 'rear_wheel_rate must be in [-3333.33, 3333.33] rad/s'),
    ({'roll_rate': 1e308}, 'roll_rate must be in [-1000, 1000] rad/s'),
    ({'steer_rate': -2e3}, 'steer_rate must be in [-1000, 1000] rad/s'),
    ({'roll': 3.0}, 'roll must be in (-pi/2, pi/2) rad'),
    ({'roll': -math.pi / 2}, 'roll must be in (-pi/2, pi/2) rad'),
    ({'x': 1e300}, 'x must be in [-1e+09, 1e+09] m'),
])
def test_reset_refuses_out_of_range_arguments(sim, arguments, named):
    sim.reset(speed=4.0)
    before = sim.state
    with pytest.raises(ValueError) as info:
        sim.reset(**arguments)
    assert named in str(info.value)
    assert sim.state == before


@pytest.mark.parametrize('speed', [1e3, -1e3, 999.0])
def test_reset_accepts_the_limits_with_finite_speeds(sim, speed):
    sim.reset(speed=speed)
    assert abs(sim.speed - abs(speed)) < 1e-9 * abs(speed)
    assert np.all(np.isfinite(sim.u))


def test_reset_near_the_roll_limit_keeps_everything_above_the_ground(sim):
    sim.reset(roll=1.5)
    for name in ('rear_wheel_centre', 'rear_frame_mass_centre', 'front_wheel_centre',
                 'front_frame_mass_centre'):
        assert sim.points()[name][2] < 0.0, name


# Counts that unchecked code wraps to few steps modulo 2**64 (not 2**31: hours of work).
@pytest.mark.parametrize('n', [0, -1, 2**63, 2**64, 2**64 + 5, np.uint64(2**64 - 1),
                               np.int64(-2**63), 3 * 2**64 + 2])
def test_step_refuses_counts_outside_the_c_range(sim, n):
    sim.reset(speed=4.0)
    with pytest.raises(ValueError, match=r'n must be an integer in \[1, 2147483647\]'):
        sim.step(n)
    assert sim.steps == 0 and sim.time == 0.0


def test_chunked_steps_equal_single_steps():
    one, many = Simulator(), Simulator()
    for s in (one, many):
        s.reset(speed=4.0, roll=0.01)
    one.step(1234, steer_torque=0.1)
    for _ in range(1234):
        many.step(1, steer_torque=0.1)
    assert one.steps == many.steps == 1234
    assert np.array_equal(one.q, many.q) and np.array_equal(one.u, many.u)


def _interrupted_step(sim, n, after):
    """Run sim.step(n), sending SIGINT to the main thread after ``after`` s.

    Returns (when the signal was sent, when KeyboardInterrupt arrived) on perf_counter; the
    test thread sleeps after the step so that a late signal is caught here, not by pytest.
    """
    sent = []

    def fire():
        sent.append(time.perf_counter())
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)

    timer = threading.Timer(after, fire)
    timer.start()
    caught = None
    try:
        sim.step(n)
        timer.join()
        time.sleep(1.0)
    except KeyboardInterrupt:
        caught = time.perf_counter()
    timer.join()
    return sent[0], caught


def _check_consistent_after_interrupt(sim, n, backend='auto'):
    assert 0 < sim.steps < n
    assert sim.time == sim.steps * sim.dt
    assert np.all(np.isfinite(sim.q)) and np.all(np.isfinite(sim.u))
    holonomic, nonholonomic = sim.constraint_residuals()
    assert holonomic < 1e-12 and nonholonomic < 1e-12
    # The state is that of the last whole step (a step moves x by 4.6e-3 m; the pitch solve
    # from the same warm start may differ in the last bit).
    fresh = Simulator(backend=backend)
    fresh.reset(speed=4.6, roll=0.01)
    fresh.step(sim.steps)
    assert np.max(np.abs(fresh.q - sim.q)) < 1e-14 and np.max(np.abs(fresh.u - sim.u)) < 1e-14


# Steps that take the unchunked code at HEAD several seconds (10 us a step): enough to be
# interrupted mid-call, few enough that the test ends if it is not.
LONG = 400_000


def test_long_step_is_interruptible_and_consistent():
    sim = Simulator()
    sim.reset(speed=4.6, roll=0.01)
    sent, caught = _interrupted_step(sim, LONG, after=0.2)
    assert caught is not None
    _check_consistent_after_interrupt(sim, LONG)


@pytest.mark.timing
def test_ctrl_c_ends_a_long_step_within_100_ms():
    """Like step(10**9), but about 3 s of work, so that unchunked code fails, not hangs."""
    sim = Simulator()
    sim.reset(speed=4.6, roll=0.01)
    start = time.perf_counter()
    sim.step(20_000)
    per_step = (time.perf_counter() - start) / 20_000
    sim.reset(speed=4.6, roll=0.01)
    n = int(3.0 / per_step)
    sent, caught = _interrupted_step(sim, n, after=0.3)
    assert caught is not None and caught - sent < 0.1, (sent, caught)
    _check_consistent_after_interrupt(sim, n)


@pytest.mark.slow
def test_numpy_backend_step_is_interruptible_and_consistent():
    sim = Simulator(backend='numpy')
    sim.reset(speed=4.6, roll=0.01)
    sent, caught = _interrupted_step(sim, 10**6, after=0.5)
    assert caught is not None
    _check_consistent_after_interrupt(sim, 10**6, backend='numpy')
