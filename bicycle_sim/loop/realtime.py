"""Fixed-rate, wall-clock-locked scheduling for the simulation loop (ROS-free).

The node steps the simulator in ticks of one integration step ``period`` [s].  Tick ``k``
(counted from the scheduler's origin) is due at the wall-clock time::

    deadline(k) = origin + k * period / real_time_factor

so the simulation time after tick ``k``, ``k * period``, equals the elapsed wall-clock time
times the real-time factor.  Deadlines are computed from the origin, never accumulated, so
there is no drift: a late wake-up is caught up by running every tick that is due at once
(``Simulator.step(n=k)``), and the loop is back on the grid.

Terms used in the statistics (:class:`LoopStatistics`):

``lateness``
    Wall-clock time [s] between the deadline of the tick a wake-up is for and the moment it
    is run.  The node wakes for the ticks that anybody sees (a publication, a sensor reading,
    the end of the run) and for commands: the ticks in between nobody observes, so they are
    run at the next wake-up (see :class:`bicycle_sim.loop.driver.Driver`).
``missed deadlines``
    Ticks run only after the deadline of the following tick had passed as well (a wake-up that
    finds ``n`` ticks due after the one it is for counts ``n``); they were caught up, so the
    simulation clock did not drift.
``resynchronisations`` / ``dropped ticks``
    When the loop falls behind by more than ``max_lag`` seconds of wall-clock time (a stopped
    process, a debugger, an overloaded machine), catching up would freeze the published output
    for a long time; instead all but one due tick are dropped and the origin is moved.  This is
    the only way the simulation clock drifts from the wall clock, and it is counted.

``real_time_factor == 0`` means as fast as possible: :meth:`FixedRateScheduler.poll` never
throttles.  Everything takes the current time as an argument, so the class is deterministic
and unit-tested without a clock (``test/test_realtime.py``); :func:`sleep_until` is the one
function that actually waits.
"""

import ctypes
import ctypes.util
import math
import sys
import time

import numpy as np

__all__ = ['FixedRateScheduler', 'LoopStatistics', 'reduce_timer_slack', 'sleep_until']

#: Relative tolerance when deciding which ticks are due (guards floor() against rounding).
_EPS = 1e-9


class LoopStatistics:
    """Counters and a lateness histogram of a fixed-rate loop (cheap enough for every tick).

    Lateness values are binned with ``resolution`` [s] up to ``limit`` [s] (values above go
    into the last bin; the maximum is kept exactly), so percentiles are exact to one bin.
    """

    def __init__(self, resolution=1e-6, limit=0.05):
        if not resolution > 0.0 or not limit > resolution:
            raise ValueError(f'need 0 < resolution < limit, got {resolution!r}, {limit!r}')
        self.resolution = float(resolution)
        self._bins = int(math.ceil(limit / resolution)) + 1
        self.reset()

    def reset(self):
        """Forget everything recorded."""
        self._histogram = [0] * self._bins   # a list: cheaper to increment than numpy
        self.wakeups = 0
        self.ticks = 0
        self.missed_deadlines = 0
        self.resynchronisations = 0
        self.dropped_ticks = 0
        self.max_lateness = 0.0
        self._sum = 0.0

    def record_wakeup(self, lateness, due):
        """Record a wake-up that found ``due`` >= 1 ticks due, the first ``lateness`` [s] late."""
        if lateness < 0.0:
            lateness = 0.0
        self.wakeups += 1
        self.missed_deadlines += due - 1
        self._sum += lateness
        if lateness > self.max_lateness:
            self.max_lateness = lateness
        index = int(lateness / self.resolution)
        self._histogram[index if index < self._bins else self._bins - 1] += 1

    def record_ticks(self, n):
        """Record ``n`` ticks run."""
        self.ticks += n

    def record_resynchronisation(self, dropped):
        """Record a resynchronisation that dropped ``dropped`` ticks."""
        self.resynchronisations += 1
        self.dropped_ticks += dropped

    def percentile(self, p):
        """Return the ``p``-th percentile (0..100) of the lateness [s] (upper bin edge), or 0.

        Capped at the maximum; in the overflow bin (beyond ``limit``) it is the maximum.
        """
        if self.wakeups == 0:
            return 0.0
        cumulative = np.cumsum(self._histogram)
        index = int(np.searchsorted(cumulative, p / 100.0 * self.wakeups, side='left'))
        if index >= self._bins - 1:   # the overflow bin
            return self.max_lateness
        return min((index + 1) * self.resolution, self.max_lateness)

    @property
    def mean_lateness(self):
        """Mean lateness [s] of the wake-ups, or 0."""
        return self._sum / self.wakeups if self.wakeups else 0.0

    def summary(self):
        """Return the statistics as a flat dict (lateness in seconds)."""
        return {
            'ticks': self.ticks,
            'wakeups': self.wakeups,
            'missed_deadlines': self.missed_deadlines,
            'resynchronisations': self.resynchronisations,
            'dropped_ticks': self.dropped_ticks,
            'lateness_mean': self.mean_lateness,
            'lateness_p50': self.percentile(50.0),
            'lateness_p99': self.percentile(99.0),
            'lateness_max': self.max_lateness,
        }


class FixedRateScheduler:
    """Deadlines ``origin + k * period / real_time_factor`` and which ticks are due.

    Parameters
    ----------
    period : float
        Tick period [s] in simulation time (the integration step), > 0.
    real_time_factor : float
        Simulation seconds per wall-clock second, >= 0; 0 = as fast as possible.
    max_lag : float
        Wall-clock lag [s] beyond which the loop resynchronises instead of catching up.

    Use: ``start(now)``; then repeatedly sleep until :meth:`next_deadline`, call
    ``n = poll(now)``, run ``n`` ticks and call :meth:`advance`.
    """

    def __init__(self, period, real_time_factor=1.0, max_lag=0.5, statistics=None):
        period = float(period)
        if not (math.isfinite(period) and period > 0.0):
            raise ValueError(f'period must be a positive number of seconds, got {period!r}')
        max_lag = float(max_lag)
        if not max_lag > 0.0:
            raise ValueError(f'max_lag must be positive, got {max_lag!r}')
        self.period = period
        self.max_lag = max_lag
        self.statistics = LoopStatistics() if statistics is None else statistics
        self._rtf = self._check_rtf(real_time_factor)
        self._origin = None
        self._k = 0          # ticks run since the origin
        self.total_ticks = 0  # ticks run since start()
        self._last_poll = None

    @staticmethod
    def _check_rtf(real_time_factor):
        rtf = float(real_time_factor)
        if not (math.isfinite(rtf) and rtf >= 0.0):
            raise ValueError(f'real_time_factor must be finite and >= 0, got {rtf!r}')
        return rtf

    @property
    def real_time_factor(self):
        """Simulation seconds per wall-clock second (0: as fast as possible)."""
        return self._rtf

    @property
    def origin(self):
        """Wall-clock time [s] of tick 0 of the current grid (None before start())."""
        return self._origin

    def start(self, now):
        """Start the grid at wall-clock time ``now`` [s]: tick 1 is due one period later."""
        self._origin = float(now)
        self._k = 0
        self.total_ticks = 0
        self._last_poll = None

    def set_real_time_factor(self, real_time_factor, now):
        """Change the real-time factor; the grid restarts at ``now`` (no burst, no pause)."""
        self._rtf = self._check_rtf(real_time_factor)
        self.restart(now)

    def restart(self, now):
        """The grid restarts at ``now``: ticks that were due are not caught up (after a pause,
        when the lag that built up while nothing moved must not become a burst of steps)."""
        self._origin = float(now)
        self._k = 0
        self._last_poll = None

    def deadline(self, k):
        """Wall-clock deadline [s] of tick ``k`` of the current grid (None if unthrottled)."""
        if self._rtf == 0.0:
            return None
        return self._origin + k * self.period / self._rtf

    def next_deadline(self, ticks=1):
        """Wall-clock deadline [s] of the tick ``ticks`` ahead (None if unthrottled)."""
        return self.deadline(self._k + ticks)

    def lag(self, now=None):
        """Wall-clock time [s] by which the ticks run trail ``now`` (default: the last poll).

        This is the drift of the simulation clock against the wall clock (in wall seconds); at
        a poll, once the due ticks are run, it is below one period ``period / rtf``.
        """
        if self._rtf == 0.0 or self._origin is None:
            return 0.0
        if now is None:
            now = self._last_poll
            if now is None:
                return 0.0
        return (now - self._origin) - self._k * self.period / self._rtf

    def due(self, now):
        """How many ticks are due at ``now`` (0 unthrottled); nothing is recorded."""
        if self._rtf == 0.0:
            return 0
        return max(0, int(math.floor((now - self._origin) * self._rtf / self.period + _EPS))
                   - self._k)

    def poll(self, now, limit=None, first=1):
        """Return how many ticks are due at ``now`` and record the wake-up statistics.

        ``first``: the tick ahead that the wake-up is for (the next one anybody sees; the
        ticks before it are run at the wake-up too).  Its lateness is recorded, and the ticks
        due after it count as missed; before it is due nothing is recorded.
        Unthrottled (``real_time_factor == 0``) it returns ``limit`` (default 1).  A lateness
        above ``max_lag`` triggers a resynchronisation: the ticks after ``first`` are dropped
        and the origin moves so that the grid continues from ``now``.
        """
        if self._rtf == 0.0:
            return 1 if limit is None else int(limit)
        self._last_poll = now
        due = self.due(now)
        if due < first:
            return due
        lateness = now - self.deadline(self._k + first)
        self.statistics.record_wakeup(lateness, due - first + 1)
        if lateness > self.max_lag:
            self.statistics.record_resynchronisation(due - first)
            # Tick k + first is run now: move the origin so that its deadline is now.
            self._origin = now - (self._k + first) * self.period / self._rtf
            due = first
        return due

    @property
    def ticks(self):
        """Ticks run since the origin of the current grid."""
        return self._k

    def advance(self, n):
        """Record that ``n`` ticks were run."""
        self._k += n
        self.total_ticks += n
        self.statistics.record_ticks(n)


def sleep_until(deadline, clock=time.monotonic, sleep=time.sleep, spin=0.0, max_sleep=None,
                wake=None):
    """Wait until ``clock() >= deadline``: sleep until ``spin`` [s] before it, then busy-wait.

    ``max_sleep`` [s] caps one sleep so the caller can check for a stop request; the function
    then returns early (False).  With ``wake`` (a threading.Event) the sleep is a wait on it,
    and ends early (False) when it is set.  Returns True when the deadline was reached.
    """
    remaining = deadline - clock()
    if remaining - spin > 0.0:
        nap = remaining - spin
        capped = max_sleep is not None and nap > max_sleep
        if capped:
            nap = max_sleep
        if wake is None:
            sleep(nap)
        elif wake.wait(nap):
            return False
        if capped:
            return clock() >= deadline
    while clock() < deadline:
        pass
    return True


def reduce_timer_slack(nanoseconds=1000):
    """Set the calling thread's timer slack (Linux ``PR_SET_TIMERSLACK``); True on success.

    The default slack of 50 us lets the kernel wake a sleeping thread that much later than
    asked, which shows directly in the loop's lateness.
    """
    if not sys.platform.startswith('linux'):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library('c') or None, use_errno=True)
        return libc.prctl(29, ctypes.c_ulong(int(nanoseconds)), 0, 0, 0) == 0  # PR_SET_TIMERSLACK
    except (OSError, AttributeError):
        return False
