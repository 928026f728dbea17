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
* pause, fall detection (``|roll| > fall_angle``) with ``on_fall`` (``stop`` or ``reset``),
  and divergence (an :class:`~bicycle_sim.IntegrationError` stops the bicycle until reset);
* the publication phase: every ``rate_hz / publish_rate_hz`` ticks :attr:`on_publish` runs.

Hooks (attributes, callables; the defaults do nothing), called from the stepping thread:

``on_publish()``
    At each publication tick, outside the lock (take :attr:`lock` to read the state).
``on_command(name, value, clock_ns)``
    Each command taken, as received (NaN included), at the clock at which it took effect.
``on_fall(roll)``
    A fall, under the lock, before an ``on_fall: reset`` resets.
``on_diverge(error)``
    The integration failed, under the lock; the bicycle stays stopped until reset.
``on_reset()``
    After every reset (service or after a fall), under the lock.
``on_reset_failed(error)``
    ``on_fall: reset`` could not reset (a ValueError); the bicycle stays fallen.

Steps are taken in chunks that end at publication ticks, where a command arrives or times
out; the fall check runs after each chunk.
"""

import threading

from bicycle_sim.dynamics.names import ROLL
from bicycle_sim.errors import IntegrationError
from bicycle_sim.interface import conventions, settings as st
from bicycle_sim.loop.clock import ns_from_s, StepClock
from bicycle_sim.loop.commands import NAMES, TorqueCommands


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
        self.settings = {}
        self.commands = TorqueCommands(dict.fromkeys(NAMES, 0.0), 0)
        self.configure(settings)
        self.lock = threading.RLock()
        self.clock = StepClock(self.rate_hz, clock_ns)
        self.clock_ns = int(clock_ns)
        self.paused = False
        self.fallen = False
        self.diverged = False
        self.falls = 0
        self.error = None
        self.phase = 0
        self._events = sorted(events, key=lambda e: e[0])
        self._next_event = 0
        self.on_publish = self.on_command = self.on_fall = _nothing
        self.on_diverge = self.on_reset = self.on_reset_failed = _nothing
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
        self.commands.limits = {n: float(settings['max_' + n]) for n in NAMES}
        self.commands.timeout_ns = ns_from_s(settings['command_timeout'])

    def initial_conditions(self):
        """Keyword arguments of ``Simulator.reset`` from the settings' initial conditions."""
        return conventions.initial_conditions_to_moore(
            **{name: self.settings['initial_' + name] for name in st.INITIAL})

    @property
    def running(self):
        """True while the bicycle moves: not paused, fallen or diverged."""
        return not (self.paused or self.fallen or self.diverged)

    @property
    def status(self):
        """'diverged', 'fallen', 'paused' or 'running'."""
        return ('diverged' if self.diverged else 'fallen' if self.fallen
                else 'paused' if self.paused else 'running')

    def reset(self):
        """Back to the initial conditions; the clock continues.  ValueError changes nothing."""
        with self.lock:
            self.sim.reset(**self.initial_conditions())
            self.clock = StepClock(self.rate_hz, self.clock_ns)
            self.commands.clear()
            self.fallen = False
            self.diverged = False
            self.error = None
            self.on_reset()

    def pause(self, paused):
        """Pause (True) or resume (False) the stepping."""
        with self.lock:
            self.paused = bool(paused)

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
        :attr:`on_publish` at every publication tick."""
        while n > 0:
            chunk = min(n, self.ticks_to_publication())
            self.advance(chunk)
            n -= chunk
            self.phase += chunk
            if self.phase >= self.publish_ratio:
                self.phase = 0
                self.on_publish()

    def advance(self, n):
        """Take up to ``n`` steps while running; return the number taken."""
        taken = 0
        with self.lock:
            while taken < n and self.running:
                self._take_due_events()
                m = self._steps_until_change(n - taken)
                t4, t6, t7 = conventions.torques_from_commands(
                    *self.commands.active(self.clock_ns)[0])
                before = self.sim.steps
                try:
                    self.sim.step(m, roll_torque=t4, rear_wheel_torque=t6, steer_torque=t7)
                except IntegrationError as exc:
                    taken += self.sim.steps - before
                    self.clock_ns = self.clock.at(self.sim.steps)
                    self.diverged, self.error = True, exc
                    self.on_diverge(exc)
                    break
                taken += m
                self.clock_ns = self.clock.at(self.sim.steps)
                roll = float(self.sim.q[ROLL])
                if abs(roll) > self.fall_angle:
                    self._fell(roll)
        return taken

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

    def _fell(self, roll):
        self.falls += 1
        self.fallen = True
        self.on_fall(roll)
        if self.settings['on_fall'] == 'reset':
            try:
                self.reset()
            except ValueError as exc:
                self.on_reset_failed(exc)
