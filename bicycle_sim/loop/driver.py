"""What drives a :class:`~bicycle_sim.loop.simulation.SimulationLoop` in the node (ROS-free).

:class:`Driver` is the node's stepping thread: it ticks the loop

* in real time (``real_time_factor > 0``): locked to the wall clock times the factor by a
  :class:`~bicycle_sim.loop.realtime.FixedRateScheduler` (late ticks caught up, counted).  It
  wakes at the deadline of the next tick anybody sees (a publication, a sensor reading, the
  end) and when a command arrives (:meth:`Driver.submit`), and runs the ticks due by then: a
  command acts from the step due at its arrival, exactly as if every step had run at its
  deadline, and nothing between two wake-ups is observable, so the published run is that of
  stepping at every deadline with a tenth of the wake-ups (1 kHz steps, 100 Hz publication);
* as fast as possible (``real_time_factor == 0``), a publication period per tick call, and in
  **lockstep** (:class:`Lockstep`): after each publication it waits until every torque topic
  that has a publisher has answered (``joint_command``: stamped with a message of the period),
  or a timeout of wall time (counted), so a controller and the simulator run as one
  deterministic program;
* through a grant of steps while paused (``SimulationLoop.grant``: StepSimulation), as fast as
  possible at any real-time factor;
* until the clock reaches ``end_ns`` (the node's ``duration``, simulated time), exactly, or,
  in a run with an ``end_ns``, until the bicycle stops for good before it (``loop.stopped``: a
  fall with ``on_fall: stop``, a reset after a fall that failed, a failed integration): the
  run ends at once with the state at the stop, as headless ``bicycle_sim simulate`` does.  (A
  run without an end waits for a reset; paused time never counts, so a paused run with an end
  waits to be resumed.)

:meth:`Driver.statistics` counts as ``steps`` the steps integrated (``loop.steps_taken``);
``ticks`` are the ticks of the fixed-rate grid run, which go on while nothing moves (paused,
fallen), and which the lateness statistics are about.

While nothing moves at ``real_time_factor == 0`` (paused, fallen) it calls the publication
hook at the publication rate of the wall clock, as the ticks do in real time: the node
publishes only what a clock that has not been published yet shows (the frozen state once,
the state after a reset of the clock to 0), never the same stamp again
(:mod:`bicycle_sim.ros.publication`).
"""

import collections
import threading
import time

from bicycle_sim.interface.topics import JOINT_COMMAND_TOPIC
from bicycle_sim.loop.clock import s_from_ns
from bicycle_sim.loop.realtime import reduce_timer_slack, sleep_until


class Lockstep:
    """After each publication, wait for the answers of every command topic with a publisher.

    ``sources()`` maps the command topics that have a publisher now to their number of
    publishers (the node asks its ROS graph; cached by the caller).  The stepping thread calls
    :meth:`sent` for each stamped message a controller may answer (a sensor reading) as it
    goes out, :meth:`expect` at a publication before the state goes out, and :meth:`wait`
    before it steps on; the node calls :meth:`received` for each command it took.

    On :data:`STAMPED` (``joint_command``) an answer carries the stamp of the message it
    answers.  One period runs from the end of one wait to the end of the next; the node waits
    for one answer from each publisher stamped with a message of this period (the state, or a
    sensor reading sent in it, whose answer may come before the state is published), and
    :meth:`accepts` tells it to drop the others (stale: answers to earlier periods, counted).
    An accepted answer belongs to the period that accepted it: the period does not end
    between :meth:`accepts` and :meth:`received` (the command is applied in between), so an
    answer that comes as a period closes is neither lost nor credited to the next one.
    So no timing of the processes can pair a command with the wrong state, as long as a
    controller answers one message per period (the balance controller answers every state, or
    with its sensors every encoder reading: by default at the publication rate).

    The Float64 topics carry no stamp: the first command on each after a publication answers
    it.  That holds once no answer to an earlier publication is in flight: :meth:`drain` (at
    every resume: the frozen state was published once, and a controller that started while
    paused got it latched and answered it, perhaps just before the resume) waits until the
    Float64 commands stop coming.  A timeout breaks that order until the next drain (it is
    counted and reported).  Stamped answers need no drain: the first period after a resume
    publishes a later stamp than the frozen state's, so a late answer to that is stale.  (So
    the balance controller's watchdog, which sends stamped zero torques every 0.1 s while it
    gets no input, does not keep a resume waiting.)  While nothing moves no state is published
    and the node calls :meth:`refresh` instead, so that :attr:`publishers` says who will be
    waited for once it moves.
    """

    #: The command topic whose answers are matched by their stamp.
    STAMPED = JOINT_COMMAND_TOPIC
    #: A resume waits until no Float64 command has come for this long [s] of wall time (at
    #: most DRAIN_LIMIT): the answers to the frozen state (published once, latched) are in.
    DRAIN_QUIET = 0.1
    DRAIN_LIMIT = 2.0
    #: A period ends at the latest this long [s] after an answer it accepted, received or not.
    IN_FLIGHT_LIMIT = 1.0

    def __init__(self, timeout, sources, on_timeout=None):
        """``on_timeout(missing)``: called (stepping thread) with the topics that did not
        answer within ``timeout`` [s] of wall time."""
        self.timeout = float(timeout)
        self._sources = sources
        self._on_timeout = on_timeout or (lambda missing: None)
        self._cond = threading.Condition()
        self._waiting = {}          # topic -> answers still to come after the publication
        self._stamps = set()        # of the messages sent in this period [ns]
        self._taken = 0             # stamped answers of this period taken before it
        self._in_flight = 0         # stamped answers accepted, not yet received
        self._last_unstamped = 0.0    # when the last Float64 command came [monotonic s]
        #: Publications answered in time, and those whose wait ran into the timeout.
        self.answered = 0
        self.timeouts = 0
        #: Stamped commands dropped because they answered no message of their period.
        self.stale = 0
        #: The topics that did not answer at the last timeout.
        self.missing = ()
        #: {command topic: publishers} at the last publication: the answers it waited for.
        self.publishers = {}

    def sent(self, stamp_ns):
        """A message stamped ``stamp_ns`` that a controller may answer is about to go out."""
        with self._cond:
            self._stamps.add(int(stamp_ns))

    def expect(self, stamp_ns):
        """The state stamped ``stamp_ns`` is about to be published: wait for its answers."""
        sources = self._sources()
        with self._cond:
            self.publishers = dict(sources)
            self._stamps.add(int(stamp_ns))
            waiting = {}
            for name, count in sources.items():
                left = count - self._taken if name == self.STAMPED else min(count, 1)
                if left > 0:
                    waiting[name] = left
            self._waiting = waiting

    def refresh(self):
        """Ask for the command publishers again (:attr:`publishers`), waiting for nothing."""
        sources = self._sources()
        with self._cond:
            self.publishers = dict(sources)

    def accepts(self, stamp_ns):
        """Whether a stamped command stamped ``stamp_ns`` answers a message of this period
        (then the caller applies it and calls :meth:`received`); if not it is stale
        (counted)."""
        with self._cond:
            if stamp_ns in self._stamps:
                self._in_flight += 1
                return True
            self.stale += 1
            return False

    def received(self, name):
        """A command on ``name`` was taken."""
        with self._cond:
            if name != self.STAMPED:
                self._last_unstamped = time.monotonic()
            elif self._in_flight:
                self._in_flight -= 1
                self._cond.notify_all()
            left = self._waiting.get(name, 0)
            if left > 1:
                self._waiting[name] = left - 1
            elif left == 1:
                del self._waiting[name]
                if not self._waiting:
                    self._cond.notify_all()
            elif name == self.STAMPED:
                self._taken += 1

    def _next_period(self):
        """(Holding the lock.)  Once the answers accepted in this period are received (they
        are being applied: at most :data:`IN_FLIGHT_LIMIT` s), the next period begins."""
        self._cond.wait_for(lambda: not self._in_flight, self.IN_FLIGHT_LIMIT)
        self._waiting, self._stamps, self._taken, self._in_flight = {}, set(), 0, 0

    def drain(self, stop):
        """Wait until no Float64 command has arrived for :data:`DRAIN_QUIET` s (or
        ``stop``)."""
        limit = time.monotonic() + self.DRAIN_LIMIT
        while not stop.is_set():
            now = time.monotonic()
            with self._cond:
                quiet = now - self._last_unstamped
            if quiet >= self.DRAIN_QUIET or now >= limit:
                break
            stop.wait(self.DRAIN_QUIET - quiet)
        with self._cond:
            self._next_period()

    def wait(self, stop):
        """Wait for the answers (True), the timeout (False, counted) or ``stop`` (an Event);
        then the next period begins."""
        deadline = time.monotonic() + self.timeout
        with self._cond:
            try:
                while self._waiting and not stop.is_set():
                    remaining = deadline - time.monotonic()
                    if remaining <= 0.0:
                        self.timeouts += 1
                        self.missing = tuple(sorted(self._waiting))
                        self._on_timeout(self.missing)
                        return False
                    self._cond.wait(min(remaining, 0.05))
                self.answered += 1
                return True
            finally:
                self._next_period()


class Driver:
    """The stepping thread of the node (see the module docstring)."""

    def __init__(self, loop, scheduler, spin=50e-6, lockstep=None, end_ns=None,
                 on_end=None):
        self.loop = loop
        self.scheduler = scheduler
        self.spin = spin
        self.lockstep = lockstep
        self.end_ns = end_ns
        self.on_end = on_end or (lambda: None)
        self.stop = threading.Event()
        self._pending_rtf = None
        self._ended = False
        self._was_running = loop.running
        self._commands = collections.deque()   # (arrival [monotonic s], apply) in real time
        self._wake = threading.Event()
        #: Times the real-time loop woke up (for a publication, a sensor reading, the end, a
        #: command, or the 50 ms cap on one sleep).
        self.wakeups = 0

    def statistics(self, wall_start):
        """The loop statistics (the node's diagnostics values) as a dict of strings and ints;
        ``wall_start``: the monotonic time the run started."""
        s = self.scheduler.statistics.summary()
        now = time.monotonic()
        with self.loop.lock:
            clock_ns, status, falls = self.loop.clock_ns, self.loop.status, self.loop.falls
            steps = self.loop.steps_taken
        values = {
            'state': status,
            'sim_time': f'{s_from_ns(clock_ns):.6f}',
            'wall_time': f'{now - wall_start:.6f}',
            'real_time_factor_target': f'{self.scheduler.real_time_factor:g}',
            'steps': steps,
            'ticks': s['ticks'],
            'wakeups': self.wakeups,
            'missed_deadlines': s['missed_deadlines'],
            'resynchronisations': s['resynchronisations'],
            'dropped_steps': s['dropped_ticks'],
            'lateness_mean_us': f'{s["lateness_mean"] * 1e6:.1f}',
            'lateness_p50_us': f'{s["lateness_p50"] * 1e6:.1f}',
            'lateness_p99_us': f'{s["lateness_p99"] * 1e6:.1f}',
            'lateness_max_us': f'{s["lateness_max"] * 1e6:.1f}',
            'lag_us': f'{self.scheduler.lag() * 1e6:.1f}',
            'falls': falls,
        }
        if self.lockstep is not None:
            values['lockstep_answered'] = self.lockstep.answered
            values['lockstep_timeouts'] = self.lockstep.timeouts
            values['lockstep_stale'] = self.lockstep.stale
            values['lockstep_publishers'] = ','.join(
                f'{name}={count}' for name, count in sorted(self.lockstep.publishers.items())
                if count) or 'none'
        return values

    def submit(self, apply):
        """Take a command: ``apply()`` puts it into the loop (any thread).

        As fast as possible it is applied at once.  In real time the stepping thread applies
        it, woken for it, after the steps that were due when it arrived: so it acts from the
        step it would have acted from had every step run at its deadline.
        """
        if self.scheduler.real_time_factor == 0.0:
            apply()
            return
        self._commands.append((time.monotonic(), apply))
        self._wake.set()

    def _take_commands(self):
        """Apply the commands that came, each after the steps due at its arrival."""
        loop, scheduler = self.loop, self.scheduler
        self._wake.clear()   # before the queue is read: a command after this sets it again
        while self._commands:
            arrival, apply = self._commands.popleft()
            if scheduler.real_time_factor > 0.0 and loop.running and not loop.granting:
                self._run_ticks(scheduler.due(arrival))
            apply()

    def _ticks_to_output(self):
        """Ticks (>= 1) to the next one anybody sees: a publication, a sensor reading,
        the end of the run."""
        loop = self.loop
        n = loop.ticks_to_publication()
        if loop.sensors is not None and loop.running:
            n = min(n, loop.sensors.steps_until_event())
        return max(1, self._ticks(n))

    def _real_time_tick(self):
        """Real time: sleep until the next tick anybody sees or a command arrives; run the
        ticks due by then.  The ticks in between run late, at that wake-up, with the torques
        they would have had at their deadlines, so what is published is what stepping at
        every deadline would publish, for a tenth of the wake-ups."""
        scheduler = self.scheduler
        first = self._ticks_to_output()
        sleep_until(scheduler.next_deadline(first), spin=self.spin, max_sleep=0.05,
                    wake=self._wake)
        self.wakeups += 1
        start = scheduler.ticks
        self._take_commands()   # (clears the wake-up: a stale one would busy-loop)
        first = max(1, first - (scheduler.ticks - start))
        self._run_ticks(scheduler.poll(time.monotonic(), first=first))

    def set_real_time_factor(self, real_time_factor):
        """Change the real-time factor (from any thread; applied by the stepping thread)."""
        self._pending_rtf = float(real_time_factor)

    def _ticks(self, n):
        """At most n, and while the bicycle moves not past end_ns."""
        loop = self.loop
        if self.end_ns is not None and loop.running:
            n = min(n, max(0, loop.clock.steps_at(self.end_ns) - loop.sim.steps))
        return n

    def _end_reached(self):
        """True once the run with an end_ns is over: the clock is at end_ns, or the bicycle
        stopped for good (``loop.stopped``); the first time, the final state is published
        (unless that tick just did) and on_end runs."""
        loop = self.loop
        if (not self._ended and self.end_ns is not None
                and (loop.clock_ns >= self.end_ns or loop.stopped)):
            self._ended = True
            if loop.phase != 0:
                loop.phase = 0
                loop.on_publish()
            self.on_end()
        return self._ended

    def run(self):
        """Tick until :attr:`stop` is set (exceptions propagate to the caller)."""
        reduce_timer_slack()
        loop, scheduler = self.loop, self.scheduler
        scheduler.start(time.monotonic())
        while not self.stop.is_set():
            if self._pending_rtf is not None:
                rtf, self._pending_rtf = self._pending_rtf, None
                scheduler.set_real_time_factor(rtf, time.monotonic())
            if self._commands:
                self._take_commands()
            if loop.granting:
                loop.tick(loop.ticks_to_publication())
                if not loop.granting:   # done: real time goes on from now
                    scheduler.restart(time.monotonic())
                continue
            if self._end_reached():
                self.stop.wait(0.05)
                continue
            running = loop.running
            if running and not self._was_running:   # resumed (or reset after a fall)
                if self.lockstep is not None:
                    self.lockstep.drain(self.stop)   # the answers to the frozen state in
                # Real time goes on from now: a lag that built up while nothing moved (a
                # loaded machine at start-up, a slow reset) is not caught up in a burst.
                scheduler.restart(time.monotonic())
            self._was_running = running
            if scheduler.real_time_factor > 0.0:
                self._real_time_tick()
                continue
            if running:
                n = loop.ticks_to_publication()
            else:   # as fast as possible, but nothing to step: at the wall rate, the node
                # publishes what changed (a reset of the clock), never a stamp again
                self.stop.wait(loop.publish_ratio / loop.rate_hz)
                loop.phase = 0
                loop.on_publish()
                continue
            self._run_ticks(n)

    def _run_ticks(self, n):
        loop, scheduler = self.loop, self.scheduler
        while n > 0 and not self.stop.is_set() and not loop.granting:
            chunk = min(n, loop.ticks_to_publication())
            limited = self._ticks(chunk)
            if limited == 0:
                self._end_reached()
                return
            published = limited == loop.ticks_to_publication()
            loop.tick(limited)
            scheduler.advance(limited)
            n -= limited
            if (published and self.lockstep is not None and loop.running
                    and scheduler.real_time_factor == 0.0):
                self.lockstep.wait(self.stop)
            if self._end_reached() or limited < chunk:   # at end_ns, or stopped for good
                return
