"""Tests of bicycle_sim.realtime: deadlines, catch-up, resynchronisation, statistics (no ROS)."""

import sys
import time

import pytest

from bicycle_sim.loop import realtime

from bicycle_sim.loop.realtime import FixedRateScheduler, LoopStatistics, sleep_until


def test_deadlines_are_computed_from_the_origin_without_accumulation():
    s = FixedRateScheduler(0.001, 1.0)
    s.start(100.0)
    assert s.next_deadline() == pytest.approx(100.001, abs=1e-12)
    # A million ticks later the deadline is exactly origin + k * period (no summed error).
    for _ in range(1000):
        s.advance(1000)
    assert s.next_deadline() == 100.0 + 1_000_001 * 0.001
    assert s.deadline(2_000_000) == pytest.approx(2100.0, abs=1e-9)


def test_real_time_factor_scales_the_wall_clock_period():
    s = FixedRateScheduler(0.001, 2.0)
    s.start(0.0)
    assert s.next_deadline() == pytest.approx(0.0005)
    s = FixedRateScheduler(0.001, 0.5)
    s.start(0.0)
    assert s.next_deadline() == pytest.approx(0.002)


def test_poll_on_time_returns_one_tick_and_no_missed_deadline():
    s = FixedRateScheduler(0.001, 1.0)
    s.start(0.0)
    assert s.poll(0.0009) == 0       # early: nothing due, nothing recorded
    assert s.statistics.wakeups == 0
    for k in range(1, 101):
        now = k * 0.001 + 20e-6      # 20 us late every time
        assert s.poll(now) == 1
        s.advance(1)
    st = s.statistics
    assert (st.wakeups, st.ticks, st.missed_deadlines) == (100, 100, 0)
    assert st.percentile(50) == pytest.approx(21e-6, abs=1.5e-6)
    assert st.max_lateness == pytest.approx(20e-6, abs=1e-9)
    assert 0.0 <= s.lag() < 0.001


def test_a_late_wakeup_is_caught_up_and_counted():
    s = FixedRateScheduler(0.001, 1.0)
    s.start(0.0)
    assert s.poll(0.0053) == 5        # ticks 1..5 are due
    s.advance(5)
    st = s.statistics
    assert st.missed_deadlines == 4
    assert st.max_lateness == pytest.approx(0.0043)
    # Back on the grid: the next deadline is tick 6, not 'now + period'.
    assert s.next_deadline() == pytest.approx(0.006)
    assert s.lag() == pytest.approx(0.0003)


def test_a_restart_drops_the_lag_instead_of_catching_it_up():
    s = FixedRateScheduler(0.001, 1.0)
    s.start(0.0)
    s.poll(0.001)
    s.advance(1)
    assert s.poll(0.3005) == 299          # 0.3 s behind (under max_lag): a burst of 299
    s.restart(0.3005)                     # what the driver does when the bicycle resumes
    assert s.poll(0.3005) == 0 and s.lag(0.3005) == 0.0
    assert s.poll(0.3015) == 1
    s.advance(1)
    assert s.total_ticks == 2             # the count since start() is kept


def test_no_drift_over_a_long_run_with_jittery_wakeups():
    s = FixedRateScheduler(0.001, 1.0)
    s.start(0.0)
    now = 0.0
    for i in range(60_000):
        now = max(now, s.next_deadline()) + (i % 7) * 13e-6   # jitter, sometimes > a period
        if i % 997 == 0:
            now += 0.0042
        n = s.poll(now)
        s.advance(n)
    # Simulated time equals elapsed wall time within one period.
    assert 0.0 <= now - s.total_ticks * 0.001 < 0.001
    assert s.statistics.missed_deadlines > 0
    assert s.statistics.resynchronisations == 0


def test_falling_far_behind_resynchronises_and_counts_dropped_ticks():
    s = FixedRateScheduler(0.001, 1.0, max_lag=0.5)
    s.start(0.0)
    assert s.poll(2.0005) == 1            # 2000 ticks due, 2 s late: drop 1999
    s.advance(1)
    st = s.statistics
    assert (st.resynchronisations, st.dropped_ticks) == (1, 1999)
    assert s.next_deadline() == pytest.approx(2.0015)
    assert s.poll(2.0016) == 1


def test_changing_the_real_time_factor_restarts_the_grid():
    s = FixedRateScheduler(0.001, 1.0)
    s.start(0.0)
    s.advance(s.poll(0.010))
    s.set_real_time_factor(10.0, 0.0105)
    assert s.real_time_factor == 10.0
    assert s.next_deadline() == pytest.approx(0.0106)
    assert s.total_ticks == 10


def test_as_fast_as_possible_never_throttles():
    s = FixedRateScheduler(0.001, 0.0)
    s.start(0.0)
    assert s.next_deadline() is None
    assert s.poll(0.0) == 1
    assert s.poll(0.0, limit=10) == 10
    assert s.lag(5.0) == 0.0


@pytest.mark.parametrize('kwargs', [{'period': 0.0}, {'period': -1.0},
                                    {'period': float('nan')}, {'real_time_factor': -1.0},
                                    {'real_time_factor': float('inf')}, {'max_lag': 0.0}])
def test_invalid_arguments_are_rejected_with_the_value(kwargs):
    args = {'period': 0.001, 'real_time_factor': 1.0, 'max_lag': 0.5}
    args.update(kwargs)
    with pytest.raises(ValueError, match='must be'):
        FixedRateScheduler(**args)


def test_statistics_percentiles_and_summary():
    st = LoopStatistics(resolution=1e-6, limit=0.01)
    for i in range(100):
        st.record_wakeup(i * 1e-6, 1)
    st.record_wakeup(0.5, 3)                  # beyond the histogram: last bin, exact max
    st.record_wakeup(-1e-6, 1)                # clock noise: counted as 0
    assert st.wakeups == 102
    assert st.missed_deadlines == 2
    assert st.percentile(50) == pytest.approx(50e-6, abs=1.01e-6)
    assert st.percentile(100) == 0.5
    assert st.max_lateness == 0.5
    summary = st.summary()
    assert set(summary) == {'ticks', 'wakeups', 'missed_deadlines', 'resynchronisations',
                            'dropped_ticks', 'lateness_mean', 'lateness_p50', 'lateness_p99',
                            'lateness_max'}
    st.reset()
    assert st.wakeups == 0 and st.percentile(99) == 0.0


def test_sleep_until_waits_for_the_deadline_with_a_fake_clock():
    t = [0.0]
    naps = []

    def sleep(dt):
        naps.append(dt)
        t[0] += dt

    def clock():
        t[0] += 1e-6   # every reading costs a microsecond (the busy-wait terminates)
        return t[0]

    assert sleep_until(0.01, clock=clock, sleep=sleep, spin=0.001)
    assert t[0] >= 0.01
    assert naps and naps[0] == pytest.approx(0.009, abs=1e-5)
    # max_sleep caps one nap and reports that the deadline was not reached.
    t[0], naps[:] = 0.0, []
    assert not sleep_until(1.0, clock=clock, sleep=sleep, max_sleep=0.05)
    assert naps == [0.05]


@pytest.mark.timing
def test_sleep_until_real_clock():
    deadline = time.monotonic() + 0.003
    assert sleep_until(deadline, spin=200e-6)
    assert time.monotonic() >= deadline


def test_reduce_timer_slack_returns_a_bool():
    assert realtime.reduce_timer_slack() in (True, False)
    if sys.platform.startswith('linux'):
        assert realtime.reduce_timer_slack() is True


def test_sleep_until_ends_early_when_woken():
    import threading
    wake = threading.Event()
    wake.set()
    start = time.monotonic()
    assert not sleep_until(start + 10.0, spin=0.001, wake=wake)
    assert time.monotonic() - start < 1.0
    wake.clear()
    assert sleep_until(time.monotonic() + 0.002, spin=0.001, wake=wake)
