"""Torque commands as the simulator applies them: latest value, clamping, timeouts (ROS-free).

:class:`bicycle_sim.loop.simulation.SimulationLoop` owns one :class:`TorqueCommands`, so the
node, headless runs and replay apply exactly the same torques.  Times are the simulation clock
in integer nanoseconds; values are in the command topics' (REP-103) signs, N m.
"""

import math

from bicycle_sim.interface.topics import COMMAND_TOPICS

#: The command names, in the order of :meth:`TorqueCommands.active`.
NAMES = COMMAND_TOPICS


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
