"""One run of the bicycle, ROS-free: the :class:`SimulationLoop` every front end drives.

The node (in real time), ``bicycle_sim simulate --output`` (as fast as possible) and
``bicycle_sim replay`` (against a recording) all step the bicycle through this one object, so
they apply the same torques at the same steps, detect falls at the same steps and stamp the
same clocks.  It owns:

* the :class:`~bicycle_sim.Simulator` and the initial conditions (from the settings, REP-103
  signs, :mod:`bicycle_sim.interface.conventions`);
* the torque commands (:class:`~bicycle_sim.loop.commands.TorqueCommands`: hold, timeout,
  clamp, drop non-finite), taken either as they arrive (:meth:`receive`) or from a schedule
  of recorded or scripted commands (``events``), at the step boundary they fall on;
* the step clock (:class:`~bicycle_sim.loop.clock.StepClock`): integer nanoseconds that never
  go backwards, also across resets;
* pause, fall detection (``|roll| > fall_angle``, or ``|steer| > steer_limit``: the rolling
  constraints are singular at ``|steer| = pi/2``; :attr:`fall_reason` says which) with
  ``on_fall`` (``stop`` or ``reset``),
  and divergence (an :class:`~bicycle_sim.IntegrationError` stops the bicycle until reset);
* the publication phase: every ``rate_hz / publish_rate_hz`` ticks :attr:`on_publish` runs.

Hooks (attributes, callables; the defaults do nothing), called from the stepping thread:

``on_publish()``
    At each publication tick, outside the lock (take :attr:`lock` to read the state).
``on_command(name, value, clock_ns)``
    Each command taken, as received (NaN included), at the clock at which it took effect.
``on_fall(roll)``
    A fall, under the lock, before an ``on_fall: reset`` resets; :attr:`fall_reason` is
    ``'roll'`` or ``'steer'``.
``on_diverge(error)``
    The integration failed, under the lock; the bicycle stays stopped until reset.
``on_reset()``
    After every reset (service or after a fall), under the lock.
``on_reset_failed(error)``
    ``on_fall: reset`` could not reset (a ValueError); the bicycle stays fallen.
``on_event(kind, info)``
    What a recording needs to replay the run, under the lock: ``'reset'`` (after every reset
    but the one in the constructor, and after :meth:`set_state`; info ``cause``:
    ``'request'``, ``'fall'`` or ``'state'``, ``state``: ``{'q': [...], 'u': [...]}`` the state
    reset to; after a reset of the clock to 0 also ``time_reset_from_ns``, the clock before
    it), ``'pause'`` and ``'resume'`` (when the paused state changes) and ``'settings'`` (after
    :meth:`configure`; info ``settings``: the changes).  Every info has ``clock_ns``, the clock
    at which it happened.
``on_steps_done(taken, cancelled)``
    A :meth:`grant` of steps while paused has ended (all taken, cancelled, a fall or a
    failed integration), after its last publication; outside the lock.
``on_sensors(readings)``
    With :attr:`sensors` set (a :class:`bicycle_sim.sensors.suite.SensorSuite`): the
    readings due at this step, [(kind, reading)], under the lock.  Chunks of steps then also
    end at every sample and delivery step of the sensors, and a reset resets them.

Steps are taken in chunks that end at publication ticks, where a command arrives or times
out; the fall check runs after each chunk (one step at a time near the steer limit, so that a
steer fall ends the run at the first step beyond it).  While paused, :meth:`grant` lets an
exact number of steps run (simulation_interfaces' StepSimulation): publications every
``publish_ratio`` of them counted from the grant, and one after the last.
"""

import threading

from bicycle_sim.dynamics.names import ROLL, STEER, STEER_RATE
from bicycle_sim.errors import IntegrationError
from bicycle_sim.interface import conventions, settings as st
from bicycle_sim.loop.clock import ns_from_s, s_from_ns, StepClock
from bicycle_sim.loop.commands import NAMES, TorqueCommands


#: Within this much [rad] of steer_limit the loop steps one step at a time (the steer can move
#: ~0.02 rad a millisecond as it nears 90 degrees).
STEER_ZONE = 0.1


def _nothing(*args):
    return None


class SimulationLoop:
    """The simulator with its commands, clock, pause, falls and publication phase."""

    def __init__(self, sim, settings, clock_ns=0, events=(), reset=True):
        """Start a run of ``sim`` with ``settings`` (setting name -> value, all of them).

        clock_ns: the simulation clock [ns] at the start; events: scheduled commands
        (clock [ns], command name, value), taken at the first step boundary at or after their
        clock; reset: apply the settings' initial conditions now (False: keep ``sim``'s state,
        as replay does).  ValueError names a bad setting or initial condition.
        """
        self.sim = sim
        self.rate_hz = settings['rate_hz']   # int, or a Fraction (see StepClock)
        if abs(sim.dt * self.rate_hz - 1.0) > 1e-12:
            raise ValueError(f'the simulator step {sim.dt!r} s is not 1 / rate_hz '
                             f'({self.rate_hz} Hz)')
        self.on_publish = self.on_command = self.on_fall = _nothing
        self.on_diverge = self.on_reset = self.on_reset_failed = self.on_event = _nothing
        self.on_steps_done = self.on_sensors = _nothing
        self.sensors = None   # a SensorSuite (bicycle_sim.sensors.suite), if simulated
        self.lock = threading.RLock()
        self.clock = StepClock(self.rate_hz, clock_ns)
        self.clock_ns = int(clock_ns)
        self.settings = {}
        self.commands = TorqueCommands(dict.fromkeys(NAMES, 0.0), 0)
        self.configure(settings)
        self.paused = False
        self.fallen = False
        self.diverged = False
        self.falls = 0
        self.fall_reason = None   # of the last fall: 'roll' or 'steer'
        #: Steps integrated since the loop was made (granted ones included, across resets):
        #: ticks while nothing moves (paused, fallen, diverged) take none.
        self.steps_taken = 0
        #: False: no fall detection (replay of a recording whose resets say where it fell).
        self.detect_falls = True
        self.error = None
        self.phase = 0
        #: Steps still to take while paused (:meth:`grant`), and taken so far in the grant.
        self.granted = 0
        self.granted_taken = 0
        self._grant_cancelled = None   # None: no grant; else whether it was cancelled
        self._events = sorted(events, key=lambda e: e[0])
        self._next_event = 0
        if reset:
            self.reset()

    # ------------------------------------------------------------------------------------
    # settings and state

    def configure(self, changes):
        """Apply setting changes (name -> value): limits, timeout, publication rate, falls.

        Validates first (ValueError naming the setting); on error nothing changes.
        """
        settings = dict(self.settings, **changes)
        ratio = st.publish_ratio(self.rate_hz, settings['publish_rate_hz'])
        st.check_on_fall(settings['on_fall'])
        self.settings = settings
        self.publish_ratio = ratio
        self.fall_angle = float(settings['fall_angle'])
        self.steer_limit = float(settings['steer_limit'])
        self.commands.limits = {n: float(settings['max_' + n]) for n in NAMES}
        self.commands.timeout_ns = ns_from_s(settings['command_timeout'])
        if changes:
            self.on_event('settings', {'clock_ns': self.clock_ns, 'settings': dict(changes)})

    def initial_conditions(self):
        """Keyword arguments of ``Simulator.reset`` from the settings' initial conditions."""
        return conventions.initial_conditions_to_moore(
            **{name: self.settings['initial_' + name] for name in st.INITIAL})

    @property
    def running(self):
        """True while the bicycle moves: not paused (but for granted steps), fallen or
        diverged."""
        return not ((self.paused and self.granted <= 0) or self.fallen or self.diverged)

    @property
    def stopped(self):
        """True while the bicycle stays stopped until a reset: fallen (``on_fall: stop``, or
        the reset after the fall failed) or diverged."""
        return self.fallen or self.diverged

    @property
    def stop_reason(self):
        """Why the bicycle stays stopped until a reset, in words (None while it does not)."""
        at = f'at clock {s_from_ns(self.clock_ns):.3f} s'
        if self.diverged:
            return f'the bicycle has diverged (the integration failed {at}: {self.error})'
        if self.fallen:
            return (f'the bicycle has fallen ({at}: '
                    f'{self.fall_text(float(self.sim.q[ROLL]))})')
        return None

    @property
    def status(self):
        """'diverged', 'fallen', 'paused' or 'running'."""
        return ('diverged' if self.diverged else 'fallen' if self.fallen
                else 'paused' if self.paused else 'running')

    def reset(self, cause='request', time=False):
        """Back to the initial conditions; the clock continues (``time``: starts again at 0).

        ``cause`` ('request' or 'fall') goes to :attr:`on_event`.  ValueError changes nothing.
        """
        with self.lock:
            self.sim.reset(**self.initial_conditions())
            self._restart(cause, time)

    def set_state(self, q, u, time=False):
        """Set the bicycle's state (``Simulator.set_state``: Moore q, independent u) as a reset
        does: commands cleared, not fallen; ValueError (inconsistent state) changes nothing."""
        with self.lock:
            self.sim.set_state(q, u)
            self._restart('state', time)

    def _restart(self, cause, time):
        info = {'cause': cause}
        if time and self.clock_ns != 0:
            info['time_reset_from_ns'] = self.clock_ns
            self.clock_ns = 0
        # The clock continues from clock_ns at the simulator's step count (0 after a reset).
        self.clock = StepClock(self.rate_hz, 0)
        self.clock = StepClock(self.rate_hz, self.clock_ns - self.clock.at(self.sim.steps))
        self.commands.clear()
        self.fallen = False
        self.diverged = False
        self.error = None
        if self.sensors is not None:
            self.sensors.reset()
        self.on_reset()
        self.on_event('reset', dict(info, clock_ns=self.clock_ns, state={
            'q': self.sim.q.tolist(), 'u': self.sim.u.tolist()}))

    def pause(self, paused):
        """Pause (True) or resume (False) the stepping."""
        with self.lock:
            changed = self.paused != bool(paused)
            if changed and not paused:
                self.cancel_grant()   # resuming ends a grant of steps
            self.paused = bool(paused)
            if changed:
                self.on_event('pause' if paused else 'resume', {'clock_ns': self.clock_ns})

    def receive(self, name, value):
        """Take a command now; return None or (kind, warning) as TorqueCommands.receive."""
        with self.lock:
            warning = self.commands.receive(name, value, self.clock_ns)
            self.on_command(name, value, self.clock_ns)
        return warning

    # ------------------------------------------------------------------------------------
    # stepping

    def ticks_to_publication(self):
        """Ticks until the next publication."""
        return max(1, self.publish_ratio - self.phase)

    def tick(self, n):
        """Run ``n`` ticks of the fixed-rate loop: a step each while running, and
        :attr:`on_publish` at every publication tick.  During a :meth:`grant` a tick is one
        of its steps, and the grant ends (with a publication) when they are done."""
        while n > 0:
            chunk = min(n, self.ticks_to_publication())
            if self.granting:
                chunk = min(chunk, max(1, self.granted))
            self.advance(chunk)
            n -= chunk
            self.phase += chunk
            if self.phase >= self.publish_ratio:
                self.phase = 0
                self.on_publish()
            if self.granting and (self.granted <= 0 or self.fallen or self.diverged):
                self._end_grant()
                return

    @property
    def granting(self):
        """True while a :meth:`grant` is in progress."""
        return self._grant_cancelled is not None

    def grant(self, n):
        """Take exactly ``n`` steps while paused, as fast as the caller ticks (StepSimulation).

        ValueError (nothing changes) unless paused, upright and no grant is in progress.  The
        grant ends with :attr:`on_steps_done` after its last publication.
        """
        n = int(n)
        with self.lock:
            if n < 1:
                raise ValueError(f'steps must be at least 1, got {n}')
            if self.stopped:   # also when not paused: the fall stopped the clock
                raise ValueError(f'{self.stop_reason}: reset it first')
            if not self.paused:
                raise ValueError('the simulation is playing: steps are taken only when paused')
            if self.granting:
                raise ValueError(f'{self.granted} steps of an earlier request are still to '
                                 'be taken: wait for them or cancel them')
            self.granted, self.granted_taken, self.phase = n, 0, 0
            self._grant_cancelled = False

    def cancel_grant(self):
        """Stop a grant in progress after the step being taken (its end is reported as
        cancelled); False if there is none."""
        with self.lock:
            if not self.granting:
                return False
            self.granted, self._grant_cancelled = 0, True
            return True

    def _end_grant(self):
        if self.phase != 0:
            self.phase = 0
            self.on_publish()
        with self.lock:
            taken, cancelled = self.granted_taken, self._grant_cancelled
            self.granted, self._grant_cancelled = 0, None
        self.on_steps_done(taken, cancelled)

    def advance(self, n):
        """Take up to ``n`` steps while running; return the number taken."""
        taken = 0
        with self.lock:
            while taken < n and self.running:
                self._take_due_events()
                m = self._steps_near_steer_limit(self._steps_until_change(n - taken))
                if self.paused:   # steps granted while paused
                    m = min(m, self.granted)
                if self.sensors is not None:
                    m = min(m, self.sensors.steps_until_event())
                t4, t6, t7 = conventions.torques_from_commands(
                    *self.commands.active(self.clock_ns)[0])
                before = self.sim.steps
                try:
                    self.sim.step(m, roll_torque=t4, rear_wheel_torque=t6, steer_torque=t7)
                except IntegrationError as exc:
                    taken += self.sim.steps - before
                    self._count_granted(self.sim.steps - before)
                    self.clock_ns = self.clock.at(self.sim.steps)
                    self.diverged, self.error = True, exc
                    self.on_diverge(exc)
                    break
                taken += m
                self._count_granted(m)
                self.clock_ns = self.clock.at(self.sim.steps)
                if self.sensors is not None:
                    readings = self.sensors.update(self.clock_ns)
                    if readings:
                        self.on_sensors(readings)
                q = self.sim.q
                roll = float(q[ROLL])
                if not self.detect_falls:
                    continue
                if abs(roll) > self.fall_angle:
                    self._fell(roll, 'roll')
                elif abs(q[STEER]) > self.steer_limit:
                    self._fell(roll, 'steer')
            self.steps_taken += taken
        return taken

    def _count_granted(self, m):
        if self.paused:
            self.granted -= m
            self.granted_taken += m

    def _steps_near_steer_limit(self, n):
        """Steps (1..n) that cannot carry |steer| past steer_limit unnoticed: one at a time
        within STEER_ZONE rad of it or of reaching it at three times the steer rate."""
        if not self.detect_falls:
            return n
        steer, rate = abs(float(self.sim.q[STEER])), abs(float(self.sim.u[STEER_RATE]))
        if steer + STEER_ZONE + 3.0 * rate * n * self.sim.dt >= self.steer_limit:
            return 1
        return n

    def advance_to(self, steps):
        """Step until ``sim.steps == steps`` (or the bicycle stops); return sim.steps."""
        self.advance(steps - self.sim.steps)
        return self.sim.steps

    def _take_due_events(self):
        events, now = self._events, self.clock_ns
        while self._next_event < len(events) and events[self._next_event][0] <= now:
            _, name, value = events[self._next_event]
            self.commands.receive(name, value, now)
            self.on_command(name, value, now)
            self._next_event += 1

    def _steps_until_change(self, n):
        """Steps (1..n) until a command arrives or times out."""
        change = self.commands.active(self.clock_ns)[1]
        upcoming = (self._events[self._next_event][0]
                    if self._next_event < len(self._events) else None)
        for t_ns in (change, upcoming):
            if t_ns is not None:
                n = min(n, max(1, self.clock.steps_at(t_ns) - self.sim.steps))
        return n

    @property
    def commands_taken(self):
        """How many scheduled commands have been taken."""
        return self._next_event

    def fall_text(self, roll):
        """The last fall in words: what passed which limit."""
        if self.fall_reason == 'steer':
            return (f'|steer| = {abs(float(self.sim.q[STEER])):.4f} rad, beyond steer_limit '
                    f'{self.steer_limit:.4f} rad (the rolling constraints are singular at pi/2)')
        return f'roll = {roll:.4f} rad, beyond fall_angle {self.fall_angle:.4f} rad'

    def _fell(self, roll, reason):
        self.falls += 1
        self.fallen = True
        self.fall_reason = reason
        self.on_fall(roll)
        if self.settings['on_fall'] == 'reset':
            try:
                self.reset(cause='fall')
            except ValueError as exc:
                self.on_reset_failed(exc)
