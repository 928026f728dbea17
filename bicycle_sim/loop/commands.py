"""Torque commands as the simulator applies them: latest value, clamping, timeouts (ROS-free).

The node and ``bicycle_sim replay`` share this logic, so a replay applies exactly the torques
the node applied.  Times are the simulation clock in integer nanoseconds; values are in the
command topics' (REP-103) signs, N m.
"""

import math

NAMES = ('roll_torque', 'rear_wheel_torque', 'steer_torque')


class TorqueCommands:
    """The latest command of each torque topic.

    A command holds from the clock at which it is received until a new one arrives, for at most
    ``timeout_ns`` (0: forever); then it counts as zero.  Non-finite values are dropped (the
    previous command stays, its timeout is not renewed) and values beyond the limit are
    clamped.
    """

    def __init__(self, limits, timeout_ns):
        self.limits = {name: float(limits[name]) for name in NAMES}
        self.timeout_ns = int(timeout_ns)
        self._value = dict.fromkeys(NAMES, 0.0)
        self._stamp = dict.fromkeys(NAMES)

    def clear(self):
        """Forget every command (as after a reset)."""
        self._value = dict.fromkeys(NAMES, 0.0)
        self._stamp = dict.fromkeys(NAMES)

    def receive(self, name, value, clock_ns):
        """Take a command received at clock_ns.

        Return None if it was taken as it is, else (kind, warning text) with kind 'dropped'
        (non-finite) or 'clamped'.
        """
        value = float(value)
        if not math.isfinite(value):
            return 'dropped', (f'dropped non-finite {name} command {value!r}; the previous '
                               'value stays')
        warning = None
        limit = self.limits[name]
        if abs(value) > limit:
            warning = 'clamped', f'{name} command {value:g} N m clamped to +/- {limit:g} N m'
            value = math.copysign(limit, value)
        self._value[name] = value
        self._stamp[name] = int(clock_ns)
        return warning

    def active(self, clock_ns):
        """Return (values in NAMES order, the next clock [ns] at which one times out or None)."""
        values = []
        change = None
        for name in NAMES:
            stamp = self._stamp[name]
            if stamp is None:
                values.append(0.0)
                continue
            if self.timeout_ns == 0:
                values.append(self._value[name])
                continue
            expiry = stamp + self.timeout_ns
            if expiry <= clock_ns:
                values.append(0.0)
                continue
            values.append(self._value[name])
            change = expiry if change is None else min(change, expiry)
        return values, change


class StepClock:
    """The simulation clock of a fixed-step run: step counts <-> integer nanoseconds.

    ``at(k)`` is the clock after k steps since the episode start ``offset_ns``; the node, the
    headless run and replay all use this one definition, so their clocks agree exactly.
    """

    __slots__ = ('rate_hz', 'offset_ns')

    def __init__(self, rate_hz, offset_ns=0):
        self.rate_hz = int(rate_hz)
        self.offset_ns = int(offset_ns)

    def at(self, steps):
        """Clock [ns] after ``steps`` steps."""
        return self.offset_ns + steps * 1_000_000_000 // self.rate_hz

    def steps_at(self, t_ns):
        """The smallest step count whose clock is >= t_ns (integer maths, exact)."""
        return -(-(t_ns - self.offset_ns) * self.rate_hz // 1_000_000_000)


def step_with_commands(sim, clock, commands, events, next_event, target, on_receive=None,
                       stop=None):
    """Step sim to ``target`` steps applying torque commands as the node does.

    events: (clock [ns], topic name, value) sorted by clock; those from ``next_event`` on
    that fall due are taken by ``commands`` at the step boundary they fall on (and passed to
    ``on_receive(name, value, clock_ns)``).  Steps are taken in chunks that end where a
    command arrives or times out; ``stop()``, checked after each chunk, ends early.
    Returns the index of the next event not yet taken.
    """
    from bicycle_sim.interface import conventions as rc
    while sim.steps < target:
        now = clock.at(sim.steps)
        while next_event < len(events) and events[next_event][0] <= now:
            _, name, value = events[next_event]
            commands.receive(name, value, now)
            if on_receive is not None:
                on_receive(name, value, now)
            next_event += 1
        values, change = commands.active(now)
        end = target
        upcoming = events[next_event][0] if next_event < len(events) else None
        for t_ns in (change, upcoming):
            if t_ns is not None:
                end = min(end, max(sim.steps + 1, clock.steps_at(t_ns)))
        t4, t6, t7 = rc.torques_from_commands(*values)
        sim.step(end - sim.steps, roll_torque=t4, rear_wheel_torque=t6, steer_torque=t7)
        if stop is not None and stop():
            break
    return next_event
