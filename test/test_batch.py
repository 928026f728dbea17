"""The batch engine (BatchSimulator) against independent Simulator runs and the loop's fall rule.

Tolerance (stated once, used below): a member's q, u equal those of a Simulator with the same
initial conditions and torques to 1e-12 (absolute, rad, m, rad/s, m/s); the batch does the
Simulator's operations on vectors of eight (AVX-512) or four members, and the measured
difference is 0 here (a rare last-bit difference elsewhere: the compiler may fuse a product and
a sum differently in the vector code). steps and fallen/diverged are compared exactly;
threads=2 is compared with threads=1 bit for bit (a member's lanes do not depend on its
neighbours).
"""

import math
import threading
import time

import numpy as np
import pytest

from bicycle_sim import BatchSimulator, IntegrationError, Simulator
from bicycle_sim.dynamics.batch import error_message
from bicycle_sim.interface import settings as st
from bicycle_sim.loop.simulation import SimulationLoop

TOL = 1e-12
#: Per member: reset arguments and three torque sets (roll, rear wheel, steer) [N m], none of
#: which makes the member fall within the 3 s of the comparison.
MEMBERS = [
    (dict(speed=4.6, roll_rate=0.5), [(0.0, 0.0, 0.0), (0.0, 0.0, 0.1), (0.0, 0.0, -0.05)]),
    (dict(speed=5.2, roll=0.05, steer=-0.02, yaw=0.3, x=1.0, y=-2.0),
     [(0.5, 0.0, 0.0), (-0.2, 0.3, 0.02), (0.0, -1.0, 0.0)]),
    (dict(rear_wheel_rate=-15.0, steer_rate=0.2),
     [(0.0, -0.5, 0.0), (0.1, 0.0, -0.1), (0.0, 0.0, 0.0)]),
    (dict(speed=3.5, roll_rate=-0.1), [(0.0, 0.0, 0.05), (0.0, 0.0, 0.0), (0.3, 0.2, 0.0)]),
    (dict(speed=6.0, roll=-0.1, roll_rate=0.3, steer_rate=-0.4),
     [(0.0, 1.0, 0.0), (0.0, 0.0, 0.2), (-0.4, 0.0, -0.1)]),
]
#: Steps of each of the three calls (one of them single steps: step(1) repeated).
CALLS = (1200, 1, 1799)


@pytest.fixture(scope='module')
def sim():
    return Simulator()


def _columns(members):
    """Reset arguments as arrays, with the members' defaults where one does not give one."""
    defaults = dict(roll=0.0, steer=0.0, roll_rate=0.0, steer_rate=0.0, yaw=0.0, x=0.0, y=0.0)
    names = sorted({k for kwargs, _ in members for k in kwargs} | set(defaults))
    return {name: np.array([kwargs.get(name, defaults.get(name, np.nan))
                            for kwargs, _ in members]) for name in names}


def _reference(kwargs, torques, calls):
    """An independent Simulator run: (q, u, steps) after the calls with the torque sets."""
    sim = Simulator()
    sim.reset(**kwargs)
    for (t4, t6, t7), n in zip(torques, calls):
        sim.step(n, roll_torque=t4, rear_wheel_torque=t6, steer_torque=t7)
    return sim.q, sim.u, sim.steps


def _snapshot(batch):
    return (batch.q, batch.u, batch.steps, batch.fallen, batch.error)


def _assert_same(a, b):
    for x, y in zip(a, b):
        assert np.array_equal(x, y)


def test_members_equal_independent_simulators():
    # Speed and rear_wheel_rate are given to different members: two batches, as reset takes
    # one of them for all members.
    for group in (MEMBERS[:2] + MEMBERS[3:], MEMBERS[2:3]):
        batch = BatchSimulator(len(group))
        batch.reset(**_columns(group))
        for k, n in enumerate(CALLS):
            t = np.array([torques[k] for _, torques in group])
            for _ in range(1 if n > 1 else 3):
                batch.step(n, roll_torque=t[:, 0], rear_wheel_torque=t[:, 1],
                           steer_torque=t[:, 2])
        calls = (CALLS[0], 3, CALLS[2])   # the single steps were taken three times
        assert not batch.fallen.any() and not batch.diverged.any()
        for i, (kwargs, torques) in enumerate(group):
            q, u, steps = _reference(kwargs, torques, calls)
            assert batch.steps[i] == steps == sum(calls)
            assert np.max(np.abs(batch.q[i] - q)) <= TOL
            assert np.max(np.abs(batch.u[i] - u)) <= TOL
            assert batch.time[i] == steps * batch.dt


def test_reset_equals_simulator_reset(sim):
    batch = BatchSimulator(3)
    batch.reset(speed=[4.6, 2.0, -3.0], roll=[0.1, -0.2, 0.0], steer=[0.0, 0.3, -0.1],
                roll_rate=0.5)
    for i, (speed, roll, steer) in enumerate([(4.6, 0.1, 0.0), (2.0, -0.2, 0.3),
                                              (-3.0, 0.0, -0.1)]):
        sim.reset(speed=speed, roll=roll, steer=steer, roll_rate=0.5)
        assert np.array_equal(batch.q[i], sim.q) and np.array_equal(batch.u[i], sim.u)
    assert np.array_equal(batch.steps, [0, 0, 0]) and np.array_equal(batch.time, [0, 0, 0])
    assert batch.active.all()


def test_scalar_and_array_arguments_agree():
    n = 4
    a, b = BatchSimulator(n), BatchSimulator(n)
    a.reset(speed=4.6, roll_rate=0.5, steer=0.01)
    b.reset(speed=np.full(n, 4.6), roll_rate=[0.5] * n, steer=np.full(n, 0.01))
    _assert_same(_snapshot(a), _snapshot(b))
    a.step(300, steer_torque=0.1, roll_torque=-0.2)
    b.step(300, steer_torque=np.full(n, 0.1), roll_torque=[-0.2] * n)
    _assert_same(_snapshot(a), _snapshot(b))
    # All members alike: they are the same bicycle.
    assert np.all(a.q == a.q[0]) and np.all(a.u == a.u[0])


def test_where_resets_only_the_selected_members():
    batch = BatchSimulator(5)
    batch.reset(speed=[1.0, 4.6, 4.6, 1.0, 5.0], roll_rate=0.5)
    batch.step(2500)
    assert batch.fallen.tolist() == [True, False, False, True, False]
    before = _snapshot(batch)
    where = np.array([True, False, True, False, False])
    # Entries of unselected members are ignored, even non-finite ones.
    batch.reset(speed=[3.0, np.nan, 5.5, np.inf, np.nan], roll=[0.02, np.nan, 0.0, 9.0, 0.0],
                where=where)
    after = _snapshot(batch)
    for x, y in zip(before, after):
        assert np.array_equal(x[~where], y[~where])
    fresh = BatchSimulator(2)
    fresh.reset(speed=[3.0, 5.5], roll=[0.02, 0.0])
    for x, y in zip(_snapshot(fresh), after):
        assert np.array_equal(x, y[where])
    assert not batch.fallen[0] and batch.fallen[3]
    # The fallen member comes back with where = fallen; nothing selected changes nothing.
    batch.reset(speed=4.6, where=batch.fallen)
    assert batch.active.all() and batch.steps[3] == 0 and batch.steps[1] == 2500
    before = _snapshot(batch)
    batch.reset(roll=np.nan, where=np.zeros(5, dtype=bool))
    _assert_same(before, _snapshot(batch))


def _loop_fall(kwargs, fall_angle, steer_limit, max_steps):
    """The SimulationLoop's fall: (steps, q, reason) with the loop checking after each step."""
    settings = dict(st.defaults(), fall_angle=fall_angle, steer_limit=steer_limit)
    loop = SimulationLoop(Simulator(), settings)
    loop.sim.reset(**kwargs)
    while not loop.fallen and loop.sim.steps < max_steps:
        loop.advance(1)
    return loop.sim.steps, loop.sim.q, loop.fall_reason if loop.fallen else None


@pytest.mark.parametrize('limits', [(math.pi / 4, 1.4), (0.3, 0.8)])
def test_fall_at_the_same_step_as_the_simulation_loop(limits):
    # Torque-free: 1 m/s from roll 0.1 falls by roll; 2 m/s from roll rate 0.5 by steer (README
    # "The steer singularity"), the last case by steer at either limit; 4.6 m/s does not fall.
    cases = [dict(speed=1.0, roll=0.1), dict(speed=2.0, roll_rate=0.5),
             dict(speed=0.5, roll_rate=-1.0), dict(speed=4.6, roll_rate=0.5),
             dict(speed=1.0, steer=0.7, steer_rate=2.0)]
    batch = BatchSimulator(len(cases), fall_angle=limits[0], steer_limit=limits[1])
    batch.reset(**_columns([(c, None) for c in cases]))
    max_steps = 3000
    batch.step(max_steps)
    reasons = set()
    for i, kwargs in enumerate(cases):
        steps, q, reason = _loop_fall(kwargs, *limits, max_steps)
        assert batch.fallen[i] == (reason is not None)
        assert batch.steps[i] == steps
        assert np.max(np.abs(batch.q[i] - q)) <= TOL
        reasons.add(reason)
    assert reasons == {'roll', 'steer', None}   # both rules and a member that does not fall
    assert not batch.diverged.any()
    # Fallen members are frozen: further steps leave them as they are.
    before = _snapshot(batch)
    batch.step(10)
    fallen = batch.fallen
    for x, y in zip(before, _snapshot(batch)):
        assert np.array_equal(x[fallen], y[fallen])
    assert np.array_equal(batch.steps[~fallen], before[2][~fallen] + 10)


def test_a_diverging_member_is_frozen_and_the_others_go_on():
    kwargs = dict(speed=4.6, roll_rate=0.5)
    batch = BatchSimulator(3)
    batch.reset(**kwargs)
    torques = np.array([0.0, 1e4, 0.1])   # a huge steer torque on member 1
    batch.step(200, steer_torque=torques)
    sim = Simulator()
    sim.reset(**kwargs)
    with pytest.raises(IntegrationError) as info:
        sim.step(200, steer_torque=1e4)
    assert batch.diverged.tolist() == [False, True, False]
    assert batch.error[1] == info.value.code != 0 and not batch.fallen.any()
    assert batch.active.tolist() == [True, False, True]
    assert error_message(batch.error[1]) == info.value.reason
    assert batch.steps[1] == sim.steps < 200
    assert np.max(np.abs(batch.q[1] - sim.q)) <= TOL
    assert np.max(np.abs(batch.u[1] - sim.u)) <= TOL
    frozen = batch.q[1]
    batch.step(300, steer_torque=torques)
    assert np.array_equal(batch.q[1], frozen) and batch.steps[1] == sim.steps
    for i in (0, 2):
        q, u, steps = _reference(kwargs, [(0.0, 0.0, torques[i])] * 2, (200, 300))
        assert batch.steps[i] == steps == 500
        assert np.max(np.abs(batch.q[i] - q)) <= TOL
    batch.reset(speed=3.0, where=batch.diverged)
    assert batch.active.all() and batch.error[1] == 0


def test_the_four_lane_build_equals_the_simulator(tmp_path):
    """On a CPU with AVX-512 the library steps eight members a vector; the build for other
    x86-64 CPUs (x86-64-v3: four lanes, the prelude's other branch) is compiled here from the
    same model.c and its bs_batch_step put in the batch's place."""
    import ctypes
    from bicycle_sim.dynamics import cbuild, codegen
    compiler = codegen.find_compiler()
    if compiler is None or not cbuild._accepts(compiler, cbuild.X86_64_V3) \
            or not cbuild._V3_CPU_FLAGS <= cbuild.cpu_flags():
        pytest.skip('needs a C compiler and an x86-64-v3 CPU')
    library = Simulator()._backend.library_path
    four = tmp_path / 'four.so'
    cbuild.compile_library(compiler, library.parent / 'model.c', four,
                           cbuild.BASE_CFLAGS + cbuild.X86_64_V3)
    group = MEMBERS[:2] + MEMBERS[3:]
    batch = BatchSimulator(len(group))
    func, *rest = batch._c_step
    other = ctypes.CDLL(str(four)).bs_batch_step
    other.argtypes, other.restype = func.argtypes, func.restype
    batch._c_step = (other, *rest)
    batch.reset(**_columns(group))
    t = np.array([torques[0] for _, torques in group])
    batch.step(CALLS[0], roll_torque=t[:, 0], rear_wheel_torque=t[:, 1], steer_torque=t[:, 2])
    for i, (kwargs, torques) in enumerate(group):
        q, u, steps = _reference(kwargs, torques[:1], CALLS[:1])
        assert batch.steps[i] == steps
        assert np.max(np.abs(batch.q[i] - q)) <= TOL and np.max(np.abs(batch.u[i] - u)) <= TOL


def test_two_threads_equal_one_bit_for_bit():
    n = 7   # slices of unequal length
    speeds = np.linspace(1.0, 6.0, n)
    runs = []
    for threads in (1, 2, 3):
        batch = BatchSimulator(n, threads=threads)
        batch.reset(speed=speeds, roll_rate=0.5, steer=np.linspace(-0.1, 0.1, n))
        batch.step(700, steer_torque=np.linspace(-0.2, 0.2, n))
        batch.step(1300, roll_torque=np.linspace(0.3, -0.3, n))
        runs.append(_snapshot(batch))
        assert batch.threads == threads
    assert 0 < np.count_nonzero(runs[0][3]) < n   # some fell, some did not
    _assert_same(runs[0], runs[1])
    _assert_same(runs[0], runs[2])
    # More threads than members.
    small = BatchSimulator(2, threads=3)
    small.reset(speed=speeds[:2], roll_rate=0.5)
    small.step(50)
    single = BatchSimulator(2)
    single.reset(speed=speeds[:2], roll_rate=0.5)
    single.step(50)
    _assert_same(_snapshot(small), _snapshot(single))


def test_the_c_loop_runs_without_the_gil():
    # One C call of 20000 steps (a single member: one call up to _CHUNK steps, some 0.1 to
    # 1 s) in a thread, while this thread loops.  Were the GIL held in C, this loop would stand
    # still for the whole call (measured with ctypes.PyDLL, which holds it: the longest pause
    # is 97 % of the call); released, its longest pause is the scheduler's (30 ms of 800 ms on
    # the loaded machine).
    batch = BatchSimulator(1)
    batch.reset(speed=4.6, roll_rate=0.5)
    span = []

    def work():
        start = time.perf_counter()
        batch.step(20000)
        span.append(time.perf_counter() - start)
    worker = threading.Thread(target=work)
    pause, last = 0.0, time.perf_counter()
    worker.start()
    while worker.is_alive():
        now = time.perf_counter()
        pause, last = max(pause, now - last), now
    worker.join()
    assert batch.steps[0] == 20000
    assert pause < 0.5 * span[0], (pause, span[0])


def test_properties_are_copies_with_their_shapes():
    batch = BatchSimulator(3, dt=0.002)
    batch.reset(speed=4.6)
    batch.step(5)
    assert batch.q.shape == batch.u.shape == (3, 8) and batch.n == 3 and batch.dt == 0.002
    assert batch.steps.dtype == np.int64 and batch.fallen.dtype == bool
    assert batch.diverged.dtype == bool and batch.active.dtype == bool
    assert np.array_equal(batch.time, [0.01, 0.01, 0.01])
    q = batch.q
    q[:] = 1.0
    batch.steps[:] = 7
    assert not np.any(batch.q == 1.0) and np.all(batch.steps == 5)
    assert batch.parameters == Simulator().parameters
    assert 'n=3' in repr(batch)


@pytest.mark.parametrize('kwargs, message', [
    (dict(n=0), r'^n must be an integer in \[1, 1000000\], got 0$'),
    (dict(n=2.0), r'^n must be an integer'),
    (dict(n=True), r'^n must be an integer'),
    (dict(n=2, threads=0), r'^threads must be an integer in \[1, 64\], got 0$'),
    (dict(n=2, fall_angle=float('nan')), r'^fall_angle must be in \[0.01, 1.55\] rad'),
    (dict(n=2, steer_limit=4.0), r'^steer_limit must be in \[0.01, 3.14159\] rad, got 4.0$'),
    (dict(n=2, fall_angle='x'), r'^fall_angle must be a real number'),
    (dict(n=2, dt=0.0), r'^dt must be in \(0, 0.1\] s'),
])
def test_bad_construction(kwargs, message):
    with pytest.raises(ValueError, match=message):
        BatchSimulator(**kwargs)


BAD_RESETS = [
    (dict(roll=[0.1, 0.2, 0.3]), r'^roll must be a scalar or an array of length n = 4, got '
                                 r'shape \(3,\)$'),
    (dict(speed=np.ones((4, 1))), r'^speed must be a scalar or an array of length n = 4'),
    (dict(roll=[[0.0], 1.0, 2.0, 3.0]), r'^roll must be a scalar or an array of length n = 4 '
                                        r'of real numbers, got \[\[0.0\], 1.0'),
    (dict(roll=[0.0, 0.1, np.nan, 0.0]), r'^member 2: roll must be finite, got nan$'),
    (dict(steer_rate=[0.0, 0.0, 0.0, 2e3]),
     r'^member 3: steer_rate must be in \[-1000, 1000\] rad/s, got 2000.0$'),
    (dict(speed=[1.0, 'a', 1.0, 1.0]), r'^member 1: speed must be a real number'),
    (dict(roll=np.array([0.0, {}, 0.0, 0.0], dtype=object)),
     r'^member 1: roll must be a real number, got \{\}$'),
    (dict(speed=1.0, rear_wheel_rate=1.0), r'^give speed or rear_wheel_rate, not both$'),
    (dict(roll=[0.0, 0.0, 0.0, 0.8]),
     r'^member 3: \|roll\| = 0.8 rad must be below fall_angle = 0.785398 rad'),
    (dict(steer=-1.5), r'^member 0: \|steer\| = 1.5 rad must be below steer_limit = 1.4 rad'),
    (dict(where=np.ones(3, dtype=bool)), r'^where must be None or a bool array of length '
                                         r'n = 4, got bool of shape \(3,\)$'),
    (dict(where=np.ones(4)), r'^where must be None or a bool array of length n = 4, got '
                             r'float64'),
]

BAD_STEPS = [
    (dict(steps=0), r'^steps must be an integer in \[1, 2147483647\], got 0$'),
    (dict(steps=2**31), r'^steps must be an integer in \[1, 2147483647\]'),
    (dict(steps=1.0), r'^steps must be an integer'),
    (dict(steer_torque=[1.0, 2.0]), r'^steer_torque must be a scalar or an array of length '
                                    r'n = 4, got shape \(2,\)$'),
    (dict(roll_torque=float('inf')), r'^roll_torque must be finite, got inf$'),
    (dict(rear_wheel_torque=[0.0, 0.0, np.nan, 0.0]),
     r'^rear_wheel_torque must be finite: member 2 has nan$'),
    (dict(steer_torque='a'), r'^steer_torque must be a scalar or an array of length n = 4 of '
                             r"real numbers, got 'a'$"),
    (dict(steer_torque=['a', 'b', 'c', 'd']), r'^steer_torque must be a scalar or an array'),
]


@pytest.fixture
def stepped():
    batch = BatchSimulator(4)
    batch.reset(speed=[4.6, 5.0, 1.0, 3.0], roll_rate=0.3)
    batch.step(1500)
    return batch


@pytest.mark.parametrize('kwargs, message', BAD_RESETS)
def test_bad_reset_changes_nothing(stepped, kwargs, message):
    before = _snapshot(stepped)
    with pytest.raises(ValueError, match=message):
        stepped.reset(**kwargs)
    _assert_same(before, _snapshot(stepped))


@pytest.mark.parametrize('kwargs, message', BAD_STEPS)
def test_bad_step_changes_nothing(stepped, kwargs, message):
    before = _snapshot(stepped)
    with pytest.raises(ValueError, match=message):
        stepped.step(**kwargs)
    _assert_same(before, _snapshot(stepped))
    stepped.step(1)   # and the next good call steps on
    assert np.array_equal(stepped.steps[stepped.active], before[2][stepped.active] + 1)


def test_numpy_backend_fallback_equals_numpy_simulators():
    # Without a compiler the members are stepped by the NumPy backend: the same numbers as a
    # NumPy Simulator, the same fall and divergence rules as the compiled batch.
    kwargs = dict(speed=[4.6, 3.0, 4.6], roll=[0.0, 0.78, 0.0], roll_rate=[0.5, 1.0, 0.5])
    batch = BatchSimulator(3, backend='numpy')
    assert batch.backend == 'numpy'
    batch.reset(**kwargs)
    torques = np.array([0.1, 0.0, 1e4])
    batch.step(12, steer_torque=torques)
    compiled = BatchSimulator(3)
    compiled.reset(**kwargs)
    compiled.step(12, steer_torque=torques)
    assert batch.fallen.tolist() == [False, True, False]
    assert batch.diverged.tolist() == [False, False, True]
    assert np.array_equal(batch.steps, compiled.steps) and 0 < batch.steps[1] < 12
    assert np.array_equal(batch.error, compiled.error)
    for i in range(3):
        sim = Simulator(backend='numpy')
        sim.reset(speed=kwargs['speed'][i], roll=kwargs['roll'][i],
                  roll_rate=kwargs['roll_rate'][i])
        try:
            sim.step(int(batch.steps[i]) if i == 1 else 12, steer_torque=torques[i])
        except IntegrationError as exc:
            assert exc.code == batch.error[i]
        assert sim.steps == batch.steps[i]
        assert np.max(np.abs(batch.q[i] - sim.q)) <= TOL
        assert np.max(np.abs(batch.u[i] - sim.u)) <= TOL
        # The two backends agree to rounding (the same algorithm).
        assert np.max(np.abs(batch.q[i] - compiled.q[i])) <= 1e-9
