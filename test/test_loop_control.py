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
