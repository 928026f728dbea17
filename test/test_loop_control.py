"""Simulation control in the ROS-free SimulationLoop: steps granted while paused, resets of
the clock, setting the state (what the node's simulation_interfaces services call).

Reference: a plain Simulator stepped the same number of steps from the same state; the
comparisons are exact (==): the same steps in the same order give the same bits.
"""

import numpy as np
import pytest

from bicycle_sim.dynamics.simulator import Simulator
from bicycle_sim.interface import settings as st
from bicycle_sim.loop.simulation import SimulationLoop


@pytest.fixture
def loop():
    loop = SimulationLoop(Simulator(), st.defaults())
    loop.published, loop.done, loop.events = [], [], []
    loop.on_publish = lambda: loop.published.append(loop.clock_ns)
    loop.on_steps_done = lambda taken, cancelled: loop.done.append((taken, cancelled))
    loop.on_event = lambda kind, info: loop.events.append((kind, info))
    return loop


def _run_grant(loop, limit=100000):
    while loop.granting and limit:
        loop.tick(loop.ticks_to_publication())
        limit -= 1


def test_granted_steps_are_exactly_the_simulators(loop):
    loop.tick(30)                      # 30 steps running, 3 publications
    loop.pause(True)
    loop.tick(7)                       # paused: no steps, the phase moves on
    start_clock, start_steps = loop.clock_ns, loop.sim.steps
    reference = Simulator()
    reference.set_state(loop.sim.q, loop.sim.u)
    loop.published.clear()
    loop.grant(505)
    _run_grant(loop)
    assert loop.done == [(505, False)]
    assert loop.sim.steps - start_steps == 505
    assert loop.clock_ns - start_clock == 505_000_000
    reference.step(505)
    assert np.array_equal(loop.sim.q, reference.q) and np.array_equal(loop.sim.u, reference.u)
    # Every publish_ratio (10) steps from the grant's start, and once after the last step.
    assert loop.published == [start_clock + k * 10_000_000 for k in range(1, 51)] + [
        start_clock + 505_000_000]
    assert loop.paused and not loop.granting
    loop.tick(20)                      # paused again: the clock stands
    assert loop.clock_ns == start_clock + 505_000_000


def test_a_grant_is_refused_unless_paused_and_upright(loop):
    with pytest.raises(ValueError, match='playing'):
        loop.grant(10)
    loop.pause(True)
    with pytest.raises(ValueError, match='at least 1'):
        loop.grant(0)
    loop.grant(10)
    with pytest.raises(ValueError, match='still to be taken'):
        loop.grant(10)
    _run_grant(loop)
    loop.fallen = True
    with pytest.raises(ValueError, match='fallen'):
        loop.grant(1)


def test_a_cancelled_grant_reports_the_steps_taken(loop):
    loop.pause(True)
    loop.grant(1000)
    loop.tick(25)
    assert loop.cancel_grant()
    _run_grant(loop)
    assert loop.done == [(25, True)] and loop.sim.steps == 25
    assert not loop.cancel_grant()


def test_resuming_ends_a_grant(loop):
    loop.pause(True)
    loop.grant(1000)
    loop.tick(10)
    loop.pause(False)
    _run_grant(loop)
    assert loop.done == [(10, True)]


def test_a_fall_ends_a_grant(loop):
    loop.configure({'initial_roll': 0.3, 'initial_speed': 1.0, 'fall_angle': 0.35})
    loop.reset()
    loop.pause(True)
    loop.grant(100000)
    _run_grant(loop)
    (taken, cancelled), = loop.done
    assert loop.fallen and not cancelled and 0 < taken < 100000


def test_a_time_reset_starts_the_clock_at_zero(loop):
    loop.tick(250)
    before = loop.clock_ns
    loop.reset(time=True)
    assert loop.clock_ns == 0 and loop.sim.steps == 0
    kind, info = loop.events[-1]
    assert kind == 'reset' and info['time_reset_from_ns'] == before == 250_000_000
    assert info['clock_ns'] == 0
    loop.tick(10)
    assert loop.clock_ns == 10_000_000
    loop.reset()                       # without time: the clock continues
    assert loop.clock_ns == 10_000_000 and 'time_reset_from_ns' not in loop.events[-1][1]


def test_set_state_keeps_the_clock_and_is_a_reset_event(loop):
    loop.tick(120)
    other = Simulator()
    other.reset(speed=3.0, roll=0.1, yaw=0.5, x=2.0)
    loop.fallen = True
    loop.set_state(other.q, other.u)
    assert not loop.fallen and loop.clock_ns == 120_000_000
    assert np.allclose(loop.sim.q, other.q, rtol=0, atol=1e-12)   # pitch re-solved
    kind, info = loop.events[-1]
    assert (kind, info['cause'], info['state']['q']) == ('reset', 'state', loop.sim.q.tolist())
    loop.tick(10)
    assert loop.clock_ns == 130_000_000
    with pytest.raises(ValueError):
        loop.set_state([np.nan] * 8, other.u)
    assert loop.clock_ns == 130_000_000


def _drive(loop, real_time_factor, end_ns):
    """Run a Driver until it reaches end_ns; return its loop's publications."""
    import threading
    from bicycle_sim.loop.driver import Driver
    from bicycle_sim.loop.realtime import FixedRateScheduler
    driver = Driver(loop, FixedRateScheduler(0.001, real_time_factor), end_ns=end_ns)
    driver.on_end = driver.stop.set
    thread = threading.Thread(target=driver.run)
    thread.start()
    thread.join(30.0)
    assert not thread.is_alive()
    return loop.published


@pytest.mark.parametrize('real_time_factor', [0.0, 20.0])
def test_the_driver_ends_exactly_at_the_duration_with_a_publication(loop, real_time_factor):
    published = _drive(loop, real_time_factor, 35_000_000)
    assert loop.clock_ns == 35_000_000 and loop.sim.steps == 35
    assert published == [10_000_000, 20_000_000, 30_000_000, 35_000_000]


def test_the_driver_steps_a_grant_while_paused_and_stops_at_the_end(loop):
    loop.pause(True)
    loop.grant(20)
    published = _drive(loop, 0.0, 20_000_000)
    assert loop.done == [(20, False)] and loop.clock_ns == 20_000_000
    assert published[:2] == [10_000_000, 20_000_000]


def _lockstep_run(delays, stale):
    """A Driver in lockstep with a controller thread that answers each publication on
    joint_command after ``delays`` [s] (cycled); when ``stale`` it first sends an answer to
    the previous state with a wrong torque; returns (q at each publication, the gate)."""
    import itertools
    import queue
    import threading
    import time
    from bicycle_sim.loop.driver import Driver, Lockstep
    from bicycle_sim.loop.realtime import FixedRateScheduler
    loop = SimulationLoop(Simulator(), st.defaults())
    gate = Lockstep(5.0, lambda: {'joint_command': 1})
    states, requests = [], queue.Queue()

    def publish():
        gate.expect(loop.clock_ns)
        states.append(loop.sim.q.copy())
        requests.put((loop.clock_ns, loop.sim.q[3], loop.sim.u[3]))

    def answer(stamp_ns, value):
        if gate.accepts(stamp_ns):
            loop.receive('steer_torque', value)
            gate.received('joint_command')

    def controller():
        previous, wait = None, itertools.cycle(delays)
        while (request := requests.get()) is not None:
            stamp_ns, roll, roll_rate = request
            if stale and previous is not None:
                answer(previous, 9.0)
            time.sleep(next(wait))
            answer(stamp_ns, 20.0 * roll + 4.0 * roll_rate)
            previous = stamp_ns

    loop.on_publish = publish
    driver = Driver(loop, FixedRateScheduler(0.001, 0.0), lockstep=gate, end_ns=300_000_000)
    driver.on_end = driver.stop.set
    threads = [threading.Thread(target=controller), threading.Thread(target=driver.run)]
    for thread in threads:
        thread.start()
    threads[1].join(60.0)
    requests.put(None)
    threads[0].join(10.0)
    assert not any(thread.is_alive() for thread in threads)
    return np.array(states), gate


def test_lockstep_pairs_stamped_answers_with_their_state_whatever_the_timing():
    reference, gate = _lockstep_run([0.0], stale=False)
    assert len(reference) == 30 and gate.timeouts == gate.stale == 0
    slow, gate = _lockstep_run([0.004, 0.0, 0.0015], stale=True)
    assert np.array_equal(slow, reference)   # the stale answers (9 N m) were all dropped
    assert gate.timeouts == 0 and gate.stale == 29 and gate.answered == 30
    assert np.max(np.abs(reference[:, 3])) > 1e-3


def test_lockstep_takes_an_answer_to_a_reading_of_the_period_even_before_the_state():
    import threading
    from bicycle_sim.loop.driver import Lockstep
    gate, stop = Lockstep(5.0, lambda: {'joint_command': 1, 'roll_torque': 0}), threading.Event()
    gate.sent(9_000_000)                      # a sensor reading goes out mid-period ...
    assert gate.accepts(9_000_000)            # ... and is answered before the state
    gate.received('joint_command')
    gate.expect(10_000_000)
    assert gate.wait(stop) and gate.answered == 1     # at once: the period is answered
    # The next period: the answers to the last one are stale, its own state's is not.
    assert not gate.accepts(9_000_000) and not gate.accepts(10_000_000) and gate.stale == 2
    gate.expect(20_000_000)
    assert gate.accepts(20_000_000)
    gate.received('joint_command')
    assert gate.wait(stop) and gate.answered == 2 and gate.timeouts == 0
    gate.timeout = 0.01
    gate.expect(30_000_000)
    assert not gate.wait(stop) and gate.timeouts == 1 and gate.missing == ('joint_command',)


def test_an_answer_accepted_as_a_period_closes_counts_in_that_period():
    """The race of a ROS thread that accepted an answer (it is being applied) while the
    stepping thread ends the period: the period waits for it, and the answer is not credited
    to the next period (which then still waits for its own)."""
    import threading
    from bicycle_sim.loop.driver import Lockstep
    gate, stop = Lockstep(0.05, lambda: {'joint_command': 1}), threading.Event()
    gate.expect(0)
    assert gate.accepts(0)                    # accepted; received() is still to come
    drained = threading.Thread(target=gate.drain, args=(stop,))
    drained.start()
    drained.join(0.3)
    assert drained.is_alive()                 # the period waits for the answer it took
    gate.received('joint_command')
    drained.join(5.0)
    assert not drained.is_alive()
    gate.expect(10_000_000)
    assert not gate.wait(stop) and gate.timeouts == 1   # not answered by the old answer


def test_a_resume_drains_the_unstamped_commands_only():
    """The drain at a resume waits until the Float64 commands stop coming (at most
    DRAIN_LIMIT); stamped commands (a watchdog's zeros every 20 ms here) do not keep it."""
    import threading
    import time
    from bicycle_sim.loop.driver import Lockstep
    gate, stop = Lockstep(1.0, lambda: {'joint_command': 1}), threading.Event()
    gate.DRAIN_LIMIT = 0.5

    def drain_while(name):
        done = threading.Event()

        def send():
            while not done.is_set():
                if name != gate.STAMPED or gate.accepts(0):
                    gate.received(name)
                time.sleep(0.02)
        sender = threading.Thread(target=send)
        sender.start()
        start = time.monotonic()
        gate.drain(stop)
        elapsed = time.monotonic() - start
        done.set()
        sender.join(5.0)
        return elapsed

    assert drain_while('joint_command') < gate.DRAIN_LIMIT   # quiet at once: 0.1 s
    assert gate.stale > 0                                    # the zeros answered nothing
    assert drain_while('roll_torque') >= gate.DRAIN_LIMIT    # never quiet: up to the limit


def test_real_time_wakes_for_publications_and_commands_and_steps_as_at_every_deadline():
    """At real_time_factor 2 for 0.4 s of simulated time, steer torques submitted from
    another thread at random times: each acts from the step due when it arrived, the
    stepping thread wakes about once per publication or command (not once per step), and
    the published states equal a plain Simulator stepped with the torques switched at the
    same steps (bit for bit)."""
    import random
    import threading
    import time
    from bicycle_sim.loop.driver import Driver
    from bicycle_sim.loop.realtime import FixedRateScheduler
    loop = SimulationLoop(Simulator(), st.defaults())
    scheduler = FixedRateScheduler(0.001, 2.0)
    driver = Driver(loop, scheduler, end_ns=400_000_000)
    driver.on_end = driver.stop.set
    published, applied, arrivals = [], [], []
    loop.on_publish = lambda: published.append((loop.sim.steps, loop.sim.q.copy()))
    loop.on_command = lambda name, value, clock_ns: applied.append((loop.sim.steps, value))

    def commands():
        rng = random.Random(5)
        while not driver.stop.is_set() and len(arrivals) < 20:
            time.sleep(rng.uniform(0.002, 0.012))
            value = rng.uniform(-0.5, 0.5)
            arrivals.append(time.monotonic())
            driver.submit(lambda value=value: loop.receive('steer_torque', value))
    sender = threading.Thread(target=commands)
    stepping = threading.Thread(target=driver.run)
    # A wake-up whose command was taken before it was signalled (submit appends, then
    # signals): the next sleep ends at once and must not leave the loop awake for good.
    driver._wake.set()
    stepping.start()
    sender.start()
    stepping.join(30.0)
    sender.join(5.0)
    assert not stepping.is_alive() and loop.sim.steps == 400
    due = [int((t - scheduler.origin) * 2.0 / 0.001 + 1e-9) for t in arrivals[:len(applied)]]
    late = [steps - d for (steps, _), d in zip(applied, due)]
    assert len(applied) >= 15 and min(late) >= 0 and max(late) <= 10
    assert sum(x == 0 for x in late) >= 0.8 * len(late)   # on time unless the thread was busy
    assert len(published) == 40
    assert driver.wakeups <= len(published) + len(applied) + 5, driver.wakeups
    # The same commands at the same steps, stepped in order: exactly the published states.
    reference, pending = SimulationLoop(Simulator(), st.defaults()), list(applied)
    for steps, q in published:
        while pending and pending[0][0] <= steps:
            at, value = pending.pop(0)
            reference.advance(at - reference.sim.steps)
            reference.receive('steer_torque', value)
        reference.advance(steps - reference.sim.steps)
        assert np.array_equal(reference.sim.q, q)
    assert np.max(np.abs(published[-1][1] - published[0][1])) > 0.1


# ------------------------------------------------------------------------------------------
# the end of a run with a duration: the bicycle stopped for good ends it (as simulate ends)

def _falling_loop(**settings):
    """A SimulationLoop of a bicycle that falls alone (2 m/s: |steer| beyond steer_limit at
    0.920 s), recording its publications."""
    loop = SimulationLoop(Simulator(), dict(st.defaults(), initial_speed=2.0, **settings))
    loop.published = []
    loop.on_publish = lambda: loop.published.append(loop.clock_ns)
    return loop


def _driver_thread(loop, real_time_factor, end_ns):
    import threading
    from bicycle_sim.loop.driver import Driver
    from bicycle_sim.loop.realtime import FixedRateScheduler
    driver = Driver(loop, FixedRateScheduler(0.001, real_time_factor), end_ns=end_ns)
    driver.ends = []
    driver.on_end = lambda: driver.ends.append(loop.clock_ns) or driver.stop.set()
    thread = threading.Thread(target=driver.run)
    thread.start()
    return driver, thread


@pytest.mark.parametrize('real_time_factor', [0.0, 50.0])
def test_a_fall_with_on_fall_stop_ends_a_run_with_an_end_at_once(real_time_factor):
    loop = _falling_loop()
    driver, thread = _driver_thread(loop, real_time_factor, 6_000_000_000)
    thread.join(30.0)
    assert not thread.is_alive()
    assert loop.fallen and loop.fall_reason == 'steer' and loop.falls == 1
    fall_ns = loop.clock_ns
    assert driver.ends == [fall_ns] and 900_000_000 < fall_ns < 950_000_000
    assert loop.published[-1] == fall_ns   # the state at the fall went out
    stats = driver.statistics(0.0)
    assert stats['state'] == 'fallen' and stats['falls'] == 1
    assert stats['steps'] == loop.steps_taken == loop.sim.steps == fall_ns // 1_000_000


def test_a_run_without_an_end_waits_for_a_reset_and_counts_only_the_steps_taken():
    """Real time, no end: fallen, the bicycle stands; the ticks go on (the frozen state is
    published at the wall rate), the steps do not."""
    import time
    loop = _falling_loop()
    driver, thread = _driver_thread(loop, 50.0, None)
    try:
        wait = time.monotonic() + 30.0
        while not loop.fallen and time.monotonic() < wait:
            time.sleep(0.005)
        assert loop.fallen
        fall_ns, ticks = loop.clock_ns, driver.scheduler.statistics.ticks
        time.sleep(0.2)                         # 10 s of the grid at a factor of 50
        assert thread.is_alive() and driver.ends == [] and loop.clock_ns == fall_ns
        stats = driver.statistics(0.0)
        assert stats['steps'] == fall_ns // 1_000_000 and stats['ticks'] > ticks + 1000
    finally:
        driver.stop.set()
        thread.join(10.0)


@pytest.mark.parametrize('real_time_factor', [0.0, 20.0])
def test_paused_ticks_are_not_steps(real_time_factor):
    """Paused (in real time the ticks go on, publishing the frozen state) no step counts;
    the steps granted while paused do."""
    import time
    loop = SimulationLoop(Simulator(), st.defaults())
    loop.tick(250)
    loop.pause(True)
    driver, thread = _driver_thread(loop, real_time_factor, 10_000_000_000)
    try:
        time.sleep(0.2)                          # 4 s of the grid at a factor of 20
        stats = driver.statistics(0.0)
        assert loop.clock_ns == 250_000_000 and driver.ends == [] and thread.is_alive()
        assert stats['state'] == 'paused' and stats['steps'] == 250
        assert stats['ticks'] > (1000 if real_time_factor else -1)   # ~4000 in real time
        loop.grant(5)
        wait = time.monotonic() + 10.0
        while loop.granting and time.monotonic() < wait:
            time.sleep(0.005)
        assert driver.statistics(0.0)['steps'] == 255 and loop.clock_ns == 255_000_000
    finally:
        driver.stop.set()
        thread.join(10.0)


def test_a_failed_integration_ends_a_run_with_an_end():
    loop = SimulationLoop(Simulator(), dict(st.defaults(), initial_speed=0.0, initial_roll=0.3,
                                            initial_roll_rate=0.0, fall_angle=1.55,
                                            steer_limit=np.pi, command_timeout=0.0))
    loop.receive('roll_torque', 200.0)
    driver, thread = _driver_thread(loop, 0.0, 6_000_000_000)
    thread.join(30.0)
    assert not thread.is_alive() and loop.diverged and not loop.fallen
    assert driver.ends == [loop.clock_ns] and loop.clock_ns < 1_000_000_000
    assert driver.statistics(0.0)['steps'] == loop.clock_ns // 1_000_000


def test_falls_with_on_fall_reset_run_to_the_end():
    loop = _falling_loop(on_fall='reset')
    driver, thread = _driver_thread(loop, 0.0, 2_000_000_000)
    thread.join(30.0)
    assert not thread.is_alive() and driver.ends == [2_000_000_000]
    assert loop.falls == 2 and not loop.fallen
    assert driver.statistics(0.0)['steps'] == 2000


def test_a_fall_during_granted_steps_ends_a_run_with_an_end():
    loop = _falling_loop()
    loop.done = []
    loop.on_steps_done = lambda taken, cancelled: loop.done.append((taken, cancelled))
    loop.pause(True)
    loop.grant(5000)
    driver, thread = _driver_thread(loop, 1.0, 6_000_000_000)
    thread.join(30.0)
    assert not thread.is_alive() and loop.fallen and loop.paused
    assert loop.done == [(loop.sim.steps, False)] and driver.ends == [loop.clock_ns]
    assert loop.published[-1] == loop.clock_ns
    assert driver.statistics(0.0)['steps'] == loop.clock_ns // 1_000_000 == loop.sim.steps
