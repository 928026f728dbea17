"""The simulation clock: every conversion between integer nanoseconds, seconds and stamps.

Clocks are integer nanoseconds everywhere in bicycle_sim (MCAP log times, ROS stamps and the
step clock are exact in them); seconds are for people and for physics.  A ROS stamp is the
pair ``(sec, nanosec)`` of ``builtin_interfaces/Time`` (the ROS layer builds the message from
:func:`stamp_from_ns`).
"""

from fractions import Fraction

NS_PER_S = 1_000_000_000


def ns_from_s(seconds):
    """Integer nanoseconds [ns] nearest to ``seconds`` [s]."""
    return int(round(float(seconds) * NS_PER_S))


def s_from_ns(nanoseconds):
    """Seconds [s] of an integer number of nanoseconds (a float; use it for display and
    physics, never to get back to nanoseconds)."""
    return nanoseconds * 1e-9


def rate_of_step(dt):
    """The step rate [Hz] of a step ``dt`` [s]: an int when dt is 1/N s, else a Fraction."""
    rate = Fraction(1.0 / float(dt))
    return int(rate) if rate.denominator == 1 else rate


def stamp_from_ns(nanoseconds):
    """``(sec, nanosec)`` of builtin_interfaces/Time for a clock [ns] >= 0."""
    return divmod(int(nanoseconds), NS_PER_S)


def ns_from_stamp(stamp):
    """Clock [ns] of a builtin_interfaces/Time (anything with ``sec`` and ``nanosec``)."""
    return stamp.sec * NS_PER_S + stamp.nanosec


class StepClock:
    """The simulation clock of a fixed-step run: step counts <-> integer nanoseconds.

    ``at(k)`` is the clock after k steps since the episode start ``offset_ns``; the node, the
    headless run and replay all use this one definition, so their clocks agree exactly.
    ``rate_hz`` is an integer, or a :class:`fractions.Fraction` for a step that is not 1/N s
    (the arithmetic stays exact).
    """

    __slots__ = ('rate_hz', 'offset_ns')

    def __init__(self, rate_hz, offset_ns=0):
        self.rate_hz = rate_hz if isinstance(rate_hz, Fraction) else int(rate_hz)
        self.offset_ns = int(offset_ns)

    def at(self, steps):
        """Clock [ns] after ``steps`` steps."""
        return self.offset_ns + steps * NS_PER_S // self.rate_hz

    def steps_at(self, t_ns):
        """The smallest step count whose clock is >= t_ns (integer maths, exact)."""
        return -(-(t_ns - self.offset_ns) * self.rate_hz // NS_PER_S)
